//! Convex meshes of a ball and a box are the primitives, to the mesh's resolution; the file
//! formats read the same mesh alike.

mod mesh_support;

use grasplan::geometry::object::Part;
use grasplan::geometry::shapes::{Ball, Cuboid};
use grasplan::geometry::{Isometry3, Point3, Vector3};
use grasplan::mesh::procedural::{cuboid, icosphere, l_block};
use grasplan::mesh::{load_decomposed, DecompositionSettings, TriMesh};
use mesh_support::*;
use std::sync::Arc;

fn part_of(shape: Arc<dyn grasplan::geometry::ConvexShape>) -> Part {
    Part::new("p", shape, Isometry3::identity(), 0.0).unwrap()
}

/// The largest gap between the sphere of radius r and the icosphere's faces: r minus the
/// least distance from the centre to a triangle's plane (the mesh's stated resolution).
fn sagitta(mesh: &TriMesh, r: f64) -> f64 {
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            let n = (b - a).cross(&(c - a)).normalize();
            r - n.dot(&a.coords)
        })
        .fold(0.0, f64::max)
}

#[test]
fn icosphere_mesh_is_one_part_with_the_signed_distances_of_the_ball_within_its_sagitta() {
    let dir = tempfile::tempdir().unwrap();
    let r = 20.0;
    let mesh = icosphere(r, 3).unwrap();
    let gap = sagitta(&mesh, r);
    assert!(gap > 0.0 && gap < 0.01 * r, "sagitta {gap}");
    let path = write_obj(dir.path(), "sphere.obj", &mesh);
    let loaded = load_decomposed(&path, 1.0, &DecompositionSettings::default(), None).unwrap();
    assert!(loaded.decomposition.convex);
    assert_eq!(loaded.decomposition.parts.len(), 1);
    let part = part_of(Arc::new(loaded.decomposition.parts[0].clone()));
    let ball = part_of(Arc::new(Ball::new(r).unwrap()));
    let pts = points_in_box(
        Point3::new(-1.5 * r, -1.5 * r, -1.5 * r),
        Point3::new(1.5 * r, 1.5 * r, 1.5 * r),
        3000,
        7,
    );
    let (mut inside, mut outside) = (0, 0);
    for p in &pts {
        let dm = part.point_signed_distance(p).unwrap().dist;
        let db = ball.point_signed_distance(p).unwrap().dist;
        // The mesh lies inside the ball and within the sagitta of its sphere.
        assert!(
            dm >= db - 1e-9 * r && dm <= db + gap + 1e-9 * r,
            "{p}: mesh {dm}, ball {db}"
        );
        if db < 0.0 {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    assert!(inside > 300 && outside > 300);
    // Volume: between the inscribed polytope's and the ball's.
    let v = loaded.mesh.volume();
    let ball_v = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    assert!(v < ball_v && v > ball_v * (1.0 - gap / r).powi(3));
}

#[test]
fn box_mesh_is_one_part_with_the_signed_distances_of_the_cuboid() {
    let dir = tempfile::tempdir().unwrap();
    let h = Vector3::new(10.0, 20.0, 30.0);
    let path = write_stl(dir.path(), "box.stl", &cuboid(h).unwrap());
    let loaded = load_decomposed(&path, 1.0, &DecompositionSettings::default(), None).unwrap();
    assert!(loaded.decomposition.convex);
    assert_eq!(loaded.decomposition.parts.len(), 1);
    assert!((loaded.mesh.volume() - 8.0 * h.x * h.y * h.z).abs() < 1e-9 * 48000.0);
    assert!(
        loaded.volume_error.is_some_and(|e| e.error < 1e-12),
        "{:?}",
        loaded.volume_error
    );
    let part = part_of(Arc::new(loaded.decomposition.parts[0].clone()));
    let cuboid = part_of(Arc::new(Cuboid::new(h).unwrap()));
    for p in points_in_box(
        Point3::new(-40.0, -40.0, -60.0),
        Point3::new(40.0, 40.0, 60.0),
        3000,
        11,
    ) {
        let dm = part.point_signed_distance(&p).unwrap().dist;
        let dc = cuboid.point_signed_distance(&p).unwrap().dist;
        assert!((dm - dc).abs() < 1e-9 * 60.0, "{p}: mesh {dm}, cuboid {dc}");
    }
}

#[test]
fn ascii_and_binary_stl_of_the_same_mesh_load_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = l_block(40.0, 15.0, 20.0).unwrap();
    let bin = write_stl(dir.path(), "l.stl", &mesh);
    let ascii = dir.path().join("l_ascii.STL");
    mesh.write_stl_ascii(&mut std::fs::File::create(&ascii).unwrap(), "l")
        .unwrap();
    assert!(std::fs::read_to_string(&ascii)
        .unwrap()
        .starts_with("solid l"));
    let (a, _) = TriMesh::load(&bin, 1.0).unwrap();
    let (b, _) = TriMesh::load(&ascii, 1.0).unwrap();
    assert_eq!(a, b);
    // And the OBJ of the same mesh, to single precision (STL's).
    let obj = write_obj(dir.path(), "l.obj", &mesh);
    let (c, _) = TriMesh::load(&obj, 1.0).unwrap();
    assert_eq!(c.triangles.len(), a.triangles.len());
    assert!((c.volume() - a.volume()).abs() < 1e-6 * c.volume());
    assert!((c.volume() - (40.0f64 * 40.0 - 25.0 * 25.0) * 20.0).abs() < 1e-9 * c.volume());
}

#[test]
fn scale_multiplies_every_coordinate() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_obj(dir.path(), "l.obj", &l_block(4.0, 1.5, 2.0).unwrap());
    let (a, _) = TriMesh::load(&path, 1.0).unwrap();
    let (b, _) = TriMesh::load(&path, 10.0).unwrap();
    assert!((b.volume() - 1000.0 * a.volume()).abs() < 1e-9 * b.volume());
    for (p, q) in a.vertices.iter().zip(&b.vertices) {
        assert!((q - p * 10.0).norm() < 1e-12);
    }
}

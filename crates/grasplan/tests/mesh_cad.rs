//! Convex meshes as CAD tools export them: finely tessellated flat faces, rotated off the
//! axes, stored in single precision (binary STL), so that each face's vertices are coplanar
//! only to float rounding. Such a mesh must stay one convex part with the primitive's
//! distances, not fail as degenerate.

mod mesh_support;

use grasplan::geometry::object::Part;
use grasplan::geometry::shapes::Cuboid;
use grasplan::geometry::{ConvexShape, Isometry3, Point3, Vector3};
use grasplan::mesh::{load_decomposed, DecompositionSettings, TriMesh};
use mesh_support::*;
use nalgebra::UnitQuaternion;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// A box of half extents `h`, each face an n × n grid of quads, vertices on a shared lattice
/// (so that faces meeting at an edge share its vertices exactly), then rotated by `rot`.
fn tessellated_box(h: Vector3, n: i64, rot: &UnitQuaternion<f64>) -> (Vec<Point3>, Vec<[u32; 3]>) {
    let mut index: HashMap<[i64; 3], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let mut vertex = |ijk: [i64; 3]| -> u32 {
        *index.entry(ijk).or_insert_with(|| {
            let p = Vector3::from_fn(|a, _| -h[a] + 2.0 * h[a] * ijk[a] as f64 / n as f64);
            vertices.push(Point3::from(rot * p));
            (vertices.len() - 1) as u32
        })
    };
    let mut triangles = Vec::new();
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in [0, n] {
            for i in 0..n {
                for j in 0..n {
                    let at = |di: i64, dj: i64| {
                        let mut ijk = [0; 3];
                        ijk[axis] = side;
                        ijk[u] = i + di;
                        ijk[v] = j + dj;
                        ijk
                    };
                    let (a, b, c, d) = (
                        vertex(at(0, 0)),
                        vertex(at(1, 0)),
                        vertex(at(1, 1)),
                        vertex(at(0, 1)),
                    );
                    // Orientation is made consistent and outward by the loader.
                    triangles.push([a, b, c]);
                    triangles.push([a, c, d]);
                }
            }
        }
    }
    (vertices, triangles)
}

#[test]
fn a_rotated_finely_tessellated_box_in_single_precision_stays_one_exact_part() {
    let dir = tempfile::tempdir().unwrap();
    let h = Vector3::new(30.0, 20.0, 12.5);
    for (k, n) in [2i64, 8, 24].into_iter().enumerate() {
        let rot = UnitQuaternion::from_euler_angles(0.3 + 0.2 * k as f64, -0.7, 1.1);
        let (v, t) = tessellated_box(h, n, &rot);
        let (mesh, _) = TriMesh::from_raw(Path::new("box.stl"), v, t).unwrap();
        let file = write_stl(dir.path(), &format!("box{n}.stl"), &mesh);
        let d = load_decomposed(&file, 1.0, &DecompositionSettings::default(), None)
            .unwrap_or_else(|e| panic!("n = {n}: {e}"));
        assert!(d.decomposition.convex, "n = {n}: not recognised as convex");
        assert_eq!(d.decomposition.parts.len(), 1, "n = {n}");
        // Its distances are the rotated cuboid's, to single precision of the coordinates.
        let part = Part::new(
            "box",
            Arc::new(Cuboid::new(h).unwrap()),
            Isometry3::from_parts(nalgebra::Translation3::identity(), rot),
            0.0,
        )
        .unwrap();
        let hull = &d.decomposition.parts[0];
        for p in points_in_box(
            Point3::new(-45.0, -45.0, -45.0),
            Point3::new(45.0, 45.0, 45.0),
            400,
            7 + k as u64,
        ) {
            let want = part.point_signed_distance(&p).unwrap().dist;
            let got = hull.local_point_signed_distance(&p).unwrap().dist;
            assert!((got - want).abs() < 1e-4, "n = {n}, {p:?}: {got} vs {want}");
        }
    }
}

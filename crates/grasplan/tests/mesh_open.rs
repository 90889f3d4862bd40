//! Meshes that do not bound a solid (open, non-manifold, several components, triangle soups
//! with flipped and duplicated triangles) are decomposed anyway, with notes saying what is
//! wrong, a warning, and no volume error; only what cannot be made into parts is an error.

mod mesh_support;

use grasplan::geometry::{ConvexShape, Point3};
use grasplan::mesh::procedural::l_block;
use grasplan::mesh::{load_decomposed, DecompositionSettings, MeshError, TriMesh};
use mesh_support::*;

/// The cube [0, s]³ (corners and outward triangles of [`cube`], scaled), shifted by `off`.
fn cube_at(s: f64, off: [f64; 3]) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let (v, t) = cube();
    let v = v
        .iter()
        .map(|p| [0, 1, 2].map(|k| s * p[k] + off[k]))
        .collect();
    (v, t)
}

/// Whether a point lies in some part (the parts' signed distance, negative inside).
fn in_parts(parts: &[grasplan::geometry::shapes::ConvexPolytope], p: &Point3) -> bool {
    parts
        .iter()
        .any(|q| q.local_point_signed_distance(p).unwrap().dist < 0.0)
}

#[test]
fn an_open_box_is_decomposed_as_the_hull_of_its_vertices_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let (v, mut t) = cube_at(40.0, [0.0; 3]);
    // The top face (z = 40, quad [4, 5, 7, 6]) missing: 4 boundary edges.
    t.retain(|tri| !tri.iter().all(|&i| v[i][2] == 40.0));
    assert_eq!(t.len(), 10);
    let p = write_text(dir.path(), "open_box.obj", &obj_text(&v, &t));
    let (mesh, notes) = TriMesh::load(&p, 1.0).unwrap();
    assert_eq!(notes.boundary_edges, 4);
    assert_eq!(
        (notes.non_manifold_edges, notes.orientation_conflicts),
        (0, 0)
    );
    assert!(!notes.is_closed() && !mesh.is_closed_solid());
    let loaded = load_decomposed(&p, 1.0, &DecompositionSettings::default(), None).unwrap();
    assert!(loaded.decomposition.convex);
    assert_eq!(loaded.decomposition.parts.len(), 1);
    // The hull of the open box is the whole box.
    let part = &loaded.decomposition.parts[0];
    assert_eq!(part.vertices().len(), 8);
    assert!(in_parts(
        &loaded.decomposition.parts,
        &Point3::new(20.0, 20.0, 39.0)
    ));
    assert!(loaded.volume_error.is_none());
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    let w = &loaded.warnings[0];
    assert!(
        w.contains("not closed: 4 boundary edges") && w.contains("hull"),
        "{w}"
    );
}

#[test]
fn a_mesh_with_a_non_manifold_edge_goes_through_v_hacd_as_a_soup() {
    // Two cubes of side 40 touching along the vertical edge x = y = 40: that edge has four
    // triangles.
    let dir = tempfile::tempdir().unwrap();
    let (mut v, mut t) = cube_at(40.0, [0.0; 3]);
    let (v2, t2) = cube_at(40.0, [40.0, 40.0, 0.0]);
    let base = v.len();
    v.extend(v2);
    t.extend(t2.iter().map(|x| x.map(|i| i + base)));
    let p = write_text(dir.path(), "edge.obj", &obj_text(&v, &t));
    let (_, notes) = TriMesh::load(&p, 1.0).unwrap();
    assert_eq!(notes.non_manifold_edges, 1);
    assert_eq!(notes.boundary_edges, 0);
    assert_eq!(notes.components, 1);
    let loaded = load_decomposed(&p, 1.0, &DecompositionSettings::default(), None).unwrap();
    assert!(!loaded.decomposition.convex);
    let parts = &loaded.decomposition.parts;
    // Both cubes are covered, the empty quadrants between them are not.
    assert!(in_parts(parts, &Point3::new(20.0, 20.0, 20.0)));
    assert!(in_parts(parts, &Point3::new(60.0, 60.0, 20.0)));
    assert!(!in_parts(parts, &Point3::new(60.0, 15.0, 20.0)));
    assert!(!in_parts(parts, &Point3::new(15.0, 60.0, 20.0)));
    assert!(loaded.volume_error.is_none());
    assert!(
        loaded.warnings.iter().any(|w| w
            .contains("not manifold: 1 edge used by more than two triangles")
            && w.contains("V-HACD")),
        "{:?}",
        loaded.warnings
    );
}

#[test]
fn two_overlapping_closed_cubes_are_one_solid_with_a_components_warning() {
    let dir = tempfile::tempdir().unwrap();
    let (mut v, mut t) = cube_at(40.0, [0.0; 3]);
    let (v2, t2) = cube_at(40.0, [20.0, 10.0, 20.0]);
    let base = v.len();
    v.extend(v2);
    t.extend(t2.iter().map(|x| x.map(|i| i + base)));
    let p = write_text(dir.path(), "two.obj", &obj_text(&v, &t));
    let (mesh, notes) = TriMesh::load(&p, 1.0).unwrap();
    assert!(notes.is_closed() && mesh.is_closed_solid());
    assert_eq!(notes.components, 2);
    let loaded = load_decomposed(&p, 1.0, &DecompositionSettings::default(), None).unwrap();
    let parts = &loaded.decomposition.parts;
    assert!(in_parts(parts, &Point3::new(5.0, 5.0, 5.0)));
    assert!(in_parts(parts, &Point3::new(55.0, 45.0, 55.0)));
    assert!(in_parts(parts, &Point3::new(30.0, 25.0, 30.0)));
    // Closed: a volume error, against the union (winding number > 0). The divergence
    // volume counts the overlap (20·30·20) twice: the grid's volume check shows it.
    let e = loaded.volume_error.unwrap();
    let union = 2.0 * 64000.0 - 20.0 * 30.0 * 20.0;
    assert!((e.mesh_volume - 128000.0).abs() < 1e-6, "{e:?}");
    assert!(
        (e.grid_volume_check - (128000.0 - union) / 128000.0).abs() < 1e-2,
        "{e:?}"
    );
    assert!(
        loaded
            .warnings
            .iter()
            .any(|w| w.contains("2 separate components")),
        "{:?}",
        loaded.warnings
    );
}

/// The L-block (a 60 × 60 square less a 35 × 35 corner, 40 high) as a soup: every third
/// triangle flipped and the first four duplicated.
fn l_soup() -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let l = l_block(60.0, 25.0, 40.0).unwrap();
    let v = l.vertices.iter().map(|p| [p.x, p.y, p.z]).collect();
    let mut t: Vec<[usize; 3]> = l
        .triangles
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let x = x.map(|i| i as usize);
            if i % 3 == 0 {
                [x[0], x[2], x[1]]
            } else {
                x
            }
        })
        .collect();
    let dup: Vec<[usize; 3]> = t[..4].to_vec();
    t.extend(dup);
    (v, t)
}

#[test]
fn a_soup_with_flipped_and_duplicated_triangles_is_decomposed_and_its_flips_repaired() {
    let dir = tempfile::tempdir().unwrap();
    let (v, t) = l_soup();
    let p = write_text(dir.path(), "soup.obj", &obj_text(&v, &t));
    let (_, notes) = TriMesh::load(&p, 1.0).unwrap();
    assert!(notes.non_manifold_edges > 0, "{notes:?}");
    assert!(notes.flipped_for_consistency > 0, "{notes:?}");
    let loaded = load_decomposed(&p, 1.0, &DecompositionSettings::default(), None).unwrap();
    let parts = &loaded.decomposition.parts;
    assert!(!loaded.decomposition.convex);
    // Both arms of the L are covered, the cut-out corner is not.
    assert!(in_parts(parts, &Point3::new(12.0, 50.0, 20.0)));
    assert!(in_parts(parts, &Point3::new(50.0, 12.0, 20.0)));
    assert!(!in_parts(parts, &Point3::new(50.0, 50.0, 20.0)));
    assert!(loaded.volume_error.is_none());
    assert!(
        loaded.warnings.iter().any(|w| w.contains("not manifold")),
        "{:?}",
        loaded.warnings
    );
}

#[test]
fn only_what_cannot_be_made_into_parts_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    // One flat square (two triangles): open, and no part has a volume.
    let v = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    let p = write_text(
        dir.path(),
        "sheet.obj",
        &obj_text(&v, &[[0, 1, 2], [0, 2, 3]]),
    );
    let e = load_decomposed(&p, 1.0, &DecompositionSettings::default(), None).unwrap_err();
    assert!(matches!(e, MeshError::Decomposition { .. }), "{e:?}");
    assert!(e.to_string().contains("sheet.obj"), "{e}");
    // All triangles degenerate.
    let p = write_text(
        dir.path(),
        "flat.obj",
        &obj_text(&v, &[[0, 1, 1], [2, 2, 3]]),
    );
    let e = TriMesh::load(&p, 1.0).unwrap_err();
    assert!(matches!(e, MeshError::Empty { .. }), "{e:?}");
}

#[test]
fn the_cache_keeps_a_soup_without_its_volume_error() {
    let dir = tempfile::tempdir().unwrap();
    let (v, t) = l_soup();
    let p = write_text(dir.path(), "soup.obj", &obj_text(&v, &t));
    let cache = dir.path().join("cache");
    let s = DecompositionSettings::default();
    let first = load_decomposed(&p, 1.0, &s, Some(&cache)).unwrap();
    let again = load_decomposed(&p, 1.0, &s, Some(&cache)).unwrap();
    assert!(matches!(again.cache, grasplan::mesh::CacheOutcome::Hit(_)));
    assert_eq!(first.decomposition.parts, again.decomposition.parts);
    assert!(again.volume_error.is_none());
    assert_eq!(first.warnings, again.warnings);
}

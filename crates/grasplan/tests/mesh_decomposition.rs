//! The convex decomposition of known non-convex shapes: the parts' union covers the mesh
//! within the reported volume error, and the reported error agrees with an independent
//! Monte Carlo estimate (generalised winding number for the mesh, the parts' exact point
//! signed distances for the union).

mod mesh_support;

use grasplan::geometry::shapes::ConvexPolytope;
use grasplan::geometry::{ConvexShape, Point3};
use grasplan::mesh::procedural::{l_block, mug, MugDimensions};
use grasplan::mesh::{load_decomposed, volume_error, DecompositionSettings, TriMesh};
use mesh_support::*;

/// Monte Carlo fractions (of the mesh's volume) of M ∖ U and U ∖ M, and their standard
/// error, from `n` seeded points in the bounding box of M and U.
fn monte_carlo(mesh: &TriMesh, parts: &[ConvexPolytope], n: usize, seed: u64) -> (f64, f64, f64) {
    let (mut lo, mut hi) = mesh.bounds();
    for p in parts {
        for v in p.vertices() {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
    }
    let box_volume = (hi - lo).iter().product::<f64>();
    let (mut missed, mut excess) = (0usize, 0usize);
    for p in points_in_box(lo, hi, n, seed) {
        let in_mesh = winding_number(mesh, &p) > 0.5;
        let in_union = parts
            .iter()
            .any(|q| q.local_point_signed_distance(&p).unwrap().dist <= 0.0);
        match (in_mesh, in_union) {
            (true, false) => missed += 1,
            (false, true) => excess += 1,
            _ => {}
        }
    }
    let scale = box_volume / mesh.volume();
    let f = (missed + excess) as f64 / n as f64;
    let sigma = (f * (1.0 - f) / n as f64).sqrt() * scale;
    (
        missed as f64 / n as f64 * scale,
        excess as f64 / n as f64 * scale,
        sigma,
    )
}

fn check_against_monte_carlo(
    name: &str,
    mesh_path: &std::path::Path,
    settings: DecompositionSettings,
    n: usize,
) {
    let loaded = load_decomposed(mesh_path, 1.0, &settings, None).unwrap();
    let e = loaded
        .volume_error
        .expect("a closed mesh has a volume error");
    let parts = &loaded.decomposition.parts;
    assert!(!loaded.decomposition.convex, "{name}");
    assert!(parts.len() > 1, "{name}: {} parts", parts.len());
    // The reported figures are consistent with each other.
    assert!((e.error - ((1.0 - e.covered_fraction) + e.excess_fraction)).abs() < 1e-12);
    assert!(e.grid_volume_check < 5e-3, "{name}: {e:?}");
    assert!((e.mesh_volume - loaded.mesh.volume()).abs() < 1e-12 * e.mesh_volume);
    let (missed, excess, sigma) = monte_carlo(&loaded.mesh, parts, n, 2024);
    let slack = 4.0 * sigma + 2.0 * e.grid_volume_check + 2e-3;
    assert!(
        (missed + excess - e.error).abs() < slack,
        "{name}: Monte Carlo error {} (missed {missed}, excess {excess}), reported {:?}, slack {slack}",
        missed + excess,
        e
    );
    assert!(
        (missed - (1.0 - e.covered_fraction)).abs() < slack,
        "{name}: missed {missed}, {e:?}"
    );
    assert!(
        (excess - e.excess_fraction).abs() < slack,
        "{name}: excess {excess}, {e:?}"
    );
}

#[test]
fn l_block_parts_cover_it_within_the_reported_volume_error() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = l_block(40.0, 15.0, 20.0).unwrap();
    assert!(!mesh.is_convex(1e-6));
    let path = write_obj(dir.path(), "l.obj", &mesh);
    let loaded = load_decomposed(&path, 1.0, &DecompositionSettings::default(), None).unwrap();
    // An L is two boxes: the decomposition must nearly fill it and add little.
    let e = loaded
        .volume_error
        .expect("a closed mesh has a volume error");
    assert!(
        e.covered_fraction > 0.97 && e.excess_fraction < 0.03,
        "{e:?}"
    );
    check_against_monte_carlo("L-block", &path, DecompositionSettings::default(), 20_000);
}

#[test]
fn mug_parts_cover_it_within_the_reported_volume_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_obj(
        dir.path(),
        "mug.obj",
        &mug(&MugDimensions::default()).unwrap(),
    );
    let settings = DecompositionSettings {
        concavity: 0.002,
        max_parts: 64,
        ..Default::default()
    };
    check_against_monte_carlo("mug", &path, settings, 6_000);
}

#[test]
fn grid_estimate_is_zero_for_the_exact_hull_and_counts_a_missing_half() {
    let mesh = l_block(40.0, 15.0, 20.0).unwrap();
    // The L's two boxes, exactly: no error.
    let boxed = |x: f64, y: f64| {
        let corners: Vec<Point3> = (0..8)
            .map(|i| {
                Point3::new(
                    if i & 1 == 0 { 0.0 } else { x },
                    if i & 2 == 0 { 0.0 } else { y },
                    if i & 4 == 0 { 0.0 } else { 20.0 },
                )
            })
            .collect();
        ConvexPolytope::from_points(&corners).unwrap()
    };
    let (a, b) = (boxed(40.0, 15.0), boxed(15.0, 40.0));
    let e = volume_error(&mesh, &[a.clone(), b], 128);
    assert!(e.error < 1e-9 && e.grid_volume_check < 1e-9, "{e:?}");
    // One box only: the other box's part of the L is missed, (15·25·20) / (975·20).
    let e = volume_error(&mesh, &[a], 128);
    let expected = 15.0 * 25.0 / 975.0;
    assert!((1.0 - e.covered_fraction - expected).abs() < 1e-9, "{e:?}");
    assert!(e.excess_fraction.abs() < 1e-12);
    // The hull of the L: covers all, adds the triangle (25·25/2)·20 outside.
    let hull = ConvexPolytope::from_points(&mesh.vertices).unwrap();
    let e = volume_error(&mesh, &[hull], 256);
    let expected = 25.0 * 25.0 / 2.0 / 975.0;
    assert!((e.excess_fraction - expected).abs() < 5e-3, "{e:?}");
    assert!((e.covered_fraction - 1.0).abs() < 1e-12);
}

#[test]
fn bundled_mug_file_is_the_procedural_mug() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/meshes");
    let (file, notes) = TriMesh::load(&root.join("mug.obj"), 1.0).unwrap();
    let made = mug(&MugDimensions::default()).unwrap();
    assert_eq!(
        notes,
        grasplan::mesh::MeshNotes {
            components: 1,
            ..Default::default()
        },
        "the bundled mug needs no repair"
    );
    assert_eq!(file, made);
    let (torus, notes) = TriMesh::load(&root.join("torus.stl"), 1.0).unwrap();
    assert_eq!(notes.dropped_degenerate + notes.flipped_for_consistency, 0);
    // 2π² R r² for the smooth torus; the 48 × 24 polygonal one is a little smaller.
    let smooth = 2.0 * std::f64::consts::PI.powi(2) * 22.0 * 49.0;
    assert!(torus.volume() < smooth && torus.volume() > 0.97 * smooth);
}

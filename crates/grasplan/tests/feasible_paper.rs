//! Algorithm 1 on the paper's case studies (Section 5): the bulb and the bottle with the
//! paper's three-finger hand.

use grasplan::feasible::{search, FeasibleGrasp, FeasibleSettings, SearchResult};
use grasplan::geometry::object::{Object, Part};
use grasplan::geometry::paper_objects::{bottle, bottle_ellipsoid, bottle_hexahedron, bulb};
use grasplan::geometry::{Isometry3, Point3, Vector3};
use grasplan::hand::placement::{
    paper_bottle_placements, paper_bulb_placements, Grid, Patch, PlacementSet,
};
use grasplan::hand::HandModel;
use std::f64::consts::PI;
use std::sync::Arc;

fn bulb_placements() -> PlacementSet {
    paper_bulb_placements()
}

fn bottle_placements() -> PlacementSet {
    paper_bottle_placements()
}

fn run(object: &grasplan::geometry::object::Object, set: &PlacementSet, tol: f64) -> SearchResult {
    let hand = HandModel::paper_hand();
    let placements = set.placements(0, &hand.palm().point, object).unwrap();
    let settings = FeasibleSettings {
        coupling_tolerance: tol,
        ..Default::default()
    };
    search(
        object,
        &hand,
        placements,
        std::slice::from_ref(&set.name),
        &settings,
        &|_| {},
    )
    .unwrap()
}

fn grasp_at(result: &SearchResult, phi: f64, psi: f64, theta: f64) -> Vec<&FeasibleGrasp> {
    result
        .grasps
        .iter()
        .filter(|g| {
            let p = &result.placements[g.placement].params;
            (p[0].1 - phi).abs() < 1e-9
                && (p[1].1 - psi).abs() < 1e-9
                && (p[2].1 - theta).abs() < 1e-9
        })
        .collect()
}

#[test]
fn bulb_search_covers_320_placements() {
    let result = run(&bulb(), &bulb_placements(), 1e-6);
    assert_eq!(result.stats.placements, 320);
    assert_eq!(result.placements.len(), 320);
}

/// Example 1: Ĝᵃ at φ = 0, ψ = π, θ = 0 has β̂ = 0.0724π for all three fingers and the printed
/// contacts. Our exact root is β = 0.0723838π (0.0724π to the printed digits); the contacts
/// agree with the printed ones to 1e-3 mm except r1_z: ours 18.8214, printed 18.820, and the
/// printed point lies 1.5e-3 mm inside the sphere |r| = 20 it is on (see REPRODUCTION.md).
#[test]
fn bulb_example_1_grasp_a_matches_the_printed_contacts() {
    let result = run(&bulb(), &bulb_placements(), 1e-6);
    let gs = grasp_at(&result, 0.0, PI, 0.0);
    assert_eq!(gs.len(), 1, "one grasp at φ = 0, ψ = π, θ = 0");
    let g = gs[0];
    // REPRODUCTION.md: β̂1 = β̂2 = β̂3 = 0.0723838π (0.227400318 rad), equal to 1e-15.
    for f in &g.fingers {
        assert!((f.s / PI - 0.0723838).abs() <= 5e-8, "β = {}π", f.s / PI);
        assert!((f.s - 0.227400318).abs() <= 5e-10, "β = {}", f.s);
        assert!((f.s - g.fingers[0].s).abs() <= 1e-15, "β not equal");
        assert_eq!(f.part, 0, "on the sphere S");
    }
    // Ours, to the digits REPRODUCTION.md prints.
    let ours = [
        [6.7643, 0.0, 18.8214],
        [6.7643, -16.2998, -9.4107],
        [6.7643, 16.2998, -9.4107],
    ];
    for (f, p) in g.fingers.iter().zip(ours) {
        for (k, &p_k) in p.iter().enumerate() {
            assert!(
                (f.position[k] - p_k).abs() <= 5e-5,
                "finger {} coord {k}: {} vs {p_k}",
                f.finger,
                f.position[k]
            );
        }
    }
    let printed = [
        [6.764, 0.0, 18.820],
        [6.764, -16.299, -9.410],
        [6.764, 16.299, -9.410],
    ];
    for (f, p) in g.fingers.iter().zip(printed) {
        for (k, &printed_k) in p.iter().enumerate() {
            let tol = if f.finger == 0 && k == 2 {
                1.5e-3
            } else {
                1e-3
            };
            assert!(
                (f.position[k] - printed_k).abs() <= tol,
                "finger {} coord {k}: {} vs {}",
                f.finger,
                f.position[k],
                printed_k
            );
        }
        // On the sphere and the inward normal points to its centre.
        assert!((f.position.coords.norm() - 20.0).abs() < 1e-12);
        assert!((f.inward_normal.into_inner() + f.position.coords / 20.0).norm() < 1e-12);
    }
    // The printed r1 is 1.4e-3 mm inside the sphere: |r1| = 19.9986.
    assert!((Vector3::new(6.764, 0.0, 18.820).norm() - 19.9986).abs() <= 5e-5);
    assert!((g.palm.as_ref().unwrap().position - Point3::new(-20.0, 0.0, 0.0)).norm() < 1e-12);
}

/// Example 1, Ĝᵇ at φ = 0, ψ = 0, θ = 0: the mirror image of Ĝᵃ.
#[test]
fn bulb_example_1_grasp_b_mirrors_grasp_a() {
    let result = run(&bulb(), &bulb_placements(), 1e-6);
    let a = grasp_at(&result, 0.0, PI, 0.0)[0];
    let gs = grasp_at(&result, 0.0, 0.0, 0.0);
    assert_eq!(gs.len(), 1);
    let b = gs[0];
    // Printed r1 = [−6.764 0 18.820], r2 = [−6.764 16.299 −9.410], r3 = [−6.764 −16.299 −9.410].
    for (fa, fb) in a.fingers.iter().zip(&b.fingers) {
        let mirrored = Point3::new(-fa.position.x, -fa.position.y, fa.position.z);
        assert!((fb.position - mirrored).norm() < 1e-9);
        assert!((fa.s - fb.s).abs() < 1e-12);
    }
}

#[test]
fn feasible_roots_are_converged_and_on_the_surface() {
    for (object, set) in [(bulb(), bulb_placements()), (bottle(), bottle_placements())] {
        // A loose coupling tolerance, so that the bottle has grasps too (see REPRODUCTION.md).
        let result = run(&object, &set, 0.1);
        assert!(!result.grasps.is_empty());
        for g in &result.grasps {
            for f in &g.fingers {
                assert!(f.residual.abs() < 1e-9, "ρ at root = {}", f.residual);
                assert!((f.inward_normal.norm() - 1.0).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn coupling_tolerance_is_monotone_in_the_feasible_count() {
    let mut last = 0;
    for tol in [1e-9, 1e-6, 1e-3, 1e-2, 5e-2] {
        let n = run(&bulb(), &bulb_placements(), tol).stats.grasps;
        assert!(n >= last, "tolerance {tol}: {n} < {last}");
        last = n;
    }
}

#[test]
fn search_is_identical_with_one_thread_or_many() {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let many = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap();
    for (object, set) in [(bulb(), bulb_placements()), (bottle(), bottle_placements())] {
        let a = one.install(|| run(&object, &set, 1e-3));
        let b = many.install(|| run(&object, &set, 1e-3));
        assert_eq!(a.grasps, b.grasps);
        assert_eq!(a.stats, b.stats);
    }
}

#[test]
fn bottle_disc_centre_placements_are_recognised_as_identical() {
    let result = run(&bottle(), &bottle_placements(), 1e-3);
    assert_eq!(result.stats.placements, 5 * 16 * 8);
    // φ = 0: all 16 ψ give the same pose for each θ → 128 placements, 8 distinct.
    assert_eq!(result.stats.distinct_poses, 640 - 128 + 8);
}

/// Example 2 prints Ĝᵃ at φ = 4, ψ = π, θ = π/2 with β̂ = 0.0614π for all three fingers. In
/// the model as specified (H rounded by + r0 = 2 mm) the fingers stop at β1 = 0.0659π and
/// β2 = β3 = 0.0744π, all on the hexahedron H; the grasp is feasible only for a coupling
/// tolerance above |β1 − β2| = 0.0085π = 0.027 rad (see REPRODUCTION.md).
#[test]
fn bottle_printed_grasp_a_is_not_coupled_in_the_model() {
    let set = PlacementSet {
        name: "printed".into(),
        patch: Patch::Disc {
            center: Point3::new(0.0, 0.0, 10.0),
            u: Vector3::x(),
            v: Vector3::y(),
            o: Vector3::y(),
            t: Vector3::x(),
            n: -Vector3::z(),
            phi: Grid::Values(vec![4.0]),
            psi: Grid::Values(vec![PI]),
        },
        theta: Grid::Values(vec![PI / 2.0]),
    };
    assert!(run(&bottle(), &set, 0.02).grasps.is_empty());
    let result = run(&bottle(), &set, 0.03);
    assert_eq!(result.grasps.len(), 1);
    let g = &result.grasps[0];
    let beta: Vec<f64> = g.fingers.iter().map(|f| f.s / PI).collect();
    assert!((beta[0] - 0.06589).abs() <= 5e-6, "{beta:?}");
    assert!((beta[1] - 0.07438).abs() <= 5e-6, "{beta:?}");
    assert!((beta[2] - 0.07438).abs() <= 5e-6, "{beta:?}");
    assert!(
        g.fingers.iter().all(|f| f.part == 1),
        "all on the hexahedron H"
    );
    // REPRODUCTION.md's table, to its printed digits: r1 (printed [11.326 0 −18.576]) lies
    // about 2 mm further out (the rounding r0), r2 likewise.
    let close = |p: Point3, want: [f64; 3]| (0..3).all(|k| (p[k] - want[k]).abs() <= 5e-4);
    assert!(
        close(g.fingers[0].position, [13.359, 0.0, -18.196]),
        "{:?}",
        g.fingers[0].position
    );
    assert!(
        close(g.fingers[1].position, [-12.726, -16.939, -17.635]),
        "{:?}",
        g.fingers[1].position
    );
    // The hexahedron without the rounding ("hexahedron, no rounding" row).
    let unrounded = Object::new(vec![
        Part::new(
            "ellipsoid",
            Arc::new(bottle_ellipsoid()),
            Isometry3::identity(),
            0.0,
        )
        .unwrap(),
        Part::new(
            "hexahedron",
            Arc::new(bottle_hexahedron()),
            Isometry3::identity(),
            0.0,
        )
        .unwrap(),
    ])
    .unwrap();
    let result = run(&unrounded, &set, 0.03);
    assert_eq!(result.grasps.len(), 1);
    let g = &result.grasps[0];
    let beta: Vec<f64> = g.fingers.iter().map(|f| f.s / PI).collect();
    assert!((beta[0] - 0.05480).abs() <= 5e-6, "{beta:?}");
    assert!((beta[1] - 0.06273).abs() <= 5e-6, "{beta:?}");
    assert!((beta[2] - 0.06273).abs() <= 5e-6, "{beta:?}");
    assert!(g.fingers.iter().all(|f| f.part == 1));
    assert!(
        close(g.fingers[0].position, [11.306, 0.0, -18.590]),
        "{:?}",
        g.fingers[0].position
    );
    assert!(
        close(g.fingers[1].position, [-11.358, -15.358, -18.102]),
        "{:?}",
        g.fingers[1].position
    );
}

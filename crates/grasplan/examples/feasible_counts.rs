//! Feasible-grasp counts of the paper's bulb and bottle as a function of the coupling
//! tolerance, with and without merging identical placements (REPRODUCTION.md).
//!
//! `cargo run --release -p grasplan --example feasible_counts`

use grasplan::feasible::{search, FeasibleSettings};
use grasplan::geometry::paper_objects::{bottle, bulb};
use grasplan::geometry::{Point3, Vector3};
use grasplan::hand::placement::{Grid, Patch, PlacementSet};
use grasplan::hand::HandModel;
use std::f64::consts::PI;

fn main() {
    let hand = HandModel::paper_hand();
    let theta = Grid::Range {
        start: 0.0,
        stop: 2.0 * PI / 3.0,
        step: PI / 12.0,
        include_stop: false,
    };
    let sets = [
        (
            "bulb",
            bulb(),
            PlacementSet {
                name: "sphere S".into(),
                patch: Patch::Sphere {
                    center: Point3::origin(),
                    radius: 20.0,
                    phi: Grid::Range {
                        start: 0.0,
                        stop: PI / 2.0,
                        step: PI / 8.0,
                        include_stop: true,
                    },
                    psi: Grid::Range {
                        start: 0.0,
                        stop: 2.0 * PI,
                        step: PI / 4.0,
                        include_stop: false,
                    },
                },
                theta: theta.clone(),
            },
        ),
        (
            "bottle",
            bottle(),
            PlacementSet {
                name: "upper face of E".into(),
                patch: Patch::Disc {
                    center: Point3::new(0.0, 0.0, 10.0),
                    u: Vector3::x(),
                    v: Vector3::y(),
                    o: Vector3::y(),
                    t: Vector3::x(),
                    n: -Vector3::z(),
                    phi: Grid::Range {
                        start: 0.0,
                        stop: 8.0,
                        step: 2.0,
                        include_stop: true,
                    },
                    psi: Grid::Range {
                        start: 0.0,
                        stop: 2.0 * PI,
                        step: PI / 8.0,
                        include_stop: false,
                    },
                },
                theta,
            },
        ),
    ];
    println!("| object | tolerance [rad] | placements | distinct poses | all fingers touch | grasps | grasps on distinct poses |");
    println!("|---|---|---|---|---|---|---|");
    for (name, object, set) in &sets {
        let placements = set.placements(0, &hand.palm().point).unwrap();
        for tol in [
            1e-9, 1e-6, 1e-3, 2e-3, 5e-3, 1e-2, 1.5e-2, 2e-2, 2.5e-2, 3e-2, 4e-2, 5e-2, 7e-2, 1e-1,
            0.2,
        ] {
            let settings = FeasibleSettings {
                coupling_tolerance: tol,
                ..Default::default()
            };
            let r = search(
                object,
                &hand,
                placements.clone(),
                std::slice::from_ref(&set.name),
                &settings,
                &|_| {},
            )
            .unwrap();
            let s = &r.stats;
            println!(
                "| {name} | {tol:e} | {} | {} | {} | {} | {} |",
                s.placements,
                s.distinct_poses,
                s.placements_all_fingers_touch,
                s.grasps,
                s.grasps_on_distinct_poses
            );
        }
    }
}

//! Feasible-grasp counts of the paper's bulb and bottle as a function of the coupling
//! tolerance, with and without merging identical placements (REPRODUCTION.md).
//!
//! `cargo run --release -p grasplan --example feasible_counts`

use grasplan::feasible::{search, FeasibleSettings};
use grasplan::geometry::paper_objects::{bottle, bulb};
use grasplan::hand::placement::{paper_bottle_placements, paper_bulb_placements};
use grasplan::hand::HandModel;

fn main() {
    let hand = HandModel::paper_hand();
    let sets = [
        ("bulb", bulb(), paper_bulb_placements()),
        ("bottle", bottle(), paper_bottle_placements()),
    ];
    println!("| object | tolerance [rad] | placements | distinct poses | all fingers touch | grasps | grasps on distinct poses |");
    println!("|---|---|---|---|---|---|---|");
    for (name, object, set) in &sets {
        let placements = set.placements(0, &hand.palm().point, object).unwrap();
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

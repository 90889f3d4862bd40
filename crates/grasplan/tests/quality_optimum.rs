//! Algorithm 3 returns exactly the exhaustive optimum (lowest index among equal Q), with
//! Step 4's pruning, serially and in parallel.

mod quality_fixtures;

use grasplan::contact::GraspContact;
use grasplan::quality::{optimal_grasp, q, Quality, QualitySettings};
use grasplan::task::Task;
use quality_fixtures::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn exhaustive(
    grasps: &[Vec<GraspContact>],
    s: &QualitySettings,
    task: &Task,
) -> Option<(usize, f64, usize)> {
    let mut best: Option<(usize, f64, usize)> = None;
    for (i, g) in grasps.iter().enumerate() {
        if let Quality::Holds {
            q, critical_index, ..
        } = q(g, s, task).unwrap()
        {
            if best.is_none_or(|b| q < b.1) {
                best = Some((i, q, critical_index));
            }
        }
    }
    best
}

#[test]
fn algorithm_3_returns_the_exhaustive_optimum_on_random_candidate_sets() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut total_pruned = 0;
    let mut some_none = false;
    for set in 0..60 {
        let n = rng.random_range(1..16);
        let mut grasps: Vec<Vec<GraspContact>> = (0..n)
            .map(|_| {
                let m = rng.random_range(3..6);
                random_grasp(&mut rng, m)
            })
            .collect();
        if set % 3 == 0 && n > 2 {
            // exact duplicates: the lowest index must win the tie
            let j = rng.random_range(0..n - 1);
            grasps.push(grasps[j].clone());
            grasps.insert(0, grasps[j].clone());
        }
        let task =
            Task::from_vertices("w", (0..30).map(|_| random_wrench(&mut rng, 1.0)).collect())
                .unwrap();
        let serial = QualitySettings::default();
        let parallel = QualitySettings {
            parallel: true,
            ..serial
        };
        let report = optimal_grasp(&grasps, &serial, &task).unwrap();
        assert_eq!(
            report,
            optimal_grasp(&grasps, &parallel, &task).unwrap(),
            "set {set}: parallel differs"
        );
        let want = exhaustive(&grasps, &serial, &task);
        match (&report.optimum, want) {
            (Some(o), Some((i, qv, k))) => {
                assert_eq!(o.index, i, "set {set}");
                assert_eq!(o.q, qv, "set {set}");
                assert_eq!(o.critical_index, k, "set {set}");
            }
            (None, None) => some_none = true,
            (got, want) => panic!("set {set}: {got:?} vs {want:?}"),
        }
        assert!(
            report.full_evaluations + report.pruned == grasps.len(),
            "set {set}: {report:?}"
        );
        total_pruned += report.pruned;
    }
    assert!(total_pruned > 50, "pruning never fired ({total_pruned})");
    let _ = some_none;
}

#[test]
fn algorithm_3_on_the_bulb_picks_the_grasp_made_for_the_task() {
    let s = paper_settings();
    let grasps = vec![bulb_grasp_b(), bulb_grasp_a()];
    let ra = optimal_grasp(&grasps, &s, &bulb_task(1.0)).unwrap();
    assert_eq!(ra.optimum.as_ref().unwrap().index, 1);
    let rb = optimal_grasp(&grasps, &s, &bulb_task(-1.0)).unwrap();
    assert_eq!(rb.optimum.as_ref().unwrap().index, 0);
}

#[test]
fn no_candidate_that_holds_gives_no_optimum() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    // single contacts cannot resist a pull away from the object
    let grasps: Vec<Vec<GraspContact>> = (0..4).map(|_| random_grasp(&mut rng, 1)).collect();
    let task =
        Task::from_vertices("w", (0..10).map(|_| random_wrench(&mut rng, 1.0)).collect()).unwrap();
    let r = optimal_grasp(&grasps, &QualitySettings::default(), &task).unwrap();
    assert_eq!(r.optimum, None);
    assert_eq!(r.full_evaluations, 4);
}

//! Algorithm 3 returns exactly the exhaustive optimum (lowest index among equal Q), with
//! Step 4's pruning, serially and in parallel; replayed on scans of every candidate it gives
//! the same report.

mod quality_fixtures;

use grasplan::contact::GraspContact;
use grasplan::contact::{ContactModel, TangentBasis};
use grasplan::quality::{
    optimal_grasp, optimal_grasp_from_scans, GraspEvaluator, OptimumReport, QualityError,
    QualitySettings, TaskScan,
};
use grasplan::task::Task;
use quality_fixtures::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A report without its solve counts (the replay's are the scans' and its own).
fn without_solves(r: &OptimumReport) -> OptimumReport {
    OptimumReport {
        solves: Default::default(),
        ..r.clone()
    }
}

fn scans(grasps: &[Vec<GraspContact>], s: &QualitySettings, task: &Task) -> Vec<TaskScan> {
    grasps
        .iter()
        .map(|g| GraspEvaluator::new(g, s).unwrap().scan(task).unwrap())
        .collect()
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
        assert_eq!(
            without_solves(&report),
            without_solves(
                &optimal_grasp_from_scans(&grasps, &serial, &task, &scans(&grasps, &serial, &task))
                    .unwrap()
            ),
            "set {set}: the replay on scans differs"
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

/// Along the bulb's trajectories (K = 500) over rotated copies of the paper's grasps, with
/// the LP and the exact cone (whose scans skip samples), the replay on scans reports what
/// Algorithm 3 reports: optimum, Q bit for bit, counts.
#[test]
fn the_replay_on_scans_reports_what_algorithm_3_reports_along_trajectories() {
    let rotated = |g: &[GraspContact], a: f64| -> Vec<GraspContact> {
        let rot = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), a);
        g.iter()
            .map(|c| {
                GraspContact::new(
                    grasplan::geometry::Point3::from(rot * c.position.coords),
                    rot * c.inward_normal.into_inner(),
                    c.mu,
                    c.f_max,
                )
                .unwrap()
            })
            .collect()
    };
    let mut grasps = Vec::new();
    for base in [bulb_grasp_a(), bulb_grasp_b()] {
        for i in 0..6 {
            grasps.push(rotated(&base, i as f64 * 0.3));
        }
    }
    // A duplicate ties the incumbent exactly: Step 4 must fall back to the cold solve.
    grasps.push(grasps[6].clone());
    for model in [
        ContactModel::LinearizedFriction { edges: 10 },
        ContactModel::ExactCone,
    ] {
        let s = QualitySettings {
            model,
            tangent_basis: TangentBasis::Centroid,
            ..QualitySettings::default()
        };
        for sign in [1.0, -1.0] {
            let task = bulb_task(sign);
            let report = optimal_grasp(&grasps, &s, &task).unwrap();
            let replay =
                optimal_grasp_from_scans(&grasps, &s, &task, &scans(&grasps, &s, &task)).unwrap();
            assert_eq!(
                without_solves(&replay),
                without_solves(&report),
                "{model:?}, task {sign}"
            );
            assert!(report.pruned > 0, "{report:?}");
        }
    }
}

#[test]
fn scans_of_the_wrong_shape_are_errors() {
    let grasps = vec![bulb_grasp_a(), bulb_grasp_b()];
    let s = paper_settings();
    let task = bulb_task(1.0);
    let mut sc = scans(&grasps, &s, &task);
    sc[1].sigmas.pop();
    let e = optimal_grasp_from_scans(&grasps, &s, &task, &sc).unwrap_err();
    assert!(matches!(e, QualityError::ScanMismatch(_)), "{e:?}");
    assert!(e.to_string().contains("candidate 1"), "{e}");
    let e = optimal_grasp_from_scans(&grasps, &s, &task, &sc[..1]).unwrap_err();
    assert!(e.to_string().contains("1 scans for 2 candidates"), "{e}");
}

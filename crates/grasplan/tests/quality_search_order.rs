//! Algorithm 3 best-first finds the optimum of the paper's order and of an exhaustive scan
//! (Q of every grasp computed on its own, the smallest Q, ties to the lowest index): the
//! same grasp, Q bit for bit and critical sample, on random candidate sets and tasks, with
//! exact duplicates (ties), grasps that cannot hold, the frictional LP models and the exact
//! cone (frictionless grasps of at most five contacts hold no six-dimensional task);
//! serial and parallel give the same report, and its replay on scans the same counts.

mod quality_fixtures;

use grasplan::contact::{ContactModel, GraspContact, TangentBasis};
use grasplan::geometry::{Point3, Vector3};
use grasplan::quality::{
    optimal_grasp_from_scans_with, optimal_grasp_with, GraspEvaluator, OptimumReport,
    QualitySettings, SearchOrder, TaskScan,
};
use grasplan::task::Task;
use quality_fixtures::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn found(r: &OptimumReport) -> Option<(usize, u64, usize)> {
    r.optimum
        .as_ref()
        .map(|o| (o.index, o.q.to_bits(), o.critical_index))
}

/// A grasp near `base`: each contact moved by a small rotation about the sphere's centre.
fn near<R: Rng>(rng: &mut R, base: &[GraspContact], angle: f64) -> Vec<GraspContact> {
    base.iter()
        .map(|c| {
            let axis = nalgebra::Unit::new_normalize(unit(rng));
            let rot = nalgebra::Rotation3::from_axis_angle(&axis, rng.random_range(0.0..angle));
            GraspContact::new(
                Point3::from(rot * c.position.coords),
                rot * c.inward_normal.into_inner(),
                c.mu,
                c.f_max,
            )
            .unwrap()
        })
        .collect()
}

/// A random scene's candidates: grasps near a few random bases (as a placement grid gives
/// them), random grasps (many cannot hold), and exact duplicates placed before and after
/// their original (ties the lowest index must win).
fn candidates<R: Rng>(rng: &mut R) -> Vec<Vec<GraspContact>> {
    let mut grasps = Vec::new();
    for _ in 0..rng.random_range(1..4) {
        let m = rng.random_range(3..6);
        let base = random_grasp(rng, m);
        for _ in 0..rng.random_range(2..12) {
            grasps.push(near(rng, &base, 0.15));
        }
    }
    for _ in 0..rng.random_range(0..6) {
        let m = rng.random_range(2..6);
        grasps.push(random_grasp(rng, m));
    }
    for _ in 0..rng.random_range(0..3) {
        let j = rng.random_range(0..grasps.len());
        let at = rng.random_range(0..grasps.len());
        grasps.insert(at, grasps[j].clone());
    }
    grasps
}

/// A random task: a smooth trajectory (a constant wrench plus sines) or a set of vertices.
fn task<R: Rng>(rng: &mut R) -> Task {
    if rng.random_bool(0.7) {
        let mean = random_wrench(rng, 1.0);
        let formulas: Vec<String> = (0..6)
            .map(|i| {
                let scale = if i < 3 { 1.0 } else { 20.0 };
                format!(
                    "{} + {} * sin({} * t + {})",
                    mean[i],
                    scale * rng.random_range(0.0..1.0),
                    rng.random_range(0.5..4.0),
                    rng.random_range(0.0..6.3)
                )
            })
            .collect();
        let f: [&str; 6] = std::array::from_fn(|i| formulas[i].as_str());
        Task::from_formulas("random", f, 5.0, rng.random_range(20..120)).unwrap()
    } else {
        let n = rng.random_range(1..40);
        Task::from_vertices("random", (0..n).map(|_| random_wrench(rng, 1.0)).collect()).unwrap()
    }
}

fn scans(grasps: &[Vec<GraspContact>], s: &QualitySettings, task: &Task) -> Vec<TaskScan> {
    grasps
        .iter()
        .map(|g| GraspEvaluator::new(g, s).unwrap().scan(task).unwrap())
        .collect()
}

/// Best-first against the paper's order and the exhaustive scan on `sets` random sets
/// under `model`; returns (sets with an optimum, candidates pruned best-first).
fn check_model(model: ContactModel, sets: usize, seed: u64) -> (usize, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let serial = QualitySettings {
        model,
        tangent_basis: TangentBasis::Centroid,
        record_sigmas: false,
        parallel: false,
    };
    let parallel = QualitySettings {
        parallel: true,
        ..serial
    };
    let (mut with_optimum, mut pruned) = (0, 0);
    for set in 0..sets {
        let grasps = candidates(&mut rng);
        let task = task(&mut rng);
        let want = exhaustive(&grasps, &serial, &task).map(|(i, q, k)| (i, q.to_bits(), k));
        let paper = optimal_grasp_with(&grasps, &serial, &task, SearchOrder::Paper).unwrap();
        let best = optimal_grasp_with(&grasps, &serial, &task, SearchOrder::BestFirst).unwrap();
        assert_eq!(
            found(&paper),
            want,
            "{model:?}, set {set}: the paper's order"
        );
        assert_eq!(found(&best), want, "{model:?}, set {set}: best-first");
        assert_eq!(
            best.full_evaluations + best.pruned,
            grasps.len(),
            "{model:?}, set {set}: {best:?}"
        );
        let par = optimal_grasp_with(&grasps, &parallel, &task, SearchOrder::BestFirst).unwrap();
        assert_eq!(par, best, "{model:?}, set {set}: parallel differs");
        let replay = optimal_grasp_from_scans_with(
            &grasps,
            &serial,
            &task,
            &scans(&grasps, &serial, &task),
            SearchOrder::BestFirst,
        )
        .unwrap();
        assert_eq!(found(&replay), want, "{model:?}, set {set}: the replay");
        assert_eq!(
            (replay.full_evaluations, replay.stopped_early, replay.pruned),
            (best.full_evaluations, best.stopped_early, best.pruned),
            "{model:?}, set {set}: the replay's counts"
        );
        with_optimum += usize::from(want.is_some());
        pruned += best.pruned;
    }
    (with_optimum, pruned)
}

#[test]
fn best_first_finds_the_exhaustive_optimum_with_the_lp_models() {
    for (model, seed) in [
        (ContactModel::LinearizedFriction { edges: 10 }, 11),
        (ContactModel::LinearizedFriction { edges: 4 }, 12),
        (
            ContactModel::SoftFinger {
                edges: 6,
                torsion_coefficient: 2.0,
            },
            13,
        ),
    ] {
        let (with_optimum, pruned) = check_model(model, 40, seed);
        // The sets must exercise the search: optima found, candidates pruned.
        assert!(
            with_optimum >= 10,
            "{model:?}: {with_optimum} sets with an optimum"
        );
        assert!(pruned >= 50, "{model:?}: {pruned} pruned");
    }
}

#[test]
fn best_first_finds_the_exhaustive_optimum_with_the_exact_cone() {
    let (with_optimum, pruned) = check_model(ContactModel::ExactCone, 8, 21);
    assert!(with_optimum >= 3, "{with_optimum} sets with an optimum");
    assert!(pruned >= 10, "{pruned} pruned");
}

/// On the paper's two grasps of the bulb and rotated copies (a grid of near-equal
/// grasps), best-first evaluates fewer candidates than the paper's order and finds its
/// optimum.
#[test]
fn best_first_on_rotated_bulb_grasps_finds_the_papers_optimum_with_fewer_evaluations() {
    let rotated = |g: &[GraspContact], a: f64| -> Vec<GraspContact> {
        let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), a);
        g.iter()
            .map(|c| {
                GraspContact::new(
                    Point3::from(rot * c.position.coords),
                    rot * c.inward_normal.into_inner(),
                    c.mu,
                    c.f_max,
                )
                .unwrap()
            })
            .collect()
    };
    let mut grasps = Vec::new();
    for i in 0..24 {
        for base in [bulb_grasp_a(), bulb_grasp_b()] {
            grasps.push(rotated(&base, i as f64 * 0.26));
        }
    }
    let s = paper_settings();
    for sign in [1.0, -1.0] {
        let task = bulb_task(sign);
        let paper = optimal_grasp_with(&grasps, &s, &task, SearchOrder::Paper).unwrap();
        let best = optimal_grasp_with(&grasps, &s, &task, SearchOrder::BestFirst).unwrap();
        assert_eq!(found(&best), found(&paper), "task {sign}");
        assert!(found(&best).is_some());
        assert!(
            best.full_evaluations < paper.full_evaluations,
            "task {sign}: {} full evaluations best-first, {} in the paper's order",
            best.full_evaluations,
            paper.full_evaluations
        );
    }
}

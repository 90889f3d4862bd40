//! The exact cone's bounds and the scans that skip the samples they prove to be below Q:
//! the LP bounds σ_outer ≤ σ_exact ≤ σ_inner of the pyramids on either side of the cone
//! ([`GraspEvaluator::cone_bounds`]), the bound σ_min(w + d) ≤ σ_min(w) + Σ|d_i| σ_min(±e_i)
//! ([`SigmaBound`]); the same Q, critical sample and outcome as the scan of every sample,
//! with fewer solves, and Step 4's verdicts from the bounds the same as from the solve.

#[path = "quality_fixtures/mod.rs"]
mod quality_fixtures;

use grasplan::contact::{contact_frames, ContactModel, GraspContact, TangentBasis, Wrench};
use grasplan::geometry::{Point3, Vector3};
use grasplan::quality::reference::sigma_min_exact_cone;
use grasplan::quality::{GraspEvaluator, Quality, QualitySettings, SigmaMin};
use grasplan::task::Task;
use quality_fixtures::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn exact(record_sigmas: bool) -> QualitySettings {
    QualitySettings {
        model: ContactModel::ExactCone,
        tangent_basis: TangentBasis::Centroid,
        record_sigmas,
        parallel: false,
    }
}

fn linear() -> QualitySettings {
    QualitySettings {
        tangent_basis: TangentBasis::Centroid,
        ..paper_settings()
    }
}

/// A random smooth trajectory over 5 s: component j is a·sin((1 + 0.7j) t + i) + offset, with
/// amplitudes and offsets up to `amplitude` (N; ×20 for the moments, N·mm).
fn random_smooth_task(rng: &mut ChaCha8Rng, i: usize, amplitude: f64, samples: usize) -> Task {
    let a: Vec<f64> = (0..6)
        .map(|_| rng.random_range(-amplitude..amplitude))
        .collect();
    let f: Vec<String> = (0..6)
        .map(|j| {
            let s = if j < 3 { 1.0 } else { 20.0 };
            format!(
                "{} * sin({} * t + {}) + {}",
                s * a[j],
                1.0 + j as f64 * 0.7,
                i as f64,
                s * 0.3 * a[(j + 1) % 6]
            )
        })
        .collect();
    let refs = [&*f[0], &*f[1], &*f[2], &*f[3], &*f[4], &*f[5]];
    Task::from_formulas(format!("random {i}"), refs, 5.0, samples).unwrap()
}

/// The paper's two bulb trajectories and `n` random smooth ones ([`random_smooth_task`]).
fn bulb_and_random_tasks(
    rng: &mut ChaCha8Rng,
    n: usize,
    amplitude: f64,
    samples: usize,
) -> Vec<Task> {
    let mut tasks = vec![bulb_task(1.0), bulb_task(-1.0)];
    tasks.extend((0..n).map(|i| random_smooth_task(rng, i, amplitude, samples)));
    tasks
}

/// The bound holds for random grasps, wrenches and changes, for the LP and the exact cone.
#[test]
fn the_bound_is_an_upper_bound_of_sigma_of_a_changed_wrench() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let mut checked = 0;
    for trial in 0..40 {
        let g = random_grasp(&mut rng, 3 + trial % 3);
        for settings in [linear(), exact(false)] {
            let mut ev = GraspEvaluator::new(&g, &settings).unwrap();
            let b = ev.sigma_bound().unwrap();
            for _ in 0..6 {
                let w = random_wrench(&mut rng, 5.0);
                let size = rng.random_range(0.01..3.0);
                let d = random_wrench(&mut rng, size);
                let (Some(s0), Some(s1)) = (
                    ev.sigma_cold(&w).unwrap().sigma(),
                    ev.sigma_cold(&(w + d)).unwrap().sigma(),
                ) else {
                    continue;
                };
                let upper = s0 + b.sigma_upper(&d);
                assert!(
                    s1 <= upper * (1.0 + 1e-7) + 1e-9,
                    "trial {trial}: σ(w + d) = {s1} > σ(w) + bound(d) = {upper}"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "only {checked} pairs could be equilibrated");
}

/// The bound of a pure component is exactly σ of that unit wrench scaled, and a zero
/// component adds nothing even along a direction that cannot be equilibrated.
#[test]
fn the_bound_is_exact_on_the_axes_and_ignores_zero_components() {
    let g = bulb_grasp_a();
    let mut ev = GraspEvaluator::new(&g, &linear()).unwrap();
    let b = ev.sigma_bound().unwrap();
    for i in 0..6 {
        let mut d = Wrench::zeros();
        d[i] = -2.5;
        let s = ev.sigma_cold(&d).unwrap().sigma().unwrap();
        assert!(
            (b.sigma_upper(&d) - s).abs() <= 1e-9 * s.max(1.0),
            "axis {i}"
        );
    }
    // Two frictionless pinching fingers: only ±x can be equilibrated.
    let pinch = vec![
        GraspContact::new(Point3::new(-1.0, 0.0, 0.0), Vector3::x(), 0.0, 10.0).unwrap(),
        GraspContact::new(Point3::new(1.0, 0.0, 0.0), -Vector3::x(), 0.0, 10.0).unwrap(),
    ];
    let mut ev = GraspEvaluator::new(&pinch, &exact(false)).unwrap();
    let b = ev.sigma_bound().unwrap();
    assert!(b.plus[1].is_infinite() && b.minus[5].is_infinite());
    let d = Wrench::new(3.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert!(
        (b.sigma_upper(&d) - 0.3).abs() < 1e-6,
        "{}",
        b.sigma_upper(&d)
    );
    assert!(b
        .sigma_upper(&Wrench::new(3.0, 1e-3, 0.0, 0.0, 0.0, 0.0))
        .is_infinite());
}

fn assert_same(fast: &Quality, full: &Quality, what: &str) {
    match (fast, full) {
        (
            Quality::Holds {
                q: a,
                critical_index: ka,
                ..
            },
            Quality::Holds {
                q: b,
                critical_index: kb,
                ..
            },
        ) => {
            assert_eq!(a.to_bits(), b.to_bits(), "{what}: Q {a} vs {b}");
            assert_eq!(ka, kb, "{what}: critical sample");
        }
        (a, b) => assert_eq!(a, b, "{what}"),
    }
}

/// The pyramids of [`GraspEvaluator::cone_bounds`] bound the exact cone's σ from both sides
/// for random grasps (some not in force closure) and wrenches: a wrench the outer pyramid
/// cannot equilibrate the cone cannot either, one the inner pyramid equilibrates the cone
/// does too, and σ_outer ≤ σ_exact ≤ σ_inner (to the interior-point tolerance).
#[test]
fn the_pyramids_bound_the_exact_cones_sigma_from_both_sides() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let (mut between, mut gaps) = (0, 0);
    for trial in 0..40 {
        let mut g = random_grasp(&mut rng, 3 + trial % 3);
        if trial % 5 == 0 {
            for c in &mut g {
                c.mu = 0.0;
            }
        }
        let mut ev = GraspEvaluator::new(&g, &exact(false)).unwrap();
        for _ in 0..8 {
            let w = random_wrench(&mut rng, 5.0);
            let (lower, upper) = ev
                .cone_bounds(&w)
                .unwrap()
                .expect("the exact cone has bounds");
            // The interior-point solve itself (the evaluator answers a wrench outside the
            // outer pyramid from the LP).
            let frames = contact_frames(&g, TangentBasis::Centroid).unwrap();
            let s = sigma_min_exact_cone(&g, &frames, &-w)
                .unwrap_or_else(|e| panic!("trial {trial}: {e}"));
            match (lower, s, upper) {
                (SigmaMin::CannotEquilibrate, s, _) => {
                    assert_eq!(s, SigmaMin::CannotEquilibrate, "trial {trial}")
                }
                (_, SigmaMin::CannotEquilibrate, u) => {
                    assert_eq!(u, SigmaMin::CannotEquilibrate, "trial {trial}")
                }
                (SigmaMin::Equilibrated { sigma: l }, SigmaMin::Equilibrated { sigma: e }, u) => {
                    assert!(l <= e * (1.0 + 1e-9) + 1e-10, "trial {trial}: {l} > {e}");
                    if let SigmaMin::Equilibrated { sigma: u } = u {
                        assert!(e <= u * (1.0 + 1e-9) + 1e-10, "trial {trial}: {e} > {u}");
                        between += 1;
                        if u > l * (1.0 + 1e-6) {
                            gaps += 1;
                        }
                    }
                }
            }
        }
    }
    // The check is not vacuous: many wrenches land between two distinct bounds.
    assert!(
        between > 60 && gaps > 30,
        "{between} bounded, {gaps} with a gap"
    );
    // The LP models have no such bounds.
    let mut ev = GraspEvaluator::new(&bulb_grasp_a(), &linear()).unwrap();
    assert_eq!(ev.cone_bounds(&Wrench::zeros()).unwrap(), None);
}

/// Regression: two frictional contacts and a wrench outside even the pyramid around their
/// cones. The interior-point solve ended at its iteration limit here (an error that stopped
/// the plan); the evaluator answers from the outer pyramid: it cannot be equilibrated.
#[test]
fn a_wrench_outside_the_outer_pyramid_cannot_be_equilibrated_without_the_conic_solve() {
    let g = vec![
        GraspContact::new(
            Point3::new(14.256891861427954, 9.166927623078381, -10.61642465262161),
            Vector3::new(-0.7031725332432126, -0.4972441704776024, 0.5082289084835339),
            0.523407451033346,
            11.314844460412218,
        )
        .unwrap(),
        GraspContact::new(
            Point3::new(-11.140256656911491, -5.414665699444185, 15.702741065858593),
            Vector3::new(0.5692969990937014, 0.32184112281580585, -0.7565178243026186),
            0.16244902589607677,
            10.829955737982559,
        )
        .unwrap(),
    ];
    let w = Wrench::new(
        4.493710392802528,
        3.6914355799308147,
        -2.3892656174784577,
        -53.6041521001851,
        -0.20711294352784648,
        51.575065446308344,
    );
    let mut ev = GraspEvaluator::new(&g, &exact(false)).unwrap();
    assert_eq!(ev.sigma_cold(&w).unwrap(), SigmaMin::CannotEquilibrate);
    let c = ev.solve_counts();
    assert_eq!((c.solves, c.decided_by_bounds), (0, 1));
    // Along a task through it: "cannot hold" at that sample.
    let t = Task::from_vertices("one", vec![Wrench::zeros(), w]).unwrap();
    assert_eq!(
        ev.quality(&t).unwrap(),
        Quality::CannotHold {
            first_failing_index: 1
        }
    );
}

/// Step 4's verdict (σ_min(w) < Q̂) from the exact cone's bounds is the solve's, for Q̂ far
/// from σ (the bounds decide) and within a hair of it (the solve decides).
#[test]
fn step_4s_verdict_from_the_bounds_is_the_solves() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut checked = 0;
    let mut decided = 0;
    for trial in 0..20 {
        let g = random_grasp(&mut rng, 3 + trial % 3);
        let mut with_bounds = GraspEvaluator::new(&g, &exact(false)).unwrap();
        let mut plain = GraspEvaluator::new(&g, &exact(false)).unwrap();
        for _ in 0..5 {
            let w = random_wrench(&mut rng, 5.0);
            let s = plain.sigma_cold(&w).unwrap();
            let reference = s.sigma().unwrap_or(1.0);
            for q in [0.3, 0.97, 1.0 - 1e-12, 1.0, 1.0 + 1e-12, 1.03, 3.0].map(|f| f * reference) {
                let expected = s.sigma().is_some_and(|x| x < q);
                assert_eq!(
                    with_bounds.sigma_below(&w, q).unwrap(),
                    expected,
                    "trial {trial}, σ = {s:?}, Q̂ = {q}"
                );
                checked += 1;
            }
        }
        decided += with_bounds.solve_counts().decided_by_bounds;
    }
    assert!(
        checked == 700 && decided > 300,
        "{decided} of {checked} decided by the bounds"
    );
}

/// The exact cone's Q along the paper's bulb trajectories and random smooth ones: bit for
/// bit the full scan's, with the critical sample, and nearly every sample skipped on the LP
/// bounds.
#[test]
fn exact_cone_q_skips_samples_and_equals_the_full_scan() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let tasks = bulb_and_random_tasks(&mut rng, 3, 2.0, 200);
    let grasps = [bulb_grasp_a(), bulb_grasp_b()];
    let (mut skipped, mut samples) = (0, 0);
    for (gi, g) in grasps.iter().enumerate() {
        let mut fast = GraspEvaluator::new(g, &exact(false)).unwrap();
        let mut full = GraspEvaluator::new(g, &exact(true)).unwrap();
        let mut grasp_samples = 0;
        for t in &tasks {
            let what = format!("grasp {gi}, task {}", t.name());
            assert_same(&fast.quality(t).unwrap(), &full.quality(t).unwrap(), &what);
            grasp_samples += t.samples().len();
        }
        // Every sample is solved or skipped (on the LP bounds, the upper one at every sample:
        // no constants of SigmaBound).
        let c = fast.solve_counts();
        assert_eq!(c.solves + c.skipped, grasp_samples, "grasp {gi}");
        assert!(c.bound_solves > grasp_samples, "grasp {gi}");
        assert_eq!(full.solve_counts().skipped, 0);
        skipped += c.skipped;
        samples += grasp_samples;
    }
    assert!(
        skipped * 10 > samples * 9,
        "only {skipped} of {samples} samples skipped"
    );
}

/// A grasp not in force closure is scanned in full: "cannot hold" names the same first
/// failing sample.
#[test]
fn exact_cone_without_force_closure_reports_the_same_first_failing_sample() {
    // Three frictionless contacts on the bulb's sphere cannot resist every wrench.
    let g: Vec<GraspContact> = bulb_grasp_a()
        .into_iter()
        .map(|c| GraspContact::new(c.position, c.inward_normal.into_inner(), 0.0, 10.0).unwrap())
        .collect();
    let t = bulb_task(1.0);
    let mut fast = GraspEvaluator::new(&g, &exact(false)).unwrap();
    let mut full = GraspEvaluator::new(&g, &exact(true)).unwrap();
    let (a, b) = (fast.quality(&t).unwrap(), full.quality(&t).unwrap());
    assert!(matches!(a, Quality::CannotHold { .. }), "{a:?}");
    assert_eq!(a, b);
    assert_eq!(fast.solve_counts().skipped, 0);
}

/// Algorithm 3 with the exact cone finds the optimum of the full scan of every candidate.
#[test]
fn exact_cone_algorithm_3_finds_the_full_scans_optimum() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut grasps = vec![bulb_grasp_a(), bulb_grasp_b()];
    for _ in 0..4 {
        grasps.push(random_grasp(&mut rng, 4));
    }
    let t = bulb_task(1.0).map_wrenches(|w| w * 0.2);
    let best = grasps
        .iter()
        .enumerate()
        .filter_map(|(i, g)| {
            GraspEvaluator::new(g, &exact(true))
                .unwrap()
                .quality(&t)
                .unwrap()
                .value()
                .map(|q| (i, q))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        .expect("some grasp holds the task");
    let report = grasplan::quality::optimal_grasp(&grasps, &exact(false), &t).unwrap();
    let o = report.optimum.unwrap();
    assert_eq!((o.index, o.q.to_bits()), (best.0, best.1.to_bits()));
}

/// σ of every sample to a tolerance ([`GraspEvaluator::sigmas_within`]): with the exact cone
/// each value is within half the tolerance of the interior-point solve, and a sample is
/// `None` exactly where that solve cannot equilibrate it; most samples are answered by the
/// LP bracket alone. With tolerance 0 the values are the solves', and the LP models give
/// their own warm scan, bit for bit.
#[test]
fn sigmas_within_a_tolerance_are_that_close_to_the_exact_solves() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let tasks = bulb_and_random_tasks(&mut rng, 2, 3.0, 120);
    let tol = 1e-4;
    let mut grasps = vec![bulb_grasp_a(), bulb_grasp_b()];
    for m in [2, 3, 4] {
        grasps.push(random_grasp(&mut rng, m));
    }
    let (mut samples, mut by_bracket, mut none, mut near) = (0, 0, 0, 0);
    for (gi, g) in grasps.iter().enumerate() {
        let mut ev = GraspEvaluator::new(g, &exact(false)).unwrap();
        let mut reference = GraspEvaluator::new(g, &exact(false)).unwrap();
        let mut lp = GraspEvaluator::new(g, &linear()).unwrap();
        let mut lp_scan = GraspEvaluator::new(g, &linear()).unwrap();
        for t in &tasks {
            let what = format!("grasp {gi}, task {}", t.name());
            let before = ev.solve_counts();
            let approx = ev.sigmas_within(t.samples(), tol).unwrap();
            let after = ev.solve_counts();
            by_bracket += after.decided_by_bounds - before.decided_by_bounds;
            let exact_ones = reference.sigmas_within(t.samples(), 0.0).unwrap();
            assert_eq!(approx.len(), t.samples().len(), "{what}");
            for (k, (a, s)) in approx.iter().zip(t.samples()).enumerate() {
                let e = reference.sigma_cold(&s.wrench).unwrap().sigma();
                assert_eq!(
                    exact_ones[k], e,
                    "{what}, sample {k}: tolerance 0 is the solve"
                );
                match (a, e) {
                    (Some(a), Some(e)) => {
                        assert!(
                            (a - e).abs() <= 0.5 * tol + 1e-8,
                            "{what}, k {k}: {a} vs {e}"
                        );
                        near += usize::from((a - e).abs() > 1e-7);
                    }
                    (None, None) => none += 1,
                    _ => panic!("{what}, sample {k}: {a:?} vs the solve's {e:?}"),
                }
            }
            samples += approx.len();
            // The LP model: its warm scan, bit for bit.
            let lp_sigmas = lp.sigmas_within(t.samples(), tol).unwrap();
            let mut scan = Vec::new();
            for (k, s) in t.samples().iter().enumerate() {
                let r = if k == 0 {
                    lp_scan.sigma_cold(&s.wrench)
                } else {
                    lp_scan.sigma_warm(&s.wrench)
                };
                scan.push(r.unwrap().sigma());
            }
            assert_eq!(lp_sigmas, scan, "{what}: the LP model's σ");
        }
    }
    // A wrench polytope's vertices get the interior-point solve, whatever the tolerance.
    for g in &grasps {
        let t = bottle_task(true);
        let mut ev = GraspEvaluator::new(g, &exact(false)).unwrap();
        let solves: Vec<Option<f64>> = t
            .samples()
            .iter()
            .map(|s| ev.sigma_cold(&s.wrench).unwrap().sigma())
            .collect();
        assert_eq!(ev.sigmas_within(t.samples(), tol).unwrap(), solves);
    }
    // Not vacuous: most samples come from the bracket, many of them not at the exact value,
    // and some samples cannot be equilibrated.
    assert!(
        by_bracket * 10 > samples * 8,
        "{by_bracket} of {samples} from the bracket"
    );
    assert!(
        near > samples / 4 && none > 0,
        "{near} approximate, {none} infeasible"
    );
}

//! Warm starts along a task (the paper's Proposition 5): the warm start gives the cold
//! start's σ at every step (`WARM_TOL` relative), needs no pivot when the previous
//! basis stays primal feasible, and follows a task out of the cone and back.

mod lp_support;
mod quality_fixtures;

use std::f64::consts::PI;

use grasplan::lp::{SigmaOutcome, SigmaProblem, SigmaSolver, SimplexSettings, Wrench};
use lp_support::*;
use nalgebra::Matrix6xX;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The bulb's task a (`examples/bulb.toml`, N and N·mm) at its 500 samples.
fn bulb_task_a() -> Vec<Wrench> {
    quality_fixtures::bulb_task(1.0)
        .samples()
        .iter()
        .map(|s| s.wrench)
        .collect()
}

fn assert_same(cold: SigmaOutcome, warm: SigmaOutcome, ctx: &str) {
    match (cold, warm) {
        (SigmaOutcome::Optimal { sigma: c }, SigmaOutcome::Optimal { sigma: w }) => {
            assert!(rel_err(c, w) <= WARM_TOL, "{ctx}: cold {c}, warm {w}")
        }
        (c, w) => assert_eq!(c, w, "{ctx}"),
    }
}

#[test]
fn warm_start_matches_cold_start_along_the_bulb_trajectory_on_random_grasps() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x3a51_0001);
    let bulb = bulb_task_a();
    let (mut steps, mut zero, mut feasible_grasps) = (0usize, 0usize, 0usize);
    for _ in 0..200 {
        let m = rng.random_range(3..=5);
        let mu = rng.random_range(0.1..0.8);
        let g = sphere_grasp(&mut rng, m, 10, mu, 20.0);
        let p = g.problem();
        let mut cold = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
        let mut warm = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
        let mut all_feasible = true;
        for (k, w) in bulb.iter().enumerate() {
            let b = -w;
            let c = cold.solve_cold(&b).unwrap();
            let w = warm.solve_warm(&b).unwrap();
            assert_same(c, w, &format!("step {k}"));
            all_feasible &= !c.is_infeasible();
            steps += 1;
            zero += warm.stats().warm_zero_pivot as usize;
        }
        feasible_grasps += all_feasible as usize;
    }
    eprintln!("bulb: {zero}/{steps} zero-pivot warm steps, {feasible_grasps}/200 grasps feasible throughout");
    // Smooth tasks: most steps reuse the basis.
    assert!(zero * 10 >= steps * 8, "{zero}/{steps}");
}

#[test]
fn a_tiny_change_of_b_needs_no_pivot() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x3a51_0002);
    let mut checked = 0;
    for _ in 0..500 {
        let g = sphere_grasp(&mut rng, 4, 8, 0.5, 1.0);
        let p = g.problem();
        let mut s = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
        let b = rhs_family(&mut rng, &g, 1)[0];
        let SigmaOutcome::Optimal { sigma } = s.solve_cold(&b).unwrap() else {
            continue;
        };
        // Stay inside the region of this basis: perturb along a basic generator.
        let lambda = s.lambda().unwrap();
        let Some(j) = (0..lambda.len()).max_by(|&a, &c| lambda[a].total_cmp(&lambda[c])) else {
            continue;
        };
        if lambda[j] <= 1e-6 * sigma.max(1.0) {
            continue;
        }
        let mut b2 = b;
        for i in 0..6 {
            b2[i] += 1e-9 * lambda[j] * p.columns()[(i, j)];
        }
        let w = s.solve_warm(&b2).unwrap();
        assert!(s.stats().warm_zero_pivot, "pivots {}", s.stats().pivots);
        let c = SigmaSolver::new(&p, SimplexSettings::default())
            .unwrap()
            .solve_cold(&b2)
            .unwrap();
        assert_same(c, w, "perturbed");
        checked += 1;
    }
    assert!(checked >= 300, "{checked}");
}

/// One contact at the origin, normal z, 8 edges, one of them along +x: b = [x, 0, 1] is
/// feasible (σ = 1) exactly when |x| ≤ μ.
#[test]
fn a_task_leaving_the_cone_is_infeasible_exactly_there_and_recovers() {
    let mu = 0.3;
    let l = 8;
    let mut cols = Vec::new();
    for h in 0..l {
        let th = 2.0 * PI * h as f64 / l as f64;
        cols.extend_from_slice(&[mu * th.cos(), mu * th.sin(), 1.0, 0.0, 0.0, 0.0]);
    }
    let p = SigmaProblem::with_unit_weights(Matrix6xX::from_column_slice(&cols), vec![0; l], 1)
        .unwrap();
    let mut warm = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
    let mut cold = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
    let (mut infeasible, mut zero) = (0, 0);
    let steps = 400;
    for k in 0..=steps {
        // x goes 0 → 2μ → 0 → −2μ → 0.
        let x = 2.0 * mu * (2.0 * PI * k as f64 / steps as f64).sin() + 1e-3;
        let b = Wrench::from_column_slice(&[x, 0.0, 1.0, 0.0, 0.0, 0.0]);
        let w = warm.solve_warm(&b).unwrap();
        let c = cold.solve_cold(&b).unwrap();
        assert_same(c, w, &format!("x = {x}"));
        if (x.abs() - mu).abs() < 1e-6 {
            continue; // on the boundary: either verdict is within tolerance
        }
        if x.abs() > mu {
            assert_eq!(w, SigmaOutcome::Infeasible, "x = {x}");
            infeasible += 1;
            let z = warm.infeasibility_certificate().unwrap();
            assert!(b.dot(&z) > 0.0);
        } else {
            let sigma = w.sigma().unwrap_or_else(|| panic!("x = {x}: {w:?}"));
            assert!((sigma - 1.0).abs() <= 1e-12, "x = {x}: {sigma}");
            zero += warm.stats().warm_zero_pivot as usize;
        }
    }
    eprintln!("cone exit: {infeasible} infeasible steps, {zero} zero-pivot feasible steps");
    assert!(infeasible > 50);
}

#[test]
fn warm_start_after_an_infeasible_step_on_random_grasps_matches_cold_start() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x3a51_0003);
    let mut flips = 0;
    for _ in 0..300 {
        let m = rng.random_range(2..=4);
        let mu = rng.random_range(0.0..0.6);
        let g = sphere_grasp(&mut rng, m, 6, mu, 1.0);
        let p = g.problem();
        let mut warm = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
        let mut cold = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
        // A closed loop through random wrenches, some outside the cone.
        let anchors = rhs_family(&mut rng, &g, 4);
        let mut last = None;
        for k in 0..200 {
            let t = k as f64 / 50.0;
            let (i, f) = (t.floor() as usize % 4, t.fract());
            let b = anchors[i] * (1.0 - f) + anchors[(i + 1) % 4] * f;
            let w = warm.solve_warm(&b).unwrap();
            let c = cold.solve_cold(&b).unwrap();
            if c != w && (c.is_infeasible() || w.is_infeasible()) {
                // At the tolerance boundary both verdicts must be certified.
                if c.is_infeasible() {
                    certify_infeasible(&p, &b, &cold, g.length).unwrap();
                    certify_optimal(&p, &b, &warm, g.length).unwrap();
                } else {
                    certify_optimal(&p, &b, &cold, g.length).unwrap();
                    certify_infeasible(&p, &b, &warm, g.length).unwrap();
                }
            } else {
                assert_same(c, w, &format!("k = {k}"));
            }
            if last.is_some_and(|l: bool| l != w.is_infeasible()) {
                flips += 1;
            }
            last = Some(w.is_infeasible());
        }
    }
    eprintln!("{flips} feasibility changes along the loops");
    assert!(flips > 100);
}

#[test]
fn a_reused_workspace_gives_the_same_answers_as_a_fresh_one() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x3a51_0004);
    let first = sphere_grasp(&mut rng, 5, 10, 0.4, 1.0).problem();
    let mut reused = SigmaSolver::new(&first, SimplexSettings::default()).unwrap();
    for _ in 0..200 {
        let m = rng.random_range(1..=5);
        let g = sphere_grasp(&mut rng, m, 6, 0.3, 1.0);
        let p = g.problem();
        reused.set_problem(&p);
        let mut fresh = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
        for b in rhs_family(&mut rng, &g, 5) {
            assert_eq!(
                reused.solve_warm(&b).unwrap(),
                fresh.solve_warm(&b).unwrap()
            );
        }
    }
}

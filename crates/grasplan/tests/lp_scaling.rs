//! Invariances and settings of the σ_min LP:
//! - a change of length unit (m ↔ mm: moment rows × 1000) leaves σ unchanged to 1e-9
//!   relative and the feasibility verdict unchanged;
//! - σ is positively homogeneous in b;
//! - rounding noise in the moments of forces through the origin changes nothing;
//! - refactorising after every pivot, or Bland's rule from the first pivot, gives the same
//!   σ (1e-9 relative); an exhausted iteration budget is an outcome, not a panic.

mod lp_support;

use grasplan::lp::{SigmaOutcome, SigmaProblem, SigmaSolver, SimplexSettings, Wrench};
use lp_support::*;
use nalgebra::Matrix6xX;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const INVARIANCE_TOL: f64 = 1e-9;

fn scale_moments(p: &SigmaProblem, k: f64) -> SigmaProblem {
    let mut cols = p.columns().clone();
    for j in 0..cols.ncols() {
        for i in 3..6 {
            cols[(i, j)] *= k;
        }
    }
    SigmaProblem::new(
        cols,
        p.groups().to_vec(),
        p.weights().to_vec(),
        p.num_groups(),
    )
    .unwrap()
}

fn scale_b(b: &Wrench, k: f64) -> Wrench {
    let mut b = *b;
    for i in 3..6 {
        b[i] *= k;
    }
    b
}

fn same(a: SigmaOutcome, b: SigmaOutcome, tol: f64) -> bool {
    match (a, b) {
        (SigmaOutcome::Optimal { sigma: x }, SigmaOutcome::Optimal { sigma: y }) => {
            (x - y).abs() <= tol * x.abs().max(y.abs()).max(1e-300)
        }
        (x, y) => x == y,
    }
}

#[test]
fn converting_lengths_between_m_and_mm_leaves_sigma_unchanged() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5ca1_0001);
    let (mut cases, mut boundary, mut optimal, mut infeasible) = (0, 0, 0, 0);
    for _ in 0..1500 {
        let m = rng.random_range(1..=5);
        let l = rng.random_range(1..=10);
        let mu = if rng.random_bool(0.2) {
            0.0
        } else {
            rng.random_range(0.05..1.0)
        };
        let g = sphere_grasp(&mut rng, m, l, mu, 0.02); // metres
        let p_m = g.problem();
        let p_mm = scale_moments(&p_m, 1000.0);
        let mut s_m = SigmaSolver::new(&p_m, SimplexSettings::default()).unwrap();
        let mut s_mm = SigmaSolver::new(&p_mm, SimplexSettings::default()).unwrap();
        for b in rhs_family(&mut rng, &g, 10) {
            let b_mm = scale_b(&b, 1000.0);
            let (o_m, o_mm) = (s_m.solve_warm(&b).unwrap(), s_mm.solve_warm(&b_mm).unwrap());
            let (c_m, c_mm) = (s_m.solve_cold(&b).unwrap(), s_mm.solve_cold(&b_mm).unwrap());
            cases += 1;
            if same(c_m, c_mm, INVARIANCE_TOL) && same(o_m, o_mm, INVARIANCE_TOL) {
                optimal += c_m.sigma().is_some() as usize;
                infeasible += c_m.is_infeasible() as usize;
                continue;
            }
            // A different verdict is only acceptable on the cone boundary, certified on
            // both sides.
            boundary += 1;
            assert!(
                c_m.is_infeasible() != c_mm.is_infeasible(),
                "{c_m:?} vs {c_mm:?}"
            );
            let (inf, inf_b, inf_s, inf_len, opt, opt_b, opt_s, opt_len) = if c_m.is_infeasible() {
                (&p_m, &b, &s_m, 0.02, &p_mm, &b_mm, &s_mm, 20.0)
            } else {
                (&p_mm, &b_mm, &s_mm, 20.0, &p_m, &b, &s_m, 0.02)
            };
            certify_infeasible(inf, inf_b, inf_s, inf_len).unwrap();
            certify_optimal(opt, opt_b, opt_s, opt_len).unwrap();
        }
    }
    eprintln!(
        "m vs mm: {cases} cases ({optimal} optimal, {infeasible} infeasible), {boundary} \
         boundary cases decided by certificate"
    );
    assert!(boundary * 1000 <= cases);
    // Both verdicts were compared.
    assert!(optimal * 3 >= cases && infeasible * 10 >= cases);
}

#[test]
fn sigma_is_positively_homogeneous_in_b() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5ca1_0002);
    let mut s_checked = 0;
    for _ in 0..500 {
        let g = sphere_grasp(&mut rng, 4, 8, 0.3, 1.0);
        let p = g.problem();
        let mut s = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
        for b in rhs_family(&mut rng, &g, 4) {
            let base = s.solve_cold(&b).unwrap();
            for k in [1e-8, 0.37, 3.0, 1e7] {
                let scaled = s.solve_cold(&(b * k)).unwrap();
                match (base, scaled) {
                    (SigmaOutcome::Optimal { sigma: x }, SigmaOutcome::Optimal { sigma: y }) => {
                        assert!(
                            (y - k * x).abs() <= 1e-12 * (k * x).max(1e-300),
                            "{k}: {x} {y}"
                        );
                        s_checked += 1;
                    }
                    (x, y) => assert_eq!(x, y),
                }
            }
        }
    }
    assert!(s_checked > 1000);
}

#[test]
fn rounding_noise_in_the_moments_of_forces_through_the_origin_changes_nothing() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5ca1_0003);
    for _ in 0..500 {
        // Frictionless contacts on a sphere: every normal passes through the centre, so
        // every moment is exactly zero and no torque can be resisted.
        let m = rng.random_range(2..=6);
        let g = sphere_grasp(&mut rng, m, 1, 0.0, 20.0);
        let clean = g.problem();
        let n = clean.num_columns();
        let mut cols = clean.columns().clone();
        for j in 0..n {
            let f = cols.fixed_view::<3, 1>(0, j).norm();
            for i in 3..6 {
                cols[(i, j)] += 1e-16 * 20.0 * f * rng.random_range(-4.0..4.0);
            }
        }
        let noisy = SigmaProblem::new(
            cols,
            clean.groups().to_vec(),
            clean.weights().to_vec(),
            clean.num_groups(),
        )
        .unwrap();
        let mut sc = SigmaSolver::new(&clean, SimplexSettings::default()).unwrap();
        let mut sn = SigmaSolver::new(&noisy, SimplexSettings::default()).unwrap();
        for mut b in rhs_family(&mut rng, &g, 5) {
            let oc = sc.solve_cold(&b).unwrap();
            // The same b with noise in its (zero) moment.
            for i in 3..6 {
                if b[i] == 0.0 {
                    b[i] = 1e-16 * 20.0 * b.fixed_rows::<3>(0).norm() * rng.random_range(-4.0..4.0);
                }
            }
            let on = sn.solve_cold(&b).unwrap();
            assert!(same(oc, on, INVARIANCE_TOL), "clean {oc:?} noisy {on:?}");
        }
    }
}

#[test]
fn refactorising_every_pivot_or_bland_from_the_start_gives_the_same_sigma() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5ca1_0004);
    let every = SimplexSettings {
        refactor_period: 1,
        ..SimplexSettings::default()
    };
    let bland = SimplexSettings {
        bland_after_degenerate: 1,
        ..SimplexSettings::default()
    };
    let (mut refactored, mut optimal) = (0, 0);
    for _ in 0..800 {
        let m = rng.random_range(1..=5);
        let g = sphere_grasp(&mut rng, m, 10, 0.4, 1.0);
        let p = g.problem();
        let mut base = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
        let mut s1 = SigmaSolver::new(&p, every).unwrap();
        let mut s2 = SigmaSolver::new(&p, bland).unwrap();
        for b in rhs_family(&mut rng, &g, 10) {
            let o = base.solve_warm(&b).unwrap();
            let o1 = s1.solve_warm(&b).unwrap();
            let o2 = s2.solve_cold(&b).unwrap();
            assert!(
                same(o, o1, INVARIANCE_TOL),
                "{o:?} vs refactor-every-pivot {o1:?}"
            );
            assert!(same(o, o2, INVARIANCE_TOL), "{o:?} vs Bland {o2:?}");
            if s1.stats().pivots > 0 {
                assert!(s1.stats().refactorisations >= s1.stats().pivots);
                refactored += 1;
            }
            optimal += o.sigma().is_some() as usize;
        }
    }
    // The settings were exercised: warm solves that pivoted (and refactorised at each
    // pivot), and optimal outcomes whose σ's were compared, in a quarter of the cases each.
    eprintln!("{refactored} of 8000 warm solves pivoted, {optimal} optimal");
    assert!(refactored >= 2000, "{refactored} warm solves pivoted");
    assert!(optimal >= 2000, "{optimal} optimal cases");
}

#[test]
fn an_exhausted_iteration_budget_is_an_outcome() {
    let cols = Matrix6xX::from_fn(12, |i, j| {
        ((i * 7 + j * 3) % 5) as f64 - 2.0 + (i == j % 6) as i32 as f64 * 6.0
    });
    let p = SigmaProblem::with_unit_weights(cols, (0..12).map(|j| j % 3).collect(), 3).unwrap();
    let settings = SimplexSettings {
        max_iterations: 1,
        ..SimplexSettings::default()
    };
    let mut s = SigmaSolver::new(&p, settings).unwrap();
    let b = Wrench::from_column_slice(&[1.0, 2.0, 3.0, 0.5, -0.5, 1.0]);
    assert_eq!(s.solve_cold(&b).unwrap(), SigmaOutcome::IterationLimit);
    assert!(s.stats().restarted);
    assert_eq!(s.sigma(), None);
    assert_eq!(s.lambda(), None);
    // The default budget solves it.
    let mut s = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
    assert!(!matches!(
        s.solve_cold(&b).unwrap(),
        SigmaOutcome::IterationLimit
    ));
}

//! σ_min agrees with clarabel on 100,000+ seeded random problems and right-hand sides.
//!
//! Agreement: σ to 1e-8 relative to σ and the same feasibility verdict. Where
//! clarabel's status is inaccurate or (at the tolerance boundary) disagrees, the case is
//! decided by our own certificate (primal feasibility + dual feasibility + zero gap, or a
//! Farkas ray) and counted. Warm starts (chained along each problem's right-hand sides)
//! agree with cold starts to 2e-10 relative (`WARM_TOL`). Each test asserts that its cases cover both
//! verdicts and small σ's (right-hand sides scaled by 1e-6).

mod lp_support;

use lp_support::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const RHS_PER_PROBLEM: usize = 25;

fn scale(rng: &mut ChaCha8Rng) -> f64 {
    [1e-2, 1.0, 20.0, 1e3][rng.random_range(0..4)]
}

#[test]
fn sphere_grasps_with_friction_agree_with_clarabel() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5151_0001);
    let mut t = Tally::default();
    for _ in 0..1200 {
        let m = rng.random_range(2..=5);
        let l = rng.random_range(3..=10);
        let mu = rng.random_range(0.05..1.0);
        let radius = scale(&mut rng);
        let g = sphere_grasp(&mut rng, m, l, mu, radius);
        let rhs = rhs_family(&mut rng, &g, RHS_PER_PROBLEM);
        compare(&g, &rhs, &mut t);
    }
    report("sphere", &t);
}

#[test]
fn frictionless_and_single_contact_grasps_agree_with_clarabel() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5151_0002);
    let mut t = Tally::default();
    for k in 0..1000 {
        let radius = scale(&mut rng);
        let g = if k % 2 == 0 {
            // μ = 0: one normal generator per contact, or l repeated copies.
            let m = rng.random_range(1..=7);
            let l = if rng.random_bool(0.5) { 1 } else { 3 };
            sphere_grasp(&mut rng, m, l, 0.0, radius)
        } else {
            let l = rng.random_range(1..=10);
            let mu = rng.random_range(0.0..1.0);
            sphere_grasp(&mut rng, 1, l, mu, radius)
        };
        let rhs = rhs_family(&mut rng, &g, RHS_PER_PROBLEM);
        compare(&g, &rhs, &mut t);
    }
    report("frictionless/single", &t);
}

#[test]
fn contacts_on_a_line_agree_with_clarabel() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5151_0003);
    let mut t = Tally::default();
    for _ in 0..1000 {
        let m = rng.random_range(2..=4);
        let l = rng.random_range(1..=8);
        let mu = if rng.random_bool(0.3) {
            0.0
        } else {
            rng.random_range(0.05..1.0)
        };
        let radius = scale(&mut rng);
        let g = line_grasp(&mut rng, m, l, mu, radius);
        let rhs = rhs_family(&mut rng, &g, RHS_PER_PROBLEM);
        compare(&g, &rhs, &mut t);
    }
    report("line", &t);
}

#[test]
fn repeated_zero_and_parallel_generators_agree_with_clarabel() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5151_0004);
    let mut t = Tally::default();
    for _ in 0..1000 {
        let length = scale(&mut rng);
        let g = degenerate_columns(&mut rng, length);
        let rhs = rhs_family(&mut rng, &g, RHS_PER_PROBLEM);
        compare(&g, &rhs, &mut t);
    }
    report("degenerate columns", &t);
}

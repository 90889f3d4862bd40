//! σ_min LP kernels on the paper's bulb task (Example 1): 4 contacts × 10 edges, μ = 0.2,
//! f^U = 10 N, contacts on a 20 mm sphere, units N and N·mm, b = −w_ext(t_k) at K = 500
//! samples over the 5 s period.
//!
//! Run: `cargo bench -p grasplan --bench lp`.
//!
//! Figures (criterion medians; 2-core machine shared with other builds at load average
//! 4–8, default x86-64 target without AVX; ranges over runs):
//!
//! | bench                      | median        | target   | before → after `perf-lp` |
//! |----------------------------|---------------|----------|--------------------------|
//! | `lp/warm_zero_pivot`       | 42–73 ns      | ≤ 0.1 µs | 30.1 → 24.8 ns           |
//! | `lp/warm_along_trajectory` | 62–105 ns     |          | 44.6 → 38.6 ns           |
//! | `lp/cold`                  | 2.9–4.8 µs    | ≤ 3 µs   | 2.40 → 2.61 µs (noise)   |
//! | `lp/q_over_500_warm`       | 29–62 µs      | ≤ 30 µs  | 24.2 → 18.5 µs           |
//!
//! The last column: three alternating base/new runs back to back at load 2.7–2.8, median of
//! the criterion medians. CPU time (task-clock, best of five) of a cold solve is unchanged
//! within noise (2.54 → 2.60 µs over all 500 samples; 2.64 → 2.55 µs on sample 179); of a
//! zero-pivot warm solve 26.4 → 20.0 ns.
//!
//! Trajectory statistics (printed by the bench): Q = 0.884321 for this tetrahedral grasp,
//! 483 of 500 warm steps need no pivot, 26 pivots in all; a cold start takes 9 pivots. (The
//! timings above were measured with moments of cos(sin(sin(1.2πt))) where the scene has
//! cos(sin(1.2πt)); the task now comes from `examples/bulb.toml`, with the same pivots and
//! Q = 0.884322 before.)

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::lp::{SigmaProblem, SigmaSolver, SimplexSettings, Wrench};
use nalgebra::{Matrix6xX, Vector3};

#[path = "../tests/quality_fixtures/mod.rs"]
mod quality_fixtures;

const K: usize = 500;

/// b = −w_ext(t_k) of the bulb's task a, as `examples/bulb.toml` defines it (N, N·mm).
fn trajectory() -> Vec<Wrench> {
    let samples = quality_fixtures::bulb_task(1.0).samples().to_vec();
    assert_eq!(samples.len(), K);
    samples.iter().map(|s| -s.wrench).collect()
}

/// Four contacts on a 20 mm sphere (tetrahedral directions), inward normals, 10-edge
/// cones s = f^U [n + μ (cos θ o + sin θ t)], wrench [s; r × s].
fn grasp() -> SigmaProblem {
    let (radius, mu, fu, l) = (20.0, 0.2, 10.0, 10);
    let dirs = [
        Vector3::new(1.0, 1.0, 1.0),
        Vector3::new(1.0, -1.0, -1.0),
        Vector3::new(-1.0, 1.0, -1.0),
        Vector3::new(-1.0, -1.0, 1.0),
    ];
    let mut cols = Vec::new();
    for d in dirs {
        let d = d.normalize();
        let r = d * radius;
        let n = -d;
        let o = n.cross(&Vector3::z()).normalize();
        let t = n.cross(&o);
        for h in 0..l {
            let th = 2.0 * PI * h as f64 / l as f64;
            let s = fu * (n + mu * (th.cos() * o + th.sin() * t));
            let m = r.cross(&s);
            cols.extend_from_slice(&[s.x, s.y, s.z, m.x, m.y, m.z]);
        }
    }
    SigmaProblem::with_uniform_groups(Matrix6xX::from_column_slice(&cols), l).unwrap()
}

fn bench(c: &mut Criterion) {
    let p = grasp();
    let traj = trajectory();
    let mut s = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();

    // One pass to report the trajectory's statistics.
    let (mut zero, mut pivots, mut refac, mut q) = (0usize, 0usize, 0usize, 0.0f64);
    for b in &traj {
        let sigma = s
            .solve_warm(b)
            .unwrap()
            .sigma()
            .expect("bulb task is feasible");
        q = q.max(sigma);
        zero += s.stats().warm_zero_pivot as usize;
        pivots += s.stats().pivots;
        refac += s.stats().refactorisations;
    }
    eprintln!(
        "bulb trajectory: Q = {q:.6}, {zero}/{K} zero-pivot warm steps, {pivots} pivots, \
         {refac} refactorisations"
    );
    let cold_pivots: usize = traj
        .iter()
        .map(|b| {
            s.solve_cold(b).unwrap();
            s.stats().pivots
        })
        .sum();
    eprintln!(
        "cold starts: {:.1} pivots on average",
        cold_pivots as f64 / K as f64
    );

    let mut g = c.benchmark_group("lp");
    let mut k = 0usize;
    g.bench_function("warm_along_trajectory", |bch| {
        bch.iter(|| {
            k = (k + 1) % K;
            black_box(s.solve_warm(black_box(&traj[k])).unwrap())
        })
    });
    let b0 = traj[0];
    s.solve_cold(&b0).unwrap();
    g.bench_function("warm_zero_pivot", |bch| {
        bch.iter(|| black_box(s.solve_warm(black_box(&b0)).unwrap()))
    });
    g.bench_function("cold", |bch| {
        bch.iter(|| {
            k = (k + 1) % K;
            black_box(s.solve_cold(black_box(&traj[k])).unwrap())
        })
    });
    g.bench_function("q_over_500_warm", |bch| {
        bch.iter(|| {
            let mut q = s.solve_cold(&traj[0]).unwrap().sigma().unwrap();
            for b in &traj[1..] {
                q = q.max(s.solve_warm(b).unwrap().sigma().unwrap());
            }
            black_box(q)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

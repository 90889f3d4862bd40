//! Quality kernels on the bulb of Example 1 (paper settings: l = 10, K = 500).
//!
//! `cargo bench -p grasplan --bench quality`
//!
//! Figures (criterion medians over four runs; 2 cores shared with other builds, load
//! average 4–8, so they spread by 2×; 2026-12-12):
//! - `q_bulb_k500_warm`: 52–108 µs per Q over K = 500 (1 cold + 499 warm solves, 460 of
//!   them with zero pivots, 46 pivots in all); target ≤ 30 µs. 78 µs at load 8.4.
//!   Before/after the `perf-lp` changes (pairwise β dot product, inlined b loading,
//!   one-pass residual, cheaper refactorisation), run back to back at load 2.3–3.2 (three
//!   alternating runs, medians of the criterion medians): 36.7 → 30.7 µs (ranges 32.7–37.7
//!   → 26.8–31.5 µs). CPU time per Q (task-clock, best of five, same load): 29.8–30.9 →
//!   26.5 µs. Of a Q, the 460 zero-pivot steps took ~12 µs (now ~9 µs), the 39 one-pivot
//!   warm steps ~12 µs, the cold start at k = 0 ~2.5 µs, one periodic refactorisation the
//!   rest.
//! - `q_bulb_k500` (evaluator built per call): 54–129 µs.
//! - `sigma_cold_bulb`: 4.6–12 µs per cold σ_min (m = 4, l = 10); 7.1 µs at load 8.4.
//! - `algorithm3/bulb_176_w_a`: 1.6–4.5 ms (27 evaluations started, 25 stopped early,
//!   149 pruned by Step 4); `bulb_176_w_b`: 16–20 ms (25 started, 12 stopped early,
//!   151 pruned).
//! - `exact_cone` (2026-12-17, a noisy machine: the same solves took about half as long an
//!   hour earlier; `-- exact_cone --warm-up-time 1 --measurement-time 4`):
//!   `sigma_cold_bulb` 292 µs per interior-point solve (sample 179 of task a);
//!   `q_bulb_k500_from_bounds` 1.18 ms per Q along task a (its pyramids built per call);
//!   `q_bulb_k500_every_sample` 116 ms (500 interior-point solves).
//!   The next day (noisier still: 594 µs, 2.74 ms and 299 ms for the same three):
//!   `sigmas_bulb_k500_within_1e-4` 4.98 ms, σ of all 500 samples from the LP bracket of
//!   128 edges (the σ plot's curve), 60 times faster than solving every sample.

#[path = "../tests/quality_fixtures/mod.rs"]
mod quality_fixtures;

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::contact::{ContactModel, GraspContact};
use grasplan::geometry::Point3;
use grasplan::quality::{optimal_grasp, q, GraspEvaluator, QualitySettings};
use nalgebra::{Rotation3, Vector3};
use quality_fixtures::*;
use std::hint::black_box;

/// A bulb-like candidate set: Ĝᵃ and Ĝᵇ rotated about the sphere's centre by a grid of
/// angles (176 candidates, the size of the paper's feasible set).
fn candidates() -> Vec<Vec<GraspContact>> {
    let mut out = Vec::new();
    for (i, base) in [bulb_grasp_a(), bulb_grasp_b()].iter().enumerate() {
        for a in 0..88 {
            let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), a as f64 * 0.0714)
                * Rotation3::from_axis_angle(
                    &Vector3::x_axis(),
                    (a % 11) as f64 * 0.05 * (i as f64 + 1.0),
                );
            out.push(
                base.iter()
                    .map(|c| {
                        let mut g = GraspContact::new(
                            Point3::from(rot * c.position.coords),
                            rot * c.inward_normal.into_inner(),
                            c.mu,
                            c.f_max,
                        )
                        .unwrap();
                        if let Some((o, t)) = c.tangent {
                            g = g.with_tangents(rot * o, rot * t).unwrap();
                        }
                        g
                    })
                    .collect(),
            );
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    let s = paper_settings();
    let ga = bulb_grasp_a();
    let wa = bulb_task(1.0);
    let wb = bulb_task(-1.0);
    let mut ev = GraspEvaluator::new(&ga, &s).unwrap();
    c.bench_function("q_bulb_k500_warm (evaluator reused)", |b| {
        b.iter(|| black_box(ev.quality(black_box(&wa)).unwrap()))
    });
    c.bench_function("q_bulb_k500 (with setup)", |b| {
        b.iter(|| black_box(q(black_box(&ga), &s, &wa).unwrap()))
    });
    let w = wa.samples()[179].wrench;
    c.bench_function("sigma_cold_bulb", |b| {
        b.iter(|| black_box(ev.sigma_cold(black_box(&w)).unwrap()))
    });
    let set = candidates();
    let mut group = c.benchmark_group("algorithm3");
    group.sample_size(10);
    group.bench_function("bulb_176_w_a", |b| {
        b.iter(|| black_box(optimal_grasp(&set, &s, &wa).unwrap()))
    });
    group.bench_function("bulb_176_w_b", |b| {
        b.iter(|| black_box(optimal_grasp(&set, &s, &wb).unwrap()))
    });
    group.finish();

    // The exact cone: one interior-point solve, and Q along task a from the LP bounds (the
    // evaluator, and so its pyramids, built per call) against the scan of every sample.
    let exact = QualitySettings {
        model: ContactModel::ExactCone,
        ..s
    };
    let recorded = QualitySettings {
        record_sigmas: true,
        ..exact
    };
    let mut group = c.benchmark_group("exact_cone");
    group.sample_size(10);
    let mut ev = GraspEvaluator::new(&ga, &exact).unwrap();
    group.bench_function("sigma_cold_bulb", |b| {
        b.iter(|| black_box(ev.sigma_cold(black_box(&w)).unwrap()))
    });
    group.bench_function("q_bulb_k500_from_bounds", |b| {
        b.iter(|| black_box(q(black_box(&ga), &exact, &wa).unwrap()))
    });
    group.bench_function("q_bulb_k500_every_sample", |b| {
        b.iter(|| black_box(q(black_box(&ga), &recorded, &wa).unwrap()))
    });
    // σ of every sample to 1e-4 (the σ plot's curve; its pyramids of 128 edges built per
    // call, as the figures do).
    group.bench_function("sigmas_bulb_k500_within_1e-4", |b| {
        b.iter(|| {
            let mut ev = GraspEvaluator::new(black_box(&ga), &exact).unwrap();
            black_box(ev.sigmas_within(wa.samples(), 1e-4).unwrap())
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

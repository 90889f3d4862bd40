//! The general signed-distance path (GJK + EPA) on general convex pairs.
//!
//! Run with `cargo bench -p grasplan --bench general_pairs`. Target: ≤ 1 µs median for a
//! separated pair (issue 2). Each pair is measured twice: wall time, and the calling thread's
//! CPU time (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`, the measurement of `ball_queries.rs`),
//! which is robust to a shared, loaded machine.
//!
//! Medians (CPU clock, `cargo bench -p grasplan --bench general_pairs`, shared 2-core machine),
//! before (4cc6760, with `-- --warm-up-time 1 --measurement-time 3`) → after the witness fix
//! (normal refined in every regime, witnesses by a second GJK on the pair translated along the
//! normal): box–ellipsoid separated 1.92 → 4.15 µs,
//! box–ellipsoid penetrating 14.2 → 17.5 µs, polytope–polytope separated 0.40 → 0.38 µs,
//! polytope–polytope penetrating 10.0 → 14.2 µs, ellipsoid–ellipsoid penetrating
//! 75.3 → 76.9 µs. The separated target is not met on curved pairs: the refinement of the
//! normal (gradient sampling on the sphere) is most of the time.
//!
//! Then the certified descent for separated pairs (`cargo bench -p grasplan --bench
//! general_pairs -- /cpu --warm-up-time 1 --measurement-time 3`, same machine, before at
//! a5bd724 → after): box–ellipsoid separated 4.48 → 1.63 µs, box–ellipsoid penetrating
//! 19.1 → 17.9 µs, polytope–polytope separated 0.469 → 0.359 µs, polytope–polytope
//! penetrating 15.3 → 15.3 µs, ellipsoid–ellipsoid penetrating 89.2 → 96.5 µs (penetrating
//! pairs run the same EPA path as before; their differences are noise of the shared machine,
//! ±10 % between runs). On the separated box–ellipsoid pair 63 support calls (GJK 22,
//! descent and gradient sampling 39, witness GJK 2) became 24 (GJK 13, certified descent
//! 9, witness GJK 2); the ellipsoid support (a square root and a division) is a
//! fifth of the time, GJK's iterations a third. Still above the 1 µs target: GJK's linear
//! convergence on the curved part and a kink of p_S near this pair's minimum dominate.

use std::hint::black_box;

use criterion::measurement::Measurement;
use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::geometry::{
    signed_distance, ConvexPolytope, ConvexShape, Cuboid, DistanceSettings, Ellipsoid, Isometry3,
    Point3, Vector3,
};
use nalgebra::{Translation3, UnitQuaternion};

fn pose(t: [f64; 3], axis_angle: [f64; 3]) -> Isometry3 {
    Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_scaled_axis(Vector3::from(axis_angle)),
    )
}

/// A 12-vertex polytope (an irregular icosahedron-like hull) of size ~1.
fn polytope() -> ConvexPolytope {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut pts = Vec::new();
    for (a, b) in [(1.0, phi), (1.0, -phi), (-1.0, phi), (-1.0, -phi)] {
        pts.push(Point3::new(0.0, a, b) * 0.5);
        pts.push(Point3::new(a * 1.1, b, 0.0) * 0.5);
        pts.push(Point3::new(b, 0.0, a * 0.9) * 0.5);
    }
    ConvexPolytope::from_points(&pts).expect("valid hull")
}

fn bench_pair<M: Measurement + 'static>(
    c: &mut Criterion<M>,
    clock: &str,
    name: &str,
    s1: &dyn ConvexShape,
    p1: &Isometry3,
    s2: &dyn ConvexShape,
    p2: &Isometry3,
) {
    let settings = DistanceSettings::default();
    let contact = signed_distance(s1, p1, s2, p2, &settings);
    eprintln!("{name}: ρ = {:.9}", contact.dist);
    c.bench_function(&format!("{name}/{clock}"), |b| {
        b.iter(|| {
            signed_distance(
                black_box(s1),
                black_box(p1),
                black_box(s2),
                black_box(p2),
                &settings,
            )
        })
    });
}

fn general_pairs<M: Measurement + 'static>(c: &mut Criterion<M>, clock: &str) {
    let cuboid = Cuboid::new(Vector3::new(1.0, 0.6, 0.4)).unwrap();
    let ellipsoid = Ellipsoid::new(Vector3::new(1.2, 0.7, 0.5)).unwrap();
    let poly = polytope();
    let p_box = pose([0.0, 0.0, 0.0], [0.1, 0.2, 0.3]);

    bench_pair(
        c,
        clock,
        "box_ellipsoid_separated",
        &cuboid,
        &p_box,
        &ellipsoid,
        &pose([2.6, 0.5, 0.3], [0.4, -0.2, 0.9]),
    );
    bench_pair(
        c,
        clock,
        "box_ellipsoid_penetrating",
        &cuboid,
        &p_box,
        &ellipsoid,
        &pose([1.4, 0.3, 0.2], [0.4, -0.2, 0.9]),
    );
    bench_pair(
        c,
        clock,
        "polytope_polytope_separated",
        &poly,
        &p_box,
        &poly,
        &pose([2.2, 0.6, -0.4], [0.7, 0.1, -0.5]),
    );
    bench_pair(
        c,
        clock,
        "polytope_polytope_penetrating",
        &poly,
        &p_box,
        &poly,
        &pose([1.2, 0.4, -0.2], [0.7, 0.1, -0.5]),
    );
    bench_pair(
        c,
        clock,
        "ellipsoid_ellipsoid_penetrating",
        &ellipsoid,
        &p_box,
        &ellipsoid,
        &pose([1.1, 0.3, 0.1], [0.7, 0.1, -0.5]),
    );
}

fn general_pairs_wall(c: &mut Criterion) {
    general_pairs(c, "wall");
}

fn general_pairs_cpu(c: &mut Criterion<ThreadCpuTime>) {
    general_pairs(c, "cpu");
}

#[path = "support/thread_cpu.rs"]
mod thread_cpu;
use thread_cpu::ThreadCpuTime;

criterion_group!(wall, general_pairs_wall);
criterion_group! {
    name = cpu;
    config = Criterion::default().with_measurement(ThreadCpuTime);
    targets = general_pairs_cpu
}
criterion_main!(wall, cpu);

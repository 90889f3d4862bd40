//! A fingertip ball against each part of the paper's objects: the kernel the grasp search
//! runs millions of times (target ≤ 0.1 µs median per query).
//!
//! Two measurements: the usual wall time, and the benchmark thread's CPU time
//! (`CLOCK_THREAD_CPUTIME_ID`), which does not count the time the thread waits for a core and
//! so stays meaningful on a machine shared with other jobs. Cache effects of other jobs still
//! show in both.
//!
//! Recorded with `cargo bench -p grasplan --bench ball_queries` (release, 2-core AMD EPYC
//! VM at 2.6 GHz shared with other builds; radius-5 ball, 1024 seeded centres in the object's
//! bounding cube × 1.2), criterion medians in ns per query:
//!
//! | query | wall | thread CPU |
//! |---|---|---|
//! | bulb: sphere S | 19.3 | 19.5 |
//! | bulb: cone C (frustum) | 51.8 | 40.2 |
//! | bulb: whole object, eq. (12) | 64.3 | 60.4 |
//! | bottle: capped ellipsoid E | 48.9 | 47.3 |
//! | bottle: rounded hexahedron H | 76.8 | 77.0 |
//! | bottle: whole object, eq. (12) | 155.7 | 126.7 |
//!
//! Each iteration answers one query from a fixed, seeded set of 1024 centres around the
//! object (outside, touching and inside), so branch prediction cannot memorise one case.

use std::hint::black_box;

use criterion::measurement::Measurement;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use grasplan::geometry::paper_objects::{bottle, bulb};
use grasplan::geometry::{Object, Point3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const CENTRES: usize = 1024;
const FINGERTIP_RADIUS: f64 = 5.0;

fn centres(object: &Object, seed: u64) -> Vec<Point3> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let r = object.bounding_radius() * 1.2;
    (0..CENTRES)
        .map(|_| {
            Point3::new(
                rng.random_range(-r..r),
                rng.random_range(-r..r),
                rng.random_range(-r..r),
            )
        })
        .collect()
}

#[path = "support/thread_cpu.rs"]
mod thread_cpu;
use thread_cpu::ThreadCpuTime;

fn bench_object<M: Measurement>(
    c: &mut Criterion<M>,
    clock: &str,
    name: &str,
    object: &Object,
    seed: u64,
) {
    let pts = centres(object, seed);
    let mut group = c.benchmark_group(format!("ball_vs_{name}/{clock}"));
    group.throughput(Throughput::Elements(1));
    for (index, part) in object.parts().iter().enumerate() {
        let mut k = 0;
        group.bench_function(part.name.as_str(), |b| {
            b.iter(|| {
                k = (k + 1) % CENTRES;
                black_box(object.part_ball_contact(index, black_box(&pts[k]), FINGERTIP_RADIUS))
            })
        });
    }
    let mut k = 0;
    group.bench_function("whole object (eq. 12)", |b| {
        b.iter(|| {
            k = (k + 1) % CENTRES;
            black_box(object.ball_contact(black_box(&pts[k]), FINGERTIP_RADIUS))
        })
    });
    group.finish();
}

fn ball_queries_wall(c: &mut Criterion) {
    bench_object(c, "wall", "bulb", &bulb(), 1);
    bench_object(c, "wall", "bottle", &bottle(), 2);
}

fn ball_queries_cpu(c: &mut Criterion<ThreadCpuTime>) {
    bench_object(c, "cpu", "bulb", &bulb(), 1);
    bench_object(c, "cpu", "bottle", &bottle(), 2);
}

criterion_group!(wall, ball_queries_wall);
criterion_group! {
    name = cpu;
    config = Criterion::default().with_measurement(ThreadCpuTime);
    targets = ball_queries_cpu
}
criterion_main!(wall, cpu);

//! A fingertip ball against one convex part with many vertices: the 1,000-vertex hulls a
//! convex mesh becomes (target ≤ 1 µs median per query).
//!
//! Hulls: 1,000 seeded random points on a sphere of radius 30 and on an ellipsoid with
//! semi-axes (40, 25, 15), and a UV sphere mesh of radius 30 (30 rings × 33 + 2 poles = 992
//! vertices). Ball radius 5. Each iteration answers one query from a fixed, seeded set of
//! 1024 centres, built from boundary points x with an outward normal n there (half of them
//! inside a face, half the projections of points on a sphere around the hull, so on edges and
//! corners too) as c = x + (5 + ρ) n:
//!
//! - `separated`: ρ ∈ [1, 10];
//! - `touching`: ρ ∈ [−1e-6, 1e-6];
//! - `penetrating`: ρ ∈ [−4, 0] (the centre outside the core);
//! - `deep`: the centre inside the hull, 0 to 5 below the surface.
//!
//! Recorded with `cargo bench -p grasplan --bench hull_queries -- --warm-up-time 1
//! --measurement-time 3` (release, 2-core AMD EPYC VM at 2.6 GHz shared with other builds),
//! criterion medians in ns per query. "Before": the previous query (scan of every face plane,
//! then of every face that sees the point), wall time; "after": the descent over visible
//! faces and the clustered plane scan, wall and thread CPU time.
//!
//! | hull | case | before (wall) | after (wall) | after (thread CPU) |
//! |---|---|---|---|---|
//! | sphere points 1000 | separated | 4869 | 121 | 124 |
//! | sphere points 1000 | touching | 3924 | 132 | 129 |
//! | sphere points 1000 | penetrating | 3289 | 127 | 125 |
//! | sphere points 1000 | deep | 1745 | 490 | 501 |
//! | ellipsoid points 1000 | separated | 7418 | 186 | 187 |
//! | ellipsoid points 1000 | touching | 5218 | 192 | 209 |
//! | ellipsoid points 1000 | penetrating | 4278 | 207 | 204 |
//! | ellipsoid points 1000 | deep | 1716 | 1152 | 954 |
//! | UV sphere 992 | separated | 2069 | 118 | 112 |
//! | UV sphere 992 | touching | 1624 | 117 | 123 |
//! | UV sphere 992 | penetrating | 1440 | 145 | 122 |
//! | UV sphere 992 | deep | 873 | 517 | 425 |
//!
//! A ball centre inside the core (`deep`: the fingertip sunk deeper than its radius, which
//! the grasp search's root finding does not visit) is the slowest case, about 1 µs on the
//! ellipsoid: the plane-cluster bounds are loose where the offsets within a cluster differ
//! much.

use std::hint::black_box;

use criterion::measurement::Measurement;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use grasplan::geometry::{ConvexPolytope, ConvexShape, Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[path = "support/thread_cpu.rs"]
mod thread_cpu;
use thread_cpu::ThreadCpuTime;

const CENTRES: usize = 1024;
const FINGERTIP_RADIUS: f64 = 5.0;

fn unit(rng: &mut ChaCha8Rng) -> Vector3 {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

fn random_hull(axes: Vector3, seed: u64) -> ConvexPolytope {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pts: Vec<Point3> = (0..1000)
        .map(|_| Point3::from(unit(&mut rng).component_mul(&axes)))
        .collect();
    ConvexPolytope::from_points(&pts).expect("a hull of points on a sphere")
}

fn uv_sphere(radius: f64, rings: usize, segments: usize) -> ConvexPolytope {
    use std::f64::consts::PI;
    let mut pts = vec![
        Point3::new(0.0, 0.0, radius),
        Point3::new(0.0, 0.0, -radius),
    ];
    for i in 1..=rings {
        let polar = PI * i as f64 / (rings + 1) as f64;
        for j in 0..segments {
            let az = 2.0 * PI * j as f64 / segments as f64;
            pts.push(Point3::new(
                radius * polar.sin() * az.cos(),
                radius * polar.sin() * az.sin(),
                radius * polar.cos(),
            ));
        }
    }
    ConvexPolytope::from_points(&pts).expect("a UV sphere")
}

/// Boundary points with an outward normal: half inside faces, half projections of points on
/// a sphere around the hull.
fn boundary_points(hull: &ConvexPolytope, rng: &mut ChaCha8Rng) -> Vec<(Point3, Vector3)> {
    let far = hull.bounding_radius() * 1.5;
    (0..CENTRES)
        .map(|i| {
            if i % 2 == 0 {
                let fi = rng.random_range(0..hull.faces().len());
                let ids = hull.face_vertices(fi);
                // A random convex combination of the face's corners.
                let w: Vec<f64> = ids.iter().map(|_| rng.random_range(0.01..1.0)).collect();
                let sum: f64 = w.iter().sum();
                let x = ids.iter().zip(&w).fold(Vector3::zeros(), |a, (&v, &wi)| {
                    a + hull.vertices()[v].coords * (wi / sum)
                });
                (Point3::from(x), hull.faces()[fi].normal.into_inner())
            } else {
                let q = Point3::from(unit(rng) * far);
                let p = hull
                    .local_point_signed_distance(&q)
                    .expect("a polytope has an exact point distance");
                (p.point, p.normal.into_inner())
            }
        })
        .collect()
}

fn centres(hull: &ConvexPolytope, case: &str, seed: u64) -> Vec<Point3> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pts = boundary_points(hull, &mut rng);
    pts.into_iter()
        .map(|(x, n)| {
            let offset = match case {
                "separated" => FINGERTIP_RADIUS + rng.random_range(1.0..10.0),
                "touching" => FINGERTIP_RADIUS + rng.random_range(-1e-6..1e-6),
                "penetrating" => FINGERTIP_RADIUS + rng.random_range(-4.0..0.0),
                _ => -rng.random_range(0.0..5.0),
            };
            x + n * offset
        })
        .collect()
}

fn bench_hulls<M: Measurement>(c: &mut Criterion<M>, clock: &str) {
    let hulls = [
        (
            "sphere_points_1000",
            random_hull(Vector3::new(30.0, 30.0, 30.0), 11),
        ),
        (
            "ellipsoid_points_1000",
            random_hull(Vector3::new(40.0, 25.0, 15.0), 12),
        ),
        ("uv_sphere_992", uv_sphere(30.0, 30, 33)),
    ];
    for (name, hull) in &hulls {
        let mut group = c.benchmark_group(format!("ball_vs_{name}/{clock}"));
        group.throughput(Throughput::Elements(1));
        for (ci, case) in ["separated", "touching", "penetrating", "deep"]
            .into_iter()
            .enumerate()
        {
            let pts = centres(hull, case, 100 + ci as u64);
            let mut k = 0;
            group.bench_function(case, |b| {
                b.iter(|| {
                    k = (k + 1) % CENTRES;
                    let p = hull.local_point_signed_distance(black_box(&pts[k]));
                    black_box(p.map(|p| p.dist - FINGERTIP_RADIUS))
                })
            });
        }
        group.finish();
    }
}

fn hull_queries_wall(c: &mut Criterion) {
    bench_hulls(c, "wall");
}

fn hull_queries_cpu(c: &mut Criterion<ThreadCpuTime>) {
    bench_hulls(c, "cpu");
}

criterion_group!(wall, hull_queries_wall);
criterion_group! {
    name = cpu;
    config = Criterion::default().with_measurement(ThreadCpuTime);
    targets = hull_queries_cpu
}
criterion_main!(wall, cpu);

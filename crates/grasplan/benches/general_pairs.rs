//! The general signed-distance path (GJK + EPA) on general convex pairs.
//!
//! Run with `cargo bench -p grasplan --bench general_pairs`. Target: ≤ 1 µs median for a
//! separated pair (issue 2).

use std::hint::black_box;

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

fn bench_pair(
    c: &mut Criterion,
    name: &str,
    s1: &dyn ConvexShape,
    p1: &Isometry3,
    s2: &dyn ConvexShape,
    p2: &Isometry3,
) {
    let settings = DistanceSettings::default();
    let contact = signed_distance(s1, p1, s2, p2, &settings);
    eprintln!("{name}: ρ = {:.9}", contact.dist);
    c.bench_function(name, |b| {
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

fn general_pairs(c: &mut Criterion) {
    let cuboid = Cuboid::new(Vector3::new(1.0, 0.6, 0.4)).unwrap();
    let ellipsoid = Ellipsoid::new(Vector3::new(1.2, 0.7, 0.5)).unwrap();
    let poly = polytope();
    let p_box = pose([0.0, 0.0, 0.0], [0.1, 0.2, 0.3]);

    bench_pair(
        c,
        "box_ellipsoid_separated",
        &cuboid,
        &p_box,
        &ellipsoid,
        &pose([2.6, 0.5, 0.3], [0.4, -0.2, 0.9]),
    );
    bench_pair(
        c,
        "box_ellipsoid_penetrating",
        &cuboid,
        &p_box,
        &ellipsoid,
        &pose([1.4, 0.3, 0.2], [0.4, -0.2, 0.9]),
    );
    bench_pair(
        c,
        "polytope_polytope_separated",
        &poly,
        &p_box,
        &poly,
        &pose([2.2, 0.6, -0.4], [0.7, 0.1, -0.5]),
    );
    bench_pair(
        c,
        "polytope_polytope_penetrating",
        &poly,
        &p_box,
        &poly,
        &pose([1.2, 0.4, -0.2], [0.7, 0.1, -0.5]),
    );
    bench_pair(
        c,
        "ellipsoid_ellipsoid_penetrating",
        &ellipsoid,
        &p_box,
        &ellipsoid,
        &pose([1.1, 0.3, 0.1], [0.7, 0.1, -0.5]),
    );
}

criterion_group!(benches, general_pairs);
criterion_main!(benches);

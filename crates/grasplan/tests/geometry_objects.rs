//! Objects of many parts: `Object::ball_contact` culls parts by their bounding balls, and
//! must answer exactly what the plain scan over every part answers (same part, same bits).

use grasplan::geometry::object::{Object, Part, CULL_MIN_PARTS};
use grasplan::geometry::shapes::{Ball, ConvexPolytope, Cuboid, Ellipsoid};
use grasplan::geometry::{ConvexShape, Isometry3, Point3, Vector3};
use nalgebra::{Translation3, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

fn random_vector(r: &mut ChaCha8Rng, scale: f64) -> Vector3 {
    Vector3::new(
        r.random_range(-scale..scale),
        r.random_range(-scale..scale),
        r.random_range(-scale..scale),
    )
}

fn random_part(r: &mut ChaCha8Rng, i: usize) -> Part {
    let shape: Arc<dyn ConvexShape> = match i % 4 {
        0 => Arc::new(Ball::new(r.random_range(1.0..8.0)).unwrap()),
        1 => Arc::new(
            Cuboid::new(Vector3::new(
                r.random_range(0.5..8.0),
                r.random_range(0.5..8.0),
                r.random_range(0.5..8.0),
            ))
            .unwrap(),
        ),
        2 => Arc::new(
            Ellipsoid::new(Vector3::new(
                r.random_range(1.0..8.0),
                r.random_range(1.0..8.0),
                r.random_range(1.0..8.0),
            ))
            .unwrap(),
        ),
        _ => {
            let points: Vec<Point3> = (0..30)
                .map(|_| Point3::from(random_vector(r, 6.0)))
                .collect();
            Arc::new(ConvexPolytope::from_points(&points).unwrap())
        }
    };
    let pose = Isometry3::from_parts(
        Translation3::from(random_vector(r, 40.0)),
        UnitQuaternion::from_scaled_axis(random_vector(r, 3.0)),
    );
    let rounding = if i % 3 == 0 {
        r.random_range(0.0..2.0)
    } else {
        0.0
    };
    Part::new(format!("part {i}"), shape, pose, rounding).unwrap()
}

#[test]
fn culled_ball_contact_equals_the_plain_scan_bit_for_bit() {
    let mut r = ChaCha8Rng::seed_from_u64(0x0b1ec7);
    for case in 0..40 {
        let n = CULL_MIN_PARTS + case % 30;
        let object = Object::new((0..n).map(|i| random_part(&mut r, i)).collect()).unwrap();
        for _ in 0..500 {
            // Points near and inside the parts as well as far away.
            let p = if r.random_bool(0.5) {
                let part = &object.parts()[r.random_range(0..n)];
                Point3::from(part.pose.translation.vector + random_vector(&mut r, 9.0))
            } else {
                Point3::from(random_vector(&mut r, 70.0))
            };
            let radius = r.random_range(0.0..6.0);
            let got = object.ball_contact(&p, radius);
            let mut want = (0, object.part_ball_contact(0, &p, radius));
            for i in 1..n {
                let c = object.part_ball_contact(i, &p, radius);
                if c.dist < want.1.dist {
                    want = (i, c);
                }
            }
            assert_eq!(got.part, want.0, "case {case}, point {p:?}");
            assert_eq!(got.contact, want.1, "case {case}, point {p:?}");
        }
    }
}

//! Algorithm 1 with `root_separation` set finds every root of ρ along a finger's closing
//! range: an interval whose ends differ in sign and that holds five roots gives five (the
//! roots at their analytic values), and on random placements of the shipped scenes a dense
//! scan (10⁵ points per finger motion) finds no sign change without a root found beside it.

use grasplan::feasible::{closing_roots, FeasibleSettings};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::geometry::shapes::Cuboid;
use grasplan::geometry::{Isometry3, Object, Part, Point3, UnitVector3, Vector3};
use grasplan::hand::placement::Placement;
use grasplan::hand::{Finger, Fingertip, Joint, JointKind};
use nalgebra::Unit;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;
use std::sync::Arc;

fn placement_at(object_from_hand: Isometry3) -> Placement {
    Placement {
        set: 0,
        params: [("pose", 0.0), ("", 0.0), ("theta", 0.0)],
        palm_point: Point3::origin(),
        palm_normal: UnitVector3::new_normalize(Vector3::z()),
        palm_tangents: (Vector3::x(), Vector3::y()),
        object_from_hand,
    }
}

/// ρ of a ball fingertip at s, computed here from the finger's kinematics.
fn rho(object: &Object, finger: &Finger, placement: &Placement, s: f64) -> f64 {
    let Fingertip::Ball { center, radius } = finger.tip() else {
        panic!("the shipped scenes' fingertips are balls")
    };
    let c = placement.object_from_hand * finger.link_pose(s) * center;
    object.ball_contact(&c, *radius).contact.dist
}

#[test]
fn one_sign_change_over_three_slabs_gives_all_five_roots() {
    // Three slabs 1 mm thick, their lower faces at z = 10, 13, 16; a ball of radius 0.5
    // moved along +z from z = 0 to z = 16.8 (inside the third slab).
    let slab = |z: f64| {
        Part::new(
            format!("slab at {z}"),
            Arc::new(Cuboid::new(Vector3::new(20.0, 20.0, 0.5)).unwrap()),
            Isometry3::translation(0.0, 0.0, z + 0.5),
            0.0,
        )
        .unwrap()
    };
    let object = Object::new(vec![slab(10.0), slab(13.0), slab(16.0)]).unwrap();
    let joint = Joint {
        kind: JointKind::Prismatic,
        origin: Isometry3::identity(),
        axis: Unit::new_normalize(Vector3::z()),
        lower: 0.0,
        upper: 16.8,
        ratio: 1.0,
        offset: 0.0,
    };
    let tip = Fingertip::Ball {
        center: Point3::origin(),
        radius: 0.5,
    };
    let finger = Finger::new("pusher", vec![joint], tip, Vector3::z()).unwrap();
    let placement = placement_at(Isometry3::identity());
    let settings = FeasibleSettings {
        initial_intervals: 1, // the whole range one interval: ρ(0) > 0 > ρ(16.8)
        root_separation: Some(1e-6),
        ..FeasibleSettings::default()
    };
    assert!(rho(&object, &finger, &placement, 0.0) > 0.0);
    assert!(rho(&object, &finger, &placement, 16.8) < 0.0);
    let (roots, _) = closing_roots(&object, &finger, &placement, &settings).unwrap();
    // The ball touches a slab when its centre is 0.5 from a face: entering at z0 − 0.5,
    // leaving at z0 + 1.5.
    let want = [9.5, 11.5, 12.5, 14.5, 15.5];
    assert_eq!(roots.len(), want.len(), "{roots:?}");
    for (r, w) in roots.iter().zip(want) {
        assert!((r - w).abs() < 1e-9, "{roots:?}");
    }
}

/// Every sign change of ρ between neighbouring points of a scan of `n` points has a root
/// found within one scan step of it.
fn check_against_a_scan(scene: &str, placements: usize, n: usize, seed: u64) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let scene = load_scene(&dir.join(scene), &SceneOverrides::default()).unwrap();
    let problem = &scene.problem;
    let palm = problem.hand.palm().point;
    let all: Vec<Placement> = problem
        .placement_sets
        .iter()
        .enumerate()
        .flat_map(|(i, set)| set.placements(i, &palm, &problem.object).unwrap())
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut changes = 0;
    for _ in 0..placements {
        let placement = &all[rng.random_range(0..all.len())];
        for finger in problem.hand.fingers() {
            let settings = FeasibleSettings {
                root_separation: Some(1e-6),
                ..problem.feasible.clone()
            };
            let (roots, _) = closing_roots(&problem.object, finger, placement, &settings).unwrap();
            let (lo, hi) = finger.s_range();
            let step = (hi - lo) / (n - 1) as f64;
            let mut prev = rho(&problem.object, finger, placement, lo);
            for k in 1..n {
                let s = lo + step * k as f64;
                let f = rho(&problem.object, finger, placement, s);
                if (prev < 0.0) != (f < 0.0) {
                    changes += 1;
                    let near = roots.iter().any(|r| *r >= s - 2.0 * step && *r <= s + step);
                    assert!(
                        near,
                        "{}: finger `{}`, placement {:?}: ρ changes sign in [{}, {s}] and no \
                         root was found there (roots {roots:?})",
                        scene.problem.name,
                        finger.name(),
                        placement.params,
                        s - step
                    );
                }
                prev = f;
            }
        }
    }
    assert!(
        changes > 0,
        "the scan met no sign change: the test tests nothing"
    );
}

#[test]
fn no_sign_change_of_a_dense_scan_is_missed_on_the_bulb() {
    check_against_a_scan("bulb_approach.toml", 12, 100_000, 1);
}

#[test]
fn no_sign_change_of_a_dense_scan_is_missed_on_the_bottle() {
    check_against_a_scan("bottle.toml", 12, 100_000, 2);
}

#[test]
fn no_sign_change_of_a_dense_scan_is_missed_on_the_mug() {
    check_against_a_scan("mug.toml", 4, 100_000, 3);
}

#[test]
fn a_finger_turning_round_and_round_is_an_error_not_a_search_without_end() {
    use grasplan::feasible::{FeasibleError, MAX_ROOTS_PER_MOTION};
    use grasplan::geometry::shapes::Ball;
    // A hinge of 10⁵ rad (16,000 turns) whose ball tip passes through a ball twice a turn.
    let object = Object::new(vec![Part::new(
        "ball",
        Arc::new(Ball::new(0.01).unwrap()),
        Isometry3::translation(0.0, 0.0, 0.06),
        0.0,
    )
    .unwrap()])
    .unwrap();
    let joint = Joint {
        kind: JointKind::Revolute,
        origin: Isometry3::identity(),
        axis: Unit::new_normalize(Vector3::y()),
        lower: 0.0,
        upper: 1e5,
        ratio: 1.0,
        offset: 0.0,
    };
    let tip = Fingertip::Ball {
        center: Point3::new(0.0, 0.0, 0.06),
        radius: 0.005,
    };
    let finger = Finger::new("spinner", vec![joint], tip, Vector3::z()).unwrap();
    let placement = placement_at(Isometry3::identity());
    let settings = FeasibleSettings {
        root_separation: Some(1e-6),
        ..FeasibleSettings::default()
    };
    match closing_roots(&object, &finger, &placement, &settings) {
        Err(FeasibleError::TooManyRoots { finger, limit, .. }) => {
            assert_eq!((finger.as_str(), limit), ("spinner", MAX_ROOTS_PER_MOTION));
        }
        other => panic!("expected TooManyRoots, got {other:?}"),
    }
}

//! Whole-hand closing (`search.closing = "first-contact"`): the certified first touch on an
//! analytic case and against dense scans, and, over every reported grasp of the shipped
//! whole-hand examples, every link's signed distance computed again from the report (the
//! robot file read by urdf-rs, the joints composed step by step from the reported joint
//! values, each collision piece against each object part) — no link and no palm geometry
//! inside the object by more than the contact tolerance.

use grasplan::feasible::{search, whole_hand::first_touch, Approach, Closing, FeasibleSettings};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::geometry::object::{Object, Part};
use grasplan::geometry::query::general::{signed_distance_rounded, DistanceSettings};
use grasplan::geometry::shapes::{Ball, Cuboid, Cylinder};
use grasplan::geometry::{ConvexShape, Isometry3, Point3};
use grasplan::hand::placement::Placement;
use grasplan::hand::{Coupling, Finger, Fingertip, HandModel, Joint, JointKind, Link, Palm};
use grasplan::plan::report::Report;
use grasplan::plan::Planner;
use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One finger: a hinge about y at the origin, turned by `turn` about z, a box link
/// 4 × 4 × 60 mm along +z.
fn hinge_finger(name: &str, turn: f64) -> Finger {
    let joint = Joint {
        kind: JointKind::Revolute,
        origin: Isometry3::rotation(Vector3::z() * turn),
        axis: Vector3::y_axis(),
        lower: 0.0,
        upper: std::f64::consts::FRAC_PI_2,
        ratio: 1.0,
        offset: 0.0,
    };
    let piece = |z: f64, half: f64| Fingertip::Shape {
        shape: Arc::new(Cuboid::new(Vector3::new(2.0, 2.0, half)).unwrap()) as Arc<dyn ConvexShape>,
        pose: Isometry3::translation(0.0, 0.0, z),
    };
    let tip = piece(30.0, 30.0);
    Finger::new(name, vec![joint], tip, Vector3::x())
        .unwrap()
        .with_links(vec![Link {
            name: format!("{name} link"),
            joints: 1,
            parent: Some("palm".into()),
            shapes: vec![piece(30.0, 30.0)],
        }])
        .unwrap()
}

/// Walls with faces at x = ±c, and two hinged fingers sweeping toward them (the second
/// turned by π), placed as is.
fn walls_and_fingers(c: f64) -> (Object, HandModel, Placement) {
    let wall = |x: f64| {
        Part::new(
            "wall",
            Arc::new(Cuboid::new(Vector3::new(10.0, 50.0, 100.0)).unwrap()),
            Isometry3::translation(x, 0.0, 0.0),
            0.0,
        )
        .unwrap()
    };
    let object = Object::new(vec![wall(c + 10.0), wall(-c - 10.0)]).unwrap();
    let hand = HandModel::new(
        "hinges",
        Palm {
            point: Point3::origin(),
        },
        vec![
            hinge_finger("f1", 0.0),
            hinge_finger("f2", std::f64::consts::PI),
        ],
        Coupling::Independent,
    )
    .unwrap();
    let placement = Placement {
        set: 0,
        params: [("pose", 0.0), ("", 0.0), ("theta", 0.0)],
        palm_point: Point3::new(c, 0.0, 0.0),
        palm_normal: Vector3::x_axis(),
        palm_tangents: (Vector3::y(), Vector3::z()),
        object_from_hand: Isometry3::identity(),
    };
    (object, hand, placement)
}

/// Each link sweeps toward its wall; its far corner (2, ·, 60) reaches the plane first, at
/// 2 cos β + 60 sin β = c: β* = asin(c / √(2² + 60²)) − atan2(2, 60). The search stops each
/// finger there (to where the corner is within the contact tolerance of the wall), and its
/// root finder alone to 1e-9 rad. A placement where the open fingers pass into the walls is
/// counted and dropped; one where they only touch them is a grasp at the open pose.
#[test]
fn a_hinged_link_stops_where_its_corner_first_meets_a_wall() {
    let settings = FeasibleSettings {
        closing: Closing::FirstContact,
        approach: Approach::AsPlaced,
        ..Default::default()
    };
    let c = 30.0;
    let (wall, hand, placement) = walls_and_fingers(c);
    let r = search(
        &wall,
        &hand,
        vec![placement],
        &["p".into()],
        &settings,
        &|_| {},
    )
    .unwrap();
    let expected = (c / (4.0f64 + 3600.0).sqrt()).asin() - 2.0f64.atan2(60.0);
    assert_eq!(r.grasps.len(), 1);
    let g = &r.grasps[0];
    assert_eq!(g.fingers.len(), 2);
    let tol = settings.contact_tolerance * hand.outer_radius();
    for (f, s) in g.configuration.iter().enumerate() {
        // The corner's speed toward the wall is 60 cos β* − 2 sin β* ≈ 51 mm/rad.
        assert!(
            *s <= expected && expected - s < tol / 40.0,
            "finger {f}: {s} vs {expected}"
        );
    }
    for c in &g.clearances {
        assert!(c.distance > -tol && c.distance <= tol, "{c:?}");
    }
    // The search's root finder on one finger's distance, to 1e-9.
    let finger = &hand.fingers()[0];
    let rho = |s: f64| {
        let pose = finger.frames(s)[1];
        match &finger.links()[0].shapes[0] {
            Fingertip::Shape { shape, pose: p } => {
                wall.shape_contact(&**shape, &(pose * p), &DistanceSettings::default())
                    .contact
                    .dist
            }
            Fingertip::Ball { .. } => unreachable!(),
        }
    };
    let mut f = rho;
    let s = first_touch(
        &mut f,
        0.0,
        std::f64::consts::FRAC_PI_2,
        finger.link_speed_bound(0),
        16,
        1e-12,
    )
    .unwrap();
    assert!((s - expected).abs() < 1e-9, "{s} vs {expected}");
    // Open fingers 1 mm into the walls: dropped and counted. Touching them: a grasp, open.
    let (wall, hand, placement) = walls_and_fingers(1.0);
    let r = search(
        &wall,
        &hand,
        vec![placement],
        &["p".into()],
        &settings,
        &|_| {},
    )
    .unwrap();
    assert!(r.grasps.is_empty());
    assert_eq!(r.stats.rejected.open_hand_intersecting, 1);
    let (wall, hand, placement) = walls_and_fingers(2.0);
    let r = search(
        &wall,
        &hand,
        vec![placement],
        &["p".into()],
        &settings,
        &|_| {},
    )
    .unwrap();
    assert_eq!(r.stats.rejected.open_hand_intersecting, 0);
    assert_eq!(r.grasps.len(), 1);
    assert_eq!(r.grasps[0].configuration, vec![0.0, 0.0]);
}

/// R = Rz(yaw) Ry(pitch) Rx(roll), written out.
fn rpy_matrix(r: f64, p: f64, y: f64) -> Matrix3<f64> {
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, -sr, 0.0, sr, cr);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    let rz = Matrix3::new(cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0);
    rz * ry * rx
}

/// Rodrigues: the rotation by `q` about the unit `axis`.
fn rodrigues(axis: Vector3<f64>, q: f64) -> Matrix3<f64> {
    let k = Matrix3::new(
        0.0, -axis.z, axis.y, axis.z, 0.0, -axis.x, -axis.y, axis.x, 0.0,
    );
    Matrix3::identity() + k * q.sin() + k * k * (1.0 - q.cos())
}

type Frame = (Matrix3<f64>, Vector3<f64>);

fn compose(a: &Frame, b: &Frame) -> Frame {
    (a.0 * b.0, a.0 * b.1 + a.1)
}

fn iso(f: &Frame) -> Isometry3 {
    Isometry3::from_parts(
        Translation3::from(f.1),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(f.0)),
    )
}

/// Every link's frame in the object frame (mm): from `palm` at `object_from_palm`, each
/// joint's origin (xyz in m × 1000, rpy) then its motion at the reported value (0 when the
/// report has none: fixed joints).
fn link_frames(
    robot: &urdf_rs::Robot,
    palm: &str,
    object_from_palm: Frame,
    values: &BTreeMap<String, f64>,
) -> HashMap<String, Frame> {
    let mut frames = HashMap::new();
    frames.insert(palm.to_string(), object_from_palm);
    let mut todo = vec![palm.to_string()];
    while let Some(parent) = todo.pop() {
        for j in robot.joints.iter().filter(|j| j.parent.link == parent) {
            let o = &j.origin;
            let origin: Frame = (
                rpy_matrix(o.rpy[0], o.rpy[1], o.rpy[2]),
                Vector3::new(o.xyz[0], o.xyz[1], o.xyz[2]) * 1000.0,
            );
            let q = values.get(&j.name).copied().unwrap_or(0.0);
            let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]).normalize();
            let motion: Frame = match j.joint_type {
                urdf_rs::JointType::Prismatic => (Matrix3::identity(), axis * q),
                urdf_rs::JointType::Fixed => (Matrix3::identity(), Vector3::zeros()),
                _ => (rodrigues(axis, q), Vector3::zeros()),
            };
            let f = compose(&compose(&frames[&parent], &origin), &motion);
            frames.insert(j.child.link.clone(), f);
            todo.push(j.child.link.clone());
        }
    }
    frames
}

/// A URDF collision geometry as a convex shape (mm).
fn urdf_shape(g: &urdf_rs::Geometry) -> Box<dyn ConvexShape> {
    match g {
        urdf_rs::Geometry::Box { size } => {
            Box::new(Cuboid::new(Vector3::new(size[0], size[1], size[2]) * 500.0).unwrap())
        }
        urdf_rs::Geometry::Sphere { radius } => Box::new(Ball::new(radius * 1000.0).unwrap()),
        urdf_rs::Geometry::Cylinder { radius, length } => {
            Box::new(Cylinder::new(radius * 1000.0, length * 500.0).unwrap())
        }
        other => panic!("no {other:?} in the examples' hands"),
    }
}

/// ρ of a collision piece against every part of the object, part by part.
fn piece_distance(object: &Object, g: &urdf_rs::Geometry, pose: &Isometry3) -> f64 {
    let shape = urdf_shape(g);
    object
        .parts()
        .iter()
        .map(|p| {
            signed_distance_rounded(
                &*shape,
                pose,
                0.0,
                &*p.shape,
                &p.pose,
                p.rounding,
                &DistanceSettings::default(),
            )
            .dist
        })
        .fold(f64::INFINITY, f64::min)
}

/// Plans `scene`, then recomputes every link's clearance of every grasp from the report.
fn check_example(scene: &str, robot: &str, palm: &str, palm_from_hand_rpy: [f64; 3]) {
    let s = load_scene(&root().join(scene), &SceneOverrides::default()).unwrap();
    let problem = &s.problem;
    assert_eq!(
        problem.feasible.closing_for(&problem.hand),
        Closing::FirstContact
    );
    let plan = Planner::default().plan(problem).unwrap();
    let report: Report =
        serde_json::from_value(serde_json::to_value(plan.report(problem, None)).unwrap()).unwrap();
    assert!(
        report.grasps.len() > 100,
        "{scene}: {} grasps",
        report.grasps.len()
    );
    let tol = problem.feasible.contact_tolerance * problem.hand.outer_radius();
    let robot = urdf_rs::read_file(root().join(robot)).unwrap();
    let hand_from_palm: Frame = {
        let r = rpy_matrix(
            palm_from_hand_rpy[0],
            palm_from_hand_rpy[1],
            palm_from_hand_rpy[2],
        );
        (r.transpose(), Vector3::zeros())
    };
    let with_geometry: Vec<&str> = robot
        .links
        .iter()
        .filter(|l| !l.collision.is_empty())
        .map(|l| l.name.as_str())
        .collect();
    // The pairs of links of two fingers, or of a finger and the palm, that must not
    // intersect: all but adjacent links and those that overlap in the open hand.
    let pieces =
        |frames: &HashMap<String, Frame>, name: &str| -> Vec<(Box<dyn ConvexShape>, Isometry3)> {
            let link = robot.links.iter().find(|l| l.name == name).unwrap();
            link.collision
                .iter()
                .map(|col| {
                    let o = &col.origin;
                    let origin: Frame = (
                        rpy_matrix(o.rpy[0], o.rpy[1], o.rpy[2]),
                        Vector3::new(o.xyz[0], o.xyz[1], o.xyz[2]) * 1000.0,
                    );
                    (
                        urdf_shape(&col.geometry),
                        iso(&compose(&frames[name], &origin)),
                    )
                })
                .collect()
        };
    let pair_distance = |frames: &HashMap<String, Frame>, a: &str, b: &str| -> f64 {
        let (pa, pb) = (pieces(frames, a), pieces(frames, b));
        let mut d = f64::INFINITY;
        for (sa, xa) in &pa {
            for (sb, xb) in &pb {
                let gap = (xa.translation.vector - xb.translation.vector).norm()
                    - sa.bounding_radius()
                    - sb.bounding_radius();
                d = d.min(if gap > 0.0 {
                    gap
                } else {
                    signed_distance_rounded(
                        &**sa,
                        xa,
                        0.0,
                        &**sb,
                        xb,
                        0.0,
                        &DistanceSettings::default(),
                    )
                    .dist
                });
            }
        }
        d
    };
    let mut open_values = BTreeMap::new();
    for f in problem.hand.fingers() {
        for (name, q) in f.joint_names().iter().zip(f.joint_values(f.open_s())) {
            open_values.insert(name.clone(), q);
        }
    }
    let open_frames = link_frames(
        &robot,
        palm,
        (Matrix3::identity(), Vector3::zeros()),
        &open_values,
    );
    let owner: Vec<(String, String)> = report.grasps[0]
        .clearances
        .iter()
        .map(|c| (c.by.clone(), c.link.clone()))
        .collect();
    let adjacent = |a: &str, b: &str| {
        robot.joints.iter().any(|j| {
            (j.parent.link == a && j.child.link == b) || (j.parent.link == b && j.child.link == a)
        })
    };
    let mut checked = Vec::new();
    for (i, (fa, a)) in owner.iter().enumerate() {
        for (fb, b) in &owner[i + 1..] {
            if fa != fb && !adjacent(a, b) && pair_distance(&open_frames, a, b) >= -tol {
                checked.push((a.clone(), b.clone()));
            }
        }
    }
    assert!(!checked.is_empty(), "{scene}: no pair to check");
    let mut least = f64::INFINITY;
    for g in &report.grasps {
        let h = &g.hand_pose;
        let object_from_hand: Frame = (
            Matrix3::from_fn(|r, c| h.rotation[r][c]),
            Vector3::from(h.translation),
        );
        let frames = link_frames(
            &robot,
            palm,
            compose(&object_from_hand, &hand_from_palm),
            &g.joint_values,
        );
        let mut seen = 0;
        for c in &g.clearances {
            let link = robot.links.iter().find(|l| l.name == c.link).unwrap();
            let d = link
                .collision
                .iter()
                .map(|col| {
                    let o = &col.origin;
                    let origin: Frame = (
                        rpy_matrix(o.rpy[0], o.rpy[1], o.rpy[2]),
                        Vector3::new(o.xyz[0], o.xyz[1], o.xyz[2]) * 1000.0,
                    );
                    let pose = iso(&compose(&frames[&c.link], &origin));
                    piece_distance(&problem.object, &col.geometry, &pose)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                (d - c.distance).abs() < 1e-6,
                "{scene}: grasp {}, link {}: {d} recomputed, {} reported",
                g.id,
                c.link,
                c.distance
            );
            assert!(
                d >= -tol,
                "{scene}: grasp {}, link {} is {d} mm inside the object",
                g.id,
                c.link
            );
            least = least.min(d);
            seen += 1;
        }
        assert_eq!(
            seen,
            with_geometry.len(),
            "every link with geometry is checked"
        );
        // No two fingers' links, nor a finger's and the palm, intersect.
        for (a, b) in &checked {
            let d = pair_distance(&frames, a, b);
            assert!(
                d >= -tol,
                "{scene}: grasp {}: {a} and {b} intersect by {d}",
                g.id
            );
        }
        // Every contact's link touches.
        for contact in &g.contacts {
            if let Some(link) = &contact.link {
                let c = g.clearances.iter().find(|c| &c.link == link).unwrap();
                assert!(c.distance <= tol, "{link} touches at {}", c.distance);
            }
        }
    }
    assert!(
        least >= -tol && least < tol,
        "{scene}: least clearance {least}"
    );
}

/// (Also: no two fingers' links intersect, nor a finger's and the palm.)
#[test]
fn no_link_of_the_allegro_hand_enters_the_mug_in_any_reported_grasp() {
    check_example(
        "examples/mug_allegro.toml",
        "hands/wonik_allegro/allegro_hand_ros_v4/src/allegro_hand_description/allegro_hand_description_right.urdf",
        "palm_link",
        [0.0, std::f64::consts::FRAC_PI_2, 0.0],
    );
}

#[test]
fn no_link_of_the_franka_hand_enters_the_box_in_any_reported_grasp() {
    check_example(
        "examples/box_franka.toml",
        "hands/franka_panda_hand/dex-urdf/robots/hands/panda_gripper/panda_gripper_glb.urdf",
        "panda_hand",
        [0.0, 0.0, 0.0],
    );
}

/// The least signed distance of `finger`'s links at `s` with the hand at `pose`.
fn finger_distance(object: &Object, finger: &Finger, pose: &Isometry3, s: f64) -> f64 {
    let frames = finger.frames(s);
    finger
        .links()
        .iter()
        .flat_map(|l| l.shapes.iter().map(move |p| (l, p)))
        .map(|(l, p)| {
            let at = pose * frames[l.joints];
            match p {
                Fingertip::Ball { center, radius } => {
                    object.ball_contact(&(at * center), *radius).contact.dist
                }
                Fingertip::Shape { shape, pose } => {
                    object
                        .shape_contact(&**shape, &(at * pose), &DistanceSettings::default())
                        .contact
                        .dist
                }
            }
        })
        .fold(f64::INFINITY, f64::min)
}

/// Dense scans of the mug's grasps: no finger link touches the mug anywhere along its
/// closing motion before the reported stop (2 × 10⁴ points per finger), and the open hand
/// touches nothing on its way in before the approach's stop (2,000 points).
#[test]
fn no_earlier_touch_is_missed_along_the_closing_motions_and_the_approach() {
    let s = load_scene(
        &root().join("examples/mug_allegro.toml"),
        &SceneOverrides::default(),
    )
    .unwrap();
    let problem = &s.problem;
    let placements: Vec<Placement> = problem.placement_sets[0]
        .placements(0, &problem.hand.palm().point, &problem.object)
        .unwrap()
        .into_iter()
        .step_by(97)
        .collect();
    let r = search(
        &problem.object,
        &problem.hand,
        placements,
        &["around".into()],
        &problem.feasible,
        &|_| {},
    )
    .unwrap();
    assert!(r.grasps.len() >= 8, "{} grasps", r.grasps.len());
    let tol = problem.feasible.contact_tolerance * problem.hand.outer_radius();
    for g in &r.grasps {
        for (fi, finger) in problem.hand.fingers().iter().enumerate() {
            let stop = g.configuration[fi];
            let open = finger.open_s();
            let n = 20_000;
            for k in 0..n {
                let s = open + (stop - open) * k as f64 / n as f64;
                let d = finger_distance(&problem.object, finger, &g.hand_pose, s);
                assert!(
                    d > -tol,
                    "placement {}, finger {}: touches at s = {s} ({d}) before its stop {stop}",
                    g.placement,
                    finger.name()
                );
            }
        }
        // Backing the open hand out along its approach axis: clear all the way.
        let axis = g.hand_pose.rotation * Vector3::z();
        for k in 1..=2000 {
            let t = 400.0 * k as f64 / 2000.0;
            let pose = Translation3::from(-axis * t) * g.hand_pose;
            for finger in problem.hand.fingers() {
                let d = finger_distance(&problem.object, finger, &pose, finger.open_s());
                assert!(
                    d > -tol,
                    "placement {}: the open hand meets the mug {t} mm back",
                    g.placement
                );
            }
            for link in problem.hand.palm_links() {
                for p in &link.shapes {
                    let Fingertip::Shape { shape, pose: at } = p else {
                        panic!("the Allegro palm is a box")
                    };
                    let d = problem
                        .object
                        .shape_contact(&**shape, &(pose * at), &DistanceSettings::default())
                        .contact
                        .dist;
                    assert!(
                        d > -tol,
                        "placement {}: the palm meets the mug {t} mm back",
                        g.placement
                    );
                }
            }
        }
    }
}

/// The Barrett hand with its breakaway clutch (`distal = "continue"`, the bundled bottle
/// example): a finger's distal joint closes on past its <mimic> coupling (× 0.344) after the
/// proximal link touched, fingers make several contacts, and no link enters the bottle.
/// With `distal = "stop"` every distal joint keeps its coupling.
#[test]
fn the_barrett_clutch_closes_distal_joints_on_after_a_touch() {
    let path = root().join("examples/bottle_barrett.toml");
    let s = load_scene(&path, &SceneOverrides::default()).unwrap();
    let problem = &s.problem;
    assert_eq!(
        problem.feasible.distal,
        grasplan::feasible::Distal::Continue
    );
    let m = 0.3442622950819672;
    let tol = problem.feasible.contact_tolerance * problem.hand.outer_radius();
    let plan = |problem: &grasplan::problem::Problem| {
        search(
            &problem.object,
            &problem.hand,
            problem.placement_sets[0]
                .placements(0, &problem.hand.palm().point, &problem.object)
                .unwrap(),
            &["around".into()],
            &problem.feasible,
            &|_| {},
        )
        .unwrap()
    };
    let r = plan(problem);
    assert!(r.grasps.len() > 300, "{}", r.grasps.len());
    let (mut continued, mut several) = (0, 0);
    for g in &r.grasps {
        for c in &g.clearances {
            assert!(c.distance >= -tol, "{c:?}");
        }
        for (fi, values) in g.joint_values.iter().enumerate() {
            let (p, d) = (values[values.len() - 2], values[values.len() - 1]);
            assert!(
                d >= m * p - 1e-12,
                "a distal joint never opens: {d} < {m} × {p}"
            );
            continued += usize::from(d > m * p + 1e-6);
            several += usize::from(g.fingers.iter().filter(|c| c.finger == fi).count() > 1);
        }
    }
    assert!(
        continued > 100 && several > 100,
        "{continued} continued, {several} with several contacts"
    );
    let mut stop = problem.clone();
    stop.feasible.distal = grasplan::feasible::Distal::Stop;
    for g in &plan(&stop).grasps {
        for values in &g.joint_values {
            let (p, d) = (values[values.len() - 2], values[values.len() - 1]);
            assert!((d - m * p).abs() < 1e-12, "{d} vs {m} × {p}");
        }
    }
}

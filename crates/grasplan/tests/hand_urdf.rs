//! Hands from URDF files and their manifests: the paper's hand as URDF is the paper's hand
//! file to the last bit and plans the bulb and the bottle to the same reports; the Barrett
//! BH8-280's kinematics agree with a second computation composing the file's transforms
//! step by step (explicit roll-pitch-yaw matrices and Rodrigues rotations); malformed robot
//! files and manifests are errors naming the file, the element or field and the line.

use grasplan::files::hand::{describe_hand, load_any_hand, load_hand};
use grasplan::files::robot::{load_robot, urdf::parse_urdf};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::files::LengthUnit;
use grasplan::hand::Fingertip;
use grasplan::plan::Planner;
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn barrett() -> PathBuf {
    root().join("hands/barrett_bh280/derived/bh_alone.urdf")
}

#[test]
fn the_paper_hand_as_urdf_is_the_paper_hand_file_to_the_last_bit() {
    let toml = load_hand(
        &root().join("examples/hands/paper_hand.toml"),
        LengthUnit::Millimetre,
    )
    .unwrap();
    let (urdf, warnings) = load_any_hand(
        &root().join("examples/hands/paper_hand.urdf"),
        LengthUnit::Millimetre,
    )
    .unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(urdf.name(), toml.name());
    assert_eq!(urdf.palm(), toml.palm());
    assert_eq!(urdf.coupling(), toml.coupling());
    for (a, b) in urdf.fingers().iter().zip(toml.fingers()) {
        assert_eq!(a.name(), b.name());
        assert_eq!(a.joints(), b.joints());
        assert_eq!(a.direction(), b.direction());
        assert_eq!(a.s_range(), b.s_range());
        assert_eq!(a.speed_bound().to_bits(), b.speed_bound().to_bits());
        match (a.tip(), b.tip()) {
            (
                Fingertip::Ball { center, radius },
                Fingertip::Ball {
                    center: c2,
                    radius: r2,
                },
            ) => assert!(center == c2 && radius == r2),
            _ => panic!("ball fingertips expected"),
        }
    }
}

#[test]
fn the_paper_hand_as_urdf_plans_the_bulb_and_the_bottle_to_the_same_reports() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["bulb", "bottle"] {
        let path = root().join(format!("examples/{name}.toml"));
        let text = std::fs::read_to_string(&path).unwrap();
        let urdf = root().join("examples/hands/paper_hand.urdf");
        let with_urdf = text.replace(
            "hand = \"hands/paper_hand.toml\"",
            &format!("hand = {:?}", urdf.display().to_string()),
        );
        assert_ne!(text, with_urdf);
        let copy = dir.path().join(format!("{name}.toml"));
        std::fs::write(&copy, with_urdf).unwrap();
        let report = |p: &Path| {
            let s = load_scene(p, &SceneOverrides::default()).unwrap();
            let plan = Planner::default().plan(&s.problem).unwrap();
            let mut v = serde_json::to_value(plan.report(&s.problem, None)).unwrap();
            v.as_object_mut().unwrap().remove("timing");
            v
        };
        assert_eq!(report(&path), report(&copy), "{name}");
    }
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

/// Reads `<origin xyz rpy>` of joint `name` from the URDF text itself.
fn origin_of(text: &str, name: &str) -> (Vector3<f64>, [f64; 3]) {
    let at = text.find(&format!("<joint name=\"{name}\"")).unwrap();
    let block = &text[at..at + text[at..].find("</joint>").unwrap()];
    let attr = |key: &str| -> Vec<f64> {
        let o = &block[block.find("<origin").unwrap()..];
        let s = &o[o.find(&format!("{key}=\"")).unwrap() + key.len() + 2..];
        s[..s.find('"').unwrap()]
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect()
    };
    let xyz = attr("xyz");
    let rpy = attr("rpy");
    (
        Vector3::new(xyz[0], xyz[1], xyz[2]),
        [rpy[0], rpy[1], rpy[2]],
    )
}

#[test]
fn barrett_kinematics_agree_with_the_files_transforms_composed_step_by_step() {
    let text = std::fs::read_to_string(barrett()).unwrap();
    let hand = load_robot(&barrett(), LengthUnit::Metre).unwrap();
    // Finger 3: bh_base_link → j32 → finger_32 → j33 (mimic × 0.344…) → finger_33.
    // Fingers 1 and 2: base → j11/j21 (spread, held at 0) → j12/j22 → j13/j23.
    let chains = [
        ["bh_j11_joint", "bh_j12_joint", "bh_j13_joint"].as_slice(),
        &["bh_j21_joint", "bh_j22_joint", "bh_j23_joint"],
        &["bh_j32_joint", "bh_j33_joint"],
    ];
    let axis = Vector3::new(0.0, 0.0, -1.0);
    let m = 0.3442622950819672;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(14);
    for (finger, chain) in hand.hand.fingers().iter().zip(chains) {
        assert_eq!(hand.joint_names[0].len(), 3);
        for _ in 0..50 {
            let s = rng.random_range(0.0..2.44);
            let values: Vec<f64> = match chain.len() {
                3 => vec![0.0, s, m * s],
                _ => vec![s, m * s],
            };
            let (mut r, mut p) = (Matrix3::identity(), Vector3::zeros());
            for (name, q) in chain.iter().zip(&values) {
                let (xyz, rpy) = origin_of(&text, name);
                p += r * xyz;
                r = r * rpy_matrix(rpy[0], rpy[1], rpy[2]) * rodrigues(axis, *q);
            }
            let pose = finger.link_pose(s);
            let r2 = pose.rotation.to_rotation_matrix().into_inner();
            assert!((r2 - r).abs().max() < 1e-9, "{} at s = {s}", finger.name());
            assert!((pose.translation.vector - p).abs().max() < 1e-9);
            let q: Vec<f64> = finger.joint_values(s).collect();
            for (a, b) in q.iter().zip(&values) {
                assert!((a - b).abs() < 1e-12);
            }
        }
    }
    // The summary names the file's joints.
    let d = describe_hand(&barrett(), LengthUnit::Millimetre).unwrap();
    assert_eq!(d.fingers.len(), 3);
    assert_eq!(d.fingers[2].joints[1].name, "bh_j33_joint");
    assert_eq!(d.fingers[2].joints[1].ratio, m);
    assert_eq!(d.fingers[0].joints[0].ratio, 0.0);
    // bh_j21_joint follows bh_j11_joint of finger 1, held open: held too.
    assert_eq!(
        (d.fingers[1].joints[0].ratio, d.fingers[1].joints[0].offset),
        (0.0, 0.0)
    );
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
}

/// A robot file and its manifest written into `dir`: the paper hand's, with `urdf` and
/// `manifest` replacing the originals' texts.
fn write_pair(dir: &Path, urdf: &str, manifest: &str) -> PathBuf {
    std::fs::write(dir.join("hand.urdf"), urdf).unwrap();
    std::fs::write(dir.join("hand.grasplan.toml"), manifest).unwrap();
    dir.join("hand.urdf")
}

#[test]
fn malformed_robot_files_and_manifests_name_file_element_and_line() {
    let urdf = std::fs::read_to_string(root().join("examples/hands/paper_hand.urdf")).unwrap();
    let manifest = std::fs::read_to_string(root().join("examples/hands/paper_hand.grasplan.toml"))
        .unwrap()
        .replace("robot = \"paper_hand.urdf\"", "robot = \"hand.urdf\"");
    // (what is mutated, in the URDF (true) or the manifest, from, to, the message's words,
    // whether the error names the robot file (else the manifest)).
    let cases: &[(bool, &str, &str, &str, bool)] = &[
        (
            true,
            "type=\"revolute\"",
            "type=\"floating\"",
            "floating joint cannot be part",
            true,
        ),
        (
            true,
            "type=\"revolute\"",
            "type=\"planar\"",
            "planar joint",
            true,
        ),
        (
            true,
            "type=\"revolute\"",
            "type=\"ball\"",
            "unknown joint type `ball`",
            true,
        ),
        (
            true,
            "type=\"revolute\"",
            "",
            "missing attribute `type`",
            true,
        ),
        (
            true,
            "<joint name=\"hinge_1\"",
            "<joint",
            "missing attribute `name`",
            true,
        ),
        (
            true,
            "<axis xyz=\"0 1 0\"/>",
            "<axis xyz=\"0 0 0\"/>",
            "non-zero",
            true,
        ),
        (
            true,
            "<axis xyz=\"0 1 0\"/>",
            "<axis xyz=\"NaN 1 0\"/>",
            "not a finite number",
            true,
        ),
        (
            true,
            "<axis xyz=\"0 1 0\"/>",
            "<axis xyz=\"0 1\"/>",
            "needs 3 numbers",
            true,
        ),
        (
            true,
            "<axis xyz=\"0 1 0\"/>",
            "<axis xyz=\"0 1 0\" rpy=\"0 0 0\"/>",
            "unsupported attribute `rpy`",
            true,
        ),
        (true, "lower=\"0\"", "lower=\"2\"", "inverted", true),
        (
            true,
            "<limit lower=\"0\" upper=\"1.5707963267948966\" effort=\"1\" velocity=\"1\"/>",
            "",
            "needs <limit",
            true,
        ),
        (
            true,
            "upper=\"1.5707963267948966\"",
            "upper=\"inf\"",
            "not a finite number",
            true,
        ),
        (
            true,
            "<origin xyz=\"0.01 0 0\" rpy=\"0 0 0\"/>",
            "<origin xyz=\"0.01 0 0\" rpy=\"0 0\"/>",
            "needs 3 numbers",
            true,
        ),
        (
            true,
            "<child link=\"finger_1\"/>",
            "<child link=\"finger_9\"/>",
            "link `finger_9`, which does not exist",
            true,
        ),
        (
            true,
            "<parent link=\"palm\"/><child link=\"finger_1\"/>",
            "<parent link=\"finger_1\"/><child link=\"finger_1\"/>",
            "from a link to itself",
            true,
        ),
        (
            true,
            "<child link=\"finger_2\"/>",
            "<child link=\"finger_1\"/>",
            "two parents",
            true,
        ),
        (
            true,
            "<parent link=\"palm\"/><child link=\"finger_1\"/>",
            "<parent link=\"finger_2\"/><child link=\"palm\"/>",
            "on a loop of joints",
            true,
        ),
        (
            true,
            "<parent link=\"palm\"/><child link=\"finger_1\"/>",
            "<parent link=\"finger_1\"/><child link=\"palm\"/>",
            "not below the palm link",
            false,
        ),
        (
            true,
            "<link name=\"palm\"/>",
            "<link name=\"palm\"/><link name=\"extra\"/>",
            "2 trees",
            true,
        ),
        (
            true,
            "<link name=\"palm\"/>",
            "<link name=\"palm\"/><link name=\"palm\"/>",
            "a second link named `palm`",
            true,
        ),
        (
            true,
            "<sphere radius=\"0.005\"/>",
            "<sphere radius=\"-0.005\"/>",
            "must be > 0",
            true,
        ),
        (
            true,
            "<sphere radius=\"0.005\"/>",
            "<sphere/>",
            "missing attribute `radius`",
            true,
        ),
        (
            true,
            "<sphere radius=\"0.005\"/>",
            "<torus radius=\"0.005\"/>",
            "unsupported shape <torus>",
            true,
        ),
        (
            true,
            "<sphere radius=\"0.005\"/>",
            "<mesh filename=\"tip.stl\"/>",
            "does not exist",
            true,
        ),
        (
            true,
            "<sphere radius=\"0.005\"/>",
            "<mesh filename=\"package://x/tip.stl\"/>",
            "package `x` is not in the manifest",
            true,
        ),
        (
            true,
            "<axis xyz=\"0 1 0\"/>",
            "<axis xyz=\"0 1 0\"/><mimic joint=\"hinge_9\"/>",
            "names joint `hinge_9`",
            true,
        ),
        (
            true,
            "<axis xyz=\"0 1 0\"/>",
            "<axis xyz=\"0 1 0\"/><mimic joint=\"hinge_1\"/>",
            "cycle of <mimic>",
            true,
        ),
        (
            true,
            "<link name=\"palm\"/>",
            "<link name=\"palm\"><sensor/></link>",
            "unsupported element <sensor>",
            true,
        ),
        (
            true,
            "<robot name=",
            "<robt name=",
            "not well-formed XML",
            true,
        ),
        (
            true,
            "<robot name=\"paper_three_finger_hand\">",
            "<robot name=\"x\"><gripper/>",
            "unsupported element <gripper>",
            true,
        ),
        (
            false,
            "palm = { link = \"palm\"",
            "palm = { link = \"hand\"",
            "no link `hand`",
            false,
        ),
        (
            false,
            "distal = \"finger_1\"",
            "distal = \"finger_7\"",
            "no link `finger_7`",
            false,
        ),
        (
            false,
            "distal = \"finger_1\"",
            "distal = \"palm\"",
            "no movable joint",
            false,
        ),
        (
            false,
            "direction = [-0.8660254037844386, 0, 0.5]\n",
            "direction = [0, 0, 0]\n",
            "direction d",
            false,
        ),
        (
            false,
            "schema = \"grasplan-hand-manifest/1\"",
            "schema = \"grasplan-hand-manifest/2\"",
            "expected \"grasplan-hand-manifest/1\"",
            false,
        ),
        (
            false,
            "coupling = \"shared\"",
            "coupling = \"shared\"\ncolour = \"red\"",
            "unknown field `colour`",
            false,
        ),
        (
            false,
            "robot = \"hand.urdf\"",
            "robot = \"other.urdf\"",
            "field `robot`: the robot file",
            false,
        ),
        (
            false,
            "distal = \"finger_1\"\n",
            "distal = \"finger_1\"\nclose = [{ joint = \"hinge_2\" }]\n",
            "not on the chain",
            false,
        ),
        (
            false,
            "distal = \"finger_1\"\n",
            "distal = \"finger_1\"\nclose = [{ joint = \"hinge_1\", rate = 0 }]\n",
            "rate must be > 0",
            false,
        ),
        (
            false,
            "distal = \"finger_1\"\n",
            "distal = \"finger_1\"\ntip = 3\n",
            "no 3",
            false,
        ),
    ];
    assert!(cases.len() >= 30);
    for (i, (in_urdf, from, to, says, names_robot)) in cases.iter().enumerate() {
        let dir = tempfile::tempdir().unwrap();
        let (u, m) = if *in_urdf {
            assert!(urdf.contains(from), "case {i}: `{from}` is not in the URDF");
            (urdf.replacen(from, to, 1), manifest.clone())
        } else {
            assert!(
                manifest.contains(from),
                "case {i}: `{from}` is not in the manifest"
            );
            (urdf.clone(), manifest.replacen(from, to, 1))
        };
        let robot = write_pair(dir.path(), &u, &m);
        let e = match load_any_hand(&robot, LengthUnit::Millimetre) {
            Ok(_) => panic!("case {i} ({from} -> {to}): loaded"),
            Err(e) => e,
        };
        let text = e.to_string();
        assert!(text.contains(says), "case {i} ({from} -> {to}): {text}");
        let named = if *names_robot {
            robot.clone()
        } else {
            dir.path().join("hand.grasplan.toml")
        };
        if !text.contains("cannot read") {
            assert_eq!(e.path, named, "case {i}: {text}");
        }
        if *in_urdf && !text.contains("does not exist") {
            assert!(e.line.is_some(), "case {i}: no line: {text}");
        }
    }
}

#[test]
fn a_robot_file_needs_its_manifest_and_lines_are_those_of_the_element() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = std::fs::read_to_string(root().join("examples/hands/paper_hand.urdf")).unwrap();
    std::fs::write(dir.path().join("alone.urdf"), &urdf).unwrap();
    let e = load_any_hand(&dir.path().join("alone.urdf"), LengthUnit::Millimetre).unwrap_err();
    assert!(
        e.to_string().contains("alone.grasplan.toml does not exist"),
        "{e}"
    );
    // The line of a bad element is its own.
    let bad = urdf.replace("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>");
    let line = bad
        .lines()
        .position(|l| l.contains("<axis xyz=\"0 0 0\"/>"))
        .unwrap()
        + 1;
    let e = parse_urdf(Path::new("x.urdf"), &bad).unwrap_err();
    assert_eq!(e.line, Some(line), "{e}");
    assert!(
        e.to_string().contains("<joint name=\"hinge_1\"> <axis>"),
        "{e}"
    );
}

/// The URDF reader agrees with urdf-rs (the crate that reads URDF generally) on every
/// joint of the bundled URDF files: kind, parent, child, origin, axis, limits and mimic.
#[test]
fn the_urdf_reader_agrees_with_urdf_rs_on_the_bundled_files() {
    for file in [
        root().join("examples/hands/paper_hand.urdf"),
        barrett(),
        root().join("hands/franka_panda_hand/dex-urdf/robots/hands/panda_gripper/panda_gripper_glb.urdf"),
        root().join("hands/wonik_allegro/allegro_hand_ros_v4/src/allegro_hand_description/allegro_hand_description_right.urdf"),
    ] {
        let text = std::fs::read_to_string(&file).unwrap();
        let ours = parse_urdf(&file, &text).unwrap();
        let theirs = urdf_rs::read_from_string(&text).unwrap();
        assert_eq!(ours.name, theirs.name);
        assert_eq!(ours.links.len(), theirs.links.len());
        assert_eq!(ours.joints.len(), theirs.joints.len());
        for (a, b) in ours.joints.iter().zip(&theirs.joints) {
            assert_eq!(a.name, b.name);
            assert_eq!(a.parent, b.parent.link);
            assert_eq!(a.child, b.child.link);
            let kind = match b.joint_type {
                urdf_rs::JointType::Revolute => {
                    grasplan::files::robot::urdf::UrdfJointKind::Revolute
                }
                urdf_rs::JointType::Continuous => {
                    grasplan::files::robot::urdf::UrdfJointKind::Continuous
                }
                urdf_rs::JointType::Prismatic => {
                    grasplan::files::robot::urdf::UrdfJointKind::Prismatic
                }
                urdf_rs::JointType::Fixed => grasplan::files::robot::urdf::UrdfJointKind::Fixed,
                ref t => panic!("{t:?} in a bundled hand"),
            };
            assert_eq!(a.kind, kind, "{}", a.name);
            let t = a.origin.translation.vector;
            for i in 0..3 {
                assert_eq!(t[i], b.origin.xyz[i], "{}", a.name);
            }
            let r = a.origin.rotation.to_rotation_matrix().into_inner();
            let rpy = b.origin.rpy;
            assert!(
                (r - rpy_matrix(rpy[0], rpy[1], rpy[2])).abs().max() < 1e-15,
                "{}",
                a.name
            );
            let axis = Vector3::new(b.axis.xyz[0], b.axis.xyz[1], b.axis.xyz[2]);
            if a.kind != grasplan::files::robot::urdf::UrdfJointKind::Fixed {
                assert!((a.axis - axis.normalize()).norm() < 1e-15, "{}", a.name);
            }
            if let Some((lo, hi)) = a.limits {
                assert_eq!((lo, hi), (b.limit.lower, b.limit.upper), "{}", a.name);
            }
            match (&a.mimic, &b.mimic) {
                (None, None) => {}
                (Some(m), Some(n)) => {
                    assert_eq!(m.joint, n.joint);
                    assert_eq!(m.multiplier, n.multiplier.unwrap_or(1.0));
                    assert_eq!(m.offset, n.offset.unwrap_or(0.0));
                }
                _ => panic!("{}: mimic differs", a.name),
            }
        }
        for (a, b) in ours.links.iter().zip(&theirs.links) {
            assert_eq!(a.name, b.name);
            assert_eq!(a.collision.len(), b.collision.len(), "{}", a.name);
            assert_eq!(a.visual.len(), b.visual.len(), "{}", a.name);
        }
    }
}

/// A scene in `dir` of `hand` holding one part of `shape`, approached from `directions`
/// directions rolled in steps of `step` degrees, with a wrench box to hold.
fn scene_with(
    dir: &Path,
    hand: &Path,
    name: &str,
    shape: &str,
    directions: usize,
    step: usize,
) -> PathBuf {
    let scene = dir.join(format!("{name}.toml"));
    let text = format!(
        "schema = \"grasplan-scene/1\"\nname = \"{name}\"\nunits = {{ length = \"mm\", angle = \"deg\" }}\n\
         hand = {:?}\n[[object.part]]\nname = \"{name}\"\nshape = {shape}\n\
         [[placements]]\nname = \"around\"\npatch = {{ kind = \"approach\", directions = \"fibonacci\", count = {directions} }}\n\
         theta = {{ start = 0, stop = 360, step = {step} }}\n[contact]\nmodel = \"linearized\"\nedges = 8\n\
         mu = 0.5\nf_max = 10\ntangent_basis = \"centroid\"\n[[task]]\nname = \"hold\"\nkind = \"box\"\n\
         lower = [-1, -1, -1, -10, -10, -10]\nupper = [1, 1, 1, 10, 10, 10]\n",
        hand.display().to_string()
    );
    std::fs::write(&scene, text).unwrap();
    scene
}

/// The Allegro hand (four fingers, 16 joints, spheres on fixed tip links) loads with its
/// held and closing joints as its manifest says, and grasps a ball.
#[test]
fn the_allegro_hand_loads_and_grasps_a_ball() {
    let file = root().join(
        "hands/wonik_allegro/allegro_hand_ros_v4/src/allegro_hand_description/allegro_hand_description_right.urdf",
    );
    let d = describe_hand(&file, LengthUnit::Millimetre).unwrap();
    assert_eq!(d.fingers.len(), 4);
    assert_eq!(d.fingers.iter().map(|f| f.joints.len()).sum::<usize>(), 16);
    let thumb = &d.fingers[3];
    assert_eq!(
        (thumb.joints[0].ratio, thumb.joints[0].offset),
        (0.0, 1.396)
    );
    assert_eq!(thumb.tip, "ball");
    assert!((thumb.tip_radius - 12.0).abs() < 1e-12);
    // The palm's +x is the approach axis: the palm point is 11.1 mm along it.
    assert!((d.palm_point[2] - 11.1).abs() < 1e-9, "{:?}", d.palm_point);
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_with(
        dir.path(),
        &file,
        "ball",
        "{ kind = \"ball\", radius = 40 }",
        10,
        90,
    );
    let s = load_scene(&scene, &SceneOverrides::default()).unwrap();
    let plan = Planner::default().plan(&s.problem).unwrap();
    assert!(!plan.result.search.grasps.is_empty());
    assert!(plan.result.tasks[0].optimum.is_some());
}

/// The Franka hand (URDF twin): two prismatic jaws, the second following the first by
/// `<mimic>` across chains, closing from 40 mm open at one shared rate in millimetres, the
/// pads (a chosen collision box) as fingertips. Closing to first contact (the default for a
/// hand with link geometry), each jaw stops at its own first touch (a gripper centring a
/// free box), so that both jaws grip the box from opposite sides.
#[test]
fn the_franka_hand_closes_both_jaws_together_and_grasps_a_box() {
    let file = root()
        .join("hands/franka_panda_hand/dex-urdf/robots/hands/panda_gripper/panda_gripper_glb.urdf");
    let d = describe_hand(&file, LengthUnit::Millimetre).unwrap();
    assert_eq!(d.coupling, "shared");
    for f in &d.fingers {
        assert_eq!(f.joints[0].kind, "prismatic");
        assert_eq!((f.joints[0].ratio, f.joints[0].offset), (-1.0, 40.0));
        assert_eq!(f.closing_range[1], 40.0);
        assert_eq!(f.tip, "shape");
    }
    // Open, the pads' reference points are 2 × (40 + 7.58) mm apart; closed, 2 × 7.58 mm.
    let gap = |a: [f64; 3], b: [f64; 3]| (a[1] - b[1]).abs();
    assert!((gap(d.fingers[0].tip_open, d.fingers[1].tip_open) - 95.16).abs() < 1e-9);
    assert!((gap(d.fingers[0].tip_closed, d.fingers[1].tip_closed) - 15.16).abs() < 1e-9);
    let dir = tempfile::tempdir().unwrap();
    let box_shape = "{ kind = \"box\", half_extents = [15, 15, 40] }";
    let scene = scene_with(dir.path(), &file, "box", box_shape, 40, 30);
    let s = load_scene(&scene, &SceneOverrides::default()).unwrap();
    let plan = Planner::default().plan(&s.problem).unwrap();
    let grasps = &plan.result.search.grasps;
    assert!(!grasps.is_empty());
    let mut both = 0;
    for g in grasps {
        let jaw = |f: usize| g.fingers.iter().filter(move |c| c.finger == f);
        for a in jaw(0) {
            for b in jaw(1) {
                // Opposite sides of the box: opposite normals n, the contacts as far apart
                // along n as the box is wide along it, 2 (15 |n_x| + 15 |n_y| + 40 |n_z|)
                // (on faces, 30 or 80 mm; at edges in between).
                if a.inward_normal.dot(&b.inward_normal) < -1.0 + 1e-9 {
                    let n = a.inward_normal;
                    let width = -(a.position - b.position).dot(&n);
                    let expected = 2.0 * (15.0 * n.x.abs() + 15.0 * n.y.abs() + 40.0 * n.z.abs());
                    assert!((width - expected).abs() < 1e-3, "{width} vs {expected}");
                    both += 1;
                }
            }
        }
    }
    assert!(both > grasps.len() / 4, "{both} of {} grasps", grasps.len());
    assert!(plan.result.tasks[0].optimum.is_some());
}

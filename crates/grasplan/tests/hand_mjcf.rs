//! Hands from MJCF files: the paper's hand as MJCF plans the bulb and the bottle as its
//! URDF twin does, to the last bit; the Franka hand of MuJoCo Menagerie moves its jaws as
//! its URDF twin does; a small hand using MJCF's defaults, childclass, degrees, extrinsic Euler
//! angles, axis-angle, a joint off its body's origin, `fromto` and a linear
//! `<equality><joint>` agrees with a second computation composing its transforms by hand;
//! unsupported or malformed elements are errors naming the element and its line.

use grasplan::files::hand::load_any_hand;
use grasplan::files::LengthUnit;
use grasplan::hand::Fingertip;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn the_franka_hand_in_mjcf_moves_its_jaws_as_its_urdf_twin() {
    let (mjcf, warnings) = load_any_hand(
        &root().join("hands/franka_panda_hand/mujoco_menagerie/hand.xml"),
        LengthUnit::Millimetre,
    )
    .unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    let (urdf, _) = load_any_hand(
        &root().join(
            "hands/franka_panda_hand/dex-urdf/robots/hands/panda_gripper/panda_gripper_glb.urdf",
        ),
        LengthUnit::Millimetre,
    )
    .unwrap();
    assert_eq!(mjcf.fingers().len(), 2);
    assert_eq!(mjcf.coupling(), urdf.coupling());
    assert_eq!(mjcf.palm(), urdf.palm());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for (a, b) in mjcf.fingers().iter().zip(urdf.fingers()) {
        assert_eq!(a.s_range(), b.s_range());
        for _ in 0..50 {
            let s = rng.random_range(a.s_range().0..=a.s_range().1);
            // The jaws' frames (the finger bodies' origins) at the same opening; the two
            // files' pad boxes differ, their frames must not.
            let (pa, pb) = (
                a.link_pose(s).translation.vector,
                b.link_pose(s).translation.vector,
            );
            assert!(
                (pa - pb).norm() < 1e-9,
                "{} at s = {s}: {pa:?} against {pb:?}",
                a.name()
            );
        }
    }
    // The pad: the left jaw's box centre 5.5 mm beyond its frame in y, 44.5 mm in z.
    let left = &mjcf.fingers()[0];
    let Fingertip::Shape { pose, .. } = left.tip() else {
        panic!("a box pad")
    };
    assert!((pose.translation.vector - Vector3::new(0.0, 5.5, 44.5)).norm() < 1e-9);
}

const SMALL: &str = r#"<mujoco model="small">
  <compiler angle="degree" eulerseq="XYZ"/>
  <default>
    <joint axis="1 0 0" range="0 90" damping="0.1"/>
    <default class="tip">
      <geom type="sphere" size="0.005"/>
    </default>
  </default>
  <worldbody>
    <body name="palm">
      <geom type="box" size="0.02 0.02 0.005"/>
      <body name="prox" pos="0.01 0 0.02" euler="10 20 30">
        <joint name="j1" pos="0 0 0.003"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.03" size="0.004"/>
        <body name="dist" pos="0 0 0.03" axisangle="0 1 0 15" childclass="tip">
          <joint name="j2" axis="0 1 0" range="-10 80"/>
          <geom pos="0 0 0.02"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint joint1="j2" joint2="j1" polycoef="0.1 0.5 0 0 0"/>
  </equality>
</mujoco>
"#;

const SMALL_MANIFEST: &str = r#"schema = "grasplan-hand-manifest/1"
robot = "small.xml"
name = "small"
coupling = "independent"
palm = { link = "palm", point = [0, 0, 0.005] }

[[finger]]
name = "one"
distal = "dist"
direction = [0, 0, 1]
tip = 0
open = { j1 = 0 }
close = [{ joint = "j1", toward = "upper" }]
"#;

fn write_small(dir: &Path, xml: &str) -> PathBuf {
    std::fs::write(dir.join("small.xml"), xml).unwrap();
    std::fs::write(dir.join("small.grasplan.toml"), SMALL_MANIFEST).unwrap();
    dir.join("small.xml")
}

#[test]
fn a_small_mjcf_hand_agrees_with_its_transforms_composed_by_hand() {
    let dir = tempfile::tempdir().unwrap();
    let (hand, _) = load_any_hand(&write_small(dir.path(), SMALL), LengthUnit::Metre).unwrap();
    let finger = &hand.fingers()[0];
    let deg = std::f64::consts::PI / 180.0;
    assert!((finger.s_range().1 - 90.0 * deg).abs() < 1e-12);
    let Fingertip::Ball { center, radius } = finger.tip() else {
        panic!("a sphere tip")
    };
    assert!((radius - 0.005).abs() < 1e-15);
    let rx = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a);
    let ry = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a);
    let rz = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a);
    let tr = |x: f64, y: f64, z: f64| {
        Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
    };
    let rot = |q: UnitQuaternion<f64>| Isometry3::from_parts(Translation3::identity(), q);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for _ in 0..100 {
        let s = rng.random_range(0.0..=90.0 * deg);
        let j1 = s;
        let j2 = 0.1 + 0.5 * j1;
        // Extrinsic X, Y, Z: R = Rz(30°) Ry(20°) Rx(10°); the hinge j1 turns about the line
        // through its pos (0, 0, 0.003) of the body.
        let prox = tr(0.01, 0.0, 0.02) * rot(rz(30.0 * deg) * ry(20.0 * deg) * rx(10.0 * deg));
        let hinge = tr(0.0, 0.0, 0.003) * rot(rx(j1)) * tr(0.0, 0.0, -0.003);
        let dist = tr(0.0, 0.0, 0.03) * rot(ry(15.0 * deg)) * rot(ry(j2));
        let want = prox * hinge * dist * Point3::new(0.0, 0.0, 0.02);
        let got = finger.link_pose(s) * center;
        assert!(
            (got - want).norm() < 1e-12,
            "s = {s}: {got:?} against {want:?}"
        );
    }
}

#[test]
fn unsupported_and_malformed_mjcf_elements_are_errors_naming_element_and_line() {
    let cases: &[(&str, &str, &str)] = &[
        (
            r#"polycoef="0.1 0.5 0 0 0""#,
            r#"polycoef="0.1 0.5 0.2 0 0""#,
            "nonlinear coupling",
        ),
        (
            "  </equality>",
            "    <connect body1=\"prox\" body2=\"dist\" anchor=\"0 0 0\"/>\n  </equality>",
            "unsupported element <connect>",
        ),
        (
            r#"<joint name="j1" pos="0 0 0.003"/>"#,
            r#"<joint name="j1" type="ball"/>"#,
            "joint type `ball`",
        ),
        (
            r#"<geom pos="0 0 0.02"/>"#,
            r#"<geom class="nope" pos="0 0 0.02"/>"#,
            "no default class `nope`",
        ),
        (
            r#"<joint name="j2" axis="0 1 0" range="-10 80"/>"#,
            r#"<joint name="j2" axis="0 1 0" range="-10 80"/><joint name="j3"/>"#,
            "has 2 joints",
        ),
        (
            r#"<joint name="j1" pos="0 0 0.003"/>"#,
            r#"<joint name="j1" spin="1"/>"#,
            "unsupported attribute `spin`",
        ),
        (
            "  <worldbody>",
            "  <include file=\"x.xml\"/>\n  <worldbody>",
            "unsupported element <include>",
        ),
        (
            r#"axisangle="0 1 0 15""#,
            r#"axisangle="0 0 0 15""#,
            "a zero axis",
        ),
        (
            r#"euler="10 20 30""#,
            r#"euler="10 20 30" quat="1 0 0 0""#,
            "more than one orientation",
        ),
        (
            r#"range="0 90""#,
            r#"range="0 90" foo="1""#,
            "unsupported attribute `foo` (from default class `main`)",
        ),
    ];
    for (from, to, want) in cases {
        assert!(SMALL.contains(from), "{from}");
        let dir = tempfile::tempdir().unwrap();
        let file = write_small(dir.path(), &SMALL.replacen(from, to, 1));
        let e = load_any_hand(&file, LengthUnit::Metre).unwrap_err();
        let text = e.to_string();
        assert!(text.contains(want), "{want}: {text}");
        assert!(e.line.is_some(), "{want}: no line in {text}");
        assert!(text.contains("small.xml"), "{text}");
    }
}

/// The scene `name` of the examples with its hand replaced by `hand` (an absolute path),
/// written into `dir`.
fn scene_with_hand(dir: &Path, name: &str, hand: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("examples").join(name))
        .unwrap()
        .replace("hands/paper_hand.toml", &hand.display().to_string());
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn the_paper_hand_as_mjcf_plans_the_bulb_and_the_bottle_as_its_urdf_twin_to_the_last_bit() {
    use grasplan::files::scene::{load_scene, SceneOverrides};
    use grasplan::plan::Planner;
    let dir = tempfile::tempdir().unwrap();
    let hands = root().join("examples/hands");
    for (name, grasps) in [("bulb.toml", 216), ("bottle.toml", 64)] {
        let plan = |hand: &str| {
            let scene = load_scene(
                &scene_with_hand(dir.path(), name, &hands.join(hand)),
                &SceneOverrides::default(),
            )
            .unwrap();
            Planner::default().plan(&scene.problem).unwrap()
        };
        let (mjcf, urdf) = (plan("paper_hand_mjcf.xml"), plan("paper_hand.urdf"));
        assert_eq!(mjcf.result.search.grasps.len(), grasps, "{name}");
        assert_eq!(urdf.result.search.grasps.len(), grasps, "{name}");
        for (a, b) in mjcf
            .result
            .search
            .grasps
            .iter()
            .zip(&urdf.result.search.grasps)
        {
            assert_eq!(a.placement, b.placement);
            for (f, g) in a.fingers.iter().zip(&b.fingers) {
                assert_eq!(f.position, g.position, "{name}");
            }
        }
        for (x, y) in mjcf.result.tasks.iter().zip(&urdf.result.tasks) {
            let (x, y) = (x.optimum.as_ref().unwrap(), y.optimum.as_ref().unwrap());
            assert_eq!(
                (x.grasp, x.critical_index),
                (y.grasp, y.critical_index),
                "{name}"
            );
            assert!(
                (x.q - y.q).abs() <= 1e-12 * x.q,
                "{name}: {} against {}",
                x.q,
                y.q
            );
        }
    }
}

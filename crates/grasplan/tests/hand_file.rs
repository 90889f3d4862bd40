//! The hand file format: the bundled paper hand, and clear errors for bad files.

use grasplan::files::hand::{load_hand, parse_hand};
use grasplan::files::LengthUnit;
use grasplan::hand::HandModel;
use std::path::{Path, PathBuf};

fn paper_hand_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/hands/paper_hand.toml")
}

#[test]
fn bundled_paper_hand_file_matches_the_paper_hand_model() {
    let from_file = load_hand(&paper_hand_path(), LengthUnit::Millimetre).unwrap();
    let built = HandModel::paper_hand();
    assert_eq!(from_file.fingers().len(), 3);
    for (a, b) in from_file.fingers().iter().zip(built.fingers()) {
        assert_eq!(a.s_range().0, b.s_range().0);
        assert!((a.s_range().1 - b.s_range().1).abs() < 1e-15);
        for k in 0..=20 {
            let s = k as f64 * 0.075;
            assert!((a.tip_point(s) - b.tip_point(s)).norm() < 1e-12);
            assert!(
                (a.tip_direction(s).into_inner() - b.tip_direction(s).into_inner()).norm() < 1e-12
            );
        }
    }
    assert!((from_file.palm().point - built.palm().point).norm() < 1e-15);
}

#[test]
fn hand_file_in_metres_is_converted_to_millimetres() {
    let text = std::fs::read_to_string(paper_hand_path()).unwrap();
    let metres = text
        .replace("length = \"mm\"", "length = \"m\"")
        .replace("[0, 0, 30]", "[0, 0, 0.03]")
        .replace(
            "center = [0, 0, 60], radius = 5",
            "center = [0, 0, 0.06], radius = 0.005",
        )
        .replace("xyz = [10, 0, 0]", "xyz = [0.01, 0, 0]")
        .replace(
            "xyz = [-5, 8.660254037844386, 0]",
            "xyz = [-0.005, 0.008660254037844386, 0]",
        )
        .replace(
            "xyz = [-5, -8.660254037844386, 0]",
            "xyz = [-0.005, -0.008660254037844386, 0]",
        );
    let hand = parse_hand(Path::new("m.toml"), &metres, LengthUnit::Millimetre).unwrap();
    let built = HandModel::paper_hand();
    for (a, b) in hand.fingers().iter().zip(built.fingers()) {
        assert!((a.tip_point(0.3) - b.tip_point(0.3)).norm() < 1e-9);
    }
}

fn error_of(text: &str) -> String {
    parse_hand(Path::new("bad.toml"), text, LengthUnit::Millimetre)
        .unwrap_err()
        .to_string()
}

#[test]
fn unknown_field_is_rejected_with_file_and_line() {
    let text = std::fs::read_to_string(paper_hand_path())
        .unwrap()
        .replace("[palm]\n", "[palm]\ncolour = \"red\"\n");
    let e = error_of(&text);
    assert!(e.starts_with("bad.toml:"), "{e}");
    assert!(e.contains("colour"), "{e}");
}

#[test]
fn inverted_joint_limits_are_rejected_naming_the_field() {
    let text = std::fs::read_to_string(paper_hand_path())
        .unwrap()
        .replacen("limits = [0, 90]", "limits = [90, 0]", 1);
    let e = error_of(&text);
    assert!(e.contains("finger[0].joint[0].limits"), "{e}");
}

#[test]
fn degenerate_fingertip_is_rejected() {
    let text = std::fs::read_to_string(paper_hand_path())
        .unwrap()
        .replacen("radius = 5", "radius = 0", 1);
    let e = error_of(&text);
    assert!(e.contains("fingertip"), "{e}");
}

#[test]
fn wrong_schema_is_rejected() {
    let text = std::fs::read_to_string(paper_hand_path())
        .unwrap()
        .replace("grasplan-hand/1", "grasplan-hand/9");
    let e = error_of(&text);
    assert!(e.contains("schema"), "{e}");
}

#[test]
fn missing_file_is_a_clear_error() {
    let e = load_hand(Path::new("/nonexistent/hand.toml"), LengthUnit::Millimetre).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/hand.toml"), "{e}");
}

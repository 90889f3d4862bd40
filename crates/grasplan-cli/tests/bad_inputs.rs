//! Bad input through the binary: a report edited by hand (indices past the end of their
//! lists, lists of the wrong length) and a contacts file whose numbers overflow exit 2 with
//! the file and the field named, never a panic (101) or a solver failure (1).

use assert_cmd::Command;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn grasplan() -> Command {
    Command::cargo_bin("grasplan").unwrap()
}

/// The bulb's report with Q of every grasp (`plan --all-q --out`), planned once.
fn bulb_report() -> &'static Value {
    static REPORT: OnceLock<Value> = OnceLock::new();
    REPORT.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("report.json");
        grasplan()
            .arg("plan")
            .arg(root().join("examples/bulb.toml"))
            .arg("--all-q")
            .arg("--out")
            .arg(&out)
            .assert()
            .success();
        serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap()
    })
}

/// Renders `report` (SVG only) and returns the exit code and stderr.
fn render(report: &Value) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("edited.json");
    std::fs::write(&path, serde_json::to_string(report).unwrap()).unwrap();
    let out = grasplan()
        .arg("render")
        .arg(&path)
        .arg("--formats")
        .arg("svg")
        .arg("--figures")
        .arg(dir.path().join("figures"))
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The bulb's report with one edit, rendered: exit 2 naming the file and `field`.
fn assert_rejected(edit: impl FnOnce(&mut Value), field: &str, says: &str) {
    let mut report = bulb_report().clone();
    edit(&mut report);
    let (code, stderr) = render(&report);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("edited.json") && stderr.contains(&format!("field `{field}`")),
        "{stderr}"
    );
    assert!(stderr.contains(says), "{stderr}");
}

#[test]
fn a_report_whose_optimum_is_past_the_end_of_the_grasps_exits_2_naming_the_field() {
    let n = bulb_report()["grasps"].as_array().unwrap().len();
    assert_rejected(
        |r| r["tasks"][0]["optimum"]["grasp"] = json!(999),
        "tasks[0].optimum.grasp",
        &format!("grasp 999 does not exist (the report has {n} grasps)"),
    );
}

#[test]
fn a_report_with_a_grasp_missing_exits_2() {
    // The last grasp removed: the optimum or the cross table may name it, the ids no longer
    // match their places, or Q of every grasp has one value too many.
    assert_rejected(
        |r| {
            r["grasps"].as_array_mut().unwrap().remove(0);
        },
        "grasps[0].id",
        "index in `grasps`",
    );
}

#[test]
fn a_report_whose_q_by_grasp_has_the_wrong_length_exits_2() {
    assert_rejected(
        |r| {
            r["tasks"][1]["q_by_grasp"].as_array_mut().unwrap().pop();
        },
        "tasks[1].q_by_grasp",
        "values, the report has",
    );
}

#[test]
fn a_report_whose_joints_do_not_fit_the_hand_exits_2() {
    assert_rejected(
        |r| {
            r["grasps"][3]["joints"][1]
                .as_array_mut()
                .unwrap()
                .push(json!(0.1));
        },
        "grasps[3].joints[1]",
        "finger `finger 2` has 1 joints",
    );
    assert_rejected(
        |r| {
            r["grasps"][3]["joints"].as_array_mut().unwrap().pop();
        },
        "grasps[3].joints",
        "the hand has 3 fingers",
    );
}

#[test]
fn a_report_whose_placement_does_not_exist_exits_2() {
    assert_rejected(
        |r| r["grasps"][2]["placement_index"] = json!(100000),
        "grasps[2].placement_index",
        "placement 100000 does not exist",
    );
}

#[test]
fn a_report_whose_critical_sample_does_not_exist_exits_2() {
    assert_rejected(
        |r| r["tasks"][0]["optimum"]["critical"]["index"] = json!(500),
        "tasks[0].optimum.critical.index",
        "sample 500 does not exist",
    );
}

#[test]
fn a_report_with_a_contact_missing_or_a_bad_pose_exits_2() {
    assert_rejected(
        |r| {
            r["grasps"][0]["contacts"].as_array_mut().unwrap().pop();
        },
        "grasps[0].contacts",
        "contacts, the scene's grasps have 4",
    );
    assert_rejected(
        |r| r["grasps"][0]["hand_pose"]["rotation"][0] = json!([2.0, 0.0, 0.0]),
        "grasps[0].hand_pose.rotation",
        "not a rotation",
    );
    assert_rejected(
        |r| r["grasps"][0]["contacts"][1]["normal"] = json!([0.0, 0.0, 0.0]),
        "grasps[0].contacts[1]",
        "unit",
    );
}

#[test]
fn a_contacts_file_whose_position_overflows_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("examples/contacts/bulb_grasp_a.toml"))
        .unwrap()
        .replacen("position = [6.764, 0,", "position = [-1e308, 0,", 1);
    let path = dir.path().join("overflow.toml");
    std::fs::write(&path, text).unwrap();
    let out = grasplan()
        .arg("quality")
        .arg("--contacts")
        .arg(&path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("overflow.toml:") && stderr.contains("field `contact[0].position[0]`"),
        "{stderr}"
    );
}

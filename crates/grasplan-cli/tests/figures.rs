//! `grasplan plan --figures` and `grasplan render`: the figures written, the same from a saved
//! report, and bad reports refused.

use assert_cmd::Command;
use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

fn grasplan() -> Command {
    Command::cargo_bin("grasplan").unwrap()
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    v.sort();
    v
}

/// Files `names` of folders `a` and `b` are byte-identical.
fn assert_same_files<'a>(a: &Path, b: &Path, names: impl IntoIterator<Item = &'a str>) {
    for n in names {
        assert_eq!(
            std::fs::read(a.join(n)).unwrap(),
            std::fs::read(b.join(n)).unwrap(),
            "{n} differs"
        );
    }
}

#[test]
fn plan_figures_writes_every_figure_and_render_of_the_saved_report_gives_the_same_files() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b, report) = (
        tmp.path().join("a"),
        tmp.path().join("b"),
        tmp.path().join("r.json"),
    );
    let out = grasplan()
        .arg("plan")
        .arg(example("bulb.toml"))
        .arg("--figures")
        .arg(&a)
        .arg("--out")
        .arg(&report)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("figures    22 files in"));
    let mut expected = vec!["view.json".to_string(), "view.html".to_string()];
    for t in ["a", "b"] {
        for stem in [
            "grasp-T-side",
            "grasp-T-oblique",
            "grasp-T-back",
            "sigma-T",
            "qmap-T",
        ] {
            for ext in ["svg", "png"] {
                expected.push(format!("{}.{ext}", stem.replace('T', t)));
            }
        }
    }
    expected.sort();
    assert_eq!(names(&a), expected);

    // The report names its scene file: render finds it alone.
    let out = grasplan()
        .arg("render")
        .arg(&report)
        .arg("--figures")
        .arg(&b)
        .args(["--threads", "1"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(names(&b), expected);
    assert_same_files(&a, &b, expected.iter().map(String::as_str));
}

#[test]
fn render_reproduces_the_settings_of_the_plan() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b, report) = (
        tmp.path().join("a"),
        tmp.path().join("b"),
        tmp.path().join("r.json"),
    );
    let args = [
        "--tangent-basis",
        "centroid",
        "--samples",
        "50",
        "--edges",
        "6",
    ];
    let out = grasplan()
        .arg("plan")
        .arg(example("bulb.toml"))
        .args(args)
        .arg("--figures")
        .arg(&a)
        .arg("--out")
        .arg(&report)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = grasplan()
        .arg("render")
        .arg(&report)
        .arg("--scene")
        .arg(example("bulb.toml"))
        .arg("--figures")
        .arg(&b)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_same_files(&a, &b, ["sigma-a.svg", "qmap-b.svg", "grasp-a-side.svg"]);
}

fn expect_exit_2(report_text: &str, extra: &[&str], needles: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let report = tmp.path().join("bad.json");
    std::fs::write(&report, report_text).unwrap();
    let out = grasplan()
        .arg("render")
        .arg(&report)
        .arg("--figures")
        .arg(tmp.path().join("figs"))
        .args(extra)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("bad.json"), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_reports_are_input_errors_naming_the_file() {
    expect_exit_2("{ not json", &[], &["not JSON", ":1"]);
    expect_exit_2(
        "{\"schema\": \"grasplan-scene/1\"}",
        &[],
        &["field `schema`", "grasplan-report/1"],
    );
    expect_exit_2("[1, 2]", &[], &["field `schema`", "missing"]);
    expect_exit_2(
        "{\"schema\": \"grasplan-report/1\", \"scene\": \"bulb\"}",
        &[],
        &["not a complete"],
    );
}

#[test]
fn a_report_rendered_with_another_scene_is_an_input_error() {
    let tmp = tempfile::tempdir().unwrap();
    let report = tmp.path().join("bulb.json");
    let out = grasplan()
        .arg("plan")
        .arg(example("bulb.toml"))
        .arg("--out")
        .arg(&report)
        .output()
        .unwrap();
    assert!(out.status.success());
    let out = grasplan()
        .arg("render")
        .arg(&report)
        .arg("--scene")
        .arg(example("bottle.toml"))
        .arg("--figures")
        .arg(tmp.path().join("figs"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("\"bulb\"") && err.contains("\"bottle\""),
        "{err}"
    );
    assert!(!tmp.path().join("figs").exists());
}

#[test]
fn an_empty_plan_writes_its_figures_and_exits_3() {
    let tmp = tempfile::tempdir().unwrap();
    let out = grasplan()
        .arg("plan")
        .arg(example("bottle.toml"))
        .args(["--coupling-tolerance", "1e-6", "--figures"])
        .arg(tmp.path())
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(names(tmp.path()).len(), 22);
}

/// `--figures` computes Q of every grasp for the Q maps, but the report is the plan's: the
/// same as without `--figures` (timing aside), with `q_by_grasp` only under `--all-q`.
#[test]
fn figures_do_not_change_the_report() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| -> serde_json::Value {
        let out = grasplan()
            .arg("plan")
            .arg(example("bulb.toml"))
            .arg("--json")
            .args(extra)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v.as_object_mut().unwrap().remove("timing");
        v
    };
    let dir = tmp.path().join("f");
    let dir = dir.to_str().unwrap();
    let plain = run(&[]);
    let with_figures = run(&["--figures", dir]);
    assert_eq!(plain, with_figures);
    assert!(plain["tasks"][0]
        .get("q_by_grasp")
        .is_none_or(|q| q.is_null()));
    let all_q = run(&["--figures", dir, "--all-q"]);
    assert_eq!(
        all_q["tasks"][0]["q_by_grasp"].as_array().map(|a| a.len()),
        plain["feasible_count"].as_u64().map(|n| n as usize)
    );
}

/// `--formats` picks the picture formats: the pictures asked for are the default run's
/// bytes, a picture of the other format left by an earlier run is removed (no stale picture
/// of another plan), `view.json` and `view.html` are always written; an unknown or empty
/// format is a usage error that writes nothing.
#[test]
fn formats_choose_the_pictures_and_remove_those_of_the_other_format() {
    let tmp = tempfile::tempdir().unwrap();
    let (both, dir, report) = (
        tmp.path().join("both"),
        tmp.path().join("d"),
        tmp.path().join("r.json"),
    );
    let run = |args: &[&str], dir: &Path| {
        grasplan()
            .arg("plan")
            .arg(example("bulb.toml"))
            .arg("--figures")
            .arg(dir)
            .args(args)
            .output()
            .unwrap()
    };
    let out = run(&["--out", report.to_str().unwrap()], &both);
    assert!(out.status.success());
    let all = names(&both);
    // The earlier run's PNGs and SVGs are in the folder.
    assert!(run(&[], &dir).status.success());
    for (formats, keep, gone) in [("svg", "svg", "png"), ("png", "png", "svg")] {
        let out = run(&["--formats", formats], &dir);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("figures    12 files in"));
        let got = names(&dir);
        let expected: Vec<String> = all
            .iter()
            .filter(|n| !n.ends_with(&format!(".{gone}")))
            .cloned()
            .collect();
        assert_eq!(got, expected, "--formats {formats}");
        assert_eq!(got.iter().filter(|n| n.ends_with(keep)).count(), 10);
        assert_same_files(&dir, &both, got.iter().map(String::as_str));
    }
    // render takes the same option.
    let r = tmp.path().join("r");
    let out = grasplan()
        .arg("render")
        .arg(&report)
        .arg("--figures")
        .arg(&r)
        .args(["--formats", "png,svg"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(names(&r), all);
    for bad in ["pdf", "", "svg,jpeg"] {
        let fresh = tmp.path().join(format!("bad-{}", bad.len()));
        let out = run(&["--formats", bad], &fresh);
        assert_eq!(out.status.code(), Some(2), "--formats {bad:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--formats"));
        assert!(!fresh.exists());
    }
}

/// With `--rank-by eps` the figures add a Q-against-ε plot per task (from the report alone:
/// `render` of the saved report draws the same bytes), whose legend names both optima; a
/// later plan without the ranking removes them from the folder.
#[test]
fn rank_by_eps_adds_the_q_against_eps_plots_and_a_plan_without_it_removes_them() {
    let tmp = tempfile::tempdir().unwrap();
    let (dir, again, report) = (
        tmp.path().join("f"),
        tmp.path().join("g"),
        tmp.path().join("r.json"),
    );
    let out = grasplan()
        .arg("plan")
        .arg(example("bulb.toml"))
        .args(["--rank-by", "eps", "--figures"])
        .arg(&dir)
        .arg("--out")
        .arg(&report)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let plots = [
        "q-vs-eps-a.svg",
        "q-vs-eps-a.png",
        "q-vs-eps-b.svg",
        "q-vs-eps-b.png",
    ];
    let files = names(&dir);
    assert_eq!(files.len(), 26, "{files:?}");
    for p in plots {
        assert!(files.iter().any(|f| f == p), "{p} missing: {files:?}");
    }
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    let best = r["classical"]["rank_by"]["grasp"].as_u64().unwrap();
    let optimum = r["tasks"][1]["optimum"]["grasp"].as_u64().unwrap();
    let svg = std::fs::read_to_string(dir.join("q-vs-eps-b.svg")).unwrap();
    assert!(
        svg.contains(&format!("task optimum: grasp {optimum},")),
        "{svg}"
    );
    assert!(svg.contains(&format!("ε₁-optimal: grasp {best},")), "{svg}");
    assert!(svg.contains("216 grasps that hold it"));
    let out = grasplan()
        .arg("render")
        .arg(&report)
        .arg("--figures")
        .arg(&again)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_same_files(&dir, &again, plots);
    let out = grasplan()
        .arg("plan")
        .arg(example("bulb.toml"))
        .arg("--figures")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    let files = names(&dir);
    assert_eq!(files.len(), 22, "{files:?}");
    assert!(!files.iter().any(|f| f.starts_with("q-vs-eps")));
}

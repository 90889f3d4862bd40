//! The real `grasplan` binary on the bundled examples and on broken scenes.

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn example(name: &str) -> PathBuf {
    root().join("examples").join(name)
}

fn grasplan() -> Command {
    Command::cargo_bin("grasplan").unwrap()
}

/// Runs `cmd`, which must succeed, and parses its stdout as JSON.
fn json_of(cmd: &mut Command) -> Value {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn plan_json(scene: &Path, extra: &[&str]) -> Value {
    json_of(grasplan().arg("plan").arg(scene).arg("--json").args(extra))
}

fn placement_of(report: &Value, grasp: usize) -> (f64, f64, f64) {
    let p = &report["grasps"][grasp]["placement"];
    (
        p["phi"].as_f64().unwrap(),
        p["psi"].as_f64().unwrap(),
        p["theta"].as_f64().unwrap(),
    )
}

/// The values the library tests establish (quality_reproduction.rs, feasible_paper.rs) for
/// the bulb with coupling tolerance 0.05 rad.
#[test]
fn bulb_plan_reports_the_paper_optima_and_cross_table() {
    let r = plan_json(&example("bulb.toml"), &[]);
    assert_eq!(r["schema"], "grasplan-report/1");
    assert_eq!(r["units"]["length"], "mm");
    assert_eq!(r["feasible_count"], 216);
    assert_eq!(r["search"]["grasps_on_distinct_poses"], 176);
    assert_eq!(r["grasps"].as_array().unwrap().len(), 216);
    let a = &r["tasks"][0]["optimum"];
    let b = &r["tasks"][1]["optimum"];
    let (phi, psi, theta) = placement_of(&r, a["grasp"].as_u64().unwrap() as usize);
    assert!(phi.abs() < 1e-12 && (psi - std::f64::consts::PI).abs() < 1e-12 && theta.abs() < 1e-12);
    let (phi, psi, theta) = placement_of(&r, b["grasp"].as_u64().unwrap() as usize);
    assert!(phi.abs() < 1e-12 && psi.abs() < 1e-12 && theta.abs() < 1e-12);
    assert!((a["q"].as_f64().unwrap() - 0.776561).abs() < 5e-6);
    assert!((b["q"].as_f64().unwrap() - 0.770591).abs() < 5e-6);
    assert!((r["cross"][0]["q"]["b"].as_f64().unwrap() - 1.097611).abs() < 5e-6);
    assert!((r["cross"][1]["q"]["a"].as_f64().unwrap() - 1.103172).abs() < 5e-6);
    // Contacts carry positions and unit inward normals.
    for c in r["grasps"][0]["contacts"].as_array().unwrap() {
        let n: Vec<f64> = c["normal"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn bottle_plan_finds_an_optimum_for_both_polytope_tasks() {
    let r = plan_json(&example("bottle.toml"), &[]);
    assert_eq!(r["feasible_count"], 64);
    for t in r["tasks"].as_array().unwrap() {
        assert_eq!(t["kind"], "box");
        assert_eq!(t["samples"], 64);
        assert!(t["optimum"]["critical"]["vertex"].is_u64());
    }
    // The cross table shows each optimum worse under the other task (Section 5's point).
    let qa = r["tasks"][0]["optimum"]["q"].as_f64().unwrap();
    assert!(r["cross"][0]["q"]["b"].as_f64().unwrap() > qa);
}

fn without_timing(mut v: Value) -> Value {
    v.as_object_mut().unwrap().remove("timing");
    v
}

#[test]
fn report_is_identical_across_runs_and_thread_counts() {
    for scene in ["bulb.toml", "bottle.toml"] {
        let one = without_timing(plan_json(&example(scene), &["--threads", "1", "--all-q"]));
        let two = without_timing(plan_json(&example(scene), &["--threads", "2", "--all-q"]));
        let again = without_timing(plan_json(&example(scene), &["--threads", "2", "--all-q"]));
        assert_eq!(one, two, "{scene}");
        assert_eq!(two, again, "{scene}");
    }
}

/// The JSON report's bytes with the members that measure time rather than the plan removed:
/// `timing`, and each mesh's `decomposition_s`. The rest stays byte for byte as written.
fn report_bytes_without_timing(stdout: &[u8]) -> String {
    let mut text = String::from_utf8(stdout.to_vec()).unwrap();
    for key in ["\"timing\":", "\"decomposition_s\":"] {
        while let Some(start) = text.find(key) {
            // The member's value: a balanced {...} or a scalar up to the next , or }.
            let bytes = text.as_bytes();
            let mut end = start + key.len();
            while bytes[end].is_ascii_whitespace() {
                end += 1;
            }
            if bytes[end] == b'{' {
                let mut depth = 0;
                loop {
                    match bytes[end] {
                        b'{' => depth += 1,
                        b'}' => depth -= 1,
                        _ => {}
                    }
                    end += 1;
                    if depth == 0 {
                        break;
                    }
                }
            } else {
                while !matches!(bytes[end], b',' | b'}' | b'\n') {
                    end += 1;
                }
            }
            // With its separating comma, before or after it.
            let before = text[..start].trim_end();
            let (start, end) = if before.ends_with(',') {
                (before.len() - 1, end)
            } else {
                let after = text[end..].trim_start();
                let comma = after.starts_with(',') as usize;
                (start, text.len() - after.len() + comma)
            };
            text.replace_range(start..end, "");
        }
    }
    let v: Value = serde_json::from_str(&text).expect("still JSON");
    assert!(v.get("timing").is_none());
    text
}

/// A copy of the mug scene, its mesh and the hand in a fresh directory (an empty
/// decomposition cache, the repository left clean).
fn mug_copy() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    for sub in ["hands", "meshes"] {
        std::fs::create_dir(dir.path().join(sub)).unwrap();
    }
    for f in ["hands/paper_hand.toml", "meshes/mug.obj", "mug.toml"] {
        std::fs::copy(example(f), dir.path().join(f)).unwrap();
    }
    let path = dir.path().join("mug.toml");
    (dir, path)
}

/// The default path (Algorithm 3 with its pruning, no `--all-q`) writes the same report,
/// byte for byte but the timing, on one thread, on two, on four and on the default count,
/// for the bulb, the bottle and the mug (each mug run decomposes its mesh afresh).
#[test]
fn default_plan_report_bytes_are_identical_across_thread_counts() {
    let (mug_dir, mug) = mug_copy();
    for scene in ["bulb.toml", "bottle.toml", "mug.toml"] {
        let mut reports = Vec::new();
        for threads in [Some("1"), Some("2"), Some("4"), None] {
            let path = if scene == "mug.toml" {
                // The same paths in the report, the cache emptied.
                let cache = mug_dir.path().join(".grasplan-cache");
                if cache.exists() {
                    std::fs::remove_dir_all(&cache).unwrap();
                }
                mug.clone()
            } else {
                example(scene)
            };
            let mut cmd = grasplan();
            cmd.arg("plan").arg(&path).arg("--json");
            if let Some(n) = threads {
                cmd.args(["--threads", n]);
            }
            let out = cmd.output().unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            reports.push((threads, report_bytes_without_timing(&out.stdout)));
        }
        let (first_threads, first) = &reports[0];
        assert!(first.contains("\"optimum\""), "{scene}: {first}");
        for (threads, r) in &reports[1..] {
            assert!(
                r == first,
                "{scene}: --threads {threads:?} differs from {first_threads:?}:\n{r}\n{first}"
            );
        }
    }
}

#[test]
fn all_q_lists_the_q_of_every_grasp_and_its_minimum_is_the_optimum() {
    let r = plan_json(&example("bulb.toml"), &["--all-q"]);
    for t in r["tasks"].as_array().unwrap() {
        let qs = t["q_by_grasp"].as_array().unwrap();
        assert_eq!(qs.len(), 216);
        let best = qs
            .iter()
            .filter_map(Value::as_f64)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(best, t["optimum"]["q"].as_f64().unwrap());
    }
}

#[test]
fn out_file_is_written_and_matches_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report.json");
    let stdout = grasplan()
        .args(["feasible"])
        .arg(example("bulb.toml"))
        .arg("--json")
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(stdout.status.success());
    let file: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let printed: Value = serde_json::from_slice(&stdout.stdout).unwrap();
    assert_eq!(file, printed);
    assert_eq!(file["feasible_count"], 216);
    assert!(file.get("tasks").is_none(), "feasible reports no tasks");
    // No temporary file is left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn text_summary_names_the_optimum_and_the_cross_table() {
    let out = grasplan()
        .arg("plan")
        .arg(example("bulb.toml"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("feasible   216 grasps"), "{text}");
    assert!(text.contains("Q = 0.7766"), "{text}");
    assert!(text.contains("cross table"), "{text}");
}

#[test]
fn quality_of_one_grasp_and_of_a_placement_agree_with_the_plan() {
    let r = plan_json(&example("bulb.toml"), &[]);
    let id = r["tasks"][0]["optimum"]["grasp"].as_u64().unwrap();
    let q_a = r["tasks"][0]["optimum"]["q"].as_f64().unwrap();
    let v = json_of(grasplan().arg("quality").arg(example("bulb.toml")).args([
        "--grasp",
        &id.to_string(),
        "--json",
    ]));
    assert_eq!(v["grasps"][0]["tasks"][0]["q"].as_f64().unwrap(), q_a);
    let v = json_of(grasplan().arg("quality").arg(example("bulb.toml")).args([
        "--placement",
        "phi=0,psi=180,theta=0",
        "--json",
    ]));
    assert_eq!(v["grasps"].as_array().unwrap().len(), 1);
    assert_eq!(v["grasps"][0]["tasks"][0]["q"].as_f64().unwrap(), q_a);
}

#[test]
fn quality_of_a_contacts_file_is_the_q_of_those_contacts() {
    let v = json_of(
        grasplan()
            .arg("quality")
            .arg("--contacts")
            .arg(example("contacts/bulb_grasp_a.toml"))
            .arg("--json"),
    );
    // The printed contacts of Ĝᵃ (Example 1) under wᵃ: the value of quality_reproduction.rs.
    assert!((v["tasks"][0]["q"].as_f64().unwrap() - 0.776561).abs() < 5e-6);
}

/// Writes a copy of the bulb scene with `edit` applied, next to a copy of the hand file.
fn broken_scene(edit: impl Fn(String) -> String) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("hands")).unwrap();
    std::fs::copy(
        example("hands/paper_hand.toml"),
        dir.path().join("hands/paper_hand.toml"),
    )
    .unwrap();
    let text = std::fs::read_to_string(example("bulb.toml")).unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, edit(text)).unwrap();
    (dir, path)
}

fn expect_input_error(edit: impl Fn(String) -> String, needles: &[&str]) {
    let (_dir, path) = broken_scene(edit);
    let out = grasplan().arg("plan").arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(
        err.contains("scene.toml") || err.contains("paper_hand.toml"),
        "{err}"
    );
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn broken_scenes_are_input_errors_naming_file_line_and_field() {
    expect_input_error(
        |t| t.replace("name = \"bulb\"", "name = \"bulb"),
        &["scene.toml:"],
    );
    expect_input_error(
        |t| t.replace("[search]\n", "[search]\ncoupling = 1\n"),
        &["coupling"],
    );
    expect_input_error(
        |t| t.replace("samples = 500", "samples = \"many\""),
        &["scene.toml:"],
    );
    expect_input_error(
        |t| t.replacen("radius = 20 }", "radius = -20 }", 1),
        &["radius"],
    );
    expect_input_error(|t| t.replace("mu = 0.2", "mu = -0.2"), &["contact.mu"]);
    expect_input_error(
        |t| t.replacen("samples = 500", "samples = 0", 1),
        &["task[0]"],
    );
    expect_input_error(
        |t| t.replacen("\"sin(sin(1.2*pi*t))\"", "\"sin(sin(1.2*pi*t)\"", 1),
        &["task[0]", "my"],
    );
    expect_input_error(
        |t| t.replace("hands/paper_hand.toml", "hands/missing.toml"),
        &["hand", "missing.toml"],
    );
    expect_input_error(
        |t| {
            let start = t.find("[[task]]\nname = \"b\"").unwrap();
            format!(
                "{}[[task]]\nname = \"b\"\nkind = \"vertices\"\nvertices = []\n",
                &t[..start]
            )
        },
        &["task[1]"],
    );
    // A placement patch that does not lie on the object.
    expect_input_error(
        |t| {
            t.replace(
                "patch = { kind = \"sphere\", center = [0, 0, 0], radius = 20 }",
                "patch = { kind = \"sphere\", center = [0, 0, 0], radius = 25 }",
            )
        },
        &["does not lie on the object"],
    );
}

#[test]
fn no_feasible_grasp_is_an_empty_result_with_its_own_exit_code() {
    let out = grasplan()
        .arg("plan")
        .arg(example("bottle.toml"))
        .args(["--coupling-tolerance", "1e-6"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("no feasible grasp"), "{text}");
}

#[test]
fn command_line_overrides_reach_the_report() {
    let r = plan_json(
        &example("bulb.toml"),
        &[
            "--coupling-tolerance",
            "1e-3",
            "--tangent-basis",
            "centroid",
            "--cone",
            "exact",
            "--samples",
            "50",
        ],
    );
    assert_eq!(r["settings"]["coupling_tolerance"], 1e-3);
    assert_eq!(r["settings"]["tangent_basis"], "centroid");
    assert_eq!(r["settings"]["contact_model"], "exact");
    assert_eq!(r["tasks"][0]["samples"], 50);
    assert_eq!(r["feasible_count"], 80);
}

/// `--edges` sets the edges of a linearised cone and never switches the model: alone it
/// changes the scene's own cones, with a model without edges it is an error (exit 2); an
/// unknown `--cone` is an error too.
#[test]
fn edges_never_switch_the_contact_model() {
    let r = plan_json(&example("bottle.toml"), &["--edges", "6"]);
    assert_eq!(r["settings"]["contact_model"], "linearized");
    assert_eq!(r["settings"]["edges"], 6);
    let r = plan_json(&example("bottle.toml"), &["--cone", "linearized"]);
    assert_eq!(r["settings"]["edges"], 10);
    for (cone, said) in [
        (
            "exact",
            "--edges applies to a linearised cone, not to --cone exact",
        ),
        ("frictionless", "not to --cone frictionless"),
    ] {
        let out = grasplan()
            .arg("plan")
            .arg(example("bottle.toml"))
            .args(["--cone", cone, "--edges", "8"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(said), "{err}");
    }
    let out = grasplan()
        .arg("plan")
        .arg(example("bottle.toml"))
        .args(["--cone", "pyramid"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("linearized, exact, frictionless"), "{err}");
}

#[test]
fn bulb_approach_plan_finds_optima_and_quality_reevaluates_one_by_its_angles() {
    let r = plan_json(&example("bulb_approach.toml"), &[]);
    assert_eq!(r["search"]["placements"], 800);
    let a = &r["tasks"][0]["optimum"];
    let q_a = a["q"].as_f64().unwrap();
    assert!(q_a > 0.0 && q_a < 1.0, "{q_a}");
    let p = &r["grasps"][a["grasp"].as_u64().unwrap() as usize]["placement"];
    assert_eq!(p["set"], "around");
    let deg = |k: &str| p[k].as_f64().unwrap().to_degrees();
    let arg = format!(
        "elevation={:.15},azimuth={:.15},theta={:.15}",
        deg("elevation"),
        deg("azimuth"),
        deg("theta")
    );
    let v = json_of(
        grasplan()
            .arg("quality")
            .arg(example("bulb_approach.toml"))
            .args(["--placement", &arg, "--json"]),
    );
    let q = v["grasps"][0]["tasks"][0]["q"].as_f64().unwrap();
    assert!((q - q_a).abs() <= 1e-6, "{q} vs {q_a}");
    // The sphere patch's names do not apply to an approach set.
    let out = grasplan()
        .arg("quality")
        .arg(example("bulb_approach.toml"))
        .args(["--placement", "phi=0,psi=180,theta=0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("takes elevation, azimuth, theta"), "{err}");
}

#[test]
fn plan_refine_reports_each_task_refined_optimum_and_plan_without_it_has_none() {
    let plain = plan_json(&example("bulb.toml"), &[]);
    for t in plain["tasks"].as_array().unwrap() {
        assert!(t.get("refined").is_none(), "{t}");
    }
    let mut refined = plan_json(&example("bulb.toml"), &["--refine"]);
    for t in refined["tasks"].as_array().unwrap() {
        let r = &t["refined"];
        let q = r["q"].as_f64().unwrap();
        let grid_q = r["grid_q"].as_f64().unwrap();
        assert_eq!(r["grid_q"], t["optimum"]["q"]);
        assert_eq!(r["grid_grasp"], t["optimum"]["grasp"]);
        assert!(q < grid_q, "{r}");
        assert!((r["improvement"].as_f64().unwrap() - (grid_q - q) / grid_q).abs() < 1e-15);
        assert_eq!(r["placement"]["set"], "sphere S");
        for p in ["phi", "psi", "theta"] {
            assert!(r["placement"][p].is_f64(), "{r}");
        }
        assert_eq!(r["contacts"].as_array().unwrap().len(), 4);
        assert_eq!(r["joints"].as_array().unwrap().len(), 3);
        assert_eq!(r["starts"].as_array().unwrap().len(), 3);
        assert!(r["evaluations"].as_u64().unwrap() > 3);
        assert!(r["time_s"].as_f64().unwrap() >= 0.0);
    }
    // Everything else is the report without --refine.
    for t in refined["tasks"].as_array_mut().unwrap() {
        t.as_object_mut().unwrap().remove("refined");
    }
    assert_eq!(without_timing(refined), without_timing(plain));
    // The summary shows it; `--refine-starts 0` is bad input.
    let out = grasplan()
        .args(["plan", "--refine", "--refine-starts", "2"])
        .arg(example("bulb.toml"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(text.matches("  refined    Q = ").count(), 2, "{text}");
    assert_eq!(text.matches("from 2 starts").count(), 2, "{text}");
    let out = grasplan()
        .args(["plan", "--refine", "--refine-starts", "0"])
        .arg(example("bulb.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("refine.starts"));
}

/// `grasplan hand` prints every bundled hand's fingers and joints by the file's names, as
/// text and JSON; a robot file without its manifest exits 2 naming the manifest.
#[test]
fn hand_prints_every_bundled_hand() {
    for (file, joint) in [
        ("examples/hands/paper_hand.toml", "joint 0"),
        ("examples/hands/paper_hand.urdf", "hinge_1"),
        ("examples/hands/paper_hand.grasplan.toml", "hinge_2"),
        ("hands/barrett_bh280/derived/bh_alone.urdf", "bh_j33_joint"),
        (
            "hands/wonik_allegro/allegro_hand_ros_v4/src/allegro_hand_description/allegro_hand_description_right.urdf",
            "joint_15.0",
        ),
        (
            "hands/franka_panda_hand/dex-urdf/robots/hands/panda_gripper/panda_gripper_glb.urdf",
            "panda_finger_joint2",
        ),
    ] {
        let out = grasplan()
            .arg("hand")
            .arg(root().join(file))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("\nfinger     "), "{file}: {text}");
        assert!(text.contains(joint), "{file}: {text}");
        let v = json_of(grasplan().arg("hand").arg(root().join(file)).arg("--json"));
        let fingers = v["fingers"].as_array().unwrap().len();
        let expected = if file.contains("allegro") {
            4
        } else if file.contains("panda") {
            2
        } else {
            3
        };
        assert_eq!(fingers, expected, "{file}");
        // A robot hand's links and palm and its default closing rule; the paper's hand
        // (fingertips only) has none and closes by the paper's rule.
        let paper = file.contains("paper_hand");
        assert_eq!(
            v["closing"],
            if paper { "all-roots" } else { "first-contact" },
            "{file}"
        );
        assert_eq!(text.contains("\n  link     "), !paper, "{file}: {text}");
        assert_eq!(text.contains("\npalm link  "), !paper, "{file}: {text}");
        if !paper {
            for f in v["fingers"].as_array().unwrap() {
                assert!(!f["links"].as_array().unwrap().is_empty(), "{file}");
            }
        }
    }
    let text = String::from_utf8(
        grasplan()
            .arg("hand")
            .arg(root().join("hands/barrett_bh280/derived/bh_alone.urdf"))
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    assert!(
        text.contains("  link     bh_finger_33_link        polytope"),
        "{text}"
    );
    let dir = tempfile::tempdir().unwrap();
    let alone = dir.path().join("alone.urdf");
    std::fs::copy(root().join("examples/hands/paper_hand.urdf"), &alone).unwrap();
    let out = grasplan().arg("hand").arg(&alone).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("alone.grasplan.toml does not exist"));
}

/// The box with the Franka hand closes to first contact: the summary names the closing
/// rule, the rejections and the touching links; the report's grasps carry the links, the
/// joint values by name and every link's clearance (none inside the box by more than the
/// tolerance); the pictures draw the hand's link and palm geometry.
#[test]
fn a_robot_hand_closes_to_first_contact_and_its_report_and_pictures_show_the_links() {
    let out = grasplan()
        .arg("plan")
        .arg(example("box_franka.toml"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("closing to first contact, whole hand"),
        "{text}"
    );
    assert!(
        text.contains("rejected   0 placements with the open hand"),
        "{text}"
    );
    assert!(text.contains("left (panda_leftfinger)"), "{text}");
    let dir = tempfile::tempdir().unwrap();
    let figures = dir.path().join("figures");
    let r = plan_json(
        &example("box_franka.toml"),
        &["--figures", figures.to_str().unwrap()],
    );
    assert!(r["search"]["rejected"].is_object());
    let grasps = r["grasps"].as_array().unwrap();
    assert_eq!(grasps.len(), 900);
    for g in grasps {
        assert_eq!(g["joint_values"].as_object().unwrap().len(), 2);
        let clearances = g["clearances"].as_array().unwrap();
        assert_eq!(clearances.len(), 3, "the hand body and two fingers");
        for c in clearances {
            assert!(c["distance"].as_f64().unwrap() > -1e-3, "{c}");
        }
        for c in g["contacts"].as_array().unwrap() {
            if c["by"] != "palm" {
                assert!(c["link"].is_string(), "{c}");
            }
        }
    }
    let view = std::fs::read_to_string(figures.join("view.json")).unwrap();
    assert!(view.contains("\"bodies\""));
    assert!(figures.join("grasp-pick_and_place-oblique.png").is_file());
}

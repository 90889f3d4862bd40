//! The real `grasplan` binary on the bundled mug (a triangle mesh) and on broken meshes.

use assert_cmd::Command;
use grasplan::geometry::Vector3;
use grasplan::mesh::procedural;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn grasplan() -> Command {
    Command::cargo_bin("grasplan").unwrap()
}

/// A copy of the mug scene, its mesh and the hand in a fresh directory (so the cache starts
/// empty and the repository stays clean), with `edit` applied to the scene text.
fn mug_copy(edit: impl Fn(String) -> String) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    for sub in ["hands", "meshes"] {
        std::fs::create_dir(dir.path().join(sub)).unwrap();
    }
    for f in ["hands/paper_hand.toml", "meshes/mug.obj"] {
        std::fs::copy(examples().join(f), dir.path().join(f)).unwrap();
    }
    let text = std::fs::read_to_string(examples().join("mug.toml")).unwrap();
    let path = dir.path().join("mug.toml");
    std::fs::write(&path, edit(text)).unwrap();
    (dir, path)
}

fn run_json(scene: &Path) -> (Value, String) {
    let out = grasplan()
        .arg("plan")
        .arg(scene)
        .args(["--json", "--threads", "1"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{err}");
    (serde_json::from_slice(&out.stdout).unwrap(), err)
}

/// The report without what varies between runs: timing, and the meshes' load time and cache
/// state.
fn steady(mut v: Value) -> Value {
    let map = v.as_object_mut().unwrap();
    map.remove("timing");
    for m in map["meshes"].as_array_mut().unwrap() {
        let m = m.as_object_mut().unwrap();
        m.remove("decomposition_s");
        m.remove("cached");
    }
    v
}

#[test]
fn mug_plan_finds_an_optimum_and_reports_its_mesh_then_reads_the_cache() {
    let (dir, scene) = mug_copy(|t| t);
    let (first, err) = run_json(&scene);
    assert!(!err.contains("warning"), "{err}");
    let m = &first["meshes"][0];
    assert_eq!(m["name"], "mug");
    assert_eq!(m["cached"], false);
    assert_eq!(m["convex"], false);
    let parts = m["parts"].as_u64().unwrap();
    assert!(parts > 1 && parts <= 64, "{m}");
    assert!(m["file"].as_str().unwrap().ends_with("mug.obj"));
    let e = m["volume_error"].as_f64().unwrap();
    assert!(e > 0.0 && e < 0.2, "{m}");
    assert!(m["covered_fraction"].as_f64().unwrap() > 0.99, "{m}");
    assert!(!first["grasps"].as_array().unwrap().is_empty());
    let q = first["tasks"][0]["optimum"]["q"].as_f64().unwrap();
    assert!(q > 0.0 && q < 1.0, "Q = {q}");
    // Every contact is on a part of the mug.
    let g = first["tasks"][0]["optimum"]["grasp"].as_u64().unwrap() as usize;
    for c in first["grasps"][g]["contacts"].as_array().unwrap() {
        if c["by"] != "palm" {
            assert!(c["part"].as_str().unwrap().starts_with("mug#"), "{c}");
        }
    }
    assert!(dir.path().join(".grasplan-cache").is_dir());
    let (second, _) = run_json(&scene);
    assert_eq!(second["meshes"][0]["cached"], true);
    assert_eq!(steady(first), steady(second));
}

#[test]
fn text_summary_shows_the_mesh_line() {
    let (_dir, scene) = mug_copy(|t| t);
    let out = grasplan().arg("plan").arg(&scene).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text
        .lines()
        .find(|l| l.starts_with("mesh       mug"))
        .unwrap();
    assert!(
        line.contains("5424 triangles") && line.contains("volume error"),
        "{line}"
    );
    assert!(line.contains("decomposed in"), "{line}");
}

#[test]
fn mesh_in_the_wrong_units_warns_on_stderr() {
    // The scene in m (the hand converts itself), the mug's coordinates still in mm. The
    // mug's motion task then weighs 10⁹ times too much: its wrench is out of range, and the
    // error carries the warning that explains it.
    let (_dir, scene) = mug_copy(|t| t.replace("length = \"mm\"", "length = \"m\""));
    let out = grasplan().arg("feasible").arg(&scene).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("is out of range"), "{err}");
    assert!(
        err.contains("warning: mesh `mug`") && err.contains("mm while the scene is in m"),
        "{err}"
    );
    assert!(err.contains("scale = 0.001"), "{err}");
}

#[test]
fn mesh_in_the_wrong_units_with_a_task_of_formulas_plans_with_the_warning_on_stderr() {
    // The same mesh with a task that does not depend on the object's mass: the scene loads
    // and the warning goes to stderr.
    let (_dir, scene) = mug_copy(|t| {
        let t = t.replace("length = \"mm\"", "length = \"m\"");
        let start = t.find("[[task]]").unwrap();
        format!(
            "{}{}",
            &t[..start],
            "[[task]]\nname = \"weight\"\nkind = \"trajectory\"\nperiod = 1\nsamples = 4\n\
             wrench = [\"0\", \"0\", \"-1\", \"0\", \"0\", \"0\"]\n"
        )
    });
    let out = grasplan().arg("feasible").arg(&scene).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning: mesh `mug`") && err.contains("mm while the scene is in m"),
        "{err}"
    );
}

#[test]
fn open_mug_plans_with_a_warning_and_an_empty_mesh_is_an_input_error() {
    let (dir, scene) = mug_copy(|t| t);
    // Cut the mesh: drop its last face line, leaving an open surface.
    let mesh = dir.path().join("meshes/mug.obj");
    let text = std::fs::read_to_string(&mesh).unwrap();
    let cut: Vec<&str> = text.lines().collect();
    std::fs::write(&mesh, cut[..cut.len() - 1].join("\n")).unwrap();
    let (report, err) = run_json(&scene);
    for text in [err.as_str(), &report["warnings"].to_string()] {
        assert!(
            text.contains("mesh `mug`") && text.contains("not closed: 3 boundary edges"),
            "{text}"
        );
    }
    assert_eq!(report["meshes"][0]["volume_error"], Value::Null);
    assert!(!report["grasps"].as_array().unwrap().is_empty());
    // An empty mesh file.
    std::fs::write(&mesh, "").unwrap();
    let out = grasplan().arg("plan").arg(&scene).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("mug.obj") && err.contains("empty"), "{err}");
}

/// OBJ text of vertices and 0-based triangles.
fn obj(v: &[[f64; 3]], t: &[[usize; 3]]) -> String {
    let mut s = String::new();
    for p in v {
        s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for x in t {
        s += &format!("f {} {} {}\n", x[0] + 1, x[1] + 1, x[2] + 1);
    }
    s
}

/// The box [x0, x0 + a] × [y0, y0 + b] × [0, c] with outward triangles
/// ([`procedural::cuboid`] moved into place).
fn boxed(x0: f64, y0: f64, a: f64, b: f64, c: f64) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let m = procedural::cuboid(Vector3::new(a, b, c) / 2.0).unwrap();
    let centre = [x0 + a / 2.0, y0 + b / 2.0, c / 2.0];
    let v = m
        .vertices
        .iter()
        .map(|p| [p.x + centre[0], p.y + centre[1], p.z + centre[2]])
        .collect();
    let t = m.triangles.iter().map(|t| t.map(|i| i as usize)).collect();
    (v, t)
}

fn joined(
    a: (Vec<[f64; 3]>, Vec<[usize; 3]>),
    b: (Vec<[f64; 3]>, Vec<[usize; 3]>),
) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let (mut v, mut t) = a;
    let base = v.len();
    v.extend(b.0);
    t.extend(b.1.iter().map(|x| x.map(|i| i + base)));
    (v, t)
}

#[test]
fn meshes_that_are_not_closed_or_not_manifold_plan_with_the_approach_placements_and_a_warning() {
    // An open box (its top missing), two boxes sharing one edge, two overlapping closed
    // boxes, and a soup (every third triangle flipped, two duplicated, one face missing).
    let (v, mut t) = boxed(-20.0, -20.0, 40.0, 40.0, 50.0);
    t.retain(|x| !x.iter().all(|&i| v[i][2] == 50.0));
    let open = obj(&v, &t);
    let edge = {
        let (v, t) = joined(
            boxed(-30.0, -30.0, 30.0, 30.0, 50.0),
            boxed(0.0, 0.0, 30.0, 30.0, 50.0),
        );
        obj(&v, &t)
    };
    let two = {
        let (v, t) = joined(
            boxed(-25.0, -20.0, 40.0, 40.0, 40.0),
            boxed(-10.0, -15.0, 35.0, 30.0, 55.0),
        );
        obj(&v, &t)
    };
    let soup = {
        let (v, t) = boxed(-20.0, -15.0, 40.0, 30.0, 50.0);
        let mut t: Vec<[usize; 3]> = t
            .iter()
            .enumerate()
            .map(|(i, x)| if i % 3 == 0 { [x[0], x[2], x[1]] } else { *x })
            .collect();
        t.pop();
        t.extend([t[0], t[1]]);
        obj(&v, &t)
    };
    for (name, text, needle) in [
        ("open_box", open, "not closed: 4 boundary edges"),
        ("shared_edge", edge, "not manifold: 1 edge"),
        ("two_boxes", two, "2 separate components"),
        ("soup", soup, "not manifold"),
    ] {
        let (dir, scene) = mug_copy(|t| t.replace("meshes/mug.obj", &format!("meshes/{name}.obj")));
        std::fs::write(dir.path().join(format!("meshes/{name}.obj")), text).unwrap();
        let (report, err) = run_json(&scene);
        let warnings = report["warnings"].to_string();
        for text in [err.as_str(), warnings.as_str()] {
            assert!(
                text.contains("mesh `mug`") && text.contains(needle),
                "{name}: `{needle}` not in {text}"
            );
        }
        assert!(
            report["search"]["placements"].as_u64().unwrap() > 0,
            "{name}"
        );
        assert_eq!(report["search"]["dropped_placements"], 0, "{name}");
        let closed = name == "two_boxes";
        assert_eq!(
            report["meshes"][0]["volume_error"].is_null(),
            !closed,
            "{name}"
        );
    }
}

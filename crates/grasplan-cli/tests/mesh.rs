//! The real `grasplan` binary on the bundled mug (a triangle mesh) and on broken meshes.

use assert_cmd::Command;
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
    // The scene in m (the hand converts itself), the mug's coordinates still in mm.
    let (_dir, scene) = mug_copy(|t| t.replace("length = \"mm\"", "length = \"m\""));
    let out = grasplan().arg("feasible").arg(&scene).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning: mesh `mug`") && err.contains("mm while the scene is in m"),
        "{err}"
    );
    assert!(err.contains("scale = 0.001"), "{err}");
}

#[test]
fn broken_mesh_is_an_input_error_naming_scene_field_and_mesh() {
    let (dir, scene) = mug_copy(|t| t);
    // Cut the mesh: drop its last face line, leaving an open surface.
    let mesh = dir.path().join("meshes/mug.obj");
    let text = std::fs::read_to_string(&mesh).unwrap();
    let cut: Vec<&str> = text.lines().collect();
    std::fs::write(&mesh, cut[..cut.len() - 1].join("\n")).unwrap();
    let out = grasplan().arg("plan").arg(&scene).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    for needle in [
        "mug.toml",
        "object.mesh[0] (`mug`).file",
        "mug.obj",
        "open",
        "boundary edge",
    ] {
        assert!(err.contains(needle), "`{needle}` not in: {err}");
    }
    // An empty mesh file.
    std::fs::write(&mesh, "").unwrap();
    let out = grasplan().arg("plan").arg(&scene).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("mug.obj") && err.contains("empty"), "{err}");
}

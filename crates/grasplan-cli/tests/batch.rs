//! `grasplan batch`: a dataset of meshes and scenes planned into one report per item and
//! one table; a broken item is reported and the others finish; a batch stopped and started
//! again plans no finished item and gives the same table; the folder form gives the batch
//! file's rows; a bad batch file is an error naming its field and line.

use assert_cmd::Command;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn grasplan() -> Command {
    Command::cargo_bin("grasplan").unwrap()
}

/// `grasplan batch FILE --out OUT`, run to its end.
fn batch(file: &Path, out: &Path) -> std::process::Output {
    grasplan()
        .arg("batch")
        .arg(file)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// A dataset in a fresh folder: the batch example's template (its hand by absolute path),
/// three of its meshes, a mesh that is not a mesh, and the bulb's scene.
fn dataset() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let template = std::fs::read_to_string(root().join("examples/batch/template.toml"))
        .unwrap()
        .replace(
            "\"../hands/paper_hand.toml\"",
            &format!("{:?}", root().join("examples/hands/paper_hand.toml")),
        );
    std::fs::write(d.join("template.toml"), template).unwrap();
    std::fs::create_dir(d.join("meshes")).unwrap();
    for m in ["box_0", "sphere_1", "lblock_0"] {
        std::fs::copy(
            root().join(format!("examples/batch/meshes/{m}.obj")),
            d.join(format!("meshes/{m}.obj")),
        )
        .unwrap();
    }
    std::fs::write(d.join("meshes/broken.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap();
    let bulb = root().join("examples/bulb.toml");
    let mut batch = String::from("schema = \"grasplan-batch/1\"\ntemplate = \"template.toml\"\n");
    for m in ["box_0", "broken", "lblock_0", "sphere_1"] {
        batch += &format!("[[item]]\nname = \"{m}\"\nmesh = \"meshes/{m}.obj\"\n");
    }
    batch += &format!("[[item]]\nname = \"bulb\"\nscene = {:?}\n", bulb);
    std::fs::write(d.join("batch.toml"), batch).unwrap();
    dir
}

fn table(out: &Path) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_path(out.join("results.csv")).unwrap();
    let mut rows = vec![r.headers().unwrap().iter().map(String::from).collect()];
    rows.extend(
        r.records()
            .map(|x| x.unwrap().iter().map(String::from).collect()),
    );
    rows
}

#[test]
fn a_broken_item_is_reported_and_the_others_finish_then_a_rerun_plans_nothing_again() {
    let data = dataset();
    let d = data.path();
    let out = d.join("out");
    let first = batch(&d.join("batch.toml"), &out);
    // A broken item is bad input: exit 2, after every other item was planned.
    assert_eq!(first.status.code(), Some(2));
    let stdout = String::from_utf8_lossy(&first.stdout);
    assert!(
        stdout.contains("5 items: 4 ok, 0 empty, 1 failed; 0 done before"),
        "{stdout}"
    );
    let t = table(&out);
    assert_eq!(
        t[0],
        [
            "item",
            "status",
            "feasible",
            "time_s",
            "lift_q",
            "lift_grasp",
            "shake_q",
            "shake_grasp",
            "a_q",
            "a_grasp",
            "b_q",
            "b_grasp",
            "error"
        ]
    );
    let items: Vec<&str> = t[1..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(items, ["box_0", "broken", "lblock_0", "sphere_1", "bulb"]);
    let broken = &t[2];
    assert_eq!(broken[1], "error");
    assert!(broken[12].contains("broken.obj"), "{broken:?}");
    for row in t[1..].iter().filter(|r| r[0] != "broken") {
        assert_eq!(row[1], "ok", "{row:?}");
        assert!(out.join(format!("reports/{}.json", row[0])).is_file());
    }
    // The bulb's row is its plan: 216 feasible grasps, the paper's optima.
    let bulb = &t[5];
    assert_eq!(bulb[2], "216");
    assert_eq!((bulb[9].as_str(), bulb[11].as_str()), ("12", "0"));
    assert!((bulb[8].parse::<f64>().unwrap() - 0.776561).abs() < 5e-6);
    assert!(!out.join("reports/broken.json").exists());

    // Stopped and started again (one report lost, the table lost): only that item and the
    // broken one are planned, and the table is the same, byte for byte.
    let before = std::fs::read(out.join("results.csv")).unwrap();
    let kept = std::fs::metadata(out.join("reports/box_0.json"))
        .unwrap()
        .modified()
        .unwrap();
    std::fs::remove_file(out.join("reports/sphere_1.json")).unwrap();
    std::fs::remove_file(out.join("results.csv")).unwrap();
    let second = batch(&d.join("batch.toml"), &out);
    assert_eq!(second.status.code(), Some(2));
    let stdout = String::from_utf8_lossy(&second.stdout);
    assert!(stdout.contains("1 failed; 3 done before"), "{stdout}");
    let modified = std::fs::metadata(out.join("reports/box_0.json"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(kept, modified, "a finished item's report was written again");
    let after = std::fs::read(out.join("results.csv")).unwrap();
    // sphere_1 was planned again: its time differs; every other cell is the same.
    let (a, b) = (
        String::from_utf8(before).unwrap(),
        String::from_utf8(after).unwrap(),
    );
    for (x, y) in a.lines().zip(b.lines()) {
        if x.starts_with("sphere_1,") {
            let strip = |l: &str| {
                let mut c: Vec<String> = l.split(',').map(String::from).collect();
                c[3].clear();
                c
            };
            assert_eq!(strip(x), strip(y));
        } else {
            assert_eq!(x, y);
        }
    }
    assert_eq!(a.lines().count(), b.lines().count());
}

#[test]
fn the_folder_form_gives_the_batch_files_rows() {
    let data = dataset();
    let d = data.path();
    std::fs::remove_file(d.join("meshes/broken.obj")).unwrap();
    let out = d.join("folder");
    grasplan()
        .arg("batch")
        .arg("--template")
        .arg(d.join("template.toml"))
        .arg("--meshes")
        .arg(d.join("meshes"))
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let t = table(&out);
    let items: Vec<&str> = t[1..].iter().map(|r| r[0].as_str()).collect();
    assert_eq!(items, ["box_0", "lblock_0", "sphere_1"]);
    // The same items from the batch file: the same rows but for the times.
    let by_file = d.join("by_file");
    let _ = batch(&d.join("batch.toml"), &by_file);
    let f = table(&by_file);
    for row in &t[1..] {
        let other = f.iter().find(|r| r[0] == row[0]).unwrap();
        let cut = |r: &Vec<String>| -> Vec<String> {
            r.iter()
                .enumerate()
                .filter(|(i, _)| *i != 3)
                .map(|(_, c)| c.clone())
                .take(8)
                .collect()
        };
        assert_eq!(cut(row), cut(other));
    }
}

#[test]
fn a_bad_batch_file_names_its_field_and_line() {
    let data = dataset();
    let d = data.path();
    let text = "schema = \"grasplan-batch/1\"\ntemplate = \"template.toml\"\n\
                [[item]]\nname = \"a\"\nmesh = \"meshes/box_0.obj\"\n\
                [[item]]\nname = \"a\"\nmesh = \"meshes/lblock_0.obj\"\n";
    std::fs::write(d.join("twice.toml"), text).unwrap();
    let out = batch(&d.join("twice.toml"), &d.join("o"));
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("twice.toml:7: field `item[1].name`: two items are named `a`"),
        "{err}"
    );
    let text = "schema = \"grasplan-batch/1\"\n[[item]]\nname = \"x\"\nmesh = \"m.obj\"\n";
    std::fs::write(d.join("untemplated.toml"), text).unwrap();
    let out = batch(&d.join("untemplated.toml"), &d.join("o"));
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("field `item[0].mesh`: a mesh item needs the batch's `template`"),
        "{err}"
    );
}

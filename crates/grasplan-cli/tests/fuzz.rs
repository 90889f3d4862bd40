//! Seeded mutations of every bundled input file: every mutant either plans (renders, is
//! evaluated) or is rejected as bad input naming the file; no panic, no hang.
//!
//! The targets are a list of (file, kind); one mutation engine works on any text file
//! (deleted, duplicated and swapped lines, truncation, numbers replaced by extreme and
//! non-finite values, values replaced by values of other types), so that a new file kind
//! (a URDF or MJCF hand) is one more [`Kind`] with its runner. The mutants run in-process
//! (the library's load, plan, quality and figures, each on a worker thread under a time
//! bound, panics caught); a sample of them runs through the binary to check the exit code
//! (2 and the file named for bad input).
//!
//! `GRASPLAN_FUZZ_SEED` and `GRASPLAN_FUZZ_SCALE` (a factor on the mutant counts) vary a
//! run; a failing mutant is written to the temporary folder and its text printed.

use assert_cmd::Command;
use grasplan::files::contacts::load_contacts;
use grasplan::files::scene::{load_scene, Scene, SceneOverrides};
use grasplan::files::FileError;
use grasplan::plan::report::Report;
use grasplan::quality::{q, QualitySettings};
use grasplan_figures::model::{scene_meshes, SceneMeshes};
use grasplan_figures::{render_all_with, RenderOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The longest a mutant may take (load and plan, or render) before it counts as a hang. The
/// bundled scenes plan in well under a second; a mutant bounded by the loaders' limits
/// (`grasplan::files::limits`) stays far below this.
const TIME_BOUND: Duration = Duration::from_secs(30);

/// What an input file is, and so how a mutant of it is run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// A scene file: loaded and planned.
    Scene,
    /// A hand file: the bulb scene with this hand, loaded and planned.
    Hand,
    /// A contacts file: loaded, Q of every task.
    Contacts,
    /// A plan report (JSON): rendered with its scene.
    Report,
    /// A batch file: loaded, every item's scene loaded (the binary plans them).
    Batch,
    /// A URDF or MJCF robot file: the bulb scene with this hand (and the paper hand's
    /// manifest naming it), loaded and planned.
    Robot,
}

/// How a file kind writes values of each type (the engine's replacements).
struct Syntax {
    string: &'static str,
    array: &'static str,
    table: &'static str,
    boolean: &'static str,
}

const TOML: Syntax = Syntax {
    string: "\"x\"",
    array: "[1, 2]",
    table: "{ a = 1 }",
    boolean: "true",
};

const XML: Syntax = Syntax {
    string: "\"x\"",
    array: "\"1 2\"",
    table: "<a/>",
    boolean: "\"true\"",
};

const JSON: Syntax = Syntax {
    string: "\"x\"",
    array: "[1, 2]",
    table: "{\"a\": 1}",
    boolean: "true",
};

impl Kind {
    fn syntax(self) -> &'static Syntax {
        match self {
            Kind::Report => &JSON,
            Kind::Robot => &XML,
            _ => &TOML,
        }
    }
}

/// Extreme, non-finite and out-of-type numbers.
const NUMBERS: [&str; 16] = [
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "0",
    "-1",
    "0.0",
    "1e-308",
    "1e9",
    "1000000000",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "99999999999999999999999",
    "1.5",
];

/// A span of a number (digits with an optional sign, fraction and exponent, not part of a
/// word) in `text`.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let word_before = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if b[i].is_ascii_digit() && !word_before {
            let mut s = i;
            if s > 0 && b[s - 1] == b'-' {
                s -= 1;
            }
            let mut e = i;
            while e < b.len() && (b[e].is_ascii_digit() || b[e] == b'.' || b[e] == b'_') {
                e += 1;
            }
            if e < b.len() && (b[e] == b'e' || b[e] == b'E') {
                let mut f = e + 1;
                if f < b.len() && (b[f] == b'-' || b[f] == b'+') {
                    f += 1;
                }
                if f < b.len() && b[f].is_ascii_digit() {
                    while f < b.len() && b[f].is_ascii_digit() {
                        f += 1;
                    }
                    e = f;
                }
            }
            out.push((s, e));
            i = e;
        } else {
            i += 1;
        }
    }
    out
}

/// The spans of the values of `text`: numbers, strings and booleans.
fn value_spans(text: &str) -> Vec<(usize, usize)> {
    let mut out = number_spans(text);
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'#' {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i] == b'"' {
            let s = i;
            i += 1;
            while i < b.len() && b[i] != b'"' && b[i] != b'\n' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            out.push((s, (i + 1).min(b.len())));
            i += 1;
        } else {
            for word in ["true", "false"] {
                if text.is_char_boundary(i) && text[i..].starts_with(word) {
                    out.push((i, i + word.len()));
                }
            }
            i += 1;
        }
    }
    out
}

/// One seeded mutation of `text`, and what it did.
fn mutate(text: &str, syntax: &Syntax, rng: &mut ChaCha8Rng) -> (String, String) {
    let lines: Vec<&str> = text.lines().collect();
    let join = |ls: Vec<&str>| ls.join("\n") + "\n";
    match rng.random_range(0..10) {
        0 => {
            let i = rng.random_range(0..lines.len());
            let mut ls = lines.clone();
            ls.remove(i);
            (join(ls), format!("delete line {}", i + 1))
        }
        1 => {
            let i = rng.random_range(0..lines.len());
            let mut ls = lines.clone();
            ls.insert(i, lines[i]);
            (join(ls), format!("duplicate line {}", i + 1))
        }
        2 => {
            let (i, j) = (
                rng.random_range(0..lines.len()),
                rng.random_range(0..lines.len()),
            );
            let mut ls = lines.clone();
            ls.swap(i, j);
            (join(ls), format!("swap lines {} and {}", i + 1, j + 1))
        }
        3 => {
            let mut at = rng.random_range(0..text.len());
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            (text[..at].to_string(), format!("truncate at byte {at}"))
        }
        4..=7 => {
            let spans = number_spans(text);
            let (s, e) = spans[rng.random_range(0..spans.len())];
            let v = NUMBERS[rng.random_range(0..NUMBERS.len())];
            (
                format!("{}{v}{}", &text[..s], &text[e..]),
                format!("number `{}` at byte {s} -> `{v}`", &text[s..e]),
            )
        }
        _ => {
            let spans = value_spans(text);
            let (s, e) = spans[rng.random_range(0..spans.len())];
            let v = [
                syntax.string,
                syntax.array,
                syntax.table,
                syntax.boolean,
                "1",
            ][rng.random_range(0..5)];
            (
                format!("{}{v}{}", &text[..s], &text[e..]),
                format!("value `{}` at byte {s} -> `{v}`", &text[s..e]),
            )
        }
    }
}

/// How a mutant ended.
#[derive(Debug)]
enum Ending {
    /// Planned, rendered or evaluated.
    Ran,
    /// Rejected as bad input (by an error that names the file, or, for the errors of
    /// planning and rendering, that the binary prefixes with it).
    Rejected,
}

/// A defect found by a mutant.
type Defect = String;

/// The shared, unmutated inputs: the examples copied into a temporary folder, the bulb
/// scene, its report and meshes.
struct Fixture {
    dir: PathBuf,
    bulb: Scene,
    bulb_meshes: SceneMeshes,
}

fn input_error(path: &Path, e: &FileError, or: Option<&Path>) -> Result<Ending, Defect> {
    // The mutant's own file, or (for a hand) the scene where the hand does not fit.
    if e.path == path || Some(e.path.as_path()) == or {
        Ok(Ending::Rejected)
    } else {
        Err(format!(
            "the error names {} instead of the mutant: {e}",
            e.path.display()
        ))
    }
}

fn plan_scene(scene: &Scene) -> Result<Ending, Defect> {
    match grasplan::plan::Planner::default()
        .plan(&scene.problem)
        .map(|p| p.result)
    {
        Ok(_) => Ok(Ending::Ran),
        // The CLI reports these as bad input (exit 2) with the scene's path.
        Err(e) if e.is_bad_input() => Ok(Ending::Rejected),
        Err(e) => Err(format!("plan failed (exit 1, not bad input): {e}")),
    }
}

/// Runs one mutant written at `path`.
fn run(kind: Kind, path: &Path, fx: &Fixture) -> Result<Ending, Defect> {
    match kind {
        Kind::Scene => match load_scene(path, &SceneOverrides::default()) {
            Ok(scene) => plan_scene(&scene),
            Err(e) => input_error(path, &e, None),
        },
        Kind::Hand => {
            let scene = fx.dir.join("bulb_with_mutant_hand.toml");
            match load_scene(&scene, &SceneOverrides::default()) {
                Ok(scene) => plan_scene(&scene),
                Err(e) => input_error(path, &e, Some(&scene)),
            }
        }
        Kind::Contacts => {
            let set = match load_contacts(path) {
                Ok(set) => set,
                Err(e) => return input_error(path, &e, None),
            };
            let settings = QualitySettings {
                model: set.model,
                tangent_basis: set.tangent_basis,
                record_sigmas: false,
                parallel: false,
            };
            for task in &set.tasks {
                q(&set.contacts, &settings, task)
                    .map_err(|e| format!("Q failed (exit 1, not bad input): {e}"))?;
            }
            Ok(Ending::Ran)
        }
        Kind::Robot => {
            // The URDF's mutant or the MJCF's (`mutant_mjcf.xml`, its own manifest).
            let mjcf = path.extension().is_some_and(|e| e == "xml");
            let (scene, manifest) = if mjcf {
                (
                    "bulb_with_mutant_mjcf.toml",
                    "hands/mutant_mjcf.grasplan.toml",
                )
            } else {
                ("bulb_with_mutant_urdf.toml", "hands/mutant.grasplan.toml")
            };
            let (scene, manifest) = (fx.dir.join(scene), fx.dir.join(manifest));
            match load_scene(&scene, &SceneOverrides::default()) {
                Ok(scene) => plan_scene(&scene),
                Err(e) => input_error(path, &e, Some(&manifest)),
            }
        }
        Kind::Batch => match grasplan::files::batch::Batch::load(path) {
            // An item that cannot be loaded is that item's outcome, in its row.
            Ok(batch) => {
                for item in &batch.items {
                    let _ = item.load(&SceneOverrides::default());
                }
                Ok(Ending::Ran)
            }
            Err(e) => input_error(path, &e, None),
        },
        Kind::Report => {
            let text = std::fs::read_to_string(path).unwrap();
            let report: Report = match serde_json::from_str(&text) {
                Ok(r) => r,
                // The CLI's reader names the file (`read_report`).
                Err(_) => return Ok(Ending::Rejected),
            };
            let out = path.with_extension("figures");
            let options = RenderOptions {
                png: false,
                ..RenderOptions::default()
            };
            match render_all_with(
                &fx.bulb.problem,
                &report,
                Some(fx.bulb_meshes.clone()),
                &out,
                &options,
            ) {
                Ok(_) => Ok(Ending::Ran),
                Err(
                    grasplan_figures::Error::Report { .. } | grasplan_figures::Error::Mismatch(_),
                ) => Ok(Ending::Rejected),
                Err(e) => Err(format!("render failed (exit 1, not bad input): {e}")),
            }
        }
    }
}

/// Runs `f` on a worker thread: its result, or a defect for a panic or a run beyond
/// [`TIME_BOUND`].
fn bounded<F>(f: F) -> Result<Ending, Defect>
where
    F: FnOnce() -> Result<Ending, Defect> + Send + 'static,
{
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
        let _ = tx.send(r);
    });
    match rx.recv_timeout(TIME_BOUND) {
        Ok(Ok(r)) => r,
        Ok(Err(p)) => Err(format!(
            "panic: {}",
            p.downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default()
        )),
        Err(_) => Err(format!("no result within {TIME_BOUND:?} (a hang)")),
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

/// The fuzz targets: (file relative to the examples' copy, kind, mutants per run).
fn targets() -> Vec<(&'static str, Kind, usize)> {
    vec![
        ("bulb.toml", Kind::Scene, 260),
        ("bulb_approach.toml", Kind::Scene, 130),
        ("bottle.toml", Kind::Scene, 160),
        ("mug.toml", Kind::Scene, 70),
        ("hands/paper_hand.toml", Kind::Hand, 190),
        ("contacts/bulb_grasp_a.toml", Kind::Contacts, 160),
        ("bulb.report.json", Kind::Report, 130),
        ("batch/template.toml", Kind::Scene, 60),
        ("batch/fuzz.toml", Kind::Batch, 60),
        ("hands/paper_hand.urdf", Kind::Robot, 120),
        ("hands/paper_hand_mjcf.xml", Kind::Robot, 120),
        ("hands/paper_hand.grasplan.toml", Kind::Hand, 80),
    ]
}

/// The file a mutant of `target` is written to (beside it, so that its relative paths
/// resolve).
fn mutant_path(dir: &Path, target: &str) -> PathBuf {
    let p = dir.join(target);
    let ext = p.extension().unwrap().to_str().unwrap().to_string();
    // An MJCF mutant has a stem of its own: its manifest is not the URDF mutant's.
    let stem = if ext == "xml" {
        "mutant_mjcf"
    } else {
        "mutant"
    };
    p.with_file_name(format!("{stem}.{ext}"))
}

fn fixture() -> Fixture {
    let tmp = tempfile::tempdir().unwrap().keep();
    let dir = tmp.join("examples");
    copy_dir(&root().join("examples"), &dir);
    // The bulb with the hand mutant.
    let bulb_text = std::fs::read_to_string(dir.join("bulb.toml")).unwrap();
    let with_hand = bulb_text.replace("hands/paper_hand.toml", "hands/mutant.toml");
    assert_ne!(with_hand, bulb_text, "the bulb scene names its hand file");
    std::fs::write(dir.join("bulb_with_mutant_hand.toml"), with_hand).unwrap();
    // The bulb with the URDF mutant, and the paper hand's manifest naming it.
    let with_urdf = bulb_text.replace("hands/paper_hand.toml", "hands/mutant.urdf");
    std::fs::write(dir.join("bulb_with_mutant_urdf.toml"), with_urdf).unwrap();
    let manifest = std::fs::read_to_string(dir.join("hands/paper_hand.grasplan.toml")).unwrap();
    let for_mutant = manifest.replace("robot = \"paper_hand.urdf\"", "robot = \"mutant.urdf\"");
    assert_ne!(manifest, for_mutant, "the manifest names its robot file");
    std::fs::write(dir.join("hands/mutant.grasplan.toml"), for_mutant).unwrap();
    // The same for the MJCF twin's mutant.
    let with_mjcf = bulb_text.replace("hands/paper_hand.toml", "hands/mutant_mjcf.xml");
    std::fs::write(dir.join("bulb_with_mutant_mjcf.toml"), with_mjcf).unwrap();
    let manifest =
        std::fs::read_to_string(dir.join("hands/paper_hand_mjcf.grasplan.toml")).unwrap();
    let for_mutant = manifest.replace(
        "robot = \"paper_hand_mjcf.xml\"",
        "robot = \"mutant_mjcf.xml\"",
    );
    assert_ne!(
        manifest, for_mutant,
        "the MJCF manifest names its robot file"
    );
    std::fs::write(dir.join("hands/mutant_mjcf.grasplan.toml"), for_mutant).unwrap();
    // A batch of two items: a mesh in the template and a scene.
    std::fs::write(
        dir.join("batch/fuzz.toml"),
        "schema = \"grasplan-batch/1\"\ntemplate = \"template.toml\"\n\n[[item]]\nname = \"box\"\n\
         mesh = \"meshes/box_0.obj\"\nscale = 1\n\n[[item]]\nname = \"bulb\"\nscene = \"../bulb.toml\"\n",
    )
    .unwrap();
    let bulb = load_scene(&dir.join("bulb.toml"), &SceneOverrides::default()).unwrap();
    // The report of the bulb's plan, with Q of every grasp (as `plan --all-q` writes it).
    let result = grasplan::plan::Planner::new(grasplan::plan::PlannerSettings {
        all_q: true,
        ..Default::default()
    })
    .plan(&bulb.problem)
    .map(|p| p.result)
    .unwrap();
    let mut report = Report::new(&bulb.problem, Some(&bulb.path), &result);
    report.scene_file = dir.join("bulb.toml").display().to_string();
    std::fs::write(
        dir.join("bulb.report.json"),
        serde_json::to_string_pretty(&report).unwrap(),
    )
    .unwrap();
    let bulb_meshes = scene_meshes(&bulb.problem).unwrap();
    Fixture {
        dir,
        bulb,
        bulb_meshes,
    }
}

/// A mutant kept for the run through the binary.
struct Sample {
    kind: Kind,
    path: PathBuf,
    what: String,
    rejected: bool,
}

/// Mutants per target run through the binary: the first two rejected and the first ran.
const BINARY_SAMPLES: (usize, usize) = (2, 1);

#[test]
fn every_mutant_of_every_bundled_file_plans_or_is_rejected_naming_the_file() {
    let seed: u64 = std::env::var("GRASPLAN_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(17);
    let scale: f64 = std::env::var("GRASPLAN_FUZZ_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let fx = std::sync::Arc::new(fixture());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut defects = Vec::new();
    let mut samples: Vec<Sample> = Vec::new();
    let mut total = 0;
    for (ti, (target, kind, count)) in targets().into_iter().enumerate() {
        let original = std::fs::read_to_string(fx.dir.join(target)).unwrap();
        let path = mutant_path(&fx.dir, target);
        let ext = path.extension().unwrap().to_str().unwrap().to_string();
        let start = Instant::now();
        let count = (count as f64 * scale).ceil() as usize;
        let (mut ran, mut rejected) = (0, 0);
        for m in 0..count {
            let (text, what) = mutate(&original, kind.syntax(), &mut rng);
            std::fs::write(&path, &text).unwrap();
            let (fx2, p2) = (fx.clone(), path.clone());
            let keep = |name: &str| {
                let p = path.with_file_name(format!("{name}-{}-{ti}-{m}.{ext}", kind_name(kind)));
                std::fs::write(&p, &text).unwrap();
                p
            };
            match bounded(move || run(kind, &p2, &fx2)) {
                Ok(ending) => {
                    let is_rejected = matches!(ending, Ending::Rejected);
                    let (taken, wanted) = if is_rejected {
                        rejected += 1;
                        (rejected, BINARY_SAMPLES.0)
                    } else {
                        ran += 1;
                        (ran, BINARY_SAMPLES.1)
                    };
                    if taken <= wanted {
                        samples.push(Sample {
                            kind,
                            path: keep("sample"),
                            what,
                            rejected: is_rejected,
                        });
                    }
                }
                Err(d) => {
                    let kept = keep("defect");
                    defects.push(format!(
                        "{target} #{m} ({what}): {d}\n  mutant kept at {}",
                        kept.display()
                    ));
                }
            }
        }
        total += count;
        eprintln!(
            "fuzz {target}: {count} mutants ({ran} ran, {rejected} rejected) in {:.2} s",
            start.elapsed().as_secs_f64()
        );
    }
    assert!(total >= 1000, "{total} mutants");
    assert!(
        defects.is_empty(),
        "{} defects (seed {seed}):\n{}",
        defects.len(),
        defects.join("\n")
    );
    for s in &samples {
        check_binary(&fx, s);
    }
}

/// Runs a kept mutant through the binary: exit 2 naming the file when the library rejected
/// it, 0 or 3 (an empty result) when it ran.
fn check_binary(fx: &Fixture, s: &Sample) {
    let name = s.path.file_name().unwrap().to_str().unwrap().to_string();
    let mut cmd = Command::cargo_bin("grasplan").unwrap();
    cmd.timeout(TIME_BOUND);
    match s.kind {
        Kind::Scene => cmd.arg("plan").arg(&s.path).arg("--json"),
        Kind::Hand => {
            let scene = fx.dir.join(format!("bulb-with-{name}"));
            let text = std::fs::read_to_string(fx.dir.join("bulb.toml"))
                .unwrap()
                .replace("hands/paper_hand.toml", &format!("hands/{name}"));
            std::fs::write(&scene, text).unwrap();
            cmd.arg("plan").arg(scene).arg("--json")
        }
        Kind::Contacts => cmd
            .arg("quality")
            .arg("--contacts")
            .arg(&s.path)
            .arg("--json"),
        Kind::Robot => {
            let (stem, twin) = match name.strip_suffix(".xml") {
                Some(stem) => (stem, "paper_hand_mjcf"),
                None => (name.trim_end_matches(".urdf"), "paper_hand"),
            };
            let robot = if twin == "paper_hand" {
                "paper_hand.urdf"
            } else {
                "paper_hand_mjcf.xml"
            };
            let manifest =
                std::fs::read_to_string(fx.dir.join(format!("hands/{twin}.grasplan.toml")))
                    .unwrap()
                    .replace(
                        &format!("robot = \"{robot}\""),
                        &format!("robot = \"{name}\""),
                    );
            std::fs::write(fx.dir.join(format!("hands/{stem}.grasplan.toml")), manifest).unwrap();
            let scene = fx.dir.join(format!("bulb-with-{stem}.toml"));
            let text = std::fs::read_to_string(fx.dir.join("bulb.toml"))
                .unwrap()
                .replace("hands/paper_hand.toml", &format!("hands/{name}"));
            std::fs::write(&scene, text).unwrap();
            cmd.arg("plan").arg(scene).arg("--json")
        }
        Kind::Batch => cmd
            .arg("batch")
            .arg(&s.path)
            .arg("--out")
            .arg(s.path.with_extension("out")),
        Kind::Report => cmd
            .arg("render")
            .arg(&s.path)
            .arg("--formats")
            .arg("svg")
            .arg("--figures")
            .arg(s.path.with_extension("figures")),
    };
    let out = cmd.output().unwrap();
    let code = out.status.code();
    let stderr = String::from_utf8_lossy(&out.stderr);
    if s.rejected {
        assert_eq!(
            code,
            Some(2),
            "{} ({}): the library rejected it, the binary exits {code:?}: {stderr}",
            s.path.display(),
            s.what
        );
        assert!(
            stderr.contains(&name)
                || (matches!(s.kind, Kind::Hand | Kind::Robot) && stderr.contains("bulb-with-"))
                || (s.kind == Kind::Robot && stderr.contains(".grasplan.toml")),
            "{} ({}): the message does not name the file: {stderr}",
            s.path.display(),
            s.what
        );
    } else {
        // A batch that loads may still have items that fail on their own files (exit 2).
        let ran = if s.kind == Kind::Batch {
            matches!(code, Some(0 | 2 | 3))
        } else {
            matches!(code, Some(0 | 3))
        };
        assert!(
            ran,
            "{} ({}): the library ran it, the binary exits {code:?}: {stderr}",
            s.path.display(),
            s.what
        );
    }
}

fn kind_name(kind: Kind) -> &'static str {
    match kind {
        Kind::Scene => "scene",
        Kind::Hand => "hand",
        Kind::Contacts => "contacts",
        Kind::Report => "report",
        Kind::Batch => "batch",
        Kind::Robot => "robot",
    }
}

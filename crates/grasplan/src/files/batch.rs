//! Batch planning over a dataset: many items (each a scene, or a mesh planned in a template
//! scene), one JSON report per item and one table of results.
//!
//! The batch file (TOML, schema `grasplan-batch/1`; paths relative to it):
//!
//! ```toml
//! schema = "grasplan-batch/1"
//! template = "template.toml"     # the scene mesh items are planned in (its object replaced)
//!
//! [[item]]
//! name = "bulb"                  # letters, digits, `.`, `_`, `-`; unique
//! scene = "../bulb.toml"         # a whole scene
//!
//! [[item]]
//! name = "mug"
//! mesh = "meshes/mug.obj"        # the template with this mesh as its object
//! scale = 1                      # mesh coordinates × scale are in the template's unit
//! ```
//!
//! or, without a file, every `.stl` and `.obj` of a folder in a template ([`Batch::folder`]).
//!
//! The output folder holds `reports/ITEM.json` (the report of `grasplan plan --json`, each
//! written whole or not at all) and `results.csv`, written when the batch ends: one row per
//! item in batch order (`item`, `status` = `ok` | `empty` | `error`, `feasible`, `time_s`
//! the plan's wall time, with other items sharing the threads, then `TASK_q` and `TASK_grasp` for every task name in the order
//! first met, and `error`). An item whose report is already there is not planned again: its
//! row is read from the report, so a batch stopped and started again gives the same table
//! as one run through. An item that fails (a broken mesh, a bad scene) gets its error in its
//! row and the batch goes on; it is tried again by the next run.

use super::scene::{load_scene, load_scene_with_mesh, Scene, SceneOverrides};
use super::{parse_toml, read, FileError};
use crate::plan::report::Report;
use crate::plan::{Planner, PlannerSettings};
use rayon::prelude::*;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The schema identifier of batch files.
pub const BATCH_SCHEMA: &str = "grasplan-batch/1";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchFile {
    schema: String,
    template: Option<String>,
    #[serde(default)]
    item: Vec<ItemFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ItemFile {
    name: String,
    scene: Option<String>,
    mesh: Option<String>,
    scale: Option<f64>,
}

/// Where an item's problem comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum ItemSource {
    /// A scene file.
    Scene(PathBuf),
    /// A mesh planned in a template scene (its object replaced by the mesh).
    Mesh {
        /// The template scene file.
        template: PathBuf,
        /// The mesh file.
        mesh: PathBuf,
        /// Mesh coordinates × scale are in the template's length unit.
        scale: f64,
    },
}

/// One item of a batch.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchItem {
    /// Its name: the report's file name and the table's `item`.
    pub name: String,
    /// Its problem.
    pub source: ItemSource,
}

impl BatchItem {
    /// Loads the item's scene.
    ///
    /// # Errors
    /// As [`load_scene`] and [`load_scene_with_mesh`].
    pub fn load(&self, overrides: &SceneOverrides) -> Result<Scene, FileError> {
        match &self.source {
            ItemSource::Scene(path) => load_scene(path, overrides),
            ItemSource::Mesh {
                template,
                mesh,
                scale,
            } => load_scene_with_mesh(template, &self.name, mesh, *scale, overrides),
        }
    }
}

/// A list of items.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    /// The items, in order.
    pub items: Vec<BatchItem>,
}

/// Whether `name` can name a report file: letters, digits, `.`, `_`, `-`, not starting with
/// `.`.
fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
}

impl Batch {
    /// Loads a batch file (see the module documentation).
    ///
    /// # Errors
    /// A missing or unreadable file, a schema error, an item with neither or both of `scene`
    /// and `mesh`, a mesh item without a template, a name that cannot name a file or is
    /// used twice, a scale that is not finite and positive; each naming the item's field.
    pub fn load(path: &Path) -> Result<Batch, FileError> {
        let text = read(path)?;
        let (file, doc) = parse_toml::<BatchFile>(path, &text)?;
        Batch::build(path, file).map_err(|e| doc.locate(path, e))
    }

    fn build(path: &Path, file: BatchFile) -> Result<Batch, FileError> {
        if file.schema != BATCH_SCHEMA {
            return Err(FileError::field(
                path,
                "schema",
                format!("expected \"{BATCH_SCHEMA}\", found \"{}\"", file.schema),
            ));
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        let template = file.template.as_ref().map(|t| dir.join(t));
        if file.item.is_empty() {
            return Err(FileError::field(
                path,
                "item",
                "a batch needs at least one `[[item]]`",
            ));
        }
        let mut items = Vec::with_capacity(file.item.len());
        for (i, it) in file.item.iter().enumerate() {
            let field = |f: &str| format!("item[{i}].{f}");
            let source = match (&it.scene, &it.mesh) {
                (Some(scene), None) => {
                    if it.scale.is_some() {
                        return Err(FileError::field(
                            path,
                            field("scale"),
                            "only for a `mesh` item",
                        ));
                    }
                    ItemSource::Scene(dir.join(scene))
                }
                (None, Some(mesh)) => {
                    let Some(template) = &template else {
                        return Err(FileError::field(
                            path,
                            field("mesh"),
                            "a mesh item needs the batch's `template` scene",
                        ));
                    };
                    ItemSource::Mesh {
                        template: template.clone(),
                        mesh: dir.join(mesh),
                        scale: it.scale.unwrap_or(1.0),
                    }
                }
                _ => {
                    return Err(FileError::field(
                        path,
                        format!("item[{i}]"),
                        "give exactly one of `scene` and `mesh`",
                    ))
                }
            };
            items.push(BatchItem {
                name: it.name.clone(),
                source,
            });
        }
        Batch::checked(items)
            .map_err(|(i, msg)| FileError::field(path, format!("item[{i}].name"), msg))
    }

    /// Every `.stl` and `.obj` file of `dir` (in file-name order), each planned in
    /// `template` at scale 1 and named by its file stem.
    ///
    /// # Errors
    /// An unreadable folder, a folder without meshes, or two meshes with the same stem.
    pub fn folder(template: &Path, dir: &Path) -> Result<Batch, FileError> {
        let entries = std::fs::read_dir(dir)
            .map_err(|e| FileError::file(dir, format!("cannot read: {e}")))?;
        let mut meshes: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.is_file()
                    && p.extension().and_then(|x| x.to_str()).is_some_and(|x| {
                        x.eq_ignore_ascii_case("stl") || x.eq_ignore_ascii_case("obj")
                    })
            })
            .collect();
        meshes.sort();
        if meshes.is_empty() {
            return Err(FileError::file(dir, "no .stl or .obj files in this folder"));
        }
        let items = meshes
            .into_iter()
            .map(|mesh| BatchItem {
                name: mesh
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                source: ItemSource::Mesh {
                    template: template.to_path_buf(),
                    mesh,
                    scale: 1.0,
                },
            })
            .collect();
        Batch::checked(items).map_err(|(_, msg)| FileError::file(dir, msg))
    }

    /// The items, checked: valid and distinct names, finite positive scales.
    fn checked(items: Vec<BatchItem>) -> Result<Batch, (usize, String)> {
        for (i, it) in items.iter().enumerate() {
            if !valid_name(&it.name) {
                return Err((
                    i,
                    format!(
                        "`{}` cannot name a report file: use letters, digits, `.`, `_` and `-`",
                        it.name
                    ),
                ));
            }
            if items[..i].iter().any(|o| o.name == it.name) {
                return Err((i, format!("two items are named `{}`", it.name)));
            }
            if let ItemSource::Mesh { scale, .. } = it.source {
                if !(scale.is_finite() && scale > 0.0) {
                    return Err((i, format!("scale must be finite and > 0, got {scale}")));
                }
            }
        }
        Ok(Batch { items })
    }
}

/// How an item ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ItemStatus {
    /// Planned: feasible grasps, and an optimum for every task.
    Ok,
    /// Planned, but no feasible grasp or a task no grasp can hold.
    Empty,
    /// It could not be planned (its error is in the row).
    Error,
}

impl ItemStatus {
    /// `ok`, `empty` or `error`.
    pub fn as_str(self) -> &'static str {
        match self {
            ItemStatus::Ok => "ok",
            ItemStatus::Empty => "empty",
            ItemStatus::Error => "error",
        }
    }
}

/// One task's optimum in a row.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskCell {
    /// The task's name.
    pub task: String,
    /// Its optimal grasp and Q, if a grasp holds it.
    pub optimum: Option<(usize, f64)>,
}

/// One row of the results table.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchRow {
    /// The item's name.
    pub item: String,
    /// How it ended.
    pub status: ItemStatus,
    /// The number of feasible grasps (not for an error).
    pub feasible: Option<usize>,
    /// The plan's own time \[s\] (the report's `timing.total_s`).
    pub time_s: Option<f64>,
    /// Each task's optimum, in the item's task order.
    pub tasks: Vec<TaskCell>,
    /// The error, for an item that failed.
    pub error: Option<String>,
    /// Whether its report was there already (it was not planned again).
    pub resumed: bool,
}

impl BatchRow {
    /// The row of a report.
    pub fn of_report(item: &str, report: &Report, resumed: bool) -> BatchRow {
        let tasks: Vec<TaskCell> = report
            .tasks
            .iter()
            .map(|t| TaskCell {
                task: t.name.clone(),
                optimum: t.optimum.as_ref().map(|o| (o.grasp, o.q)),
            })
            .collect();
        let empty = report.feasible_count == 0 || tasks.iter().any(|t| t.optimum.is_none());
        BatchRow {
            item: item.to_string(),
            status: if empty {
                ItemStatus::Empty
            } else {
                ItemStatus::Ok
            },
            feasible: Some(report.feasible_count),
            time_s: Some(report.timing.total_s),
            tasks,
            error: None,
            resumed,
        }
    }

    /// The row of an item that failed.
    pub fn of_error(item: &str, error: String) -> BatchRow {
        BatchRow {
            item: item.to_string(),
            status: ItemStatus::Error,
            feasible: None,
            time_s: None,
            tasks: Vec::new(),
            error: Some(error),
            resumed: false,
        }
    }
}

/// Why an item failed: bad input (its files) or anything else (a solver failure).
#[derive(Debug)]
pub enum ItemError {
    /// Bad input.
    Input(String),
    /// Anything else.
    Other(String),
}

/// The report file of `item` in `out`.
pub fn report_path(out: &Path, item: &str) -> PathBuf {
    out.join("reports").join(format!("{item}.json"))
}

/// The report of `item` in `out`, if it is there and complete.
fn finished_report(out: &Path, item: &str) -> Option<Report> {
    let text = std::fs::read_to_string(report_path(out, item)).ok()?;
    serde_json::from_str(&text).ok()
}

/// The row of `item` if its report is in `out` and complete (a finished item, which a
/// batch does not plan again), read from the report.
pub fn finished_row(out: &Path, item: &str) -> Option<BatchRow> {
    finished_report(out, item).map(|r| BatchRow::of_report(item, &r, true))
}

/// Plans one item and returns its row and its report's text (the JSON of `grasplan plan
/// --json`), writing nothing: the half of [`plan_item`] that a worker without the output
/// folder (another machine) does; the caller writes the text with [`write_report`].
///
/// # Errors
/// The item's error, as its row shows it.
pub fn plan_item_text(
    item: &BatchItem,
    overrides: &SceneOverrides,
    settings: &PlannerSettings,
) -> Result<(BatchRow, String), ItemError> {
    let scene = item
        .load(overrides)
        .map_err(|e| ItemError::Input(e.to_string()))?;
    let plan = Planner::new(*settings).plan(&scene.problem).map_err(|e| {
        let message = format!("{}: {e}", scene.path.display());
        if e.is_bad_input() {
            ItemError::Input(message)
        } else {
            ItemError::Other(message)
        }
    })?;
    let report = plan.report(&scene.problem, Some(&scene.path));
    let text = serde_json::to_string_pretty(&report)
        .map_err(|e| ItemError::Other(format!("cannot serialise the report: {e}")))?
        + "\n";
    Ok((BatchRow::of_report(&item.name, &report, false), text))
}

/// Writes `text`, the report of `item`, to `out/reports/ITEM.json`, whole or not at all.
///
/// # Errors
/// The file cannot be written (the message names it).
pub fn write_report(out: &Path, item: &str, text: &str) -> Result<(), String> {
    let path = report_path(out, item);
    crate::atomic_file::write(&path, text.as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Writes the results table `table` ([`results_csv`]) to `path`, whole or not at all.
///
/// # Errors
/// The file cannot be written.
pub fn write_table(path: &Path, table: &str) -> Result<(), String> {
    crate::atomic_file::write(path, table.as_bytes()).map_err(|e| format!("cannot write: {e}"))
}

/// Plans one item and writes its report to `out/reports/ITEM.json` (whole or not at all).
///
/// # Errors
/// The item's error, as its row shows it.
pub fn plan_item(
    item: &BatchItem,
    out: &Path,
    overrides: &SceneOverrides,
    settings: &PlannerSettings,
) -> Result<BatchRow, ItemError> {
    let (row, text) = plan_item_text(item, overrides, settings)?;
    write_report(out, &item.name, &text).map_err(ItemError::Other)?;
    Ok(row)
}

/// What a batch did.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchSummary {
    /// One row per item, in batch order.
    pub rows: Vec<BatchRow>,
    /// Whether an item failed on bad input (the others are solver failures).
    pub input_errors: usize,
}

/// Runs `batch` into the folder `out` (made if missing): every item not finished yet is
/// planned (items in parallel on the current rayon pool, which their plans share),
/// `progress(done, total)` after each, then `out/results.csv` is written.
///
/// # Errors
/// The output folder or the table cannot be written. (An item's failure is in its row.)
pub fn run_batch(
    batch: &Batch,
    out: &Path,
    overrides: &SceneOverrides,
    settings: &PlannerSettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<BatchSummary, FileError> {
    std::fs::create_dir_all(out.join("reports"))
        .map_err(|e| FileError::file(out, format!("cannot make the output folder: {e}")))?;
    let total = batch.items.len();
    let done = AtomicUsize::new(0);
    // The items and each item's own parallel work share the current pool: a pool per item
    // would let the pool's threads start further items while waiting on it, more threads
    // than asked for.
    let settings = PlannerSettings {
        threads: None,
        ..*settings
    };
    let outcomes: Vec<(BatchRow, bool)> = batch
        .items
        .par_iter()
        .map(|item| {
            let row = match finished_row(out, &item.name) {
                Some(row) => (row, false),
                None => match plan_item(item, out, overrides, &settings) {
                    Ok(row) => (row, false),
                    Err(ItemError::Input(e)) => (BatchRow::of_error(&item.name, e), true),
                    Err(ItemError::Other(e)) => (BatchRow::of_error(&item.name, e), false),
                },
            };
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            row
        })
        .collect();
    let input_errors = outcomes.iter().filter(|(_, input)| *input).count();
    let rows: Vec<BatchRow> = outcomes.into_iter().map(|(r, _)| r).collect();
    let path = out.join("results.csv");
    write_table(&path, &results_csv(&rows)).map_err(|e| FileError::file(&path, e))?;
    Ok(BatchSummary { rows, input_errors })
}

/// The results table of `rows` as CSV (see the module documentation): Q in the shortest
/// decimal that reads back to the same number, times in seconds to the microsecond.
pub fn results_csv(rows: &[BatchRow]) -> String {
    let mut tasks: Vec<&str> = Vec::new();
    for r in rows {
        for t in &r.tasks {
            if !tasks.contains(&t.task.as_str()) {
                tasks.push(&t.task);
            }
        }
    }
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    let mut header = vec![
        "item".to_string(),
        "status".to_string(),
        "feasible".to_string(),
        "time_s".to_string(),
    ];
    for t in &tasks {
        header.push(format!("{t}_q"));
        header.push(format!("{t}_grasp"));
    }
    header.push("error".to_string());
    w.write_record(&header).expect("writing to memory");
    for r in rows {
        let mut rec = vec![
            r.item.clone(),
            r.status.as_str().to_string(),
            r.feasible.map(|n| n.to_string()).unwrap_or_default(),
            r.time_s.map(|t| format!("{t:.6}")).unwrap_or_default(),
        ];
        for t in &tasks {
            let cell = r
                .tasks
                .iter()
                .find(|c| c.task == *t)
                .and_then(|c| c.optimum);
            rec.push(cell.map(|(_, q)| format!("{q}")).unwrap_or_default());
            rec.push(cell.map(|(g, _)| g.to_string()).unwrap_or_default());
        }
        rec.push(r.error.clone().unwrap_or_default());
        w.write_record(&rec).expect("writing to memory");
    }
    String::from_utf8(w.into_inner().expect("writing to memory")).expect("UTF-8 fields")
}

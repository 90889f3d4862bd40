//! The library's batch functions (`grasplan::files::batch`) for `grasplan.batch`, the
//! pure-Python driver that runs a batch on Ray. An item crosses to Python as a tuple
//! `(name, scene, template, mesh, scale)` (plain values, which Ray pickles), a row as a
//! dict; the table is the library's `results_csv`, so it is the CLI's table.

use crate::errors::{argument_error, file_error};
use grasplan::files::batch::{
    finished_row, plan_item_text, report_path, results_csv, write_report, Batch, BatchItem,
    BatchRow, ItemError, ItemSource, ItemStatus, TaskCell,
};
use grasplan::files::scene::SceneOverrides;
use grasplan::plan::PlannerSettings;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};

/// An item as Python holds it: `(name, scene, template, mesh, scale)`.
type ItemTuple = (
    String,
    Option<PathBuf>,
    Option<PathBuf>,
    Option<PathBuf>,
    f64,
);

fn to_tuple(item: &BatchItem) -> ItemTuple {
    match &item.source {
        ItemSource::Scene(scene) => (item.name.clone(), Some(scene.clone()), None, None, 1.0),
        ItemSource::Mesh {
            template,
            mesh,
            scale,
        } => (
            item.name.clone(),
            None,
            Some(template.clone()),
            Some(mesh.clone()),
            *scale,
        ),
    }
}

fn from_tuple(py: Python<'_>, t: ItemTuple) -> PyResult<BatchItem> {
    let (name, scene, template, mesh, scale) = t;
    let source = match (scene, template, mesh) {
        (Some(scene), None, None) => ItemSource::Scene(scene),
        (None, Some(template), Some(mesh)) => {
            if !(scale.is_finite() && scale > 0.0) {
                return Err(argument_error(
                    py,
                    "scale",
                    format!("item `{name}`: scale must be finite and > 0, got {scale}"),
                ));
            }
            ItemSource::Mesh {
                template,
                mesh,
                scale,
            }
        }
        _ => {
            return Err(argument_error(
                py,
                "item",
                format!("item `{name}`: give a scene, or a template and a mesh"),
            ))
        }
    };
    Ok(BatchItem { name, source })
}

/// A row as a dict: `item`, `status`, `feasible`, `time_s`, `tasks` (a list of `(task, grasp,
/// q)`, grasp and q `None` where no grasp holds it), `error`, `resumed`, `input_error`.
fn row_dict<'py>(
    py: Python<'py>,
    row: &BatchRow,
    input_error: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("item", &row.item)?;
    d.set_item("status", row.status.as_str())?;
    d.set_item("feasible", row.feasible)?;
    d.set_item("time_s", row.time_s)?;
    let tasks = PyList::empty(py);
    for t in &row.tasks {
        tasks.append((
            &t.task,
            t.optimum.map(|(g, _)| g),
            t.optimum.map(|(_, q)| q),
        ))?;
    }
    d.set_item("tasks", tasks)?;
    d.set_item("error", &row.error)?;
    d.set_item("resumed", row.resumed)?;
    d.set_item("input_error", input_error)?;
    Ok(d)
}

fn from_row_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<BatchRow> {
    let get = |k: &str| {
        d.get_item(k)
            .map_err(|_| argument_error(py, "rows", format!("a row without `{k}`")))
    };
    let status = match get("status")?.extract::<String>()?.as_str() {
        "ok" => ItemStatus::Ok,
        "empty" => ItemStatus::Empty,
        "error" => ItemStatus::Error,
        other => {
            return Err(argument_error(
                py,
                "rows",
                format!("unknown status `{other}`"),
            ))
        }
    };
    let tasks: Vec<(String, Option<usize>, Option<f64>)> = get("tasks")?.extract()?;
    Ok(BatchRow {
        item: get("item")?.extract()?,
        status,
        feasible: get("feasible")?.extract()?,
        time_s: get("time_s")?.extract()?,
        tasks: tasks
            .into_iter()
            .map(|(task, g, q)| TaskCell {
                task,
                optimum: g.zip(q),
            })
            .collect(),
        error: get("error")?.extract()?,
        resumed: get("resumed")?.extract()?,
    })
}

/// The items of a batch file (`grasplan-batch/1`) as tuples.
#[pyfunction]
pub fn _batch_load(py: Python<'_>, path: PathBuf) -> PyResult<Vec<ItemTuple>> {
    let batch = Batch::load(&path).map_err(|e| file_error(py, &e))?;
    Ok(batch.items.iter().map(to_tuple).collect())
}

/// The items of every `.stl` and `.obj` file of `meshes`, planned in `template`.
#[pyfunction]
pub fn _batch_folder(
    py: Python<'_>,
    template: PathBuf,
    meshes: PathBuf,
) -> PyResult<Vec<ItemTuple>> {
    let batch = Batch::folder(&template, &meshes).map_err(|e| file_error(py, &e))?;
    Ok(batch.items.iter().map(to_tuple).collect())
}

/// Plans one item on `threads` threads (the GIL released) and returns `(row, report
/// text)`; an item that fails gives its error row and `None` (it never raises for the
/// item's own failure, as a batch goes on).
#[pyfunction]
pub fn _batch_plan<'py>(
    py: Python<'py>,
    item: ItemTuple,
    threads: usize,
) -> PyResult<(Bound<'py, PyDict>, Option<String>)> {
    let item = from_tuple(py, item)?;
    let threads = NonZeroUsize::new(threads)
        .ok_or_else(|| argument_error(py, "threads", "must be at least 1"))?;
    let settings = PlannerSettings {
        threads: Some(threads),
        ..PlannerSettings::default()
    };
    let outcome = py.detach(|| plan_item_text(&item, &SceneOverrides::default(), &settings));
    match outcome {
        Ok((row, text)) => Ok((row_dict(py, &row, false)?, Some(text))),
        Err(ItemError::Input(e)) => Ok((
            row_dict(py, &BatchRow::of_error(&item.name, e), true)?,
            None,
        )),
        Err(ItemError::Other(e)) => Ok((
            row_dict(py, &BatchRow::of_error(&item.name, e), false)?,
            None,
        )),
    }
}

/// The row of `name` if its report is in `out` and complete, else `None`.
#[pyfunction]
pub fn _batch_finished<'py>(
    py: Python<'py>,
    out: PathBuf,
    name: String,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    finished_row(&out, &name)
        .map(|row| row_dict(py, &row, false))
        .transpose()
}

/// Writes the report `text` of `name` to `out/reports/NAME.json`, whole or not at all;
/// returns its path.
#[pyfunction]
pub fn _batch_write_report(
    py: Python<'_>,
    out: PathBuf,
    name: String,
    text: String,
) -> PyResult<PathBuf> {
    py.detach(|| write_report(&out, &name, &text))
        .map_err(|e| argument_error(py, "out", e))?;
    Ok(report_path(&out, &name))
}

/// The results table of `rows` (CSV, the CLI's), written to `out/results.csv` whole or
/// not at all; returns the table's text.
#[pyfunction]
pub fn _batch_write_table(
    py: Python<'_>,
    out: PathBuf,
    rows: Vec<Bound<'_, PyAny>>,
) -> PyResult<String> {
    let rows = rows
        .iter()
        .map(|r| from_row_dict(py, r))
        .collect::<PyResult<Vec<_>>>()?;
    let table = results_csv(&rows);
    let path = Path::new(&out).join("results.csv");
    grasplan::files::batch::write_table(&path, &table).map_err(|e| argument_error(py, "out", e))?;
    Ok(table)
}

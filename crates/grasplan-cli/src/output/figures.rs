//! The figures: `plan --figures DIR` and `render REPORT --figures DIR [--scene SCENE]`. The
//! drawing is the library's (`grasplan_figures::render_all`); this module reads the report,
//! finds its scene and maps errors to exit codes.

use crate::{print_out, Failure, Outcome};
use anyhow::anyhow;
use grasplan::contact::{ContactModel, TangentBasis};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::files::FileError;
use grasplan::plan::report::{Report, REPORT_SCHEMA};
use grasplan::problem::Problem;
use grasplan::task::TaskKind;
use grasplan_figures::model::SceneMeshes;
use grasplan_figures::{render_all_with, Error, RenderOptions};
use std::path::{Path, PathBuf};

/// Writes every figure of `report` into `dir`. A bad value of a report read from
/// `report_path` is an error naming that file and the field.
pub fn write(
    problem: &Problem,
    report: &Report,
    report_path: Option<&Path>,
    meshes: Option<SceneMeshes>,
    dir: &Path,
    options: &RenderOptions,
) -> Result<Vec<PathBuf>, Failure> {
    render_all_with(problem, report, meshes, dir, options).map_err(|e| match e {
        Error::Report { field, message } => match report_path {
            Some(path) => FileError::field(path, field, message).into(),
            None => Failure::Other(anyhow!(Error::Report { field, message })),
        },
        Error::Mismatch(_) => Failure::Input(anyhow!(e)),
        other => Failure::Other(anyhow!(other).context(format!("figures in {}", dir.display()))),
    })
}

/// The summary's line about the figures.
pub fn summary_line(files: &[PathBuf], dir: &Path) -> String {
    format!("figures    {} files in {}\n", files.len(), dir.display())
}

/// Reads a `grasplan-report/1` file: errors name the file (and the field).
pub fn read_report(path: &Path) -> Result<Report, FileError> {
    let text = grasplan::files::read(path)?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        let mut err = FileError::file(path, format!("not JSON: {e}"));
        err.line = Some(e.line());
        err
    })?;
    match value.get("schema").and_then(|s| s.as_str()) {
        Some(REPORT_SCHEMA) => {}
        Some(other) => {
            return Err(FileError::field(
                path,
                "schema",
                format!("expected \"{REPORT_SCHEMA}\", found \"{other}\""),
            ))
        }
        None => {
            return Err(FileError::field(
                path,
                "schema",
                format!("missing: not a grasplan report (\"{REPORT_SCHEMA}\")"),
            ))
        }
    }
    serde_json::from_value(value)
        .map_err(|e| FileError::file(path, format!("not a complete {REPORT_SCHEMA}: {e}")))
}

/// The scene overrides that reproduce the report's settings.
fn overrides_of(report: &Report) -> SceneOverrides {
    let s = &report.settings;
    let model = match (s.contact_model.as_str(), s.edges) {
        ("linearized", Some(edges)) => Some(ContactModel::LinearizedFriction { edges }),
        ("exact", _) => Some(ContactModel::ExactCone),
        ("frictionless", _) => Some(ContactModel::Frictionless),
        _ => None,
    };
    SceneOverrides {
        coupling_tolerance: Some(s.coupling_tolerance),
        tangent_basis: match s.tangent_basis.as_str() {
            "paper" => Some(TangentBasis::Paper),
            "centroid" => Some(TangentBasis::Centroid),
            _ => None,
        },
        model,
        edges: None,
        samples: None,
    }
}

/// `grasplan render`.
pub fn render(
    report_path: &Path,
    scene_path: Option<&Path>,
    dir: &Path,
    options: &RenderOptions,
    pool: &rayon::ThreadPool,
) -> Result<Outcome, Failure> {
    let report = read_report(report_path)?;
    let scene_path: PathBuf = match scene_path {
        Some(p) => p.to_path_buf(),
        None if report.scene_file.is_empty() => {
            return Err(FileError::field(
                report_path,
                "scene_file",
                "empty: give the scene with --scene",
            )
            .into())
        }
        None => PathBuf::from(&report.scene_file),
    };
    let mut overrides = overrides_of(&report);
    let mut scene = load_scene(&scene_path, &overrides)?;
    // `--samples K` of the plan: formula trajectories and motions sampled K times.
    let resampled: Vec<usize> = scene
        .problem
        .tasks
        .iter()
        .zip(&report.tasks)
        .filter(|(t, r)| {
            matches!(t.kind(), TaskKind::Formulas(_) | TaskKind::Motion { .. })
                && t.samples().len() != r.samples
        })
        .map(|(_, r)| r.samples)
        .collect();
    if let Some(&k) = resampled.first() {
        overrides.samples = Some(k);
        scene = load_scene(&scene_path, &overrides)?;
    }
    if scene.problem.name != report.scene {
        return Err(Failure::Input(anyhow!(
            "{}: the report is of scene \"{}\", but {} is scene \"{}\"",
            report_path.display(),
            report.scene,
            scene_path.display(),
            scene.problem.name
        )));
    }
    let files = pool
        .install(|| {
            write(
                &scene.problem,
                &report,
                Some(report_path),
                None,
                dir,
                options,
            )
        })
        .map_err(|f| match f {
            // A bad value of the report already names the report and the field.
            Failure::Input(e) if e.downcast_ref::<FileError>().is_some() => Failure::Input(e),
            Failure::Input(e) => Failure::Input(e.context(format!(
                "{} and {}",
                report_path.display(),
                scene_path.display()
            ))),
            other => other,
        })?;
    print_out(&summary_line(&files, dir))?;
    Ok(Outcome::Found)
}

//! Figures of a grasplan plan, drawn from a scene and its report
//! ([`grasplan::plan::report::Report`]), so that `grasplan plan --figures` and
//! `grasplan render` (from a saved report) draw the same figures:
//!
//! - [`view`]: the drawable scene data (object parts as triangle meshes, the hand at a grasp's
//!   pose, contacts with their normals and friction cones), in the object frame and the
//!   scene's length unit (schema `grasplan-view/1`). Every 3-D figure is drawn from it.
//! - [`model`]: the report checked against the scene ([`model::PlanData`]: placements, Q of
//!   every grasp under every task) and the construction of [`view::ViewData`] (generic
//!   tessellation through support points).
//! - [`union`]: the object's parts cut to the surface of their union (what the painters
//!   draw).
//! - [`camera`]: the orthographic camera (object frame to pixels), shared by SVG and PNG.
//! - [`canvas`]: 2-D shapes with two outputs, an SVG document and a PNG rendered from it by
//!   resvg (the bundled DejaVu Sans its only font).
//! - [`grasp`]: pictures of a grasp from three viewpoints; [`sigma`]: σ_min along each task,
//!   with the cross comparison; [`qmap`]: Q over the placement grid; [`versus`]: Q
//!   against the classical ε of every grasp.
//! - [`html`]: the interactive 3-D view, one self-contained HTML file (inline viewer, data
//!   as JSON; works offline) in which one orbits, zooms and switches tasks and grasps.
//! - [`render_all`]: every figure, written atomically into a folder.
//!
//! # Files written by [`render_all`]
//!
//! For every task (its name with characters other than letters, digits, `-` and `_`
//! replaced by `_`):
//!
//! | file | what |
//! | --- | --- |
//! | `grasp-<task>-side.svg/.png`, `-oblique`, `-back` | the task's optimal grasp from three viewpoints (the object alone when no grasp holds the task) |
//! | `sigma-<task>.svg/.png` | σ_min of every sample for this task's optimum and every other task's optimum |
//! | `qmap-<task>.svg/.png` | Q over the placements, infeasible and cannot-hold placements marked, the optimum ringed |
//! | `q-vs-eps-<task>.svg/.png` | Q of every grasp against its ε, the task's optimum and the ε-optimal grasp ringed; only when the report ranks every grasp by ε (`plan --rank-by`) |
//!
//! each picture in the formats [`RenderOptions`] asks for (both by default), and always
//! `view.json`, the [`view::ViewData`] of the plan (the best grasps of every task), and
//! `view.html`, the interactive view of the same data.

pub mod camera;
pub mod canvas;
pub mod error;
pub mod grasp;
pub mod html;
pub mod model;
pub mod plot;
pub mod qmap;
pub mod sigma;
pub mod union;
pub mod versus;
pub mod view;

pub use canvas::PngCompression;
pub use error::Error;

use canvas::Canvas;
use grasplan::plan::report::Report;
use grasplan::problem::Problem;
use model::{short_number, PlanData};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use view::ViewData;

/// Options of [`render_all`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderOptions {
    /// Grasps per task in `view.json` (the best first); the pictures show the optimum.
    pub best_n: usize,
    /// Write the pictures as SVG.
    pub svg: bool,
    /// Write the pictures as PNG.
    pub png: bool,
    /// PNG compression.
    pub png_compression: PngCompression,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            best_n: 3,
            svg: true,
            png: true,
            png_compression: PngCompression::Fast,
        }
    }
}

/// A task's name as it appears in file names.
pub fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "task".into()
    } else {
        s
    }
}

/// The file stems of the tasks, made unique by appending the task's index where needed.
fn task_stems(report: &Report) -> Vec<String> {
    let stems: Vec<String> = report.tasks.iter().map(|t| file_stem(&t.name)).collect();
    stems
        .iter()
        .enumerate()
        .map(|(i, s)| {
            if stems.iter().filter(|o| *o == s).count() > 1 {
                format!("{s}-{i}")
            } else {
                s.clone()
            }
        })
        .collect()
}

/// The legend of a task's grasp picture.
pub fn grasp_legend(data: &PlanData, task: usize, viewpoint: &grasp::Viewpoint) -> Vec<String> {
    let tr = &data.report.tasks[task];
    let head = format!("{}: task {} ({})", data.problem.name, tr.name, tr.kind);
    match &tr.optimum {
        Some(o) => {
            let at = match (o.critical.time, o.critical.vertex) {
                (Some(t), _) => format!(", t = {} s", short_number(t, 4)),
                (None, Some(v)) => format!(", vertex {v}"),
                _ => String::new(),
            };
            vec![
                format!(
                    "{head}: optimal grasp {}, Q = {}",
                    o.grasp,
                    short_number(o.q, 4)
                ),
                format!(
                    "critical sample k = {}{at}; placement {}",
                    o.critical.index,
                    data.placement_label(data.report.grasps[o.grasp].placement_index)
                ),
                format!(
                    "view: {}; lengths in {}",
                    viewpoint.name,
                    data.problem.length_unit.symbol()
                ),
            ]
        }
        None => vec![
            format!("{head}: no feasible grasp holds this task"),
            "the object alone".to_string(),
            format!("view: {}", viewpoint.name),
        ],
    }
}

/// One drawing of a task: a viewpoint of its grasp picture, its σ plot or its Q map.
#[derive(Debug, Clone, Copy)]
enum Figure {
    Grasp(&'static grasp::Viewpoint),
    Sigma,
    Qmap,
    /// Q against ε of every grasp (only with the classical metrics of every grasp).
    Versus,
}

/// Whether `report` has what `figure` draws (the Q-against-ε plot needs a ranking by ε).
fn available(report: &Report, figure: Figure) -> bool {
    match figure {
        Figure::Versus => report
            .classical
            .as_ref()
            .is_some_and(|c| c.rank_by.is_some()),
        _ => true,
    }
}

/// The drawings of every task, in file order: (task, figure).
fn figure_list(tasks: usize) -> Vec<(usize, Figure)> {
    (0..tasks)
        .flat_map(|ti| {
            grasp::VIEWPOINTS
                .iter()
                .map(Figure::Grasp)
                .chain([Figure::Sigma, Figure::Qmap, Figure::Versus])
                .map(move |f| (ti, f))
        })
        .collect()
}

/// The file stem of one figure of task `ti`.
fn figure_stem(stems: &[String], ti: usize, figure: Figure) -> String {
    match figure {
        Figure::Grasp(vp) => format!("grasp-{}-{}", stems[ti], vp.name),
        Figure::Sigma => format!("sigma-{}", stems[ti]),
        Figure::Qmap => format!("qmap-{}", stems[ti]),
        Figure::Versus => format!("q-vs-eps-{}", stems[ti]),
    }
}

/// Draws one figure of task `ti`.
fn draw_figure(
    data: &PlanData,
    view: &ViewData,
    ti: usize,
    figure: Figure,
) -> Result<Canvas, Error> {
    Ok(match figure {
        Figure::Grasp(vp) => {
            let optimum = view.tasks[ti].grasps.first();
            let cam = grasp::grasp_camera(view, optimum, vp);
            let legend = grasp_legend(data, ti, vp);
            grasp::draw_grasp(view, optimum, &cam, &legend)
        }
        Figure::Sigma => sigma::draw_sigma(data, &sigma::sigma_plot_data(data, ti)?),
        Figure::Qmap => qmap::draw_qmap(data, &qmap::qmap_data(data, ti)),
        Figure::Versus => match versus::versus_data(data, ti) {
            Some(v) => versus::draw_versus(data, &v),
            None => {
                return Err(Error::Report {
                    field: "classical.rank_by".into(),
                    message: "a Q-against-ε plot needs the ranking of every grasp".into(),
                })
            }
        },
    })
}

/// Every drawing of the plan, by file stem: the grasp pictures, σ plots and Q maps (drawn
/// in parallel; the first error in file order is returned).
pub fn drawings(data: &PlanData, view: &ViewData) -> Result<Vec<(String, Canvas)>, Error> {
    let stems = task_stems(data.report);
    figure_list(data.report.tasks.len())
        .into_iter()
        .filter(|&(_, f)| available(data.report, f))
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|(ti, f)| Ok((figure_stem(&stems, ti, f), draw_figure(data, view, ti, f)?)))
        .collect::<Vec<_>>()
        .into_iter()
        .collect()
}

/// Writes `bytes` to `path` whole or not at all ([`grasplan::atomic_file::write_regenerable`]:
/// figures can be made again, so an old file is removed before the new one is renamed into
/// place); the error names the file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    grasplan::atomic_file::write_regenerable(path, bytes).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Removes `path` if it exists ([`grasplan::atomic_file::remove_if_present`]); the error
/// names the file.
fn remove_if_present(path: &Path) -> Result<(), Error> {
    grasplan::atomic_file::remove_if_present(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Draws every figure of `report` (a plan of `scene`) into `dir` (created if missing) and
/// returns the files written, in a fixed order. A picture file of a format that `options`
/// does not ask for is removed if present (no stale picture of another plan is left beside
/// the new ones). The same scene and report give byte-identical
/// files.
pub fn render_all(
    problem: &Problem,
    report: &Report,
    dir: &Path,
    options: &RenderOptions,
) -> Result<Vec<PathBuf>, Error> {
    render_all_with(problem, report, None, dir, options)
}

/// [`render_all`] with the scene's meshes tessellated beforehand ([`model::scene_meshes`]
/// needs no report, so `grasplan plan --figures` tessellates while it plans); `None`
/// tessellates them here. The files are the same either way.
pub fn render_all_with(
    problem: &Problem,
    report: &Report,
    meshes: Option<model::SceneMeshes>,
    dir: &Path,
    options: &RenderOptions,
) -> Result<Vec<PathBuf>, Error> {
    let (data, meshes) = match meshes {
        Some(m) => (PlanData::new(problem, report)?, m),
        None => {
            // The meshes need no Q: they are tessellated while Q of every grasp is computed.
            let (data, meshes) = rayon::join(
                || PlanData::new(problem, report),
                || model::scene_meshes(problem),
            );
            (data?, meshes?)
        }
    };
    let view = model::view_data_with(&data, meshes, options.best_n)?;
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let stems = task_stems(data.report);
    // Every figure is drawn, turned into SVG and PNG and written as one job; view.json and
    // view.html are one more.
    let write = |name: String, bytes: &[u8]| -> Result<PathBuf, Error> {
        let path = dir.join(name);
        write_atomically(&path, bytes)?;
        Ok(path)
    };
    let (pages, figures) = rayon::join(
        || -> Result<Vec<PathBuf>, Error> {
            let view_json = serde_json::to_string(&view).expect("view data serialises") + "\n";
            let html = html::view_html(&view);
            Ok(vec![
                write("view.json".into(), view_json.as_bytes())?,
                write("view.html".into(), html.as_bytes())?,
            ])
        },
        || {
            figure_list(report.tasks.len())
                .into_par_iter()
                .map(|(ti, f)| -> Result<Vec<PathBuf>, Error> {
                    let stem = figure_stem(&stems, ti, f);
                    let (svg, png) = (format!("{stem}.svg"), format!("{stem}.png"));
                    // A picture of a format not asked for is removed, so that the folder
                    // never holds pictures of two plans under one name.
                    // So is one the report cannot draw (a Q-against-ε plot of an earlier plan).
                    let drawn = available(report, f);
                    for (wanted, name) in [(options.svg, &svg), (options.png, &png)] {
                        if !(wanted && drawn) {
                            remove_if_present(&dir.join(name))?;
                        }
                    }
                    if !drawn || (!options.svg && !options.png) {
                        return Ok(Vec::new());
                    }
                    let canvas = draw_figure(&data, &view, ti, f)?;
                    let mut paths = Vec::with_capacity(2);
                    if options.svg {
                        paths.push(write(svg, canvas.to_svg().as_bytes())?);
                    }
                    if options.png {
                        let bytes = canvas.to_png(options.png_compression).map_err(|source| {
                            Error::Png {
                                path: dir.join(&png),
                                source,
                            }
                        })?;
                        paths.push(write(png, &bytes)?);
                    }
                    Ok(paths)
                })
                .collect::<Vec<_>>()
        },
    );
    let mut files = pages?;
    for f in figures {
        files.extend(f?);
    }
    Ok(files)
}

//! The task plot: σ_min of every sample of a task (against t for trajectories and tables, per
//! vertex for wrench polytopes) for the task's own optimum and for every other task's
//! optimum evaluated on it (the cross comparison of Section 5), with the force bound σ = 1
//! and the critical sample k̂ marked.

use crate::canvas::{Anchor, Canvas, Fill, Rgb, Shape, Stroke};
use crate::error::Error;
use crate::model::{figure_quality_settings, short_number, PlanData};
use crate::plot::{ticks, Axes, SERIES, TEXT};
use grasplan::quality::{GraspEvaluator, Quality, QualitySettings};
use grasplan::task::SampleAt;

/// How far a plotted σ may be from the exact σ_min, relative to max(1, Q) of its curve (σ
/// is dimensionless): the exact cone's σ at a sample is the midpoint of its LP bracket
/// ([`GraspEvaluator::sigmas_within`]) when the bracket is at most this wide, so within half
/// of it of the exact value. The σ axis spans at least 0 to 1.08 max(1, Q) over its 370
/// pixels, so a plotted point is within 1/50 of a pixel of the exact one. The LP models' σ
/// are exact, and so are the exact cone's at the vertices of a wrench polytope.
pub const SIGMA_TOLERANCE: f64 = 1e-4;

/// σ_min of one grasp along one task.
#[derive(Debug, Clone, PartialEq)]
pub struct SigmaSeries {
    /// The task whose optimum the grasp is.
    pub optimum_of: String,
    /// The grasp id.
    pub grasp: usize,
    /// σ_min of every sample (`None`: that sample cannot be equilibrated): exact with the LP
    /// models; with the exact cone along a trajectory within max(1, Q) [`SIGMA_TOLERANCE`] / 2
    /// of the exact value (Q = 1 when the grasp cannot hold the task), and exact (Q) at the
    /// critical sample.
    pub sigmas: Vec<Option<f64>>,
    /// Q = max σ_min and the critical sample k̂, when every sample can be equilibrated.
    pub q: Option<(f64, usize)>,
}

/// The data of one task's plot.
#[derive(Debug, Clone, PartialEq)]
pub struct SigmaPlot {
    /// The task's index in the scene.
    pub task: usize,
    /// Abscissa of every sample: its time \[s\], or its vertex index.
    pub x: Vec<f64>,
    /// Whether `x` is time (trajectories, tables) or the vertex index (polytopes).
    pub is_time: bool,
    /// The task's own optimum first (if any), then the other tasks' optima in scene order.
    pub series: Vec<SigmaSeries>,
}

/// σ_min of every sample of task `task` under grasp `grasp` (the optimum of task
/// `optimum_of`), with Q and k̂ as the plan finds them, from one evaluator. Where every
/// sample is solved (the LP models, a wrench polytope's vertices) the σ's are those of Q's
/// own scan (`record_sigmas`), or of a scan of every sample when the grasp cannot hold the
/// task; along a trajectory with the exact cone they are bracketed to max(1, Q)
/// [`SIGMA_TOLERANCE`] ([`GraspEvaluator::sigmas_within`]), and a plotted σ above Q (a
/// midpoint for a sample just below Q) is drawn at Q, which is nearer the exact value.
pub fn sigma_series(
    data: &PlanData,
    optimum_of: &str,
    grasp: usize,
    task: usize,
) -> Result<SigmaSeries, Error> {
    let task_data = &data.problem.tasks[task];
    let samples = task_data.samples();
    let settings = figure_quality_settings(data.problem);
    let bracketed = GraspEvaluator::brackets_sigmas(&settings.model, samples);
    let settings = QualitySettings {
        record_sigmas: !bracketed,
        ..settings
    };
    let mut ev = GraspEvaluator::new(&data.contacts[grasp], &settings)?;
    let (q, recorded) = match ev.quality(task_data)? {
        Quality::Holds {
            q,
            critical_index,
            sigmas,
        } => (Some((q, critical_index)), sigmas),
        Quality::CannotHold { .. } => (None, None),
    };
    let mut sigmas = match recorded {
        Some(s) => s.into_iter().map(Some).collect(),
        None if bracketed => {
            let scale = q.map_or(1.0, |(q, _)| q.max(1.0));
            ev.sigmas_within(samples, SIGMA_TOLERANCE * scale)?
        }
        None => ev.sigmas_within(samples, 0.0)?,
    };
    if let Some((q, k)) = q {
        for s in sigmas.iter_mut().flatten() {
            *s = s.min(q);
        }
        sigmas[k] = Some(q);
    }
    Ok(SigmaSeries {
        optimum_of: optimum_of.to_string(),
        grasp,
        sigmas,
        q,
    })
}

/// The plot data of task `task`.
pub fn sigma_plot_data(data: &PlanData, task: usize) -> Result<SigmaPlot, Error> {
    let t = &data.problem.tasks[task];
    let mut is_time = true;
    let x = t
        .samples()
        .iter()
        .map(|s| match s.at {
            SampleAt::Time(t) => t,
            SampleAt::Vertex(v) => {
                is_time = false;
                v as f64
            }
        })
        .collect();
    let order = std::iter::once(task).chain((0..data.report.tasks.len()).filter(|&j| j != task));
    let mut series = Vec::new();
    for j in order {
        if let Some(o) = &data.report.tasks[j].optimum {
            series.push(sigma_series(
                data,
                &data.report.tasks[j].name,
                o.grasp,
                task,
            )?);
        }
    }
    Ok(SigmaPlot {
        task,
        x,
        is_time,
        series,
    })
}

/// Plot size \[px\].
pub const WIDTH: u32 = 900;
/// Plot size \[px\].
pub const HEIGHT: u32 = 500;

/// The task plot.
pub fn draw_sigma(data: &PlanData, plot: &SigmaPlot) -> Canvas {
    let task = &data.report.tasks[plot.task];
    let mut c = Canvas::new(WIDTH, HEIGHT);
    let title = format!(
        "{}: σ_min along task {} ({}, {} {})",
        data.problem.name,
        task.name,
        task.kind,
        plot.x.len(),
        if plot.is_time { "samples" } else { "vertices" }
    );
    c.text([70.0, 26.0], title, 17.0, TEXT, Anchor::Start);
    let max_sigma = plot
        .series
        .iter()
        .flat_map(|s| s.sigmas.iter().flatten())
        .fold(0.0f64, |a, &b| a.max(b));
    let y_hi = (max_sigma.max(1.0) * 1.08).max(1.1);
    let (x_lo, x_hi) = match (plot.x.first(), plot.x.last()) {
        (Some(&a), Some(&b)) if b > a => (a, b),
        (Some(&a), _) => (a - 1.0, a + 1.0),
        _ => (0.0, 1.0),
    };
    let pad = if plot.is_time { 0.0 } else { 0.5 };
    let axes = Axes {
        x0: 70.0,
        y0: 70.0,
        w: WIDTH as f64 - 100.0,
        h: HEIGHT as f64 - 70.0 - 60.0,
        x_range: (x_lo - pad, x_hi + pad),
        y_range: (0.0, y_hi),
    };
    let x_label = if plot.is_time {
        "t [s]"
    } else {
        "vertex of the wrench polytope"
    };
    let x_ticks = if plot.is_time {
        ticks(x_lo, x_hi, 10)
    } else {
        ticks(x_lo, x_hi, 12)
            .into_iter()
            .filter(|v| v.fract() == 0.0)
            .collect()
    };
    axes.draw(
        &mut c,
        x_label,
        "σ_min = min over forces of max_i f_in / f_i^U",
        &x_ticks,
    );
    // The force bound.
    let y1 = axes.py(1.0);
    c.line(
        [axes.x0, y1],
        [axes.x0 + axes.w, y1],
        Stroke {
            color: Rgb(200, 30, 30),
            width: 1.5,
            opacity: 1.0,
            dash: Some(6.0),
        },
    );
    c.text(
        [axes.x0 + 6.0, y1 + 15.0],
        "σ = 1: the force bound",
        12.0,
        Rgb(200, 30, 30),
        Anchor::Start,
    );
    if plot.series.is_empty() {
        c.text(
            [axes.x0 + 0.5 * axes.w, axes.y0 + 0.5 * axes.h],
            "no grasp holds any task: nothing to plot",
            15.0,
            TEXT,
            Anchor::Middle,
        );
    }
    // Series, the task's own optimum drawn last (on top).
    for (si, s) in plot.series.iter().enumerate().rev() {
        let color = SERIES[si % SERIES.len()];
        let width = if si == 0 { 2.2 } else { 1.5 };
        if plot.is_time {
            let mut run: Vec<[f64; 2]> = Vec::new();
            for (x, sigma) in plot.x.iter().zip(&s.sigmas) {
                match sigma {
                    Some(v) => run.push([axes.px(*x), axes.py(*v)]),
                    None => {
                        if run.len() > 1 {
                            c.push(Shape::Polyline {
                                points: std::mem::take(&mut run),
                                stroke: Stroke::solid(color, width),
                            });
                        }
                        run.clear();
                    }
                }
            }
            if run.len() > 1 {
                c.push(Shape::Polyline {
                    points: run,
                    stroke: Stroke::solid(color, width),
                });
            } else if let Some(p) = run.first() {
                c.push(Shape::Circle {
                    center: *p,
                    radius: 2.0,
                    fill: Some(Fill::solid(color)),
                    stroke: None,
                });
            }
        } else {
            let shift = (si as f64 - 0.5 * (plot.series.len() as f64 - 1.0)) * 0.12;
            for (x, sigma) in plot.x.iter().zip(&s.sigmas) {
                if let Some(v) = sigma {
                    c.push(Shape::Circle {
                        center: [axes.px(*x + shift), axes.py(*v)],
                        radius: 3.0,
                        fill: Some(Fill::solid(color)),
                        stroke: None,
                    });
                }
            }
        }
        // Samples that cannot be equilibrated: crosses along the top.
        for (x, sigma) in plot.x.iter().zip(&s.sigmas) {
            if sigma.is_none() {
                let (px, py) = (axes.px(*x), axes.y0 + 6.0 + 8.0 * si as f64);
                c.line(
                    [px - 3.0, py - 3.0],
                    [px + 3.0, py + 3.0],
                    Stroke::solid(color, 1.2),
                );
                c.line(
                    [px - 3.0, py + 3.0],
                    [px + 3.0, py - 3.0],
                    Stroke::solid(color, 1.2),
                );
            }
        }
        // The critical sample.
        if let Some((q, k)) = s.q {
            let p = [axes.px(plot.x[k]), axes.py(q)];
            c.push(Shape::Circle {
                center: p,
                radius: 6.5,
                fill: None,
                stroke: Some(Stroke::solid(Rgb(0, 0, 0), 2.0)),
            });
            if si == 0 {
                let at = if plot.is_time {
                    format!("t = {} s", short_number(plot.x[k], 3))
                } else {
                    format!("vertex {k}")
                };
                let right = p[0] > axes.x0 + 0.7 * axes.w;
                c.text(
                    [if right { p[0] - 10.0 } else { p[0] + 10.0 }, p[1] - 10.0],
                    format!("critical sample k = {k} ({at}): Q = {}", short_number(q, 4)),
                    12.0,
                    TEXT,
                    if right { Anchor::End } else { Anchor::Start },
                );
            }
        }
    }
    // Key, above the plot.
    let mut kx = axes.x0;
    for (si, s) in plot.series.iter().enumerate() {
        let color = SERIES[si % SERIES.len()];
        let q = match s.q {
            Some((q, _)) => format!("Q = {}", short_number(q, 4)),
            None => "cannot hold (×: samples not equilibrated)".to_string(),
        };
        let label = if si == 0 && s.optimum_of == task.name {
            format!("this task's optimum, grasp {}: {q}", s.grasp)
        } else {
            format!("optimum of {}, grasp {}: {q}", s.optimum_of, s.grasp)
        };
        c.line([kx, 50.0], [kx + 22.0, 50.0], Stroke::solid(color, 2.2));
        c.text([kx + 28.0, 54.0], label.clone(), 12.0, TEXT, Anchor::Start);
        kx += 50.0 + crate::canvas::text_width(&label, 12.0);
    }
    if task.optimum.is_none() {
        c.text(
            [axes.x0 + 0.5 * axes.w, axes.y0 + axes.h - 12.0],
            "no feasible grasp holds this task",
            14.0,
            Rgb(200, 30, 30),
            Anchor::Middle,
        );
    }
    c
}

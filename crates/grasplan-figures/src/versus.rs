//! The task criterion against the classical one: Q of every feasible grasp under a task
//! (up: more force needed) against its Ferrari–Canny ε (right: a larger ball of wrenches
//! resisted), one dot per grasp that holds the task. The task's optimum (smallest Q) and the
//! ε-optimal grasp (largest ε) are ringed and labelled: where they differ, the grasp the
//! classical metric prefers needs more force for this task than the task's own optimum, which
//! is the paper's point. Drawn when the report has the classical metrics of every grasp
//! (`plan --rank-by`).

use crate::canvas::{Anchor, Canvas, Fill, Rgb, Shape, Stroke};
use crate::model::{short_number, PlanData};
use crate::plot::{ticks, Axes, TEXT};

/// Width of the figure \[px\].
pub const WIDTH: u32 = 760;
/// Height of the figure \[px\].
pub const HEIGHT: u32 = 560;

const DOT: Rgb = Rgb(70, 110, 170);
const Q_OPTIMUM: Rgb = Rgb(200, 30, 30);
const EPS_OPTIMUM: Rgb = Rgb(20, 140, 60);

/// The points of one task: (grasp, ε, Q) of every grasp with both, and the two optima.
#[derive(Debug, Clone, PartialEq)]
pub struct Versus {
    /// The task's index.
    pub task: usize,
    /// The metric's report name (`eps_l1` or `eps_linf`).
    pub metric: String,
    /// (grasp id, ε, Q) of every grasp that holds the task and has the metric.
    pub points: Vec<(usize, f64, f64)>,
    /// The task's optimum (grasp id, Q).
    pub q_optimum: Option<(usize, f64)>,
    /// The ε-optimal grasp (grasp id, ε).
    pub eps_optimum: Option<(usize, f64)>,
}

/// The plot data of `task`, or `None` when the report has no ranking by ε (the classical
/// metrics of every grasp).
pub fn versus_data(data: &PlanData, task: usize) -> Option<Versus> {
    let classical = data.report.classical.as_ref()?;
    let rank = classical.rank_by.as_ref()?;
    let linf = rank.metric == "eps_linf";
    let points = classical
        .grasps
        .iter()
        .filter_map(|g| {
            let eps = if linf { g.eps_linf } else { Some(g.eps_l1) };
            let q = data.q.get(task)?.get(g.grasp).copied().flatten();
            Some((g.grasp, eps?, q?))
        })
        .collect();
    let q_optimum = data.report.tasks[task]
        .optimum
        .as_ref()
        .map(|o| (o.grasp, o.q));
    let eps_optimum = rank.grasp.zip(rank.value);
    Some(Versus {
        task,
        metric: rank.metric.clone(),
        points,
        q_optimum,
        eps_optimum,
    })
}

/// The figure of one task.
pub fn draw_versus(data: &PlanData, v: &Versus) -> Canvas {
    let task = &data.report.tasks[v.task];
    let symbol = if v.metric == "eps_linf" {
        "ε∞"
    } else {
        "ε₁"
    };
    let mut c = Canvas::new(WIDTH, HEIGHT);
    c.text(
        [80.0, 26.0],
        format!(
            "{}: Q under task {} against {symbol}, {} grasps that hold it",
            data.problem.name,
            task.name,
            v.points.len()
        ),
        17.0,
        TEXT,
        Anchor::Start,
    );
    let range = |vals: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        if !(lo.is_finite() && hi.is_finite()) {
            (0.0, 1.0)
        } else {
            let pad = ((hi - lo) * 0.06).max(hi.abs() * 0.02).max(1e-12);
            (lo - pad, hi + pad)
        }
    };
    let x_range = range(&mut v.points.iter().map(|p| p.1));
    let y_range = range(&mut v.points.iter().map(|p| p.2));
    let axes = Axes {
        x0: 80.0,
        y0: 70.0,
        w: WIDTH as f64 - 110.0,
        h: HEIGHT as f64 - 70.0 - 80.0,
        x_range,
        y_range,
    };
    axes.draw(
        &mut c,
        &format!("{symbol} (Ferrari–Canny, unit normal forces; larger: better)"),
        "Q: the largest normalised force needed (smaller: better)",
        &ticks(x_range.0, x_range.1, 8),
    );
    if v.points.is_empty() {
        c.text(
            [axes.x0 + 0.5 * axes.w, axes.y0 + 0.5 * axes.h],
            format!("no grasp both holds the task and has {symbol}: nothing to plot"),
            15.0,
            TEXT,
            Anchor::Middle,
        );
        return c;
    }
    for &(_, eps, q) in &v.points {
        c.push(Shape::Circle {
            center: [axes.px(eps), axes.py(q)],
            radius: 3.0,
            fill: Some(Fill {
                color: DOT,
                opacity: 0.55,
            }),
            stroke: None,
        });
    }
    let find = |id: usize| v.points.iter().find(|p| p.0 == id);
    let mut legend = Vec::new();
    if let Some(&(id, eps, q)) = v.q_optimum.and_then(|(id, _)| find(id)) {
        ring(&mut c, &axes, eps, q, Q_OPTIMUM, 8.0);
        legend.push((
            Q_OPTIMUM,
            format!(
                "task optimum: grasp {id}, Q = {}, {symbol} = {}",
                short_number(q, 4),
                short_number(eps, 4)
            ),
        ));
    }
    if let Some((id, eps)) = v.eps_optimum {
        match find(id) {
            Some(&(_, _, q)) => {
                ring(&mut c, &axes, eps, q, EPS_OPTIMUM, 11.0);
                legend.push((
                    EPS_OPTIMUM,
                    format!(
                        "{symbol}-optimal: grasp {id}, {symbol} = {}, Q = {}",
                        short_number(eps, 4),
                        short_number(q, 4)
                    ),
                ));
            }
            None => legend.push((
                EPS_OPTIMUM,
                format!(
                    "{symbol}-optimal: grasp {id}, {symbol} = {}, cannot hold the task",
                    short_number(eps, 4)
                ),
            )),
        }
    }
    // The legend in the top right corner, where a grasp with both a large ε and a large Q
    // would be: rare, as the figure shows.
    for (i, (color, text)) in legend.into_iter().enumerate() {
        let y = axes.y0 + 18.0 + 18.0 * i as f64;
        let right = axes.x0 + axes.w - 12.0;
        c.push(Shape::Circle {
            center: [right, y - 4.0],
            radius: 5.0,
            fill: None,
            stroke: Some(Stroke::solid(color, 2.0)),
        });
        c.text([right - 12.0, y], text, 12.0, color, Anchor::End);
    }
    c
}

fn ring(c: &mut Canvas, axes: &Axes, eps: f64, q: f64, color: Rgb, radius: f64) {
    c.push(Shape::Circle {
        center: [axes.px(eps), axes.py(q)],
        radius,
        fill: None,
        stroke: Some(Stroke::solid(color, 2.0)),
    });
}

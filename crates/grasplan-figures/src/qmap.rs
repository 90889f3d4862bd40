//! The search map: Q of a task over the placement grid. A set whose placements form a full
//! grid over its three parameters is drawn as one panel per value of the first parameter
//! (e.g. φ), cells over the other two (ψ across, θ down); any other set (e.g. directions on a
//! Fibonacci sphere) as a scatter over its last two parameters. A placement with several
//! grasps shows its best Q; placements without a feasible grasp and those whose grasps
//! cannot hold the task are shown as such; the optimum is ringed.

use crate::canvas::{Anchor, Canvas, Fill, Rgb, Shape, Stroke};
use crate::model::{param_symbol, param_text, short_number, PlanData};
use crate::plot::{ticks, viridis, TEXT};

/// What a placement shows for one task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell {
    /// No feasible grasp at this placement.
    Infeasible,
    /// Feasible grasps, none of which holds the task.
    CannotHold,
    /// The best Q of the placement's grasps, and that grasp's id.
    Holds {
        /// Q.
        q: f64,
        /// The grasp.
        grasp: usize,
    },
}

/// The map data of one task: a cell per placement (report order) and the optimum's
/// placement.
#[derive(Debug, Clone, PartialEq)]
pub struct QMap {
    /// The task's index.
    pub task: usize,
    /// One cell per placement.
    pub cells: Vec<Cell>,
    /// The placement of the task's optimum.
    pub optimum: Option<usize>,
}

/// The map data of task `task`. Ties within a placement go to the lower grasp id.
pub fn qmap_data(data: &PlanData, task: usize) -> QMap {
    let mut cells = vec![Cell::Infeasible; data.placements.len()];
    for g in &data.report.grasps {
        let cell = &mut cells[g.placement_index];
        match (data.q[task][g.id], *cell) {
            (None, Cell::Infeasible) => *cell = Cell::CannotHold,
            (Some(q), Cell::Infeasible | Cell::CannotHold) => {
                *cell = Cell::Holds { q, grasp: g.id }
            }
            (Some(q), Cell::Holds { q: best, .. }) if q < best => {
                *cell = Cell::Holds { q, grasp: g.id }
            }
            _ => {}
        }
    }
    let optimum = data.report.tasks[task]
        .optimum
        .as_ref()
        .map(|o| data.report.grasps[o.grasp].placement_index);
    QMap {
        task,
        cells,
        optimum,
    }
}

const INFEASIBLE: Rgb = Rgb(228, 228, 228);
const CANNOT_HOLD: Rgb = Rgb(95, 95, 95);
const OPTIMUM: Rgb = Rgb(230, 20, 20);

/// The colour of Q in `[lo, hi]`: bright is small (good).
fn q_color(q: f64, lo: f64, hi: f64) -> Rgb {
    let t = if hi > lo { (q - lo) / (hi - lo) } else { 0.0 };
    viridis(1.0 - t)
}

/// The sorted distinct values of parameter `k` over `idx`.
fn distinct(data: &PlanData, idx: &[usize], k: usize) -> Vec<f64> {
    let mut v: Vec<f64> = idx
        .iter()
        .map(|&i| data.placements[i].params[k].1)
        .collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// A placement set laid out for drawing.
enum Layout {
    /// `values[k]` per parameter; `at[(i0 · n1 + i1) · n2 + i2]` the placement.
    Grid {
        values: [Vec<f64>; 3],
        at: Vec<usize>,
    },
    /// Placements drawn as markers over the first two parameters, the best over the last.
    Scatter { idx: Vec<usize> },
}

fn layout(data: &PlanData, set: usize) -> Layout {
    let idx: Vec<usize> = (0..data.placements.len())
        .filter(|&i| data.placements[i].set == set)
        .collect();
    let values = [0, 1, 2].map(|k| distinct(data, &idx, k));
    let n = [values[0].len(), values[1].len(), values[2].len()];
    if n[0] * n[1] * n[2] == idx.len() && !idx.is_empty() {
        let mut at = vec![usize::MAX; idx.len()];
        let mut ok = true;
        for &i in &idx {
            let p = &data.placements[i].params;
            let pos = [0, 1, 2].map(|k| {
                values[k]
                    .binary_search_by(|v| v.total_cmp(&p[k].1))
                    .unwrap_or(0)
            });
            let slot = (pos[0] * n[1] + pos[1]) * n[2] + pos[2];
            if at[slot] != usize::MAX {
                ok = false;
                break;
            }
            at[slot] = i;
        }
        if ok {
            return Layout::Grid { values, at };
        }
    }
    Layout::Scatter { idx }
}

const PANEL_COLUMNS: usize = 5;
const PANEL_W: f64 = 150.0;
const PANEL_GAP: f64 = 26.0;
const LEFT: f64 = 64.0;
const SCATTER_H: f64 = 260.0;
const KEY_TOP: f64 = 90.0;
const KEY_BAR: f64 = 200.0;
const KEY_BOTTOM: f64 = KEY_TOP + KEY_BAR + 100.0;

/// The search map of one task.
pub fn draw_qmap(data: &PlanData, map: &QMap) -> Canvas {
    let task = &data.report.tasks[map.task];
    let holds: Vec<f64> = map
        .cells
        .iter()
        .filter_map(|c| match c {
            Cell::Holds { q, .. } => Some(*q),
            _ => None,
        })
        .collect();
    let lo = holds.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = holds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if holds.is_empty() {
        (0.0, 1.0)
    } else {
        (lo, hi)
    };
    // The colours span [lo, 2 lo] at most, so that the grasps near the optimum stay
    // distinct; larger Q take the end colour (the key says so).
    let clipped = lo > 0.0 && hi > 2.0 * lo;
    let (lo, hi_c) = (lo, if clipped { 2.0 * lo } else { hi });
    let layouts: Vec<Layout> = (0..data.problem.placement_sets.len())
        .map(|s| layout(data, s))
        .collect();
    // Heights of each set's block.
    let block_h: Vec<f64> = layouts
        .iter()
        .map(|l| match l {
            Layout::Grid { values, .. } => {
                let cell = (PANEL_W / values[1].len() as f64).min(24.0);
                let rows = values[0].len().div_ceil(PANEL_COLUMNS);
                rows as f64 * (cell * values[2].len() as f64 + 62.0) + 30.0
            }
            Layout::Scatter { .. } => SCATTER_H + 80.0,
        })
        .collect();
    let width = (LEFT + PANEL_COLUMNS as f64 * (PANEL_W + PANEL_GAP) + 150.0) as u32;
    let height = (70.0 + block_h.iter().sum::<f64>() + 40.0).max(KEY_BOTTOM + 20.0) as u32;
    let mut c = Canvas::new(width, height);
    c.text(
        [LEFT, 26.0],
        format!(
            "{}: Q of task {} over the placements",
            data.problem.name, task.name
        ),
        17.0,
        TEXT,
        Anchor::Start,
    );
    let sub = match &task.optimum {
        Some(o) => format!(
            "best Q per placement; optimum (ringed): grasp {}, Q = {}, {}",
            o.grasp,
            short_number(o.q, 4),
            data.placement_label(data.report.grasps[o.grasp].placement_index)
        ),
        None => "best Q per placement; no feasible grasp holds this task".to_string(),
    };
    c.text([LEFT, 48.0], sub, 13.0, TEXT, Anchor::Start);
    let mut y = 70.0;
    for (set, (l, h)) in layouts.iter().zip(&block_h).enumerate() {
        c.text(
            [LEFT, y + 14.0],
            format!(
                "placement set \"{}\"",
                data.problem.placement_sets[set].name
            ),
            14.0,
            TEXT,
            Anchor::Start,
        );
        match l {
            Layout::Grid { values, at } => {
                draw_grid(&mut c, data, map, set, values, at, y + 30.0, lo, hi_c)
            }
            Layout::Scatter { idx } => {
                draw_scatter(&mut c, data, map, set, idx, y + 30.0, lo, hi_c)
            }
        }
        y += h;
    }
    draw_key(
        &mut c,
        width as f64 - 130.0,
        KEY_TOP,
        lo,
        hi_c,
        clipped,
        !holds.is_empty(),
    );
    c
}

#[allow(clippy::too_many_arguments)] // one block of the figure: its data, place and colour range
fn draw_grid(
    c: &mut Canvas,
    data: &PlanData,
    map: &QMap,
    set: usize,
    values: &[Vec<f64>; 3],
    at: &[usize],
    top: f64,
    lo: f64,
    hi: f64,
) {
    let (n1, n2) = (values[1].len(), values[2].len());
    let cell = (PANEL_W / n1 as f64).min(24.0);
    let names = data.placements[at[0]]
        .params
        .map(|(n, _)| param_symbol(n).to_string());
    let panel_h = cell * n2 as f64;
    for (i0, v0) in values[0].iter().enumerate() {
        let (row, col) = (i0 / PANEL_COLUMNS, i0 % PANEL_COLUMNS);
        let x0 = LEFT + col as f64 * (PANEL_W + PANEL_GAP);
        let y0 = top + 18.0 + row as f64 * (panel_h + 62.0);
        c.text(
            [x0 + 0.5 * cell * n1 as f64, y0 - 6.0],
            format!("{} = {}", names[0], param_text(data.problem, set, 0, *v0)),
            13.0,
            TEXT,
            Anchor::Middle,
        );
        for i1 in 0..n1 {
            for i2 in 0..n2 {
                let p = at[(i0 * n1 + i1) * n2 + i2];
                let fill = match map.cells[p] {
                    Cell::Infeasible => INFEASIBLE,
                    Cell::CannotHold => CANNOT_HOLD,
                    Cell::Holds { q, .. } => q_color(q, lo, hi),
                };
                let (x, y) = (x0 + i1 as f64 * cell, y0 + i2 as f64 * cell);
                // A one-pixel white gap between cells.
                c.facet_rect(x + 0.5, y + 0.5, cell - 1.0, cell - 1.0, fill);
                if map.optimum == Some(p) {
                    c.push(Shape::Circle {
                        center: [x + 0.5 * cell, y + 0.5 * cell],
                        radius: 0.5 * cell + 2.5,
                        fill: None,
                        stroke: Some(Stroke::solid(OPTIMUM, 2.5)),
                    });
                }
            }
        }
        c.rect(
            x0,
            y0,
            cell * n1 as f64,
            panel_h,
            None,
            Some(Stroke::solid(Rgb(120, 120, 120), 0.8)),
        );
        // Ticks: first, middle and last values.
        let mut t1 = vec![0, n1 / 2, n1 - 1];
        t1.dedup();
        for i1 in t1 {
            c.text(
                [x0 + (i1 as f64 + 0.5) * cell, y0 + panel_h + 14.0],
                short_label(data, set, 1, values[1][i1]),
                10.0,
                TEXT,
                Anchor::Middle,
            );
        }
        c.text(
            [x0 + 0.5 * cell * n1 as f64, y0 + panel_h + 30.0],
            format!("{} →", names[1]),
            12.0,
            TEXT,
            Anchor::Middle,
        );
        if col == 0 {
            let mut t2 = vec![0, n2 / 2, n2 - 1];
            t2.dedup();
            for i2 in t2 {
                c.text(
                    [x0 - 5.0, y0 + (i2 as f64 + 0.5) * cell + 4.0],
                    short_label(data, set, 2, values[2][i2]),
                    10.0,
                    TEXT,
                    Anchor::End,
                );
            }
            c.push(Shape::Text {
                at: [x0 - 40.0, y0 + 0.5 * panel_h],
                text: format!("{} ↓", names[2]),
                size: 12.0,
                color: TEXT,
                anchor: Anchor::Middle,
                vertical: true,
            });
        }
    }
}

fn short_label(data: &PlanData, set: usize, k: usize, v: f64) -> String {
    param_text(data.problem, set, k, v)
}

#[allow(clippy::too_many_arguments)] // one block of the figure: its data, place and colour range
fn draw_scatter(
    c: &mut Canvas,
    data: &PlanData,
    map: &QMap,
    set: usize,
    idx: &[usize],
    top: f64,
    lo: f64,
    hi: f64,
) {
    // One marker per value pair of the first two parameters (for approach placements: one
    // direction, elevation up and azimuth across), showing its best cell over the last one
    // (the roll θ): a grasp that holds (its least Q) before one that cannot, before none.
    let axes = crate::plot::Axes {
        x0: LEFT,
        y0: top + 10.0,
        w: 2.0 * PANEL_W + PANEL_GAP,
        h: SCATTER_H - 20.0,
        x_range: range(data, idx, 1),
        y_range: range(data, idx, 0),
    };
    let Some(&first) = idx.first() else {
        c.text(
            [LEFT, top + 30.0],
            "no placements",
            12.0,
            TEXT,
            Anchor::Start,
        );
        return;
    };
    let names = data.placements[first].params.map(|(n, _)| n);
    let label = |k: usize| crate::model::param_axis_label(data.problem, set, k, names[k]);
    let xt = ticks(axes.x_range.0, axes.x_range.1, 6);
    axes.draw(c, &label(1), &label(0), &xt);
    c.text(
        [axes.x0 + axes.w + 16.0, axes.y0 + 12.0],
        format!(
            "one marker per ({}, {}): its best Q over {}",
            param_symbol(names[0]),
            param_symbol(names[1]),
            param_symbol(names[2])
        ),
        12.0,
        TEXT,
        Anchor::Start,
    );
    let rank = |cell: &Cell| match *cell {
        Cell::Holds { q, .. } => (0, q),
        Cell::CannotHold => (1, 0.0),
        Cell::Infeasible => (2, 0.0),
    };
    // Best placement per pair, in the order the pairs first appear (deterministic).
    let mut best: Vec<((u64, u64), usize)> = Vec::new();
    for &p in idx {
        let par = &data.placements[p].params;
        let key = (par[0].1.to_bits(), par[1].1.to_bits());
        match best.iter_mut().find(|(k, _)| *k == key) {
            Some((_, b)) => {
                let (rn, qn) = rank(&map.cells[p]);
                let (rb, qb) = rank(&map.cells[*b]);
                if rn < rb || (rn == rb && qn < qb) {
                    *b = p;
                }
            }
            None => best.push((key, p)),
        }
    }
    let optimum_pair = map.optimum.map(|o| {
        let par = &data.placements[o].params;
        (par[0].1.to_bits(), par[1].1.to_bits())
    });
    for &(key, p) in &best {
        let par = &data.placements[p].params;
        let at = [axes.px(par[1].1), axes.py(par[0].1)];
        let (fill, r) = match map.cells[p] {
            Cell::Infeasible => (INFEASIBLE, 3.0),
            Cell::CannotHold => (CANNOT_HOLD, 4.0),
            Cell::Holds { q, .. } => (q_color(q, lo, hi), 5.0),
        };
        c.push(Shape::Circle {
            center: at,
            radius: r,
            fill: Some(Fill::solid(fill)),
            stroke: Some(Stroke::solid(Rgb(120, 120, 120), 0.5)),
        });
        if optimum_pair == Some(key) {
            c.push(Shape::Circle {
                center: at,
                radius: 8.0,
                fill: None,
                stroke: Some(Stroke::solid(OPTIMUM, 2.5)),
            });
        }
    }
}

fn range(data: &PlanData, idx: &[usize], k: usize) -> (f64, f64) {
    let v = distinct(data, idx, k);
    match (v.first(), v.last()) {
        (Some(&a), Some(&b)) if b > a => {
            let pad = 0.05 * (b - a);
            (a - pad, b + pad)
        }
        (Some(&a), _) => (a - 1.0, a + 1.0),
        _ => (0.0, 1.0),
    }
}

/// The colour bar and the key of the special cells.
fn draw_key(c: &mut Canvas, x: f64, y: f64, lo: f64, hi: f64, clipped: bool, any: bool) {
    let h = KEY_BAR;
    if any {
        c.text([x, y - 8.0], "Q", 13.0, TEXT, Anchor::Start);
        const STEPS: usize = 50;
        for k in 0..STEPS {
            let t = k as f64 / STEPS as f64;
            let q = lo + (hi - lo) * t;
            c.facet_rect(
                x,
                y + t * h,
                18.0,
                h / STEPS as f64 + 0.5,
                q_color(q, lo, hi),
            );
        }
        c.rect(
            x,
            y,
            18.0,
            h,
            None,
            Some(Stroke::solid(Rgb(90, 90, 90), 0.8)),
        );
        let tick_values = if hi > lo { ticks(lo, hi, 5) } else { vec![lo] };
        for t in tick_values {
            let py = if hi > lo {
                y + (t - lo) / (hi - lo) * h
            } else {
                y
            };
            c.line(
                [x + 18.0, py],
                [x + 22.0, py],
                Stroke::solid(Rgb(90, 90, 90), 1.0),
            );
            c.text(
                [x + 25.0, py + 4.0],
                short_number(t, 3),
                11.0,
                TEXT,
                Anchor::Start,
            );
        }
        if clipped {
            c.text(
                [x, y + h + 14.0],
                format!("≥ {}: end colour", short_number(hi, 3)),
                11.0,
                TEXT,
                Anchor::Start,
            );
        }
    }
    let mut ky = y + h + 40.0;
    for (fill, label) in [
        (INFEASIBLE, "no feasible grasp"),
        (CANNOT_HOLD, "cannot hold"),
    ] {
        c.rect(
            x,
            ky - 11.0,
            14.0,
            14.0,
            Some(Fill::solid(fill)),
            Some(Stroke::solid(Rgb(150, 150, 150), 0.6)),
        );
        c.text([x + 19.0, ky], label, 11.0, TEXT, Anchor::Start);
        ky += 22.0;
    }
    c.push(Shape::Circle {
        center: [x + 7.0, ky - 4.0],
        radius: 7.0,
        fill: None,
        stroke: Some(Stroke::solid(OPTIMUM, 2.5)),
    });
    c.text([x + 19.0, ky], "optimum", 11.0, TEXT, Anchor::Start);
}

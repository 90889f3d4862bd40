//! The volume error of a decomposition: how far the union of the parts is from the mesh.

use super::TriMesh;
use crate::geometry::shapes::ConvexPolytope;
use crate::geometry::Point3;

/// The shift of the column grid, as a fraction of a cell: an irrational offset from the cell
/// centres so that no column runs exactly through a mesh edge or vertex placed on round
/// coordinates (a column through an edge would count its crossing twice or not at all).
const COLUMN_JITTER: [f64; 2] = [1.414_213_562e-3, 1.732_050_808e-3];

/// How well the union U of a decomposition's parts matches the solid M bounded by the mesh.
///
/// **Estimator.** Volumes are integrated over a regular grid of `grid × grid` vertical
/// columns (lines parallel to z) covering the bounding box of M and U in x and y (one column
/// per cell, at the cell centre shifted by a fixed irrational ~0.2 % of a cell). Along each
/// column the intervals inside M are found exactly from the mesh's triangle crossings
/// (signed by the triangle's facing, so the winding number decides inside, which stays right
/// for nested shells), and the intervals inside U exactly by clipping the line against every
/// part's face planes. Lengths of M ∖ U, U ∖ M and M ∩ U are then exact per column and summed
/// times the cell area (the midpoint rule in x and y). The only approximation is this 2-D
/// quadrature; its accuracy is measured, not assumed: `grid_volume_check` is the relative
/// difference between the grid's volume of M and the exact divergence-theorem volume.
///
/// All fractions are relative to the grid's volume of M.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VolumeError {
    /// The mesh's exact volume (divergence theorem; caller's length unit cubed).
    pub mesh_volume: f64,
    /// The union's volume on the grid.
    pub union_volume: f64,
    /// |M ∩ U| / |M|: the share of the mesh the parts cover (1 is full coverage).
    pub covered_fraction: f64,
    /// |U ∖ M| / |M|: the volume the parts add outside the mesh.
    pub excess_fraction: f64,
    /// The symmetric difference |M △ U| / |M| = (1 − covered) + excess: the volume error.
    pub error: f64,
    /// Columns per side of the grid.
    pub grid: u32,
    /// |grid volume of M − exact volume| / exact volume: the quadrature's own error, a
    /// measure of how far the fractions above can be trusted.
    pub grid_volume_check: f64,
}

/// Closed intervals [a, b] along a column, sorted and disjoint.
type Intervals = Vec<(f64, f64)>;

fn length(iv: &Intervals) -> f64 {
    iv.iter().map(|(a, b)| b - a).sum()
}

fn intersection_length(a: &Intervals, b: &Intervals) -> f64 {
    let (mut i, mut j, mut total) = (0, 0, 0.0);
    while i < a.len() && j < b.len() {
        let lo = a[i].0.max(b[j].0);
        let hi = a[i].1.min(b[j].1);
        if hi > lo {
            total += hi - lo;
        }
        if a[i].1 < b[j].1 {
            i += 1;
        } else {
            j += 1;
        }
    }
    total
}

fn merge(mut iv: Intervals) -> Intervals {
    iv.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Intervals = Vec::with_capacity(iv.len());
    for (a, b) in iv {
        match out.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => out.push((a, b)),
        }
    }
    out
}

/// The interval of the line {(x, y, z)} inside a convex polytope.
fn clip_column(part: &ConvexPolytope, x: f64, y: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for f in part.faces() {
        let n = f.normal.into_inner();
        let rhs = f.offset - n.x * x - n.y * y;
        if n.z > 0.0 {
            hi = hi.min(rhs / n.z);
        } else if n.z < 0.0 {
            lo = lo.max(rhs / n.z);
        } else if rhs < 0.0 {
            return None;
        }
    }
    (hi > lo).then_some((lo, hi))
}

/// Estimates the volume error of `parts` against `mesh` on a `grid × grid` column grid (see
/// [`VolumeError`]).
pub fn volume_error(mesh: &TriMesh, parts: &[ConvexPolytope], grid: u32) -> VolumeError {
    let n = grid.max(1) as usize;
    let (mut lo, mut hi) = mesh.bounds();
    for p in parts {
        for v in p.vertices() {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
    }
    let hx = (hi.x - lo.x) / n as f64;
    let hy = (hi.y - lo.y) / n as f64;
    let col_x = |i: usize| lo.x + (i as f64 + 0.5 + COLUMN_JITTER[0]) * hx;
    let col_y = |j: usize| lo.y + (j as f64 + 0.5 + COLUMN_JITTER[1]) * hy;
    // Column index range covering [a, b] in one axis.
    let range = |a: f64, b: f64, origin: f64, h: f64, shift: f64| {
        let first = ((a - origin) / h - 0.5 - shift).ceil().max(0.0) as usize;
        let last = ((b - origin) / h - 0.5 - shift).floor();
        (
            first,
            if last < 0.0 {
                None
            } else {
                Some((last as usize).min(n - 1))
            },
        )
    };

    // Mesh crossings per column: (z, +1 entering going up / −1 leaving).
    let mut crossings: Vec<Vec<(f64, i32)>> = vec![Vec::new(); n * n];
    for t in &mesh.triangles {
        let [a, b, c] = mesh.corners(t);
        let nz = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if nz == 0.0 {
            continue; // vertical triangle: no column crosses its interior
        }
        let (xi0, xi1) = range(
            a.x.min(b.x).min(c.x),
            a.x.max(b.x).max(c.x),
            lo.x,
            hx,
            COLUMN_JITTER[0],
        );
        let (yj0, yj1) = range(
            a.y.min(b.y).min(c.y),
            a.y.max(b.y).max(c.y),
            lo.y,
            hy,
            COLUMN_JITTER[1],
        );
        let (Some(xi1), Some(yj1)) = (xi1, yj1) else {
            continue;
        };
        let edge = |p: &Point3, q: &Point3, x: f64, y: f64| {
            (q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x)
        };
        for i in xi0..=xi1 {
            let x = col_x(i);
            for j in yj0..=yj1 {
                let y = col_y(j);
                let (w0, w1, w2) = (edge(&b, &c, x, y), edge(&c, &a, x, y), edge(&a, &b, x, y));
                let inside = if nz > 0.0 {
                    w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0
                } else {
                    w0 <= 0.0 && w1 <= 0.0 && w2 <= 0.0
                };
                if inside {
                    let z = (w0 * a.z + w1 * b.z + w2 * c.z) / nz;
                    // Outward normal with nz < 0 faces down: going up, the column enters.
                    crossings[i * n + j].push((z, if nz < 0.0 { 1 } else { -1 }));
                }
            }
        }
    }

    // Part x–y bounding boxes, for a quick reject.
    let part_boxes: Vec<[f64; 4]> = parts
        .iter()
        .map(|p| {
            p.vertices().iter().fold(
                [
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ],
                |b, v| [b[0].min(v.x), b[1].max(v.x), b[2].min(v.y), b[3].max(v.y)],
            )
        })
        .collect();

    let (mut m_len, mut u_len, mut mu_len) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let x = col_x(i);
        for j in 0..n {
            let y = col_y(j);
            let col = &mut crossings[i * n + j];
            col.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut inside_m: Intervals = Vec::new();
            let mut winding = 0;
            let mut start = 0.0;
            for &(z, d) in col.iter() {
                let before = winding;
                winding += d;
                if before <= 0 && winding > 0 {
                    start = z;
                } else if before > 0 && winding <= 0 {
                    inside_m.push((start, z));
                }
            }
            let inside_m = merge(inside_m);
            let inside_u = merge(
                parts
                    .iter()
                    .zip(&part_boxes)
                    .filter(|(_, b)| x >= b[0] && x <= b[1] && y >= b[2] && y <= b[3])
                    .filter_map(|(p, _)| clip_column(p, x, y))
                    .collect(),
            );
            m_len += length(&inside_m);
            u_len += length(&inside_u);
            mu_len += intersection_length(&inside_m, &inside_u);
        }
    }
    let cell = hx * hy;
    let (m, u, mu) = (m_len * cell, u_len * cell, mu_len * cell);
    let exact = mesh.volume();
    let covered = mu / m;
    let excess = (u - mu) / m;
    VolumeError {
        mesh_volume: exact,
        union_volume: u,
        covered_fraction: covered,
        excess_fraction: excess,
        error: (1.0 - covered) + excess,
        grid,
        grid_volume_check: (m - exact).abs() / exact,
    }
}

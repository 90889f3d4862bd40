//! The paper's own formula for ρ, as an independent and slow cross-check of the fast paths.
//!
//! # Formula
//!
//! ρ(S1, S2) = −min_{|z|=1} f(z), f(z) = p_{S2}(z) + p_{S1}(−z) (Theorem 3 with Theorem 4(1),
//! eq. 13 and 16). The minimiser ẑ is the normal of Theorem 5 and the witnesses are the support
//! points s_{S1}(−ẑ), s_{S2}(ẑ). Only the two support maps are used: no simplex, no polytope.
//!
//! # Method
//!
//! f is minimised over the unit sphere in two stages:
//!
//! 1. a dense global sampling on a Fibonacci lattice of `samples` points (near-uniform, spacing
//!    about √(4π / samples) rad), which finds the basin of the global minimum even when f has
//!    several local minima on the sphere (penetrating polytopes: one per face of S2 − S1);
//! 2. Nelder–Mead from the best `starts` well-separated samples, in the gnomonic tangent chart
//!    z(a, b) = normalise(z0 + a·u + b·v) around each start (instead of the (α1, α2) angles of
//!    eq. 16, whose poles are singular), then restarts around the best point in a freshly
//!    centred chart until the value stops improving. The restarts are what get Nelder–Mead
//!    past the kinks of f for polyhedral pairs.
//!
//! With the default settings the value is accurate to about 1e-10 of the pair's scale for
//! smooth and polyhedral pairs. Cost: a few thousand support-function evaluations per query.

use crate::geometry::{Contact, ConvexShape, Isometry3, UnitVector3, Vector3};

/// Starts added to the local minima of the lattice: the best remaining, mutually distant samples.
const EXTRA_STARTS: usize = 24;
/// Chart tolerance (rad) of the runs from every start, before the best is refined.
const COARSE_CHART_TOLERANCE: f64 = 1e-6;

/// Sampling and refinement parameters of [`support_formula_distance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportFormulaSettings {
    /// Number of Fibonacci-lattice directions of the global stage (≥ 12).
    pub samples: usize,
    /// Number of local refinements started from the best, mutually distant samples (≥ 1).
    pub starts: usize,
    /// Nelder–Mead stops when the simplex is smaller than this in the tangent chart (radians).
    pub chart_tolerance: f64,
    /// Cap on function evaluations per Nelder–Mead run.
    pub max_evaluations: usize,
    /// Cap on the restarts around the best point.
    pub max_restarts: usize,
}

impl Default for SupportFormulaSettings {
    fn default() -> Self {
        Self {
            samples: 2000,
            starts: 16,
            chart_tolerance: 1e-12,
            max_evaluations: 1500,
            max_restarts: 24,
        }
    }
}

/// ρ(S1, S2) by the support-function formula (eq. 13 / 16), with ẑ and the witnesses.
///
/// Same conventions as the other paths (see [`Contact`]); the length unit is the caller's.
pub fn support_formula_distance(
    s1: &dyn ConvexShape,
    pose1: &Isometry3,
    s2: &dyn ConvexShape,
    pose2: &Isometry3,
    settings: &SupportFormulaSettings,
) -> Contact {
    // f(z) = zᵀ(s2(z) − s1(−z)); the difference is taken first to avoid cancellation.
    let f = |z: &Vector3| -> f64 {
        let a = s1.support_point(pose1, &(-z));
        let b = s2.support_point(pose2, z);
        z.dot(&(b - a))
    };

    // Stage 1: Fibonacci lattice.
    let n = settings.samples.max(12);
    // The lattice with its pole on the y axis (the shared lattice's axes permuted).
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let samples: Vec<(f64, Vector3)> = (0..n)
        .map(|i| {
            let u = crate::geometry::fibonacci_direction(i, n);
            let z = Vector3::new(u.x, u.z, u.y);
            (f(&z), z)
        })
        .collect();
    // Starts: the samples that are local minima among their lattice neighbours (on a
    // Fibonacci lattice the nearest neighbours of point i are at i ± F_k, F_k the Fibonacci
    // numbers), best first. Every basin that holds a sample gets its own start, which
    // matters for deep penetration, where p_S has one local minimum per facet or ridge.
    let spacing = (4.0 * std::f64::consts::PI / n as f64).sqrt();
    let near = (2.5 * spacing).cos();
    let mut offsets = vec![1usize, 2];
    while let [.., a, b] = offsets[..] {
        if a + b >= n {
            break;
        }
        offsets.push(a + b);
    }
    let mut minima: Vec<(f64, Vector3)> = (0..n)
        .filter(|&i| {
            let (fi, zi) = samples[i];
            offsets.iter().all(|&o| {
                [i.checked_sub(o), Some(i + o).filter(|&j| j < n)]
                    .into_iter()
                    .flatten()
                    .all(|j| samples[j].1.dot(&zi) < near || samples[j].0 >= fi)
            })
        })
        .map(|i| samples[i])
        .collect();
    minima.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut starts: Vec<Vector3> = minima
        .iter()
        .take(settings.starts.max(1))
        .map(|(_, z)| *z)
        .collect();
    // Plus the best samples that are not near a start already: several tries in the best
    // basins, since Nelder–Mead can stall on a ridge of kinks (polyhedral pairs).
    let mut sorted = samples.clone();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let separation = (2.0 * spacing).cos();
    let target = starts.len() + EXTRA_STARTS;
    for (_, z) in &sorted {
        if starts.len() >= target {
            break;
        }
        if starts.iter().all(|s| s.dot(z) < separation) {
            starts.push(*z);
        }
    }

    // Stage 2: Nelder–Mead from each start, then restarts around the best.
    let mut best_z = starts[0];
    let mut best_f = f(&best_z);
    for z0 in &starts {
        // Coarse: enough to rank the basins; the best is refined below.
        let coarse = SupportFormulaSettings {
            chart_tolerance: settings.chart_tolerance.max(COARSE_CHART_TOLERANCE),
            ..*settings
        };
        let (z, v) = nelder_mead_chart(&f, z0, spacing, 0.0, &coarse);
        if v < best_f {
            best_f = v;
            best_z = z;
        }
    }
    // Restarts: a fresh simplex of the sample spacing around the best point for as long as
    // that improves the value (this is what carries Nelder–Mead along the kinked valleys of
    // polyhedral pairs), then ever smaller ones.
    let mut step = spacing;
    for restart in 0..settings.max_restarts {
        // Each restart turns its initial simplex by the golden angle, so that a stall on a
        // ridge is approached from new directions.
        let turn = restart as f64 * golden;
        let (z, v) = nelder_mead_chart(&f, &best_z, step, turn, settings);
        if v < best_f {
            best_f = v;
            best_z = z;
        } else {
            step *= 1e-2;
            if step < 1e-10 {
                break;
            }
        }
    }

    let a = s1.support_point(pose1, &(-best_z));
    let b = s2.support_point(pose2, &best_z);
    Contact {
        dist: best_z.dot(&(a - b)),
        point1: a,
        point2: b,
        normal: UnitVector3::new_normalize(best_z),
    }
}

/// An orthonormal pair (u, v) completing the unit vector `z`.
fn tangent_basis(z: &Vector3) -> (Vector3, Vector3) {
    let helper = if z.x.abs() < 0.6 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = z.cross(&helper).normalize();
    let v = z.cross(&u);
    (u, v)
}

/// Nelder–Mead on the gnomonic chart around `z0` with initial simplex size `step`, its axes
/// turned by `turn` (rad); returns the best unit direction and its value.
fn nelder_mead_chart(
    f: &dyn Fn(&Vector3) -> f64,
    z0: &Vector3,
    step: f64,
    turn: f64,
    settings: &SupportFormulaSettings,
) -> (Vector3, f64) {
    let (u0, v0) = tangent_basis(z0);
    let (u, v) = (
        u0 * turn.cos() + v0 * turn.sin(),
        v0 * turn.cos() - u0 * turn.sin(),
    );
    let to_z = |p: [f64; 2]| (z0 + u * p[0] + v * p[1]).normalize();
    let eval = |p: [f64; 2]| f(&to_z(p));
    let mut simplex = [[0.0, 0.0], [step, 0.0], [0.0, step]];
    let mut values = simplex.map(eval);
    let mut evaluations = 3;
    while evaluations < settings.max_evaluations {
        // Order: best first.
        let mut order = [0usize, 1, 2];
        order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
        simplex = order.map(|i| simplex[i]);
        values = order.map(|i| values[i]);
        let size = (0..2)
            .map(|k| {
                (simplex[1][k] - simplex[0][k])
                    .abs()
                    .max((simplex[2][k] - simplex[0][k]).abs())
            })
            .fold(0.0, f64::max);
        if size < settings.chart_tolerance {
            break;
        }
        let centroid = [
            0.5 * (simplex[0][0] + simplex[1][0]),
            0.5 * (simplex[0][1] + simplex[1][1]),
        ];
        let along = |t: f64| {
            [
                centroid[0] + t * (simplex[2][0] - centroid[0]),
                centroid[1] + t * (simplex[2][1] - centroid[1]),
            ]
        };
        let reflected = along(-1.0);
        let fr = eval(reflected);
        evaluations += 1;
        if fr < values[0] {
            let expanded = along(-2.0);
            let fe = eval(expanded);
            evaluations += 1;
            if fe < fr {
                simplex[2] = expanded;
                values[2] = fe;
            } else {
                simplex[2] = reflected;
                values[2] = fr;
            }
        } else if fr < values[1] {
            simplex[2] = reflected;
            values[2] = fr;
        } else {
            let (contracted, fc) = if fr < values[2] {
                let c = along(-0.5);
                (c, eval(c))
            } else {
                let c = along(0.5);
                (c, eval(c))
            };
            evaluations += 1;
            if fc < values[2].min(fr) {
                simplex[2] = contracted;
                values[2] = fc;
            } else {
                for k in 1..3 {
                    simplex[k] = [
                        0.5 * (simplex[0][0] + simplex[k][0]),
                        0.5 * (simplex[0][1] + simplex[k][1]),
                    ];
                    values[k] = eval(simplex[k]);
                }
                evaluations += 2;
            }
        }
    }
    let best = (0..3)
        .min_by(|&i, &j| values[i].total_cmp(&values[j]))
        .unwrap_or(0);
    (to_z(simplex[best]), values[best])
}

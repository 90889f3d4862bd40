//! The axis-aligned ellipsoid Σ (xᵢ/aᵢ)² ≤ 1, with the exact point distance of Eberly
//! ("Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid", 2013).
//!
//! # The closest point
//!
//! Reflect the query point y into the first octant. For semi-axes eᵢ the closest boundary
//! point is xᵢ = eᵢ² yᵢ / (t + eᵢ²), where t is the unique root on t > −e_min² of
//! F(t) = Σ (eᵢ yᵢ / (t + eᵢ²))² − 1 (t > 0 outside, t < 0 inside); this holds for interior
//! points too. The root is solved in the shifted variable u = t + e_min² > 0 (no cancellation
//! next to the pole), bracketed by u₀ = maxᵢ (eᵢ yᵢ − (eᵢ² − e_min²)) (where F ≥ 0) and
//! ‖e∘y‖, by a monotone Newton iteration from u₀ (see `closest_by_root`) to machine
//! precision, with a bisection on the bracket as a safeguard if Newton ever runs out of
//! iterations. When the query has a zero coordinate along the smallest axis
//! the root may sit at the pole, and Eberly's closed forms for that case are used.

use super::{check_positive, unit_or};
use crate::geometry::{ConvexShape, GeometryError, Point3, PointProjection, SupportMap, Vector3};
use crate::mass::VolumeMoments;

/// Newton iterations before the root finder falls back to bisection (never reached in
/// practice: Newton converges in under 10 steps from the bound it starts at).
const MAX_NEWTON_ITERATIONS: usize = 64;
/// A Newton step this small relative to u ends the iteration (the next error is ~ its square).
const ROOT_RELATIVE_STEP: f64 = 1e-9;
/// Bisection steps of the fallback: enough to exhaust the bracket's bits.
const MAX_BISECTION_ITERATIONS: usize = 200;

/// An ellipsoid centred at the local origin with semi-axes `semi_axes` along local x, y, z
/// (caller's length unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid {
    semi_axes: Vector3,
}

impl Ellipsoid {
    /// An ellipsoid with the given semi-axes; errors if any is not finite and positive.
    pub fn new(semi_axes: Vector3) -> Result<Self, GeometryError> {
        check_positive("ellipsoid", "semi_axes.x", semi_axes.x)?;
        check_positive("ellipsoid", "semi_axes.y", semi_axes.y)?;
        check_positive("ellipsoid", "semi_axes.z", semi_axes.z)?;
        Ok(Self { semi_axes })
    }

    /// The semi-axes.
    pub fn semi_axes(&self) -> Vector3 {
        self.semi_axes
    }
}

/// Solves F(u) = Σ (eyᵢ / (u + dᵢ))² − 1 = 0 on u > 0 and returns the closest point
/// xᵢ = eᵢ² yᵢ / (u + dᵢ). Requires yᵢ ≥ 0 and y > 0 on an axis with dᵢ = 0.
///
/// Newton's method runs on K(u) = (F(u) + 1)^(−1/2) − 1 rather than on F: K has the same root,
/// is concave and increasing (a power mean of the linear functions (u + dᵢ)/eyᵢ), so Newton
/// from the lower bound increases monotonically to the root, and K is exactly linear for a
/// sphere and nearly so otherwise (about 4 evaluations on the paper's ellipses, against 5–6
/// on F). The iteration stops once a step is below [`ROOT_RELATIVE_STEP`] of u: with
/// quadratic convergence the remaining error is then far below one ulp.
#[inline]
fn closest_by_root<const N: usize>(e: &[f64; N], y: &[f64; N]) -> [f64; N] {
    let emin2 = e.iter().fold(f64::INFINITY, |m, &v| m.min(v * v));
    let mut d = [0.0; N];
    let mut ey = [0.0; N];
    let mut lo = 0.0_f64;
    let mut hi2 = 0.0;
    for i in 0..N {
        d[i] = (e[i] * e[i] - emin2).max(0.0);
        ey[i] = e[i] * y[i];
        lo = lo.max(ey[i] - d[i]);
        hi2 += ey[i] * ey[i];
    }
    let hi = hi2.sqrt().max(lo);
    // S(u) = F(u) + 1 and its derivative.
    let eval = |u: f64| {
        let (mut s, mut sp) = (0.0, 0.0);
        for i in 0..N {
            let inv = 1.0 / (u + d[i]);
            let r = ey[i] * inv;
            s += r * r;
            sp -= 2.0 * r * r * inv;
        }
        (s, sp)
    };
    let mut u = lo;
    let mut converged = false;
    for _ in 0..MAX_NEWTON_ITERATIONS {
        let (s, sp) = eval(u);
        if s <= 1.0 || sp >= 0.0 {
            converged = true;
            break;
        }
        let step = 2.0 * s * (1.0 - s.sqrt()) / sp;
        let next = (u + step).min(hi);
        if next <= u {
            converged = true;
            break;
        }
        u = next;
        if step <= ROOT_RELATIVE_STEP * u {
            converged = true;
            break;
        }
    }
    if !converged {
        let (mut a, mut b) = (u, hi);
        for _ in 0..MAX_BISECTION_ITERATIONS {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            if eval(m).0 > 1.0 {
                a = m;
            } else {
                b = m;
            }
        }
        u = 0.5 * (a + b);
    }
    let mut x = [0.0; N];
    for i in 0..N {
        x[i] = e[i] * ey[i] / (u + d[i]);
    }
    x
}

/// The closest point of the boundary of the ellipse (x/e0)² + (y/e1)² = 1 to `p`, for `p`
/// inside or outside (any signs, any axis order).
pub(crate) fn closest_point_on_ellipse(e0: f64, e1: f64, p: (f64, f64)) -> (f64, f64) {
    let e = [e0, e1];
    let y = [p.0.abs(), p.1.abs()];
    let m = if e0 < e1 { 0 } else { 1 };
    let o = 1 - m;
    let mut x = [0.0; 2];
    if y[m] > 0.0 {
        x = closest_by_root(&e, &y);
    } else {
        // On the minor axis line: the root may sit at the pole t = −e_m².
        let numer = e[o] * y[o];
        let denom = e[o] * e[o] - e[m] * e[m];
        if numer < denom {
            let xde = numer / denom;
            x[o] = e[o] * xde;
            x[m] = e[m] * (1.0 - xde * xde).max(0.0).sqrt();
        } else {
            x[o] = e[o];
            x[m] = 0.0;
        }
    }
    (x[0].copysign(p.0), x[1].copysign(p.1))
}

/// The closest point of the ellipsoid's boundary to `p` (any signs, any axis order).
fn closest_point_on_ellipsoid(e: &[f64; 3], p: &[f64; 3]) -> [f64; 3] {
    let y = [p[0].abs(), p[1].abs(), p[2].abs()];
    let mut m = 0;
    for i in 1..3 {
        if e[i] < e[m] {
            m = i;
        }
    }
    let (i, j) = ((m + 1) % 3, (m + 2) % 3);
    let mut x = [0.0; 3];
    if y[m] > 0.0 {
        x = closest_by_root(e, &y);
    } else {
        // In the plane of the two larger axes: either the root is at the pole t = −e_m²
        // (closest point off the plane, for interior points) or the answer is the plane ellipse.
        let (ni, di) = (e[i] * y[i], e[i] * e[i] - e[m] * e[m]);
        let (nj, dj) = (e[j] * y[j], e[j] * e[j] - e[m] * e[m]);
        let mut done = false;
        if ni < di && nj < dj {
            let (xi, xj) = (ni / di, nj / dj);
            let discr = 1.0 - xi * xi - xj * xj;
            if discr > 0.0 {
                x[i] = e[i] * xi;
                x[j] = e[j] * xj;
                x[m] = e[m] * discr.sqrt();
                done = true;
            }
        }
        if !done {
            let (a, b) = closest_point_on_ellipse(e[i], e[j], (y[i], y[j]));
            x[i] = a;
            x[j] = b;
            x[m] = 0.0;
        }
    }
    [
        x[0].copysign(p[0]),
        x[1].copysign(p[1]),
        x[2].copysign(p[2]),
    ]
}

impl SupportMap for Ellipsoid {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        // x = E²d / |Ed| with E = diag(semi-axes): Ed once, one division.
        let ed = self.semi_axes.component_mul(dir);
        let norm = ed.norm();
        if norm > f64::MIN_POSITIVE && norm.is_finite() {
            Point3::from(self.semi_axes.component_mul(&ed) * (1.0 / norm))
        } else {
            Point3::new(self.semi_axes.x, 0.0, 0.0)
        }
    }
}

impl ConvexShape for Ellipsoid {
    /// V = 4πa₁a₂a₃/3, S = V diag(aᵢ²)/5.
    fn volume_moments(&self) -> Option<VolumeMoments> {
        Some(VolumeMoments::ellipsoid(&self.semi_axes))
    }

    /// Exact (Eberly's root, to machine precision), inside and outside.
    fn local_point_signed_distance(&self, p: &Point3) -> Option<PointProjection> {
        let e = [self.semi_axes.x, self.semi_axes.y, self.semi_axes.z];
        let x = closest_point_on_ellipsoid(&e, &[p.x, p.y, p.z]);
        let point = Point3::new(x[0], x[1], x[2]);
        let level: f64 = (0..3).map(|i| (p[i] / e[i]).powi(2)).sum();
        let grad = Vector3::new(
            x[0] / (e[0] * e[0]),
            x[1] / (e[1] * e[1]),
            x[2] / (e[2] * e[2]),
        );
        let normal = unit_or(&grad, Vector3::x());
        let gap = (p - point).norm();
        Some(PointProjection {
            dist: if level > 1.0 { gap } else { -gap },
            point,
            normal,
        })
    }

    fn kind(&self) -> &'static str {
        "ellipsoid"
    }

    fn bounding_radius(&self) -> f64 {
        self.semi_axes.max()
    }
}

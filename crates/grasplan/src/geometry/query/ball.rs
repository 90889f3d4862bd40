//! The signed distance ρ(ball, S) of a ball against a convex shape.
//!
//! For a ball B(c, r) as S1 and a convex S2, eq. (10) with S1 = {c} rounded by r gives
//! ρ(B, S2) = d(c, S2) − r, where d is the exact signed distance of the centre to S2 (positive
//! outside, minus the depth inside). The witnesses are the closest boundary point of S2
//! (`point2`) and c − r·n̂ on the ball (`point1`), n̂ the outward normal of S2 at `point2`.

use crate::geometry::shapes::unit_or;
use crate::geometry::{
    Contact, ConvexShape, Isometry3, Point3, PointProjection, UnitVector3, Vector3,
};

/// Golden-spiral directions sampled by the fallback before its local refinement.
pub const FALLBACK_SAMPLES: usize = 128;
/// Sampled directions from which independent local searches start.
pub const FALLBACK_STARTS: usize = 4;
/// Directions tried around the current one in each round of the pattern search.
pub const FALLBACK_PATTERN: usize = 12;
/// Rounds at one step size before it is halved anyway (bounds the work of a long slide).
pub const FALLBACK_MOVES_PER_STEP: usize = 16;
/// Initial angular step (radians) of the fallback's pattern search; larger than the sample
/// spacing so that the search can leave the sampled basin's cell.
pub const FALLBACK_INITIAL_STEP: f64 = 0.3;
/// Angular step (radians) at which the fallback's pattern search stops.
pub const FALLBACK_FINAL_STEP: f64 = 1e-10;

/// ρ between two balls B(c1, r1) (S1) and B(c2, r2) (S2): ‖c1 − c2‖ − r1 − r2, normal from c2
/// to c1 (+x if the centres coincide).
#[inline]
pub fn ball_ball(c1: &Point3, r1: f64, c2: &Point3, r2: f64) -> Contact {
    let d = c1 - c2;
    let n = unit_or(&d, Vector3::x());
    Contact {
        dist: d.norm() - r1 - r2,
        point1: c1 - n.into_inner() * r1,
        point2: c2 + n.into_inner() * r2,
        normal: n,
    }
}

/// Builds the ball contact from the projection of its centre on the core of S2 (world frame):
/// S2 is the core rounded by `rounding`.
#[inline]
pub(crate) fn contact_from_projection(
    proj: &PointProjection,
    center: &Point3,
    radius: f64,
    rounding: f64,
) -> Contact {
    let n = proj.normal.into_inner();
    Contact {
        dist: proj.dist - rounding - radius,
        point1: center - n * radius,
        point2: proj.point + n * rounding,
        normal: proj.normal,
    }
}

/// ρ(ball, S2) for the ball B(`center`, `radius`) (world frame) as S1 and `shape` placed at
/// `pose` (world_from_shape) as S2. Exact when the shape has an exact point signed distance;
/// otherwise [`ball_vs_support_map`] answers.
#[inline]
pub fn ball_vs_shape(
    shape: &dyn ConvexShape,
    pose: &Isometry3,
    center: &Point3,
    radius: f64,
) -> Contact {
    let local = pose.inverse_transform_point(center);
    match shape.local_point_signed_distance(&local) {
        Some(p) => {
            let world = PointProjection {
                dist: p.dist,
                point: pose * p.point,
                normal: pose.rotation * p.normal,
            };
            contact_from_projection(&world, center, radius, 0.0)
        }
        None => ball_vs_support_map(shape, pose, center, radius),
    }
}

/// ρ(ball, S2) from support points alone, for shapes without an exact point distance: the
/// general path ([`signed_distance_rounded`](super::general::signed_distance_rounded): GJK,
/// then EPA when the centre is inside) between the ball's centre, as a point rounded by
/// `radius`, and the shape at `pose` (eq. 10).
pub fn ball_vs_support_map(
    shape: &dyn ConvexShape,
    pose: &Isometry3,
    center: &Point3,
    radius: f64,
) -> Contact {
    super::general::signed_distance_rounded(
        &PointCore,
        &Isometry3::translation(center.x, center.y, center.z),
        radius,
        shape,
        pose,
        0.0,
        &super::general::DistanceSettings::default(),
    )
}

/// A single point at the local origin: the core of a ball for the general path.
#[derive(Debug, Clone, Copy)]
struct PointCore;

impl crate::geometry::SupportMap for PointCore {
    fn local_support_point(&self, _dir: &Vector3) -> Point3 {
        Point3::origin()
    }
}

impl ConvexShape for PointCore {
    fn kind(&self) -> &'static str {
        "point"
    }

    fn bounding_radius(&self) -> f64 {
        0.0
    }
}

/// An independent, slow cross-check used by the tests (not by any query): the signed
/// distance of `q` to a support-map shape by maximising g(z) = zᵀq − p_S(z) over unit z
/// (a sampled sweep, then a pattern search). It is a lower bound on the true distance,
/// accurate to ~1e-9 of the size on strictly convex shapes but only ~1e-3 where the optimum
/// lies on a flat face or an edge.
///
/// The signed distance of `q` (local frame) to a support-map shape, by maximising
/// g(z) = zᵀq − p_S(z) over unit z; see [`ball_vs_support_map`]. The boundary point reported is
/// q − g·z (the support point s_S(z) when outside).
pub fn point_signed_distance_by_support(shape: &dyn ConvexShape, q: &Point3) -> PointProjection {
    let g = |z: &Vector3| z.dot(&q.coords) - shape.local_support_function(z);
    let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
    // The best few sampled directions start independent local searches (a point inside a
    // polytope has one local maximum per nearby face).
    let mut starts = [(f64::NEG_INFINITY, Vector3::x()); FALLBACK_STARTS];
    for i in 0..FALLBACK_SAMPLES {
        let zc = 1.0 - 2.0 * (i as f64 + 0.5) / FALLBACK_SAMPLES as f64;
        let r = (1.0 - zc * zc).max(0.0).sqrt();
        let phi = golden * i as f64;
        let z = Vector3::new(r * phi.cos(), r * phi.sin(), zc);
        let v = g(&z);
        if v > starts[FALLBACK_STARTS - 1].0 {
            starts[FALLBACK_STARTS - 1] = (v, z);
            starts.sort_by(|a, b| b.0.total_cmp(&a.0));
        }
    }
    let (mut best, mut best_z) = starts[0];
    for &(v0, z0) in &starts {
        let (v, z) = pattern_search(&g, v0, z0);
        if v > best {
            best = v;
            best_z = z;
        }
    }
    // Outside, polish with the fixed point z ← (q − s(z)) / ‖q − s(z)‖.
    if best > 0.0 {
        for _ in 0..16 {
            let s = shape.local_support_point(&best_z);
            let z = q - s;
            let n = z.norm();
            if n <= 0.0 {
                break;
            }
            let z = z / n;
            let v = g(&z);
            if v > best {
                best = v;
                best_z = z;
            } else {
                break;
            }
        }
    }
    PointProjection {
        dist: best,
        point: q - best_z * best,
        normal: UnitVector3::new_unchecked(best_z),
    }
}

/// Maximises `g` on the unit sphere from `z` by a pattern search whose [`FALLBACK_PATTERN`]
/// directions rotate by the golden angle every round (so narrow ascent wedges along the
/// ridges of a non-smooth support function are still found); the step halves after a round
/// without progress.
fn pattern_search(g: &impl Fn(&Vector3) -> f64, mut best: f64, mut z: Vector3) -> (f64, Vector3) {
    let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
    let mut step = FALLBACK_INITIAL_STEP;
    let mut phase = 0.0_f64;
    let mut moves = 0;
    while step > FALLBACK_FINAL_STEP {
        let t1 = if z.x.abs() < 0.9 {
            Vector3::x().cross(&z).normalize()
        } else {
            Vector3::y().cross(&z).normalize()
        };
        let t2 = z.cross(&t1);
        let mut moved = false;
        for k in 0..FALLBACK_PATTERN {
            let a = phase + std::f64::consts::TAU * k as f64 / FALLBACK_PATTERN as f64;
            let cand = (z + (t1 * a.cos() + t2 * a.sin()) * step).normalize();
            let v = g(&cand);
            if v > best {
                best = v;
                z = cand;
                moved = true;
            }
        }
        phase += golden;
        moves += 1;
        if !moved || moves > FALLBACK_MOVES_PER_STEP {
            step *= 0.5;
            moves = 0;
        }
    }
    (best, z)
}

//! Witness points of a contact whose normal ẑ and signed distance ρ are already known.
//!
//! # Why a separate step
//!
//! EPA and the refinement on the unit sphere (see [`super::epa`]) find ẑ and ρ = −p_S(ẑ) from
//! support points alone. A support point of S2 in ẑ is only *a* point of its supporting set
//! Ŝ2(ẑ); when that set is flat (a face, the generator segment of a cone or a cylinder) it is a
//! vertex of it, not the contact. The witnesses of Theorem 5 are a *corresponding* pair: a
//! point of Ŝ1(−ẑ) and a point of Ŝ2(ẑ) with point1 − point2 = ρ·ẑ (a common point of
//! Ŝ1 ∩ Ŝ2 when touching).
//!
//! # Method
//!
//! Translating S1 along ẑ keeps its supporting sets. Moving it by (δ − ρ)·ẑ leaves the pair
//! separated by δ with the same normal, so GJK (separated regime) finds the closest pair, as
//! barycentric combinations of the S1 and S2 points of its final simplex; moving point1 back
//! gives the pair of the original contact. Both points are then put on their supporting planes
//! along ẑ, with the same tangential part, so that point1 − point2 = ρ·ẑ holds to rounding.
//!
//! GJK converges slowly on curved pairs whose separation is small against their curvature
//! radius, so δ is a sizeable fraction of the scale; what it costs is that an error of ẑ by
//! an angle θ moves the pair by about (δ − ρ)·θ, which is why ẑ is refined on the sphere first.
//! GJK's barycentric points only approach a supporting set that is a single point (a strictly
//! convex part, such as a ball), so a witness within a few times GJK's error bound of the
//! support point is snapped to it: exact there, and off by at most that bound on a flat set.

use super::gjk::{gjk, GjkOutcome, GjkTolerances, MinkowskiDifference};
use crate::geometry::{Point3, Vector3};

/// Separation δ of the translated pair, relative to the pair's scale (dimensionless): large
/// enough for GJK to converge fast and for the pair to stay clearly separated whatever the
/// error of ρ, small enough that the error of ẑ hardly moves the pair (see the module
/// documentation).
pub const WITNESS_SEPARATION: f64 = 1e-1;
/// Distance bracket of the witness GJK, relative to the pair's scale (dimensionless): near the
/// rounding of coordinates of order the scale; GJK also stops when rounding halts progress.
pub const WITNESS_REL_TOLERANCE: f64 = 1e-14;
/// A witness within this many times GJK's error bound of the support point is snapped to it
/// (dimensionless; see [`contact_witnesses`]).
pub const WITNESS_SNAP_FACTOR: f64 = 4.0;

/// The witness pair (point1 on S1, point2 on S2, S1's frame) of a contact with unit normal `n`
/// (from S2 towards S1) and signed distance `dist = nᵀ(s1 − s2)`, where s1, s2 are the support
/// points of S1 in −n and of S2 in n. `scale` is the pair's length scale; `max_iterations`
/// caps the GJK run. Falls back to the support points if the translated pair is not found
/// separated (only possible for an inaccurate `n` or `dist`).
pub fn contact_witnesses(
    diff: &MinkowskiDifference<'_>,
    n: &Vector3,
    dist: f64,
    scale: f64,
    max_iterations: u32,
) -> (Point3, Point3) {
    let s1 = diff.support1(&(-n));
    let s2 = diff.support2(n);
    let delta = WITNESS_SEPARATION * scale;
    // S1 moved by t = (δ − ρ)·ẑ, i.e. S2 moved by −t in S1's frame.
    let t = n * (delta - dist);
    let shifted = diff.with_offset(&(-t));
    let outcome = gjk(
        &shifted,
        n,
        &GjkTolerances {
            abs_tolerance: WITNESS_REL_TOLERANCE * scale,
            rel_tolerance: 0.0,
            handover: 0.25 * delta,
            max_iterations,
        },
    );
    let (p1, p2, accuracy) = match outcome {
        GjkOutcome::Separated {
            dist: v_norm,
            lower_bound,
            point1,
            point2,
        } => {
            // Tangential error bound of the closest point from GJK's bracket: |v − v*|² ≤
            // |v|² − |v*|² ≤ 2|v|·(|v| − lower bound).
            let bracket = (v_norm - lower_bound).max(0.0) + WITNESS_REL_TOLERANCE * scale;
            (point1, point2 + t, (2.0 * v_norm * bracket).sqrt())
        }
        GjkOutcome::Close => (s1, s2, f64::INFINITY),
    };
    settle(n, &s1, &s2, &p1, &p2, accuracy)
}

/// The witness pair from an approximate corresponding pair (`p1`, `p2`), accurate to about
/// `accuracy` tangentially, and the support points `s1` of S1 in −n and `s2` of S2 in n: one
/// tangential position for both, each point on its supporting plane, so that
/// point1 − point2 = nᵀ(s1 − s2)·n.
fn settle(
    n: &Vector3,
    s1: &Point3,
    s2: &Point3,
    p1: &Point3,
    p2: &Point3,
    accuracy: f64,
) -> (Point3, Point3) {
    let tangent = |x: &Vector3| x - n * n.dot(x);
    // A supporting set that is a single point (a strictly convex part) is that support point
    // exactly, while GJK's barycentric point only approaches it: take the support point when
    // GJK's point is within its error bound of it. On a flat supporting set this moves the
    // pair by at most that bound.
    let snap = WITNESS_SNAP_FACTOR * accuracy;
    let d1 = tangent(&(p1 - s1)).norm();
    let d2 = tangent(&(p2 - s2)).norm();
    let common = if d1 <= snap && d1 <= d2 {
        tangent(&s1.coords)
    } else if d2 <= snap {
        tangent(&s2.coords)
    } else {
        // Same tangential part (the mean of the two).
        tangent(&((p1.coords + p2.coords) * 0.5))
    };
    // Each on its supporting plane.
    (
        Point3::from(common + n * n.dot(&s1.coords)),
        Point3::from(common + n * n.dot(&s2.coords)),
    )
}

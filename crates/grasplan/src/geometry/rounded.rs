//! The spherical extension S^r = S + rB of a convex shape (eq. 9).

use super::shapes::{check_non_negative, unit_or};
use super::{ConvexShape, GeometryError, Point3, PointProjection, SupportMap, Vector3};

/// The spherical extension `inner + radius·B` (eq. 9): every point within `radius` (caller's
/// length unit, ≥ 0) of `inner`.
///
/// Its support function is p_S(z) + r‖z‖ and, because `inner` is convex, its signed distance
/// is exactly the inner one minus r everywhere (inside and outside, eq. 10 with a point for
/// S1), with the closest point moved out by r along the inner normal.
#[derive(Debug, Clone, PartialEq)]
pub struct Rounded<S> {
    inner: S,
    radius: f64,
}

impl<S: ConvexShape> Rounded<S> {
    /// `inner` rounded by `radius`; errors if the radius is negative or not finite.
    pub fn new(inner: S, radius: f64) -> Result<Self, GeometryError> {
        Ok(Self {
            radius: check_non_negative("rounded", "radius", radius)?,
            inner,
        })
    }

    /// The core shape.
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// The rounding radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl<S: ConvexShape> SupportMap for Rounded<S> {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        self.inner.local_support_point(dir) + unit_or(dir, Vector3::x()).into_inner() * self.radius
    }

    #[inline]
    fn local_support_function(&self, dir: &Vector3) -> f64 {
        self.inner.local_support_function(dir) + self.radius * dir.norm()
    }
}

impl<S: ConvexShape> ConvexShape for Rounded<S> {
    /// Exact where the inner shape's is: inner distance − r, closest point moved by r·normal.
    fn local_point_signed_distance(&self, point: &Point3) -> Option<PointProjection> {
        let p = self.inner.local_point_signed_distance(point)?;
        Some(PointProjection {
            dist: p.dist - self.radius,
            point: p.point + p.normal.into_inner() * self.radius,
            normal: p.normal,
        })
    }

    fn kind(&self) -> &'static str {
        "rounded"
    }

    fn bounding_radius(&self) -> f64 {
        self.inner.bounding_radius() + self.radius
    }

    fn as_ball(&self) -> Option<f64> {
        self.inner.as_ball().map(|r| r + self.radius)
    }
}

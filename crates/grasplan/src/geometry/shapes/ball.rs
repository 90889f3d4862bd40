//! The ball ‖x‖ ≤ r centred at the local origin.

use super::{check_positive, unit_or};
use crate::geometry::{
    ConvexShape, GeometryError, Point3, PointProjection, SupportMap, UnitVector3, Vector3,
};
use crate::mass::VolumeMoments;

/// A ball of radius `radius` (caller's length unit) centred at the local origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    radius: f64,
}

impl Ball {
    /// A ball of the given radius; errors if it is not finite and positive.
    pub fn new(radius: f64) -> Result<Self, GeometryError> {
        Ok(Self {
            radius: check_positive("ball", "radius", radius)?,
        })
    }

    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl SupportMap for Ball {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        Point3::from(unit_or(dir, Vector3::x()).into_inner() * self.radius)
    }

    #[inline]
    fn local_support_function(&self, dir: &Vector3) -> f64 {
        self.radius * dir.norm()
    }
}

impl ConvexShape for Ball {
    /// V = 4πr³/3, S = V r²/5 𝟙 (a sphere as a solid of revolution).
    fn volume_moments(&self) -> Option<VolumeMoments> {
        let r = self.radius;
        Some(VolumeMoments::of_revolution(&[(-r, r)], |z| r * r - z * z))
    }

    /// Exact: `‖p‖ − r`, closest point `r p/‖p‖`; at the centre the +x pole is reported.
    #[inline]
    fn local_point_signed_distance(&self, point: &Point3) -> Option<PointProjection> {
        let len = point.coords.norm();
        let n = if len > f64::MIN_POSITIVE {
            UnitVector3::new_unchecked(point.coords / len)
        } else {
            UnitVector3::new_unchecked(Vector3::x())
        };
        Some(PointProjection {
            dist: len - self.radius,
            point: Point3::from(n.into_inner() * self.radius),
            normal: n,
        })
    }

    fn kind(&self) -> &'static str {
        "ball"
    }

    fn bounding_radius(&self) -> f64 {
        self.radius
    }

    fn as_ball(&self) -> Option<f64> {
        Some(self.radius)
    }
}

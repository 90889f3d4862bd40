//! The capsule: the segment from (0, 0, −h) to (0, 0, h) rounded by a ball of radius r.

use super::{check_positive, unit_or};
use crate::geometry::{ConvexShape, GeometryError, Point3, PointProjection, SupportMap, Vector3};
use crate::mass::VolumeMoments;

/// A capsule along the local z axis: all points within `radius` of the segment
/// [(0, 0, −`half_height`), (0, 0, `half_height`)] (caller's length unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    radius: f64,
    half_height: f64,
}

impl Capsule {
    /// A capsule; errors if a size is not finite and positive.
    pub fn new(radius: f64, half_height: f64) -> Result<Self, GeometryError> {
        Ok(Self {
            radius: check_positive("capsule", "radius", radius)?,
            half_height: check_positive("capsule", "half_height", half_height)?,
        })
    }

    /// The rounding radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Half the length of the core segment.
    pub fn half_height(&self) -> f64 {
        self.half_height
    }
}

impl SupportMap for Capsule {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        let z = if dir.z < 0.0 {
            -self.half_height
        } else {
            self.half_height
        };
        Point3::new(0.0, 0.0, z) + unit_or(dir, Vector3::x()).into_inner() * self.radius
    }
}

impl ConvexShape for Capsule {
    /// The cylinder and its two hemispherical caps, as one solid of revolution.
    fn volume_moments(&self) -> Option<VolumeMoments> {
        let (r, h) = (self.radius, self.half_height);
        let rho2 = |z: f64| {
            let d = (z.abs() - h).max(0.0);
            r * r - d * d
        };
        Some(VolumeMoments::of_revolution(
            &[(-h - r, -h), (-h, h), (h, h + r)],
            rho2,
        ))
    }

    /// Exact: distance to the core segment minus the radius (on the segment itself the +x
    /// direction is reported).
    fn local_point_signed_distance(&self, p: &Point3) -> Option<PointProjection> {
        let core = Point3::new(0.0, 0.0, p.z.clamp(-self.half_height, self.half_height));
        let d = p - core;
        let n = unit_or(&d, Vector3::x());
        Some(PointProjection {
            dist: d.norm() - self.radius,
            point: core + n.into_inner() * self.radius,
            normal: n,
        })
    }

    fn kind(&self) -> &'static str {
        "capsule"
    }

    fn bounding_radius(&self) -> f64 {
        self.half_height + self.radius
    }
}

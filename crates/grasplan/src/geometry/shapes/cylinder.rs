//! The solid cylinder x² + y² ≤ r², |z| ≤ h.

use super::{check_positive, half_polygon_distance, radial_dir, revolve};
use crate::geometry::{ConvexShape, GeometryError, Point3, PointProjection, SupportMap, Vector3};
use crate::mass::VolumeMoments;

/// A solid cylinder of radius `radius` along the local z axis, from z = −`half_height` to
/// z = +`half_height` (caller's length unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    radius: f64,
    half_height: f64,
}

const NORMALS: [(f64, f64); 3] = [(0.0, -1.0), (1.0, 0.0), (0.0, 1.0)];

impl Cylinder {
    /// A cylinder; errors if a size is not finite and positive.
    pub fn new(radius: f64, half_height: f64) -> Result<Self, GeometryError> {
        Ok(Self {
            radius: check_positive("cylinder", "radius", radius)?,
            half_height: check_positive("cylinder", "half_height", half_height)?,
        })
    }

    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Half the height.
    pub fn half_height(&self) -> f64 {
        self.half_height
    }
}

impl SupportMap for Cylinder {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        let (ux, uy, _) = radial_dir(dir.x, dir.y);
        let z = if dir.z < 0.0 {
            -self.half_height
        } else {
            self.half_height
        };
        Point3::new(self.radius * ux, self.radius * uy, z)
    }
}

impl ConvexShape for Cylinder {
    /// V = 2πr²h, S = V diag(r²/4, r²/4, h²/3).
    fn volume_moments(&self) -> Option<VolumeMoments> {
        let (r, h) = (self.radius, self.half_height);
        Some(VolumeMoments::of_revolution(&[(-h, h)], |_| r * r))
    }

    /// Exact: the rectangle [0, r] × [−h, h] of the meridian plane (side, caps and rims).
    fn local_point_signed_distance(&self, p: &Point3) -> Option<PointProjection> {
        let (r, h) = (self.radius, self.half_height);
        let verts = [(0.0, -h), (r, -h), (r, h), (0.0, h)];
        Some(revolve(p, |q| {
            half_polygon_distance(q, &verts, &NORMALS, &[h, r, h])
        }))
    }

    fn kind(&self) -> &'static str {
        "cylinder"
    }

    fn bounding_radius(&self) -> f64 {
        self.radius.hypot(self.half_height)
    }
}

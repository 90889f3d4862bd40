//! The axis-aligned box |xᵢ| ≤ hᵢ.

use super::check_positive;
use crate::geometry::{
    ConvexShape, GeometryError, Point3, PointProjection, SupportMap, UnitVector3, Vector3,
};
use crate::mass::VolumeMoments;

/// A box centred at the local origin with half extents `half_extents` along local x, y, z
/// (caller's length unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid {
    half_extents: Vector3,
}

impl Cuboid {
    /// A box with the given half extents; errors if any is not finite and positive.
    pub fn new(half_extents: Vector3) -> Result<Self, GeometryError> {
        check_positive("cuboid", "half_extents.x", half_extents.x)?;
        check_positive("cuboid", "half_extents.y", half_extents.y)?;
        check_positive("cuboid", "half_extents.z", half_extents.z)?;
        Ok(Self { half_extents })
    }

    /// The half extents.
    pub fn half_extents(&self) -> Vector3 {
        self.half_extents
    }
}

impl SupportMap for Cuboid {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        let h = &self.half_extents;
        let s = |d: f64, h: f64| if d < 0.0 { -h } else { h };
        Point3::new(s(dir.x, h.x), s(dir.y, h.y), s(dir.z, h.z))
    }
}

impl ConvexShape for Cuboid {
    /// V = 8h₁h₂h₃, S = V diag(hᵢ²)/3.
    fn volume_moments(&self) -> Option<VolumeMoments> {
        Some(VolumeMoments::cuboid(&self.half_extents))
    }

    /// Exact. Outside: the clamped point (face, edge or corner). Inside: the nearest face.
    fn local_point_signed_distance(&self, p: &Point3) -> Option<PointProjection> {
        let h = &self.half_extents;
        let excess = p.coords.abs() - h;
        if excess.x <= 0.0 && excess.y <= 0.0 && excess.z <= 0.0 {
            // Inside or on the boundary: the face with the smallest depth.
            let (mut axis, mut best) = (0, excess.x);
            for i in 1..3 {
                if excess[i] > best {
                    best = excess[i];
                    axis = i;
                }
            }
            let sign = if p[axis] < 0.0 { -1.0 } else { 1.0 };
            let mut point = *p;
            point[axis] = sign * h[axis];
            let mut n = Vector3::zeros();
            n[axis] = sign;
            return Some(PointProjection {
                dist: best,
                point,
                normal: UnitVector3::new_unchecked(n),
            });
        }
        let point = Point3::new(
            p.x.clamp(-h.x, h.x),
            p.y.clamp(-h.y, h.y),
            p.z.clamp(-h.z, h.z),
        );
        let d = p - point;
        let dist = d.norm();
        Some(PointProjection {
            dist,
            point,
            normal: UnitVector3::new_unchecked(d / dist),
        })
    }

    fn kind(&self) -> &'static str {
        "cuboid"
    }

    fn bounding_radius(&self) -> f64 {
        self.half_extents.norm()
    }
}

//! The cone frustum: the convex hull of two horizontal circles centred on the z axis.

use super::{check_finite, check_non_negative, half_polygon_distance, radial_dir, revolve};
use crate::geometry::{ConvexShape, GeometryError, Point3, PointProjection, SupportMap, Vector3};
use crate::mass::VolumeMoments;

/// conv{circle of radius `radius_bottom` at z = `z_bottom`, circle of radius `radius_top` at
/// z = `z_top`}, both centred on the local z axis, z_bottom < z_top (caller's length unit).
/// One radius may be zero (a cone).
///
/// The bulb's cone C of the paper's Example 1 is
/// `Frustum::new(R2, h2, R1, h1)` with R1 = R0 cos α0, h1 = R0 sin α0, R2 = R1 + H0 tan α0,
/// h2 = h1 − H0 (α0 = −π/6, so R2 < R1: the cone narrows downwards).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frustum {
    radius_bottom: f64,
    z_bottom: f64,
    radius_top: f64,
    z_top: f64,
    /// Meridian section, counter-clockwise from the bottom axis point.
    verts: [(f64, f64); 4],
    /// Outward normals of the section's edges bottom, side, top.
    normals: [(f64, f64); 3],
    /// Offsets of those edges: nᵀx ≤ offset inside.
    offsets: [f64; 3],
}

impl Frustum {
    /// A frustum; errors if a radius is negative or not finite, both radii are zero, a height
    /// is not finite, or z_bottom ≥ z_top.
    pub fn new(
        radius_bottom: f64,
        z_bottom: f64,
        radius_top: f64,
        z_top: f64,
    ) -> Result<Self, GeometryError> {
        const S: &str = "frustum";
        check_non_negative(S, "radius_bottom", radius_bottom)?;
        check_non_negative(S, "radius_top", radius_top)?;
        check_finite(S, "z_bottom", z_bottom)?;
        check_finite(S, "z_top", z_top)?;
        if radius_bottom == 0.0 && radius_top == 0.0 {
            return Err(GeometryError::Inconsistent {
                shape: S,
                reason: "both radii are zero (a segment has no interior)".into(),
            });
        }
        if z_bottom >= z_top {
            return Err(GeometryError::Inconsistent {
                shape: S,
                reason: format!("z_bottom ({z_bottom}) must be below z_top ({z_top})"),
            });
        }
        let (dr, dz) = (radius_top - radius_bottom, z_top - z_bottom);
        let len = dr.hypot(dz);
        let side = (dz / len, -dr / len);
        let side_offset = side.0 * radius_bottom + side.1 * z_bottom;
        Ok(Self {
            radius_bottom,
            z_bottom,
            radius_top,
            z_top,
            verts: [
                (0.0, z_bottom),
                (radius_bottom, z_bottom),
                (radius_top, z_top),
                (0.0, z_top),
            ],
            normals: [(0.0, -1.0), side, (0.0, 1.0)],
            offsets: [-z_bottom, side_offset, z_top],
        })
    }

    /// Radius of the bottom circle.
    pub fn radius_bottom(&self) -> f64 {
        self.radius_bottom
    }
    /// Height of the bottom circle.
    pub fn z_bottom(&self) -> f64 {
        self.z_bottom
    }
    /// Radius of the top circle.
    pub fn radius_top(&self) -> f64 {
        self.radius_top
    }
    /// Height of the top circle.
    pub fn z_top(&self) -> f64 {
        self.z_top
    }
}

impl SupportMap for Frustum {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        let (ux, uy, rho) = radial_dir(dir.x, dir.y);
        let bottom = rho * self.radius_bottom + dir.z * self.z_bottom;
        let top = rho * self.radius_top + dir.z * self.z_top;
        let (r, z) = if top >= bottom {
            (self.radius_top, self.z_top)
        } else {
            (self.radius_bottom, self.z_bottom)
        };
        Point3::new(r * ux, r * uy, z)
    }
}

impl ConvexShape for Frustum {
    /// A truncated cone as a solid of revolution, ρ linear in z.
    fn volume_moments(&self) -> Option<VolumeMoments> {
        let (r0, z0, r1, z1) = (
            self.radius_bottom,
            self.z_bottom,
            self.radius_top,
            self.z_top,
        );
        Some(VolumeMoments::of_revolution(&[(z0, z1)], |z| {
            let r = r0 + (r1 - r0) * (z - z0) / (z1 - z0);
            r * r
        }))
    }

    /// Exact: the trapezoid of the meridian plane (side, caps, rims, apex).
    fn local_point_signed_distance(&self, p: &Point3) -> Option<PointProjection> {
        Some(revolve(p, |q| {
            half_polygon_distance(q, &self.verts, &self.normals, &self.offsets)
        }))
    }

    fn kind(&self) -> &'static str {
        "frustum"
    }

    fn bounding_radius(&self) -> f64 {
        self.radius_bottom
            .hypot(self.z_bottom)
            .max(self.radius_top.hypot(self.z_top))
    }
}

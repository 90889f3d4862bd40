//! Convex primitives, each given by an exact support point and an exact point signed distance.
//!
//! | shape | set (local frame) |
//! |---|---|
//! | [`Ball`] | ‖x‖ ≤ r |
//! | [`Ellipsoid`] | Σ (xᵢ/aᵢ)² ≤ 1 |
//! | [`Cuboid`] | \|xᵢ\| ≤ hᵢ |
//! | [`ConvexPolytope`] | the convex hull of a point set |
//! | [`Cylinder`] | x² + y² ≤ r², \|z\| ≤ h |
//! | [`Capsule`] | the segment \[(0,0,−h), (0,0,h)\] rounded by r |
//! | [`Frustum`] | the convex hull of two horizontal circles centred on the z axis |
//! | [`CappedEllipsoid`] | a spheroid cut by two horizontal planes |
//!
//! All lengths are in the caller's unit. The solids of revolution (cylinder, capsule, frustum,
//! capped ellipsoid) answer point queries in the (ρ, z) half-plane, ρ = √(x² + y²): the closest
//! point of a solid of revolution lies in the meridian plane of the query point, so the 3D
//! problem reduces to a 2D one on the meridian section and is lifted back.

mod ball;
mod capped_ellipsoid;
mod capsule;
mod cuboid;
mod cylinder;
mod ellipsoid;
mod frustum;
mod polytope;

pub use ball::Ball;
pub use capped_ellipsoid::CappedEllipsoid;
pub use capsule::Capsule;
pub use cuboid::Cuboid;
pub use cylinder::Cylinder;
pub use ellipsoid::Ellipsoid;
pub use frustum::Frustum;
pub use polytope::{ConvexPolytope, PolytopeFace, HULL_CHECK_FACTOR, HULL_RELATIVE_TOLERANCE};

pub(crate) use ellipsoid::closest_point_on_ellipse;

use super::{GeometryError, Point3, PointProjection, UnitVector3, Vector3};

/// Checks that a size is finite and strictly positive.
pub(crate) fn check_positive(
    shape: &'static str,
    field: &'static str,
    value: f64,
) -> Result<f64, GeometryError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(GeometryError::NonPositive {
            shape,
            field,
            value,
        })
    }
}

/// Checks that a size is finite and non-negative.
pub(crate) fn check_non_negative(
    shape: &'static str,
    field: &'static str,
    value: f64,
) -> Result<f64, GeometryError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(GeometryError::Negative {
            shape,
            field,
            value,
        })
    }
}

/// Checks that a coordinate is finite.
pub(crate) fn check_finite(
    shape: &'static str,
    field: &'static str,
    value: f64,
) -> Result<f64, GeometryError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(GeometryError::NonFinite { shape, field })
    }
}

/// The unit vector of `v`, or `fallback` when `v` is zero (or too small to normalise).
#[inline]
pub(crate) fn unit_or(v: &Vector3, fallback: Vector3) -> UnitVector3 {
    let n = v.norm();
    if n > f64::MIN_POSITIVE && n.is_finite() {
        UnitVector3::new_unchecked(v / n)
    } else {
        UnitVector3::new_unchecked(fallback)
    }
}

/// The horizontal unit direction (cos θ, sin θ) of a vector, (1, 0) on the z axis.
#[inline]
pub(crate) fn radial_dir(x: f64, y: f64) -> (f64, f64, f64) {
    // Not `hypot`: it is several times slower and the sizes here cannot overflow.
    let rho = (x * x + y * y).sqrt();
    if rho > f64::MIN_POSITIVE {
        (x / rho, y / rho, rho)
    } else {
        (1.0, 0.0, 0.0)
    }
}

/// A point of the meridian half-plane: ρ ≥ 0 (distance from the z axis) and z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Meridian {
    pub rho: f64,
    pub z: f64,
}

/// A signed distance in the meridian plane: closest boundary point and outward unit normal
/// (n_ρ, n_z).
#[derive(Debug, Clone, Copy)]
pub(crate) struct MeridianProjection {
    pub dist: f64,
    pub point: Meridian,
    pub normal: (f64, f64),
}

impl MeridianProjection {
    /// Lifts a meridian-plane answer back to 3D along the horizontal direction (ux, uy).
    #[inline]
    pub(crate) fn lift(&self, ux: f64, uy: f64) -> PointProjection {
        let (nr, nz) = self.normal;
        PointProjection {
            dist: self.dist,
            point: Point3::new(self.point.rho * ux, self.point.rho * uy, self.point.z),
            normal: UnitVector3::new_unchecked(Vector3::new(nr * ux, nr * uy, nz)),
        }
    }
}

/// Solves a solid-of-revolution point query: projects `p` onto its meridian half-plane,
/// calls `section` there and lifts the answer back.
#[inline]
pub(crate) fn revolve(
    p: &Point3,
    section: impl FnOnce(Meridian) -> MeridianProjection,
) -> PointProjection {
    let (ux, uy, rho) = radial_dir(p.x, p.y);
    section(Meridian { rho, z: p.z }).lift(ux, uy)
}

/// The closest point of the segment [a, b] (2D) to q, with its squared distance.
#[inline]
pub(crate) fn closest_on_segment_2d(
    q: (f64, f64),
    a: (f64, f64),
    b: (f64, f64),
) -> ((f64, f64), f64) {
    let (ex, ey) = (b.0 - a.0, b.1 - a.1);
    let len2 = ex * ex + ey * ey;
    let t = if len2 > 0.0 {
        (((q.0 - a.0) * ex + (q.1 - a.1) * ey) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let c = (a.0 + t * ex, a.1 + t * ey);
    let d2 = (q.0 - c.0).powi(2) + (q.1 - c.1).powi(2);
    (c, d2)
}

/// The exact signed distance from `q` to a convex polygon symmetric about the ρ = 0 axis, given
/// by its right half: `verts` run counter-clockwise from the bottom axis point to the top axis
/// point, all with ρ ≥ 0 (the first and last have ρ = 0 only if the section closes there). The
/// edge normals `normals[i]` are the outward unit normals of edge `verts[i] → verts[i + 1]`;
/// degenerate (zero-length) edges are allowed and carry any normal. `q.rho ≥ 0`.
///
/// Used by the cylinder and the frustum: their meridian sections are such polygons.
pub(crate) fn half_polygon_distance(
    q: Meridian,
    verts: &[(f64, f64)],
    normals: &[(f64, f64)],
    offsets: &[f64],
) -> MeridianProjection {
    debug_assert_eq!(verts.len(), normals.len() + 1);
    let qq = (q.rho, q.z);
    // Inside test: all edge-plane distances non-positive. Only the right half is represented;
    // its missing left boundary is the axis, which is not a boundary of the full section.
    let mut max_plane = f64::NEG_INFINITY;
    let mut max_i = 0;
    for i in 0..normals.len() {
        let (nx, ny) = normals[i];
        let s = nx * q.rho + ny * q.z - offsets[i];
        if s > max_plane {
            max_plane = s;
            max_i = i;
        }
    }
    if max_plane <= 0.0 {
        let (nx, ny) = normals[max_i];
        let point = Meridian {
            rho: q.rho - max_plane * nx,
            z: q.z - max_plane * ny,
        };
        return MeridianProjection {
            dist: max_plane,
            point,
            normal: (nx, ny),
        };
    }
    let mut best = ((0.0, 0.0), f64::INFINITY);
    for i in 0..normals.len() {
        let (c, d2) = closest_on_segment_2d(qq, verts[i], verts[i + 1]);
        if d2 < best.1 {
            best = (c, d2);
        }
    }
    let ((cr, cz), d2) = best;
    let dist = d2.sqrt();
    let normal = if dist > 0.0 {
        ((q.rho - cr) / dist, (q.z - cz) / dist)
    } else {
        normals[max_i]
    };
    MeridianProjection {
        dist,
        point: Meridian { rho: cr, z: cz },
        normal,
    }
}

//! The capped spheroid: an ellipsoid of revolution cut by two horizontal planes.

use super::{
    check_finite, check_positive, closest_on_segment_2d, closest_point_on_ellipse, radial_dir,
    revolve, Meridian, MeridianProjection,
};
use crate::geometry::{ConvexShape, GeometryError, Point3, PointProjection, SupportMap, Vector3};
use crate::mass::VolumeMoments;

/// The spheroid (x² + y²)/a² + z²/b² ≤ 1 intersected with the slab z_lo ≤ z ≤ z_hi, i.e. the
/// convex hull of the spheroid's band between the two planes (caller's length unit).
///
/// Restricted to a spheroid (equal x and y semi-axes `a`, z semi-axis `b`) so that it is a
/// solid of revolution; that is the case of the paper's bottle. Its flat caps are discs of
/// radius a √(1 − (z/b)²) at z = z_lo and z = z_hi.
///
/// The bottle's E of Example 2 (the band −π/6 ≤ γ1 ≤ π/6 of the parametric latitude, a = 10,
/// b = 20) is `CappedEllipsoid::from_latitudes(10.0, 20.0, -π/6, π/6)`, i.e. z ∈ [−10, 10].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CappedEllipsoid {
    a: f64,
    b: f64,
    z_lo: f64,
    z_hi: f64,
    /// Cap radius at z_lo.
    r_lo: f64,
    /// Cap radius at z_hi.
    r_hi: f64,
    /// Outward unit normals (n_ρ, n_z) of the elliptic arc at the lower and upper rims.
    rim_normal_lo: (f64, f64),
    rim_normal_hi: (f64, f64),
}

impl CappedEllipsoid {
    /// The spheroid with horizontal semi-axis `a` and vertical semi-axis `b`, cut to
    /// z_lo ≤ z ≤ z_hi. Errors unless a, b are finite and positive and −b ≤ z_lo < z_hi ≤ b.
    pub fn new(a: f64, b: f64, z_lo: f64, z_hi: f64) -> Result<Self, GeometryError> {
        const S: &str = "capped ellipsoid";
        check_positive(S, "a", a)?;
        check_positive(S, "b", b)?;
        check_finite(S, "z_lo", z_lo)?;
        check_finite(S, "z_hi", z_hi)?;
        if !(-b <= z_lo && z_lo < z_hi && z_hi <= b) {
            return Err(GeometryError::Inconsistent {
                shape: S,
                reason: format!(
                    "need -b <= z_lo < z_hi <= b, got z_lo = {z_lo}, z_hi = {z_hi}, b = {b}"
                ),
            });
        }
        let cap = |z: f64| a * (1.0 - (z / b).powi(2)).max(0.0).sqrt();
        let normal = |r: f64, z: f64| {
            let (gr, gz) = (r / (a * a), z / (b * b));
            let n = (gr * gr + gz * gz).sqrt();
            (gr / n, gz / n)
        };
        let (r_lo, r_hi) = (cap(z_lo), cap(z_hi));
        Ok(Self {
            a,
            b,
            z_lo,
            z_hi,
            r_lo,
            r_hi,
            rim_normal_lo: normal(r_lo, z_lo),
            rim_normal_hi: normal(r_hi, z_hi),
        })
    }

    /// The band between the parametric latitudes `gamma_lo` < `gamma_hi` (radians, in
    /// [−π/2, π/2]) of the surface (a cos γ1 cos γ2, a cos γ1 sin γ2, b sin γ1): the cut planes
    /// are z = b sin γ.
    pub fn from_latitudes(
        a: f64,
        b: f64,
        gamma_lo: f64,
        gamma_hi: f64,
    ) -> Result<Self, GeometryError> {
        const S: &str = "capped ellipsoid";
        check_finite(S, "gamma_lo", gamma_lo)?;
        check_finite(S, "gamma_hi", gamma_hi)?;
        let half_pi = std::f64::consts::FRAC_PI_2;
        if !(-half_pi <= gamma_lo && gamma_lo < gamma_hi && gamma_hi <= half_pi) {
            return Err(GeometryError::Inconsistent {
                shape: S,
                reason: format!(
                    "need -pi/2 <= gamma_lo < gamma_hi <= pi/2, got {gamma_lo}, {gamma_hi}"
                ),
            });
        }
        let b_checked = check_positive(S, "b", b)?;
        Self::new(a, b, b_checked * gamma_lo.sin(), b_checked * gamma_hi.sin())
    }

    /// Horizontal semi-axis.
    pub fn a(&self) -> f64 {
        self.a
    }
    /// Vertical semi-axis.
    pub fn b(&self) -> f64 {
        self.b
    }
    /// Height of the lower cut plane.
    pub fn z_lo(&self) -> f64 {
        self.z_lo
    }
    /// Height of the upper cut plane.
    pub fn z_hi(&self) -> f64 {
        self.z_hi
    }
    /// Radius of the lower cap disc.
    pub fn cap_radius_lo(&self) -> f64 {
        self.r_lo
    }
    /// Radius of the upper cap disc.
    pub fn cap_radius_hi(&self) -> f64 {
        self.r_hi
    }

    /// The outward unit normal of the ellipse at its boundary point (ρ, z).
    #[inline]
    fn ellipse_normal(&self, rho: f64, z: f64) -> (f64, f64) {
        let (gr, gz) = (rho / (self.a * self.a), z / (self.b * self.b));
        let n = (gr * gr + gz * gz).sqrt();
        if n > 0.0 {
            (gr / n, gz / n)
        } else {
            (1.0, 0.0)
        }
    }

    fn section_distance(&self, q: Meridian) -> MeridianProjection {
        let (a, b) = (self.a, self.b);
        let level = (q.rho / a).powi(2) + (q.z / b).powi(2);
        let in_slab = self.z_lo <= q.z && q.z <= self.z_hi;
        if level <= 1.0 && in_slab {
            // Inside: the nearest of the ellipse boundary and the two cut planes.
            let (cr, cz) = closest_point_on_ellipse(a, b, (q.rho, q.z));
            let mut best = MeridianProjection {
                dist: -((q.rho - cr).powi(2) + (q.z - cz).powi(2)).sqrt(),
                point: Meridian { rho: cr, z: cz },
                normal: self.ellipse_normal(cr, cz),
            };
            let top = q.z - self.z_hi;
            if top > best.dist {
                best = MeridianProjection {
                    dist: top,
                    point: Meridian {
                        rho: q.rho,
                        z: self.z_hi,
                    },
                    normal: (0.0, 1.0),
                };
            }
            let bottom = self.z_lo - q.z;
            if bottom > best.dist {
                best = MeridianProjection {
                    dist: bottom,
                    point: Meridian {
                        rho: q.rho,
                        z: self.z_lo,
                    },
                    normal: (0.0, -1.0),
                };
            }
            return best;
        }
        // Outside. Shortcuts first: above a cap disc, or in the normal cone of a rim (between
        // the cap normal and the arc normal there), the answer needs no root.
        for (z, r, nz, rim_n) in [
            (self.z_hi, self.r_hi, 1.0, self.rim_normal_hi),
            (self.z_lo, self.r_lo, -1.0, self.rim_normal_lo),
        ] {
            let above = (q.z - z) * nz;
            if above >= 0.0 {
                if q.rho <= r {
                    return MeridianProjection {
                        dist: above,
                        point: Meridian { rho: q.rho, z },
                        normal: (0.0, nz),
                    };
                }
                // v = q − rim is in the cone spanned by (0, nz) and the arc normal.
                let (vr, vz) = (q.rho - r, q.z - z);
                if (rim_n.0 * vz - rim_n.1 * vr) * nz >= 0.0 {
                    let dist = (vr * vr + vz * vz).sqrt();
                    return MeridianProjection {
                        dist,
                        point: Meridian { rho: r, z },
                        normal: (vr / dist, vz / dist),
                    };
                }
            }
        }
        // The general case: the nearest of the ellipse arc (where the ellipse's own projection
        // falls in the slab) and the two cap discs (rims included).
        let qq = (q.rho, q.z);
        let mut best: ((f64, f64), f64, (f64, f64)) = ((0.0, 0.0), f64::INFINITY, (1.0, 0.0));
        if level > 1.0 {
            let (cr, cz) = closest_point_on_ellipse(a, b, qq);
            if self.z_lo <= cz && cz <= self.z_hi {
                let d2 = (q.rho - cr).powi(2) + (q.z - cz).powi(2);
                best = ((cr, cz), d2, self.ellipse_normal(cr, cz));
            }
        }
        for (z, r, nz) in [(self.z_hi, self.r_hi, 1.0), (self.z_lo, self.r_lo, -1.0)] {
            let (c, d2) = closest_on_segment_2d(qq, (0.0, z), (r, z));
            if d2 < best.1 {
                best = (c, d2, (0.0, nz));
            }
        }
        let ((cr, cz), d2, fallback) = best;
        let dist = d2.sqrt();
        let normal = if dist > 0.0 {
            ((q.rho - cr) / dist, (q.z - cz) / dist)
        } else {
            fallback
        };
        MeridianProjection {
            dist,
            point: Meridian { rho: cr, z: cz },
            normal,
        }
    }
}

impl SupportMap for CappedEllipsoid {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        let (ux, uy, dr) = radial_dir(dir.x, dir.y);
        let (a2, b2) = (self.a * self.a, self.b * self.b);
        let norm = (a2 * dr * dr + b2 * dir.z * dir.z).sqrt();
        let (rho, z) = if norm > f64::MIN_POSITIVE && norm.is_finite() {
            let z = b2 * dir.z / norm;
            if z > self.z_hi {
                (self.r_hi, self.z_hi)
            } else if z < self.z_lo {
                (self.r_lo, self.z_lo)
            } else {
                (a2 * dr / norm, z)
            }
        } else {
            (self.r_hi, self.z_hi)
        };
        Point3::new(rho * ux, rho * uy, z)
    }
}

impl ConvexShape for CappedEllipsoid {
    /// The spheroid's band as a solid of revolution, ρ² = a²(1 − z²/b²).
    fn volume_moments(&self) -> Option<VolumeMoments> {
        let (a, b) = (self.a, self.b);
        Some(VolumeMoments::of_revolution(
            &[(self.z_lo, self.z_hi)],
            |z| a * a * (1.0 - (z / b) * (z / b)),
        ))
    }

    /// Exact, in the meridian plane: nearest of the elliptic arc, the cap discs and the rims.
    fn local_point_signed_distance(&self, p: &Point3) -> Option<PointProjection> {
        Some(revolve(p, |q| self.section_distance(q)))
    }

    fn kind(&self) -> &'static str {
        "capped ellipsoid"
    }

    fn bounding_radius(&self) -> f64 {
        // ‖x‖² = a² + z²(1 − a²/b²) along the rim of the band: extreme at the largest |z| if
        // b > a, at the smallest |z| otherwise.
        let z = if self.b > self.a {
            self.z_lo.abs().max(self.z_hi.abs())
        } else if self.z_lo <= 0.0 && 0.0 <= self.z_hi {
            0.0
        } else {
            self.z_lo.abs().min(self.z_hi.abs())
        };
        (self.a * self.a + z * z * (1.0 - (self.a / self.b).powi(2)))
            .max(0.0)
            .sqrt()
    }
}

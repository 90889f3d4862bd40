//! Mass properties of rigid solids: the volume moments of a solid (its volume, first and
//! second moments) and, with a density, its mass, centre of mass and inertia tensor.
//!
//! # Volume moments
//! For a solid B, [`VolumeMoments`] holds V = ∫_B dV, the first moment h = ∫_B x dV and the
//! second moment S = ∫_B x xᵀ dV, about the origin of the frame it is given in. Moments of
//! disjoint solids add; a rigid motion x ↦ R x + p maps them exactly
//! ([`VolumeMoments::transformed`]). With a uniform density ρ the mass is ρV, the centre of
//! mass c = h/V, and the inertia tensor about c is ρ (tr(Σ) 𝟙 − Σ) with the central second
//! moment Σ = S − V c cᵀ ([`VolumeMoments::mass_properties`]).
//!
//! # Where they come from
//! - **A closed triangle mesh** ([`VolumeMoments::of_closed_surface`]): the divergence
//!   theorem, by the tetrahedron decomposition. Every outward-oriented triangle (a, b, c)
//!   and a reference point o span a signed tetrahedron of volume v = (a−o)·((b−o)×(c−o))/6,
//!   first moment v (o + a + b + c)/4 and, relative to o, second moment v/20 (Σ dᵢdᵢᵀ +
//!   (Σ dᵢ)(Σ dᵢ)ᵀ) over dᵢ = a−o, b−o, c−o. The signed tetrahedra cover the inside once
//!   and cancel outside, so the sums are the solid's moments exactly (to rounding) for any
//!   closed, consistently oriented mesh, convex or not. o is the mean of the vertices, which
//!   keeps the terms small for a mesh far from the origin.
//! - **Convex primitives** (closed forms, in each shape's file): ball, ellipsoid, cuboid,
//!   cylinder, capsule, frustum and capped ellipsoid; solids of revolution through
//!   [`VolumeMoments::of_revolution`]. A convex polytope by its faces (the mesh formula).
//! - **Unions**: moments add, so a union of *disjoint* solids is exact; where solids overlap
//!   the overlap is counted twice. The scene loader therefore takes a mesh's own moments
//!   rather than those of its convex parts (whose hulls overlap and exceed the mesh).
//!
//! Lengths are in the caller's unit (L), densities in kg/L³, masses in kg, inertias in kg·L².

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use thiserror::Error;

/// Volume, first and second moments of a solid about the origin of its frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VolumeMoments {
    /// V = ∫ dV (L³).
    pub volume: f64,
    /// h = ∫ x dV (L⁴).
    pub first: Vector3<f64>,
    /// S = ∫ x xᵀ dV (L⁵), symmetric.
    pub second: Matrix3<f64>,
}

/// Gauss–Legendre nodes and weights on [−1, 1], 3 points: exact for polynomials of degree ≤ 5.
const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

impl VolumeMoments {
    /// The moments of the empty set.
    pub fn zero() -> Self {
        VolumeMoments {
            volume: 0.0,
            first: Vector3::zeros(),
            second: Matrix3::zeros(),
        }
    }

    /// The moments of a solid of disjoint union (or a sum counting overlaps twice).
    pub fn sum(self, other: &VolumeMoments) -> Self {
        VolumeMoments {
            volume: self.volume + other.volume,
            first: self.first + other.first,
            second: self.second + other.second,
        }
    }

    /// The moments of the solid moved by `pose` (x ↦ R x + p): V' = V, h' = R h + V p,
    /// S' = R S Rᵀ + (R h) pᵀ + p (R h)ᵀ + V p pᵀ.
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        let r = pose.rotation.to_rotation_matrix();
        let r = r.matrix();
        let p = pose.translation.vector;
        let rh = r * self.first;
        VolumeMoments {
            volume: self.volume,
            first: rh + p * self.volume,
            second: r * self.second * r.transpose()
                + rh * p.transpose()
                + p * rh.transpose()
                + p * p.transpose() * self.volume,
        }
    }

    /// The moments of the solid bounded by a closed, consistently outward-oriented triangle
    /// surface (counter-clockwise seen from outside), by the tetrahedron decomposition of the
    /// divergence theorem (see the module docs). Exact to rounding for any such surface.
    pub fn of_closed_surface<I>(triangles: I) -> Self
    where
        I: IntoIterator<Item = [Point3<f64>; 3]> + Clone,
    {
        let (sum, n) = triangles
            .clone()
            .into_iter()
            .fold((Vector3::zeros(), 0usize), |(s, n), t| {
                (s + t[0].coords + t[1].coords + t[2].coords, n + 3)
            });
        if n == 0 {
            return VolumeMoments::zero();
        }
        let o = sum / n as f64;
        let mut volume = 0.0;
        let mut first = Vector3::zeros();
        let mut second = Matrix3::zeros();
        for [a, b, c] in triangles {
            let (da, db, dc) = (a.coords - o, b.coords - o, c.coords - o);
            let v = da.dot(&db.cross(&dc)) / 6.0;
            let s = da + db + dc;
            volume += v;
            first += s * (v / 4.0);
            second += (da * da.transpose()
                + db * db.transpose()
                + dc * dc.transpose()
                + s * s.transpose())
                * (v / 20.0);
        }
        // Relative to o; move to the origin (x = o + d).
        VolumeMoments {
            volume,
            first,
            second,
        }
        .transformed(&Isometry3::translation(o.x, o.y, o.z))
    }

    /// The solid of revolution about the z axis whose section at height z is the disc of
    /// squared radius `rho2(z)`, for z in each interval of `pieces`, `rho2` a polynomial of
    /// degree ≤ 2 on each (cylinder, cone, sphere, spheroid): V = ∫ πρ² dz,
    /// h_z = ∫ πρ² z dz, S_zz = ∫ πρ² z² dz, S_xx = S_yy = ∫ πρ⁴/4 dz, each integrand of
    /// degree ≤ 4, integrated exactly by 3-point Gauss–Legendre.
    pub fn of_revolution(pieces: &[(f64, f64)], rho2: impl Fn(f64) -> f64) -> Self {
        let (mut v, mut hz, mut szz, mut sxx) = (0.0, 0.0, 0.0, 0.0);
        for &(lo, hi) in pieces {
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            for (x, w) in GAUSS3 {
                let z = mid + half * x;
                let a = std::f64::consts::PI * rho2(z) * w * half;
                v += a;
                hz += a * z;
                szz += a * z * z;
                sxx += a * rho2(z) / 4.0;
            }
        }
        VolumeMoments {
            volume: v,
            first: Vector3::new(0.0, 0.0, hz),
            second: Matrix3::from_diagonal(&Vector3::new(sxx, sxx, szz)),
        }
    }

    /// The ellipsoid Σ (xᵢ/aᵢ)² ≤ 1: V = 4πa₁a₂a₃/3, S = V diag(aᵢ²)/5.
    pub fn ellipsoid(semi_axes: &Vector3<f64>) -> Self {
        let v = 4.0 / 3.0 * std::f64::consts::PI * semi_axes.x * semi_axes.y * semi_axes.z;
        VolumeMoments {
            volume: v,
            first: Vector3::zeros(),
            second: Matrix3::from_diagonal(&semi_axes.component_mul(semi_axes)) * (v / 5.0),
        }
    }

    /// The box |xᵢ| ≤ hᵢ: V = 8h₁h₂h₃, S = V diag(hᵢ²)/3.
    pub fn cuboid(half_extents: &Vector3<f64>) -> Self {
        let h = half_extents;
        let v = 8.0 * h.x * h.y * h.z;
        VolumeMoments {
            volume: v,
            first: Vector3::zeros(),
            second: Matrix3::from_diagonal(&h.component_mul(h)) * (v / 3.0),
        }
    }

    /// The centroid h/V (`None` for a zero volume).
    pub fn centroid(&self) -> Option<Point3<f64>> {
        (self.volume != 0.0).then(|| Point3::from(self.first / self.volume))
    }

    /// The mass properties of the solid with the uniform density `density` (kg/L³).
    ///
    /// # Errors
    /// A density that is not finite and positive, or moments of a non-positive or non-finite
    /// volume (an open or inward-oriented surface).
    pub fn mass_properties(&self, density: f64) -> Result<MassProperties, MassError> {
        if !(density.is_finite() && density > 0.0) {
            return Err(MassError::Density(density));
        }
        if !(self.volume.is_finite() && self.volume > 0.0) {
            return Err(MassError::Volume(self.volume));
        }
        let c = self.first / self.volume;
        let central = self.second - c * c.transpose() * self.volume;
        let inertia = (Matrix3::identity() * central.trace() - central) * density;
        MassProperties::new(density * self.volume, Point3::from(c), inertia)
    }
}

/// Why mass properties are not valid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MassError {
    /// The mass is not finite and positive.
    #[error("the mass must be finite and > 0, got {0} kg")]
    Mass(f64),
    /// The density is not finite and positive.
    #[error("the density must be finite and > 0, got {0}")]
    Density(f64),
    /// The solid's volume is not finite and positive.
    #[error("the solid's volume is {0}: not a closed, outward-oriented solid")]
    Volume(f64),
    /// A coordinate of the centre of mass is not finite.
    #[error("the centre of mass is not finite: {0:?}")]
    Center([f64; 3]),
    /// The inertia tensor is not finite, not symmetric, or not the inertia of a body (its
    /// principal moments must be ≥ 0 and satisfy the triangle inequality I₁ ≤ I₂ + I₃).
    #[error("the inertia tensor {matrix:?} is not a body's: {reason}")]
    Inertia {
        /// Row by row.
        matrix: [[f64; 3]; 3],
        /// What is wrong.
        reason: String,
    },
}

/// A rigid body's mass, centre of mass and inertia tensor about the centre of mass, in the
/// body's frame (kg, L, kg·L²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    mass: f64,
    center: Point3<f64>,
    inertia: Matrix3<f64>,
}

/// The relative tolerance of the inertia tensor's checks (symmetry, principal moments ≥ 0,
/// triangle inequality), relative to its largest principal moment: rounding in a computed
/// tensor, and in hand-typed values of a thin rod or a flat plate (where the inequality is
/// an equality), stays below it.
pub const INERTIA_RELATIVE_TOLERANCE: f64 = 1e-9;

impl MassProperties {
    /// Mass properties given by their values: `inertia` about `center`.
    ///
    /// # Errors
    /// A mass that is not finite and positive, a non-finite centre, or an inertia tensor that
    /// is not finite, symmetric and a body's (principal moments ≥ 0 satisfying the triangle
    /// inequality, within [`INERTIA_RELATIVE_TOLERANCE`]).
    pub fn new(mass: f64, center: Point3<f64>, inertia: Matrix3<f64>) -> Result<Self, MassError> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(MassError::Mass(mass));
        }
        if !center.iter().all(|x| x.is_finite()) {
            return Err(MassError::Center([center.x, center.y, center.z]));
        }
        let bad = |reason: &str| MassError::Inertia {
            matrix: [0, 1, 2].map(|i| [0, 1, 2].map(|j| inertia[(i, j)])),
            reason: reason.into(),
        };
        if !inertia.iter().all(|x| x.is_finite()) {
            return Err(bad("an entry is not finite"));
        }
        let scale = inertia.abs().max();
        if (inertia - inertia.transpose()).abs().max() > INERTIA_RELATIVE_TOLERANCE * scale {
            return Err(bad("it is not symmetric"));
        }
        let principal = inertia.symmetric_eigenvalues();
        let largest = principal.max();
        let tol = INERTIA_RELATIVE_TOLERANCE * largest.abs().max(scale);
        if principal.min() < -tol {
            return Err(bad("a principal moment is negative"));
        }
        let sum = principal.sum();
        if principal.iter().any(|&p| p > sum - p + tol) {
            return Err(bad(
                "a principal moment exceeds the sum of the other two (triangle inequality)",
            ));
        }
        Ok(MassProperties {
            mass,
            center,
            inertia: (inertia + inertia.transpose()) * 0.5,
        })
    }

    /// The mass m (kg).
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The centre of mass c (body frame, L).
    pub fn center(&self) -> Point3<f64> {
        self.center
    }

    /// The inertia tensor about the centre of mass (body frame axes, kg·L²), symmetric.
    pub fn inertia(&self) -> Matrix3<f64> {
        self.inertia
    }
}

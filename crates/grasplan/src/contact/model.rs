//! Contact models (a closed set) and validated contact data.

use super::ContactError;
use crate::geometry::{Point3, UnitVector3, Vector3};
use serde::{Deserialize, Serialize};

/// Tolerance on |n| − 1 accepted for a unit normal, and on the orthonormality of explicit
/// tangents: input data printed to ~10 digits passes, anything unnormalised fails.
pub const UNIT_TOLERANCE: f64 = 1e-9;

/// How a contact transmits force (a closed set, so an enum).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ContactModel {
    /// Point contact with friction, the Coulomb cone ‖(f_o, f_t)‖ ≤ μ f_n replaced by the
    /// inscribed polyhedral cone with `edges` = l edges s_h = f^U [1, μ cos(2hπ/l),
    /// μ sin(2hπ/l)] in (n, o, t), h = 1..l (eq. 26). The edge at h = l lies along +o, so
    /// the tangent basis matters for l < ∞.
    LinearizedFriction {
        /// Number l of cone edges (≥ 3; the paper uses 10).
        edges: usize,
    },
    /// Point contact with friction and the exact Coulomb cone (a second-order cone); solved
    /// by clarabel. Independent of the tangent basis.
    ExactCone,
    /// Frictionless point contact: the force is f_n n, f_n ≥ 0.
    Frictionless,
    /// Soft-finger contact: point contact with friction plus a torsional moment m_n about n.
    ///
    /// Linearisation: the elliptic soft-finger cone (f_o² + f_t²)/μ² + m_n²/γ² ≤ f_n²
    /// (Howe & Cutkosky 1996; Ciocarlie, Lackner & Allen 2007) is replaced by the convex hull
    /// of the `edges` friction edges of `LinearizedFriction` (m_n = 0) and two torsion edges
    /// f^U [1, 0, 0, ±γ] in (f_n, f_o, f_t, m_n/f_n). All generators lie on the elliptic
    /// cone's boundary, so the polyhedral cone is inscribed in it (conservative, like eq. 26).
    SoftFinger {
        /// Number of friction edges (≥ 3).
        edges: usize,
        /// γ: the largest torsional moment per unit normal force, a length (same unit as
        /// positions), ≥ 0.
        torsion_coefficient: f64,
    },
}

impl ContactModel {
    /// The paper's model: l = 10 edges (Section 5).
    pub const PAPER: ContactModel = ContactModel::LinearizedFriction { edges: 10 };

    /// Checks the model's parameters.
    pub fn validate(&self) -> Result<(), ContactError> {
        match *self {
            ContactModel::LinearizedFriction { edges } if edges < 3 => {
                Err(ContactError::TooFewEdges(edges))
            }
            ContactModel::SoftFinger {
                edges,
                torsion_coefficient,
            } => {
                if edges < 3 {
                    Err(ContactError::TooFewEdges(edges))
                } else if !(torsion_coefficient.is_finite() && torsion_coefficient >= 0.0) {
                    Err(ContactError::BadTorsion(torsion_coefficient))
                } else {
                    Ok(())
                }
            }
            _ => Ok(()),
        }
    }

    /// The same model with every length multiplied by `factor` (only γ is a length).
    pub fn scaled(&self, factor: f64) -> ContactModel {
        match *self {
            ContactModel::SoftFinger {
                edges,
                torsion_coefficient,
            } => ContactModel::SoftFinger {
                edges,
                torsion_coefficient: torsion_coefficient * factor,
            },
            m => m,
        }
    }
}

/// One contact of a grasp, in the object's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspContact {
    /// Contact point r_i (length unit of the caller, e.g. mm).
    pub position: Point3,
    /// Unit normal n_i pointing into the object (the direction the contact pushes).
    pub inward_normal: UnitVector3,
    /// Coulomb friction coefficient μ_i ≥ 0 (dimensionless).
    pub mu: f64,
    /// Upper bound f_i^U > 0 of the normal force (N).
    pub f_max: f64,
    /// Explicit tangents (o_i, t_i) overriding the grasp's [`TangentBasis`](super::TangentBasis),
    /// e.g. the palm's printed o_p, t_p. Unit, orthogonal, o × t = n.
    pub tangent: Option<(Vector3, Vector3)>,
}

impl GraspContact {
    /// A validated contact without explicit tangents. `inward_normal` must be unit to
    /// `UNIT_TOLERANCE` (it is renormalised exactly).
    pub fn new(
        position: Point3,
        inward_normal: Vector3,
        mu: f64,
        f_max: f64,
    ) -> Result<Self, ContactError> {
        if !position.coords.iter().all(|v| v.is_finite()) {
            return Err(ContactError::NonFinite { field: "position" });
        }
        if !inward_normal.iter().all(|v| v.is_finite()) {
            return Err(ContactError::NonFinite {
                field: "inward_normal",
            });
        }
        let norm = inward_normal.norm();
        if (norm - 1.0).abs() > UNIT_TOLERANCE {
            return Err(ContactError::NotUnitNormal(norm));
        }
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(ContactError::BadFriction(mu));
        }
        if !(f_max.is_finite() && f_max > 0.0) {
            return Err(ContactError::BadForceBound(f_max));
        }
        Ok(GraspContact {
            position,
            inward_normal: UnitVector3::new_normalize(inward_normal),
            mu,
            f_max,
            tangent: None,
        })
    }

    /// The same contact with explicit tangents (o, t), checked: unit, mutually orthogonal
    /// and orthogonal to n, with o × t = n, all to `UNIT_TOLERANCE`.
    pub fn with_tangents(mut self, o: Vector3, t: Vector3) -> Result<Self, ContactError> {
        let n = self.inward_normal.into_inner();
        let defects = [
            o.norm() - 1.0,
            t.norm() - 1.0,
            o.dot(&t),
            o.dot(&n),
            t.dot(&n),
            (o.cross(&t) - n).norm(),
        ];
        let worst = defects.iter().fold(0.0_f64, |a, d| a.max(d.abs()));
        if !worst.is_finite() || worst > UNIT_TOLERANCE {
            return Err(ContactError::BadTangents(worst));
        }
        self.tangent = Some((o, t));
        Ok(self)
    }
}

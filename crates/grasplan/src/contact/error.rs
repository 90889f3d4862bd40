//! Errors raised when contacts or contact models are built from bad data.

use thiserror::Error;

/// Why a contact, a contact model or a set of generators could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ContactError {
    /// μ must be finite and ≥ 0.
    #[error("friction coefficient μ must be finite and non-negative, got {0}")]
    BadFriction(f64),
    /// f^U must be finite and > 0.
    #[error("normal force bound f_max must be finite and positive, got {0}")]
    BadForceBound(f64),
    /// A position or normal component is not finite.
    #[error("contact `{field}` has a non-finite component")]
    NonFinite {
        /// The offending field.
        field: &'static str,
    },
    /// The inward normal is not a unit vector (|n| differs from 1 by more than 1e-9).
    #[error("inward normal must be a unit vector, its norm is {0}")]
    NotUnitNormal(f64),
    /// An explicit tangent pair (o, t) is not an orthonormal frame with o × t = n.
    #[error("explicit tangents (o, t) must be unit, orthogonal to each other and to n, with o × t = n (largest defect {0:e})")]
    BadTangents(f64),
    /// A linearised cone needs at least 3 edges to span a cone with interior.
    #[error("a linearised friction cone needs at least 3 edges, got {0}")]
    TooFewEdges(usize),
    /// The soft-finger torsion coefficient γ must be finite and ≥ 0.
    #[error("torsion coefficient must be finite and non-negative, got {0}")]
    BadTorsion(f64),
    /// The exact cone has no finite generator set; it is solved as a second-order cone.
    #[error("the exact friction cone has no finite set of wrench generators")]
    NotPolyhedral,
    /// A grasp with no contacts.
    #[error("a grasp needs at least one contact")]
    NoContacts,
}

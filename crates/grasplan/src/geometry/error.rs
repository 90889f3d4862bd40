//! Errors raised when a shape or an object is built from bad data.

use thiserror::Error;

/// Why a shape or an object could not be built. Queries on a built shape never fail.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    /// A size (radius, half extent, height...) is zero, negative, or not finite.
    #[error("{shape}: `{field}` must be finite and positive, got {value}")]
    NonPositive {
        /// The kind of shape being built, e.g. "ball".
        shape: &'static str,
        /// The offending parameter.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A size that may be zero (a rounding radius, one radius of a frustum) is negative or not finite.
    #[error("{shape}: `{field}` must be finite and non-negative, got {value}")]
    Negative {
        /// The kind of shape being built.
        shape: &'static str,
        /// The offending parameter.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A coordinate or pose component is not finite.
    #[error("{shape}: `{field}` has a non-finite value")]
    NonFinite {
        /// The kind of shape being built.
        shape: &'static str,
        /// The offending parameter.
        field: &'static str,
    },
    /// Parameters that are individually valid but inconsistent (e.g. caps outside the ellipsoid).
    #[error("{shape}: {reason}")]
    Inconsistent {
        /// The kind of shape being built.
        shape: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A point set whose convex hull has no interior (fewer than 4 points, all coplanar...).
    #[error("polytope: degenerate point set ({reason}); a convex part needs a non-empty interior")]
    DegeneratePolytope {
        /// What makes it degenerate.
        reason: String,
    },
    /// An object with no parts.
    #[error("object has no parts")]
    EmptyObject,
}

//! What you may ask of shapes: the signed L2 distance ρ(S1, S2) and its witnesses, one file
//! per algorithm or pair.
//!
//! - [`ball`]: the exact fast path for a ball against a shape with an exact point signed
//!   distance (eq. 10), and the general path for support-map-only shapes.
//! - [`general`]: any two convex shapes (GJK in [`gjk`], EPA in [`epa`]) and the rounding
//!   rule of eq. (10).
//! - [`witness`]: the witness points of a contact once its normal and distance are known.
//! - [`support_formula`]: the paper's formula (eq. 13, 16) by direct minimisation over the unit
//!   sphere, a slow independent cross-check.

pub mod ball;
pub mod epa;
pub mod general;
pub mod gjk;
pub mod support_formula;
pub mod witness;

pub use ball::{ball_ball, ball_vs_shape, ball_vs_support_map, point_signed_distance_by_support};

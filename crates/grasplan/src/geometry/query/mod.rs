//! Queries on shapes: what one may ask of a pair of sets.
//!
//! - [`ball`]: the exact fast path for a ball against a shape with an exact point signed
//!   distance (eq. 10), and its documented fallback for support-map-only shapes.

pub mod ball;

pub use ball::{ball_ball, ball_vs_shape, ball_vs_support_map, point_signed_distance_by_support};

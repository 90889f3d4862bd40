//! The result types of distance queries.

use super::{Point3, UnitVector3};

/// The signed L2 distance ρ(S1, S2) of Definition 2, with its witnesses (Theorem 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// ρ(S1, S2): positive if separated (the separation distance), zero if touching, negative
    /// if penetrating (minus the penetration depth). Same length unit as the shapes.
    pub dist: f64,
    /// Witness point on S1 (world frame): the support point of S1 in direction −ẑ.
    pub point1: Point3,
    /// Witness point on S2 (world frame): the support point of S2 in direction ẑ.
    pub point2: Point3,
    /// The unit normal ẑ of Theorem 5: outward from S2 and inward to S1, i.e. pointing from S2
    /// towards S1. Moving S1 by `−dist · normal` brings the two sets into touching contact.
    /// `dist = normalᵀ (point1 − point2)`.
    pub normal: UnitVector3,
}

/// The exact signed distance from a point to a convex shape's boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointProjection {
    /// Positive outside the shape, negative inside, zero on the boundary.
    pub dist: f64,
    /// The closest point of the shape's boundary.
    pub point: Point3,
    /// The outward unit normal of the shape at `point` (pointing from `point` to the query
    /// point when outside, away from it when inside).
    pub normal: UnitVector3,
}

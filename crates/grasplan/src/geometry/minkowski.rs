//! The Minkowski sum A + B of two convex shapes (Theorem 4, part 1).

use super::{ConvexShape, Point3, SupportMap, Vector3};

/// A + B = {a + b}: support point s_A(z) + s_B(z), support function p_A(z) + p_B(z). No exact
/// point distance (the general path handles it).
#[derive(Debug, Clone, PartialEq)]
pub struct MinkowskiSum<A, B> {
    a: A,
    b: B,
}

impl<A: ConvexShape, B: ConvexShape> MinkowskiSum<A, B> {
    /// The sum of two shapes, both in this shape's local frame.
    pub fn new(a: A, b: B) -> Self {
        Self { a, b }
    }

    /// The first summand.
    pub fn a(&self) -> &A {
        &self.a
    }

    /// The second summand.
    pub fn b(&self) -> &B {
        &self.b
    }
}

impl<A: ConvexShape, B: ConvexShape> SupportMap for MinkowskiSum<A, B> {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        self.a.local_support_point(dir) + self.b.local_support_point(dir).coords
    }
}

impl<A: ConvexShape, B: ConvexShape> ConvexShape for MinkowskiSum<A, B> {
    fn kind(&self) -> &'static str {
        "minkowski sum"
    }

    fn bounding_radius(&self) -> f64 {
        self.a.bounding_radius() + self.b.bounding_radius()
    }
}

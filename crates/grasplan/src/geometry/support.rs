//! The support-map trait that every convex shape implements.

use super::{Isometry3, Point3, PointProjection, Vector3};
use crate::mass::VolumeMoments;

/// A compact convex set described by its support point.
///
/// The one required method works in the shape's local frame; the world-frame version and the
/// support function p_S(z) = max_{x∈S} zᵀx follow from it (Theorem 4, part 4).
pub trait SupportMap {
    /// A point of the set that maximises `dir`ᵀx, in the local frame. `dir` need not be unit
    /// length but must be non-zero and finite.
    fn local_support_point(&self, dir: &Vector3) -> Point3;

    /// The support function p_S(dir) in the local frame.
    fn local_support_function(&self, dir: &Vector3) -> f64 {
        dir.dot(&self.local_support_point(dir).coords)
    }

    /// A support point of the set placed at `pose` (world = pose · local), in the world frame.
    fn support_point(&self, pose: &Isometry3, dir: &Vector3) -> Point3 {
        let local_dir = pose.rotation.inverse_transform_vector(dir);
        pose * self.local_support_point(&local_dir)
    }

    /// The support function of the set placed at `pose`, in the world frame.
    fn support_function(&self, pose: &Isometry3, dir: &Vector3) -> f64 {
        dir.dot(&self.support_point(pose, dir).coords)
    }
}

/// A convex shape: a support map that may also know its exact point signed distance.
///
/// The set of shapes is open: a user may implement this trait for a shape of their own; only
/// [`SupportMap::local_support_point`] is required, and such a shape is then handled by the
/// general (GJK/EPA) path.
pub trait ConvexShape: SupportMap + Send + Sync + std::fmt::Debug {
    /// The exact signed distance from `point` (local frame) to the shape's boundary: positive
    /// outside, negative inside, with the closest boundary point and the outward unit normal
    /// there. `None` if the shape has no exact formula (the general path is used instead).
    fn local_point_signed_distance(&self, point: &Point3) -> Option<PointProjection> {
        let _ = point;
        None
    }

    /// `Some(radius)` if the shape is a ball centred at its local origin, so that dispatchers
    /// can take the ball–ball closed form. `None` by default.
    fn as_ball(&self) -> Option<f64> {
        None
    }

    /// A short name for reports and errors, e.g. "ball" or "frustum".
    fn kind(&self) -> &'static str;

    /// Radius of a ball centred at the local origin that contains the shape (used for scale
    /// and for bounding tests).
    fn bounding_radius(&self) -> f64;

    /// The volume moments of the solid in its local frame (closed forms for the primitives,
    /// the faces for a polytope; see [`crate::mass`]). `None` if the shape has none (a
    /// user's shape without them): its mass properties must then be given.
    fn volume_moments(&self) -> Option<VolumeMoments> {
        None
    }
}

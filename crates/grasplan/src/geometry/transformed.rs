//! A shape placed at a fixed rigid pose.

use super::shapes::check_finite;
use super::{ConvexShape, GeometryError, Isometry3, Point3, PointProjection, SupportMap, Vector3};

/// `shape` placed at `pose` (this shape's frame = `pose` · `shape`'s frame, i.e. `pose` is
/// `self_from_shape`). Support rule: p_{RA + t}(z) = p_A(Rᵀz) + zᵀt.
#[derive(Debug, Clone, PartialEq)]
pub struct Transformed<S> {
    shape: S,
    pose: Isometry3,
}

/// Checks that every component of a pose is finite.
pub(crate) fn check_pose(shape: &'static str, pose: &Isometry3) -> Result<(), GeometryError> {
    for c in pose
        .translation
        .vector
        .iter()
        .chain(pose.rotation.coords.iter())
    {
        check_finite(shape, "pose", *c)?;
    }
    Ok(())
}

impl<S: ConvexShape> Transformed<S> {
    /// `shape` at `pose`; errors if the pose has a non-finite component.
    pub fn new(shape: S, pose: Isometry3) -> Result<Self, GeometryError> {
        check_pose("transformed", &pose)?;
        Ok(Self { shape, pose })
    }

    /// The shape being placed.
    pub fn shape(&self) -> &S {
        &self.shape
    }

    /// The pose `self_from_shape`.
    pub fn pose(&self) -> &Isometry3 {
        &self.pose
    }
}

impl<S: ConvexShape> SupportMap for Transformed<S> {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        self.shape.support_point(&self.pose, dir)
    }
}

impl<S: ConvexShape> ConvexShape for Transformed<S> {
    /// Exact where the placed shape's is (rigid motions preserve distances).
    fn local_point_signed_distance(&self, point: &Point3) -> Option<PointProjection> {
        let local = self.pose.inverse_transform_point(point);
        let p = self.shape.local_point_signed_distance(&local)?;
        Some(PointProjection {
            dist: p.dist,
            point: self.pose * p.point,
            normal: self.pose.rotation * p.normal,
        })
    }

    fn kind(&self) -> &'static str {
        "transformed"
    }

    fn bounding_radius(&self) -> f64 {
        self.pose.translation.vector.norm() + self.shape.bounding_radius()
    }

    fn as_ball(&self) -> Option<f64> {
        // Only a ball that stays centred at the origin is still "a ball at the local origin".
        if self.pose.translation.vector.norm() == 0.0 {
            self.shape.as_ball()
        } else {
            None
        }
    }
}

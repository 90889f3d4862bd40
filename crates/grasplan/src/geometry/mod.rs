//! Convex geometry: shapes given by their support functions, objects as unions of convex parts
//! (each optionally rounded), and the signed L2 distance ρ(S1, S2) of the paper's Section 3.1.
//!
//! # What is a support map?
//!
//! A compact convex set S is fully described by its *support function*
//! p_S(z) = max_{x ∈ S} zᵀx, and by a *support point* s_S(z) ∈ S attaining it. Everything the
//! planner asks of a shape (distance, contact point, normal) can be answered from support
//! points alone (GJK, EPA, and the paper's own formula ρ = −min_{|z|=1} p_{S2}(z) + p_{S1}(−z),
//! eq. 13). Shapes implement [`SupportMap`] in their local frame; the world-frame version is
//! provided. Shapes that also know their exact point signed distance implement
//! [`ConvexShape::local_point_signed_distance`], which gives the exact, fast ball path
//! (eq. 10: ρ(ball, S) = signed distance of the centre to S minus the radius).
//!
//! # Sign and normal conventions
//!
//! See [`Contact`]: `dist > 0` separated, `= 0` touching, `< 0` penetrating (minus the
//! penetration depth); the normal ẑ points *out of S2 and into S1* (Theorem 5). In the
//! planner S1 is a fingertip and S2 the object, so −ẑ is the object's inward normal at the
//! contact.

pub mod contact;
pub mod error;
pub mod minkowski;
pub mod object;
pub mod paper_objects;
pub mod query;
pub mod rounded;
pub mod shapes;
pub mod sphere_points;
pub mod support;
pub mod transformed;

pub use contact::{Contact, PointProjection};
pub use error::GeometryError;
pub use minkowski::MinkowskiSum;
pub use object::{Object, ObjectContact, Part, RayHit};
pub use query::general::{
    round_contact, signed_distance, signed_distance_rounded, DistanceSettings,
    DistanceSettingsError,
};
pub use query::support_formula::{support_formula_distance, SupportFormulaSettings};
pub use rounded::Rounded;
pub use shapes::{
    Ball, CappedEllipsoid, Capsule, ConvexPolytope, Cuboid, Cylinder, Ellipsoid, Frustum,
    PolytopeFace,
};
pub use sphere_points::{fibonacci_direction, fibonacci_directions};
pub use support::{ConvexShape, SupportMap};
pub use transformed::Transformed;

/// Points, vectors and rigid transforms used throughout the crate (one scalar type: `f64`).
pub type Point3 = nalgebra::Point3<f64>;
/// A 3-vector.
pub type Vector3 = nalgebra::Vector3<f64>;
/// A unit 3-vector.
pub type UnitVector3 = nalgebra::Unit<nalgebra::Vector3<f64>>;
/// A rigid transform `x_parent = pose * x_local`.
pub type Isometry3 = nalgebra::Isometry3<f64>;

//! The paper's example objects, in millimetres, in the object frame F_O of each example.

use std::f64::consts::FRAC_PI_6;
use std::sync::Arc;

use super::shapes::{Ball, CappedEllipsoid, ConvexPolytope, Frustum};
use super::{Isometry3, Object, Part, Point3};

/// Example 1, R0: radius of the bulb's sphere S (mm).
pub const BULB_R0: f64 = 20.0;
/// Example 1, α0: latitude of the joint circle between S and the cone C (rad).
pub const BULB_ALPHA0: f64 = -FRAC_PI_6;
/// Example 1, H0: height of the cone C (mm).
pub const BULB_H0: f64 = 18.0;

/// Example 2, a: horizontal semi-axis of the bottle's ellipsoid E (mm).
pub const BOTTLE_A: f64 = 10.0;
/// Example 2, b: vertical semi-axis of the bottle's ellipsoid E (mm).
pub const BOTTLE_B: f64 = 20.0;
/// Example 2, r0: radius of the spherical extension of the hexahedron H (mm).
pub const BOTTLE_R0: f64 = 2.0;
/// Example 2: the vertices v1..v8 of the hexahedron H, as printed (mm).
pub const BOTTLE_HEXAHEDRON: [[f64; 3]; 8] = [
    [12.0, 16.0, -12.0],
    [-12.0, 16.0, -12.0],
    [-12.0, -16.0, -12.0],
    [12.0, -16.0, -12.0],
    [8.0, 12.0, -50.0],
    [-8.0, 12.0, -50.0],
    [-8.0, -12.0, -50.0],
    [8.0, -12.0, -50.0],
];

/// The bulb's cone C of Example 1: conv{circle R1 at h1, circle R2 at h2} with
/// R1 = R0 cos α0, h1 = R0 sin α0, R2 = R1 + H0 tan α0, h2 = h1 − H0 (mm).
pub fn bulb_cone() -> Frustum {
    let r1 = BULB_R0 * BULB_ALPHA0.cos();
    let h1 = BULB_R0 * BULB_ALPHA0.sin();
    let r2 = r1 + BULB_H0 * BULB_ALPHA0.tan();
    let h2 = h1 - BULB_H0;
    Frustum::new(r2, h2, r1, h1).expect("the paper's cone is a valid frustum")
}

/// The bulb of Example 1 (mm): the sphere S of radius R0 = 20 at the origin (part 0,
/// "sphere") ∪ the cone C (part 1, "cone"), see [`bulb_cone`].
pub fn bulb() -> Object {
    let sphere = Ball::new(BULB_R0).expect("R0 > 0");
    Object::new(vec![
        Part::new("sphere", Arc::new(sphere), Isometry3::identity(), 0.0).expect("valid part"),
        Part::new("cone", Arc::new(bulb_cone()), Isometry3::identity(), 0.0).expect("valid part"),
    ])
    .expect("two parts")
}

/// The bottle's intercepted ellipsoid E of Example 2: the spheroid a = 10, b = 20 (mm) between
/// the parametric latitudes −π/6 ≤ γ1 ≤ π/6, i.e. z ∈ [−10, 10], caps of radius a cos(π/6).
pub fn bottle_ellipsoid() -> CappedEllipsoid {
    CappedEllipsoid::from_latitudes(BOTTLE_A, BOTTLE_B, -FRAC_PI_6, FRAC_PI_6)
        .expect("the paper's band is valid")
}

/// The core of the bottle's hexahedron H of Example 2: the hull of v1..v8 (mm).
pub fn bottle_hexahedron() -> ConvexPolytope {
    let pts: Vec<Point3> = BOTTLE_HEXAHEDRON
        .iter()
        .map(|v| Point3::new(v[0], v[1], v[2]))
        .collect();
    ConvexPolytope::from_points(&pts).expect("the paper's hexahedron is a valid polytope")
}

/// The bottle of Example 2 (mm): the capped ellipsoid E (part 0, "ellipsoid", see
/// [`bottle_ellipsoid`]) ∪ the hexahedron H (part 1, "hexahedron"): the hull of v1..v8 rounded
/// by r0 = 2.
///
/// The paper prints p_H(z) = max_k zᵀv_k − r0, but H is the *spherical extension* of the
/// hexahedron (eq. 9), whose support function ADDS r0: p_H(z) = max_k zᵀv_k + r0‖z‖ (eq. 9,
/// 10). This object uses + r0.
pub fn bottle() -> Object {
    Object::new(vec![
        Part::new(
            "ellipsoid",
            Arc::new(bottle_ellipsoid()),
            Isometry3::identity(),
            0.0,
        )
        .expect("valid part"),
        Part::new(
            "hexahedron",
            Arc::new(bottle_hexahedron()),
            Isometry3::identity(),
            BOTTLE_R0,
        )
        .expect("valid part"),
    ])
    .expect("two parts")
}

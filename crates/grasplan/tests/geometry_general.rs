//! Analytic specifications of the general signed-distance path (GJK + EPA) and of the
//! support-function formula, on small shapes defined here from their support maps only.
//!
//! Tolerances: `TOL = 1e-8` (relative to sizes of order 1) for the general path, whose
//! internal tolerance is 1e-10 of the pair's scale; `TOL_FORMULA = 1e-8` for the formula.

use grasplan::geometry::query::general::pair_scale;
use grasplan::geometry::{
    round_contact, signed_distance, signed_distance_rounded, support_formula_distance, Contact,
    ConvexShape, DistanceSettings, DistanceSettingsError, Isometry3, Point3,
    SupportFormulaSettings, SupportMap, Vector3,
};
use nalgebra::{Translation3, UnitQuaternion};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

const TOL: f64 = 1e-8;
const TOL_FORMULA: f64 = 1e-8;

// ---------------------------------------------------------------------------------------------
// Test shapes: support maps only (no exact point distance), so every query takes the general path.

#[derive(Debug)]
struct Ball(f64);
impl SupportMap for Ball {
    fn local_support_point(&self, d: &Vector3) -> Point3 {
        Point3::from(d.normalize() * self.0)
    }
}
impl ConvexShape for Ball {
    fn kind(&self) -> &'static str {
        "test ball"
    }
    fn bounding_radius(&self) -> f64 {
        self.0
    }
}

#[derive(Debug)]
struct Cuboid(Vector3);
impl SupportMap for Cuboid {
    fn local_support_point(&self, d: &Vector3) -> Point3 {
        Point3::new(
            self.0.x.copysign(d.x),
            self.0.y.copysign(d.y),
            self.0.z.copysign(d.z),
        )
    }
}
impl ConvexShape for Cuboid {
    fn kind(&self) -> &'static str {
        "test box"
    }
    fn bounding_radius(&self) -> f64 {
        self.0.norm()
    }
}

#[derive(Debug)]
struct Hull(Vec<Point3>);
impl SupportMap for Hull {
    fn local_support_point(&self, d: &Vector3) -> Point3 {
        *self
            .0
            .iter()
            .max_by(|a, b| a.coords.dot(d).total_cmp(&b.coords.dot(d)))
            .expect("non-empty hull")
    }
}
impl ConvexShape for Hull {
    fn kind(&self) -> &'static str {
        "test hull"
    }
    fn bounding_radius(&self) -> f64 {
        self.0.iter().map(|p| p.coords.norm()).fold(0.0, f64::max)
    }
}

/// A segment along x of half length `0` (a flat, degenerate core such as a capsule's).
#[derive(Debug)]
struct Segment(f64);
impl SupportMap for Segment {
    fn local_support_point(&self, d: &Vector3) -> Point3 {
        Point3::new(self.0.copysign(d.x), 0.0, 0.0)
    }
}
impl ConvexShape for Segment {
    fn kind(&self) -> &'static str {
        "test segment"
    }
    fn bounding_radius(&self) -> f64 {
        self.0
    }
}

#[derive(Debug)]
struct Ellipsoid(Vector3);
impl SupportMap for Ellipsoid {
    fn local_support_point(&self, d: &Vector3) -> Point3 {
        let a2d = self.0.component_mul(&self.0).component_mul(d);
        let ad = self.0.component_mul(d);
        Point3::from(a2d / ad.norm())
    }
}
impl ConvexShape for Ellipsoid {
    fn kind(&self) -> &'static str {
        "test ellipsoid"
    }
    fn bounding_radius(&self) -> f64 {
        self.0.max()
    }
}

fn at(x: f64, y: f64, z: f64) -> Isometry3 {
    Isometry3::translation(x, y, z)
}

fn posed(t: Vector3, axis_angle: Vector3) -> Isometry3 {
    Isometry3::from_parts(
        Translation3::from(t),
        UnitQuaternion::from_scaled_axis(axis_angle),
    )
}

fn general(s1: &dyn ConvexShape, p1: &Isometry3, s2: &dyn ConvexShape, p2: &Isometry3) -> Contact {
    signed_distance(s1, p1, s2, p2, &DistanceSettings::default())
}

fn formula(s1: &dyn ConvexShape, p1: &Isometry3, s2: &dyn ConvexShape, p2: &Isometry3) -> Contact {
    support_formula_distance(s1, p1, s2, p2, &SupportFormulaSettings::default())
}

fn octahedron(r: f64) -> Hull {
    Hull(vec![
        Point3::new(r, 0.0, 0.0),
        Point3::new(-r, 0.0, 0.0),
        Point3::new(0.0, r, 0.0),
        Point3::new(0.0, -r, 0.0),
        Point3::new(0.0, 0.0, r),
        Point3::new(0.0, 0.0, -r),
    ])
}

/// The regular tetrahedron with vertices (1,1,1), (1,−1,−1), (−1,1,−1), (−1,−1,1) scaled by `s`;
/// its faces are at distance s/√3 from the centre.
fn tetrahedron(s: f64) -> Hull {
    Hull(vec![
        Point3::new(s, s, s),
        Point3::new(s, -s, -s),
        Point3::new(-s, s, -s),
        Point3::new(-s, -s, s),
    ])
}

/// Checks the invariants every contact satisfies: finite, unit normal, `dist = ẑᵀ(p1 − p2)`,
/// and the witnesses on the supporting planes of Theorem 5.
fn assert_consistent(
    c: &Contact,
    s1: &dyn ConvexShape,
    p1: &Isometry3,
    s2: &dyn ConvexShape,
    p2: &Isometry3,
) {
    let n = c.normal.into_inner();
    assert!(c.dist.is_finite() && c.point1.coords.iter().all(|x| x.is_finite()));
    assert!((n.norm() - 1.0).abs() < 1e-12, "normal not unit: {n}");
    assert!(
        (n.dot(&(c.point1 - c.point2)) - c.dist).abs() < TOL,
        "dist ≠ ẑᵀ(p1 − p2): {c:?}"
    );
    let h1 = s1.support_function(p1, &(-n));
    let h2 = s2.support_function(p2, &n);
    assert!(
        (-n.dot(&c.point1.coords) - h1).abs() < TOL,
        "point1 off the plane of S1: {c:?}"
    );
    assert!(
        (n.dot(&c.point2.coords) - h2).abs() < TOL,
        "point2 off the plane of S2: {c:?}"
    );
}

fn assert_normal(c: &Contact, expected: Vector3, tol: f64) {
    let e = expected.normalize();
    assert!(
        (c.normal.into_inner() - e).norm() < tol,
        "normal {} ≠ expected {e}",
        c.normal.into_inner()
    );
}

fn assert_close(actual: f64, expected: f64, tol: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tol,
        "{what}: got {actual:.15e}, expected {expected:.15e} (tolerance {tol:e})"
    );
}

/// Signed distance of a world point to a ball's sphere (0 on the surface).
fn on_ball(p: &Point3, centre: &Point3, r: f64) -> f64 {
    (p - centre).norm() - r
}

/// Chebyshev-style surface residual of a point (in the box's local frame) against a box:
/// 0 exactly on the surface, negative inside, positive outside.
fn on_box(p_local: &Point3, h: &Vector3) -> f64 {
    (p_local.coords.abs() - h).max()
}

// ---------------------------------------------------------------------------------------------
// Ball–ball.

#[test]
fn ball_ball_separated_distance_is_centre_distance_minus_radii() {
    let (a, b) = (Ball(1.0), Ball(0.5));
    let (p1, p2) = (at(3.0, 1.0, -2.0), at(0.0, 0.0, 0.0));
    let c = general(&a, &p1, &b, &p2);
    assert_close(c.dist, 14f64.sqrt() - 1.5, TOL, "ρ");
    assert_normal(&c, Vector3::new(3.0, 1.0, -2.0), 1e-7);
    assert_consistent(&c, &a, &p1, &b, &p2);
    assert_close(
        on_ball(&c.point1, &Point3::new(3.0, 1.0, -2.0), 1.0),
        0.0,
        TOL,
        "point1 on S1",
    );
    assert_close(
        on_ball(&c.point2, &Point3::origin(), 0.5),
        0.0,
        TOL,
        "point2 on S2",
    );
}

#[test]
fn ball_ball_touching_gives_zero_with_the_line_of_centres_as_normal() {
    let (a, b) = (Ball(1.0), Ball(2.0));
    let (p1, p2) = (at(0.0, 0.0, 3.0), at(0.0, 0.0, 0.0));
    let c = general(&a, &p1, &b, &p2);
    assert_close(c.dist, 0.0, TOL, "ρ");
    assert_normal(&c, Vector3::z(), 1e-4);
    assert_consistent(&c, &a, &p1, &b, &p2);
}

#[test]
fn ball_ball_penetrating_gives_minus_the_depth() {
    let (a, b) = (Ball(1.0), Ball(2.0));
    let (p1, p2) = (at(0.0, 2.5, 0.0), at(0.0, 0.0, 0.0));
    let c = general(&a, &p1, &b, &p2);
    assert_close(c.dist, -0.5, TOL, "ρ");
    assert_normal(&c, Vector3::y(), 1e-4);
    assert_consistent(&c, &a, &p1, &b, &p2);
    assert_close(
        on_ball(&c.point1, &Point3::new(0.0, 2.5, 0.0), 1.0),
        0.0,
        TOL,
        "point1 on S1",
    );
    assert_close(
        on_ball(&c.point2, &Point3::origin(), 2.0),
        0.0,
        TOL,
        "point2 on S2",
    );
}

#[test]
fn ball_ball_deep_penetration_with_nearly_coincident_centres() {
    let (a, b) = (Ball(1.0), Ball(2.0));
    let (p1, p2) = (at(1e-3, 0.0, 0.0), at(0.0, 0.0, 0.0));
    let c = general(&a, &p1, &b, &p2);
    assert_close(c.dist, 1e-3 - 3.0, TOL, "ρ");
    assert_normal(&c, Vector3::x(), 1e-3);
}

#[test]
fn ball_ball_coincident_centres_give_minus_the_sum_of_radii() {
    let (a, b) = (Ball(1.0), Ball(2.0));
    let p = at(0.3, -0.2, 5.0);
    let c = general(&a, &p, &b, &p);
    assert_close(c.dist, -3.0, TOL, "ρ");
    assert_consistent(&c, &a, &p, &b, &p);
}

#[test]
fn ball_ball_near_touching_distances_are_accurate_on_both_sides() {
    let (a, b) = (Ball(1.0), Ball(1.0));
    let dir = Vector3::new(1.0, 2.0, -0.5).normalize();
    for gap in [
        1e-3, 1e-5, 1e-7, 1e-9, 1e-12, 0.0, -1e-12, -1e-9, -1e-7, -1e-5, -1e-3,
    ] {
        let p1 = Isometry3::translation(0.0, 0.0, 0.0) * Translation3::from(dir * (2.0 + gap));
        let p2 = Isometry3::identity();
        let c = general(&a, &p1, &b, &p2);
        assert_close(c.dist, gap, 1e-9, "ρ near touching");
        assert_normal(&c, dir, 1e-3);
        assert_consistent(&c, &a, &p1, &b, &p2);
    }
}

// ---------------------------------------------------------------------------------------------
// Box–box.

#[test]
fn box_box_face_contact_separated_touching_and_penetrating() {
    let (a, b) = (
        Cuboid(Vector3::new(1.0, 0.5, 0.25)),
        Cuboid(Vector3::new(2.0, 1.0, 1.0)),
    );
    let p2 = Isometry3::identity();
    for (z, expected) in [(1.75, 0.5), (1.25, 0.0), (1.0, -0.25), (0.5, -0.75)] {
        let p1 = at(0.3, 0.2, z);
        let c = general(&a, &p1, &b, &p2);
        assert_close(c.dist, expected, TOL, "ρ face–face");
        assert_normal(&c, Vector3::z(), 1e-9);
        assert_consistent(&c, &a, &p1, &b, &p2);
        assert_close(
            on_box(&(p1.inverse() * c.point1), &a.0),
            0.0,
            TOL,
            "point1 on S1",
        );
        assert_close(on_box(&c.point2, &b.0), 0.0, TOL, "point2 on S2");
    }
}

/// Regression: on a face–face contact the witnesses were a vertex of one face (a support
/// point), which can lie outside the other face. They must be a corresponding pair in the
/// overlap of the two faces (Theorem 5: the contact set is Ŝ1 ∩ Ŝ2 up to the translation
/// ρ·ẑ).
#[test]
fn box_on_box_face_contact_witnesses_lie_in_the_overlap_of_the_two_faces() {
    let (a, b) = (
        Cuboid(Vector3::new(1.0, 0.5, 0.25)),
        Cuboid(Vector3::new(2.0, 1.0, 1.0)),
    );
    let p2 = Isometry3::identity();
    let mut cases = 0;
    // S1 yawed about z and offset so that its bottom face overhangs the top face of S2 by
    // various amounts; separated, touching and penetrating (by less than any overlap, so the
    // depth is along z).
    for yaw in [0.0, 0.3, FRAC_PI_4, 1.2] {
        for (x, y) in [
            (0.3, 0.2),
            (1.6, 0.0),
            (-1.7, 0.9),
            (1.5, -0.8),
            (0.0, 1.05),
        ] {
            for (gap, expected) in [(0.5, 0.5), (1e-9, 1e-9), (0.0, 0.0), (-0.05, -0.05)] {
                let p1 = posed(Vector3::new(x, y, 1.25 + gap), Vector3::z() * yaw);
                let c = general(&a, &p1, &b, &p2);
                assert_close(c.dist, expected, TOL, "ρ face–face");
                assert_normal(&c, Vector3::z(), 1e-9);
                assert_consistent(&c, &a, &p1, &b, &p2);
                assert!(
                    (c.point1 - c.point2 - Vector3::z() * c.dist).norm() < TOL,
                    "point1 − point2 ≠ ρ·ẑ: {c:?}"
                );
                for p in [c.point1, c.point2] {
                    // In the bottom face of S1 (its own frame) and the top face of S2.
                    let in_a = p1.inverse() * Point3::new(p.x, p.y, p1.translation.z - 0.25);
                    assert!(
                        in_a.x.abs() <= 1.0 + TOL && in_a.y.abs() <= 0.5 + TOL,
                        "witness {p} outside the face of S1 (yaw {yaw}, at {x}, {y}): {c:?}"
                    );
                    assert!(
                        p.x.abs() <= 2.0 + TOL && p.y.abs() <= 1.0 + TOL,
                        "witness {p} outside the face of S2 (yaw {yaw}, at {x}, {y}): {c:?}"
                    );
                }
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 80);
}

#[test]
fn box_box_edge_to_face_rotated_by_45_degrees() {
    // S1 rotated 45° about x: its lowest edge is √2·0.5 below its centre.
    let (a, b) = (
        Cuboid(Vector3::new(1.0, 0.5, 0.5)),
        Cuboid(Vector3::new(2.0, 2.0, 1.0)),
    );
    let p2 = Isometry3::identity();
    let drop = 0.5 * 2f64.sqrt();
    for gap in [0.3, 0.0, -0.1] {
        let p1 = posed(
            Vector3::new(0.0, 0.0, 1.0 + drop + gap),
            Vector3::x() * FRAC_PI_4,
        );
        let c = general(&a, &p1, &b, &p2);
        assert_close(c.dist, gap, TOL, "ρ edge–face");
        assert_normal(&c, Vector3::z(), 1e-9);
        assert_consistent(&c, &a, &p1, &b, &p2);
    }
}

#[test]
fn box_box_edge_to_edge_crossed() {
    // Two unit cubes rotated 45° about perpendicular axes, one above the other: their edges
    // cross; the edge of S1 is √2 below its centre, that of S2 √2 above its centre.
    let cube = Cuboid(Vector3::new(1.0, 1.0, 1.0));
    let p2 = posed(Vector3::zeros(), Vector3::y() * FRAC_PI_4);
    for gap in [0.5, 0.0, -0.05] {
        let p1 = posed(
            Vector3::new(0.0, 0.0, 2.0 * 2f64.sqrt() + gap),
            Vector3::x() * FRAC_PI_4,
        );
        let c = general(&cube, &p1, &cube, &p2);
        assert_close(c.dist, gap, TOL, "ρ edge–edge");
        assert_normal(&c, Vector3::z(), 1e-7);
        assert_consistent(&c, &cube, &p1, &cube, &p2);
    }
}

#[test]
fn box_box_penetration_depth_is_the_smallest_overlap() {
    let (a, b) = (
        Cuboid(Vector3::new(1.0, 1.0, 1.0)),
        Cuboid(Vector3::new(1.0, 1.0, 1.0)),
    );
    // Overlaps along x, y, z: 2 − 1.5 = 0.5, 2 − 1.9 = 0.1, 2 − 0.2 = 1.8.
    let p1 = at(1.5, -1.9, 0.2);
    let c = general(&a, &p1, &b, &Isometry3::identity());
    assert_close(c.dist, -0.1, TOL, "ρ");
    assert_normal(&c, -Vector3::y(), 1e-9);
    assert_consistent(&c, &a, &p1, &b, &Isometry3::identity());
}

#[test]
fn identical_coincident_boxes_penetrate_by_twice_the_smallest_half_extent() {
    let a = Cuboid(Vector3::new(1.0, 0.3, 2.0));
    let p = posed(Vector3::new(4.0, -1.0, 2.0), Vector3::new(0.3, 0.2, -0.1));
    let c = general(&a, &p, &a, &p);
    assert_close(c.dist, -0.6, TOL, "ρ");
    let local_normal = p.rotation.inverse() * c.normal.into_inner();
    assert!(
        (local_normal.y.abs() - 1.0).abs() < 1e-9,
        "normal along the thin axis: {local_normal}"
    );
}

// ---------------------------------------------------------------------------------------------
// Ball–box: faces, edges, corners, centre inside.

fn ball_box_case(centre: Vector3, r: f64, expected: f64, expected_normal: Option<Vector3>) {
    let h = Vector3::new(1.0, 2.0, 3.0);
    let (ball, cuboid) = (Ball(r), Cuboid(h));
    let box_pose = posed(Vector3::new(0.5, -1.0, 2.0), Vector3::new(0.2, -0.4, 0.7));
    let ball_pose = box_pose * Translation3::from(centre);
    let c = general(&ball, &ball_pose, &cuboid, &box_pose);
    assert_close(c.dist, expected, TOL, &format!("ρ for centre {centre}"));
    assert_consistent(&c, &ball, &ball_pose, &cuboid, &box_pose);
    assert_close(
        on_ball(&c.point1, &Point3::from(ball_pose.translation.vector), r),
        0.0,
        TOL,
        "point1 on the ball",
    );
    assert_close(
        on_box(&(box_pose.inverse() * c.point2), &h),
        0.0,
        TOL,
        "point2 on the box",
    );
    if let Some(n) = expected_normal {
        // On the rounded edges and corners of box − ball the normal is known to about
        // √(2 · tolerance / curvature radius) ≈ 1e-4 (GJK stops on the distance bracket).
        assert_normal(&c, box_pose.rotation * n, 1e-4);
    }
}

#[test]
fn ball_box_faces() {
    ball_box_case(Vector3::new(1.5, 0.3, -0.2), 0.25, 0.25, Some(Vector3::x()));
    ball_box_case(Vector3::new(0.2, -2.5, 1.0), 0.5, 0.0, Some(-Vector3::y()));
    ball_box_case(Vector3::new(0.2, 0.1, 3.2), 0.5, -0.3, Some(Vector3::z()));
}

#[test]
fn ball_box_edges() {
    let d = 0.3 / 2f64.sqrt();
    ball_box_case(
        Vector3::new(1.0 + d, 2.0 + d, 0.5),
        0.1,
        0.2,
        Some(Vector3::new(1.0, 1.0, 0.0)),
    );
    ball_box_case(
        Vector3::new(-1.0 - d, 0.4, -3.0 - d),
        0.3,
        0.0,
        Some(Vector3::new(-1.0, 0.0, -1.0)),
    );
    ball_box_case(
        Vector3::new(-1.0 - d, 0.4, -3.0 - d),
        0.5,
        -0.2,
        Some(Vector3::new(-1.0, 0.0, -1.0)),
    );
}

#[test]
fn ball_box_corners() {
    let d = 0.6 / 3f64.sqrt();
    let corner = Vector3::new(1.0, -2.0, 3.0);
    let out = Vector3::new(1.0, -1.0, 1.0);
    ball_box_case(corner + out * d, 0.2, 0.4, Some(out));
    ball_box_case(corner + out * d, 0.6, 0.0, Some(out));
    ball_box_case(corner + out * d, 0.9, -0.3, Some(out));
}

#[test]
fn ball_box_centre_inside_depth_is_distance_to_nearest_face_plus_radius() {
    // Nearest face: +x at distance 0.2.
    ball_box_case(
        Vector3::new(0.8, 0.5, -1.0),
        0.25,
        -0.45,
        Some(Vector3::x()),
    );
    // Centre at the box centre: nearest faces ±x at distance 1.
    ball_box_case(Vector3::zeros(), 0.5, -1.5, None);
}

// ---------------------------------------------------------------------------------------------
// Polytope–polytope.

#[test]
fn tetrahedron_above_octahedron_vertex_to_vertex_separated_touching_penetrating() {
    // S1: octahedron of radius 1 with a vertex pointing down; S2: octahedron of radius 2.
    let (a, b) = (octahedron(1.0), octahedron(2.0));
    let p2 = Isometry3::identity();
    for gap in [1.0, 0.0, -0.5] {
        let p1 = at(0.0, 0.0, 3.0 + gap);
        let c = general(&a, &p1, &b, &p2);
        // S2 − S1 is the octahedron |x| + |y| + |z| ≤ 3 centred at (0, 0, −3 − gap): the origin
        // is at `gap` from its vertex when outside, and at −gap/√3 from its faces when inside.
        let expected = if gap >= 0.0 { gap } else { gap / 3f64.sqrt() };
        assert_close(c.dist, expected, TOL, "ρ octahedron–octahedron");
        assert_consistent(&c, &a, &p1, &b, &p2);
    }
}

#[test]
fn tetrahedra_face_to_face_separated_touching_penetrating() {
    // S2: regular tetrahedron (faces at s/√3 = 1/√3 for s = 1); S1: the same tetrahedron
    // inverted (point reflection), placed so that one of its faces is parallel to, and faces,
    // the face of S2 whose outward normal is −(1, 1, 1)/√3.
    let s2 = tetrahedron(1.0);
    let s1 = Hull(
        tetrahedron(1.0)
            .0
            .iter()
            .map(|p| Point3::from(-p.coords))
            .collect(),
    );
    let n = -Vector3::new(1.0, 1.0, 1.0).normalize();
    let face = 1.0 / 3f64.sqrt();
    for gap in [0.7, 0.0, -0.1] {
        let p1 = Isometry3::from_parts(
            Translation3::from(n * (2.0 * face + gap)),
            UnitQuaternion::identity(),
        );
        let c = general(&s1, &p1, &s2, &Isometry3::identity());
        assert_close(c.dist, gap, TOL, "ρ tetrahedron face–face");
        assert_normal(&c, n, 1e-9);
        assert_consistent(&c, &s1, &p1, &s2, &Isometry3::identity());
    }
}

#[test]
fn polytope_pair_agrees_with_the_support_formula() {
    let s1 = Hull(vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.1, 0.0),
        Point3::new(0.2, 1.3, 0.1),
        Point3::new(0.1, 0.2, 0.9),
        Point3::new(0.7, 0.8, 0.6),
    ]);
    let s2 = tetrahedron(0.8);
    for (t, axis_angle) in [
        (Vector3::new(1.8, 0.4, 0.2), Vector3::new(0.3, 1.0, -0.2)),
        (Vector3::new(0.3, 0.2, 0.1), Vector3::new(-0.5, 0.1, 0.9)),
        (
            Vector3::new(0.9, 0.4, -0.6),
            Vector3::new(PI / 3.0, 0.0, 0.0),
        ),
    ] {
        let p1 = posed(t, axis_angle);
        let p2 = Isometry3::identity();
        let g = general(&s1, &p1, &s2, &p2);
        let f = formula(&s1, &p1, &s2, &p2);
        assert_close(g.dist, f.dist, TOL_FORMULA, "general vs formula");
        assert_consistent(&g, &s1, &p1, &s2, &p2);
    }
}

// ---------------------------------------------------------------------------------------------
// Curved and degenerate shapes, rounding, invariance, settings.

#[test]
fn ellipsoid_against_box_agrees_with_the_support_formula_in_all_regimes() {
    let e = Ellipsoid(Vector3::new(1.5, 0.7, 0.4));
    let b = Cuboid(Vector3::new(0.6, 0.9, 0.3));
    let p2 = posed(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.0, 0.0, 0.5));
    for t in [
        Vector3::new(2.5, 0.3, 0.2),
        Vector3::new(1.9, 0.3, 0.2),
        Vector3::new(1.2, 0.1, 0.5),
        Vector3::new(0.1, 0.1, 0.1),
    ] {
        let p1 = posed(t, Vector3::new(0.4, -0.3, 0.2));
        let g = general(&e, &p1, &b, &p2);
        let f = formula(&e, &p1, &b, &p2);
        assert_close(
            g.dist,
            f.dist,
            TOL_FORMULA,
            &format!("general vs formula at {t}"),
        );
        assert!((g.normal.into_inner() - f.normal.into_inner()).norm() < 1e-4);
        assert_consistent(&g, &e, &p1, &b, &p2);
    }
}

#[test]
fn support_formula_reproduces_the_analytic_ball_and_box_cases() {
    let (a, b) = (Ball(1.0), Cuboid(Vector3::new(1.0, 2.0, 3.0)));
    for (x, expected) in [(2.5, 0.5), (2.0, 0.0), (1.5, -0.5), (0.0, -2.0)] {
        let p1 = at(x, 0.2, -0.3);
        let c = formula(&a, &p1, &b, &Isometry3::identity());
        assert_close(c.dist, expected, TOL_FORMULA, "formula ball–box face");
        if x > 0.0 {
            // (At x = 0 the faces ±x are equally near and either normal is right.)
            assert_normal(&c, Vector3::x(), 1e-6);
        }
    }
    let (a, b) = (Ball(0.5), Ball(1.0));
    let c = formula(&a, &at(1.0, 1.0, 1.0), &b, &Isometry3::identity());
    assert_close(c.dist, 3f64.sqrt() - 1.5, TOL_FORMULA, "formula ball–ball");
}

#[test]
fn flat_cores_such_as_segments_are_handled() {
    // Two crossed segments 1 apart: a degenerate Minkowski difference (a flat square).
    let (a, b) = (Segment(1.0), Segment(2.0));
    let p1 = posed(Vector3::new(0.0, 0.0, 1.0), Vector3::z() * FRAC_PI_2);
    let c = general(&a, &p1, &b, &Isometry3::identity());
    assert_close(c.dist, 1.0, TOL, "ρ segment–segment");
    assert_normal(&c, Vector3::z(), 1e-9);
    // Crossing exactly: touching, ρ = 0, for any normal orthogonal to both segments.
    let p1 = posed(Vector3::zeros(), Vector3::z() * FRAC_PI_2);
    let c = general(&a, &p1, &b, &Isometry3::identity());
    assert_close(c.dist, 0.0, TOL, "ρ of crossing segments");
    // Capsules (segment cores rounded by 0.25 and 0.5): eq. (10).
    let p1 = posed(Vector3::new(0.0, 0.0, 0.5), Vector3::z() * FRAC_PI_2);
    let c = signed_distance_rounded(
        &a,
        &p1,
        0.25,
        &b,
        &Isometry3::identity(),
        0.5,
        &DistanceSettings::default(),
    );
    assert_close(c.dist, -0.25, TOL, "ρ capsule–capsule");
    assert_close(c.point1.z, 0.25, TOL, "capsule witness 1");
    assert_close(c.point2.z, 0.5, TOL, "capsule witness 2");
}

#[test]
fn point_like_and_identical_shapes_never_give_nan() {
    let tiny = Ball(1e-9);
    let big = Ball(1.0);
    let p = at(0.2, 0.1, 0.0);
    let c = general(&tiny, &p, &big, &Isometry3::identity());
    assert_close(
        c.dist,
        5f64.sqrt() / 10.0 - 1.0 - 1e-9,
        TOL,
        "ρ tiny ball inside",
    );
    let c = general(&big, &Isometry3::identity(), &big, &Isometry3::identity());
    assert_close(c.dist, -2.0, TOL, "ρ identical balls");
    let h = tetrahedron(1.0);
    let c = general(&h, &p, &h, &p);
    assert!(c.dist.is_finite() && c.dist < 0.0);
    // T − T for the regular tetrahedron of edge 2√2: the depth is its minimal width, the
    // distance between opposite edges, edge/√2 = 2.
    assert_close(c.dist, -2.0, TOL, "ρ identical tetrahedra");
}

#[test]
fn rounding_rule_subtracts_the_radii_and_moves_the_witnesses_along_the_normal() {
    let (a, b) = (
        Cuboid(Vector3::new(1.0, 1.0, 1.0)),
        Ellipsoid(Vector3::new(1.0, 2.0, 0.5)),
    );
    let p1 = posed(Vector3::new(3.0, 0.5, 0.2), Vector3::new(0.1, 0.2, 0.3));
    let p2 = Isometry3::identity();
    let core = general(&a, &p1, &b, &p2);
    let rounded = round_contact(&core, 0.3, 0.2);
    // Independently: the rounded shapes as support maps of their own (a Minkowski sum with a
    // ball adds r d/|d| to the support point), their distance by the general path.
    #[derive(Debug)]
    struct Grown<'a>(&'a dyn ConvexShape, f64);
    impl SupportMap for Grown<'_> {
        fn local_support_point(&self, d: &Vector3) -> Point3 {
            self.0.local_support_point(d) + d.normalize() * self.1
        }
    }
    impl ConvexShape for Grown<'_> {
        fn kind(&self) -> &'static str {
            "test grown shape"
        }
        fn bounding_radius(&self) -> f64 {
            self.0.bounding_radius() + self.1
        }
    }
    let direct = general(&Grown(&a, 0.3), &p1, &Grown(&b, 0.2), &p2);
    assert_close(rounded.dist, direct.dist, 1e-9, "ρ(S1^r1, S2^r2)");
    assert!((rounded.normal.into_inner() - direct.normal.into_inner()).norm() < 1e-6);
    // The ellipsoid rounded is strictly convex: its witness is unique.
    assert!(
        (rounded.point2 - direct.point2).norm() < 1e-6,
        "{rounded:?} vs {direct:?}"
    );
    // The rounded witness on S1 lies on S1 ⊕ B(r1): at distance r1 from the core's witness
    // point, which is on S1.
    assert_close(
        (rounded.point1 - core.point1).norm(),
        0.3,
        1e-12,
        "|p1 − p1_core|",
    );
    assert_close(
        (rounded.point2 - core.point2).norm(),
        0.2,
        1e-12,
        "|p2 − p2_core|",
    );
    let n = rounded.normal.into_inner();
    assert_close(
        n.dot(&(rounded.point1 - rounded.point2)),
        rounded.dist,
        1e-12,
        "dist = ẑᵀ(p1 − p2)",
    );
}

#[test]
fn rounded_ball_core_matches_the_larger_ball() {
    // A ball of radius 1 is the point {0} rounded by 1; compare with Ball(0.6) rounded by 0.4.
    let (small, big) = (Ball(0.6), Ball(1.0));
    let b = Cuboid(Vector3::new(1.0, 2.0, 0.5));
    let p1 = at(1.3, 0.4, 0.2);
    let direct = general(&big, &p1, &b, &Isometry3::identity());
    let rounded = signed_distance_rounded(
        &small,
        &p1,
        0.4,
        &b,
        &Isometry3::identity(),
        0.0,
        &DistanceSettings::default(),
    );
    assert_close(rounded.dist, direct.dist, TOL, "ρ(S^0.4) = ρ(bigger ball)");
}

#[test]
fn result_is_invariant_under_a_common_rigid_motion_far_from_the_origin() {
    let (a, b) = (Ellipsoid(Vector3::new(1.0, 0.5, 0.3)), tetrahedron(0.9));
    let p1 = posed(Vector3::new(0.9, 0.3, 0.1), Vector3::new(0.2, 0.5, -0.4));
    let p2 = posed(Vector3::new(-0.2, 0.1, 0.0), Vector3::new(-0.6, 0.1, 0.3));
    let motion = posed(Vector3::new(1e3, -2e3, 5e2), Vector3::new(1.0, -2.0, 0.5));
    let c = general(&a, &p1, &b, &p2);
    let m = general(&a, &(motion * p1), &b, &(motion * p2));
    assert_close(m.dist, c.dist, TOL, "ρ after a rigid motion");
    assert!((m.normal.into_inner() - motion.rotation * c.normal.into_inner()).norm() < 1e-5);
}

#[test]
fn scale_of_a_pair_is_the_sum_of_bounding_radii() {
    assert_close(pair_scale(&Ball(1.0), &Ball(2.5)), 3.5, 0.0, "scale");
}

#[test]
fn settings_reject_non_positive_or_non_finite_tolerances_and_zero_caps() {
    assert!(DistanceSettings::new(1e-10, 1e-3, 100, 100).is_ok());
    for bad in [0.0, -1e-9, f64::NAN, f64::INFINITY, 0.5] {
        assert!(matches!(
            DistanceSettings::new(bad, 1e-3, 100, 100),
            Err(DistanceSettingsError::OutOfRange {
                field: "rel_tolerance",
                ..
            })
        ));
    }
    assert!(matches!(
        DistanceSettings::new(1e-3, 1e-4, 100, 100),
        Err(DistanceSettingsError::OutOfRange {
            field: "epa_margin",
            ..
        })
    ));
    assert!(matches!(
        DistanceSettings::new(1e-10, 1e-3, 0, 100),
        Err(DistanceSettingsError::ZeroIterations {
            field: "max_gjk_iterations"
        })
    ));
    assert!(matches!(
        DistanceSettings::new(1e-10, 1e-3, 100, 0),
        Err(DistanceSettingsError::ZeroIterations {
            field: "max_epa_iterations"
        })
    ));
}

#[test]
fn signed_distance_scales_with_the_length_unit_from_millimetres_to_kilometres() {
    let base = general(
        &Ellipsoid(Vector3::new(1.0, 0.5, 0.3)),
        &posed(Vector3::new(0.9, 0.2, 0.1), Vector3::new(0.2, 0.5, -0.4)),
        &Cuboid(Vector3::new(0.4, 0.6, 0.2)),
        &Isometry3::identity(),
    );
    let deep = general(
        &Ellipsoid(Vector3::new(1.0, 0.5, 0.3)),
        &posed(Vector3::new(0.3, 0.1, 0.0), Vector3::new(0.2, 0.5, -0.4)),
        &Cuboid(Vector3::new(0.4, 0.6, 0.2)),
        &Isometry3::identity(),
    );
    for unit in [1e-3, 1e3] {
        for (reference, t) in [
            (base, Vector3::new(0.9, 0.2, 0.1)),
            (deep, Vector3::new(0.3, 0.1, 0.0)),
        ] {
            let c = general(
                &Ellipsoid(Vector3::new(1.0, 0.5, 0.3) * unit),
                &posed(t * unit, Vector3::new(0.2, 0.5, -0.4)),
                &Cuboid(Vector3::new(0.4, 0.6, 0.2) * unit),
                &Isometry3::identity(),
            );
            assert_close(
                c.dist / unit,
                reference.dist,
                TOL,
                &format!("ρ in units of {unit}"),
            );
        }
    }
}

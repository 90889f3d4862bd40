//! Specifications of the convex primitives, objects and the exact ball fast path
//! (eq. 10 and 12 of the paper, Section 3.1), with closed-form answers.
//!
//! Tolerances: closed-form cases agree to `EXACT` (1e-12 of the shape size); the exact point
//! distance agrees with an independent brute force (dense sampling of the boundary refined by
//! a pattern search) to `BRUTE` (1e-7 of the shape size); witness certificates hold to
//! `CERT` (1e-9 of the shape size). All random cases come from seeded ChaCha8 generators.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_6, PI, TAU};
use std::sync::Arc;

use grasplan::geometry::paper_objects::{
    bottle, bottle_ellipsoid, bottle_hexahedron, bulb, bulb_cone, BOTTLE_A, BOTTLE_B,
    BOTTLE_HEXAHEDRON, BOTTLE_R0, BULB_ALPHA0, BULB_H0, BULB_R0,
};
use grasplan::geometry::query::{ball_ball, ball_vs_shape, point_signed_distance_by_support};
use grasplan::geometry::{
    Ball, CappedEllipsoid, Capsule, Contact, ConvexPolytope, ConvexShape, Cuboid, Cylinder,
    Ellipsoid, Frustum, GeometryError, Isometry3, MinkowskiSum, Object, Part, Point3,
    PointProjection, Rounded, SupportMap, Transformed, Vector3,
};
use nalgebra::{Translation3, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Closed-form cases, relative to the shape size.
const EXACT: f64 = 1e-12;
/// Exact distance against the brute force, relative to the shape size.
const BRUTE: f64 = 1e-7;
/// Witness certificates (point on the supporting plane of its normal), relative to size.
const CERT: f64 = 1e-9;
/// Random query points per primitive in the brute-force comparisons.
const RANDOM_POINTS: usize = 3000;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(close(a, b, tol), "{what}: {a} vs {b} (tol {tol:e})");
}

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn random_unit(rng: &mut ChaCha8Rng) -> Vector3 {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

fn random_point(rng: &mut ChaCha8Rng, half: f64) -> Point3 {
    Point3::new(
        rng.random_range(-half..half),
        rng.random_range(-half..half),
        rng.random_range(-half..half),
    )
}

fn random_pose(rng: &mut ChaCha8Rng) -> Isometry3 {
    let axis = random_unit(rng);
    let angle = rng.random_range(-PI..PI);
    Isometry3::from_parts(
        Translation3::from(random_point(rng, 5.0).coords),
        UnitQuaternion::from_scaled_axis(axis * angle),
    )
}

/// The witness certificate of a point projection: `q − point = dist · normal` with a unit
/// normal, and `point` on the supporting plane of `normal` (p_S(normal) = normalᵀpoint). It
/// proves that `dist` is a lower bound of the true signed distance (Theorem 3).
fn assert_certificate(shape: &dyn ConvexShape, q: &Point3, p: &PointProjection, scale: f64) {
    let tol = CERT * scale.max(q.coords.norm());
    assert_close(p.normal.norm(), 1.0, 1e-12, "unit normal");
    let residual = (q - p.point) - p.normal.into_inner() * p.dist;
    assert!(
        residual.norm() <= tol,
        "{}: q − point ≠ dist·normal at q = {q:?}: {p:?}",
        shape.kind()
    );
    let support = shape.local_support_function(&p.normal);
    assert_close(
        support,
        p.normal.dot(&p.point.coords),
        tol,
        &format!(
            "{}: point on the supporting plane of its normal at q = {q:?}",
            shape.kind()
        ),
    );
}

/// A smooth piece of a boundary, parametrised over [0, 1]², optionally periodic in u; or a
/// flat disc, whose closest point is the clamped projection (no chart needed).
struct Patch {
    f: Box<dyn Fn(f64, f64) -> Point3>,
    periodic_u: bool,
    disc: Option<(f64, f64)>,
}

fn patch(periodic_u: bool, f: impl Fn(f64, f64) -> Point3 + 'static) -> Patch {
    Patch {
        f: Box::new(f),
        periodic_u,
        disc: None,
    }
}

/// The unsigned distance from `q` to the union of the patches: a 32 × 32 grid on each, the
/// best three grid points of each patch refined by a pattern search down to steps of 1e-13.
fn brute_boundary_distance(patches: &[Patch], q: &Point3) -> f64 {
    const GRID: usize = 32;
    let mut best = f64::INFINITY;
    for p in patches {
        if let Some((radius, z)) = p.disc {
            let rho = q.x.hypot(q.y);
            let k = if rho > radius { radius / rho } else { 1.0 };
            let c = Point3::new(k * q.x, k * q.y, z);
            best = best.min((c - q).norm_squared());
            continue;
        }
        let d2 = |u: f64, v: f64| ((p.f)(u, v) - q).norm_squared();
        let mut tops = [(f64::INFINITY, 0.0, 0.0); 3];
        for i in 0..=GRID {
            for j in 0..=GRID {
                let (u, v) = (i as f64 / GRID as f64, j as f64 / GRID as f64);
                let val = d2(u, v);
                if val < tops[2].0 {
                    tops[2] = (val, u, v);
                    tops.sort_by(|a, b| a.0.total_cmp(&b.0));
                }
            }
        }
        // On a surface of revolution about z (periodic in u), the closest point lies in the
        // meridian plane of q: also start from the best point of a dense scan of that meridian,
        // where the u-chart is degenerate near the axis.
        let mut starts = tops.to_vec();
        if p.periodic_u {
            let uq = (q.y.atan2(q.x) / TAU).rem_euclid(1.0);
            let mut m = (f64::INFINITY, uq, 0.0);
            for j in 0..=4096 {
                let v = j as f64 / 4096.0;
                let val = d2(uq, v);
                if val < m.0 {
                    m = (val, uq, v);
                }
            }
            starts.push(m);
        }
        for &(mut val, mut u, mut v) in &starts {
            let mut step = 1.0 / GRID as f64;
            let mut moves = 0;
            while step > 1e-13 {
                let mut moved = false;
                for k in 0..8 {
                    let a = TAU * k as f64 / 8.0;
                    let mut nu = u + step * a.cos();
                    let nv = (v + step * a.sin()).clamp(0.0, 1.0);
                    nu = if p.periodic_u {
                        nu.rem_euclid(1.0)
                    } else {
                        nu.clamp(0.0, 1.0)
                    };
                    let nval = d2(nu, nv);
                    if nval < val {
                        (val, u, v) = (nval, nu, nv);
                        moved = true;
                    }
                }
                moves += 1;
                // Halve after a round without progress, or after many moves at one step
                // (a long slide at a tiny step would take forever).
                if !moved || moves > 16 {
                    step *= 0.5;
                    moves = 0;
                }
            }
            best = best.min(val);
        }
    }
    best.sqrt()
}

/// A horizontal disc of the given radius at height z.
fn disc(radius: f64, z: f64) -> Patch {
    Patch {
        f: Box::new(|_, _| Point3::origin()),
        periodic_u: false,
        disc: Some((radius, z)),
    }
}

/// The ellipsoid surface twice, with the poles of the latitude–longitude chart along z and
/// along x, so that every point is regular in one of the charts.
fn ellipsoid_patches(e: Vector3) -> Vec<Patch> {
    vec![
        patch(true, move |u, v| {
            let (t, f) = (TAU * u, PI * (v - 0.5));
            Point3::new(
                e.x * f.cos() * t.cos(),
                e.y * f.cos() * t.sin(),
                e.z * f.sin(),
            )
        }),
        patch(true, move |u, v| {
            let (t, f) = (TAU * u, PI * (v - 0.5));
            Point3::new(
                e.x * f.sin(),
                e.y * f.cos() * t.cos(),
                e.z * f.cos() * t.sin(),
            )
        }),
    ]
}

fn cuboid_patches(h: Vector3) -> Vec<Patch> {
    let mut out = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            out.push(patch(false, move |u, v| {
                let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
                let mut p = Point3::origin();
                p[axis] = sign * h[axis];
                p[i] = h[i] * (2.0 * u - 1.0);
                p[j] = h[j] * (2.0 * v - 1.0);
                p
            }));
        }
    }
    out
}

fn revolution_side(rb: f64, zb: f64, rt: f64, zt: f64) -> Patch {
    patch(true, move |u, v| {
        let t = TAU * u;
        let (r, z) = (rb + (rt - rb) * v, zb + (zt - zb) * v);
        Point3::new(r * t.cos(), r * t.sin(), z)
    })
}

fn frustum_patches(rb: f64, zb: f64, rt: f64, zt: f64) -> Vec<Patch> {
    let mut out = vec![revolution_side(rb, zb, rt, zt)];
    if rb > 0.0 {
        out.push(disc(rb, zb));
    }
    if rt > 0.0 {
        out.push(disc(rt, zt));
    }
    out
}

fn capped_ellipsoid_patches(c: &CappedEllipsoid) -> Vec<Patch> {
    let (a, b) = (c.a(), c.b());
    let (g_lo, g_hi) = ((c.z_lo() / b).asin(), (c.z_hi() / b).asin());
    vec![
        patch(true, move |u, v| {
            let (t, g) = (TAU * u, g_lo + (g_hi - g_lo) * v);
            Point3::new(a * g.cos() * t.cos(), a * g.cos() * t.sin(), b * g.sin())
        }),
        disc(c.cap_radius_lo(), c.z_lo()),
        disc(c.cap_radius_hi(), c.z_hi()),
    ]
}

fn quad(a: Point3, b: Point3, c: Point3, d: Point3) -> Patch {
    patch(false, move |u, v| {
        Point3::from(
            a.coords * ((1.0 - u) * (1.0 - v))
                + b.coords * (u * (1.0 - v))
                + c.coords * (u * v)
                + d.coords * ((1.0 - u) * v),
        )
    })
}

fn hexahedron_patches() -> Vec<Patch> {
    let v: Vec<Point3> = BOTTLE_HEXAHEDRON
        .iter()
        .map(|p| Point3::new(p[0], p[1], p[2]))
        .collect();
    // v1..v4 at z = −12, v5..v8 at z = −50, in the paper's order.
    [
        [0, 1, 2, 3],
        [4, 5, 6, 7],
        [0, 1, 5, 4],
        [1, 2, 6, 5],
        [2, 3, 7, 6],
        [3, 0, 4, 7],
    ]
    .iter()
    .map(|f| quad(v[f[0]], v[f[1]], v[f[2]], v[f[3]]))
    .collect()
}

/// The exact signed distance of `shape` against the brute force of its boundary patches, on
/// seeded random points in its bounding box grown by 1.3, plus points near the surface:
/// |dist| agrees to `BRUTE`; the witness certificate holds; the support-function search never
/// beats it (its value is a lower bound of the true signed distance).
fn check_against_brute_force(shape: &dyn ConvexShape, patches: &[Patch], seed: u64) {
    let scale = shape.bounding_radius();
    // The box around the shape from its support function.
    let axes = [Vector3::x(), Vector3::y(), Vector3::z()];
    let centre = Vector3::from_fn(|i, _| {
        0.5 * (shape.local_support_function(&axes[i]) - shape.local_support_function(&-axes[i]))
    });
    let half = (0..3)
        .map(|i| {
            0.5 * (shape.local_support_function(&axes[i]) + shape.local_support_function(&-axes[i]))
        })
        .fold(0.0, f64::max);
    let mut rng = rng(seed);
    let (mut inside, mut outside) = (0, 0);
    for i in 0..RANDOM_POINTS {
        let q = if i % 3 == 2 {
            // Near the surface: a boundary point pushed a little in or out.
            let z = random_unit(&mut rng);
            let s = shape.local_support_point(&z);
            s + random_unit(&mut rng) * rng.random_range(0.0..0.05 * scale)
        } else {
            random_point(&mut rng, 1.3 * half) + centre
        };
        let p = shape
            .local_point_signed_distance(&q)
            .expect("primitives have an exact point distance");
        if p.dist < 0.0 {
            inside += 1;
        } else {
            outside += 1;
        }
        assert_certificate(shape, &q, &p, scale);
        let brute = brute_boundary_distance(patches, &q);
        assert!(
            close(p.dist.abs(), brute, BRUTE * scale),
            "{}: |dist| {} vs brute force {} at q = {q:?} ({p:?})",
            shape.kind(),
            p.dist.abs(),
            brute
        );
        let lower = point_signed_distance_by_support(shape, &q).dist;
        assert!(
            p.dist >= lower - CERT * scale,
            "{}: the support search found {lower} > exact {} at q = {q:?}",
            shape.kind(),
            p.dist
        );
    }
    assert!(
        inside > RANDOM_POINTS / 20 && outside > RANDOM_POINTS / 20,
        "{inside} in, {outside} out"
    );
}

// ---------------------------------------------------------------------------------------
// Exact point distance against brute force, per primitive.

#[test]
fn ball_point_distance_matches_brute_force() {
    let s = Ball::new(1.7).unwrap();
    check_against_brute_force(&s, &ellipsoid_patches(Vector3::repeat(1.7)), 1);
}

#[test]
fn ellipsoid_point_distance_matches_brute_force_inside_and_out() {
    let e = Vector3::new(3.0, 2.0, 1.0);
    check_against_brute_force(&Ellipsoid::new(e).unwrap(), &ellipsoid_patches(e), 2);
    // A flat, unsorted one: the smallest axis in the middle.
    let e = Vector3::new(1.5, 0.2, 4.0);
    check_against_brute_force(&Ellipsoid::new(e).unwrap(), &ellipsoid_patches(e), 3);
}

#[test]
fn cuboid_point_distance_matches_brute_force() {
    let h = Vector3::new(1.0, 2.0, 0.5);
    check_against_brute_force(&Cuboid::new(h).unwrap(), &cuboid_patches(h), 4);
}

#[test]
fn cylinder_point_distance_matches_brute_force() {
    let (r, h) = (1.2, 2.5);
    let p = frustum_patches(r, -h, r, h);
    check_against_brute_force(&Cylinder::new(r, h).unwrap(), &p, 5);
}

#[test]
fn capsule_point_distance_matches_brute_force() {
    // The boundary is the core segment's offset: |dist| = |d(q, segment) − r|, the segment
    // distance found by a dense 1D sampling refined by bisection-style shrinking.
    let (r, h) = (0.8, 1.5);
    let s = Capsule::new(r, h).unwrap();
    let mut rng = rng(6);
    for _ in 0..RANDOM_POINTS {
        let q = random_point(&mut rng, 1.3 * (h + r));
        let p = s.local_point_signed_distance(&q).unwrap();
        assert_certificate(&s, &q, &p, h + r);
        let seg = |t: f64| (q - Point3::new(0.0, 0.0, t)).norm();
        let (mut t, mut step) = (0.0, h);
        for _ in 0..200 {
            let cands = [t - step, t, t + step].map(|c: f64| c.clamp(-h, h));
            t = cands
                .into_iter()
                .min_by(|a, b| seg(*a).total_cmp(&seg(*b)))
                .unwrap();
            step *= 0.7;
        }
        assert_close(p.dist.abs(), (seg(t) - r).abs(), BRUTE, "capsule");
        assert!(p.dist >= point_signed_distance_by_support(&s, &q).dist - CERT);
    }
}

#[test]
fn frustum_point_distance_matches_brute_force_for_the_bulb_cone_and_a_cone() {
    let c = bulb_cone();
    let p = frustum_patches(c.radius_bottom(), c.z_bottom(), c.radius_top(), c.z_top());
    check_against_brute_force(&c, &p, 7);
    // A cone with its apex on top.
    let c = Frustum::new(3.0, -1.0, 0.0, 4.0).unwrap();
    check_against_brute_force(&c, &frustum_patches(3.0, -1.0, 0.0, 4.0), 8);
}

#[test]
fn capped_ellipsoid_point_distance_matches_brute_force_for_the_bottle_and_an_oblate_one() {
    let e = bottle_ellipsoid();
    check_against_brute_force(&e, &capped_ellipsoid_patches(&e), 9);
    // Oblate (a > b), cut asymmetrically, one cut through the pole region.
    let e = CappedEllipsoid::new(5.0, 2.0, -1.9, 0.5).unwrap();
    check_against_brute_force(&e, &capped_ellipsoid_patches(&e), 10);
}

#[test]
fn polytope_point_distance_matches_brute_force_for_the_bottle_hexahedron() {
    check_against_brute_force(&bottle_hexahedron(), &hexahedron_patches(), 11);
}

/// The closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
fn closest_on_triangle(p: &Point3, a: &Point3, b: &Point3, c: &Point3) -> Point3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

#[test]
fn polytope_of_random_points_matches_brute_force_over_all_vertex_triangles() {
    // Outside a hull, the distance to it is the minimum over all triangles of its vertices
    // (all lie in the hull, and they cover its boundary): a brute force independent of the
    // hull's face structure. Inside, the certificate and the support search bound it.
    let mut r = rng(12);
    let pts: Vec<Point3> = (0..40).map(|_| random_point(&mut r, 2.0)).collect();
    let poly = ConvexPolytope::from_points(&pts).unwrap();
    let v = poly.vertices();
    let scale = poly.bounding_radius();
    // Every input point is inside or on every face plane; the support function is the max over
    // the input points.
    for f in poly.faces() {
        for p in &pts {
            assert!(f.normal.dot(&p.coords) <= f.offset + CERT * scale);
        }
    }
    for _ in 0..200 {
        let z = random_unit(&mut r);
        let direct = pts
            .iter()
            .map(|p| z.dot(&p.coords))
            .fold(f64::MIN, f64::max);
        assert_close(
            poly.local_support_function(&z),
            direct,
            EXACT * scale,
            "hull support",
        );
    }
    let (e, f) = (poly.edges().len(), poly.faces().len());
    assert_eq!(v.len() + f, e + 2, "Euler's formula V − E + F = 2");
    for _ in 0..RANDOM_POINTS / 3 {
        let q = random_point(&mut r, 1.5 * scale);
        let p = poly.local_point_signed_distance(&q).unwrap();
        assert_certificate(&poly, &q, &p, scale);
        let lower = point_signed_distance_by_support(&poly, &q).dist;
        assert!(p.dist >= lower - CERT * scale);
        if p.dist > 0.0 {
            let mut best = f64::INFINITY;
            for i in 0..v.len() {
                for j in i + 1..v.len() {
                    for k in j + 1..v.len() {
                        best = best.min((q - closest_on_triangle(&q, &v[i], &v[j], &v[k])).norm());
                    }
                }
            }
            assert_close(
                p.dist,
                best,
                EXACT * 1e3 * scale,
                "outside distance vs triangles",
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// Ball against each primitive: closed forms, separated, touching and penetrating.

/// A ball contact's witnesses: `dist = normalᵀ(point1 − point2)`, point1 on the ball,
/// point2 on the shape (its signed distance ≈ 0 and the supporting plane of the normal), and
/// the normal from the shape towards the ball when separated.
fn assert_ball_contact(shape: &dyn ConvexShape, center: &Point3, radius: f64, c: &Contact) {
    let scale = shape.bounding_radius();
    let tol = CERT * scale;
    assert_close(
        c.dist,
        c.normal.dot(&(c.point1 - c.point2)),
        tol,
        "dist = nᵀ(p1 − p2)",
    );
    assert_close(
        (c.point1 - center).norm(),
        radius,
        tol,
        "point1 on the ball",
    );
    let on = shape.local_point_signed_distance(&c.point2).unwrap();
    assert_close(on.dist, 0.0, tol, "point2 on the shape");
    assert_close(
        shape.local_support_function(&c.normal),
        c.normal.dot(&c.point2.coords),
        tol,
        "normal supports the shape at point2",
    );
    if c.dist + radius > tol {
        assert!(
            c.normal.dot(&(center - c.point2)) > 0.0,
            "normal points to the centre"
        );
    }
}

fn contact(shape: &dyn ConvexShape, center: Point3, radius: f64) -> Contact {
    let c = ball_vs_shape(shape, &Isometry3::identity(), &center, radius);
    assert_ball_contact(shape, &center, radius, &c);
    c
}

#[test]
fn ball_ball_distance_is_centre_gap_minus_radii_separated_touching_and_penetrating() {
    let c2 = Point3::new(1.0, 2.0, 3.0);
    for (gap, expected) in [(5.0, 2.0), (3.0, 0.0), (1.0, -2.0)] {
        let c1 = c2 + Vector3::new(0.0, gap, 0.0);
        let c = ball_ball(&c1, 1.0, &c2, 2.0);
        assert_close(c.dist, expected, EXACT, "ρ");
        assert_close(c.normal.y, 1.0, EXACT, "normal from S2 to S1");
        assert_close(c.point2.y, c2.y + 2.0, EXACT, "point2 on S2");
        assert_close(c.point1.y, c1.y - 1.0, EXACT, "point1 on S1");
        let shape = Ball::new(2.0).unwrap();
        let fast = ball_vs_shape(&shape, &Isometry3::translation(1.0, 2.0, 3.0), &c1, 1.0);
        assert_close(fast.dist, expected, EXACT, "ball via the shape path");
    }
}

#[test]
fn ball_box_faces_edges_corners_and_centre_inside() {
    let b = Cuboid::new(Vector3::new(1.0, 2.0, 3.0)).unwrap();
    // Faces: the axis gap.
    let c = contact(&b, Point3::new(0.2, 2.0 + 1.5, -0.4), 0.5);
    assert_close(c.dist, 1.0, EXACT, "face");
    assert_close(c.normal.y, 1.0, EXACT, "face normal");
    // Touching and penetrating through a face.
    assert_close(
        contact(&b, Point3::new(1.5, 0.0, 0.0), 0.5).dist,
        0.0,
        EXACT,
        "touching",
    );
    assert_close(
        contact(&b, Point3::new(1.2, 0.0, 0.0), 0.5).dist,
        -0.3,
        EXACT,
        "penetrating",
    );
    // Edge x = 1, y = 2: the distance to the edge line.
    let c = contact(&b, Point3::new(1.0 + 3.0, 2.0 + 4.0, 0.7), 1.0);
    assert_close(c.dist, 5.0 - 1.0, EXACT, "edge");
    assert_close(c.point2.z, 0.7, EXACT, "edge witness");
    // Corner (1, −2, 3).
    let c = contact(&b, Point3::new(1.0 + 2.0, -2.0 - 3.0, 3.0 + 6.0), 2.0);
    assert_close(c.dist, 7.0 - 2.0, EXACT, "corner");
    assert_close(
        (c.point2 - Point3::new(1.0, -2.0, 3.0)).norm(),
        0.0,
        EXACT,
        "corner witness",
    );
    // Centre inside: minus the depth of the nearest face, minus the radius.
    let c = contact(&b, Point3::new(0.3, 0.0, 0.0), 0.5);
    assert_close(c.dist, -0.7 - 0.5, EXACT, "inside");
    assert_close(c.normal.x, 1.0, EXACT, "inside normal: nearest face");
    let c = contact(&b, Point3::origin(), 0.1);
    assert_close(c.dist, -1.1, EXACT, "at the centre");
}

#[test]
fn ball_frustum_side_caps_rims_apex_and_inside() {
    let f = bulb_cone();
    let (rb, zb, rt, zt) = (f.radius_bottom(), f.z_bottom(), f.radius_top(), f.z_top());
    // The paper's numbers: R1 = 20 cos(π/6), h1 = −10, R2 = R1 − 18 tan(π/6), h2 = −28.
    assert_close(rt, 20.0 * FRAC_PI_6.cos(), EXACT * 20.0, "R1");
    assert_close(zt, -10.0, EXACT * 20.0, "h1");
    assert_close(rb, rt - 18.0 * FRAC_PI_6.tan(), EXACT * 20.0, "R2");
    assert_close(zb, -28.0, EXACT * 20.0, "h2");
    let len = (rt - rb).hypot(zt - zb);
    let side_n = Vector3::new((zt - zb) / len, 0.0, -(rt - rb) / len);
    let mid = Point3::new(0.5 * (rb + rt), 0.0, 0.5 * (zb + zt));
    // Along the side normal from the middle of the side: separated, touching, penetrating.
    for d in [3.0, 1.0, 0.2] {
        let c = contact(&f, mid + side_n * d, 1.0);
        assert_close(c.dist, d - 1.0, 1e-12 * 20.0, "side");
        assert_close(
            (c.normal.into_inner() - side_n).norm(),
            0.0,
            1e-12,
            "side normal",
        );
    }
    // Below the bottom cap: the axis gap; beyond the bottom rim: the distance to the rim.
    let c = contact(&f, Point3::new(1.0, 2.0, zb - 4.0), 1.0);
    assert_close(c.dist, 3.0, EXACT * 20.0, "bottom cap");
    assert_close(c.normal.z, -1.0, EXACT, "bottom cap normal");
    let out = Vector3::new(1.0, 0.0, -1.0).normalize();
    let c = contact(&f, Point3::new(rb, 0.0, zb) + out * 2.0, 0.5);
    assert_close(c.dist, 1.5, EXACT * 20.0, "bottom rim");
    // Above the top cap, inside the top circle.
    assert_close(
        contact(&f, Point3::new(0.0, 3.0, zt + 2.0), 0.5).dist,
        1.5,
        EXACT * 20.0,
        "top",
    );
    // Inside: the nearest of the caps and the side.
    let c = contact(&f, Point3::new(0.0, 0.0, zt - 1.0), 0.5);
    assert_close(c.dist, -1.5, EXACT * 20.0, "inside, near the top cap");
    // A cone (zero bottom radius): below the apex the distance is to the apex.
    let cone = Frustum::new(0.0, 0.0, 2.0, 2.0).unwrap();
    let c = contact(&cone, Point3::new(0.0, 0.0, -3.0), 1.0);
    assert_close(c.dist, 2.0, EXACT, "apex");
    assert_close(c.point2.coords.norm(), 0.0, EXACT, "apex witness");
}

#[test]
fn ball_capped_ellipsoid_side_cap_rim_and_inside() {
    let e = bottle_ellipsoid();
    let (a, b) = (BOTTLE_A, BOTTLE_B);
    let rc = a * FRAC_PI_6.cos();
    assert_close(
        e.z_hi(),
        b * FRAC_PI_6.sin(),
        EXACT * b,
        "z_hi = b sin(π/6)",
    );
    assert_close(e.cap_radius_hi(), rc, EXACT * b, "cap radius a cos(π/6)");
    // Side, at the equator: the radial gap.
    for d in [2.0, 1.0, 0.5] {
        let c = contact(&e, Point3::new(0.0, -(a + d), 0.0), 1.0);
        assert_close(c.dist, d - 1.0, EXACT * b, "equator");
        assert_close(c.normal.y, -1.0, EXACT, "equator normal");
    }
    // Cap: the axial gap above z = 10 inside the cap disc.
    let c = contact(&e, Point3::new(2.0, 1.0, 10.0 + 3.0), 1.0);
    assert_close(c.dist, 2.0, EXACT * b, "cap");
    assert_close(c.normal.z, 1.0, EXACT, "cap normal");
    // Rim: a point out along the bisector of the cap normal and the arc normal at the rim.
    let arc_n = Vector3::new(rc / (a * a), 0.0, 10.0 / (b * b)).normalize();
    let bis = (arc_n + Vector3::z()).normalize();
    let c = contact(&e, Point3::new(rc, 0.0, 10.0) + bis * 2.0, 0.5);
    assert_close(c.dist, 1.5, EXACT * b, "rim");
    assert_close(
        (c.point2 - Point3::new(rc, 0.0, 10.0)).norm(),
        0.0,
        1e-12 * b,
        "rim witness",
    );
    // Inside: nearer the cap than the arc.
    let c = contact(&e, Point3::new(0.0, 0.0, 7.0), 1.0);
    assert_close(c.dist, -3.0 - 1.0, EXACT * b, "inside near the cap");
    // Inside near the arc, on the equator plane: the radial depth.
    let c = contact(&e, Point3::new(9.0, 0.0, 0.0), 1.0);
    assert_close(c.dist, -1.0 - 1.0, 1e-12 * b, "inside near the side");
}

#[test]
fn ball_ellipsoid_axes_inside_and_out() {
    let e = Ellipsoid::new(Vector3::new(3.0, 2.0, 1.0)).unwrap();
    for (q, expected) in [
        (Point3::new(5.0, 0.0, 0.0), 2.0 - 0.5),
        (Point3::new(0.0, -2.5, 0.0), 0.5 - 0.5),
        (Point3::new(0.0, 0.0, 1.2), 0.2 - 0.5),
        (Point3::origin(), -1.0 - 0.5),
        (Point3::new(0.0, 0.0, -0.25), -0.75 - 0.5),
    ] {
        assert_close(
            contact(&e, q, 0.5).dist,
            expected,
            EXACT * 3.0,
            "ellipsoid axis",
        );
    }
    // Inside on the plane of the two larger axes, near the centre: the closest point is off
    // that plane (Eberly's pole case) and nearer than the in-plane ellipse.
    let q = Point3::new(0.3, 0.2, 0.0);
    let c = contact(&e, q, 0.0);
    assert!(c.point2.z.abs() > 0.5, "closest point off the plane: {c:?}");
    assert!(-c.dist < 1.0 && -c.dist > 0.9, "depth {}", -c.dist);
}

#[test]
fn ball_polytope_matches_the_box_it_spans() {
    let h = Vector3::new(1.0, 2.0, 3.0);
    let corners: Vec<Point3> = (0..8)
        .map(|i| {
            let s = |b: usize| if i & b == 0 { -1.0 } else { 1.0 };
            Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
        })
        .collect();
    let poly = ConvexPolytope::from_points(&corners).unwrap();
    assert_eq!(
        poly.faces().len(),
        6,
        "coplanar triangles merge into 6 squares"
    );
    assert_eq!(poly.edges().len(), 12);
    let cube = Cuboid::new(h).unwrap();
    let mut r = rng(13);
    for _ in 0..2000 {
        let q = random_point(&mut r, 5.0);
        let a = contact(&poly, q, 0.3);
        let b = contact(&cube, q, 0.3);
        assert_close(a.dist, b.dist, EXACT * 10.0, "polytope vs cuboid");
        assert!((a.point2 - b.point2).norm() < 1e-9 || close(a.dist.abs(), 0.3, 1e-9));
    }
}

#[test]
fn ball_cylinder_side_caps_rims_and_inside() {
    let c = Cylinder::new(2.0, 1.0).unwrap();
    assert_close(
        contact(&c, Point3::new(0.0, 5.0, 0.3), 1.0).dist,
        2.0,
        EXACT,
        "side",
    );
    assert_close(
        contact(&c, Point3::new(0.5, 0.5, 3.0), 1.0).dist,
        1.0,
        EXACT,
        "cap",
    );
    assert_close(
        contact(&c, Point3::new(5.0, 0.0, 5.0), 1.0).dist,
        4.0,
        EXACT,
        "rim",
    );
    assert_close(
        contact(&c, Point3::new(0.0, 0.0, 0.5), 0.2).dist,
        -0.7,
        EXACT,
        "inside",
    );
    assert_close(
        contact(&c, Point3::new(3.0, 0.0, 0.0), 1.0).dist,
        0.0,
        EXACT,
        "touching",
    );
}

#[test]
fn ball_capsule_side_ends_and_core() {
    let c = Capsule::new(1.0, 2.0).unwrap();
    assert_close(
        contact(&c, Point3::new(4.0, 0.0, 1.0), 1.0).dist,
        2.0,
        EXACT,
        "side",
    );
    assert_close(
        contact(&c, Point3::new(0.0, 0.0, -6.0), 1.0).dist,
        2.0,
        EXACT,
        "end",
    );
    assert_close(
        contact(&c, Point3::new(0.0, 0.5, 1.0), 0.25).dist,
        -0.75,
        EXACT,
        "inside",
    );
    // On the core segment: depth = radius, any direction.
    assert_close(
        contact(&c, Point3::new(0.0, 0.0, 0.3), 0.0).dist,
        -1.0,
        EXACT,
        "on the core",
    );
}

// ---------------------------------------------------------------------------------------
// Support-function laws and the paper's closed forms.

fn primitives() -> Vec<Box<dyn ConvexShape>> {
    vec![
        Box::new(Ball::new(1.5).unwrap()),
        Box::new(Ellipsoid::new(Vector3::new(3.0, 2.0, 1.0)).unwrap()),
        Box::new(Cuboid::new(Vector3::new(1.0, 2.0, 3.0)).unwrap()),
        Box::new(bottle_hexahedron()),
        Box::new(Cylinder::new(1.0, 2.0).unwrap()),
        Box::new(Capsule::new(0.5, 1.0).unwrap()),
        Box::new(bulb_cone()),
        Box::new(bottle_ellipsoid()),
    ]
}

#[test]
fn support_function_is_positively_homogeneous_and_its_point_is_on_the_boundary() {
    let mut r = rng(14);
    for s in primitives() {
        let scale = s.bounding_radius();
        for _ in 0..500 {
            let z = random_unit(&mut r);
            let lambda = r.random_range(0.01..100.0);
            let tol = EXACT * 100.0 * scale * lambda;
            assert_close(
                s.local_support_function(&(z * lambda)),
                lambda * s.local_support_function(&z),
                tol,
                s.kind(),
            );
            let x = s.local_support_point(&z);
            let on = s.local_point_signed_distance(&x).unwrap();
            assert_close(on.dist, 0.0, CERT * scale, "support point on the boundary");
            assert!(
                x.coords.norm() <= scale * (1.0 + 1e-12),
                "{}: inside the bounding ball",
                s.kind()
            );
        }
    }
}

#[test]
fn support_function_transform_rule_holds() {
    // p_{RA + t}(z) = p_A(Rᵀz) + zᵀt.
    let mut r = rng(15);
    for s in primitives() {
        let pose = random_pose(&mut r);
        for _ in 0..200 {
            let z = random_unit(&mut r);
            let expected = s.local_support_function(&pose.rotation.inverse_transform_vector(&z))
                + z.dot(&pose.translation.vector);
            assert_close(s.support_function(&pose, &z), expected, 1e-10, s.kind());
        }
    }
    let t = Transformed::new(
        Cuboid::new(Vector3::new(1.0, 2.0, 3.0)).unwrap(),
        random_pose(&mut r),
    )
    .unwrap();
    for _ in 0..200 {
        let z = random_unit(&mut r);
        let local = t
            .shape()
            .local_support_function(&t.pose().rotation.inverse_transform_vector(&z));
        assert_close(
            t.local_support_function(&z),
            local + z.dot(&t.pose().translation.vector),
            1e-10,
            "transformed",
        );
        // The placed shape's exact distance is the moved one's.
        let q = random_point(&mut r, 8.0);
        let a = t.local_point_signed_distance(&q).unwrap();
        let b = t
            .shape()
            .local_point_signed_distance(&t.pose().inverse_transform_point(&q))
            .unwrap();
        assert_close(
            a.dist,
            b.dist,
            1e-12,
            "distance invariant under the placement",
        );
        assert_certificate(&t, &q, &a, 10.0);
    }
}

#[test]
fn support_function_of_a_union_is_the_max_and_of_a_sum_is_the_sum_and_rounding_adds_r() {
    let mut r = rng(16);
    let sum = MinkowskiSum::new(
        Cuboid::new(Vector3::new(1.0, 2.0, 0.5)).unwrap(),
        Ellipsoid::new(Vector3::new(0.3, 0.2, 0.9)).unwrap(),
    );
    assert!(sum.local_point_signed_distance(&Point3::origin()).is_none());
    let rounded = Rounded::new(bottle_hexahedron(), 2.0).unwrap();
    let object = bottle();
    for _ in 0..500 {
        let z = random_unit(&mut r) * r.random_range(0.1..10.0);
        assert_close(
            sum.local_support_function(&z),
            sum.a().local_support_function(&z) + sum.b().local_support_function(&z),
            1e-12 * 10.0,
            "Minkowski sum = sum",
        );
        assert_close(
            rounded.local_support_function(&z),
            rounded.inner().local_support_function(&z) + 2.0 * z.norm(),
            1e-12 * 500.0,
            "rounding adds r‖z‖",
        );
        let parts = object.parts();
        let expected = (parts[0].shape.local_support_function(&z))
            .max(parts[1].shape.local_support_function(&z) + BOTTLE_R0 * z.norm());
        assert_close(
            object.support_function(&z),
            expected,
            1e-12 * 500.0,
            "union = max",
        );
    }
}

#[test]
fn rounded_shape_distance_is_inner_minus_r_everywhere() {
    let mut r = rng(17);
    let inner = Cuboid::new(Vector3::new(1.0, 2.0, 3.0)).unwrap();
    let rounded = Rounded::new(inner, 0.5).unwrap();
    for _ in 0..2000 {
        let q = random_point(&mut r, 5.0);
        let a = rounded.local_point_signed_distance(&q).unwrap();
        let b = inner.local_point_signed_distance(&q).unwrap();
        assert_close(a.dist, b.dist - 0.5, EXACT * 10.0, "inner − r");
        assert_certificate(&rounded, &q, &a, 5.0);
    }
    assert_eq!(
        Rounded::new(Ball::new(1.0).unwrap(), 0.5)
            .unwrap()
            .as_ball(),
        Some(1.5)
    );
}

#[test]
fn paper_support_function_of_the_bulb_cone_matches_example_1() {
    // p_C(z) = R2 cos α1 + h2 sin α1 if α1 < α0, R1 cos α1 + h1 sin α1 if α1 > α0, R0 at α0;
    // and p_O = max{p_S, p_C} = R0 for α1 ≥ α0.
    let (r0, a0) = (BULB_R0, BULB_ALPHA0);
    let (r1, h1) = (r0 * a0.cos(), r0 * a0.sin());
    let (r2, h2) = (r1 + BULB_H0 * a0.tan(), h1 - BULB_H0);
    let cone = bulb_cone();
    let object = bulb();
    let mut r = rng(18);
    for _ in 0..2000 {
        let a1 = r.random_range(-FRAC_PI_2..FRAC_PI_2);
        let a2 = r.random_range(0.0..TAU);
        let z = Vector3::new(a1.cos() * a2.cos(), a1.cos() * a2.sin(), a1.sin());
        let p_c = if a1 < a0 {
            r2 * a1.cos() + h2 * a1.sin()
        } else {
            r1 * a1.cos() + h1 * a1.sin()
        };
        assert_close(cone.local_support_function(&z), p_c, 1e-12 * r0, "p_C");
        let p_o = if a1 < a0 { p_c } else { r0 };
        assert_close(object.support_function(&z), p_o, 1e-12 * r0, "p_O");
    }
    let z = Vector3::new(a0.cos(), 0.0, a0.sin());
    assert_close(
        cone.local_support_function(&z),
        r0,
        1e-12 * r0,
        "p_C(α0) = R0",
    );
}

#[test]
fn paper_support_function_of_the_bottle_matches_example_2_with_plus_r0() {
    // p_E(z) = √(a² cos² α1 + b² sin² α1) for |α1| ≤ α0, else
    // a cos(π/6) cos α1 + b sin(π/6) sin|α1|, with α0 = atan(a tan(π/6) / b);
    // p_H(z) = max_k zᵀv_k + r0 (the paper prints − r0; a spherical extension adds it).
    let (a, b) = (BOTTLE_A, BOTTLE_B);
    let alpha0 = (a * FRAC_PI_6.tan() / b).atan();
    let object = bottle();
    let e = bottle_ellipsoid();
    let mut r = rng(19);
    for _ in 0..2000 {
        let a1 = r.random_range(-FRAC_PI_2..FRAC_PI_2);
        let a2 = r.random_range(0.0..TAU);
        let z = Vector3::new(a1.cos() * a2.cos(), a1.cos() * a2.sin(), a1.sin());
        let p_e = if a1.abs() <= alpha0 {
            (a * a * a1.cos().powi(2) + b * b * a1.sin().powi(2)).sqrt()
        } else {
            a * FRAC_PI_6.cos() * a1.cos() + b * FRAC_PI_6.sin() * a1.sin().abs()
        };
        assert_close(e.local_support_function(&z), p_e, 1e-12 * b, "p_E");
        let p_h = BOTTLE_HEXAHEDRON
            .iter()
            .map(|v| z.dot(&Vector3::new(v[0], v[1], v[2])))
            .fold(f64::MIN, f64::max)
            + BOTTLE_R0;
        assert_close(
            object.parts()[1].support_function(&z),
            p_h,
            1e-12 * 50.0,
            "p_H",
        );
        assert_close(
            object.support_function(&z),
            p_e.max(p_h),
            1e-12 * 50.0,
            "p_O",
        );
    }
    assert_close(
        object.support_function(&-Vector3::z()),
        52.0,
        1e-12,
        "bottom of H is at −52",
    );
}

// ---------------------------------------------------------------------------------------
// The paper's objects through Object::ball_contact (eq. 12).

fn assert_object_contact(
    object: &Object,
    center: Point3,
    radius: f64,
    part: &str,
    dist: f64,
) -> Contact {
    let oc = object.ball_contact(&center, radius);
    let p = &object.parts()[oc.part];
    assert_eq!(p.name, part, "nearest part at {center:?}");
    let c = oc.contact;
    let tol = 1e-12 * 50.0;
    assert_close(c.dist, dist, tol, &format!("ρ at {center:?}"));
    assert_close(
        c.dist,
        c.normal.dot(&(c.point1 - c.point2)),
        tol,
        "dist = nᵀ(p1 − p2)",
    );
    assert_close(
        (c.point1 - center).norm(),
        radius,
        tol,
        "point1 on the ball",
    );
    let on = p.point_signed_distance(&c.point2).unwrap();
    assert_close(on.dist, 0.0, 1e-9 * 50.0, "point2 on the rounded part");
    assert_close(
        p.support_function(&c.normal),
        c.normal.dot(&c.point2.coords),
        1e-9 * 50.0,
        "normal supports the part at point2",
    );
    // eq. (12): the minimum over the parts.
    for (i, _) in object.parts().iter().enumerate() {
        assert!(object.part_ball_contact(i, &center, radius).dist >= c.dist - tol);
    }
    c
}

#[test]
fn bulb_ball_above_the_sphere_touches_at_distance_five() {
    let c = assert_object_contact(&bulb(), Point3::new(0.0, 0.0, 30.0), 5.0, "sphere", 5.0);
    assert_close(c.point2.z, 20.0, 1e-12, "on the sphere's pole");
    assert_close(c.normal.z, 1.0, 1e-12, "outward normal");
}

#[test]
fn bulb_ball_touches_and_penetrates_sphere_and_cone() {
    let b = bulb();
    // The paper's optimal contact r4 = (−20, 0, 0) is on the sphere.
    assert_object_contact(&b, Point3::new(-25.0, 0.0, 0.0), 5.0, "sphere", 0.0);
    assert_object_contact(&b, Point3::new(-24.0, 0.0, 0.0), 5.0, "sphere", -1.0);
    // The contacts r1..r3 printed to 3 decimals lie on the sphere to that precision.
    for r in [
        [6.764, 0.0, 18.820],
        [6.764, -16.299, -9.410],
        [6.764, 16.299, -9.410],
    ] {
        let p = Point3::new(r[0], r[1], r[2]);
        assert!(b.ball_contact(&p, 0.0).contact.dist.abs() < 2e-3, "{p:?}");
    }
    // Below the cone's bottom cap (z = −28): the axial gap.
    assert_object_contact(&b, Point3::new(0.0, 0.0, -35.0), 2.0, "cone", 5.0);
    // Out along the cone's side normal from a side point.
    let cone = bulb_cone();
    let (rb, zb, rt, zt) = (
        cone.radius_bottom(),
        cone.z_bottom(),
        cone.radius_top(),
        cone.z_top(),
    );
    let len = (rt - rb).hypot(zt - zb);
    let n = Vector3::new(0.0, (zt - zb) / len, -(rt - rb) / len);
    let side = Point3::new(0.0, rb + 0.25 * (rt - rb), zb + 0.25 * (zt - zb));
    assert_object_contact(&b, side + n * 3.0, 1.0, "cone", 2.0);
    assert_object_contact(&b, side + n * 0.5, 1.0, "cone", -0.5);
}

#[test]
fn bottle_ball_on_the_cap_the_side_and_the_rounded_hexahedron() {
    let b = bottle();
    // The top face of E at z = 10 (the palm's face in Example 2).
    let c = assert_object_contact(&b, Point3::new(3.0, 2.0, 13.0), 1.0, "ellipsoid", 2.0);
    assert_close(c.normal.z, 1.0, 1e-12, "cap normal");
    assert_object_contact(&b, Point3::new(0.0, 0.0, 10.5), 1.0, "ellipsoid", -0.5);
    // E's equator.
    assert_object_contact(&b, Point3::new(0.0, 14.0, 0.0), 2.0, "ellipsoid", 2.0);
    // Below H's bottom face z = −50, rounded by r0 = 2: the surface is at z = −52.
    let c = assert_object_contact(&b, Point3::new(1.0, -2.0, -60.0), 1.0, "hexahedron", 7.0);
    assert_close(c.point2.z, -52.0, 1e-12, "on the rounded bottom");
    // Beyond the rounded corner v7 = (−8, −12, −50): the distance to the vertex minus r0.
    let dir = Vector3::new(-1.0, -1.0, -1.0).normalize();
    let q = Point3::new(-8.0, -12.0, -50.0) + dir * 10.0;
    // The corner's normal cone contains dir, so the corner is the nearest core point.
    assert_object_contact(&b, q, 1.0, "hexahedron", 10.0 - 2.0 - 1.0);
    // Between E and H (z = −11): 1 above H's core top face (z = −12) rounded by 2, and 1 below
    // E's bottom cap: H is the most penetrated.
    assert_object_contact(
        &b,
        Point3::new(0.0, 0.0, -11.0),
        0.5,
        "hexahedron",
        1.0 - 2.0 - 0.5,
    );
}

// ---------------------------------------------------------------------------------------
// Bad input gives errors, never panics.

fn bad_values() -> [f64; 5] {
    [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
}

#[test]
fn bad_sizes_are_rejected_with_errors() {
    for v in bad_values() {
        assert!(matches!(
            Ball::new(v),
            Err(GeometryError::NonPositive { .. })
        ));
        assert!(Ellipsoid::new(Vector3::new(1.0, v, 1.0)).is_err());
        assert!(Cuboid::new(Vector3::new(1.0, 1.0, v)).is_err());
        assert!(Cylinder::new(v, 1.0).is_err() && Cylinder::new(1.0, v).is_err());
        assert!(Capsule::new(v, 1.0).is_err() && Capsule::new(1.0, v).is_err());
        assert!(CappedEllipsoid::new(v, 1.0, -0.5, 0.5).is_err());
        assert!(CappedEllipsoid::new(1.0, v, -0.5, 0.5).is_err());
        if v != 0.0 {
            assert!(Frustum::new(v, 0.0, 1.0, 1.0).is_err());
            assert!(Rounded::new(Ball::new(1.0).unwrap(), v).is_err());
            let part = Part::new(
                "p",
                Arc::new(Ball::new(1.0).unwrap()),
                Isometry3::identity(),
                v,
            );
            assert!(part.is_err());
        }
        if !v.is_finite() {
            assert!(Frustum::new(1.0, v, 1.0, 1.0).is_err());
            assert!(CappedEllipsoid::new(1.0, 1.0, v, 0.5).is_err());
            let pose = Isometry3::translation(v, 0.0, 0.0);
            assert!(Transformed::new(Ball::new(1.0).unwrap(), pose).is_err());
        }
    }
    // Inconsistent: both frustum radii zero, heights in the wrong order, caps outside.
    assert!(matches!(
        Frustum::new(0.0, 0.0, 0.0, 1.0),
        Err(GeometryError::Inconsistent { .. })
    ));
    assert!(Frustum::new(1.0, 1.0, 1.0, 1.0).is_err());
    assert!(Frustum::new(1.0, 2.0, 1.0, 1.0).is_err());
    assert!(CappedEllipsoid::new(1.0, 1.0, -1.5, 0.5).is_err());
    assert!(CappedEllipsoid::new(1.0, 1.0, 0.5, 0.5).is_err());
    assert!(CappedEllipsoid::from_latitudes(1.0, 1.0, 0.5, -0.5).is_err());
    assert!(matches!(
        Object::new(vec![]),
        Err(GeometryError::EmptyObject)
    ));
}

#[test]
fn degenerate_polytopes_are_rejected_with_errors() {
    let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
    let cases: Vec<Vec<Point3>> = vec![
        vec![],
        vec![p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(0.0, 1.0, 0.0)],
        vec![p(1.0, 2.0, 3.0); 10],
        (0..10)
            .map(|i| p(i as f64, 2.0 * i as f64, -(i as f64)))
            .collect(),
        (0..10)
            .map(|i| p((i % 3) as f64, (i / 3) as f64, 0.0))
            .collect(),
        (0..10)
            .map(|i| p((i % 3) as f64, (i / 3) as f64, 1e-13 * i as f64))
            .collect(),
    ];
    for pts in cases {
        let r = ConvexPolytope::from_points(&pts);
        assert!(
            matches!(r, Err(GeometryError::DegeneratePolytope { .. })),
            "{pts:?}: {r:?}"
        );
    }
    let mut pts: Vec<Point3> = BOTTLE_HEXAHEDRON
        .iter()
        .map(|v| p(v[0], v[1], v[2]))
        .collect();
    pts.push(p(f64::NAN, 0.0, 0.0));
    assert!(matches!(
        ConvexPolytope::from_points(&pts),
        Err(GeometryError::NonFinite { .. })
    ));
    pts.pop();
    pts.push(p(f64::INFINITY, 0.0, 0.0));
    assert!(ConvexPolytope::from_points(&pts).is_err());
    // Duplicates and interior points are fine.
    pts.pop();
    pts.extend(pts.clone());
    pts.push(p(0.0, 0.0, -30.0));
    let h = ConvexPolytope::from_points(&pts).unwrap();
    assert_eq!(
        (h.vertices().len(), h.faces().len(), h.edges().len()),
        (8, 6, 12)
    );
}

#[test]
fn zero_and_non_finite_queries_do_not_panic() {
    let mut shapes = primitives();
    shapes.push(Box::new(Frustum::new(0.0, 0.0, 2.0, 2.0).unwrap()));
    for s in &shapes {
        let x = s.local_support_point(&Vector3::zeros());
        assert!(
            x.coords.iter().all(|c| c.is_finite()),
            "{}: zero direction",
            s.kind()
        );
        assert_close(
            s.local_point_signed_distance(&x).unwrap().dist,
            0.0,
            1e-9,
            "in the set",
        );
        for q in [
            Point3::origin(),
            Point3::new(f64::NAN, 0.0, 0.0),
            Point3::new(f64::INFINITY, 1.0, 0.0),
            Point3::new(1e300, -1e300, 1e300),
        ] {
            let _ = s.local_point_signed_distance(&q);
        }
        let origin = s.local_point_signed_distance(&Point3::origin()).unwrap();
        assert!(
            origin.dist.is_finite() && origin.normal.norm().is_finite(),
            "{}",
            s.kind()
        );
    }
    let _ = bulb().ball_contact(&Point3::new(f64::NAN, 0.0, 0.0), 1.0);
    let _ = bottle().ball_contact(&Point3::new(0.0, f64::INFINITY, 0.0), f64::NAN);
}

#[test]
fn support_map_only_parts_fall_back_to_the_support_search() {
    // A box ⊕ ball has no exact point distance as a Minkowski sum; as a rounded box it does.
    // Object::ball_contact answers the sum through `ball_vs_support_map` (GJK, then EPA when
    // the centre is inside; relative tolerance 1e-10 of the general path). Over 300 points
    // it agrees with the exact rounded box to 1.2e-10 in the distance, 2.6e-7 in the normal
    // and 1.8e-7 in the witness points (size 4): asserted to 5e-10, 1e-6 and 1e-6.
    let h = Vector3::new(1.0, 2.0, 3.0);
    let sum = MinkowskiSum::new(Cuboid::new(h).unwrap(), Ball::new(0.5).unwrap());
    let pose = Isometry3::translation(1.0, -1.0, 0.5);
    let as_sum = Object::new(vec![Part::new("sum", Arc::new(sum), pose, 0.0).unwrap()]).unwrap();
    let cube = Arc::new(Cuboid::new(h).unwrap());
    let as_rounded = Object::new(vec![Part::new("rounded", cube, pose, 0.5).unwrap()]).unwrap();
    let mut r = rng(20);
    for _ in 0..300 {
        let q = random_point(&mut r, 6.0);
        let a = as_sum.ball_contact(&q, 0.25).contact;
        let b = as_rounded.ball_contact(&q, 0.25).contact;
        assert_close(a.dist, b.dist, 5e-10, "support path vs exact: distance");
        let normal = (a.normal.into_inner() - b.normal.into_inner()).norm();
        assert!(
            normal <= 1e-6,
            "support path vs exact: normals {normal:e} apart"
        );
        for (p, q, which) in [(a.point1, b.point1, "ball"), (a.point2, b.point2, "part")] {
            assert!(
                (p - q).norm() <= 1e-6,
                "support path vs exact: {which} witness {:e} apart",
                (p - q).norm()
            );
        }
        assert_close(
            a.dist,
            a.normal.dot(&(a.point1 - a.point2)),
            1e-9,
            "dist = nᵀ(p1 − p2)",
        );
    }
}

#[test]
fn polytope_hull_of_a_grid_with_coplanar_and_collinear_points_is_its_box() {
    // 5 × 5 × 5 lattice points: most are on faces or edges, or inside.
    let mut pts = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            for k in 0..5 {
                pts.push(Point3::new(
                    i as f64 * 0.5 - 1.0,
                    j as f64 - 2.0,
                    k as f64 * 1.5 - 3.0,
                ));
            }
        }
    }
    let mut r = rng(21);
    // Shuffled, so the initial tetrahedron and insertion order are not the lattice order.
    for i in (1..pts.len()).rev() {
        pts.swap(i, r.random_range(0..=i));
    }
    let hull = ConvexPolytope::from_points(&pts).unwrap();
    assert_eq!(
        (
            hull.vertices().len(),
            hull.faces().len(),
            hull.edges().len()
        ),
        (8, 6, 12)
    );
    let cube = Cuboid::new(Vector3::new(1.0, 2.0, 3.0)).unwrap();
    for _ in 0..1000 {
        let q = random_point(&mut r, 5.0);
        let a = hull.local_point_signed_distance(&q).unwrap();
        let b = cube.local_point_signed_distance(&q).unwrap();
        assert_close(a.dist, b.dist, EXACT * 10.0, "grid hull vs box");
    }
}

#[test]
fn polytope_hull_of_many_points_on_a_sphere_keeps_every_point_and_its_support_function() {
    // Every point is a hull vertex: a stress case for the incremental hull.
    let mut r = rng(22);
    for n in [50, 500] {
        let pts: Vec<Point3> = (0..n)
            .map(|_| Point3::from(random_unit(&mut r) * 3.0))
            .collect();
        let hull = ConvexPolytope::from_points(&pts).unwrap();
        assert_eq!(hull.vertices().len(), n);
        let (v, e, f) = (
            hull.vertices().len(),
            hull.edges().len(),
            hull.faces().len(),
        );
        assert_eq!(v + f, e + 2, "Euler's formula");
        for face in hull.faces() {
            for p in &pts {
                assert!(face.normal.dot(&p.coords) <= face.offset + CERT * 3.0);
            }
        }
        for _ in 0..200 {
            let z = random_unit(&mut r);
            let direct = pts
                .iter()
                .map(|p| z.dot(&p.coords))
                .fold(f64::MIN, f64::max);
            assert_close(
                hull.local_support_function(&z),
                direct,
                EXACT * 3.0,
                "support",
            );
            let q = Point3::from(random_unit(&mut r) * r.random_range(0.0..5.0));
            let p = hull.local_point_signed_distance(&q).unwrap();
            assert_certificate(&hull, &q, &p, 3.0);
        }
    }
}

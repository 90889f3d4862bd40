//! The exact point query of many-vertex convex hulls (`ConvexPolytope`), the fingertip ball's
//! path against a convex mesh part: it must agree with a brute force over every triangle of
//! the hull and with the general GJK/EPA path, inside and outside, for hulls of 8 to 5,000
//! vertices, including nearly coplanar tessellations.

use grasplan::geometry::query::ball::ball_vs_support_map;
use grasplan::geometry::{
    ConvexPolytope, ConvexShape, GeometryError, Isometry3, Point3, SupportMap, Vector3,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Agreement asked for, relative to the hull's size (bounding radius).
const EXACT: f64 = 1e-9;

/// How flat the hull's merged faces are, relative to its size (see the boundary check).
const PLANARITY: f64 = 1e-7;

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn random_unit(r: &mut ChaCha8Rng) -> Vector3 {
    loop {
        let v = Vector3::new(
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
            r.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

/// `count` seeded points on the ellipsoid with semi-axes `axes`, centred at `centre`.
fn ellipsoid_points(count: usize, axes: Vector3, centre: Vector3, seed: u64) -> Vec<Point3> {
    let mut r = rng(seed);
    (0..count)
        .map(|_| Point3::from(random_unit(&mut r).component_mul(&axes) + centre))
        .collect()
}

/// The surface of the box |x| ≤ h sampled on an n × n grid per face, every point moved off
/// its face by up to `jitter` (seeded): with a small jitter, many nearly coplanar faces.
fn tessellated_box(h: Vector3, n: usize, jitter: f64, seed: u64) -> Vec<Point3> {
    let mut r = rng(seed);
    let mut pts = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            for i in 0..n {
                for j in 0..n {
                    let a = -1.0 + 2.0 * i as f64 / (n - 1) as f64;
                    let b = -1.0 + 2.0 * j as f64 / (n - 1) as f64;
                    let mut p = Vector3::zeros();
                    p[axis] = sign * (h[axis] + r.random_range(-jitter..=jitter));
                    p[(axis + 1) % 3] = a * h[(axis + 1) % 3];
                    p[(axis + 2) % 3] = b * h[(axis + 2) % 3];
                    pts.push(Point3::from(p));
                }
            }
        }
    }
    pts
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

/// The brute-force reference: the distance to the boundary is the minimum over every triangle
/// of every face (a fan of its polygon); the sign is that of the largest face-plane distance.
fn brute_force(hull: &ConvexPolytope, q: &Point3) -> f64 {
    let v = hull.vertices();
    let mut best = f64::INFINITY;
    for fi in 0..hull.faces().len() {
        let ids = hull.face_vertices(fi);
        for k in 1..ids.len() - 1 {
            let c = closest_on_triangle(q, &v[ids[0]], &v[ids[k]], &v[ids[k + 1]]);
            best = best.min((q - c).norm());
        }
    }
    let inside = hull
        .faces()
        .iter()
        .all(|f| f.normal.dot(&q.coords) - f.offset <= 0.0);
    if inside {
        -best
    } else {
        best
    }
}

/// Query points: near the boundary (inside and outside, down to touching), deep inside and
/// far away, around boundary points reached along seeded rays from the hull's centre.
fn query_points(hull: &ConvexPolytope, count: usize, seed: u64) -> Vec<Point3> {
    let mut r = rng(seed);
    let v = hull.vertices();
    let centre = v.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / v.len() as f64;
    let size = hull.bounding_radius();
    (0..count)
        .map(|i| {
            let u = random_unit(&mut r);
            // The boundary along the ray centre + t u (t where the largest plane distance is 0).
            let t = hull
                .faces()
                .iter()
                .filter(|f| f.normal.dot(&u) > 0.0)
                .map(|f| (f.offset - f.normal.dot(&centre)) / f.normal.dot(&u))
                .fold(f64::INFINITY, f64::min);
            let scale = match i % 6 {
                0 => 1.0 + r.random_range(-1e-9..1e-9),
                1 => 1.0 + r.random_range(0.0..0.05),
                2 => 1.0 - r.random_range(0.0..0.05),
                3 => r.random_range(0.0..1.0),
                4 => 1.0 + r.random_range(0.0..2.0),
                _ => 1.0 + r.random_range(-0.3..0.3),
            };
            // A tangential nudge so the closest points fall on edges and corners too.
            let nudge = random_unit(&mut r) * (size * r.random_range(0.0..0.02));
            Point3::from(centre + u * (t * scale) + nudge * f64::from(u8::from(i % 3 == 0)))
        })
        .collect()
}

/// Checks the exact query on `count` points: the distance against the brute force, the point
/// on the boundary at that distance, the normal a unit vector from the point towards q
/// outside.
fn check_against_brute_force(hull: &ConvexPolytope, count: usize, seed: u64) {
    let size = hull.bounding_radius();
    for q in query_points(hull, count, seed) {
        let p = hull.local_point_signed_distance(&q).unwrap();
        let reference = brute_force(hull, &q);
        assert!(
            (p.dist - reference).abs() <= EXACT * size,
            "{} vertices, q = {q:?}: dist {} vs brute force {reference}",
            hull.vertices().len(),
            p.dist
        );
        assert!(((q - p.point).norm() - p.dist.abs()).abs() <= EXACT * size);
        let on_boundary = hull
            .faces()
            .iter()
            .map(|f| f.normal.dot(&p.point.coords) - f.offset)
            .fold(f64::NEG_INFINITY, f64::max);
        // Faces merged from nearly coplanar triangles are flat only to about the hull
        // tolerance per merged triangle, so a point of one may lie slightly outside a
        // neighbour's plane.
        assert!(
            on_boundary.abs() <= PLANARITY * size,
            "point off the boundary by {on_boundary}, q = {q:?}"
        );
        if p.dist > EXACT * size {
            let along = (q - p.point) / p.dist;
            assert!((along - p.normal.into_inner()).norm() <= 1e-9);
        }
    }
}

#[test]
fn hulls_of_8_to_5000_points_on_spheres_and_ellipsoids_match_the_brute_force() {
    let shapes = [
        (Vector3::new(30.0, 30.0, 30.0), Vector3::zeros()),
        (Vector3::new(40.0, 25.0, 15.0), Vector3::new(3.0, -2.0, 5.0)),
        (Vector3::new(0.5, 0.02, 0.1), Vector3::new(0.0, 0.1, 0.0)),
    ];
    for (si, (axes, centre)) in shapes.iter().enumerate() {
        for (ci, count) in [8, 30, 200, 1000, 5000].into_iter().enumerate() {
            let seed = (10 * si + ci) as u64;
            let hull = ConvexPolytope::from_points(&ellipsoid_points(count, *axes, *centre, seed))
                .unwrap();
            let queries = if count >= 5000 { 150 } else { 400 };
            check_against_brute_force(&hull, queries, 1000 + seed);
        }
    }
}

#[test]
fn finely_tessellated_boxes_with_coplanar_and_nearly_coplanar_faces_match_the_brute_force() {
    let h = Vector3::new(20.0, 12.0, 6.0);
    // Exactly coplanar (merged into 6 faces), jittered within the hull tolerance (merged
    // too, slightly non-planar), and jittered by 1e-3 of the size (over a hundred nearly
    // coplanar triangles).
    for (k, jitter) in [0.0, 1e-10, 2e-2].into_iter().enumerate() {
        let hull = ConvexPolytope::from_points(&tessellated_box(h, 12, jitter, k as u64)).unwrap();
        let faces = hull.faces().len();
        assert!(
            if jitter < 1e-9 {
                faces == 6
            } else {
                faces > 100
            },
            "{faces} faces"
        );
        check_against_brute_force(&hull, 600, 50 + k as u64);
    }
}

#[test]
fn a_hull_the_construction_cannot_build_convex_is_an_error_not_a_wrong_hull() {
    // Regression: 864 points on a box jittered by 1e-8 (between the hull tolerance and
    // rounding-safe sizes) once gave a "hull" with input points 14 units beyond a face.
    let pts = tessellated_box(Vector3::new(20.0, 12.0, 6.0), 12, 1e-8, 3);
    match ConvexPolytope::from_points(&pts) {
        Err(GeometryError::DegeneratePolytope { reason }) => {
            assert!(reason.contains("beyond a hull face"), "{reason}")
        }
        Ok(hull) => {
            // A fixed construction must then give the true hull.
            for f in hull.faces() {
                for p in &pts {
                    assert!(f.normal.dot(&p.coords) - f.offset <= 1e-7);
                }
            }
        }
        Err(e) => panic!("unexpected error {e}"),
    }
}

#[test]
fn a_prism_with_coplanar_caps_and_many_side_faces_matches_the_brute_force() {
    // A 400-gon prism: two coplanar 400-gon caps, 400 thin side rectangles.
    let mut pts = Vec::new();
    for k in 0..400 {
        let a = std::f64::consts::TAU * k as f64 / 400.0;
        for z in [-8.0, 8.0] {
            pts.push(Point3::new(25.0 * a.cos(), 25.0 * a.sin(), z));
        }
    }
    let hull = ConvexPolytope::from_points(&pts).unwrap();
    assert_eq!(hull.faces().len(), 402);
    check_against_brute_force(&hull, 600, 77);
}

#[test]
fn many_vertex_hulls_agree_with_the_general_gjk_epa_path() {
    for (k, count) in [8, 100, 1000, 5000].into_iter().enumerate() {
        let hull = ConvexPolytope::from_points(&ellipsoid_points(
            count,
            Vector3::new(40.0, 25.0, 15.0),
            Vector3::zeros(),
            200 + k as u64,
        ))
        .unwrap();
        let size = hull.bounding_radius();
        for q in query_points(&hull, 150, 300 + k as u64) {
            let exact = hull.local_point_signed_distance(&q).unwrap();
            let general = ball_vs_support_map(&hull, &Isometry3::identity(), &q, 0.0);
            assert!(
                (exact.dist - general.dist).abs() <= EXACT * size,
                "{count} vertices, q = {q:?}: exact {} vs general {}",
                exact.dist,
                general.dist
            );
        }
    }
}

#[test]
fn the_query_is_deterministic_and_independent_of_query_order() {
    let hull = ConvexPolytope::from_points(&ellipsoid_points(
        1000,
        Vector3::new(40.0, 25.0, 15.0),
        Vector3::zeros(),
        9,
    ))
    .unwrap();
    let qs = query_points(&hull, 200, 10);
    let forward: Vec<_> = qs
        .iter()
        .map(|q| hull.local_point_signed_distance(q).unwrap())
        .collect();
    for (q, f) in qs.iter().zip(&forward).rev() {
        let again = hull.local_point_signed_distance(q).unwrap();
        assert_eq!(again.dist.to_bits(), f.dist.to_bits());
        assert_eq!(again.point, f.point);
    }
}

/// The support point of a many-vertex hull (a hill climb on its vertex graph) is a highest
/// vertex: its value equals the scan over every vertex, on spheres, ellipsoids and finely
/// tessellated boxes (ties on flat faces), in random directions and along the axes.
#[test]
fn support_points_of_many_vertex_hulls_are_highest_vertices() {
    let hulls = [
        ConvexPolytope::from_points(&ellipsoid_points(
            40,
            Vector3::new(1.0, 1.0, 1.0),
            Vector3::zeros(),
            1,
        ))
        .unwrap(),
        ConvexPolytope::from_points(&ellipsoid_points(
            800,
            Vector3::new(3.0, 1.0, 0.5),
            Vector3::new(5.0, -2.0, 1.0),
            2,
        ))
        .unwrap(),
        ConvexPolytope::from_points(&ellipsoid_points(
            5000,
            Vector3::new(1.0, 2.0, 1.5),
            Vector3::zeros(),
            3,
        ))
        .unwrap(),
        ConvexPolytope::from_points(&tessellated_box(Vector3::new(1.0, 2.0, 3.0), 12, 1e-7, 4))
            .unwrap(),
    ];
    let mut r = rng(17);
    for hull in &hulls {
        assert!(hull.vertices().len() > 32);
        let mut dirs: Vec<Vector3> = (0..2000).map(|_| random_unit(&mut r)).collect();
        for i in 0..3 {
            for sign in [1.0, -1.0] {
                let mut d = Vector3::zeros();
                d[i] = sign;
                dirs.push(d);
            }
        }
        for d in dirs {
            let best = hull
                .vertices()
                .iter()
                .map(|v| d.dot(&v.coords))
                .fold(f64::NEG_INFINITY, f64::max);
            let got = d.dot(&hull.local_support_point(&d).coords);
            assert_eq!(got, best, "direction {d:?}");
        }
    }
}

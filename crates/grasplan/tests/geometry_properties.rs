//! Seeded property tests: the three ways of computing ρ agree, and ρ obeys its laws.
//!
//! * Fast path (`ball_vs_shape`, `Object::ball_contact`: exact point distance, eq. 10), general
//!   path (`signed_distance`: GJK + EPA) and the paper's formula (`support_formula_distance`:
//!   eq. 13/16) agree to `AGREE = 1e-7` relative to the pair's scale (sum of bounding radii),
//!   on random pairs from well separated to deep penetration.
//! * ρ(S1^r1, S2^r2) = ρ(S1, S2) − r1 − r2 (eq. 10), invariance under a common rigid motion,
//!   and the support-function laws of Theorem 4.
//!
//! Every generator is seeded (ChaCha8, fixed seeds per test) so a failure reproduces exactly.

use std::f64::consts::PI;
use std::sync::Arc;

use grasplan::geometry::query::ball::ball_vs_shape;
use grasplan::geometry::query::general::pair_scale;
use grasplan::geometry::{
    paper_objects, signed_distance, signed_distance_rounded, support_formula_distance, Ball,
    CappedEllipsoid, Capsule, ConvexPolytope, ConvexShape, Cuboid, Cylinder, DistanceSettings,
    Ellipsoid, Frustum, Isometry3, MinkowskiSum, Object, Part, Point3, Rounded,
    SupportFormulaSettings, SupportMap, Transformed, Vector3,
};
use nalgebra::{Translation3, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Agreement between paths, relative to the pair's scale.
const AGREE: f64 = 1e-7;
/// Random pairs per primitive kind for the fast-vs-general comparison.
const PAIRS_FAST_VS_GENERAL: usize = 10_000;
/// Random pairs per primitive kind on which the (slow) support formula also runs.
const PAIRS_WITH_FORMULA: usize = 10_000;
/// Random pairs per kind for the law tests.
const PAIRS_LAWS: usize = 1_000;

/// A shared shape as a `ConvexShape` value, so that the generic wrappers (`Rounded`,
/// `Transformed`, `MinkowskiSum`) can hold the random shapes.
#[derive(Debug, Clone)]
struct Shared(Arc<dyn ConvexShape>);

impl SupportMap for Shared {
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        self.0.local_support_point(dir)
    }
    fn local_support_function(&self, dir: &Vector3) -> f64 {
        self.0.local_support_function(dir)
    }
}

impl ConvexShape for Shared {
    fn local_point_signed_distance(
        &self,
        point: &Point3,
    ) -> Option<grasplan::geometry::PointProjection> {
        self.0.local_point_signed_distance(point)
    }
    fn kind(&self) -> &'static str {
        self.0.kind()
    }
    fn bounding_radius(&self) -> f64 {
        self.0.bounding_radius()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Ball,
    Ellipsoid,
    Cuboid,
    Polytope,
    Cylinder,
    Capsule,
    Frustum,
    CappedEllipsoid,
}

const KINDS: [Kind; 8] = [
    Kind::Ball,
    Kind::Ellipsoid,
    Kind::Cuboid,
    Kind::Polytope,
    Kind::Cylinder,
    Kind::Capsule,
    Kind::Frustum,
    Kind::CappedEllipsoid,
];

fn size(rng: &mut ChaCha8Rng) -> f64 {
    rng.random_range(0.2..1.5)
}

fn unit_vector(rng: &mut ChaCha8Rng) -> Vector3 {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 1e-3 && n <= 1.0 {
            return v / n;
        }
    }
}

fn random_shape(rng: &mut ChaCha8Rng, kind: Kind) -> Arc<dyn ConvexShape> {
    match kind {
        Kind::Ball => Arc::new(Ball::new(size(rng)).unwrap()),
        Kind::Ellipsoid => {
            Arc::new(Ellipsoid::new(Vector3::new(size(rng), size(rng), size(rng))).unwrap())
        }
        Kind::Cuboid => {
            Arc::new(Cuboid::new(Vector3::new(size(rng), size(rng), size(rng))).unwrap())
        }
        Kind::Polytope => loop {
            let n = rng.random_range(5..14);
            let s = size(rng);
            let pts: Vec<Point3> = (0..n)
                .map(|_| Point3::from(unit_vector(rng) * s * rng.random_range(0.4..1.0)))
                .collect();
            if let Ok(p) = ConvexPolytope::from_points(&pts) {
                return Arc::new(p);
            }
        },
        Kind::Cylinder => Arc::new(Cylinder::new(size(rng), size(rng)).unwrap()),
        Kind::Capsule => Arc::new(Capsule::new(size(rng), size(rng)).unwrap()),
        Kind::Frustum => {
            let (rb, rt) = (size(rng), rng.random_range(0.0..1.5));
            let zb = rng.random_range(-1.5..-0.1);
            let zt = rng.random_range(0.1..1.5);
            Arc::new(Frustum::new(rb, zb, rt, zt).unwrap())
        }
        Kind::CappedEllipsoid => {
            let (a, b) = (size(rng), size(rng));
            let lo = rng.random_range(-1.0..0.2) * b;
            let hi = (lo + rng.random_range(0.1..1.8) * b).min(b);
            Arc::new(CappedEllipsoid::new(a, b, lo, hi).unwrap())
        }
    }
}

fn random_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    UnitQuaternion::from_scaled_axis(unit_vector(rng) * rng.random_range(0.0..PI))
}

fn random_pose(rng: &mut ChaCha8Rng, spread: f64) -> Isometry3 {
    let t = unit_vector(rng) * spread * rng.random_range(0.0..1.0);
    Isometry3::from_parts(Translation3::from(t), random_rotation(rng))
}

/// A pose for S1 relative to S2 at `pose2`, ranging from coincident centres (deepest
/// penetration) to clearly separated, for shapes of bounding radii r1, r2.
fn random_relative_pose(rng: &mut ChaCha8Rng, pose2: &Isometry3, r1: f64, r2: f64) -> Isometry3 {
    let d = rng.random_range(0.0..1.3) * (r1 + r2);
    let t = pose2.translation.vector + unit_vector(rng) * d;
    Isometry3::from_parts(Translation3::from(t), random_rotation(rng))
}

/// The formula's settings in these tests: the defaults (2,000 lattice directions, up to 16
/// local starts). With 1,000 directions, narrow basins of deep penetrations are missed in a
/// few of the 16,000 pairs.
fn formula_settings() -> SupportFormulaSettings {
    SupportFormulaSettings::default()
}

struct Worst {
    what: &'static str,
    rel: f64,
    case: String,
    over: usize,
}

impl Worst {
    fn new(what: &'static str) -> Self {
        Self {
            what,
            rel: 0.0,
            case: String::new(),
            over: 0,
        }
    }
    fn record(&mut self, rel: f64, case: impl FnOnce() -> String) {
        if rel.is_nan() || rel > AGREE {
            self.over += 1;
        }
        if rel.is_nan() || rel > self.rel {
            self.rel = rel;
            self.case = case();
        }
    }
    fn check(&self, tol: f64) {
        assert!(
            self.rel <= tol,
            "{}: {} cases over {AGREE:e}; worst relative disagreement {:e} > {tol:e} for {}",
            self.what,
            self.over,
            self.rel,
            self.case
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Fast path vs general path vs support formula: a ball against each primitive.

#[test]
fn ball_against_each_primitive_fast_general_and_formula_paths_agree() {
    let settings = DistanceSettings::default();
    let formula_settings = formula_settings();
    for (k, kind) in KINDS.into_iter().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + k as u64);
        let mut fast_vs_general = Worst::new("fast vs general");
        let mut formula_vs_fast = Worst::new("formula vs fast");
        let mut deep = 0;
        for i in 0..PAIRS_FAST_VS_GENERAL {
            let shape = random_shape(&mut rng, kind);
            let pose2 = random_pose(&mut rng, 3.0);
            let radius = rng.random_range(0.02..1.2);
            let ball = Ball::new(radius).unwrap();
            let pose1 = random_relative_pose(&mut rng, &pose2, radius, shape.bounding_radius());
            let centre = Point3::from(pose1.translation.vector);
            let fast = ball_vs_shape(&*shape, &pose2, &centre, radius);
            let general = signed_distance(&ball, &pose1, &*shape, &pose2, &settings);
            let scale = pair_scale(&ball, &*shape);
            if fast.dist < -0.25 * scale {
                deep += 1;
            }
            fast_vs_general.record((fast.dist - general.dist).abs() / scale, || {
                format!("{kind:?} #{i}: fast {fast:?} general {general:?} shape {shape:?} pose {pose2:?} centre {centre} r {radius}")
            });
            if i < PAIRS_WITH_FORMULA {
                let f = support_formula_distance(&ball, &pose1, &*shape, &pose2, &formula_settings);
                formula_vs_fast.record((fast.dist - f.dist).abs() / scale, || {
                    format!("{kind:?} #{i}: fast {fast:?} formula {f:?} shape {shape:?}")
                });
            }
        }
        fast_vs_general.check(AGREE);
        formula_vs_fast.check(AGREE);
        assert!(
            deep > PAIRS_FAST_VS_GENERAL / 20,
            "{kind:?}: too few deep penetrations ({deep})"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Witness points: the general path's pair is the exact path's pair (Theorem 5).

/// Agreement of witness points between the general and the exact path, relative to the pair's
/// scale.
const WITNESS_AGREE: f64 = 1e-6;
/// Random pairs per primitive kind for the witness comparison.
const PAIRS_WITNESS: usize = 2_400;
/// Gaps (relative to the pair's scale) at which the ball is placed along the outward normal of
/// a boundary point of the primitive: separated, near touching, touching, penetrating. `None`:
/// a random relative pose, from coincident centres to well separated.
const WITNESS_GAPS: [Option<f64>; 8] = [
    None,
    Some(0.3),
    Some(1e-3),
    Some(1e-9),
    Some(0.0),
    Some(-1e-9),
    Some(-1e-3),
    Some(-0.05),
];

/// Regression: when the supporting set of S2 was flat (a face, a cone's or cylinder's
/// generator) and the pair touched or penetrated, point2 was a vertex of that set (a support
/// point) instead of the contact. For a ball S1 the witnesses are exact: point1 = c − r·ẑ and
/// point2 the projection of the centre on the primitive (`ball_vs_shape`). The boundary points
/// are projections of random points within twice the bounding radius, so faces, edges,
/// vertices, rims and curved parts all occur.
#[test]
fn ball_witnesses_on_the_general_path_equal_the_exact_projection_for_each_primitive() {
    let settings = DistanceSettings::default();
    for (k, kind) in KINDS.into_iter().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(7000 + k as u64);
        let mut point2 = Worst::new("general point2 vs exact projection");
        let mut point1 = Worst::new("general point1 vs c − r·ẑ");
        for i in 0..PAIRS_WITNESS {
            let shape = random_shape(&mut rng, kind);
            let pose2 = random_pose(&mut rng, 3.0);
            let radius = rng.random_range(0.02..1.2);
            let ball = Ball::new(radius).unwrap();
            let scale = pair_scale(&ball, &*shape);
            let gap = WITNESS_GAPS[i % WITNESS_GAPS.len()];
            let pose1 = match gap {
                None => random_relative_pose(&mut rng, &pose2, radius, shape.bounding_radius()),
                Some(gap) => {
                    let q = Point3::from(
                        pose2.translation.vector
                            + unit_vector(&mut rng)
                                * rng.random_range(0.0..2.0)
                                * shape.bounding_radius(),
                    );
                    let foot = ball_vs_shape(&*shape, &pose2, &q, 0.0);
                    let centre = foot.point2 + foot.normal.into_inner() * (radius + gap * scale);
                    Isometry3::from_parts(
                        Translation3::from(centre.coords),
                        random_rotation(&mut rng),
                    )
                }
            };
            let centre = Point3::from(pose1.translation.vector);
            let exact = ball_vs_shape(&*shape, &pose2, &centre, radius);
            let general = signed_distance(&ball, &pose1, &*shape, &pose2, &settings);
            let case = || {
                format!("{kind:?} #{i} gap {gap:?}: exact {exact:?} general {general:?} shape {shape:?} pose {pose2:?} centre {centre} r {radius}")
            };
            point2.record((general.point2 - exact.point2).norm() / scale, case);
            let on_ball = centre - general.normal.into_inner() * radius;
            point1.record((general.point1 - on_ball).norm() / scale, case);
            assert!(
                (general.point1 - general.point2 - general.normal.into_inner() * general.dist)
                    .norm()
                    <= 1e-12 * scale,
                "point1 − point2 ≠ ρ·ẑ: {}",
                case()
            );
        }
        eprintln!(
            "{kind:?}: worst point2 {:.1e}, point1 {:.1e} (relative to the scale)",
            point2.rel, point1.rel
        );
        point2.check(WITNESS_AGREE);
        point1.check(WITNESS_AGREE);
    }
}

// ---------------------------------------------------------------------------------------------
// General path vs support formula: each primitive against other primitives.

#[test]
fn general_path_agrees_with_the_support_formula_for_each_primitive_against_the_others() {
    let settings = DistanceSettings::default();
    let formula_settings = formula_settings();
    for (k, kind) in KINDS.into_iter().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(2000 + k as u64);
        let mut worst = Worst::new("general vs formula");
        let (mut separated, mut penetrating) = (0, 0);
        for i in 0..PAIRS_WITH_FORMULA {
            let other = KINDS[i % KINDS.len()];
            let s1 = random_shape(&mut rng, kind);
            let s2 = random_shape(&mut rng, other);
            let pose2 = random_pose(&mut rng, 3.0);
            let pose1 =
                random_relative_pose(&mut rng, &pose2, s1.bounding_radius(), s2.bounding_radius());
            let g = signed_distance(&*s1, &pose1, &*s2, &pose2, &settings);
            let f = support_formula_distance(&*s1, &pose1, &*s2, &pose2, &formula_settings);
            if g.dist > 0.0 {
                separated += 1;
            } else {
                penetrating += 1;
            }
            let scale = pair_scale(&*s1, &*s2);
            worst.record((g.dist - f.dist).abs() / scale, || {
                format!("{kind:?} vs {other:?} #{i}: general {g:?} formula {f:?} s1 {s1:?} {pose1:?} s2 {s2:?} {pose2:?}")
            });
            // Never NaN, whatever the pair.
            assert!(g.dist.is_finite() && g.normal.into_inner().norm().is_finite());
        }
        worst.check(AGREE);
        assert!(
            separated > 100 && penetrating > 100,
            "{kind:?}: {separated} separated, {penetrating} penetrating"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// The rounding rule, eq. (10).

#[test]
fn rounding_both_shapes_subtracts_both_radii() {
    let settings = DistanceSettings::default();
    for (k, kind) in KINDS.into_iter().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(3000 + k as u64);
        let mut worst = Worst::new("ρ(S1^r1, S2^r2) vs ρ(S1, S2) − r1 − r2");
        for i in 0..PAIRS_LAWS {
            let other = KINDS[(i * 3) % KINDS.len()];
            let s1 = random_shape(&mut rng, kind);
            let s2 = random_shape(&mut rng, other);
            let (r1, r2) = (rng.random_range(0.0..0.5), rng.random_range(0.0..0.5));
            let pose2 = random_pose(&mut rng, 3.0);
            let pose1 =
                random_relative_pose(&mut rng, &pose2, s1.bounding_radius(), s2.bounding_radius());
            let rounded1 = Rounded::new(Shared(s1.clone()), r1).unwrap();
            let rounded2 = Rounded::new(Shared(s2.clone()), r2).unwrap();
            let direct = signed_distance(&rounded1, &pose1, &rounded2, &pose2, &settings);
            let by_rule = signed_distance_rounded(&*s1, &pose1, r1, &*s2, &pose2, r2, &settings);
            let scale = pair_scale(&rounded1, &rounded2);
            worst.record((direct.dist - by_rule.dist).abs() / scale, || {
                format!("{kind:?} vs {other:?} #{i}: direct {direct:?} rule {by_rule:?}")
            });
        }
        worst.check(AGREE);
    }
}

// ---------------------------------------------------------------------------------------------
// Invariance under a common rigid motion.

#[test]
fn signed_distance_is_invariant_under_a_common_rigid_motion() {
    let settings = DistanceSettings::default();
    for (k, kind) in KINDS.into_iter().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(4000 + k as u64);
        let mut worst = Worst::new("ρ after a common rigid motion");
        let mut worst_normal: f64 = 0.0;
        for i in 0..PAIRS_LAWS {
            let other = KINDS[(i * 5) % KINDS.len()];
            let s1 = random_shape(&mut rng, kind);
            let s2 = random_shape(&mut rng, other);
            let pose2 = random_pose(&mut rng, 1.0);
            let pose1 =
                random_relative_pose(&mut rng, &pose2, s1.bounding_radius(), s2.bounding_radius());
            let motion = random_pose(&mut rng, 100.0);
            let c = signed_distance(&*s1, &pose1, &*s2, &pose2, &settings);
            let m = signed_distance(&*s1, &(motion * pose1), &*s2, &(motion * pose2), &settings);
            let scale = pair_scale(&*s1, &*s2);
            worst.record((c.dist - m.dist).abs() / scale, || {
                format!("{kind:?} vs {other:?} #{i}: {c:?} moved {m:?}")
            });
            // The witnesses move with the motion: the moved witness pair is still a pair of
            // support points on the moved supporting planes.
            let n = m.normal.into_inner();
            let h1 = s1.support_function(&(motion * pose1), &(-n));
            let h2 = s2.support_function(&(motion * pose2), &n);
            worst_normal = worst_normal
                .max((-n.dot(&m.point1.coords) - h1).abs() / scale)
                .max((n.dot(&m.point2.coords) - h2).abs() / scale);
        }
        worst.check(AGREE);
        assert!(
            worst_normal < AGREE,
            "{kind:?}: witnesses off their planes by {worst_normal:e}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Objects: eq. (12) through the general path equals `Object::ball_contact`.

#[test]
fn ball_contact_with_the_paper_objects_equals_the_minimum_over_parts_of_the_general_path() {
    let settings = DistanceSettings::default();
    let mut rng = ChaCha8Rng::seed_from_u64(5000);
    for object in [paper_objects::bulb(), paper_objects::bottle()] {
        let scale = object.bounding_radius();
        let mut worst = Worst::new("Object::ball_contact vs eq. (12) on the general path");
        for i in 0..PAIRS_LAWS {
            let radius = rng.random_range(0.5..5.0);
            let centre = Point3::from(unit_vector(&mut rng) * scale * rng.random_range(0.0..1.4));
            let fast = object.ball_contact(&centre, radius);
            let ball = Ball::new(radius).unwrap();
            let general = object
                .parts()
                .iter()
                .map(|part| {
                    signed_distance_rounded(
                        &ball,
                        &Isometry3::translation(centre.x, centre.y, centre.z),
                        0.0,
                        &*part.shape,
                        &part.pose,
                        part.rounding,
                        &settings,
                    )
                    .dist
                })
                .fold(f64::INFINITY, f64::min);
            worst.record(
                (fast.contact.dist - general).abs() / (scale + radius),
                || format!("#{i}: centre {centre} r {radius}: fast {fast:?} general {general}"),
            );
        }
        worst.check(AGREE);
    }
}

// ---------------------------------------------------------------------------------------------
// Support-function laws (Theorem 4).

#[test]
fn support_functions_obey_homogeneity_the_transform_rule_minkowski_sum_and_union_laws() {
    let mut rng = ChaCha8Rng::seed_from_u64(6000);
    const LAW: f64 = 1e-12;
    for (k, kind) in KINDS.into_iter().enumerate() {
        for _ in 0..PAIRS_LAWS {
            let a = random_shape(&mut rng, kind);
            let b = random_shape(&mut rng, KINDS[(k + 3) % KINDS.len()]);
            let z = unit_vector(&mut rng);
            let scale = a.bounding_radius() + b.bounding_radius();
            // Positive homogeneity: p(λz) = λ p(z).
            let lambda = rng.random_range(0.01..100.0);
            let pa = a.local_support_function(&z);
            assert!(
                (a.local_support_function(&(z * lambda)) - lambda * pa).abs()
                    <= LAW * lambda * scale
            );
            // Support points attain the support function and p(z) ≥ zᵀs(z') for any z'.
            let other = unit_vector(&mut rng);
            assert!(z.dot(&a.local_support_point(&other).coords) <= pa + LAW * scale);
            // Transform rule (Theorem 4(4) with a translation): p_{RA+t}(z) = p_A(Rᵀz) + zᵀt.
            let pose = random_pose(&mut rng, 5.0);
            let moved = Transformed::new(Shared(a.clone()), pose).unwrap();
            let expected = a.local_support_function(&(pose.rotation.inverse() * z))
                + z.dot(&pose.translation.vector);
            assert!((moved.local_support_function(&z) - expected).abs() <= LAW * (scale + 5.0));
            // Minkowski sum = sum (Theorem 4(1)).
            let sum = MinkowskiSum::new(Shared(a.clone()), Shared(b.clone()));
            let expected = pa + b.local_support_function(&z);
            assert!((sum.local_support_function(&z) - expected).abs() <= LAW * scale);
            // Union = max (Theorem 4(3)), through an object of two parts.
            let object = Object::new(vec![
                Part::new("a", a.clone(), Isometry3::identity(), 0.0).unwrap(),
                Part::new("b", b.clone(), pose, 0.0).unwrap(),
            ])
            .unwrap();
            let expected = pa.max(b.support_function(&pose, &z));
            assert!((object.support_function(&z) - expected).abs() <= LAW * (scale + 5.0));
        }
    }
}

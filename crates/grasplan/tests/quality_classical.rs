//! The classical metrics (force closure, ε₁, ε∞, GWS volume) against closed forms of
//! symmetric grasps of a cube and a sphere, and against an independent LP along directions
//! (the ray distance max{t : t u ∈ W} of the hull, by the simplex of `grasplan::lp`).

use grasplan::contact::{ContactModel, GraspContact, TangentBasis};
use grasplan::geometry::{Ball, Cuboid, Isometry3, Object, Part, Point3, Vector3};
use grasplan::lp::{sigma_min, SigmaOutcome, SigmaProblem};
use grasplan::quality::classical::{
    classical_metrics, default_torque_scale, hull_metrics, linf_points, primitive_wrenches,
    ClassicalSettings, ScaledWrench,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

const TOL: f64 = 1e-9;

fn contact(p: [f64; 3], n: [f64; 3], mu: f64) -> GraspContact {
    GraspContact::new(Point3::from(p), Vector3::from(n), mu, 10.0).unwrap()
}

fn settings(rho: f64) -> ClassicalSettings {
    ClassicalSettings::with_torque_scale(rho)
}

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= TOL * (1.0 + b.abs()), "{what}: {a} vs {b}");
}

/// Twelve frictionless contacts on the cube [−a, a]³, two on each face, offset by ±b along
/// the next axis (x faces along y, y faces along z, z faces along x).
fn cube_twelve_contacts(a: f64, b: f64) -> Vec<GraspContact> {
    let mut cs = Vec::new();
    for (k, off) in [(0usize, 1usize), (1, 2), (2, 0)] {
        for s in [1.0, -1.0] {
            for o in [b, -b] {
                let mut p = [0.0; 3];
                p[k] = s * a;
                p[off] = o;
                let mut n = [0.0; 3];
                n[k] = -s;
                cs.push(contact(p, n, 0.0));
            }
        }
    }
    cs
}

/// Six frictionless contacts at the face centres of a cube: every moment about the centre is
/// zero, so the primitive wrenches span only the forces: no force closure, ε₁ = ε∞ = 0.
#[test]
fn cube_face_centres_frictionless_are_not_force_closure() {
    let a = 2.0;
    let mut cs = Vec::new();
    for k in 0..3 {
        for s in [1.0, -1.0] {
            let mut p = [0.0; 3];
            p[k] = s * a;
            let mut n = [0.0; 3];
            n[k] = -s;
            cs.push(contact(p, n, 0.0));
        }
    }
    let m = classical_metrics(
        &cs,
        &ContactModel::Frictionless,
        TangentBasis::Centroid,
        &settings(a),
    )
    .unwrap();
    assert!(!m.force_closure);
    assert_eq!(m.eps_l1, 0.0);
    assert_eq!(m.eps_linf, Some(0.0));
    assert_eq!(m.gws_volume, 0.0);
    assert_eq!(m.primitive_wrenches, 6);
}

/// Twelve frictionless contacts on a cube of half-side a, two per face at ±b along a face
/// axis (x faces offset along y, y faces along z, z faces along x). Scaled by ρ, with
/// β = b/ρ, the x faces give (f_x, τ_z) = (±1, ±β) and so on: three rectangles
/// [−1,1]×[−β,β] in orthogonal planes. W₁ is their free sum, whose facets are the sums of
/// one edge of each: ε₁ = 1/√(3 / min(1,β)²) = min(1,β)/√3, and
/// vol₆ = (2!2!2!/6!) (4β)³ = 512β³/720. W∞ is the product of three rhombi
/// (the sums of the segments [0, (±1, ±β)]) with vertices ±(2,0), ±(0,2β):
/// ε∞ = 2β/√(1+β²).
#[test]
fn cube_twelve_frictionless_contacts_closed_forms() {
    let b = 0.5;
    let cs = cube_twelve_contacts(1.0, b);
    for rho in [1.0, 0.8, 0.25] {
        let beta = b / rho;
        let eps1 = beta.min(1.0) / 3f64.sqrt();
        let vol = 512.0 * beta.powi(3) / 720.0;
        let epsinf = 2.0 * beta / (1.0 + beta * beta).sqrt();
        for model in [
            ContactModel::Frictionless,
            // μ = 0: the edges all collapse onto the normal (duplicate points).
            ContactModel::LinearizedFriction { edges: 4 },
        ] {
            let m = classical_metrics(&cs, &model, TangentBasis::Centroid, &settings(rho)).unwrap();
            let what = format!("ρ = {rho}, {model:?}");
            assert!(m.force_closure, "{what}");
            close(m.eps_l1, eps1, &format!("ε₁, {what}"));
            close(m.force_closure_margin, eps1, &format!("margin, {what}"));
            close(m.gws_volume, vol, &format!("volume, {what}"));
            close(m.eps_linf.unwrap(), epsinf, &format!("ε∞, {what}"));
            assert_eq!(m.torque_scale, rho);
        }
    }
}

/// A removed contact breaks the cube's closure: eleven of the twelve contacts leave a
/// direction (the missing one's force-and-moment) unresisted.
#[test]
fn cube_with_one_contact_removed_is_not_force_closure() {
    let mut cs = cube_twelve_contacts(1.0, 0.5);
    cs.pop();
    let m = classical_metrics(
        &cs,
        &ContactModel::Frictionless,
        TangentBasis::Centroid,
        &settings(1.0),
    )
    .unwrap();
    assert!(!m.force_closure);
    assert!(
        m.force_closure_margin <= 1e-12,
        "{}",
        m.force_closure_margin
    );
    assert_eq!(m.eps_l1, 0.0);
    assert_eq!(m.eps_linf, Some(0.0));
}

/// Frictionless contacts on a sphere push through its centre: no moment, never force
/// closure, however many.
#[test]
fn sphere_frictionless_contacts_are_never_force_closure() {
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let r = 3.0;
    let cs: Vec<GraspContact> = (0..12)
        .map(|_| {
            let d = random_unit(&mut rng);
            contact((d * r).into(), (-d).into(), 0.0)
        })
        .collect();
    let m = classical_metrics(
        &cs,
        &ContactModel::Frictionless,
        TangentBasis::Centroid,
        &settings(r),
    )
    .unwrap();
    assert!(!m.force_closure);
    assert_eq!((m.eps_l1, m.gws_volume), (0.0, 0.0));
}

/// Two antipodal point contacts with friction on a sphere cannot resist a torsion about
/// their axis (rank 5): no force closure. With soft fingers (torsion γ) they can.
#[test]
fn sphere_antipodal_friction_closure_needs_torsion() {
    let r = 2.0;
    let cs = vec![
        contact([0.0, 0.0, r], [0.0, 0.0, -1.0], 0.5),
        contact([0.0, 0.0, -r], [0.0, 0.0, 1.0], 0.5),
    ];
    let point = classical_metrics(
        &cs,
        &ContactModel::LinearizedFriction { edges: 8 },
        TangentBasis::Centroid,
        &settings(r),
    )
    .unwrap();
    assert!(!point.force_closure);
    assert_eq!(point.eps_l1, 0.0);
    let soft = classical_metrics(
        &cs,
        &ContactModel::SoftFinger {
            edges: 8,
            torsion_coefficient: 0.3,
        },
        TangentBasis::Centroid,
        &settings(r),
    )
    .unwrap();
    assert!(soft.force_closure);
    assert!(soft.eps_l1 > 0.0 && soft.eps_linf.unwrap() >= soft.eps_l1);
}

fn random_unit<R: Rng>(rng: &mut R) -> Vector3 {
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

fn random_u6<R: Rng>(rng: &mut R) -> ScaledWrench {
    let v = ScaledWrench::from_fn(|_, _| rng.random_range(-1.0..1.0));
    v / v.norm()
}

/// The ray distance max{t : t u ∈ W} of the hull W = {Σλ_j w_j : λ ≥ 0, Σ_{j∈i} λ_j ≤ 1}
/// (one group: W₁; a group per contact: W∞) as 1/σ for σ = min max_i Σ_{j∈i} λ_j s.t.
/// Σ λ_j w_j = u: the simplex of `grasplan::lp`, independent of qhull.
fn ray_distance(sets: &[Vec<ScaledWrench>], per_contact: bool, u: &ScaledWrench) -> f64 {
    let cols: Vec<ScaledWrench> = sets.iter().flatten().copied().collect();
    let groups: Vec<usize> = sets
        .iter()
        .enumerate()
        .flat_map(|(i, s)| std::iter::repeat_n(if per_contact { i } else { 0 }, s.len()))
        .collect();
    let n = if per_contact { sets.len() } else { 1 };
    let problem = SigmaProblem::new(
        nalgebra::Matrix6xX::from_columns(&cols),
        groups,
        vec![1.0; cols.len()],
        n,
    )
    .unwrap();
    match sigma_min(&problem, u).unwrap() {
        SigmaOutcome::Optimal { sigma } => 1.0 / sigma,
        other => panic!("the ray LP: {other:?}"),
    }
}

/// Random frictional grasps (3 contacts of 4 to 6 edges or 4 of 4 edges, near a sphere, ρ varied): ε from
/// qhull's nearest facet equals the LP's ray distance along that facet's normal to 1e-9, and
/// no ray distance along 200 random directions is below it (the LP's min over directions
/// bounds ε from above and meets it at the nearest facet). For W₁ and W∞ alike.
#[test]
fn random_grasps_agree_with_the_ray_lp() {
    let mut rng = ChaCha8Rng::seed_from_u64(1818);
    let mut checked = 0;
    while checked < 8 {
        let m = rng.random_range(3..=4);
        let edges = if m == 3 { rng.random_range(4..=6) } else { 4 };
        let r = rng.random_range(0.5..3.0);
        let cs: Vec<GraspContact> = (0..m)
            .map(|_| {
                let d = random_unit(&mut rng);
                let tilt = random_unit(&mut rng) * 0.3;
                let n = -(d + tilt).normalize();
                contact((d * r).into(), n.into(), rng.random_range(0.3..0.8))
            })
            .collect();
        let rho = r * rng.random_range(0.5..2.0);
        let s = settings(rho);
        let model = ContactModel::LinearizedFriction { edges };
        let sets = primitive_wrenches(&cs, &model, TangentBasis::Centroid, &s).unwrap();
        let all: Vec<ScaledWrench> = sets.iter().flatten().copied().collect();
        let l1 = hull_metrics(&all).unwrap();
        if !(l1.full_dimensional && l1.margin > 1e-6) {
            continue;
        }
        let metrics = classical_metrics(&cs, &model, TangentBasis::Centroid, &s).unwrap();
        assert!(metrics.force_closure);
        close(metrics.eps_l1, l1.margin, "ε₁ of classical_metrics");
        close(
            ray_distance(&sets, false, &l1.nearest_normal),
            l1.margin,
            "ε₁ vs the ray LP at the nearest facet",
        );
        let linf = hull_metrics(&linf_points(&sets, 1_000_000).unwrap().unwrap()).unwrap();
        close(
            metrics.eps_linf.unwrap(),
            linf.margin,
            "ε∞ of classical_metrics",
        );
        close(
            ray_distance(&sets, true, &linf.nearest_normal),
            linf.margin,
            "ε∞ vs the ray LP at the nearest facet",
        );
        assert!(linf.margin >= l1.margin - TOL, "W₁ ⊂ W∞");
        for _ in 0..200 {
            let u = random_u6(&mut rng);
            let t1 = ray_distance(&sets, false, &u);
            let tinf = ray_distance(&sets, true, &u);
            assert!(t1 >= l1.margin - TOL, "ε₁ {} above a ray {t1}", l1.margin);
            assert!(
                tinf >= linf.margin - TOL,
                "ε∞ {} above a ray {tinf}",
                linf.margin
            );
        }
        checked += 1;
    }
}

/// The default torque scale of a box is its half-diagonal (the support points include its
/// vertices, its centroid is its centre), of a ball about its radius.
#[test]
fn default_torque_scale_of_a_box_and_a_ball() {
    let pose = Isometry3::translation(1.0, -2.0, 0.5);
    let cuboid = Cuboid::new(Vector3::new(1.0, 2.0, 3.0)).unwrap();
    let boxed = Object::new(vec![Part::new("box", Arc::new(cuboid), pose, 0.0).unwrap()]).unwrap();
    close(
        default_torque_scale(&boxed).unwrap(),
        14f64.sqrt(),
        "the box's ρ",
    );
    let ball = Object::new(vec![Part::new(
        "ball",
        Arc::new(Ball::new(2.0).unwrap()),
        pose,
        0.0,
    )
    .unwrap()])
    .unwrap();
    let rho = default_torque_scale(&ball).unwrap();
    assert!((rho - 2.0).abs() < 1e-9, "the ball's ρ {rho}");
    // Two boxes (half extents 1, 1, 1 and 1, 2, 1), centres 4 apart on x: the centroid
    // of volume lies between them, nearer the bigger one.
    let small = Cuboid::new(Vector3::new(1.0, 1.0, 1.0)).unwrap();
    let big = Cuboid::new(Vector3::new(1.0, 2.0, 1.0)).unwrap();
    let pair = Object::new(vec![
        Part::new("small", Arc::new(small), Isometry3::identity(), 0.0).unwrap(),
        Part::new(
            "big",
            Arc::new(big),
            Isometry3::translation(4.0, 0.0, 0.0),
            0.0,
        )
        .unwrap(),
    ])
    .unwrap();
    // Volumes 8 and 16: centroid x = (0·8 + 4·16)/24 = 8/3. Farthest vertex: the small
    // cube's (−1, ±1, ±1), at √((11/3)² + 1 + 1).
    let want = ((11.0f64 / 3.0).powi(2) + 2.0).sqrt();
    close(
        default_torque_scale(&pair).unwrap(),
        want,
        "the two cubes' ρ",
    );
}

/// Bad settings are errors, not numbers.
#[test]
fn bad_torque_scale_is_an_error() {
    let cs = vec![contact([0.0, 0.0, 1.0], [0.0, 0.0, -1.0], 0.5)];
    for rho in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(classical_metrics(
            &cs,
            &ContactModel::PAPER,
            TangentBasis::Centroid,
            &settings(rho)
        )
        .is_err());
    }
}

/// ε∞ is computed up to `linf_point_limit` points of the Minkowski sum, counted before any
/// reduction (Π (l_i + 1)), and left `None` past it without building a hull: four contacts of
/// 10 edges (11⁴ = 14,641 points) are past the default limit, three (1,331) are not, and the
/// same three are past a limit of 1,330.
#[test]
fn linf_is_none_past_the_point_limit_counted_before_reduction() {
    let r = 1.0;
    let four = vec![
        contact([r, 0.0, 0.0], [-1.0, 0.0, 0.0], 0.5),
        contact([-r, 0.0, 0.0], [1.0, 0.0, 0.0], 0.5),
        contact([0.0, r, 0.0], [0.0, -1.0, 0.0], 0.5),
        contact([0.0, 0.0, r], [0.0, 0.0, -1.0], 0.5),
    ];
    let model = ContactModel::LinearizedFriction { edges: 10 };
    let run = |cs: &[GraspContact], s: &ClassicalSettings| {
        classical_metrics(cs, &model, TangentBasis::Centroid, s).unwrap()
    };
    let m4 = run(&four, &settings(r));
    assert_eq!((m4.eps_linf, m4.linf_points), (None, 0));
    assert!(m4.eps_l1 > 0.0);
    let m3 = run(&four[..3], &settings(r));
    assert!(m3.eps_linf.is_some());
    assert!(m3.linf_points > 0 && m3.linf_points <= 1_331);
    let tight = ClassicalSettings {
        linf_point_limit: 1_330,
        ..settings(r)
    };
    assert_eq!(run(&four[..3], &tight).eps_linf, None);
    let sets =
        primitive_wrenches(&four[..3], &model, TangentBasis::Centroid, &settings(r)).unwrap();
    assert!(linf_points(&sets, 1_330).unwrap().is_none());
    assert!(linf_points(&sets, 1_331).unwrap().is_some());
}

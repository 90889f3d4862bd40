//! σ_min: the simplex against clarabel, the exact cone against the linearised one, and the
//! compact LP against the paper's dual (31).

mod quality_fixtures;

use grasplan::contact::{wrench_generators, ContactModel, GraspContact, TangentBasis};
use grasplan::geometry::{Point3, Vector3};
use grasplan::quality::{reference, sigma_min, GraspEvaluator, QualitySettings, SigmaMin};
use quality_fixtures::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Simplex vs clarabel (tolerance 1e-11): agreement to 1e-7 relative.
const REL: f64 = 1e-7;

fn agree(a: SigmaMin, b: SigmaMin, what: &str) {
    match (a, b) {
        (SigmaMin::Equilibrated { sigma: x }, SigmaMin::Equilibrated { sigma: y }) => {
            assert!((x - y).abs() <= REL * (1.0 + x.abs()), "{what}: {x} vs {y}")
        }
        (SigmaMin::CannotEquilibrate, SigmaMin::CannotEquilibrate) => {}
        _ => panic!("{what}: feasibility differs: {a:?} vs {b:?}"),
    }
}

fn degenerate_grasp<R: Rng>(rng: &mut R, case: usize) -> Vec<GraspContact> {
    match case % 4 {
        // contacts on a line
        0 => (0..3)
            .map(|i| {
                GraspContact::new(
                    Point3::new(0.0, 0.0, 10.0 * i as f64 - 10.0),
                    unit(rng),
                    0.3,
                    10.0,
                )
                .unwrap()
            })
            .collect(),
        // μ = 0
        1 => random_grasp(rng, 4)
            .into_iter()
            .map(|mut c| {
                c.mu = 0.0;
                c
            })
            .collect(),
        // a single contact
        2 => random_grasp(rng, 1),
        // two opposite contacts
        _ => vec![
            GraspContact::new(Point3::new(20.0, 0.0, 0.0), -Vector3::x(), 0.4, 10.0).unwrap(),
            GraspContact::new(Point3::new(-20.0, 0.0, 0.0), Vector3::x(), 0.4, 10.0).unwrap(),
        ],
    }
}

#[test]
fn simplex_agrees_with_clarabel_on_random_and_degenerate_grasps() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let settings = QualitySettings::default();
    let mut infeasible = 0;
    for case in 0..1500 {
        let g = if case % 5 == 4 {
            degenerate_grasp(&mut rng, case / 5)
        } else {
            let m = rng.random_range(2..=5);
            random_grasp(&mut rng, m)
        };
        let gen = wrench_generators(&g, &settings.model, settings.tangent_basis).unwrap();
        let mut ev = GraspEvaluator::new(&g, &settings).unwrap();
        for k in 0..4 {
            let w = match k {
                0 => random_wrench(&mut rng, 5.0),
                1 => grasplan::contact::Wrench::zeros(),
                _ => random_wrench(&mut rng, 1.0),
            };
            let simplex = if k == 3 {
                ev.sigma_warm(&w).unwrap()
            } else {
                ev.sigma_cold(&w).unwrap()
            };
            let clarabel = reference::sigma_min_lp(&gen, &-w).unwrap();
            if clarabel == SigmaMin::CannotEquilibrate {
                infeasible += 1;
            }
            agree(simplex, clarabel, &format!("case {case} wrench {k}"));
        }
    }
    assert!(
        infeasible > 100,
        "the sample must contain infeasible cases ({infeasible})"
    );
}

#[test]
fn exact_cone_needs_no_more_force_than_the_inscribed_linearised_cone() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for case in 0..300 {
        let g = random_grasp(&mut rng, 4);
        let w = random_wrench(&mut rng, 3.0);
        let lin = sigma_min(
            &g,
            &ContactModel::LinearizedFriction { edges: 8 },
            TangentBasis::Centroid,
            &w,
        )
        .unwrap();
        let exact = sigma_min(&g, &ContactModel::ExactCone, TangentBasis::Centroid, &w).unwrap();
        match (exact, lin) {
            (SigmaMin::Equilibrated { sigma: e }, SigmaMin::Equilibrated { sigma: l }) => {
                assert!(
                    e <= l * (1.0 + 1e-7) + 1e-9,
                    "case {case}: exact {e} > linearised {l}"
                )
            }
            (_, SigmaMin::CannotEquilibrate) => {}
            (SigmaMin::CannotEquilibrate, SigmaMin::Equilibrated { .. }) => {
                panic!("case {case}: exact cone infeasible, linearised feasible")
            }
        }
    }
}

#[test]
fn exact_cone_on_two_opposite_contacts_is_analytic() {
    // Two contacts squeezing along x; an external force F along y is held by friction:
    // 2 μ f_n = F → σ = F / (2 μ f^U).
    let g = vec![
        GraspContact::new(Point3::new(20.0, 0.0, 0.0), -Vector3::x(), 0.5, 10.0).unwrap(),
        GraspContact::new(Point3::new(-20.0, 0.0, 0.0), Vector3::x(), 0.5, 10.0).unwrap(),
    ];
    let w = grasplan::contact::Wrench::new(0.0, 4.0, 0.0, 0.0, 0.0, 0.0);
    let s = sigma_min(&g, &ContactModel::ExactCone, TangentBasis::Centroid, &w).unwrap();
    assert!((s.sigma().unwrap() - 0.4).abs() < 1e-8, "{s:?}");
    let w = grasplan::contact::Wrench::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let s = sigma_min(&g, &ContactModel::Frictionless, TangentBasis::Centroid, &w).unwrap();
    assert!((s.sigma().unwrap() - 0.1).abs() < 1e-12, "{s:?}");
    let w = grasplan::contact::Wrench::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
    let s = sigma_min(&g, &ContactModel::Frictionless, TangentBasis::Centroid, &w).unwrap();
    assert_eq!(s, SigmaMin::CannotEquilibrate);
}

#[test]
fn compact_lp_agrees_with_the_papers_dual_31_on_the_bulb() {
    // (l+1)^m − 1 = 14 640 Minkowski points for m = 4, l = 10 (eq. 30).
    let settings = paper_settings();
    let task = bulb_task(1.0);
    for g in [bulb_grasp_a(), bulb_grasp_b()] {
        let gen = wrench_generators(&g, &settings.model, settings.tangent_basis).unwrap();
        assert_eq!(reference::minkowski_points(&gen).len(), 14_640);
        let mut ev = GraspEvaluator::new(&g, &settings).unwrap();
        for k in [0, 121, 179, 197, 420] {
            let w = task.samples()[k].wrench;
            agree(
                ev.sigma_cold(&w).unwrap(),
                reference::sigma_min_dual31(&gen, &-w).unwrap(),
                &format!("sample {k}"),
            );
        }
    }
}

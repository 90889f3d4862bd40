//! Q is a physical quantity: unchanged by a change of length unit (mm ↔ m, moments with
//! it) and, with the default tangent basis or exact cones, by moving and rotating the
//! object's frame (forces rotate, moments rotate and pick up p × f).

mod quality_fixtures;

use grasplan::contact::{ContactModel, GraspContact, TangentBasis, Wrench};
use grasplan::geometry::{Point3, Vector3};
use grasplan::quality::{q, Quality, QualitySettings};
use grasplan::task::Task;
use nalgebra::{Rotation3, Unit};
use quality_fixtures::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Relative tolerance for the simplex (linearised and soft-finger models).
const REL_LP: f64 = 1e-9;
/// Relative tolerance for the exact cone: clarabel stops at gaps of 1e-11 (see
/// `reference::CLARABEL_TOLERANCE`), so agreement is tested to 1e-8.
const REL_SOCP: f64 = 1e-8;

fn random_task<R: Rng>(rng: &mut R) -> Task {
    Task::from_vertices("random", (0..25).map(|_| random_wrench(rng, 1.5)).collect()).unwrap()
}

fn same(a: &Quality, b: &Quality, rel: f64, what: &str) {
    match (a, b) {
        (
            Quality::Holds {
                q: x,
                critical_index: i,
                ..
            },
            Quality::Holds {
                q: y,
                critical_index: j,
                ..
            },
        ) => {
            assert!((x - y).abs() <= rel * x.abs(), "{what}: {x} vs {y}");
            let _ = (i, j); // near-ties may pick a different critical sample
        }
        (
            Quality::CannotHold {
                first_failing_index: i,
            },
            Quality::CannotHold {
                first_failing_index: j,
            },
        ) => {
            assert_eq!(i, j, "{what}")
        }
        _ => panic!("{what}: {a:?} vs {b:?}"),
    }
}

fn models() -> [(ContactModel, f64); 3] {
    [
        (ContactModel::LinearizedFriction { edges: 10 }, REL_LP),
        (
            ContactModel::SoftFinger {
                edges: 6,
                torsion_coefficient: 1.5,
            },
            REL_LP,
        ),
        (ContactModel::ExactCone, REL_SOCP),
    ]
}

#[test]
fn q_is_unchanged_by_converting_mm_to_m() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut holds = 0;
    for case in 0..60 {
        let g = random_grasp(&mut rng, 4);
        let task = random_task(&mut rng);
        let g_m: Vec<GraspContact> = g
            .iter()
            .map(|c| GraspContact {
                position: c.position * 1e-3,
                ..c.clone()
            })
            .collect();
        let task_m = task.scaled_lengths(1e-3);
        for (model, rel) in models() {
            for basis in [TangentBasis::Centroid, TangentBasis::Paper] {
                let s = QualitySettings {
                    model,
                    tangent_basis: basis,
                    ..QualitySettings::default()
                };
                let s_m = QualitySettings {
                    model: model.scaled(1e-3),
                    ..s
                };
                let a = q(&g, &s, &task).unwrap();
                let b = q(&g_m, &s_m, &task_m).unwrap();
                holds += a.value().is_some() as usize;
                same(&a, &b, rel, &format!("case {case} {model:?} {basis:?}"));
            }
        }
    }
    assert!(holds > 60, "too few grasps hold ({holds})");
}

#[test]
fn q_is_unchanged_by_moving_and_rotating_the_object_frame() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut holds = 0;
    for case in 0..60 {
        let g = random_grasp(&mut rng, 4);
        let task = random_task(&mut rng);
        let axis = Unit::new_normalize(unit(&mut rng));
        let rot = Rotation3::from_axis_angle(&axis, rng.random_range(0.0..std::f64::consts::TAU));
        let p = unit(&mut rng) * rng.random_range(0.0..100.0);
        let g2: Vec<GraspContact> = g
            .iter()
            .map(|c| {
                GraspContact::new(
                    Point3::from(rot * c.position.coords + p),
                    rot * c.inward_normal.into_inner(),
                    c.mu,
                    c.f_max,
                )
                .unwrap()
            })
            .collect();
        let task2 = task.map_wrenches(|w| {
            let f = rot * Vector3::new(w[0], w[1], w[2]);
            let m = rot * Vector3::new(w[3], w[4], w[5]) + p.cross(&f);
            Wrench::new(f.x, f.y, f.z, m.x, m.y, m.z)
        });
        for (model, rel) in models() {
            let s = QualitySettings {
                model,
                tangent_basis: TangentBasis::Centroid,
                ..QualitySettings::default()
            };
            let a = q(&g, &s, &task).unwrap();
            holds += a.value().is_some() as usize;
            same(
                &a,
                &q(&g2, &s, &task2).unwrap(),
                rel,
                &format!("case {case} {model:?}"),
            );
        }
    }
    assert!(holds > 30, "too few grasps hold ({holds})");
}

#[test]
fn paper_basis_depends_on_the_frame_but_exact_cones_do_not() {
    // The documented reason the default is not `Paper`: rotating Ĝᵃ of the bulb about z
    // changes Q with the paper's basis (l = 10) by more than 1e-6.
    let tips: Vec<GraspContact> = bulb_grasp_a()
        .into_iter()
        .map(|mut c| {
            c.tangent = None;
            c
        })
        .collect();
    let task = bulb_task(1.0);
    let rot = Rotation3::from_axis_angle(&Vector3::x_axis(), 0.7);
    let tips2: Vec<GraspContact> = tips
        .iter()
        .map(|c| {
            GraspContact::new(
                Point3::from(rot * c.position.coords),
                rot * c.inward_normal.into_inner(),
                c.mu,
                c.f_max,
            )
            .unwrap()
        })
        .collect();
    let task2 = task.map_wrenches(|w| {
        let f = rot * Vector3::new(w[0], w[1], w[2]);
        let m = rot * Vector3::new(w[3], w[4], w[5]);
        Wrench::new(f.x, f.y, f.z, m.x, m.y, m.z)
    });
    let paper = QualitySettings {
        tangent_basis: TangentBasis::Paper,
        ..QualitySettings::default()
    };
    let (a, b) = (
        q(&tips, &paper, &task).unwrap().value().unwrap(),
        q(&tips2, &paper, &task2).unwrap().value().unwrap(),
    );
    assert!((a - b).abs() > 1e-6 * a, "{a} vs {b}");
    let exact = QualitySettings {
        model: ContactModel::ExactCone,
        ..paper
    };
    let (a, b) = (
        q(&tips, &exact, &task).unwrap().value().unwrap(),
        q(&tips2, &exact, &task2).unwrap().value().unwrap(),
    );
    assert!((a - b).abs() <= REL_SOCP * a, "{a} vs {b}");
}

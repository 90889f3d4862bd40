//! Q's outcomes: the critical sample, recorded σ's, "cannot hold" with the first failing
//! sample (never a magic −1), and warm starts giving the cold-start values.

mod quality_fixtures;

use grasplan::contact::{ContactModel, GraspContact, TangentBasis, Wrench};
use grasplan::geometry::{Point3, Vector3};
use grasplan::quality::{q, GraspEvaluator, Quality, QualitySettings, SigmaMin};
use grasplan::task::Task;
use quality_fixtures::*;

#[test]
fn recorded_sigmas_have_their_maximum_at_the_critical_sample() {
    let s = QualitySettings {
        record_sigmas: true,
        ..paper_settings()
    };
    let Quality::Holds {
        q: qv,
        critical_index,
        sigmas,
    } = q(&bulb_grasp_a(), &s, &bulb_task(1.0)).unwrap()
    else {
        panic!("the bulb grasp holds its task")
    };
    let sigmas = sigmas.unwrap();
    assert_eq!(sigmas.len(), 500);
    assert_eq!(sigmas[critical_index], qv);
    let first_max = sigmas.iter().position(|v| *v == qv).unwrap();
    assert_eq!(first_max, critical_index, "lowest index among ties");
    assert!(sigmas.iter().all(|v| *v <= qv));
}

#[test]
fn warm_started_sigmas_equal_cold_ones_along_the_bulb_task() {
    let s = QualitySettings {
        record_sigmas: true,
        ..paper_settings()
    };
    let task = bulb_task(-1.0);
    let Quality::Holds { sigmas, .. } = q(&bulb_grasp_b(), &s, &task).unwrap() else {
        panic!()
    };
    let mut cold = GraspEvaluator::new(&bulb_grasp_b(), &s).unwrap();
    for (k, (sample, warm)) in task.samples().iter().zip(sigmas.unwrap()).enumerate() {
        let c = cold.sigma_cold(&sample.wrench).unwrap().sigma().unwrap();
        assert!(
            (c - warm).abs() <= 1e-9 * c,
            "k = {k}: cold {c} warm {warm}"
        );
    }
}

#[test]
fn a_task_the_grasp_cannot_hold_reports_the_first_failing_sample() {
    // Two opposite frictionless contacts along x hold any f_x but no f_y.
    let g = vec![
        GraspContact::new(Point3::new(20.0, 0.0, 0.0), -Vector3::x(), 0.0, 10.0).unwrap(),
        GraspContact::new(Point3::new(-20.0, 0.0, 0.0), Vector3::x(), 0.0, 10.0).unwrap(),
    ];
    let task = Task::from_vertices(
        "w",
        vec![
            Wrench::new(3.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            Wrench::new(-5.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            Wrench::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0),
            Wrench::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        ],
    )
    .unwrap();
    for model in [
        ContactModel::Frictionless,
        ContactModel::PAPER,
        ContactModel::ExactCone,
    ] {
        let s = QualitySettings {
            model,
            tangent_basis: TangentBasis::Centroid,
            ..QualitySettings::default()
        };
        assert_eq!(
            q(&g, &s, &task).unwrap(),
            Quality::CannotHold {
                first_failing_index: 2
            },
            "{model:?}"
        );
    }
    // and the samples before it are σ = |f_x| / f^U
    let s = QualitySettings {
        model: ContactModel::Frictionless,
        ..QualitySettings::default()
    };
    let mut ev = GraspEvaluator::new(&g, &s).unwrap();
    let sig = ev.sigma_cold(&task.samples()[1].wrench).unwrap();
    assert!(matches!(sig, SigmaMin::Equilibrated { sigma } if (sigma - 0.5).abs() < 1e-12));
}

#[test]
fn soft_finger_torsion_holds_a_twist_a_point_contact_cannot() {
    // One contact pushing up against a pure downward force plus a twist about its normal.
    let g = vec![GraspContact::new(Point3::origin(), Vector3::z(), 0.3, 10.0).unwrap()];
    let task = Task::from_vertices("w", vec![Wrench::new(0.0, 0.0, -2.0, 0.0, 0.0, 1.0)]).unwrap();
    let point = QualitySettings::default();
    assert_eq!(
        q(&g, &point, &task).unwrap(),
        Quality::CannotHold {
            first_failing_index: 0
        }
    );
    let soft = QualitySettings {
        model: ContactModel::SoftFinger {
            edges: 8,
            torsion_coefficient: 2.0,
        },
        ..point
    };
    // f_n = 2 N is needed for the force; |m_n| = 1 N·mm ≤ γ f_n, so σ = 0.2.
    let v = q(&g, &soft, &task).unwrap().value().unwrap();
    assert!((v - 0.2).abs() < 1e-12, "{v}");
}

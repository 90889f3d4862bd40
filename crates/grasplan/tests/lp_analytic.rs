//! Closed-form cases of the σ_min LP (tolerance 1e-12 relative unless stated).

use grasplan::lp::{
    reference::sigma_min_clarabel, LpError, SigmaOutcome, SigmaProblem, SigmaSolver,
    SimplexSettings, Wrench,
};
use nalgebra::{Matrix6xX, Vector3};

const TOL: f64 = 1e-12;

fn wrench(r: Vector3<f64>, f: Vector3<f64>) -> [f64; 6] {
    let m = r.cross(&f);
    [f.x, f.y, f.z, m.x, m.y, m.z]
}

fn problem(cols: &[[f64; 6]], groups: &[usize], num_groups: usize) -> SigmaProblem {
    let m = Matrix6xX::from_fn(cols.len(), |i, j| cols[j][i]);
    SigmaProblem::with_unit_weights(m, groups.to_vec(), num_groups).unwrap()
}

fn solver(p: &SigmaProblem) -> SigmaSolver {
    SigmaSolver::new(p, SimplexSettings::default()).unwrap()
}

fn w(v: [f64; 6]) -> Wrench {
    Wrench::from_column_slice(&v)
}

/// Contacts at (∓1, 0, 0) with inward normals ±x, frictionless.
fn opposing_frictionless() -> SigmaProblem {
    let c1 = wrench(Vector3::new(-1.0, 0.0, 0.0), Vector3::x());
    let c2 = wrench(Vector3::new(1.0, 0.0, 0.0), -Vector3::x());
    problem(&[c1, c2], &[0, 1], 2)
}

/// Same contacts with a 4-edge friction pyramid (edges n ± μz, n ± μy).
fn opposing_frictional(mu: f64) -> SigmaProblem {
    let mut cols = Vec::new();
    let mut groups = Vec::new();
    for (g, (x, n)) in [(-1.0, 1.0), (1.0, -1.0)].into_iter().enumerate() {
        let r = Vector3::new(x, 0.0, 0.0);
        let nv = Vector3::new(n, 0.0, 0.0);
        for t in [Vector3::z(), -Vector3::z(), Vector3::y(), -Vector3::y()] {
            cols.push(wrench(r, nv + mu * t));
            groups.push(g);
        }
    }
    problem(&cols, &groups, 2)
}

#[test]
fn opposing_frictionless_push_along_the_axis_needs_the_force_itself() {
    let p = opposing_frictionless();
    let mut s = solver(&p);
    for f in [3.0, -2.5, 1e-6, 1e6] {
        let out = s.solve_cold(&w([f, 0.0, 0.0, 0.0, 0.0, 0.0])).unwrap();
        let sigma = out.sigma().expect("feasible");
        assert!((sigma - f.abs()).abs() <= TOL * f.abs(), "{f}: {sigma}");
        let lambda = s.lambda().unwrap();
        let expect = if f > 0.0 { [f, 0.0] } else { [0.0, -f] };
        for j in 0..2 {
            assert!((lambda[j] - expect[j]).abs() <= TOL * f.abs());
        }
    }
}

#[test]
fn opposing_frictionless_cannot_resist_a_sideways_force_or_any_torque() {
    let p = opposing_frictionless();
    let mut s = solver(&p);
    for b in [
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, 0.0, 1e-3, 0.0, 0.0],
    ] {
        assert_eq!(s.solve_cold(&w(b)).unwrap(), SigmaOutcome::Infeasible);
        let z = s.infeasibility_certificate().unwrap();
        assert!(w(b).dot(&z) > 0.0);
        for j in 0..2 {
            assert!(p.columns().column(j).dot(&z) <= 1e-12);
        }
        assert_eq!(s.solve_warm(&w(b)).unwrap(), SigmaOutcome::Infeasible);
    }
}

#[test]
fn zero_wrench_needs_zero_force() {
    let p = opposing_frictional(0.3);
    let mut s = solver(&p);
    assert_eq!(
        s.solve_cold(&Wrench::zeros()).unwrap(),
        SigmaOutcome::Optimal { sigma: 0.0 }
    );
    assert_eq!(s.lambda().unwrap(), vec![0.0; 8]);
    assert_eq!(
        s.solve_warm(&Wrench::zeros()).unwrap(),
        SigmaOutcome::Optimal { sigma: 0.0 }
    );
}

#[test]
fn frictional_pinch_holds_weight_with_normal_force_weight_over_two_mu() {
    for mu in [0.1, 0.2, 0.5, 1.0] {
        let p = opposing_frictional(mu);
        let mut s = solver(&p);
        for weight in [1.0, 9.81, 250.0] {
            let b = w([0.0, 0.0, weight, 0.0, 0.0, 0.0]);
            let sigma = s.solve_cold(&b).unwrap().sigma().unwrap();
            let expect = weight / (2.0 * mu);
            assert!(
                (sigma - expect).abs() <= TOL * expect,
                "{mu} {weight}: {sigma}"
            );
            let warm = s.solve_warm(&b).unwrap().sigma().unwrap();
            assert!((warm - expect).abs() <= TOL * expect);
            assert!(s.stats().warm_zero_pivot);
        }
    }
}

#[test]
fn single_frictional_contact_pushes_along_its_normal_and_no_further_than_its_cone() {
    // Contact at the origin, normal z, 10 edges n + μ(cos θ x + sin θ y).
    let mu = 0.2;
    let l = 10;
    let cols: Vec<[f64; 6]> = (0..l)
        .map(|h| {
            let th = 2.0 * std::f64::consts::PI * h as f64 / l as f64;
            wrench(
                Vector3::zeros(),
                Vector3::new(mu * th.cos(), mu * th.sin(), 1.0),
            )
        })
        .collect();
    let p = problem(&cols, &vec![0; l], 1);
    let mut s = solver(&p);
    let sigma = s
        .solve_cold(&w([0.0, 0.0, 7.0, 0.0, 0.0, 0.0]))
        .unwrap()
        .sigma()
        .unwrap();
    assert!((sigma - 7.0).abs() <= TOL * 7.0);
    // Along an edge: on the cone boundary, still σ = normal component.
    let sigma = s
        .solve_cold(&w([mu * 2.0, 0.0, 2.0, 0.0, 0.0, 0.0]))
        .unwrap()
        .sigma()
        .unwrap();
    assert!((sigma - 2.0).abs() <= TOL * 2.0);
    // Outside the cone, pulling, or a torque about the contact: infeasible.
    for b in [
        [0.3, 0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.1],
    ] {
        assert_eq!(
            s.solve_cold(&w(b)).unwrap(),
            SigmaOutcome::Infeasible,
            "{b:?}"
        );
    }
}

#[test]
fn weights_scale_sigma_per_contact() {
    // One frictionless contact with weight 2 (f^U = 0.5 per unit λ).
    let m = Matrix6xX::from_column_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    let p = SigmaProblem::new(m, vec![0], vec![2.0], 1).unwrap();
    let mut s = solver(&p);
    let sigma = s
        .solve_cold(&w([0.0, 0.0, 3.0, 0.0, 0.0, 0.0]))
        .unwrap()
        .sigma()
        .unwrap();
    assert!((sigma - 6.0).abs() <= TOL * 6.0);
    assert!((s.lambda().unwrap()[0] - 3.0).abs() <= TOL * 3.0);
}

#[test]
fn no_columns_is_zero_for_zero_and_infeasible_otherwise() {
    let p = SigmaProblem::with_unit_weights(Matrix6xX::zeros(0), vec![], 3).unwrap();
    let mut s = solver(&p);
    assert_eq!(
        s.solve_cold(&Wrench::zeros()).unwrap(),
        SigmaOutcome::Optimal { sigma: 0.0 }
    );
    assert_eq!(
        s.solve_cold(&w([1.0, 0.0, 0.0, 0.0, 0.0, 0.0])).unwrap(),
        SigmaOutcome::Infeasible
    );
}

#[test]
fn empty_groups_only_add_sigma_nonnegative() {
    let c1 = wrench(Vector3::new(-1.0, 0.0, 0.0), Vector3::x());
    let c2 = wrench(Vector3::new(1.0, 0.0, 0.0), -Vector3::x());
    let p = problem(&[c1, c2], &[0, 3], 5);
    let mut s = solver(&p);
    let sigma = s
        .solve_cold(&w([2.0, 0.0, 0.0, 0.0, 0.0, 0.0]))
        .unwrap()
        .sigma()
        .unwrap();
    assert!((sigma - 2.0).abs() <= TOL * 2.0);
}

#[test]
fn bad_input_is_an_error() {
    let m = Matrix6xX::from_column_slice(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(
        SigmaProblem::new(m.clone(), vec![0], vec![1.0], 0),
        Err(LpError::NoGroups)
    );
    assert!(matches!(
        SigmaProblem::new(m.clone(), vec![1], vec![1.0], 1),
        Err(LpError::GroupOutOfRange {
            column: 0,
            group: 1,
            num_groups: 1
        })
    ));
    assert!(matches!(
        SigmaProblem::new(m.clone(), vec![0], vec![0.0], 1),
        Err(LpError::NonPositiveWeight { column: 0, .. })
    ));
    assert!(matches!(
        SigmaProblem::new(m.clone(), vec![0, 0], vec![1.0], 1),
        Err(LpError::LengthMismatch { .. })
    ));
    assert!(matches!(
        SigmaProblem::with_uniform_groups(Matrix6xX::zeros(3), 2),
        Err(LpError::BadGroupSize {
            columns: 3,
            per_group: 2
        })
    ));
    assert!(SigmaProblem::with_uniform_groups(Matrix6xX::zeros(4), 2).is_ok());
    let mut bad = m.clone();
    bad[(4, 0)] = f64::NAN;
    assert!(matches!(
        SigmaProblem::new(bad, vec![0], vec![1.0], 1),
        Err(LpError::NonFiniteColumn {
            column: 0,
            row: 4,
            ..
        })
    ));
    let p = SigmaProblem::new(m, vec![0], vec![1.0], 1).unwrap();
    let mut s = solver(&p);
    assert!(matches!(
        s.solve_cold(&w([0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0])),
        Err(LpError::NonFiniteRhs { row: 1, .. })
    ));
    let settings = SimplexSettings {
        pivot_tol: -1.0,
        ..SimplexSettings::default()
    };
    assert!(matches!(
        SigmaSolver::new(&p, settings),
        Err(LpError::InvalidSetting {
            name: "pivot_tol",
            ..
        })
    ));
    let settings = SimplexSettings {
        refactor_period: 0,
        ..SimplexSettings::default()
    };
    assert!(SigmaSolver::new(&p, settings).is_err());
}

#[test]
fn clarabel_reference_agrees_on_the_pinch() {
    let p = opposing_frictional(0.5);
    let r = sigma_min_clarabel(&p, &w([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]));
    assert_eq!(r.status, grasplan::lp::reference::ReferenceStatus::Optimal);
    assert!((r.sigma - 1.0).abs() < 1e-8);
    let r = sigma_min_clarabel(&p, &w([0.0, 0.0, 0.0, 1.0, 0.0, 0.0]));
    assert_eq!(
        r.status,
        grasplan::lp::reference::ReferenceStatus::Infeasible
    );
}

//! Contacts: validation, tangent bases, grasp matrix (eq. 21) and wrench generators (eq. 26).

use grasplan::contact::{
    contact_frames, grasp_matrix, wrench_generators, ContactError, ContactModel, GraspContact,
    TangentBasis,
};
use grasplan::geometry::{Point3, Vector3};

const TOL: f64 = 1e-12;

fn c(r: [f64; 3], n: [f64; 3]) -> GraspContact {
    GraspContact::new(Point3::from(r), Vector3::from(n).normalize(), 0.2, 10.0).unwrap()
}

#[test]
fn paper_basis_reproduces_the_printed_palm_frames_of_example_1() {
    // Ĝᵃ palm: n_p = [1 0 0] → o_p = [0 0 1], t_p = [0 −1 0]; Ĝᵇ: n_p = [−1 0 0] → [0 0 1], [0 1 0].
    for (n, o, t) in [
        ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
    ] {
        let f = contact_frames(&[c([0.0; 3], n)], TangentBasis::Paper).unwrap()[0];
        assert!((f.o - Vector3::from(o)).norm() < TOL, "{:?}", f.o);
        assert!((f.t - Vector3::from(t)).norm() < TOL, "{:?}", f.t);
    }
}

#[test]
fn paper_basis_matches_the_spherical_formula_and_is_right_handed() {
    for (a1, a2) in [(0.3, 1.1), (-1.2, -2.5), (0.0, 3.0), (1.5, 0.2)] {
        let z = Vector3::new(
            f64::cos(a1) * f64::cos(a2),
            f64::cos(a1) * f64::sin(a2),
            f64::sin(a1),
        );
        let f = contact_frames(&[c([1.0, 2.0, 3.0], (-z).into())], TangentBasis::Paper).unwrap()[0];
        let o = Vector3::new(-a1.sin() * a2.cos(), -a1.sin() * a2.sin(), a1.cos());
        let t = Vector3::new(-a2.sin(), a2.cos(), 0.0);
        assert!((f.o - o).norm() < 1e-12 && (f.t - t).norm() < 1e-12);
        assert!((f.o.cross(&f.t) - f.normal).norm() < 1e-12);
    }
}

#[test]
fn paper_basis_at_the_poles_takes_the_meridian_alpha2_zero() {
    // n = [0 0 −1]: z = [0 0 1], α1 = π/2 → o = [−1 0 0], t = [0 1 0].
    let f = contact_frames(&[c([0.0; 3], [0.0, 0.0, -1.0])], TangentBasis::Paper).unwrap()[0];
    assert!((f.o - Vector3::new(-1.0, 0.0, 0.0)).norm() < TOL);
    assert!((f.t - Vector3::new(0.0, 1.0, 0.0)).norm() < TOL);
    let f = contact_frames(&[c([0.0; 3], [0.0, 0.0, 1.0])], TangentBasis::Paper).unwrap()[0];
    assert!((f.o - Vector3::new(1.0, 0.0, 0.0)).norm() < TOL);
    assert!((f.o.cross(&f.t) - f.normal).norm() < TOL);
}

#[test]
fn explicit_tangents_override_the_basis() {
    let p = c([-20.0, 0.0, 0.0], [1.0, 0.0, 0.0])
        .with_tangents(Vector3::new(0.0, 1.0, 0.0), Vector3::new(0.0, 0.0, 1.0))
        .unwrap();
    for basis in [TangentBasis::Paper, TangentBasis::Centroid] {
        let f = contact_frames(&[p.clone(), c([20.0, 0.0, 0.0], [-1.0, 0.0, 0.0])], basis).unwrap();
        assert_eq!(f[0].o, Vector3::new(0.0, 1.0, 0.0));
    }
}

#[test]
fn centroid_basis_points_o_towards_the_centroid() {
    let g = [
        c([10.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        c([0.0, 10.0, 0.0], [0.0, -1.0, 0.0]),
        c([0.0, 0.0, 10.0], [0.0, 0.0, -1.0]),
    ];
    let f = contact_frames(&g, TangentBasis::Centroid).unwrap();
    for (fr, gc) in f.iter().zip(&g) {
        let centroid = Vector3::new(10.0, 10.0, 10.0) / 3.0;
        let d = centroid - gc.position.coords;
        let tang = (d - fr.normal * fr.normal.dot(&d)).normalize();
        assert!((fr.o - tang).norm() < TOL);
        assert!((fr.o.cross(&fr.t) - fr.normal).norm() < TOL);
    }
}

#[test]
fn centroid_basis_single_contact_falls_back_to_least_aligned_axis() {
    let f = contact_frames(&[c([0.0; 3], [0.0, 0.0, 1.0])], TangentBasis::Centroid).unwrap()[0];
    assert!((f.o - Vector3::new(1.0, 0.0, 0.0)).norm() < TOL);
}

#[test]
fn grasp_matrix_columns_are_direction_and_moment() {
    let g = [c([1.0, 2.0, 3.0], [0.0, 0.0, -1.0])];
    let f = contact_frames(&g, TangentBasis::Paper).unwrap()[0];
    let r = Vector3::new(1.0, 2.0, 3.0);
    let m = grasp_matrix(&r, &f);
    // The law, not the formula: G·(f_n, f_o, f_t) is the wrench about the origin of the
    // force F = f_n n + f_o o + f_t t applied at r. Its moment about any axis u through the
    // origin is the triple product det[u, r, F] (here a 3×3 determinant, no cross product),
    // and the force part has the frame coordinates F·n, F·o, F·t (an orthonormal frame).
    let local = [
        (1.0, 0.0, 0.0),
        (0.0, 1.0, 0.0),
        (0.0, 0.0, 1.0),
        (0.7, -0.2, 0.4),
    ];
    for (fn_, fo, ft) in local {
        let force = f.normal * fn_ + f.o * fo + f.t * ft;
        let w = m * Vector3::new(fn_, fo, ft);
        let (wf, wm) = (
            Vector3::new(w[0], w[1], w[2]),
            Vector3::new(w[3], w[4], w[5]),
        );
        assert!((wf - force).norm() < TOL);
        assert!((wf.dot(&f.normal) - fn_).abs() < TOL);
        assert!((wf.dot(&f.o) - fo).abs() < TOL && (wf.dot(&f.t) - ft).abs() < TOL);
        for u in [Vector3::x(), Vector3::y(), Vector3::z()] {
            let triple = nalgebra::Matrix3::from_columns(&[u, r, force]).determinant();
            assert!((wm.dot(&u) - triple).abs() < TOL, "moment about {u:?}");
        }
    }
}

#[test]
fn linearized_generators_follow_eq_26() {
    let g = [
        c([0.0, 0.0, 20.0], [0.0, 0.0, -1.0]),
        c([0.0, 0.0, -20.0], [0.0, 0.0, 1.0]),
    ];
    let gen = wrench_generators(
        &g,
        &ContactModel::LinearizedFriction { edges: 10 },
        TangentBasis::Paper,
    )
    .unwrap();
    assert_eq!(gen.columns.ncols(), 20);
    assert_eq!(gen.group, [vec![0; 10], vec![1; 10]].concat());
    let f = contact_frames(&g, TangentBasis::Paper).unwrap()[0];
    for h in 1..=10 {
        let a = 2.0 * std::f64::consts::PI * h as f64 / 10.0;
        let force = (f.normal + f.o * (0.2 * a.cos()) + f.t * (0.2 * a.sin())) * 10.0;
        let col = gen.columns.column(h - 1);
        let top = Vector3::new(col[0], col[1], col[2]);
        assert!((top - force).norm() < 1e-12, "edge {h}");
    }
}

#[test]
fn soft_finger_adds_two_torsion_edges() {
    let g = [c([0.0, 0.0, 20.0], [0.0, 0.0, -1.0])];
    let gen = wrench_generators(
        &g,
        &ContactModel::SoftFinger {
            edges: 6,
            torsion_coefficient: 2.0,
        },
        TangentBasis::Paper,
    )
    .unwrap();
    assert_eq!(gen.columns.ncols(), 8);
    // the torsion edges: force f^U n, moment r × f^U n ± γ f^U n = ±20 N·mm about −z
    assert!((gen.columns[(5, 6)] + 20.0).abs() < TOL && (gen.columns[(5, 7)] - 20.0).abs() < TOL);
    let fl = wrench_generators(&g, &ContactModel::Frictionless, TangentBasis::Paper).unwrap();
    assert_eq!(fl.columns.ncols(), 1);
}

#[test]
fn bad_contacts_and_models_are_errors() {
    let p = Point3::origin();
    let z = Vector3::z();
    assert_eq!(
        GraspContact::new(p, z, -0.1, 10.0),
        Err(ContactError::BadFriction(-0.1))
    );
    assert!(matches!(
        GraspContact::new(p, z, f64::NAN, 10.0),
        Err(ContactError::BadFriction(_))
    ));
    assert_eq!(
        GraspContact::new(p, z, 0.2, 0.0),
        Err(ContactError::BadForceBound(0.0))
    );
    assert!(matches!(
        GraspContact::new(p, z * 2.0, 0.2, 1.0),
        Err(ContactError::NotUnitNormal(_))
    ));
    assert!(matches!(
        GraspContact::new(Point3::new(f64::INFINITY, 0.0, 0.0), z, 0.2, 1.0),
        Err(ContactError::NonFinite { .. })
    ));
    let ok = GraspContact::new(p, z, 0.2, 1.0).unwrap();
    assert!(matches!(
        ok.clone().with_tangents(Vector3::y(), Vector3::x()),
        Err(ContactError::BadTangents(_))
    ));
    assert!(ok.clone().with_tangents(Vector3::x(), Vector3::y()).is_ok());
    let b = TangentBasis::Paper;
    assert_eq!(
        wrench_generators(
            std::slice::from_ref(&ok),
            &ContactModel::LinearizedFriction { edges: 2 },
            b
        ),
        Err(ContactError::TooFewEdges(2))
    );
    assert_eq!(
        wrench_generators(std::slice::from_ref(&ok), &ContactModel::ExactCone, b),
        Err(ContactError::NotPolyhedral)
    );
    assert_eq!(
        wrench_generators(&[], &ContactModel::PAPER, b),
        Err(ContactError::NoContacts)
    );
    assert!(matches!(
        wrench_generators(
            &[ok],
            &ContactModel::SoftFinger {
                edges: 4,
                torsion_coefficient: -1.0
            },
            b
        ),
        Err(ContactError::BadTorsion(_))
    ));
}

//! Mass properties: the mesh formula (tetrahedron decomposition of the divergence theorem)
//! against the exact closed forms of polyhedra (box, regular prism, regular icosahedron), the
//! primitives' closed forms against textbook formulas, and the checks of given values.

use std::f64::consts::PI;
use std::path::Path;

use grasplan::geometry::shapes::{
    Ball, CappedEllipsoid, Capsule, ConvexPolytope, Cuboid, Cylinder, Ellipsoid, Frustum,
};
use grasplan::geometry::{ConvexShape, Isometry3, Point3, Vector3};
use grasplan::mass::{MassError, MassProperties, VolumeMoments};
use grasplan::mesh::procedural;
use grasplan::mesh::TriMesh;
use nalgebra::Matrix3;

const TOL: f64 = 1e-9;

fn mesh_moments(mesh: &TriMesh) -> VolumeMoments {
    VolumeMoments::of_closed_surface(mesh.triangles.iter().map(|t| mesh.corners(t)))
}

/// |a − b| ≤ TOL·scale entry by entry, scale the largest entry of b.
fn assert_matrix_close(a: &Matrix3<f64>, b: &Matrix3<f64>, what: &str) {
    let scale = b.abs().max();
    let diff = (a - b).abs().max();
    assert!(
        diff <= TOL * scale,
        "{what}: {a} vs {b} (difference {diff:e}, scale {scale:e})"
    );
}

fn assert_close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= TOL * b.abs(), "{what}: {a} vs {b}");
}

fn diag(x: f64, y: f64, z: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(x, y, z))
}

#[test]
fn box_mesh_has_the_box_closed_form() {
    let h = Vector3::new(3.0, 5.0, 7.0);
    let mesh = procedural::cuboid(h).unwrap();
    let rho = 2.5;
    let p = mesh_moments(&mesh).mass_properties(rho).unwrap();
    let m = rho * 8.0 * h.x * h.y * h.z;
    assert_close(p.mass(), m, "mass");
    assert!(p.center().coords.norm() < 1e-12 * h.norm());
    let (a, b, c) = (2.0 * h.x, 2.0 * h.y, 2.0 * h.z);
    let expected = diag(b * b + c * c, a * a + c * c, a * a + b * b) * (m / 12.0);
    assert_matrix_close(&p.inertia(), &expected, "box inertia");
}

#[test]
fn moved_box_mesh_keeps_its_central_inertia_rotated() {
    // Far from the origin and turned: the reference point and the transform are exercised.
    let h = Vector3::new(1.0, 2.0, 4.0);
    let pose = Isometry3::new(
        Vector3::new(900.0, -400.0, 250.0),
        Vector3::new(0.3, -1.1, 0.7),
    );
    let mut mesh = procedural::cuboid(h).unwrap();
    for v in &mut mesh.vertices {
        *v = pose * *v;
    }
    let p = mesh_moments(&mesh).mass_properties(1.0).unwrap();
    let m = 8.0 * h.x * h.y * h.z;
    let local = diag(
        4.0 * (h.y * h.y + h.z * h.z),
        4.0 * (h.x * h.x + h.z * h.z),
        4.0 * (h.x * h.x + h.y * h.y),
    ) * (m / 12.0);
    let r = pose.rotation.to_rotation_matrix();
    let expected = r.matrix() * local * r.matrix().transpose();
    assert_close(p.mass(), m, "mass");
    assert!((p.center() - pose * Point3::origin()).norm() < 1e-9 * 1000.0);
    assert_matrix_close(&p.inertia(), &expected, "moved box inertia");
    // The same from the closed form moved by `transformed`.
    let moved = VolumeMoments::cuboid(&h)
        .transformed(&pose)
        .mass_properties(1.0)
        .unwrap();
    assert_matrix_close(&moved.inertia(), &expected, "transformed closed form");
}

/// A regular n-gon prism of circumradius r and half height h, centred at the origin, caps
/// fanned from their centres.
fn prism(n: usize, r: f64, h: f64) -> TriMesh {
    let mut v: Vec<Point3> = Vec::new();
    for z in [-h, h] {
        for k in 0..n {
            let a = 2.0 * PI * k as f64 / n as f64 + 0.1;
            v.push(Point3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    v.push(Point3::new(0.0, 0.0, -h));
    v.push(Point3::new(0.0, 0.0, h));
    let (bot, top) = (2 * n as u32, 2 * n as u32 + 1);
    let mut t = Vec::new();
    for k in 0..n as u32 {
        let k1 = (k + 1) % n as u32;
        let n = n as u32;
        t.push([bot, k1, k]);
        t.push([top, n + k, n + k1]);
        t.push([k, k1, n + k1]);
        t.push([k, n + k1, n + k]);
    }
    TriMesh::from_raw(Path::new("prism"), v, t).unwrap().0
}

#[test]
fn regular_prism_mesh_has_the_prisms_closed_form() {
    // Polygon of circumradius r, n sides, φ = 2π/n: area A = n r² sin φ / 2, polar moment
    // J = n r⁴ sin φ (2 + cos φ)/12 (n triangles (0, a, b): ∫ x xᵀ = A_t/12 (2aaᵀ + 2bbᵀ +
    // abᵀ + baᵀ)), and I_x = I_y = J/2 for n ≥ 3. The prism of height 2h: V = 2hA,
    // ∫x² = ∫y² = 2h J/2, ∫z² = A·2h³/3.
    for n in [3usize, 7, 48] {
        let (r, h) = (25.0, 27.5);
        let phi = 2.0 * PI / n as f64;
        let area = n as f64 * r * r * phi.sin() / 2.0;
        let polar = n as f64 * r.powi(4) * phi.sin() * (2.0 + phi.cos()) / 12.0;
        let (sxx, szz) = (2.0 * h * polar / 2.0, area * 2.0 * h.powi(3) / 3.0);
        let expected = diag(sxx + szz, sxx + szz, 2.0 * sxx);
        let p = mesh_moments(&prism(n, r, h)).mass_properties(1.0).unwrap();
        assert_close(p.mass(), 2.0 * h * area, "prism volume");
        assert_matrix_close(&p.inertia(), &expected, &format!("{n}-gon prism inertia"));
        assert!(p.center().coords.norm() < 1e-12 * r);
    }
}

#[test]
fn prism_converges_to_the_cylinder() {
    // The 48-gon is within its area deficit of the cylinder: (1 − sin φ/φ) ≈ 2.9e-3.
    let (r, h) = (25.0, 27.5);
    let cyl = Cylinder::new(r, h).unwrap().volume_moments().unwrap();
    let c = cyl.mass_properties(1.0).unwrap();
    let mut last = f64::INFINITY;
    for n in [12usize, 48, 192, 768] {
        let p = mesh_moments(&prism(n, r, h)).mass_properties(1.0).unwrap();
        let err = (p.inertia() - c.inertia()).abs().max() / c.inertia().abs().max();
        assert!(err < last / 10.0, "n = {n}: {err:e} after {last:e}");
        last = err;
    }
    assert!(last < 1e-4);
}

#[test]
fn icosahedron_mesh_has_the_icosahedrons_closed_form() {
    // The regular icosahedron of edge s: V = 5(3 + √5) s³/12, I = m φ² s²/10 𝟙 (φ the golden
    // ratio). `icosphere(r, 0)` has circumradius r, so s = r / sin(2π/5).
    let r = 10.0;
    let mesh = procedural::icosphere(r, 0).unwrap();
    let s = r / (2.0 * PI / 5.0).sin();
    let volume = 5.0 * (3.0 + 5f64.sqrt()) * s.powi(3) / 12.0;
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let p = mesh_moments(&mesh).mass_properties(1.0).unwrap();
    assert_close(p.mass(), volume, "icosahedron volume");
    let i = volume * phi * phi * s * s / 10.0;
    assert_matrix_close(&p.inertia(), &diag(i, i, i), "icosahedron inertia");
}

#[test]
fn icosphere_converges_to_the_ball() {
    let r = 10.0;
    let ball = Ball::new(r).unwrap().volume_moments().unwrap();
    let b = ball.mass_properties(1.0).unwrap();
    let mut last = f64::INFINITY;
    for n in 1..=5 {
        let p = mesh_moments(&procedural::icosphere(r, n).unwrap())
            .mass_properties(1.0)
            .unwrap();
        let err = (p.inertia() - b.inertia()).abs().max() / b.inertia()[(0, 0)];
        // Each subdivision quarters the faces' sagitta: the error falls by about 4.
        assert!(err < last / 3.0, "subdivision {n}: {err:e} after {last:e}");
        last = err;
    }
    assert!(last < 1e-3);
}

#[test]
fn primitives_have_the_textbook_closed_forms() {
    let rho = 1.7;
    let props = |s: &dyn ConvexShape| s.volume_moments().unwrap().mass_properties(rho).unwrap();
    // Ball: m = 4πr³ρ/3, I = 2mr²/5.
    let r = 3.0;
    let b = props(&Ball::new(r).unwrap());
    let m = rho * 4.0 / 3.0 * PI * r.powi(3);
    assert_close(b.mass(), m, "ball mass");
    assert_matrix_close(
        &b.inertia(),
        &(Matrix3::identity() * (0.4 * m * r * r)),
        "ball",
    );
    // Cylinder of height H = 2h: I_z = mr²/2, I_x = m(3r² + H²)/12.
    let (r, h) = (2.0, 5.0);
    let c = props(&Cylinder::new(r, h).unwrap());
    let m = rho * PI * r * r * 2.0 * h;
    assert_close(c.mass(), m, "cylinder mass");
    let ix = m * (3.0 * r * r + 4.0 * h * h) / 12.0;
    assert_matrix_close(&c.inertia(), &diag(ix, ix, m * r * r / 2.0), "cylinder");
    // Ellipsoid: I_x = m(b² + c²)/5.
    let a = Vector3::new(1.0, 2.0, 3.0);
    let e = props(&Ellipsoid::new(a).unwrap());
    let m = rho * 4.0 / 3.0 * PI * a.x * a.y * a.z;
    assert_close(e.mass(), m, "ellipsoid mass");
    let expected = diag(
        a.y * a.y + a.z * a.z,
        a.x * a.x + a.z * a.z,
        a.x * a.x + a.y * a.y,
    );
    assert_matrix_close(&e.inertia(), &(expected * (m / 5.0)), "ellipsoid");
    // Capsule (cylinder of height H = 2h, hemispheres of radius r): m_c = πr²Hρ,
    // m_s = 4πr³ρ/3, I_z = m_c r²/2 + 2m_s r²/5, I_x = m_c(H²/12 + r²/4) + m_s(2r²/5 + H²/4
    // + 3Hr/8).
    let (r, h) = (1.5, 2.0);
    let k = props(&Capsule::new(r, h).unwrap());
    let big_h = 2.0 * h;
    let (mc, ms) = (rho * PI * r * r * big_h, rho * 4.0 / 3.0 * PI * r.powi(3));
    assert_close(k.mass(), mc + ms, "capsule mass");
    let iz = mc * r * r / 2.0 + ms * 2.0 * r * r / 5.0;
    let ix = mc * (big_h * big_h / 12.0 + r * r / 4.0)
        + ms * (2.0 * r * r / 5.0 + big_h * big_h / 4.0 + 3.0 * big_h * r / 8.0);
    assert_matrix_close(&k.inertia(), &diag(ix, ix, iz), "capsule");
    // Cone (a frustum with a zero top radius) of base radius r and height H, base at z = 0:
    // m = πr²Hρ/3, centre at H/4, I_z = 3mr²/10, I_x = m(3r²/20 + 3H²/80).
    let (r, big_h) = (2.0, 6.0);
    let f = props(&Frustum::new(r, 0.0, 0.0, big_h).unwrap());
    let m = rho * PI * r * r * big_h / 3.0;
    assert_close(f.mass(), m, "cone mass");
    assert_close(f.center().z, big_h / 4.0, "cone centre");
    let ix = m * (3.0 * r * r / 20.0 + 3.0 * big_h * big_h / 80.0);
    assert_matrix_close(&f.inertia(), &diag(ix, ix, 0.3 * m * r * r), "cone");
    // A capped spheroid cut at its poles is the spheroid.
    let (a, b) = (2.0, 3.0);
    let s = props(&CappedEllipsoid::new(a, b, -b, b).unwrap());
    let e = props(&Ellipsoid::new(Vector3::new(a, a, b)).unwrap());
    assert_close(s.mass(), e.mass(), "spheroid mass");
    assert_matrix_close(&s.inertia(), &e.inertia(), "capped spheroid");
    // The polytope of a box's corners is the box.
    let h = Vector3::new(1.0, 2.0, 3.0);
    let corners: Vec<Point3> = (0..8)
        .map(|i| {
            Point3::new(
                if i & 1 == 0 { -h.x } else { h.x },
                if i & 2 == 0 { -h.y } else { h.y },
                if i & 4 == 0 { -h.z } else { h.z },
            ) + Vector3::new(5.0, 0.0, 0.0)
        })
        .collect();
    let p = props(&ConvexPolytope::from_points(&corners).unwrap());
    let q = props(&Cuboid::new(h).unwrap());
    assert_close(p.mass(), q.mass(), "polytope mass");
    assert_matrix_close(&p.inertia(), &q.inertia(), "polytope of a box");
    assert!((p.center() - Point3::new(5.0, 0.0, 0.0)).norm() < 1e-12);
}

#[test]
fn given_values_are_checked() {
    let c = Point3::origin();
    let i = diag(1.0, 2.0, 2.5);
    assert!(MassProperties::new(1.0, c, i).is_ok());
    assert!(matches!(
        MassProperties::new(0.0, c, i),
        Err(MassError::Mass(_))
    ));
    assert!(matches!(
        MassProperties::new(f64::NAN, c, i),
        Err(MassError::Mass(_))
    ));
    assert!(matches!(
        MassProperties::new(1.0, Point3::new(f64::INFINITY, 0.0, 0.0), i),
        Err(MassError::Center(_))
    ));
    // A negative principal moment, the triangle inequality broken, an asymmetric tensor.
    for bad in [
        diag(-1.0, 2.0, 2.5),
        diag(1.0, 1.0, 3.0),
        Matrix3::new(1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
    ] {
        assert!(
            matches!(
                MassProperties::new(1.0, c, bad),
                Err(MassError::Inertia { .. })
            ),
            "{bad}"
        );
    }
    // A thin rod (I = diag(0, I, I)) is a body: the inequality holds with equality.
    assert!(MassProperties::new(1.0, c, diag(0.0, 1.0, 1.0)).is_ok());
    // An open or inward surface has no mass properties.
    assert!(matches!(
        VolumeMoments::zero().mass_properties(1.0),
        Err(MassError::Volume(_))
    ));
    assert!(matches!(
        VolumeMoments::cuboid(&Vector3::new(1.0, 1.0, 1.0)).mass_properties(-2.0),
        Err(MassError::Density(_))
    ));
}

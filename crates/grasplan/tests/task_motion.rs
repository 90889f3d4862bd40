//! Tasks from a motion: Newton–Euler in the object frame against analytic cases (rest,
//! uniform motion, spins), against an independent computation from momenta differentiated
//! numerically in the world frame, and the analytic derivatives of formula and spline paths
//! against numerical differentiation.

use grasplan::contact::Wrench;
use grasplan::mass::MassProperties;
use grasplan::task::motion::{
    FormulaPath, Kinematics, MotionPath, MotionPoint, PointPath, SplineEnds,
};
use grasplan::task::{Motion, Task};
use nalgebra::{Matrix3, Point3, Rotation3, Vector3};

/// Millimetres: λ = 1e-3 m per unit, g = 9810 mm/s².
const LAMBDA: f64 = 1e-3;
const G: [f64; 3] = [0.0, 0.0, -9810.0];

/// A body with a centre off the origin and an inertia tensor with products of inertia.
fn body() -> MassProperties {
    let r = Rotation3::from_scaled_axis(Vector3::new(0.4, -0.3, 0.9));
    let principal = Matrix3::from_diagonal(&Vector3::new(300.0, 500.0, 700.0)); // kg·mm²
    MassProperties::new(
        0.8,
        Point3::new(4.0, -7.0, 12.0),
        r.matrix() * principal * r.matrix().transpose(),
    )
    .unwrap()
}

/// A body whose principal axes are F_O's.
fn principal_body() -> MassProperties {
    MassProperties::new(
        0.8,
        Point3::new(4.0, -7.0, 12.0),
        Matrix3::from_diagonal(&Vector3::new(300.0, 500.0, 700.0)),
    )
    .unwrap()
}

fn formulas(position: [&str; 3], rotation: [&str; 3]) -> MotionPath {
    MotionPath::Formulas(FormulaPath::new(position, rotation, 1.0).unwrap())
}

fn motion(path: MotionPath, pivot: Point3<f64>, mass: MassProperties, g: [f64; 3]) -> Motion {
    Motion::new(path, pivot, mass, Vector3::from(g), LAMBDA).unwrap()
}

fn assert_wrench_close(a: &Wrench, b: &Wrench, tol: f64, what: &str) {
    let scale = b.norm().max(1e-300);
    assert!(
        (a - b).norm() <= tol * scale,
        "{what}: {a} vs {b} (relative difference {:e})",
        (a - b).norm() / scale
    );
}

fn weight(mass: &MassProperties, rotation: &Vector3<f64>) -> Wrench {
    let r = Rotation3::from_scaled_axis(*rotation);
    let f = r.inverse() * Vector3::from(G) * (mass.mass() * LAMBDA);
    let m = mass.center().coords.cross(&f);
    Wrench::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

#[test]
fn at_rest_the_task_is_the_weight_in_the_object_frame() {
    let mass = body();
    let rot = Vector3::new(0.3, -0.2, 2.5);
    let path = formulas(["10", "20", "30"], ["0.3", "-0.2", "2.5"]);
    let task = Task::from_motion("rest", motion(path, Point3::origin(), mass, G), 2.0, 8).unwrap();
    let expected = weight(&mass, &rot);
    // At rest upright: the weight is −z, its moment c × f.
    assert!(expected.norm() > 0.0);
    for s in task.samples() {
        assert_wrench_close(&s.wrench, &expected, 1e-12, "rest");
    }
    let upright = weight(&mass, &Vector3::zeros());
    assert!((upright[2] + 0.8 * 9.81).abs() < 1e-12);
}

#[test]
fn a_uniform_motion_adds_nothing_to_the_weight() {
    let mass = body();
    let rot = Vector3::new(0.3, -0.2, 2.5);
    let path = formulas(
        ["10 + 300*t", "20 - 500*t", "30 + 200*t"],
        ["0.3", "-0.2", "2.5"],
    );
    let m = motion(path, Point3::new(1.0, 2.0, 3.0), mass, G);
    let expected = weight(&mass, &rot);
    for k in 0..10 {
        let t = 0.37 * k as f64;
        assert_wrench_close(
            &m.wrench_at(t).unwrap(),
            &expected,
            1e-12,
            "uniform (formulas)",
        );
    }
    // Points on a line at uneven times, natural ends: the spline is the line itself.
    let points = [0.0, 0.3, 1.1, 1.5, 2.0]
        .map(|t| MotionPoint {
            t,
            position: Vector3::new(10.0 + 300.0 * t, 20.0 - 500.0 * t, 30.0 + 200.0 * t),
            rotation: rot,
        })
        .to_vec();
    let path = MotionPath::Points(PointPath::new(points, SplineEnds::Natural).unwrap());
    let m = motion(path, Point3::origin(), mass, G);
    for k in 0..=20 {
        let t = 0.1 * k as f64;
        assert_wrench_close(
            &m.wrench_at(t).unwrap(),
            &expected,
            1e-12,
            "uniform (points)",
        );
    }
}

#[test]
fn a_spin_up_about_a_principal_axis_needs_the_moment_i_alpha() {
    // ψ(t) = 1.5 t² about z: α = 3 rad/s², ω = 3t; about a principal axis ω × Iω = 0, so the
    // external moment is −λ I_zz α ẑ; pivot at the centre, no gravity: no force.
    let mass = principal_body();
    let path = formulas(["0", "0", "0"], ["0", "0", "1.5*t^2"]);
    let m = motion(path, mass.center(), mass, [0.0; 3]);
    for t in [0.0, 0.4, 1.3] {
        let w = m.wrench_at(t).unwrap();
        let expected = Wrench::new(0.0, 0.0, 0.0, 0.0, 0.0, -LAMBDA * 700.0 * 3.0);
        assert_wrench_close(&w, &expected, 1e-12, &format!("spin-up at t = {t}"));
    }
}

#[test]
fn a_steady_spin_about_a_non_principal_axis_needs_the_gyroscopic_moment() {
    // r(t) = ω t u: ω is constant in F_O (u is fixed by the rotation about it), α = 0, and
    // the external moment is −λ ω² u × I u.
    let mass = body();
    let u = Vector3::new(1.0, 2.0, 2.0) / 3.0;
    let omega = 4.0;
    let f = |c: f64| format!("{}*t", omega * c);
    let (x, y, z) = (f(u.x), f(u.y), f(u.z));
    let path = formulas(["0", "0", "0"], [&x, &y, &z]);
    let m = motion(path, mass.center(), mass, [0.0; 3]);
    let gyro = -u.cross(&(mass.inertia() * u)) * (omega * omega * LAMBDA);
    assert!(gyro.norm() > 1e-3, "the axis is not principal");
    for t in [0.0, 0.5, 2.0] {
        let w = m.wrench_at(t).unwrap();
        let expected = Wrench::new(0.0, 0.0, 0.0, gyro.x, gyro.y, gyro.z);
        assert_wrench_close(&w, &expected, 1e-12, &format!("gyroscopic at t = {t}"));
    }
    // About a principal axis the steady spin needs nothing.
    let p = principal_body();
    let path = formulas(["0", "0", "0"], ["0", "4*t", "0"]);
    let m = motion(path, p.center(), p, [0.0; 3]);
    assert!(m.wrench_at(0.7).unwrap().norm() < 1e-12);
}

#[test]
fn a_spin_about_an_axis_off_the_centre_needs_the_centripetal_force() {
    // Spin ω about F_O's z axis through the origin: the centre moves on a circle, the
    // contacts pull it inwards: f_ext = λ m ω² (c_x, c_y, 0) (outwards, resisted).
    let mass = principal_body();
    let path = formulas(["0", "0", "0"], ["0", "0", "5*t"]);
    let m = motion(path, Point3::origin(), mass, [0.0; 3]);
    let c = mass.center().coords;
    let f = Vector3::new(c.x, c.y, 0.0) * (LAMBDA * mass.mass() * 25.0);
    let mo = c.cross(&f);
    let w = m.wrench_at(0.3).unwrap();
    assert_wrench_close(
        &w,
        &Wrench::new(f.x, f.y, f.z, mo.x, mo.y, mo.z),
        1e-12,
        "centripetal",
    );
}

/// The world-frame position of a point of F_O and the rotation at t.
fn pose_at(path: &MotionPath, pivot: &Point3<f64>, t: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let k = path.kinematics_at(t).unwrap();
    (k.rotation, k.position - k.rotation * pivot.coords)
}

fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

/// The external wrench from Newton's and Euler's laws in the world frame, with the momenta
/// differentiated numerically: f = m g − d(m v_c)/dt, m_c = −dH/dt with H = R I Rᵀ ω_w, then
/// expressed in F_O about its origin. Independent of the F_O formulas under test.
fn wrench_from_momenta(
    path: &MotionPath,
    pivot: &Point3<f64>,
    mass: &MassProperties,
    t: f64,
) -> Wrench {
    let h = 1e-3;
    let c = mass.center().coords;
    let com = |t: f64| {
        let (r, o) = pose_at(path, pivot, t);
        o + r * c
    };
    let a_c = (com(t + h) - 2.0 * com(t) + com(t - h)) / (h * h);
    let omega_w = |t: f64| {
        let e = 1e-5;
        let (r1, _) = pose_at(path, pivot, t + e);
        let (r0, _) = pose_at(path, pivot, t - e);
        let (r, _) = pose_at(path, pivot, t);
        vee(&((r1 - r0) / (2.0 * e) * r.transpose()))
    };
    let momentum = |t: f64| {
        let (r, _) = pose_at(path, pivot, t);
        r * mass.inertia() * r.transpose() * omega_w(t)
    };
    let dh = (momentum(t + h) - momentum(t - h)) / (2.0 * h);
    let (r, _) = pose_at(path, pivot, t);
    let f_w = (Vector3::from(G) - a_c) * (mass.mass() * LAMBDA);
    let f = r.transpose() * f_w;
    let m = c.cross(&f) - r.transpose() * dh * LAMBDA;
    Wrench::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

fn general_formulas() -> MotionPath {
    // A rotation whose angle crosses 1 rad (the series/closed-form switch) and π.
    formulas(
        ["40*sin(2*t)", "15*t^2 - 3*t", "100*cos(t) + 5*t"],
        ["0.3 + 0.9*t", "0.6*sin(1.7*t)", "-0.4 + 0.8*t^2"],
    )
}

fn general_points(ends: SplineEnds) -> MotionPath {
    let points = [
        (0.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
        (0.5, [30.0, -10.0, 40.0], [0.2, 0.1, 1.4]),
        (1.2, [80.0, 20.0, 90.0], [0.0, 0.5, 2.8]),
        (1.6, [60.0, 60.0, 120.0], [-0.3, 0.2, -2.0]),
        (2.5, [20.0, 40.0, 60.0], [0.1, -0.4, 0.5]),
    ]
    .map(|(t, p, r)| MotionPoint {
        t,
        position: Vector3::from(p),
        rotation: Vector3::from(r),
    })
    .to_vec();
    MotionPath::Points(PointPath::new(points, ends).unwrap())
}

#[test]
fn newton_euler_in_the_object_frame_agrees_with_momenta_in_the_world_frame() {
    let mass = body();
    let pivot = Point3::new(-3.0, 5.0, 1.0);
    for (name, path) in [
        ("formulas", general_formulas()),
        ("points", general_points(SplineEnds::Rest)),
    ] {
        let m = motion(path.clone(), pivot, mass, G);
        for t in [0.25, 0.8, 1.37, 1.9] {
            let w = m.wrench_at(t).unwrap();
            let reference = wrench_from_momenta(&path, &pivot, &mass, t);
            assert_wrench_close(&w, &reference, 1e-5, &format!("{name} at t = {t}"));
        }
    }
}

/// Central differences of the pose against the analytic derivatives.
fn check_derivatives(path: &MotionPath, times: &[f64], what: &str) {
    let h = 1e-5;
    for &t in times {
        let k: Kinematics = path.kinematics_at(t).unwrap();
        let (kp, km) = (
            path.kinematics_at(t + h).unwrap(),
            path.kinematics_at(t - h).unwrap(),
        );
        let close = |a: Vector3<f64>, b: Vector3<f64>, name: &str| {
            let scale = b.norm().max(1.0);
            assert!(
                (a - b).norm() <= 1e-6 * scale,
                "{what}, {name} at t = {t}: {a} vs numerical {b}"
            );
        };
        close(
            k.velocity,
            (kp.position - km.position) / (2.0 * h),
            "velocity",
        );
        close(
            k.acceleration,
            (kp.velocity - km.velocity) / (2.0 * h),
            "acceleration",
        );
        let omega = vee(&(k.rotation.transpose() * (kp.rotation - km.rotation) / (2.0 * h)));
        close(k.angular_velocity, omega, "angular velocity");
        close(
            k.angular_acceleration,
            (kp.angular_velocity - km.angular_velocity) / (2.0 * h),
            "angular acceleration",
        );
        let det = k.rotation.determinant();
        let orth = (k.rotation.transpose() * k.rotation - Matrix3::identity()).norm();
        assert!(
            (det - 1.0).abs() < 1e-12 && orth < 1e-12,
            "{what}: R is a rotation"
        );
    }
}

#[test]
fn formula_paths_have_exact_derivatives() {
    let times: Vec<f64> = (0..40).map(|k| 0.05 + 0.0613 * k as f64).collect();
    check_derivatives(&general_formulas(), &times, "formulas");
    // Through the identity and small angles (the series branch), in degrees.
    let path = MotionPath::Formulas(
        FormulaPath::new(
            ["t", "0", "0"],
            ["20*(t - 1)", "10*(t - 1)^2", "5*(t - 1)^3"],
            std::f64::consts::PI / 180.0,
        )
        .unwrap(),
    );
    check_derivatives(&path, &[0.9, 0.999, 1.0, 1.001, 1.2], "small angles");
}

#[test]
fn spline_paths_pass_through_their_points_with_exact_derivatives() {
    for ends in [SplineEnds::Rest, SplineEnds::Natural] {
        let path = general_points(ends);
        let MotionPath::Points(p) = &path else {
            unreachable!()
        };
        for q in p.points() {
            let k = path.kinematics_at(q.t).unwrap();
            let r = Rotation3::from_scaled_axis(q.rotation);
            assert!(
                (k.position - q.position).norm() < 1e-9,
                "{ends:?}: position at {}",
                q.t
            );
            assert!(
                (k.rotation - r.matrix()).norm() < 1e-12,
                "{ends:?}: rotation at {}",
                q.t
            );
        }
        // Inside the intervals (the knots have one-sided third derivatives).
        let times: Vec<f64> = (0..50).map(|k| 0.013 + 0.0497 * k as f64).collect();
        check_derivatives(&path, &times, &format!("points, {ends:?}"));
        let (k0, kn) = (
            path.kinematics_at(0.0).unwrap(),
            path.kinematics_at(2.5).unwrap(),
        );
        match ends {
            SplineEnds::Rest => {
                for k in [k0, kn] {
                    assert!(k.velocity.norm() < 1e-9 && k.angular_velocity.norm() < 1e-12);
                }
            }
            SplineEnds::Natural => {
                for k in [k0, kn] {
                    assert!(k.acceleration.norm() < 1e-9);
                }
            }
        }
    }
}

#[test]
fn a_rotation_through_points_beyond_half_a_turn_keeps_turning() {
    // 0°, 150°, 300°, 450° about z: each step the short way (150°), so the spin keeps its
    // sign throughout (the rotation vector relative to the first point is unwrapped).
    let points = [0.0, 150.0, 300.0, 450.0]
        .iter()
        .enumerate()
        .map(|(i, deg)| MotionPoint {
            t: i as f64,
            position: Vector3::zeros(),
            rotation: Vector3::new(0.0, 0.0, f64::to_radians(*deg)),
        })
        .collect();
    let path = MotionPath::Points(PointPath::new(points, SplineEnds::Natural).unwrap());
    for k in 0..=30 {
        let w = path.kinematics_at(0.1 * k as f64).unwrap().angular_velocity;
        assert!(
            w.z > 2.0 && w.xy().norm() < 1e-12,
            "t = {}: ω = {w}",
            0.1 * k as f64
        );
    }
}

#[test]
fn bad_paths_are_errors_naming_the_problem() {
    let one = vec![MotionPoint {
        t: 0.0,
        position: Vector3::zeros(),
        rotation: Vector3::zeros(),
    }];
    assert!(PointPath::new(one.clone(), SplineEnds::Rest).is_err());
    let mut two = one.clone();
    two.push(one[0]);
    let e = PointPath::new(two, SplineEnds::Rest)
        .unwrap_err()
        .to_string();
    assert!(e.contains("increase"), "{e}");
    let e = FormulaPath::new(["abs(t)", "0", "0"], ["0", "0", "0"], 1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`x`") && e.contains("differentiated"), "{e}");
    let e = FormulaPath::new(["0", "0", "0"], ["0", "q*t", "0"], 1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`ry`") && e.contains("`q`"), "{e}");
    // A sample time beyond the points.
    let path = general_points(SplineEnds::Rest);
    let m = motion(path, Point3::origin(), body(), G);
    let e = Task::from_motion("late", m, 3.0, 10)
        .unwrap_err()
        .to_string();
    assert!(e.contains("outside"), "{e}");
}

/// The mug's formulas before it became a motion (`examples/mug.toml`'s comment: "f = m
/// (9.81 + a(t)) [sin α, 0, −cos α] N, with the moment c × f about the origin", then with
/// m = 0.3 kg and c = [0, 0, 25] mm), here with the mass and centre computed from the mesh.
fn mug_formula_wrench(mass: f64, c: &Vector3<f64>, t: f64) -> Wrench {
    let text = |s: &str| s.replace("M", &format!("{mass}"));
    let task = Task::from_formulas(
        "formulas",
        [
            &text("M*(9.81 + 1.5*sin(0.5*pi*t))*sin(0.25*pi*(1 - cos(0.25*pi*t)))"),
            "0",
            &text("-M*(9.81 + 1.5*sin(0.5*pi*t))*cos(0.25*pi*(1 - cos(0.25*pi*t)))"),
            "0",
            "0",
            "0",
        ],
        4.0,
        1,
    )
    .unwrap();
    let grasplan::task::TaskKind::Formulas(f) = task.kind() else {
        unreachable!()
    };
    let w = f.wrench_at(t).unwrap();
    let force = Vector3::new(w[0], w[1], w[2]);
    let m = c.cross(&force);
    Wrench::new(w[0], w[1], w[2], m.x, m.y, m.z)
}

#[test]
fn the_mugs_motion_gives_its_formulas_wrench_plus_the_rotational_inertia() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/mug.toml");
    let scene = grasplan::files::scene::load_scene(&path, &Default::default()).unwrap();
    let task = &scene.problem.tasks[0];
    let grasplan::task::TaskKind::Motion { motion, .. } = task.kind() else {
        panic!("the mug's task is a motion")
    };
    let props = motion.mass();
    let c = props.center().coords;
    // The formulas' force (with the computed mass) is the motion's to rounding: the centre
    // of mass rises with a(t) and the tilt is about it, so a_c = a(t) ẑ.
    // The moment adds what the formulas leave out, the rotational inertia: the tilt's
    // ω = α̇ ŷ and α = α̈ ŷ (rad), −λ (I·α + ω × I·ω).
    let q = std::f64::consts::PI / 4.0;
    let (mut worst_force, mut worst_moment, mut largest_inertial) = (0f64, 0f64, 0f64);
    for s in task.samples() {
        let grasplan::task::SampleAt::Time(t) = s.at else {
            unreachable!()
        };
        let formulas = mug_formula_wrench(props.mass(), &c, t);
        let (rate, accel) = (q * q * (q * t).sin(), q * q * q * (q * t).cos());
        let w = Vector3::new(0.0, rate, 0.0);
        let a = Vector3::new(0.0, accel, 0.0);
        let i = props.inertia();
        let inertial = (i * a + w.cross(&(i * w))) * LAMBDA;
        let mut expected = formulas;
        for k in 0..3 {
            expected[3 + k] -= inertial[k];
        }
        let f = |w: &Wrench| Vector3::new(w[0], w[1], w[2]);
        let m = |w: &Wrench| Vector3::new(w[3], w[4], w[5]);
        worst_force = worst_force.max((f(&s.wrench) - f(&formulas)).norm() / f(&formulas).norm());
        worst_moment = worst_moment.max((m(&s.wrench) - m(&expected)).norm() / m(&expected).norm());
        largest_inertial = largest_inertial.max(inertial.norm() / m(&expected).norm());
    }
    println!(
        "mug: m = {} kg, c = {c:?} mm, I = {:?} kg·mm²; force vs formulas {worst_force:e}, \
         moment vs formulas + inertia {worst_moment:e}, inertia's share of the moment up to \
         {largest_inertial:e}",
        props.mass(),
        props.inertia()
    );
    assert!(worst_force < 1e-9, "force: {worst_force:e}");
    assert!(worst_moment < 1e-9, "moment: {worst_moment:e}");
    // What the formulas left out is small but not nothing.
    assert!(largest_inertial > 1e-3 && largest_inertial < 0.05);
    // The mass properties are the mesh's: its volume × 2400 kg/m³.
    let volume = scene.problem.meshes[0].volume.expect("the mug is closed");
    assert!((props.mass() - 2400e-9 * volume).abs() < 1e-12 * props.mass());
}

/// The bulb's scene (sphere and cone parts) with `tasks` in place of its own, in a temporary
/// directory beside a copy of the hand.
fn bulb_with(tasks: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("hands")).unwrap();
    std::fs::copy(
        examples.join("hands/paper_hand.toml"),
        dir.path().join("hands/paper_hand.toml"),
    )
    .unwrap();
    let text = std::fs::read_to_string(examples.join("bulb.toml")).unwrap();
    let head = &text[..text.find("[[task]]").unwrap()];
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, format!("{head}{tasks}")).unwrap();
    (dir, path)
}

fn load(path: &std::path::Path) -> Result<grasplan::files::scene::Scene, String> {
    grasplan::files::scene::load_scene(path, &Default::default()).map_err(|e| e.to_string())
}

const REST: &str = r#"
[[task]]
name = "held"
kind = "motion"
period = 1
samples = 4
gravity = [0, 0, -9810]
position = ["0", "0", "0"]
rotation = ["0", "0", "0"]
"#;

#[test]
fn a_density_takes_the_parts_closed_forms_and_warns_of_their_overlap() {
    let (_dir, path) = bulb_with(&format!("{REST}mass = {{ density = 1000 }}\n"));
    let scene = load(&path).unwrap();
    let grasplan::task::TaskKind::Motion { motion, .. } = scene.problem.tasks[0].kind() else {
        panic!()
    };
    // The parts' moments summed, each the closed form of its shape at its pose (mm³).
    let volume: f64 = scene
        .problem
        .object
        .parts()
        .iter()
        .map(|p| p.shape.volume_moments().unwrap().volume)
        .sum();
    assert!((motion.mass().mass() - 1000.0 * 1e-9 * volume).abs() < 1e-15);
    let weight = scene.problem.tasks[0].samples()[0].wrench[2];
    assert!((weight + motion.mass().mass() * 9.81).abs() < 1e-12);
    assert!(
        scene
            .problem
            .warnings
            .iter()
            .any(|w| w.contains("held") && w.contains("part `sphere S`") && w.contains("overlap")),
        "{:?}",
        scene.problem.warnings
    );
}

#[test]
fn motion_fields_are_checked_with_errors_naming_them() {
    let given = "mass = { mass = 0.3, center = [0, 0, 25], inertia = [[60, 0, 0], [0, 60, 0], [0, 0, 40]] }\n";
    let (_dir, path) = bulb_with(&format!("{REST}{given}"));
    let scene = load(&path).unwrap();
    assert_eq!(scene.problem.tasks[0].samples().len(), 4);
    let cases: Vec<(String, &str)> = vec![
        (format!("{REST}mass = {{ density = 1000, mass = 2 }}\n"), "`task[0] (`held`).mass`"),
        (format!("{REST}mass = {{ density = -1 }}\n"), "mass.density"),
        (
            format!("{REST}mass = {{ mass = 0.3, center = [0, 0, 25], inertia = [[60, 0, 0], [0, 10, 0], [0, 0, 100]] }}\n"),
            "mass.inertia",
        ),
        (
            format!("{REST}mass = {{ mass = 0, center = [0, 0, 25], inertia = [[60, 0, 0], [0, 60, 0], [0, 0, 40]] }}\n"),
            "mass.mass",
        ),
        (format!("{REST}{given}pivot = \"centre\"\n"), "pivot"),
        (
            REST.replace("rotation = [\"0\", \"0\", \"0\"]", "rotation = [\"0\", \"abs(t)\", \"0\"]")
                + given,
            "rotation",
        ),
        (REST.replace("[\"0\", \"0\", \"0\"]\nrot", "[\"0\", \"0\"]\nrot") + given, "position"),
        (REST.replace("period = 1", "period = 0") + given, "period"),
        (
            format!("{REST}{given}[[task.point]]\nt = 0\nposition = [0, 0, 0]\n"),
            "position",
        ),
        (
            REST.replace("position = [\"0\", \"0\", \"0\"]\nrotation = [\"0\", \"0\", \"0\"]\n", "")
                + given
                + "[[task.point]]\nt = 0.5\nposition = [0, 0, 0]\n[[task.point]]\nt = 2\nposition = [0, 0, 1]\n",
            "point",
        ),
    ];
    for (tasks, field) in cases {
        let (_dir, path) = bulb_with(&tasks);
        let e = load(&path).expect_err(&tasks);
        assert!(
            e.contains(field) && e.contains("scene.toml"),
            "`{field}` not in: {e}\n{tasks}"
        );
    }
}

#[test]
fn a_motion_through_points_loads_from_a_scene() {
    let tasks = r#"
[[task]]
name = "lift"
kind = "motion"
period = 2
samples = 20
gravity = [0, 0, -9810]
mass = { mass = 0.3, center = [0, 0, 25], inertia = [[60, 0, 0], [0, 60, 0], [0, 0, 40]] }
ends = "natural"
pivot = "center_of_mass"
[[task.point]]
t = 0
position = [0, 0, 0]
[[task.point]]
t = 1
position = [0, 0, 50]
rotation = [0, 45, 0]
[[task.point]]
t = 2
position = [0, 0, 100]
rotation = [0, 90, 0]
"#;
    let (_dir, path) = bulb_with(tasks);
    let scene = load(&path).unwrap();
    let task = &scene.problem.tasks[0];
    assert_eq!(task.samples().len(), 20);
    // At t = 0, natural ends: no acceleration, no angular acceleration, and the spin about
    // y (a principal axis) needs no moment: the weight alone, through the pivot at the centre
    // on the axis (no moment).
    let w = task.samples()[0].wrench;
    assert!((w[2] + 0.3 * 9.81).abs() < 1e-12 && w.fixed_rows::<2>(0).norm() < 1e-12);
    // At t = 1 the rotation is 45° about y (degrees in the file).
    let grasplan::task::TaskKind::Motion { motion, .. } = task.kind() else {
        panic!()
    };
    let k = motion.path().kinematics_at(1.0).unwrap();
    let r = Rotation3::from_scaled_axis(Vector3::new(0.0, std::f64::consts::FRAC_PI_4, 0.0));
    assert!((k.rotation - r.matrix()).norm() < 1e-12);
}

//! Shared fixtures: the paper's printed grasps and tasks (Section 5), random grasps.
#![allow(dead_code)] // each test binary uses a different subset of the fixtures

use grasplan::contact::{ContactModel, GraspContact, TangentBasis};
use grasplan::geometry::{Point3, Vector3};
use grasplan::quality::{q, Quality, QualitySettings};
use grasplan::task::Task;
use rand::Rng;

/// μ = 0.2 and f^U = 10 N for every contact (Section 5).
pub const MU: f64 = 0.2;
pub const F_MAX: f64 = 10.0;

/// The paper's model: l = 10, `TangentBasis::Paper` at the fingertips (palm explicit).
pub fn paper_settings() -> QualitySettings {
    QualitySettings {
        model: ContactModel::LinearizedFriction { edges: 10 },
        tangent_basis: TangentBasis::Paper,
        ..QualitySettings::default()
    }
}

pub fn contact(r: [f64; 3], inward: Vector3) -> GraspContact {
    GraspContact::new(Point3::from(r), inward.normalize(), MU, F_MAX).unwrap()
}

pub fn palm(r: [f64; 3], n: [f64; 3], o: [f64; 3], t: [f64; 3]) -> GraspContact {
    GraspContact::new(Point3::from(r), Vector3::from(n), MU, F_MAX)
        .unwrap()
        .with_tangents(Vector3::from(o), Vector3::from(t))
        .unwrap()
}

/// A fingertip on the bulb's sphere (centre at the origin): inward normal −r/|r|.
fn on_sphere(r: [f64; 3]) -> GraspContact {
    contact(r, -Vector3::from(r))
}

/// Ĝᵃ of Example 1 (φ = 0, ψ = π, θ = 0), mm.
pub fn bulb_grasp_a() -> Vec<GraspContact> {
    vec![
        on_sphere([6.764, 0.0, 18.820]),
        on_sphere([6.764, -16.299, -9.410]),
        on_sphere([6.764, 16.299, -9.410]),
        palm(
            [-20.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, -1.0, 0.0],
        ),
    ]
}

/// Ĝᵇ of Example 1 (φ = 0, ψ = 0, θ = 0), mm.
pub fn bulb_grasp_b() -> Vec<GraspContact> {
    vec![
        on_sphere([-6.764, 0.0, 18.820]),
        on_sphere([-6.764, 16.299, -9.410]),
        on_sphere([-6.764, -16.299, -9.410]),
        palm(
            [20.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0],
        ),
    ]
}

/// The bundled bulb scene, `examples/bulb.toml`: the one source of the bulb's tasks for the
/// tests and benches (the paper's w_a, w_b of Example 1).
pub fn bulb_scene_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/bulb.toml")
}

/// The scene's tasks, loaded once through the library.
fn bulb_scene_tasks() -> &'static [Task] {
    static TASKS: std::sync::OnceLock<Vec<Task>> = std::sync::OnceLock::new();
    TASKS.get_or_init(|| {
        let scene = grasplan::files::scene::load_scene(
            &bulb_scene_path(),
            &grasplan::files::scene::SceneOverrides::default(),
        )
        .expect("examples/bulb.toml loads");
        assert_eq!(
            scene.problem.tasks.len(),
            2,
            "the bulb scene has tasks a and b"
        );
        scene.problem.tasks
    })
}

/// The bulb task formulas (N, N·mm, t in s) as `examples/bulb.toml` writes them, `sign` = +1
/// for task a (wᵃ) and −1 for task b (wᵇ).
pub fn bulb_formulas(sign: f64) -> [String; 6] {
    let text = std::fs::read_to_string(bulb_scene_path()).expect("examples/bulb.toml reads");
    let scene: toml::Table = toml::from_str(&text).expect("examples/bulb.toml is TOML");
    let tasks = scene["task"].as_array().expect("[[task]] tables");
    let task = &tasks[if sign > 0.0 { 0 } else { 1 }];
    let wrench = task["wrench"].as_array().expect("a wrench of formulas");
    std::array::from_fn(|i| wrench[i].as_str().expect("a formula").to_string())
}

/// wᵃ (sign +1) or wᵇ (sign −1) of `examples/bulb.toml` (period 5 s, K = 500), loaded
/// through the library as the CLI loads it.
pub fn bulb_task(sign: f64) -> Task {
    bulb_scene_tasks()[if sign > 0.0 { 0 } else { 1 }].clone()
}

/// The bottle's wrench boxes Wᵃ (`a` = true) and Wᵇ (N, N·mm).
pub fn bottle_task(a: bool) -> Task {
    let fx = if a { [-2.0, 1.0] } else { [-1.0, 2.0] };
    Task::from_box(
        if a { "W_a" } else { "W_b" },
        [fx[0], -1.0, -3.0, -1.0, -1.0, -1.0],
        [fx[1], 1.0, 1.0, 1.0, 1.0, 1.0],
    )
    .unwrap()
}

/// The bottle's hexahedron vertices v1..v8 (mm).
pub const HEXAHEDRON: [[f64; 3]; 8] = grasplan::geometry::paper_objects::BOTTLE_HEXAHEDRON;

/// The hexahedron's faces as (outward unit normal, offset d): n·x ≤ d inside.
pub fn hexahedron_faces() -> Vec<(Vector3, f64)> {
    let v: Vec<Vector3> = HEXAHEDRON.iter().map(|p| Vector3::from(*p)).collect();
    let quads = [
        [0, 1, 2, 3],
        [4, 5, 6, 7],
        [0, 3, 7, 4],
        [1, 2, 6, 5],
        [0, 1, 5, 4],
        [3, 2, 6, 7],
    ];
    let centre = v.iter().fold(Vector3::zeros(), |a, p| a + p) / 8.0;
    quads
        .iter()
        .map(|q| {
            let mut n = (v[q[1]] - v[q[0]]).cross(&(v[q[3]] - v[q[0]])).normalize();
            if n.dot(&(v[q[0]] - centre)) < 0.0 {
                n = -n;
            }
            (n, n.dot(&v[q[0]]))
        })
        .collect()
}

/// The inward normal of the hexahedron (any rounding radius) at a point outside it or on
/// it: minus the normal of the face the point is farthest outside of.
pub fn hexahedron_inward_normal(r: [f64; 3]) -> Vector3 {
    let p = Vector3::from(r);
    let (n, _) = hexahedron_faces()
        .into_iter()
        .max_by(|a, b| (a.0.dot(&p) - a.1).total_cmp(&(b.0.dot(&p) - b.1)))
        .unwrap();
    -n
}

/// Ĝᵃ of Example 2 (φ = 4, ψ = π, θ = π/2), fingertips on the hexahedron's faces.
pub fn bottle_grasp_a() -> Vec<GraspContact> {
    let tips = [
        [11.326, 0.0, -18.576],
        [-11.179, -15.777, -18.567],
        [-11.178, 15.778, -18.567],
    ];
    let mut g: Vec<GraspContact> = tips
        .iter()
        .map(|r| contact(*r, hexahedron_inward_normal(*r)))
        .collect();
    g.push(palm(
        [-4.0, 0.0, 10.0],
        [0.0, 0.0, -1.0],
        [0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
    ));
    g
}

/// Ĝᵇ of Example 2 (φ = 4, ψ = 0, θ = π/6).
pub fn bottle_grasp_b() -> Vec<GraspContact> {
    let tips = [
        [11.177, 15.779, -18.567],
        [11.177, -15.779, -18.567],
        [-11.326, 0.0, -18.576],
    ];
    let mut g: Vec<GraspContact> = tips
        .iter()
        .map(|r| contact(*r, hexahedron_inward_normal(*r)))
        .collect();
    g.push(palm(
        [4.0, 0.0, 10.0],
        [0.0, 0.0, -1.0],
        [0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
    ));
    g
}

/// A random unit vector.
pub fn unit<R: Rng>(rng: &mut R) -> Vector3 {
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

/// A random grasp of `m` contacts on a sphere of radius 20 (normals roughly inward, tilted),
/// μ ∈ [0, 0.6], f^U ∈ [5, 15].
pub fn random_grasp<R: Rng>(rng: &mut R, m: usize) -> Vec<GraspContact> {
    (0..m)
        .map(|_| {
            let d = unit(rng);
            let n = (-d + unit(rng) * rng.random_range(0.0..0.5)).normalize();
            GraspContact::new(
                Point3::from(d * 20.0),
                n,
                rng.random_range(0.0..0.6),
                rng.random_range(5.0..15.0),
            )
            .unwrap()
        })
        .collect()
}

/// A random wrench: forces in [−s, s] N, moments in [−20 s, 20 s] N·mm.
pub fn random_wrench<R: Rng>(rng: &mut R, s: f64) -> grasplan::contact::Wrench {
    grasplan::contact::Wrench::from_fn(|i, _| {
        let scale = if i < 3 { s } else { 20.0 * s };
        rng.random_range(-scale..scale)
    })
}

/// The exhaustive optimum: Q of every grasp by itself, the smallest, ties to the lowest
/// index: (index, Q, critical sample).
pub fn exhaustive(
    grasps: &[Vec<GraspContact>],
    s: &QualitySettings,
    task: &Task,
) -> Option<(usize, f64, usize)> {
    let mut best: Option<(usize, f64, usize)> = None;
    for (i, g) in grasps.iter().enumerate() {
        if let Quality::Holds {
            q, critical_index, ..
        } = q(g, s, task).unwrap()
        {
            if best.is_none_or(|b| q < b.1) {
                best = Some((i, q, critical_index));
            }
        }
    }
    best
}

//! The library API without files: the paper's bulb built in code plans to the scene file's
//! report value for value; the observer sees the phases and can cancel in Algorithm 1 and in
//! Algorithm 3; a problem out of range is an error naming its field; the planner's own
//! thread pool gives the same plan; `--edges` (the scene override) never switches the model.

use grasplan::contact::{ContactModel, TangentBasis};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::geometry::shapes::{Ball, Frustum};
use grasplan::geometry::{paper_objects, Isometry3, Object, Part, Point3};
use grasplan::hand::placement::paper_bulb_placements;
use grasplan::hand::{Coupling, Finger, Fingertip, HandModel, Joint, JointKind, Palm};
use grasplan::plan::{Observer, Phase, PlanError, Planner, PlannerSettings};
use grasplan::problem::{ContactSettings, Problem, ProblemError};
use grasplan::quality::SearchOrder;
use grasplan::task::Task;
use grasplan::units::LengthUnit;
use nalgebra::{Translation3, Unit, UnitQuaternion, Vector3};
use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

/// The bulb's object as `examples/bulb.toml` gives it: the sphere S and the cone C with the
/// file's names and printed numbers (`paper_objects::bulb` computes the cone from R0, α0
/// and H0, which differs from them in the last bits).
fn bulb_as_in_the_file() -> Object {
    let sphere = Ball::new(20.0).unwrap();
    let cone = Frustum::new(6.928203230275509, -28.0, 17.320508075688775, -10.0).unwrap();
    Object::new(vec![
        Part::new("sphere S", Arc::new(sphere), Isometry3::identity(), 0.0).unwrap(),
        Part::new("cone C", Arc::new(cone), Isometry3::identity(), 0.0).unwrap(),
    ])
    .unwrap()
}

/// The paper's hand as `examples/hands/paper_hand.toml` gives it: hinges at the file's
/// printed positions, turned by yaw 0°, 120°, 240° (`HandModel::paper_hand` computes them
/// from the angles, which differs in the last bits).
fn paper_hand_as_in_the_file() -> HandModel {
    let deg = std::f64::consts::PI / 180.0;
    let hinges = [
        ([10.0, 0.0, 0.0], 0.0),
        ([-5.0, 8.660254037844386, 0.0], 120.0),
        ([-5.0, -8.660254037844386, 0.0], 240.0),
    ];
    let fingers = hinges
        .iter()
        .enumerate()
        .map(|(i, &(xyz, yaw))| {
            let joint = Joint {
                kind: JointKind::Revolute,
                origin: Isometry3::from_parts(
                    Translation3::from(Vector3::from(xyz)),
                    UnitQuaternion::from_euler_angles(0.0, 0.0, yaw * deg),
                ),
                axis: Unit::new_normalize(Vector3::y()),
                lower: 0.0,
                upper: 90.0 * deg,
                ratio: 1.0,
                offset: 0.0,
            };
            let tip = Fingertip::Ball {
                center: Point3::new(0.0, 0.0, 60.0),
                radius: 5.0,
            };
            let direction = Vector3::new(-0.8660254037844386, 0.0, 0.5);
            Finger::new(format!("finger {}", i + 1), vec![joint], tip, direction).unwrap()
        })
        .collect();
    let palm = Palm {
        point: Point3::new(0.0, 0.0, 30.0),
    };
    HandModel::new(
        "paper three-finger hand",
        palm,
        fingers,
        Coupling::SharedActuator,
    )
    .unwrap()
}

/// The bulb of `examples/bulb.toml`, written in code: the same object, hand, placements,
/// contact model, settings and tasks.
fn bulb_in_code() -> Problem {
    let common = [
        "(2 + 0.5*sin(2.4*pi*t))*sin(0.4*pi*t)",
        "(2 + 0.5*sin(2.4*pi*t))*cos(0.4*pi*t)",
        "cos(sin(1.2*pi*t))*sin(cos(0.4*pi*t))",
        "sin(sin(1.2*pi*t))",
        "cos(sin(1.2*pi*t))*cos(cos(0.4*pi*t))",
    ];
    let task = |name: &str, fx: &str| {
        let f = [fx, common[0], common[1], common[2], common[3], common[4]];
        Task::from_formulas(name, f, 5.0, 500).unwrap()
    };
    let mut contact =
        ContactSettings::new(ContactModel::LinearizedFriction { edges: 10 }, 0.2, 10.0).unwrap();
    contact.tangent_basis = TangentBasis::Paper;
    let mut problem = Problem::new(
        "bulb",
        LengthUnit::Millimetre,
        bulb_as_in_the_file(),
        paper_hand_as_in_the_file(),
    )
    .with_contact(contact)
    .with_placements(paper_bulb_placements())
    .with_order(SearchOrder::Paper)
    .with_task(task("a", "0.5*cos(2.4*pi*t) + 10"))
    .with_task(task("b", "0.5*cos(2.4*pi*t) - 10"));
    problem.feasible.coupling_tolerance = 0.05;
    problem
}

fn without_times(mut v: serde_json::Value) -> serde_json::Value {
    v.as_object_mut().unwrap().remove("timing");
    v.as_object_mut().unwrap().remove("scene_file");
    for t in v["tasks"].as_array_mut().unwrap() {
        t.as_object_mut().unwrap().remove("seconds");
    }
    v
}

#[test]
fn the_bulb_built_in_code_gives_the_scene_files_report() {
    let scene = load_scene(&example("bulb.toml"), &SceneOverrides::default()).unwrap();
    let planner = Planner::default();
    let from_file = planner.plan(&scene.problem).unwrap();
    let code = bulb_in_code();
    let from_code = planner.plan(&code).unwrap();
    let a = serde_json::to_value(from_file.report(&scene.problem, Some(&scene.path))).unwrap();
    let b = serde_json::to_value(from_code.report(&code, None)).unwrap();
    assert!(a["scene_file"].as_str().unwrap().ends_with("bulb.toml"));
    assert_eq!(b["scene_file"], "");
    // Compared field by field, so that a failure names the field.
    let (a, b) = (without_times(a), without_times(b));
    for (key, value) in a.as_object().unwrap() {
        assert!(b[key] == *value, "the reports differ in `{key}`");
    }
    assert_eq!(a, b);
    // The paper's numbers (REPRODUCTION.md): 216 feasible grasps at 0.05 rad.
    assert_eq!(from_code.result.search.grasps.len(), 216);

    // The bulb and the hand computed from the paper's values (R0, α0, H0; hinge angles):
    // the same grasps and optima, Q equal to rounding.
    let mut computed = bulb_in_code();
    computed.object = paper_objects::bulb();
    computed.hand = HandModel::paper_hand();
    let other = planner.plan(&computed).unwrap();
    assert_eq!(other.result.search.grasps.len(), 216);
    for (x, y) in from_code.result.tasks.iter().zip(&other.result.tasks) {
        let (x, y) = (x.optimum.as_ref().unwrap(), y.optimum.as_ref().unwrap());
        assert_eq!((x.grasp, x.critical_index), (y.grasp, y.critical_index));
        assert!((x.q - y.q).abs() <= 1e-12 * x.q, "{} against {}", x.q, y.q);
    }
}

/// Records every progress call and cancels at the `cancel_at`-th call of `phase`.
struct Recorder {
    calls: Mutex<Vec<(Phase, usize, usize)>>,
    cancel_phase: Option<Phase>,
    cancel_at: usize,
    seen: AtomicUsize,
    cancelled: std::sync::atomic::AtomicBool,
}

impl Recorder {
    fn new(cancel_phase: Option<Phase>, cancel_at: usize) -> Self {
        Recorder {
            calls: Mutex::new(Vec::new()),
            cancel_phase,
            cancel_at,
            seen: AtomicUsize::new(0),
            cancelled: false.into(),
        }
    }
}

impl Observer for Recorder {
    fn progress(&self, phase: Phase, done: usize, total: usize) {
        self.calls.lock().unwrap().push((phase, done, total));
        if Some(phase) == self.cancel_phase
            && self.seen.fetch_add(1, Ordering::Relaxed) + 1 >= self.cancel_at
        {
            self.cancelled.store(true, Ordering::Relaxed);
        }
    }

    fn cancelled(&self) -> bool {
        self.cancelled.load(Ordering::Relaxed)
    }
}

#[test]
fn the_observer_sees_every_placement_and_both_ends_of_algorithm_3() {
    let problem = bulb_in_code();
    let observer = Recorder::new(None, 0);
    let plan = Planner::default()
        .plan_observed(&problem, &observer)
        .unwrap();
    let calls = observer.calls.into_inner().unwrap();
    let placements = plan.result.search.stats.placements;
    assert_eq!(placements, 320);
    let feasible: Vec<usize> = calls
        .iter()
        .filter(|c| c.0 == Phase::Feasible)
        .map(|c| {
            assert_eq!(c.2, placements);
            c.1
        })
        .collect();
    let mut sorted = feasible.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, (1..=placements).collect::<Vec<_>>());
    let optimum: Vec<_> = calls.iter().filter(|c| c.0 == Phase::Optimum).collect();
    assert_eq!(optimum, [&(Phase::Optimum, 0, 2), &(Phase::Optimum, 2, 2)]);
}

#[test]
fn cancelling_during_algorithm_1_stops_the_plan_before_its_end() {
    let problem = bulb_in_code();
    let observer = Recorder::new(Some(Phase::Feasible), 10);
    let planner = Planner::new(PlannerSettings {
        threads: NonZeroUsize::new(1),
        ..PlannerSettings::default()
    });
    let r = planner.plan_observed(&problem, &observer);
    assert!(matches!(r, Err(PlanError::Cancelled)), "{r:?}");
    let calls = observer.calls.into_inner().unwrap();
    // On one thread the search stops at the placement after the tenth.
    assert_eq!(calls.len(), 10, "{calls:?}");
    assert!(calls.iter().all(|c| c.0 == Phase::Feasible));
}

#[test]
fn cancelling_when_algorithm_3_starts_stops_it_inside_its_search() {
    // The observer cancels on Algorithm 3's first progress call, which comes after the
    // check between the phases: only the checks inside the search can stop it.
    for order in [SearchOrder::Paper, SearchOrder::BestFirst] {
        let problem = bulb_in_code().with_order(order);
        let observer = Recorder::new(Some(Phase::Optimum), 1);
        let r = Planner::default().plan_observed(&problem, &observer);
        assert!(matches!(r, Err(PlanError::Cancelled)), "{order:?}: {r:?}");
        let calls = observer.calls.into_inner().unwrap();
        assert_eq!(calls.last(), Some(&(Phase::Optimum, 0, 2)), "{order:?}");
    }
}

#[test]
fn a_problem_out_of_range_names_its_field() {
    let field = |p: &Problem| match Planner::default().plan(p) {
        Err(PlanError::Problem(ProblemError { field, .. })) => field,
        other => panic!("expected a problem error, got {other:?}"),
    };
    let mut p = bulb_in_code();
    p.tasks.clear();
    assert_eq!(field(&p), "tasks");
    let mut p = bulb_in_code();
    p.placement_sets.clear();
    assert_eq!(field(&p), "placement_sets");
    let mut p = bulb_in_code();
    p.contact.mu = -0.1;
    assert_eq!(field(&p), "contact.mu");
    let mut p = bulb_in_code();
    p.contact.f_max = f64::NAN;
    assert_eq!(field(&p), "contact.f_max");
    let mut p = bulb_in_code();
    p.contact.model = ContactModel::LinearizedFriction { edges: 2 };
    assert_eq!(field(&p), "contact.model");
    let p = bulb_in_code().with_task(Task::from_box("a", [0.0; 6], [1.0; 6]).unwrap());
    assert_eq!(field(&p), "tasks[2]");
    assert!(ContactSettings::new(ContactModel::ExactCone, f64::INFINITY, 1.0).is_err());
}

#[test]
fn the_planners_own_pool_gives_the_same_plan_on_one_and_two_threads() {
    let problem = bulb_in_code().with_order(SearchOrder::BestFirst);
    let on = |n: usize| {
        let plan = Planner::new(PlannerSettings {
            threads: NonZeroUsize::new(n),
            ..PlannerSettings::default()
        })
        .plan(&problem)
        .unwrap();
        without_times(serde_json::to_value(plan.report(&problem, None)).unwrap())
    };
    assert_eq!(on(1), on(2));
}

#[test]
fn an_edges_override_changes_the_edges_of_the_scenes_model_and_never_the_model() {
    let edges = |name: &str, overrides: SceneOverrides| {
        load_scene(&example(name), &overrides).map(|s| s.problem.contact.model)
    };
    let eight = SceneOverrides {
        edges: Some(8),
        ..SceneOverrides::default()
    };
    assert_eq!(
        edges("bulb.toml", eight.clone()).unwrap(),
        ContactModel::LinearizedFriction { edges: 8 }
    );
    // The exact cone has no edges: an error naming the field, not a linearised cone.
    let exact = SceneOverrides {
        model: Some(ContactModel::ExactCone),
        ..eight.clone()
    };
    let e = edges("bulb.toml", exact).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("contact.edges"), "{e}");
    assert!(e.message.contains("`exact`"), "{e}");
}

/// The bulb's problem with its placements replaced by their hand poses, as one pose set.
fn bulb_as_poses(problem: &Problem) -> (Problem, usize) {
    use grasplan::hand::placement::{Grid, Patch, PlacementSet};
    let palm = problem.hand.palm().point;
    let poses: Vec<Isometry3> = problem.placement_sets[0]
        .placements(0, &palm, &problem.object)
        .unwrap()
        .iter()
        .map(|pl| pl.object_from_hand)
        .collect();
    let n = poses.len();
    let mut posed = problem.clone();
    posed.placement_sets = vec![PlacementSet {
        name: "poses".into(),
        patch: Patch::Poses { poses, first: 0 },
        theta: Grid::Values(vec![0.0]),
    }];
    (posed, n)
}

#[test]
fn the_bulbs_placements_as_explicit_poses_give_its_grasps_and_optima() {
    let scene = load_scene(&example("bulb.toml"), &SceneOverrides::default()).unwrap();
    let planner = Planner::default();
    let grid = planner.plan(&scene.problem).unwrap();
    let (posed, n) = bulb_as_poses(&scene.problem);
    assert_eq!(n, 320);
    let plan = planner.plan(&posed).unwrap();
    let (a, b) = (&grid.result.search, &plan.result.search);
    assert_eq!(b.placements.len(), 320);
    for (i, pl) in b.placements.iter().enumerate() {
        assert_eq!(pl.params[0], ("pose", i as f64));
        let want = &a.placements[i];
        assert!((pl.palm_point - want.palm_point).norm() < 1e-12);
        assert!((pl.palm_normal.into_inner() - want.palm_normal.into_inner()).norm() < 1e-12);
    }
    assert_eq!(b.grasps.len(), a.grasps.len());
    for (g, h) in a.grasps.iter().zip(&b.grasps) {
        assert_eq!(g.placement, h.placement);
        for (f, e) in g.fingers.iter().zip(&h.fingers) {
            assert!((f.position - e.position).norm() < 1e-9);
        }
    }
    for (x, y) in grid.result.tasks.iter().zip(&plan.result.tasks) {
        let (x, y) = (x.optimum.as_ref().unwrap(), y.optimum.as_ref().unwrap());
        assert_eq!(x.grasp, y.grasp);
        assert!((x.q - y.q).abs() <= 1e-9 * x.q, "{} against {}", x.q, y.q);
    }
    // The report names a pose by its index, and no empty parameter.
    let report = serde_json::to_value(plan.report(&posed, None)).unwrap();
    let placement = &report["grasps"][0]["placement"];
    assert_eq!(placement["set"], "poses");
    assert!(placement["pose"].is_number() && placement["theta"] == 0.0);
    assert_eq!(placement.as_object().unwrap().len(), 3);
}

#[test]
fn a_scene_files_pose_patch_gives_the_poses_placements() {
    let scene = load_scene(&example("bulb.toml"), &SceneOverrides::default()).unwrap();
    let (posed, _) = bulb_as_poses(&scene.problem);
    let grasplan::hand::placement::Patch::Poses { poses, .. } = &posed.placement_sets[0].patch
    else {
        unreachable!()
    };
    // 40 poses written as xyz and rpy in degrees, then read back through a scene file: poses
    // away from the Euler angles' gimbal lock (|pitch| < 75°), where the angles give the
    // rotation back to rounding (at the lock they do not: a pose off by 0.7 mm).
    let chosen: Vec<Isometry3> = poses
        .iter()
        .filter(|p| p.rotation.euler_angles().1.abs() < 75f64.to_radians())
        .take(40)
        .copied()
        .collect();
    assert_eq!(chosen.len(), 40);
    let entries: Vec<String> = chosen
        .iter()
        .map(|p| {
            let (r, pi, y) = p.rotation.euler_angles();
            let t = p.translation.vector;
            format!(
                "{{ xyz = [{:?}, {:?}, {:?}], rpy = [{:?}, {:?}, {:?}] }}",
                t.x,
                t.y,
                t.z,
                r.to_degrees(),
                pi.to_degrees(),
                y.to_degrees()
            )
        })
        .collect();
    let text = std::fs::read_to_string(example("bulb.toml")).unwrap();
    let start = text.find("[[placements]]").unwrap();
    let end = text
        .find("# choice: the paper states no tolerance")
        .unwrap();
    let hand = example("hands/paper_hand.toml");
    let make = |entries: &str, extra: &str| {
        format!(
            "{}[[placements]]\nname = \"poses\"\n{extra}patch = {{ kind = \"poses\", poses = [\n{entries}\n] }}\n\n{}",
            &text[..start],
            &text[end..]
        )
        .replace("hands/paper_hand.toml", &hand.display().to_string())
    };
    let scene_text = make(&entries.join(",\n"), "");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("poses.toml");
    std::fs::write(&file, &scene_text).unwrap();
    let from_file = load_scene(&file, &SceneOverrides::default()).unwrap();
    let mut in_code = posed.clone();
    if let grasplan::hand::placement::Patch::Poses { poses, .. } =
        &mut in_code.placement_sets[0].patch
    {
        *poses = chosen.clone();
    }
    let planner = Planner::default();
    let a = planner.plan(&from_file.problem).unwrap();
    let b = planner.plan(&in_code).unwrap();
    assert_eq!(a.result.search.placements.len(), 40);
    assert!(!a.result.search.grasps.is_empty());
    assert_eq!(a.result.search.grasps.len(), b.result.search.grasps.len());
    for (g, h) in a.result.search.grasps.iter().zip(&b.result.search.grasps) {
        for (f, e) in g.fingers.iter().zip(&h.fingers) {
            assert!((f.position - e.position).norm() < 1e-9);
        }
    }

    // Errors name the field: no poses, a φ grid, and a sphere patch without θ.
    let bad = |scene: String, field: &str| {
        let f = dir.path().join("bad.toml");
        std::fs::write(&f, scene).unwrap();
        let e = load_scene(&f, &SceneOverrides::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{e}");
    };
    bad(make("", ""), "placements[0].patch.poses");
    bad(
        make(&entries[0], "phi = { values = [0] }\n"),
        "placements[0].phi",
    );
    bad(
        make("{ xyz = [0, 0, inf], rpy = [0, 0, 0] }", ""),
        "placements[0].patch.poses[0]",
    );
    let sphere_without_theta = text.replace("theta = { start = 0, stop = 120, step = 15 }\n", "");
    let f = dir.path().join("no_theta.toml");
    std::fs::write(
        &f,
        sphere_without_theta.replace("hands/paper_hand.toml", &hand.display().to_string()),
    )
    .unwrap();
    let e = load_scene(&f, &SceneOverrides::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("placements[0].theta") && e.contains("missing"),
        "{e}"
    );
}

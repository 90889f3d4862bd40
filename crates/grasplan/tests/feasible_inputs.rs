//! Algorithm 1 with other fingertips and on bad input: clear errors, never a panic.

use grasplan::feasible::{search, FeasibleError, FeasibleSettings};
use grasplan::files::hand::parse_hand;
use grasplan::files::LengthUnit;
use grasplan::geometry::paper_objects::bulb;
use grasplan::geometry::shapes::Ball;
use grasplan::geometry::{Isometry3, Point3};
use grasplan::hand::placement::{paper_bulb_placements, Grid, Patch, PlacementSet};
use grasplan::hand::{Finger, Fingertip, HandModel};
use std::path::Path;
use std::sync::Arc;

fn bulb_set() -> PlacementSet {
    paper_bulb_placements()
}

fn run(
    hand: &HandModel,
    set: &PlacementSet,
) -> Result<grasplan::feasible::SearchResult, FeasibleError> {
    let placements = set.placements(0, &hand.palm().point, &bulb()).unwrap();
    let settings = FeasibleSettings {
        coupling_tolerance: 0.05,
        ..Default::default()
    };
    search(
        &bulb(),
        hand,
        placements,
        std::slice::from_ref(&set.name),
        &settings,
        &|_| {},
    )
}

/// The paper's hand with every fingertip given as a general shape (a ball on the GJK/EPA
/// path) instead of a ball on the exact path.
fn paper_hand_with_shape_tips() -> HandModel {
    let paper = HandModel::paper_hand();
    let fingers = paper
        .fingers()
        .iter()
        .map(|f| {
            Finger::new(
                f.name(),
                f.joints().to_vec(),
                Fingertip::Shape {
                    shape: Arc::new(Ball::new(5.0).unwrap()),
                    pose: Isometry3::translation(0.0, 0.0, 60.0),
                },
                f.direction().into_inner(),
            )
            .unwrap()
        })
        .collect();
    HandModel::new("shape tips", *paper.palm(), fingers, paper.coupling()).unwrap()
}

#[test]
fn general_path_fingertips_find_the_same_grasps_as_ball_fingertips() {
    let exact = run(&HandModel::paper_hand(), &bulb_set()).unwrap();
    let general = run(&paper_hand_with_shape_tips(), &bulb_set()).unwrap();
    assert_eq!(exact.grasps.len(), general.grasps.len());
    let mut worst: f64 = 0.0;
    for (a, b) in exact.grasps.iter().zip(&general.grasps) {
        assert_eq!(a.placement, b.placement);
        for (fa, fb) in a.fingers.iter().zip(&b.fingers) {
            assert!((fa.s - fb.s).abs() < 1e-8, "{} vs {}", fa.s, fb.s);
            let d = (fa.position - fb.position).norm();
            worst = worst.max(d);
            assert_eq!(fa.part, fb.part);
        }
    }
    eprintln!("largest contact-point difference: {worst:e} mm");
    // Regression: at a touching contact against the cone's flat generator the general path
    // once returned the generator's end (the support point) instead of the touching point.
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn a_finger_that_can_never_reach_the_object_is_an_error() {
    let paper = HandModel::paper_hand();
    let mut fingers: Vec<Finger> = paper.fingers().to_vec();
    // Finger 2 with a 20 mm link: its tip never comes within reach of the bulb.
    let f = &paper.fingers()[1];
    fingers[1] = Finger::new(
        f.name(),
        f.joints().to_vec(),
        Fingertip::Ball {
            center: Point3::new(0.0, 0.0, 20.0),
            radius: 5.0,
        },
        f.direction().into_inner(),
    )
    .unwrap();
    let hand = HandModel::new("short finger", *paper.palm(), fingers, paper.coupling()).unwrap();
    match run(&hand, &bulb_set()) {
        Err(FeasibleError::FingerNeverReaches { finger, closest }) => {
            assert_eq!(finger, "finger 2");
            assert!(closest > 0.0);
        }
        other => panic!("expected FingerNeverReaches, got {other:?}"),
    }
}

#[test]
fn a_palm_patch_off_the_object_is_an_error() {
    let mut set = bulb_set();
    if let Patch::Sphere { radius, .. } = &mut set.patch {
        *radius = 21.0;
    }
    let err = run(&HandModel::paper_hand(), &set).unwrap_err();
    assert!(matches!(err, FeasibleError::PalmOffObject { .. }), "{err}");
    assert!(err.to_string().contains("does not lie on the object"));
}

#[test]
fn an_empty_placement_grid_is_an_error() {
    let mut set = bulb_set();
    if let Patch::Sphere { psi, .. } = &mut set.patch {
        *psi = Grid::Range {
            start: 0.0,
            stop: 0.0,
            step: 0.1,
            include_stop: false,
        };
    }
    let err = set
        .placements(0, &Point3::new(0.0, 0.0, 30.0), &bulb())
        .unwrap_err();
    assert!(err.to_string().contains("psi"), "{err}");
}

const HAND_HEAD: &str = r#"
schema = "grasplan-hand/1"
name = "one finger"
coupling = "independent"
units = { length = "mm", angle = "deg" }
[palm]
point = [0, 0, 30]
[[finger]]
name = "f"
[[finger.joint]]
kind = "revolute"
xyz = [10, 0, 0]
axis = [0, 1, 0]
limits = [0, 90]
[finger.tip]
direction = [-0.8660254037844386, 0, 0.5]
"#;

#[test]
fn a_non_convex_fingertip_is_rejected() {
    // The centre of the cube is not a vertex of the hull.
    let text = format!(
        "{HAND_HEAD}shape = {{ kind = \"polytope\", points = [[-2,-2,58],[2,-2,58],[2,2,58],[-2,2,58],[-2,-2,62],[2,-2,62],[2,2,62],[-2,2,62],[0,0,60]] }}\n"
    );
    let e = parse_hand(Path::new("tip.toml"), &text, LengthUnit::Millimetre).unwrap_err();
    assert!(e.to_string().contains("must be convex"), "{e}");
    assert!(e.to_string().contains("finger[0].tip.shape.points"), "{e}");
}

#[test]
fn a_degenerate_polytope_fingertip_is_rejected() {
    let text = format!(
        "{HAND_HEAD}shape = {{ kind = \"polytope\", points = [[0,0,60],[1,0,60],[0,1,60],[1,1,60]] }}\n"
    );
    let e = parse_hand(Path::new("tip.toml"), &text, LengthUnit::Millimetre).unwrap_err();
    assert!(e.to_string().contains("degenerate"), "{e}");
}

#[test]
fn a_convex_shape_fingertip_loads_and_searches() {
    let text = format!("{HAND_HEAD}shape = {{ kind = \"capsule\", radius = 5, half_height = 2 }}\npose = {{ xyz = [0, 0, 60] }}\n");
    let hand = parse_hand(Path::new("tip.toml"), &text, LengthUnit::Millimetre).unwrap();
    let result = run(&hand, &bulb_set()).unwrap();
    assert!(!result.grasps.is_empty());
    for g in &result.grasps {
        assert!(g.fingers[0].residual.abs() < 1e-8);
    }
}

//! Approach placements (`Patch::Approach`): the palm moved along each direction until it
//! first touches the object. Analytic cases (a ball, a box), the paper's sphere patch on the
//! bulb, Algorithm 1 on the bulb, determinism, and the errors.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use grasplan::feasible::{search, FeasibleSettings};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::geometry::paper_objects::bulb;
use grasplan::geometry::shapes::{Ball, Cuboid};
use grasplan::geometry::{Isometry3, Object, Part, Point3, UnitVector3, Vector3};
use grasplan::hand::placement::{
    paper_bulb_placements, Directions, Grid, Patch, PlacementError, PlacementSet,
};
use grasplan::hand::HandModel;

/// Agreement of computed positions and unit vectors with their closed forms.
const EXACT: f64 = 1e-9;

const PALM: Point3 = Point3::new(0.0, 0.0, 30.0);

fn theta(values: &[f64]) -> Grid {
    Grid::Values(values.to_vec())
}

fn approach(center: Option<Point3>, directions: Directions, th: &[f64]) -> PlacementSet {
    PlacementSet {
        name: "around".into(),
        patch: Patch::Approach { center, directions },
        theta: theta(th),
    }
}

fn fibonacci(count: usize) -> Directions {
    Directions::Fibonacci { count }
}

fn direction_of(params: &[(&'static str, f64); 3]) -> Vector3 {
    assert_eq!(params[0].0, "elevation");
    assert_eq!(params[1].0, "azimuth");
    let (e, a) = (params[0].1, params[1].1);
    Vector3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin())
}

fn ball_object(centre: Vector3, radius: f64) -> Object {
    Object::new(vec![Part::new(
        "ball",
        Arc::new(Ball::new(radius).unwrap()),
        Isometry3::translation(centre.x, centre.y, centre.z),
        0.0,
    )
    .unwrap()])
    .unwrap()
}

#[test]
fn on_a_ball_every_hit_is_at_the_radius_with_the_inward_normal_minus_the_direction() {
    let c = Vector3::new(3.0, -2.0, 7.0);
    let object = ball_object(c, 12.0);
    let set = approach(None, fibonacci(200), &[0.0, 0.5]);
    let e = set.enumerate(0, &PALM, &object).unwrap();
    assert_eq!(e.missed_rays, 0);
    assert_eq!(e.placements.len(), 400);
    for pl in &e.placements {
        let u = direction_of(&pl.params);
        assert!(((pl.palm_point.coords - c).norm() - 12.0).abs() <= EXACT * 12.0);
        assert!((pl.palm_point.coords - (c + 12.0 * u)).norm() <= EXACT * 12.0);
        assert!((pl.palm_normal.into_inner() + u).norm() <= EXACT);
        // A right-handed palm frame, and the hand's +z along n_p.
        let (o, t) = pl.palm_tangents;
        assert!((o.cross(&t) - pl.palm_normal.into_inner()).norm() <= 1e-12);
        let ez = pl.object_from_hand.rotation * Vector3::z();
        assert!((ez - pl.palm_normal.into_inner()).norm() <= 1e-12);
        let p_oh = pl.palm_point - pl.object_from_hand.rotation * PALM.coords;
        assert!((pl.object_from_hand.translation.vector - p_oh.coords).norm() <= 1e-12);
    }
}

#[test]
fn on_a_box_the_hits_and_normals_are_the_analytic_ones() {
    let h = Vector3::new(10.0, 6.0, 3.0);
    let object = Object::new(vec![Part::new(
        "box",
        Arc::new(Cuboid::new(h).unwrap()),
        Isometry3::identity(),
        0.0,
    )
    .unwrap()])
    .unwrap();
    let set = approach(None, fibonacci(300), &[0.0]);
    let e = set.enumerate(0, &PALM, &object).unwrap();
    assert_eq!(e.missed_rays, 0);
    for pl in &e.placements {
        let u = direction_of(&pl.params);
        // The ray towards the centre enters through the face i minimising h_i / |u_i|,
        // at s u with s that minimum.
        let (i, s) = (0..3)
            .map(|i| (i, h[i] / u[i].abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!((pl.palm_point.coords - s * u).norm() <= EXACT * 10.0);
        let mut inward = Vector3::zeros();
        inward[i] = -u[i].signum();
        // Away from the box's edges (where the normal is a choice of the normal cone).
        let second = (0..3)
            .filter(|&k| k != i)
            .map(|k| h[k] / u[k].abs())
            .fold(f64::INFINITY, f64::min);
        if second > s * (1.0 + 1e-6) {
            assert!((pl.palm_normal.into_inner() - inward).norm() <= EXACT);
        }
    }
}

#[test]
fn on_the_bulb_an_approach_through_the_sphere_gives_the_sphere_patch_frame() {
    // The paper's sphere patch at (φ, ψ) is r_p = 20 z(φ, ψ), n_p = −z, o_p = ∂z/∂φ; the
    // approach from the origin along the same direction (elevation φ, azimuth ψ) must give
    // the same point and normal, and, away from the pole, the same tangents.
    let object = bulb();
    let paper = paper_bulb_placements()
        .placements(0, &PALM, &object)
        .unwrap();
    let grid = Directions::Grid {
        elevation: Grid::Range {
            start: 0.0,
            stop: PI / 2.0,
            step: PI / 8.0,
            include_stop: true,
        },
        azimuth: Grid::Range {
            start: 0.0,
            stop: 2.0 * PI,
            step: PI / 4.0,
            include_stop: false,
        },
    };
    let thetas: Vec<f64> = (0..8).map(|k| k as f64 * PI / 12.0).collect();
    let ours = approach(Some(Point3::origin()), grid, &thetas)
        .placements(0, &PALM, &object)
        .unwrap();
    assert_eq!(ours.len(), paper.len());
    for (a, p) in ours.iter().zip(&paper) {
        assert_eq!(a.params[0].1, p.params[0].1);
        assert_eq!(a.params[1].1, p.params[1].1);
        assert!((a.palm_point - p.palm_point).norm() <= EXACT * 20.0);
        assert!((a.palm_normal.into_inner() - p.palm_normal.into_inner()).norm() <= EXACT);
        if a.params[0].1 < PI / 2.0 - 1e-9 {
            assert!((a.palm_tangents.0 - p.palm_tangents.0).norm() <= EXACT);
            assert!((a.palm_tangents.1 - p.palm_tangents.1).norm() <= EXACT);
            let (ra, rp) = (a.object_from_hand.rotation, p.object_from_hand.rotation);
            assert!(ra.angle_to(&rp) <= EXACT);
        }
    }
}

#[test]
fn algorithm_1_finds_feasible_grasps_on_the_bulb_from_100_fibonacci_directions() {
    let object = bulb();
    let hand = HandModel::paper_hand();
    let thetas: Vec<f64> = (0..8).map(|k| k as f64 * PI / 12.0).collect();
    let set = approach(None, fibonacci(100), &thetas);
    let e = set.enumerate(0, &hand.palm().point, &object).unwrap();
    assert_eq!(e.missed_rays, 0);
    assert_eq!(e.placements.len(), 800);
    let settings = FeasibleSettings {
        coupling_tolerance: 0.05,
        ..Default::default()
    };
    let result = search(
        &object,
        &hand,
        e.placements,
        std::slice::from_ref(&set.name),
        &settings,
        &|_| {},
    )
    .unwrap();
    assert!(
        result.grasps.len() >= 100,
        "{} feasible grasps",
        result.grasps.len()
    );
    // Palms on the cone as well as on the sphere.
    let on_cone = result
        .grasps
        .iter()
        .filter(|g| g.palm.as_ref().unwrap().position.z < -10.0 - 1e-9)
        .count();
    assert!(on_cone > 0);
}

#[test]
fn approach_placements_are_deterministic() {
    let object = bulb();
    let set = approach(None, fibonacci(150), &[0.0, 0.3]);
    let a = set.placements(0, &PALM, &object).unwrap();
    let b = set.placements(0, &PALM, &object).unwrap();
    assert_eq!(a, b);
}

/// Two balls of radius 5 at x = ±20: the bounding box's centre is between them.
fn two_balls() -> Object {
    let part = |x: f64| {
        Part::new(
            "ball",
            Arc::new(Ball::new(5.0).unwrap()),
            Isometry3::translation(x, 0.0, 0.0),
            0.0,
        )
        .unwrap()
    };
    Object::new(vec![part(-20.0), part(20.0)]).unwrap()
}

#[test]
fn rays_that_miss_are_skipped_and_counted() {
    let object = two_balls();
    let set = approach(None, fibonacci(200), &[0.0, 1.0]);
    let e = set.enumerate(0, &PALM, &object).unwrap();
    assert!(
        e.missed_rays > 0 && e.missed_rays < 200,
        "{}",
        e.missed_rays
    );
    assert_eq!(e.placements.len(), 2 * (200 - e.missed_rays));
    for pl in &e.placements {
        let d = object.ball_contact(&pl.palm_point, 0.0).contact.dist;
        assert!(d.abs() <= 1e-9);
        // The hit is the first one along −u: nothing of the object lies before it on the ray.
        let u = direction_of(&pl.params);
        for k in 1..50 {
            let before = pl.palm_point + u * (k as f64 * 0.5);
            assert!(object.ball_contact(&before, 0.0).contact.dist > 0.0);
        }
    }
}

#[test]
fn errors_count_zero_bad_grids_a_centre_outside_and_every_ray_missing() {
    let object = two_balls();
    let err = approach(None, fibonacci(0), &[0.0])
        .placements(0, &PALM, &object)
        .unwrap_err();
    assert!(
        matches!(err, PlacementError::EmptyGrid { grid: "count", .. }),
        "{err}"
    );
    let bad_elevation = Directions::Grid {
        elevation: Grid::Values(vec![PI]),
        azimuth: Grid::Values(vec![0.0]),
    };
    let err = approach(None, bad_elevation, &[0.0])
        .placements(0, &PALM, &object)
        .unwrap_err();
    assert!(
        matches!(
            err,
            PlacementError::BadGrid {
                grid: "elevation",
                ..
            }
        ),
        "{err}"
    );
    let empty_azimuth = Directions::Grid {
        elevation: Grid::Values(vec![0.0]),
        azimuth: Grid::Range {
            start: 0.0,
            stop: 0.0,
            step: 1.0,
            include_stop: false,
        },
    };
    let err = approach(None, empty_azimuth, &[0.0])
        .placements(0, &PALM, &object)
        .unwrap_err();
    assert!(
        matches!(
            err,
            PlacementError::EmptyGrid {
                grid: "azimuth",
                ..
            }
        ),
        "{err}"
    );
    let err = approach(Some(Point3::new(0.0, 0.0, 6.0)), fibonacci(10), &[0.0])
        .placements(0, &PALM, &object)
        .unwrap_err();
    assert!(
        err.to_string()
            .contains("outside the object's bounding box"),
        "{err}"
    );
    // Straight down between the balls: no ray reaches the object.
    let down = Directions::Grid {
        elevation: Grid::Values(vec![PI / 2.0, -PI / 2.0]),
        azimuth: Grid::Values(vec![0.0]),
    };
    let err = approach(None, down, &[0.0])
        .placements(0, &PALM, &object)
        .unwrap_err();
    assert_eq!(
        err,
        PlacementError::NoHit {
            patch: "around".into(),
            rays: 2
        }
    );
}

#[test]
fn first_hit_on_a_ball_is_analytic_and_a_ray_past_it_misses() {
    let object = ball_object(Vector3::new(1.0, 2.0, 3.0), 4.0);
    // From (11, 2, 3 + 2) along −x: the line at height 2 above the centre meets the sphere
    // at x = 1 + √(16 − 4).
    let dir = UnitVector3::new_normalize(-Vector3::x());
    let hit = object
        .first_hit(&Point3::new(11.0, 2.0, 5.0), &dir, 100.0)
        .unwrap();
    let x = 1.0 + 12.0_f64.sqrt();
    assert!((hit.point - Point3::new(x, 2.0, 5.0)).norm() <= 1e-10);
    assert!((hit.t - (11.0 - x)).abs() <= 1e-10);
    let n = Vector3::new(x - 1.0, 0.0, 2.0) / 4.0;
    assert!((hit.normal.into_inner() - n).norm() <= 1e-10);
    // Height 4.5 > radius: a miss; and a hit beyond t_max is none.
    assert!(object
        .first_hit(&Point3::new(11.0, 2.0, 7.5), &dir, 100.0)
        .is_none());
    assert!(object
        .first_hit(&Point3::new(11.0, 2.0, 5.0), &dir, 1.0)
        .is_none());
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

#[test]
fn the_bulb_approach_example_loads_with_800_placements() {
    let scene = load_scene(
        &examples().join("bulb_approach.toml"),
        &SceneOverrides::default(),
    )
    .unwrap();
    let set = &scene.problem.placement_sets[0];
    assert!(matches!(
        set.patch,
        Patch::Approach {
            center: None,
            directions: Directions::Fibonacci { count: 100 }
        }
    ));
    let pls = set
        .placements(0, &scene.problem.hand.palm().point, &scene.problem.object)
        .unwrap();
    assert_eq!(pls.len(), 800);
}

/// Writes a variant of the bulb scene with `placements` replacing its placement set.
fn bulb_variant(tag: &str, placements: &str) -> PathBuf {
    let text = std::fs::read_to_string(examples().join("bulb_approach.toml")).unwrap();
    let start = text.find("[[placements]]").unwrap();
    let end = text.find("[search]").unwrap();
    let hand = examples().join("hands/paper_hand.toml");
    let text = format!("{}{placements}\n{}", &text[..start], &text[end..]).replace(
        "hand = \"hands/paper_hand.toml\"",
        &format!("hand = {:?}", hand.display().to_string()),
    );
    let path = std::env::temp_dir().join(format!(
        "grasplan-approach-{}-{tag}.toml",
        std::process::id()
    ));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn scene_files_name_the_field_of_a_bad_approach_patch() {
    let cases = [
        (
            "count0",
            r#"[[placements]]
name = "around"
patch = { kind = "approach", directions = "fibonacci", count = 0 }
theta = { values = [0] }"#,
            "placements[0].patch.count",
        ),
        (
            "nocount",
            r#"[[placements]]
name = "around"
patch = { kind = "approach", directions = "fibonacci" }
theta = { values = [0] }"#,
            "placements[0].patch.count",
        ),
        (
            "phi",
            r#"[[placements]]
name = "around"
patch = { kind = "approach", directions = "fibonacci", count = 10 }
phi = { values = [0] }
theta = { values = [0] }"#,
            "placements[0].phi",
        ),
        (
            "noazimuth",
            r#"[[placements]]
name = "around"
patch = { kind = "approach", directions = "grid", elevation = { values = [0] } }
theta = { values = [0] }"#,
            "placements[0].patch.azimuth",
        ),
        (
            "centre",
            r#"[[placements]]
name = "around"
patch = { kind = "approach", directions = "fibonacci", count = 10, center = [0, 0, 100] }
theta = { values = [0] }"#,
            "outside the object's bounding box",
        ),
    ];
    for (tag, placements, expect) in cases {
        let path = bulb_variant(tag, placements);
        let err = load_scene(&path, &SceneOverrides::default()).unwrap_err();
        let _ = std::fs::remove_file(&path);
        assert!(err.to_string().contains(expect), "{tag}: {err}");
    }
    // A grid scene loads: 7 elevations (poles included) × 12 azimuths.
    let path = bulb_variant(
        "grid",
        r#"[[placements]]
name = "around"
patch = { kind = "approach", directions = "grid", elevation = { start = -90, stop = 90, step = 30, include_stop = true }, azimuth = { start = 0, stop = 360, step = 30 } }
theta = { values = [0] }"#,
    );
    let scene = load_scene(&path, &SceneOverrides::default()).unwrap();
    let _ = std::fs::remove_file(&path);
    let pls = scene.problem.placement_sets[0]
        .placements(0, &scene.problem.hand.palm().point, &scene.problem.object)
        .unwrap();
    assert_eq!(pls.len(), 7 * 12);
}

/// A small seeded generator (64-bit LCG), uniform in [−0.5, 0.5).
fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    }
}

/// A wide, shallow, thin-walled cup (wall 0.8, radius 60, height 20, bottom 2) with every
/// vertex moved by up to ±0.08 per axis, as a scanned one is: V-HACD cuts it into thin
/// parts, and on one of them (part 7, 59 faces) the polytope's closest-point descent from
/// the approach start of the direction at elevation −2.39°, azimuth 245.5° stops at a point
/// 27.51 away where the closest is 27.45: Newton stepped past the surface into the part.
fn scanned_thin_cup() -> (Object, Vec<grasplan::geometry::shapes::ConvexPolytope>) {
    use grasplan::mesh::procedural::{mug, MugDimensions};
    use grasplan::mesh::{decompose, DecompositionSettings, TriMesh};
    let d = MugDimensions {
        wall: 0.8,
        outer_radius: 60.0,
        height: 20.0,
        bottom: 2.0,
        ..Default::default()
    };
    let m = mug(&d).unwrap();
    let mut rnd = lcg(2);
    let v: Vec<Point3> = m
        .vertices
        .iter()
        .map(|p| p + Vector3::new(rnd(), rnd(), rnd()) * 0.16)
        .collect();
    let m = TriMesh::from_raw(Path::new("cup"), v, m.triangles.clone())
        .unwrap()
        .0;
    let settings = DecompositionSettings {
        concavity: 0.002,
        max_parts: 64,
        ..Default::default()
    };
    let polys = decompose(Path::new("cup"), &m, &settings).unwrap().parts;
    let parts = polys
        .iter()
        .enumerate()
        .map(|(i, p)| {
            Part::new(
                format!("cup#{i}"),
                Arc::new(p.clone()),
                Isometry3::identity(),
                0.0,
            )
            .unwrap()
        })
        .collect();
    (Object::new(parts).unwrap(), polys)
}

/// Where the ray enters the union of polytope parts: the least entry over the parts, each by
/// clipping the ray against the part's face planes (independent of any distance query).
fn clipped_entry(
    polys: &[grasplan::geometry::shapes::ConvexPolytope],
    origin: &Point3,
    dir: &Vector3,
) -> Option<f64> {
    let mut best: Option<f64> = None;
    for poly in polys {
        let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
        for f in poly.faces() {
            let nd = f.normal.dot(dir);
            let s = f.normal.dot(&origin.coords) - f.offset;
            if nd == 0.0 {
                if s > 0.0 {
                    hi = f64::NEG_INFINITY;
                }
                continue;
            }
            if nd < 0.0 {
                lo = lo.max(-s / nd);
            } else {
                hi = hi.min(-s / nd);
            }
        }
        if lo <= hi && best.is_none_or(|b| lo < b) {
            best = Some(lo);
        }
    }
    best
}

#[test]
fn approach_hits_on_a_scanned_thin_cup_are_on_its_surface_where_the_ray_enters_the_parts() {
    let (object, polys) = scanned_thin_cup();
    let r = object.bounding_radius();
    let set = approach(None, fibonacci(120), &[0.0]);
    let e = set.enumerate(0, &PALM, &object).unwrap();
    assert_eq!((e.missed_rays, e.dropped_placements), (0, 0));
    assert_eq!(e.placements.len(), 120);
    let (c, half) = object.bounding_box();
    let start = 1.01 * half.norm() + f64::MIN_POSITIVE;
    for pl in &e.placements {
        let d = object.ball_contact(&pl.palm_point, 0.0).contact.dist;
        assert!(d.abs() <= 1e-9 * r, "{:?}: {d}", pl.params);
        let u = direction_of(&pl.params);
        let origin = c + u * start;
        let entry = clipped_entry(&polys, &origin, &-u).unwrap();
        let t = (pl.palm_point - origin).norm();
        assert!(
            (t - entry).abs() <= 1e-9 * r,
            "{:?}: t {t}, entry {entry}",
            pl.params
        );
    }
}

/// A ball of radius `radius` whose point query reports only the side of the surface (±1,
/// with the radial normal), not the distance: a part whose distance query is off, as a
/// user-added shape's may be. Ray casts against it land inside it.
#[derive(Debug)]
struct SideOnlyBall {
    radius: f64,
}

impl grasplan::geometry::support::SupportMap for SideOnlyBall {
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        Point3::from(dir.normalize() * self.radius)
    }
}

impl grasplan::geometry::ConvexShape for SideOnlyBall {
    fn local_point_signed_distance(
        &self,
        point: &Point3,
    ) -> Option<grasplan::geometry::PointProjection> {
        let r = point.coords.norm();
        let normal = UnitVector3::new_normalize(point.coords);
        Some(grasplan::geometry::PointProjection {
            dist: if r > self.radius { 1.0 } else { -1.0 },
            point: Point3::from(normal.into_inner() * self.radius),
            normal,
        })
    }

    fn kind(&self) -> &'static str {
        "side-only ball"
    }

    fn bounding_radius(&self) -> f64 {
        self.radius
    }
}

#[test]
fn approach_placements_whose_palm_point_is_off_the_surface_are_dropped_and_counted() {
    use grasplan::plan::report::Report;
    use grasplan::plan::{search_scene, Planner, Silent};
    // The bulb with a side-only ball of radius 8 above it (z from 22 to 38): the approach
    // rays from above stop inside that ball, 1 inside by its own measure.
    let mut scene = load_scene(
        &examples().join("bulb_approach.toml"),
        &SceneOverrides::default(),
    )
    .unwrap();
    let mut parts = scene.problem.object.parts().to_vec();
    parts.push(
        Part::new(
            "side-only ball",
            Arc::new(SideOnlyBall { radius: 8.0 }),
            Isometry3::translation(0.0, 0.0, 30.0),
            0.0,
        )
        .unwrap(),
    );
    scene.problem.object = Object::new(parts).unwrap();
    let set = &scene.problem.placement_sets[0];
    let e = set
        .enumerate(0, &scene.problem.hand.palm().point, &scene.problem.object)
        .unwrap();
    assert!(e.dropped_placements > 0, "nothing dropped");
    assert_eq!(e.dropped_placements % 8, 0, "whole directions (8 θ each)");
    assert_eq!(
        e.placements.len() + e.dropped_placements,
        800 - 8 * e.missed_rays
    );
    // Every dropped direction points at the side-only ball, every kept palm on the surface.
    let r = scene.problem.object.bounding_radius();
    for pl in &e.placements {
        let d = scene
            .problem
            .object
            .ball_contact(&pl.palm_point, 0.0)
            .contact
            .dist;
        assert!(d.abs() <= 1e-9 * r, "{:?}: {d}", pl.params);
    }
    // The search runs on the rest, and the report counts the dropped ones.
    let search = search_scene(&scene.problem, &Silent).unwrap();
    assert_eq!(search.stats.dropped_placements, e.dropped_placements);
    assert_eq!(search.stats.placements, e.placements.len());
    let result = Planner::default()
        .plan(&scene.problem)
        .map(|p| p.result)
        .unwrap();
    let report = Report::new(&scene.problem, Some(&scene.path), &result);
    assert_eq!(report.search.dropped_placements, e.dropped_placements);
}

//! The figures of the bundled examples: where points land in the pictures, that the plotted
//! σ and Q are the library's, and that degenerate plans (a task no grasp holds, no feasible
//! grasp) still give every figure.

use grasplan::contact::ContactModel;
use grasplan::files::scene::{load_scene, Scene, SceneOverrides};
use grasplan::plan::report::Report;
use grasplan::plan::{grasp_contacts, PlanResult};
use grasplan::quality::{q, GraspEvaluator, Quality, QualitySettings};
use grasplan::task::Task;
use grasplan_figures::camera::Camera;
use grasplan_figures::grasp::{self, CONTACT_COLOR, ORIGIN_COLOR, VIEWPOINTS};
use grasplan_figures::model::{view_data, PlanData};
use grasplan_figures::qmap::{qmap_data, Cell};
use grasplan_figures::sigma::{sigma_plot_data, SIGMA_TOLERANCE};
use grasplan_figures::{render_all, RenderOptions};
use nalgebra::{Vector3, Vector6};
use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

fn planned(scene: Scene) -> (Scene, PlanResult, Report) {
    let result = grasplan::plan::Planner::default()
        .plan(&scene.problem)
        .map(|p| p.result)
        .unwrap();
    let report = Report::new(&scene.problem, Some(&scene.path), &result);
    (scene, result, report)
}

fn bulb() -> (Scene, PlanResult, Report) {
    planned(load_scene(&example("bulb.toml"), &SceneOverrides::default()).unwrap())
}

/// The RGB of pixel (x, y) of a PNG file's bytes.
fn png_pixel(png_bytes: &[u8], x: usize, y: usize) -> [u8; 3] {
    let dec = png::Decoder::new(std::io::Cursor::new(png_bytes.to_vec()));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let i = (y * info.width as usize + x) * 3;
    [buf[i], buf[i + 1], buf[i + 2]]
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// The report's cross table: Q under `task` of the optimum of task `optimum_of`.
fn cross_q(report: &Report, optimum_of: &str, task: &Task) -> f64 {
    let row = report
        .cross
        .iter()
        .find(|r| r.optimum_of == optimum_of)
        .unwrap();
    row.q[task.name()].unwrap()
}

/// Task a's optimum (the paper's φ = 0, ψ = π, θ = 0) has its palm contact at (−20, 0, 0)
/// with inward normal +x, so the hand comes from −x: the oblique view looks from azimuth
/// π + π/4, elevation 35°. The palm contact and the object's origin must land where the
/// orthographic projection puts them, and the PNG must show the contact dot and the origin
/// marker there.
#[test]
fn the_palm_contact_and_the_object_origin_land_at_their_projected_pixels() {
    let (scene, _, report) = bulb();
    let data = PlanData::new(&scene.problem, &report).unwrap();
    let view = view_data(&data, 1).unwrap();
    let g = &view.tasks[0].grasps[0];
    let palm = g.contacts.iter().find(|c| c.by == "palm").unwrap();
    assert!(close(palm.position[0], -20.0, 1e-9) && close(palm.normal[0], 1.0, 1e-9));

    let vp = &VIEWPOINTS[1];
    assert_eq!(vp.name, "oblique");
    let cam: Camera = grasp::grasp_camera(&view, Some(g), vp);
    let az = std::f64::consts::PI + std::f64::consts::FRAC_PI_4;
    let el = 35f64.to_radians();
    let toward = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
    let right = Vector3::new(-az.sin(), az.cos(), 0.0);
    let up = toward.cross(&right);
    assert!((cam.toward - toward).norm() < 1e-9 && (cam.right - right).norm() < 1e-9);

    // Camera maths: pixel offsets of the contact from the origin.
    let o = cam.project(&[0.0, 0.0, 0.0]);
    let p = cam.project(&palm.position);
    let d = Vector3::from(palm.position);
    assert!(close(p[0] - o[0], cam.scale * d.dot(&right), 1e-9));
    assert!(close(p[1] - o[1], -cam.scale * d.dot(&up), 1e-9));
    // Inside the picture, below the legend.
    for q in [o, p] {
        assert!(
            q[0] > 0.0 && q[0] < grasp::WIDTH as f64 && q[1] > 78.0 && q[1] < grasp::HEIGHT as f64
        );
    }

    // The PNG shows the markers there.
    let legend = grasplan_figures::grasp_legend(&data, 0, vp);
    let canvas = grasp::draw_grasp(&view, Some(g), &cam, &legend);
    let png_bytes = canvas
        .to_png(grasplan_figures::PngCompression::Fast)
        .unwrap();
    let px = |q: [f64; 3]| png_pixel(&png_bytes, q[0].floor() as usize, q[1].floor() as usize);
    let c = CONTACT_COLOR;
    assert_eq!(px(p), [c.0, c.1, c.2], "contact at {p:?}");
    let k = ORIGIN_COLOR;
    assert_eq!(px(o), [k.0, k.1, k.2], "origin at {o:?}");
    // And the object (sphere S's blue, shaded) a little beside the origin marker.
    let beside = png_pixel(&png_bytes, (o[0] + 12.0) as usize, (o[1] + 20.0) as usize);
    assert!(beside[2] > beside[0] && beside[2] > 100, "{beside:?}");
}

/// The bulb's sphere S reaches into its cone C below z = −10 (h1): the meshes drawn are the
/// surface of the union, with S's cap inside C and C's rim inside S cut away, and the rest
/// of each part kept.
#[test]
fn the_bulbs_parts_are_drawn_as_the_surface_of_their_union() {
    let scene = load_scene(&example("bulb.toml"), &SceneOverrides::default()).unwrap();
    let meshes = grasplan_figures::model::scene_meshes(&scene.problem).unwrap();
    let (sphere, cone) = (&meshes.object[0], &meshes.object[1]);
    assert_eq!(
        (sphere.name.as_str(), cone.name.as_str()),
        ("sphere S", "cone C")
    );
    let centroids = |m: &grasplan_figures::view::MeshView| -> Vec<Vector3<f64>> {
        m.triangles
            .iter()
            .map(|t| {
                t.iter()
                    .map(|&i| Vector3::from(m.vertices[i as usize]))
                    .sum::<Vector3<f64>>()
                    / 3.0
            })
            .collect()
    };
    // C's radius at height z: R2 = 6.93 at z = −28 to R1 = 17.32 at z = −10.
    let cone_radius =
        |z: f64| 6.928203230275509 + (z + 28.0) / 18.0 * (17.320508075688775 - 6.928203230275509);
    let s = centroids(sphere);
    let inside_cone =
        |c: &Vector3<f64>| c.z > -27.5 && c.z < -10.5 && c.x.hypot(c.y) < cone_radius(c.z) - 0.5;
    assert!(!s.iter().any(inside_cone), "a facet of S inside C");
    assert!(s.iter().all(|c| c.z > -11.0), "S keeps part of its cap");
    assert!(
        s.iter().any(|c| c.z > 19.0) && s.iter().any(|c| c.z < -9.0),
        "S lost more than its cap"
    );
    let c = centroids(cone);
    assert!(!c.iter().any(|c| c.norm() < 19.5), "a facet of C inside S");
    assert!(
        c.iter().any(|c| c.z < -27.0) && c.iter().any(|c| c.z > -12.0),
        "C lost more than its rim"
    );
}

/// The palm disc touches sphere S of the bulb at the palm contact, and rests on the flat top
/// of ellipsoid E of the bottle; seen from the hand's side, no pixel of the disc shows the
/// blue of S or E (sorting by centroid depth alone drew sphere facets through the disc, in
/// spokes about the contact, and E's top over the disc).
#[test]
fn the_palm_disc_hides_the_object_behind_it() {
    for name in ["bulb.toml", "bottle.toml"] {
        let (scene, _, report) =
            planned(load_scene(&example(name), &SceneOverrides::default()).unwrap());
        palm_disc_hides_the_object(&scene, &report, name);
    }
}

fn palm_disc_hides_the_object(scene: &Scene, report: &Report, name: &str) {
    let data = PlanData::new(&scene.problem, report).unwrap();
    let view = view_data(&data, 1).unwrap();
    let mut checked = 0;
    for (ti, task) in view.tasks.iter().enumerate() {
        let g = &task.grasps[0];
        let palm = &g.hand.palm;
        let centre = Vector3::from(palm.vertices[0]);
        let outward = (Vector3::from(g.hand.axle[0]) - centre).normalize();
        for vp in &VIEWPOINTS {
            let cam = grasp::grasp_camera(&view, Some(g), vp);
            let rim = Vector3::from(palm.vertices[1]) - centre;
            // From the hand's side, with the disc at least 20 px across its short axis.
            if outward.dot(&cam.toward) * rim.norm() * cam.scale < 10.0 {
                continue;
            }
            let legend = grasplan_figures::grasp_legend(&data, ti, vp);
            let canvas = grasp::draw_grasp(&view, Some(g), &cam, &legend);
            let png_bytes = canvas
                .to_png(grasplan_figures::PngCompression::Fast)
                .unwrap();
            // The object frame's axes and their labels are drawn over everything.
            let axis = view.radius * 0.22;
            let o = cam.project(&[0.0; 3]);
            let tips =
                [[axis, 0.0, 0.0], [0.0, axis, 0.0], [0.0, 0.0, axis]].map(|t| cam.project(&t));
            let near_axes = |q: [f64; 3]| {
                tips.iter().any(|b| {
                    let (dx, dy) = (b[0] - o[0], b[1] - o[1]);
                    let t = (((q[0] - o[0]) * dx + (q[1] - o[1]) * dy)
                        / (dx * dx + dy * dy).max(1e-12))
                    .clamp(0.0, 1.0);
                    let line = (q[0] - o[0] - t * dx).hypot(q[1] - o[1] - t * dy);
                    line < 6.0 || (q[0] - b[0]).hypot(q[1] - b[1]) < 18.0
                })
            };
            for r in &palm.vertices[1..] {
                for f in [0.15, 0.3, 0.45, 0.6, 0.75, 0.9] {
                    let x = centre + (Vector3::from(*r) - centre) * f;
                    let q = cam.project(&x.into());
                    if near_axes(q) {
                        continue;
                    }
                    let [red, _, blue] =
                        png_pixel(&png_bytes, q[0].floor() as usize, q[1].floor() as usize);
                    assert!(
                        blue as i32 <= red as i32 + 20,
                        "{name}, task {ti}, {} view: object blue {red}/{blue} on the disc at {q:?}",
                        vp.name
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked >= 100, "{name}: only {checked} disc pixels seen");
}

/// The plotted σ_min of each task's optimum are the library's σ_min of that grasp's contacts
/// (taken from the plan, not the report), and the cross series' Q is the cross table's.
#[test]
fn sigma_plot_data_is_the_librarys_sigma_and_the_cross_table() {
    let (scene, result, report) = bulb();
    let data = PlanData::new(&scene.problem, &report).unwrap();
    let settings = QualitySettings {
        record_sigmas: true,
        parallel: false,
        ..grasplan::plan::quality_settings(&scene.problem.contact)
    };
    for (ti, task) in scene.problem.tasks.iter().enumerate() {
        let plot = sigma_plot_data(&data, ti).unwrap();
        assert_eq!(plot.x.len(), 500);
        assert!(plot.is_time);
        for s in &plot.series {
            let contacts =
                grasp_contacts(&result.search.grasps[s.grasp], &scene.problem.contact).unwrap();
            let Quality::Holds {
                q: qv,
                critical_index,
                sigmas: Some(sig),
            } = q(&contacts, &settings, task).unwrap()
            else {
                panic!("the bulb's optima hold both tasks");
            };
            assert_eq!(s.sigmas.len(), sig.len());
            for (a, b) in s.sigmas.iter().zip(&sig) {
                assert!(close(a.unwrap(), *b, 1e-12));
            }
            let (sq, sk) = s.q.unwrap();
            assert!(close(sq, qv, 1e-12) && sk == critical_index);
            assert!(close(cross_q(&report, &s.optimum_of, task), sq, 1e-12));
        }
        let own = &plot.series[0];
        let opt = report.tasks[ti].optimum.as_ref().unwrap();
        assert_eq!(own.grasp, opt.grasp);
        assert!(close(own.q.unwrap().0, opt.q, 1e-12) && own.q.unwrap().1 == opt.critical.index);
        // The time axis is the task's sample times.
        assert!(close(
            plot.x[opt.critical.index],
            opt.critical.time.unwrap(),
            1e-12
        ));
    }
}

/// With the exact cone the σ plot's values are the interior-point solves' to within half of
/// max(1, Q) [`SIGMA_TOLERANCE`] (most of them from the LP bracket), exact at the critical
/// sample, never above Q; Q and k̂ are the report's. The bottle's polytope vertices are the
/// solves' own values.
#[test]
fn the_exact_cones_sigma_plot_is_within_its_tolerance_of_the_solves() {
    let overrides = SceneOverrides {
        model: Some(ContactModel::ExactCone),
        ..SceneOverrides::default()
    };
    let (scene, result, report) = planned(load_scene(&example("bulb.toml"), &overrides).unwrap());
    let data = PlanData::new(&scene.problem, &report).unwrap();
    let settings = QualitySettings {
        record_sigmas: false,
        parallel: false,
        ..grasplan::plan::quality_settings(&scene.problem.contact)
    };
    let mut approximate = 0;
    for (ti, task) in scene.problem.tasks.iter().enumerate() {
        let plot = sigma_plot_data(&data, ti).unwrap();
        assert_eq!(plot.series.len(), 2);
        for s in &plot.series {
            let contacts =
                grasp_contacts(&result.search.grasps[s.grasp], &scene.problem.contact).unwrap();
            let mut ev = GraspEvaluator::new(&contacts, &settings).unwrap();
            let (q, k) = s.q.unwrap();
            for (j, (a, w)) in s.sigmas.iter().zip(task.samples()).enumerate() {
                let a = a.unwrap();
                let e = ev.sigma_cold(&w.wrench).unwrap().sigma().unwrap();
                assert!(
                    (a - e).abs() <= 0.5 * SIGMA_TOLERANCE * q.max(1.0) + 1e-8 && a <= q,
                    "task {ti}, grasp {}, sample {j}: {a} vs {e}",
                    s.grasp
                );
                approximate += usize::from((a - e).abs() > 1e-8);
            }
            assert_eq!(s.sigmas[k], Some(q));
            assert!(close(cross_q(&report, &s.optimum_of, task), q, 1e-12));
        }
        let opt = report.tasks[ti].optimum.as_ref().unwrap();
        assert_eq!(plot.series[0].q, Some((opt.q, opt.critical.index)));
    }
    assert!(approximate > 1000, "{approximate} values from the bracket");

    let (scene, result, report) = planned(load_scene(&example("bottle.toml"), &overrides).unwrap());
    let data = PlanData::new(&scene.problem, &report).unwrap();
    for (ti, task) in scene.problem.tasks.iter().enumerate() {
        for s in &sigma_plot_data(&data, ti).unwrap().series {
            let contacts =
                grasp_contacts(&result.search.grasps[s.grasp], &scene.problem.contact).unwrap();
            let mut ev = GraspEvaluator::new(&contacts, &settings).unwrap();
            let solves: Vec<Option<f64>> = task
                .samples()
                .iter()
                .map(|w| ev.sigma_cold(&w.wrench).unwrap().sigma())
                .collect();
            assert_eq!(s.sigmas, solves, "bottle, task {ti}, grasp {}", s.grasp);
        }
    }
}

/// The Q map's cell at the optimum's placement shows the report's Q and grasp, and it is the
/// smallest Q of the map; every placement with a grasp is not "infeasible".
#[test]
fn qmap_cell_of_the_optimum_is_the_reported_q() {
    let (scene, _, report) = bulb();
    let data = PlanData::new(&scene.problem, &report).unwrap();
    assert_eq!(data.placements.len(), 320);
    for ti in 0..2 {
        let map = qmap_data(&data, ti);
        let opt = report.tasks[ti].optimum.as_ref().unwrap();
        let at = report.grasps[opt.grasp].placement_index;
        assert_eq!(map.optimum, Some(at));
        match map.cells[at] {
            Cell::Holds { q, grasp } => {
                assert!(close(q, opt.q, 1e-12));
                assert_eq!(grasp, opt.grasp);
            }
            other => panic!("{other:?}"),
        }
        for (i, c) in map.cells.iter().enumerate() {
            let has_grasp = report.grasps.iter().any(|g| g.placement_index == i);
            assert_eq!(has_grasp, !matches!(c, Cell::Infeasible), "placement {i}");
            if let Cell::Holds { q, .. } = c {
                assert!(*q >= opt.q - 1e-12);
            }
        }
    }
}

/// With Q from the report (`--all-q`) or computed by the figures, the same Q.
#[test]
fn q_of_every_grasp_is_the_all_q_of_the_plan() {
    let scene = load_scene(&example("bulb.toml"), &SceneOverrides::default()).unwrap();
    let result = grasplan::plan::Planner::new(grasplan::plan::PlannerSettings {
        all_q: true,
        ..Default::default()
    })
    .plan(&scene.problem)
    .map(|p| p.result)
    .unwrap();
    let with = Report::new(&scene.problem, Some(&scene.path), &result);
    let mut without = with.clone();
    for t in &mut without.tasks {
        t.q_by_grasp = None;
    }
    let a = PlanData::new(&scene.problem, &with).unwrap();
    let b = PlanData::new(&scene.problem, &without).unwrap();
    assert_eq!(a.q, b.q);
    // The ranking puts the optimum first, then by Q.
    let r = b.ranking(0);
    assert_eq!(r[0], with.tasks[0].optimum.as_ref().unwrap().grasp);
    assert!(r.windows(2).skip(1).all(|w| b.q[0][w[0]] <= b.q[0][w[1]]));
}

/// A task that no frictionless grasp of the bulb can hold: a pure moment about z (every
/// normal of the sphere passes through the origin, every normal of the cone meets the z
/// axis, so no contact force has a moment about z).
#[test]
fn a_task_no_grasp_holds_still_gets_every_figure() {
    let overrides = SceneOverrides {
        model: Some(ContactModel::Frictionless),
        ..SceneOverrides::default()
    };
    let mut scene = load_scene(&example("bulb.toml"), &overrides).unwrap();
    // A push through the origin, which frictionless grasps on the sphere can resist.
    scene.problem.tasks.push(
        Task::from_vertices("push", vec![Vector6::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0)]).unwrap(),
    );
    scene.problem.tasks.push(
        Task::from_vertices("twist", vec![Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0)]).unwrap(),
    );
    let (scene, _, report) = planned(scene);
    assert!(report.tasks[2].optimum.is_some());
    assert!(report.tasks[3].optimum.is_none());
    let data = PlanData::new(&scene.problem, &report).unwrap();
    assert!(data.q[3].iter().all(Option::is_none));
    assert!(qmap_data(&data, 3)
        .cells
        .iter()
        .all(|c| !matches!(c, Cell::Holds { .. })));
    let dir = tempfile::tempdir().unwrap();
    let files = render_all(
        &scene.problem,
        &report,
        dir.path(),
        &RenderOptions::default(),
    )
    .unwrap();
    assert_eq!(files.len(), 2 + 4 * 5 * 2); // view.json, view.html, 5 drawings × (SVG, PNG) per task
    assert!(dir.path().join("qmap-twist.png").is_file());
    assert!(dir.path().join("grasp-twist-side.svg").is_file());
    // The other tasks' optima cannot hold "twist": their σ series say so, sample by sample.
    let plot = sigma_plot_data(&data, 3).unwrap();
    assert!(plot.series.iter().any(|s| s.optimum_of == "push"));
    assert!(plot
        .series
        .iter()
        .all(|s| s.q.is_none() && s.sigmas.iter().all(Option::is_none)));
}

/// No feasible grasp at all (the bottle with a tight coupling tolerance).
#[test]
fn an_empty_plan_still_gets_every_figure() {
    let overrides = SceneOverrides {
        coupling_tolerance: Some(1e-6),
        ..SceneOverrides::default()
    };
    let (scene, _, report) = planned(load_scene(&example("bottle.toml"), &overrides).unwrap());
    assert!(report.grasps.is_empty());
    let dir = tempfile::tempdir().unwrap();
    let files = render_all(
        &scene.problem,
        &report,
        dir.path(),
        &RenderOptions::default(),
    )
    .unwrap();
    assert_eq!(files.len(), 2 + 2 * 5 * 2);
    assert!(files.iter().all(|f| f.is_file()));
}

/// The same scene and report give byte-identical files, on any number of threads.
#[test]
fn figures_are_identical_across_runs_and_thread_counts() {
    let (scene, _, report) = bulb();
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let opts = RenderOptions::default();
    let fa = render_all(&scene.problem, &report, a.path(), &opts).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let fb = pool
        .install(|| render_all(&scene.problem, &report, b.path(), &opts))
        .unwrap();
    assert_eq!(fa.len(), fb.len());
    for (x, y) in fa.iter().zip(&fb) {
        assert_eq!(x.file_name(), y.file_name());
        assert_eq!(
            std::fs::read(x).unwrap(),
            std::fs::read(y).unwrap(),
            "{}",
            x.display()
        );
    }
    // No picture format: only the view files, and the pictures of the run before removed.
    let none = RenderOptions {
        svg: false,
        png: false,
        ..opts
    };
    let fc = render_all(&scene.problem, &report, a.path(), &none).unwrap();
    let names: Vec<_> = fc
        .iter()
        .map(|p| p.file_name().unwrap().to_owned())
        .collect();
    assert_eq!(names, ["view.json", "view.html"]);
    assert_eq!(std::fs::read_dir(a.path()).unwrap().count(), 2);
}

/// A report of another scene is refused, naming both scenes.
#[test]
fn a_report_of_another_scene_is_a_mismatch() {
    let (_, _, report) = bulb();
    let bottle = load_scene(&example("bottle.toml"), &SceneOverrides::default()).unwrap();
    let err = PlanData::new(&bottle.problem, &report)
        .unwrap_err()
        .to_string();
    assert!(err.contains("bulb") && err.contains("bottle"), "{err}");
}

/// Placements that do not form a grid over their parameters (as directions on a Fibonacci
/// sphere would) are drawn as a scatter: one marker per placement, the optimum ringed.
#[test]
fn placements_off_a_grid_are_drawn_as_a_scatter() {
    use grasplan_figures::canvas::Shape;
    let (scene, _, report) = bulb();
    let mut data = PlanData::new(&scene.problem, &report).unwrap();
    let n = data.placements.len();
    for (i, p) in data.placements.iter_mut().enumerate() {
        p.params[1].1 += 1e-3 * i as f64;
    }
    let map = qmap_data(&data, 0);
    let canvas = grasplan_figures::qmap::draw_qmap(&data, &map);
    let circles = canvas
        .shapes
        .iter()
        .filter(|s| matches!(s, Shape::Circle { .. }))
        .count();
    // One marker per placement, the optimum's ring, and the key's ring.
    assert_eq!(circles, n + 2);
    let facets = canvas
        .shapes
        .iter()
        .filter(|s| matches!(s, Shape::Facet { .. }))
        .count();
    // Only the colour bar (50 steps, two facets each): no grid cells.
    assert_eq!(facets, 100);
}

/// Regression: a part thinner than the support points' spacing (a slab of a decomposed
/// mesh's wall) thinned to a flat point set and could not be drawn.
#[test]
fn a_thin_slab_part_is_tessellated_with_its_thickness() {
    use grasplan::geometry::fibonacci_directions;
    use grasplan::geometry::object::Part;
    use grasplan::geometry::shapes::Cuboid;
    use grasplan::geometry::Isometry3;
    use grasplan_figures::model::part_mesh;
    let slab = Part::new(
        "slab",
        std::sync::Arc::new(Cuboid::new(Vector3::new(20.0, 20.0, 0.4)).unwrap()),
        Isometry3::identity(),
        0.0,
    )
    .unwrap();
    let mesh = part_mesh(&slab, &fibonacci_directions(400)).unwrap();
    let (lo, hi) = mesh
        .vertices
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), v| {
            (lo.min(v[2]), hi.max(v[2]))
        });
    assert!(
        (lo + 0.4).abs() < 1e-12 && (hi - 0.4).abs() < 1e-12,
        "z in [{lo}, {hi}]"
    );
    assert!(mesh.triangles.len() >= 12);
}

/// Approach placements (a Fibonacci set of directions × θ) are drawn as a map of directions:
/// one marker per direction (elevation up, azimuth across) with its best Q over θ.
#[test]
fn approach_placements_are_drawn_one_marker_per_direction() {
    use grasplan_figures::canvas::Shape;
    let scene = load_scene(&example("bulb_approach.toml"), &SceneOverrides::default()).unwrap();
    let (scene, _, report) = planned(scene);
    let data = PlanData::new(&scene.problem, &report).unwrap();
    let mut directions: Vec<(u64, u64)> = data
        .placements
        .iter()
        .map(|p| (p.params[0].1.to_bits(), p.params[1].1.to_bits()))
        .collect();
    directions.sort();
    directions.dedup();
    assert!(directions.len() < data.placements.len());
    let map = qmap_data(&data, 0);
    let canvas = grasplan_figures::qmap::draw_qmap(&data, &map);
    let circles = canvas
        .shapes
        .iter()
        .filter(|s| matches!(s, Shape::Circle { .. }))
        .count();
    // One marker per direction, the optimum's ring, and the key's ring.
    assert_eq!(circles, directions.len() + 2);
}

/// The paper hand's three equal balls are tessellated once: every tip's mesh is the one
/// `tip_mesh` gives for that finger alone, under its own name.
#[test]
fn equal_fingertips_share_one_tessellation_under_their_own_names() {
    use grasplan::geometry::fibonacci_directions;
    use grasplan_figures::model::{scene_meshes, tip_mesh, TIP_DIRECTIONS};
    let scene = load_scene(&example("bulb.toml"), &SceneOverrides::default()).unwrap();
    let meshes = scene_meshes(&scene.problem).unwrap();
    let fingers = scene.problem.hand.fingers();
    assert_eq!(meshes.tips.len(), fingers.len());
    let dirs = fibonacci_directions(TIP_DIRECTIONS);
    for (mesh, f) in meshes.tips.iter().zip(fingers) {
        let alone = tip_mesh(&format!("{} tip", f.name()), f.tip(), &dirs).unwrap();
        assert_eq!(mesh, &alone);
    }
}

/// Mesh vertices carry 6 significant digits, so view.json is short and reads back as the
/// very view the pictures were drawn from.
#[test]
fn view_json_has_six_digit_vertices_and_reads_back_exactly() {
    use grasplan_figures::model::{round_significant, VERTEX_DIGITS};
    assert_eq!(round_significant(123.456789, 6), 123.457);
    assert_eq!(round_significant(-0.000123456789, 6), -0.000123457);
    assert_eq!(round_significant(98765432.1, 6), 98765400.0);
    assert_eq!(round_significant(0.0, 6), 0.0);
    let (scene, _, report) = bulb();
    let data = PlanData::new(&scene.problem, &report).unwrap();
    let view = view_data(&data, 3).unwrap();
    let json = serde_json::to_string(&view).unwrap();
    let back: grasplan_figures::view::ViewData = serde_json::from_str(&json).unwrap();
    assert_eq!(back, view);
    let meshes = view.object.iter().chain(
        view.tasks
            .iter()
            .flat_map(|t| &t.grasps)
            .flat_map(|g| std::iter::once(&g.hand.palm).chain(&g.hand.tips)),
    );
    for m in meshes {
        for c in m.vertices.iter().flatten() {
            assert_eq!(
                *c,
                round_significant(*c, VERTEX_DIGITS),
                "{c} in {}",
                m.name
            );
            let digits = format!("{c:e}")
                .split('e')
                .next()
                .unwrap()
                .chars()
                .filter(char::is_ascii_digit)
                .count();
            assert!(digits <= VERTEX_DIGITS as usize, "{c} in {}", m.name);
        }
    }
}

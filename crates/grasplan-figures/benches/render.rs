//! The figures of the bulb, one thread, by stage: checking the report and Q of every grasp
//! (`PlanData::new`), the meshes (`view_data`), the drawings, their SVG text, their PNG
//! (rendered from the SVG by resvg, then encoded), view.json, writing the PNGs, and all of it
//! (`render_all`); then the whole figures job as `grasplan plan examples/bulb.toml --figures`
//! runs it, on every thread of the machine: the plan and all its files.

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::plan::report::Report;
use grasplan_figures::model::{scene_meshes, view_data, PlanData};
use grasplan_figures::{drawings, render_all, render_all_with, PngCompression, RenderOptions};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let scene = load_scene(&examples.join("bulb.toml"), &SceneOverrides::default()).unwrap();
    let result = grasplan::plan::Planner::default()
        .plan(&scene.problem)
        .map(|p| p.result)
        .unwrap();
    let report = Report::new(&scene.problem, Some(&scene.path), &result);
    let data = PlanData::new(&scene.problem, &report).unwrap();
    let view = view_data(&data, 3).unwrap();
    let canvases = pool.install(|| drawings(&data, &view)).unwrap();
    let dir = tempfile::tempdir().unwrap();

    let mut g = c.benchmark_group("figures_bulb_one_thread");
    g.bench_function("plan_data_q_of_216_grasps", |b| {
        b.iter(|| pool.install(|| PlanData::new(&scene.problem, &report).unwrap()))
    });
    g.bench_function("view_data", |b| b.iter(|| view_data(&data, 3).unwrap()));
    g.bench_function("drawings", |b| {
        b.iter(|| pool.install(|| drawings(&data, &view).unwrap()))
    });
    g.bench_function("svg_all", |b| {
        b.iter(|| {
            canvases
                .iter()
                .map(|(_, c)| c.to_svg().len())
                .sum::<usize>()
        })
    });
    g.bench_function("render_svg_to_pixels_all", |b| {
        b.iter(|| {
            canvases
                .iter()
                .map(|(_, c)| c.to_rgb().unwrap().len())
                .sum::<usize>()
        })
    });
    g.bench_function("png_all", |b| {
        b.iter(|| {
            canvases
                .iter()
                .map(|(_, c)| c.to_png(PngCompression::Fast).unwrap().len())
                .sum::<usize>()
        })
    });
    g.bench_function("view_json", |b| {
        b.iter(|| serde_json::to_string(&view).unwrap().len())
    });
    let pngs: Vec<Vec<u8>> = canvases
        .iter()
        .map(|(_, c)| c.to_png(PngCompression::Fast).unwrap())
        .collect();
    g.bench_function("write_png_files", |b| {
        b.iter(|| {
            for (i, p) in pngs.iter().enumerate() {
                grasplan_figures::write_atomically(&dir.path().join(format!("{i}.png")), p)
                    .unwrap();
            }
        })
    });
    g.bench_function("render_all", |b| {
        b.iter(|| {
            pool.install(|| {
                render_all(
                    &scene.problem,
                    &report,
                    dir.path(),
                    &RenderOptions::default(),
                )
                .unwrap()
            })
        })
    });
    g.finish();

    // The whole job of `grasplan plan examples/bulb.toml --figures DIR` as the CLI runs it
    // (default settings, the global pool: every thread): the scene loaded, the plan with Q of
    // every grasp while the meshes are tessellated, then every file written. The figure the
    // 0.25 s budget is about (the process's start and the summary aside).
    let mut g = c.benchmark_group("figures_bulb_all_threads");
    g.bench_function("plan_figures_job", |b| {
        b.iter(|| {
            let scene =
                load_scene(&examples.join("bulb.toml"), &SceneOverrides::default()).unwrap();
            let (result, meshes) = rayon::join(
                || {
                    grasplan::plan::Planner::new(grasplan::plan::PlannerSettings {
                        all_q: true,
                        ..Default::default()
                    })
                    .plan(&scene.problem)
                    .map(|p| p.result)
                    .unwrap()
                },
                || scene_meshes(&scene.problem).unwrap(),
            );
            let report = Report::new(&scene.problem, Some(&scene.path), &result);
            render_all_with(
                &scene.problem,
                &report,
                Some(meshes),
                dir.path(),
                &RenderOptions::default(),
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

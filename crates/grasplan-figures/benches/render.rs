//! The figures of the bulb, one thread, by stage: checking the report and Q of every grasp
//! (`PlanData::new`), the meshes (`view_data`), the drawings, their SVG text, their PNG
//! (rasterised, then encoded), view.json, writing the PNGs, and all of it (`render_all`).
//! Wall time: the stages run on a one-thread pool.

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::plan::report::Report;
use grasplan::plan::{plan, PlanOptions};
use grasplan_figures::model::{view_data, PlanData};
use grasplan_figures::{drawings, render_all, PngCompression, RenderOptions};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let scene = load_scene(&examples.join("bulb.toml"), &SceneOverrides::default()).unwrap();
    let result = plan(&scene, PlanOptions::default(), &|_, _, _| {}).unwrap();
    let report = Report::new(&scene, &result);
    let data = PlanData::new(&scene, &report).unwrap();
    let view = view_data(&data, 3).unwrap();
    let canvases = pool.install(|| drawings(&data, &view)).unwrap();
    let dir = tempfile::tempdir().unwrap();

    let mut g = c.benchmark_group("figures_bulb_one_thread");
    g.bench_function("plan_data_q_of_216_grasps", |b| {
        b.iter(|| pool.install(|| PlanData::new(&scene, &report).unwrap()))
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
    g.bench_function("rasterise_all", |b| {
        b.iter(|| {
            canvases
                .iter()
                .map(|(_, c)| c.to_rgb().len())
                .sum::<usize>()
        })
    });
    g.bench_function("png_all", |b| {
        b.iter(|| {
            canvases
                .iter()
                .map(|(_, c)| c.to_png(PngCompression::Fast).len())
                .sum::<usize>()
        })
    });
    g.bench_function("view_json", |b| {
        b.iter(|| serde_json::to_string(&view).unwrap().len())
    });
    let pngs: Vec<Vec<u8>> = canvases
        .iter()
        .map(|(_, c)| c.to_png(PngCompression::Fast))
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
                render_all(&scene, &report, dir.path(), &RenderOptions::default()).unwrap()
            })
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! The bundled examples end to end, one thread: Algorithm 3 on the bulb's real feasible
//! grasps for each task, and the whole plan (Algorithm 1, Algorithm 3 for both tasks, the
//! cross table) for the bulb and the bottle.

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::plan::{grasp_contacts, plan, quality_settings, search_scene, PlanOptions};
use grasplan::quality::{optimal_grasp, QualitySettings};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let bulb = load_scene(&examples.join("bulb.toml"), &SceneOverrides::default()).unwrap();
    let bottle = load_scene(&examples.join("bottle.toml"), &SceneOverrides::default()).unwrap();
    let none = |_: grasplan::plan::Phase, _: usize, _: usize| {};

    let search = pool.install(|| search_scene(&bulb, &none)).unwrap();
    let candidates: Vec<_> = search
        .grasps
        .iter()
        .map(|g| grasp_contacts(g, &bulb.contact).unwrap())
        .collect();
    let settings = QualitySettings {
        parallel: false,
        ..quality_settings(&bulb.contact)
    };
    let mut group = c.benchmark_group("algorithm_3_bulb_one_thread");
    for task in &bulb.tasks {
        group.bench_function(
            format!("task_{}_{}_grasps", task.name(), candidates.len()),
            |b| b.iter(|| pool.install(|| optimal_grasp(&candidates, &settings, task).unwrap())),
        );
    }
    group.finish();

    let mut group = c.benchmark_group("plan_one_thread");
    for (name, scene) in [("bulb", &bulb), ("bottle", &bottle)] {
        group.bench_function(name, |b| {
            b.iter(|| pool.install(|| plan(scene, PlanOptions::default(), &none).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

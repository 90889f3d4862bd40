//! The bundled examples end to end, one thread: Algorithm 3 on the bulb's real feasible
//! grasps for each task (as such, and replayed on scans of every grasp, the scans made
//! beforehand), the scans themselves (`all_scans`, Q of every grasp), and the whole plan
//! (Algorithm 1, Algorithm 3 for both tasks, the cross table) for the bulb and the bottle,
//! without and with `all_q`, and the refinement of both tasks' optima off the grid.

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::plan::refine::{refine, RefineSettings};
use grasplan::plan::{
    all_scans, grasp_contacts, quality_settings, search_scene, Planner, PlannerSettings, Silent,
};
use grasplan::quality::{optimal_grasp, optimal_grasp_from_scans, QualitySettings};
use grasplan::task::Task;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let bulb = load_scene(&examples.join("bulb.toml"), &SceneOverrides::default()).unwrap();
    let bottle = load_scene(&examples.join("bottle.toml"), &SceneOverrides::default()).unwrap();

    let search = pool
        .install(|| search_scene(&bulb.problem, &Silent))
        .unwrap();
    let candidates: Vec<_> = search
        .grasps
        .iter()
        .map(|g| grasp_contacts(g, &bulb.problem.contact).unwrap())
        .collect();
    let settings = QualitySettings {
        parallel: false,
        ..quality_settings(&bulb.problem.contact)
    };
    let tasks: Vec<&Task> = bulb.problem.tasks.iter().collect();
    let scans = pool
        .install(|| all_scans(&candidates, &settings, &tasks))
        .unwrap();
    let mut group = c.benchmark_group("algorithm_3_bulb_one_thread");
    for (ti, task) in bulb.problem.tasks.iter().enumerate() {
        group.bench_function(
            format!("task_{}_{}_grasps", task.name(), candidates.len()),
            |b| b.iter(|| pool.install(|| optimal_grasp(&candidates, &settings, task).unwrap())),
        );
        group.bench_function(format!("task_{}_replayed_on_scans", task.name()), |b| {
            b.iter(|| optimal_grasp_from_scans(&candidates, &settings, task, &scans[ti]).unwrap())
        });
    }
    group.bench_function(
        format!("all_scans_{}_grasps_2_tasks", candidates.len()),
        |b| b.iter(|| pool.install(|| all_scans(&candidates, &settings, &tasks).unwrap())),
    );
    group.finish();

    let mut group = c.benchmark_group("plan_one_thread");
    for (name, scene) in [("bulb", &bulb), ("bottle", &bottle)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                pool.install(|| {
                    Planner::default()
                        .plan(&scene.problem)
                        .map(|p| p.result)
                        .unwrap()
                })
            })
        });
        group.bench_function(format!("{name}_all_q"), |b| {
            b.iter(|| {
                pool.install(|| {
                    Planner::new(PlannerSettings {
                        all_q: true,
                        ..PlannerSettings::default()
                    })
                    .plan(&scene.problem)
                    .map(|p| p.result)
                    .unwrap()
                })
            })
        });
        // The refinement of both tasks' optima off the grid, after the plan (default
        // settings: three starts a task).
        let result = pool
            .install(|| Planner::default().plan(&scene.problem).map(|p| p.result))
            .unwrap();
        group.bench_function(format!("{name}_refine_both_tasks"), |b| {
            b.iter(|| {
                pool.install(|| {
                    refine(&scene.problem, &result, &RefineSettings::default()).unwrap()
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Algorithm 3 at scale: the bulb with its placement grid refined (the steps of φ, ψ and θ
//! divided by 1, 2 and 4: 320, 2,304 and 17,408 placements), both tasks, one thread, in
//! the thread's CPU time (robust to a loaded machine): Algorithm 1 once per grid, then the
//! optimum phase (Algorithm 3 for tasks a and b) in the paper's order and best-first; then
//! the largest grid best-first on one and two threads, the tasks in sequence and side by
//! side (wall time, results compared).
//! `OPTIMUM_GRIDS_COUNTS=1` prints each run's counts and the process's CPU time.

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::contact::GraspContact;
use grasplan::files::scene::{load_scene, Scene, SceneOverrides};
use grasplan::hand::placement::{Grid, Patch};
use grasplan::plan::{every_grasp_contacts, quality_settings, search_scene};
use grasplan::quality::{optimal_grasp_with, optimal_grasps_with, QualitySettings, SearchOrder};
use grasplan::task::Task;
use std::path::Path;
use std::time::Instant;

#[path = "support/thread_cpu.rs"]
mod thread_cpu;
use thread_cpu::ThreadCpuTime;

/// The bulb of `examples/bulb.toml` with the steps of its φ, ψ and θ grids divided by
/// `divisor`.
pub fn refined_bulb(divisor: f64) -> Scene {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut scene = load_scene(&examples.join("bulb.toml"), &SceneOverrides::default()).unwrap();
    let refine = |g: &mut Grid| {
        if let Grid::Range { step, .. } = g {
            *step /= divisor;
        }
    };
    for set in &mut scene.problem.placement_sets {
        refine(&mut set.theta);
        if let Patch::Sphere { phi, psi, .. } = &mut set.patch {
            refine(phi);
            refine(psi);
        }
    }
    scene
}

fn bench(c: &mut Criterion<ThreadCpuTime>) {
    let mut group = c.benchmark_group("optimum_bulb_grids_one_thread");
    group.sample_size(10);
    for divisor in [1.0, 2.0, 4.0] {
        let scene = refined_bulb(divisor);
        let t = Instant::now();
        let search = search_scene(&scene.problem, &grasplan::plan::Silent).unwrap();
        let feasible_s = t.elapsed().as_secs_f64();
        let candidates = every_grasp_contacts(&search.grasps, &scene.problem.contact).unwrap();
        let settings = QualitySettings {
            parallel: false,
            ..quality_settings(&scene.problem.contact)
        };
        let name = format!(
            "{}_placements_{}_grasps",
            search.stats.placements,
            candidates.len()
        );
        for order in [SearchOrder::Paper, SearchOrder::BestFirst] {
            if std::env::var_os("OPTIMUM_GRIDS_COUNTS").is_none() {
                bench_order(&mut group, &name, &scene, &candidates, &settings, order);
                continue;
            }
            let reports: Vec<_> = scene
                .problem
                .tasks
                .iter()
                .map(|task| optimal_grasp_with(&candidates, &settings, task, order).unwrap())
                .collect();
            eprintln!(
                "{name} {order:?}: feasible {feasible_s:.3} s (wall), full evaluations {:?}, pruned {:?}, solves {:?}, optima {:?}",
                reports.iter().map(|r| r.full_evaluations).collect::<Vec<_>>(),
                reports.iter().map(|r| r.pruned).collect::<Vec<_>>(),
                reports.iter().map(|r| r.solves).collect::<Vec<_>>(),
                reports.iter().map(|r| r.optimum.clone()).collect::<Vec<_>>(),
            );
            bench_order(&mut group, &name, &scene, &candidates, &settings, order);
        }
    }
    group.finish();
}

fn bench_order(
    group: &mut criterion::BenchmarkGroup<'_, ThreadCpuTime>,
    name: &str,
    scene: &Scene,
    candidates: &[Vec<GraspContact>],
    settings: &QualitySettings,
    order: SearchOrder,
) {
    group.bench_function(format!("{name}/{order:?}"), |b| {
        b.iter(|| {
            for task in &scene.problem.tasks {
                optimal_grasp_with(candidates, settings, task, order).unwrap();
            }
        })
    });
}

/// The largest grid best-first on rayon pools of one and two threads (wall time; the
/// machine's load shows here, not in the thread CPU time above): the tasks one after the
/// other (each spreading its blocks of bound checks) and side by side
/// (`optimal_grasps_with`, as `plan` runs them). With `OPTIMUM_GRIDS_COUNTS` set, also the
/// process's CPU time per run.
fn bench_threads(c: &mut Criterion) {
    let scene = refined_bulb(4.0);
    let search = search_scene(&scene.problem, &grasplan::plan::Silent).unwrap();
    let candidates = every_grasp_contacts(&search.grasps, &scene.problem.contact).unwrap();
    let settings = quality_settings(&scene.problem.contact);
    let tasks: Vec<&Task> = scene.problem.tasks.iter().collect();
    let mut group = c.benchmark_group("optimum_bulb_17408_placements_best_first_wall");
    group.sample_size(10);
    let mut reports = Vec::new();
    for side_by_side in [false, true] {
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let run = || {
                pool.install(|| {
                    if side_by_side {
                        optimal_grasps_with(&candidates, &settings, &tasks, SearchOrder::BestFirst)
                            .unwrap()
                    } else {
                        tasks
                            .iter()
                            .map(|task| {
                                optimal_grasp_with(
                                    &candidates,
                                    &settings,
                                    task,
                                    SearchOrder::BestFirst,
                                )
                                .unwrap()
                            })
                            .collect::<Vec<_>>()
                    }
                })
            };
            reports.push(run());
            let name = format!(
                "{}/{threads}_threads",
                if side_by_side {
                    "tasks_side_by_side"
                } else {
                    "tasks_in_sequence"
                }
            );
            if std::env::var_os("OPTIMUM_GRIDS_COUNTS").is_some() {
                // The fastest run as well as the mean: on a shared machine the other core's
                // load only ever slows a run down.
                let runs = 20;
                let (cpu0, t0) = (process_cpu_s(), Instant::now());
                let mut fastest = f64::INFINITY;
                for _ in 0..runs {
                    let t = Instant::now();
                    run();
                    fastest = fastest.min(t.elapsed().as_secs_f64());
                }
                eprintln!(
                    "{name}: {:.1} ms wall (fastest {:.1} ms), {:.1} ms process CPU per run (mean of {runs})",
                    t0.elapsed().as_secs_f64() * 1e3 / runs as f64,
                    fastest * 1e3,
                    (process_cpu_s() - cpu0) * 1e3 / runs as f64
                );
            }
            group.bench_function(name, |b| b.iter(run));
        }
    }
    for r in &reports[1..] {
        assert_eq!(&reports[0], r, "the runs differ");
    }
    group.finish();
}

/// CPU time of the whole process (every thread) \[s\].
fn process_cpu_s() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec and the clock id a constant Linux supports.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_PROCESS_CPUTIME_ID) failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

fn thread_cpu() -> Criterion<ThreadCpuTime> {
    Criterion::default().with_measurement(ThreadCpuTime)
}

criterion_group! {
    name = benches;
    config = thread_cpu();
    targets = bench
}
criterion_group!(threads, bench_threads);
criterion_main!(benches, threads);

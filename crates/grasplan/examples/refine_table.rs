//! How much the paper's grids left on the table: for the bulb and the bottle, each task's
//! grid optimum, the refinement's (`plan::refine::refine`, default settings), and the
//! optimum of a finer grid with the same budget of placement evaluations (the grid's
//! placements plus every placement the refinement evaluated, over both tasks), with the
//! wall times.
//!
//! `cargo run --release -p grasplan --example refine_table [-- --threads N]`

use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::plan::refine::{finer_grid, refine, RefineSettings};
use std::path::Path;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let args: Vec<String> = std::env::args().collect();
    let threads = match args.iter().position(|a| a == "--threads") {
        Some(i) => args.get(i + 1).ok_or("--threads needs a number")?.parse()?,
        None => 0,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    pool.install(run)
}

fn run() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    println!(
        "| scene | task | grid Q | refined Q | improvement | finer grid Q | placements: grid + refinement (this task's) | finer grid | refinement (this task) | finer-grid plan |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for name in ["bulb", "bottle"] {
        let scene = load_scene(
            &examples.join(format!("{name}.toml")),
            &SceneOverrides::default(),
        )?;
        let t = Instant::now();
        let result = grasplan::plan::Planner::default()
            .plan(&scene.problem)
            .map(|p| p.result)?;
        let plan_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let refined = refine(&scene.problem, &result, &RefineSettings::default())?;
        let refine_s = t.elapsed().as_secs_f64();
        let evaluations: usize = refined.iter().flatten().map(|r| r.evaluations).sum();
        let grid = result.search.stats.placements;
        let mut finer = scene.clone();
        let mut finer_count = 0;
        for set in &mut finer.problem.placement_sets {
            let share = grid + evaluations;
            let (f, n) = finer_grid(set, share * placements_of(&scene.problem, set)? / grid)?;
            *set = f;
            finer_count += n;
        }
        let t = Instant::now();
        let finer_result = grasplan::plan::Planner::default()
            .plan(&finer.problem)
            .map(|p| p.result)?;
        let finer_s = t.elapsed().as_secs_f64();
        for ((task, r), f) in result.tasks.iter().zip(&refined).zip(&finer_result.tasks) {
            let (Some(o), Some(r)) = (&task.optimum, r) else {
                println!("| {name} | {} | no optimum | | | | | | | |", task.name);
                continue;
            };
            let finer_q = f
                .optimum
                .as_ref()
                .map_or("none".to_string(), |o| format!("{:.6}", o.q));
            println!(
                "| {name} | {} | {:.6} | {:.6} | {:.2} % | {finer_q} | {grid} + {evaluations} ({}) | {finer_count} | {:.1} ms | {:.1} ms |",
                task.name,
                o.q,
                r.q,
                100.0 * r.improvement(),
                r.evaluations,
                1e3 * r.seconds,
                1e3 * finer_s,
            );
        }
        println!(
            "<!-- {name}: grid plan {:.1} ms, refinement of every task {:.1} ms -->",
            1e3 * plan_s,
            1e3 * refine_s
        );
    }
    Ok(())
}

/// A set's number of placements in the scene's plan.
fn placements_of(
    problem: &grasplan::problem::Problem,
    set: &grasplan::hand::placement::PlacementSet,
) -> Result<usize, Box<dyn std::error::Error + Send + Sync>> {
    Ok(set
        .placements(0, &problem.hand.palm().point, &problem.object)?
        .len())
}

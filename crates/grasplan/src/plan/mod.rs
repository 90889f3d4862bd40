//! The planner: Algorithm 1 over a scene's placements, then Algorithm 3 for every task (in
//! the scene's [`crate::quality::SearchOrder`]), and
//! the cross table (each task's optimum evaluated under every task, as at the end of
//! Section 5); and, when asked, each task's optimum refined off the placement grid
//! ([`refine`]).

pub mod refine;
pub mod report;

use crate::contact::{ContactError, GraspContact};
use crate::feasible::{search, FeasibleError, FeasibleGrasp, SearchResult};
use crate::files::scene::{ContactSettings, Scene};
use crate::hand::placement::PlacementError;
use crate::quality::{
    optimal_grasp_from_scans_with, optimal_grasps_with, q, GraspEvaluator, OptimumReport, Quality,
    QualityError, QualitySettings, TaskScan,
};
use crate::task::Task;
use rayon::prelude::*;
use std::time::Instant;
use thiserror::Error;

/// Why a plan could not be made (bad input or a solver failure). "No feasible grasp" and "no
/// grasp holds the task" are outcomes, in [`PlanResult`].
#[derive(Debug, Error)]
pub enum PlanError {
    /// A placement set could not be enumerated.
    #[error(transparent)]
    Placement(#[from] PlacementError),
    /// Algorithm 1 could not run.
    #[error(transparent)]
    Feasible(#[from] FeasibleError),
    /// A grasp's contacts are invalid.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// Q could not be computed.
    #[error(transparent)]
    Quality(#[from] QualityError),
    /// A setting of the planner out of range (e.g. of [`refine::RefineSettings`]).
    #[error("setting `{name}` {reason}")]
    BadSetting {
        /// The setting.
        name: &'static str,
        /// Why.
        reason: String,
    },
}

/// Options of a plan run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PlanOptions {
    /// Also evaluate Q of every feasible grasp under every task (`--all-q`).
    pub all_q: bool,
}

/// The phases of a run, for progress reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Algorithm 1: `done` of `total` placements.
    Feasible,
    /// Algorithm 3 for task `done` of `total`.
    Optimum,
}

/// The optimum of one task.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskOptimum {
    /// Index of the optimal grasp in [`SearchResult::grasps`].
    pub grasp: usize,
    /// Its Q.
    pub q: f64,
    /// Index of the critical sample (time sample or polytope vertex) k̂.
    pub critical_index: usize,
}

/// What Algorithm 3 found for one task.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskResult {
    /// The task's name.
    pub name: String,
    /// The optimum, or `None` when no feasible grasp can hold the task.
    pub optimum: Option<TaskOptimum>,
    /// Algorithm 3's counts.
    pub report: OptimumReport,
    /// Q of every feasible grasp, with `PlanOptions::all_q`.
    pub q_by_grasp: Option<Vec<Quality>>,
}

/// Wall times of the phases \[s\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Timing {
    /// Algorithm 1.
    pub feasible: f64,
    /// Algorithm 3, every task (with `all_q`: the scans of every grasp and Algorithm 3
    /// replayed on them).
    pub optimum: f64,
    /// The cross table.
    pub cross: f64,
    /// The whole plan.
    pub total: f64,
}

/// The result of a plan.
#[derive(Debug, Clone)]
pub struct PlanResult {
    /// Algorithm 1's result.
    pub search: SearchResult,
    /// One result per task, in scene order.
    pub tasks: Vec<TaskResult>,
    /// `cross[i][j]`: Q of task i's optimum under task j (`None` where task i has no optimum).
    pub cross: Vec<Vec<Option<Quality>>>,
    /// Phase times.
    pub timing: Timing,
}

/// [`grasp_contacts`] of every grasp, in order: the candidates of Algorithm 3.
pub fn every_grasp_contacts(
    grasps: &[FeasibleGrasp],
    contact: &ContactSettings,
) -> Result<Vec<Vec<GraspContact>>, ContactError> {
    grasps.iter().map(|g| grasp_contacts(g, contact)).collect()
}

/// The contacts of a feasible grasp for the quality criterion: the fingertips (with the
/// scene's μ and f^U) and, if the palm is a contact, the palm with its printed tangents.
pub fn grasp_contacts(
    grasp: &FeasibleGrasp,
    contact: &ContactSettings,
) -> Result<Vec<GraspContact>, ContactError> {
    let mut out = Vec::with_capacity(grasp.fingers.len() + 1);
    for f in &grasp.fingers {
        out.push(GraspContact::new(
            f.position,
            f.inward_normal.into_inner(),
            contact.mu,
            contact.f_max,
        )?);
    }
    if contact.palm {
        let (o, t) = grasp.palm.tangents;
        out.push(
            GraspContact::new(
                grasp.palm.position,
                grasp.palm.inward_normal.into_inner(),
                contact.mu,
                contact.f_max,
            )?
            .with_tangents(o, t)?,
        );
    }
    Ok(out)
}

/// The quality settings of a scene.
pub fn quality_settings(contact: &ContactSettings) -> QualitySettings {
    QualitySettings {
        model: contact.model,
        tangent_basis: contact.tangent_basis,
        record_sigmas: false,
        parallel: true,
    }
}

/// Runs the whole plan on the current rayon pool. The result (but for `timing`) is identical
/// for any number of threads.
pub fn plan(
    scene: &Scene,
    options: PlanOptions,
    progress: &(dyn Fn(Phase, usize, usize) + Sync),
) -> Result<PlanResult, PlanError> {
    let start = Instant::now();
    let result = search_scene(scene, progress)?;
    let t_feasible = start.elapsed().as_secs_f64();

    let settings = quality_settings(&scene.contact);
    let candidates = every_grasp_contacts(&result.grasps, &scene.contact)?;

    let serial = QualitySettings {
        parallel: false,
        ..settings
    };
    let t1 = Instant::now();
    // With Q of every grasp wanted (`all_q`), every grasp is scanned along every task (in
    // parallel) and Algorithm 3 is replayed on the scans: the same optima and counts
    // without its solves. Otherwise Algorithm 3 runs as such.
    let scans = if options.all_q {
        let tasks: Vec<&Task> = scene.tasks.iter().collect();
        Some(all_scans(&candidates, &serial, &tasks)?)
    } else {
        None
    };
    progress(Phase::Optimum, 0, scene.tasks.len());
    // Without scans, the tasks' searches run side by side (each as it would alone).
    let task_refs: Vec<&Task> = scene.tasks.iter().collect();
    let reports = match &scans {
        Some(by_task) => scene
            .tasks
            .iter()
            .zip(by_task)
            .map(|(task, scans)| {
                optimal_grasp_from_scans_with(&candidates, &settings, task, scans, scene.order)
            })
            .collect::<Result<Vec<_>, _>>()?,
        None => optimal_grasps_with(&candidates, &settings, &task_refs, scene.order)?,
    };
    let mut tasks = Vec::with_capacity(scene.tasks.len());
    for ((i, task), report) in scene.tasks.iter().enumerate().zip(reports) {
        let optimum = report.optimum.as_ref().map(|o| TaskOptimum {
            grasp: o.index,
            q: o.q,
            critical_index: o.critical_index,
        });
        tasks.push(TaskResult {
            name: task.name().to_string(),
            optimum,
            report,
            q_by_grasp: scans
                .as_ref()
                .map(|by_task| by_task[i].iter().map(|s| s.quality.clone()).collect()),
        });
    }
    progress(Phase::Optimum, scene.tasks.len(), scene.tasks.len());
    let t_optimum = t1.elapsed().as_secs_f64();

    let t2 = Instant::now();
    let cross = tasks
        .iter()
        .map(|tr| {
            scene
                .tasks
                .iter()
                .map(|task| {
                    tr.optimum
                        .as_ref()
                        .map(|o| q(&candidates[o.grasp], &serial, task))
                        .transpose()
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, QualityError>>()?;
    let t_cross = t2.elapsed().as_secs_f64();
    Ok(PlanResult {
        search: result,
        tasks,
        cross,
        timing: Timing {
            feasible: t_feasible,
            optimum: t_optimum,
            cross: t_cross,
            total: start.elapsed().as_secs_f64(),
        },
    })
}

/// Fills in Q of every feasible grasp under every task (`q_by_grasp`) of a plan made
/// without [`PlanOptions::all_q`], leaving its optima, counts and times as they are: the
/// figures' Q maps need every Q, the report keeps Algorithm 3's own cost.
pub fn fill_q_by_grasp(scene: &Scene, result: &mut PlanResult) -> Result<(), PlanError> {
    if result.tasks.iter().all(|t| t.q_by_grasp.is_some()) {
        return Ok(());
    }
    let settings = QualitySettings {
        parallel: false,
        ..quality_settings(&scene.contact)
    };
    let candidates = every_grasp_contacts(&result.search.grasps, &scene.contact)?;
    let tasks: Vec<&Task> = scene.tasks.iter().collect();
    let by_task = all_scans(&candidates, &settings, &tasks)?;
    for (tr, scans) in result.tasks.iter_mut().zip(by_task) {
        tr.q_by_grasp = Some(scans.into_iter().map(|s| s.quality).collect());
    }
    Ok(())
}

/// Every candidate scanned along every task ([`GraspEvaluator::scan`]:
/// `by_task[task][candidate]`), the candidates in parallel, one evaluator per candidate for
/// all tasks (each scan starts cold at k = 0, so its Q is that of [`q`]).
pub fn all_scans(
    candidates: &[Vec<GraspContact>],
    settings: &QualitySettings,
    tasks: &[&Task],
) -> Result<Vec<Vec<TaskScan>>, QualityError> {
    let by_candidate = candidates
        .par_iter()
        .map(|c| {
            let mut ev = GraspEvaluator::new(c, settings)?;
            tasks
                .iter()
                .map(|t| ev.scan(t))
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut by_task: Vec<Vec<TaskScan>> = (0..tasks.len())
        .map(|_| Vec::with_capacity(candidates.len()))
        .collect();
    for scans in by_candidate {
        for (ti, s) in scans.into_iter().enumerate() {
            by_task[ti].push(s);
        }
    }
    Ok(by_task)
}

/// Runs Algorithm 1 alone (`grasplan feasible`): a [`PlanResult`] without tasks.
pub fn feasible_only(
    scene: &Scene,
    progress: &(dyn Fn(Phase, usize, usize) + Sync),
) -> Result<PlanResult, PlanError> {
    let start = Instant::now();
    let search = search_scene(scene, progress)?;
    let t = start.elapsed().as_secs_f64();
    Ok(PlanResult {
        search,
        tasks: Vec::new(),
        cross: Vec::new(),
        timing: Timing {
            feasible: t,
            total: t,
            ..Timing::default()
        },
    })
}

/// Algorithm 1 over every placement set of a scene.
pub fn search_scene(
    scene: &Scene,
    progress: &(dyn Fn(Phase, usize, usize) + Sync),
) -> Result<SearchResult, PlanError> {
    search_sets(scene, &scene.placement_sets, progress)
}

/// Algorithm 1 over the given placement sets, with the scene's object, hand and settings.
pub fn search_sets(
    scene: &Scene,
    sets: &[crate::hand::placement::PlacementSet],
    progress: &(dyn Fn(Phase, usize, usize) + Sync),
) -> Result<SearchResult, PlanError> {
    let mut placements = Vec::new();
    let mut dropped = 0;
    for (i, set) in sets.iter().enumerate() {
        let e = set.enumerate(i, &scene.hand.palm().point, &scene.object)?;
        placements.extend(e.placements);
        dropped += e.dropped_placements;
    }
    let total = placements.len();
    let names: Vec<String> = sets.iter().map(|s| s.name.clone()).collect();
    let mut result = search(
        &scene.object,
        &scene.hand,
        placements,
        &names,
        &scene.feasible,
        &|done| progress(Phase::Feasible, done, total),
    )?;
    result.stats.dropped_placements = dropped;
    Ok(result)
}

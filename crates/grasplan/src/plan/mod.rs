//! The planner: Algorithm 1 over a problem's placements, then Algorithm 3 for every task (in
//! the problem's [`crate::quality::SearchOrder`]), and
//! the cross table (each task's optimum evaluated under every task, as at the end of
//! Section 5); and, when asked, each task's optimum refined off the placement grid
//! ([`refine`]) and the classical metrics ([`report::classical_report`]).
//!
//! [`Planner`] is the way in: typed [`PlannerSettings`] (defaults in
//! [`PlannerSettings::default`]), an optional [`Observer`] for progress and cancellation,
//! and a [`Plan`] out, whose [`Plan::report`] is the JSON report of `grasplan plan`.
//!
//! ```
//! use grasplan::geometry::paper_objects;
//! use grasplan::hand::{placement::paper_bulb_placements, HandModel};
//! use grasplan::plan::{Observer, Phase, Planner, PlannerSettings, PlanError};
//! use grasplan::problem::Problem;
//! use grasplan::task::Task;
//! use grasplan::units::LengthUnit;
//! use std::sync::atomic::{AtomicBool, Ordering};
//!
//! let problem = Problem::new("bulb", LengthUnit::Millimetre, paper_objects::bulb(), HandModel::paper_hand())
//!     .with_placements(paper_bulb_placements())
//!     .with_task(Task::from_box("shake", [-0.5; 6], [0.5; 6])?);
//!
//! /// Stops the plan once Algorithm 1 has reported any progress.
//! struct StopEarly(AtomicBool);
//! impl Observer for StopEarly {
//!     fn progress(&self, phase: Phase, done: usize, _total: usize) {
//!         if phase == Phase::Feasible && done > 0 {
//!             self.0.store(true, Ordering::Relaxed);
//!         }
//!     }
//!     fn cancelled(&self) -> bool {
//!         self.0.load(Ordering::Relaxed)
//!     }
//! }
//! let planner = Planner::new(PlannerSettings { threads: std::num::NonZeroUsize::new(1), ..PlannerSettings::default() });
//! let stopped = planner.plan_observed(&problem, &StopEarly(AtomicBool::new(false)));
//! assert!(matches!(stopped, Err(PlanError::Cancelled)));
//!
//! // Uninterrupted, with the task's report as `grasplan plan --json` writes it.
//! let plan = planner.plan(&problem)?;
//! let report = plan.report(&problem, None);
//! assert_eq!(report.feasible_count, plan.result.search.grasps.len());
//! assert_eq!(report.tasks[0].optimum.as_ref().map(|o| o.q), plan.result.tasks[0].optimum.as_ref().map(|o| o.q));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod evaluate;
pub mod refine;
pub mod report;

use crate::contact::{ContactError, GraspContact};
use crate::feasible::{search_observed, FeasibleError, FeasibleGrasp, SearchResult};
use crate::hand::placement::PlacementError;
use crate::problem::{ContactSettings, Problem};
use crate::quality::{
    optimal_grasp_from_scans_with, optimal_grasps_observed, q, GraspEvaluator, OptimumReport,
    Quality, QualityError, QualitySettings, TaskScan,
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
    /// A problem out of range.
    #[error(transparent)]
    Problem(#[from] crate::problem::ProblemError),
    /// The observer cancelled the plan.
    #[error("cancelled")]
    Cancelled,
    /// A setting of the planner out of range (e.g. of [`refine::RefineSettings`]).
    #[error("setting `{name}` {reason}")]
    BadSetting {
        /// The setting.
        name: &'static str,
        /// Why.
        reason: String,
    },
}

/// The phases of a run, for progress reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Algorithm 1: `done` of `total` placements.
    Feasible,
    /// Algorithm 3: `done` of `total` tasks.
    Optimum,
    /// The refinement off the grid: `done` of `total` tasks.
    Refine,
    /// The classical metrics: 0 of 1, then 1 of 1.
    Classical,
}

/// What a caller of the planner sees while it runs: progress, and a way to stop it. Both
/// methods are called from the planner's threads, so they must be cheap.
///
/// A closure `Fn(Phase, usize, usize) + Sync` is an observer of progress that never
/// cancels; [`Silent`] observes nothing.
pub trait Observer: Sync {
    /// `done` of `total` steps of `phase` are done.
    fn progress(&self, phase: Phase, done: usize, total: usize) {
        let _ = (phase, done, total);
    }

    /// Whether the plan should stop. Checked before each placement of Algorithm 1, before
    /// each candidate of Algorithm 3 (and each block of its bounds), and between the
    /// phases; once it returns true, the plan ends with [`PlanError::Cancelled`].
    fn cancelled(&self) -> bool {
        false
    }
}

/// An observer that observes nothing and never cancels.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Observer for Silent {}

impl<F: Fn(Phase, usize, usize) + Sync> Observer for F {
    fn progress(&self, phase: Phase, done: usize, total: usize) {
        self(phase, done, total)
    }
}

/// The planner's settings. [`PlannerSettings::default`] is what `grasplan plan` does
/// without options.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlannerSettings {
    /// Also evaluate Q of every feasible grasp under every task
    /// ([`TaskResult::q_by_grasp`]; `--all-q`).
    pub all_q: bool,
    /// Refine each task's optimum off the placement grid (`--refine`).
    pub refine: Option<refine::RefineSettings>,
    /// The classical metrics (`--classical`, `--rank-by`, `--eps-linf`).
    pub classical: Option<report::ClassicalOptions>,
    /// Threads of a pool of the planner's own; `None`: the current rayon pool (by default
    /// one thread per core). The results do not depend on it.
    pub threads: Option<std::num::NonZeroUsize>,
}

/// Plans problems ([`Planner::plan`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Planner {
    settings: PlannerSettings,
}

/// A plan: what Algorithms 1 and 3 found, and what was asked besides.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The feasible grasps, each task's optimum with its evidence, the cross table, the
    /// statistics and the times.
    pub result: PlanResult,
    /// Each task's optimum refined off the grid (one entry per task, `None` where the task
    /// has no optimum), with [`PlannerSettings::refine`].
    pub refinements: Option<Vec<Option<refine::Refinement>>>,
    /// The classical metrics, with [`PlannerSettings::classical`].
    pub classical: Option<report::ClassicalReport>,
}

impl Plan {
    /// The JSON report of this plan of `problem` (read from `scene_file`, if it was), as
    /// `grasplan plan --json` writes it (with `q_by_grasp` where it was computed).
    pub fn report(
        &self,
        problem: &Problem,
        scene_file: Option<&std::path::Path>,
    ) -> report::Report {
        let mut r = report::Report::new(problem, scene_file, &self.result);
        if let Some(refinements) = &self.refinements {
            report::attach_refinements(&mut r, problem, refinements);
        }
        r.classical = self.classical.clone();
        r
    }

    /// Whether the plan found nothing: no feasible grasp, or a task no grasp can hold.
    pub fn is_empty(&self) -> bool {
        self.result.search.grasps.is_empty()
            || self.result.tasks.iter().any(|t| t.optimum.is_none())
    }
}

impl Planner {
    /// A planner with these settings.
    pub fn new(settings: PlannerSettings) -> Planner {
        Planner { settings }
    }

    /// Its settings.
    pub fn settings(&self) -> &PlannerSettings {
        &self.settings
    }

    /// Plans `problem` (see [`Planner::plan_observed`]).
    ///
    /// # Errors
    /// As [`Planner::plan_observed`] (never [`PlanError::Cancelled`]).
    pub fn plan(&self, problem: &Problem) -> Result<Plan, PlanError> {
        self.plan_observed(problem, &Silent)
    }

    /// Plans `problem`: Algorithm 1, Algorithm 3 for every task, the cross table, then what
    /// the settings ask for (Q of every grasp, the refinement, the classical metrics). The
    /// result (but for its times) is the same for any number of threads.
    ///
    /// # Errors
    /// A problem out of range ([`PlanError::Problem`]), a placement set or a finger that
    /// cannot be enumerated or reach, a solver failure, or [`PlanError::Cancelled`] when
    /// the observer cancels.
    pub fn plan_observed(
        &self,
        problem: &Problem,
        observer: &dyn Observer,
    ) -> Result<Plan, PlanError> {
        problem.validate()?;
        self.on_pool(|| {
            let s = &self.settings;
            let result = run(problem, s.all_q, observer)?;
            let refinements = match &s.refine {
                Some(settings) => {
                    stop_if_cancelled(observer)?;
                    observer.progress(Phase::Refine, 0, problem.tasks.len());
                    let r = refine::refine(problem, &result, settings)?;
                    observer.progress(Phase::Refine, problem.tasks.len(), problem.tasks.len());
                    Some(r)
                }
                None => None,
            };
            let classical = match &s.classical {
                Some(options) => {
                    stop_if_cancelled(observer)?;
                    observer.progress(Phase::Classical, 0, 1);
                    let c = report::classical_report(problem, &result, options)?;
                    observer.progress(Phase::Classical, 1, 1);
                    Some(c)
                }
                None => None,
            };
            Ok(Plan {
                result,
                refinements,
                classical,
            })
        })
    }

    /// Algorithm 1 alone (`grasplan feasible`): a [`PlanResult`] without tasks.
    ///
    /// # Errors
    /// As [`Planner::plan_observed`].
    pub fn feasible_observed(
        &self,
        problem: &Problem,
        observer: &dyn Observer,
    ) -> Result<PlanResult, PlanError> {
        self.on_pool(|| {
            let start = Instant::now();
            let search = search_scene(problem, observer)?;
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
        })
    }

    /// Fills in Q of every feasible grasp under every task ([`fill_q_by_grasp`]) on the
    /// planner's pool.
    ///
    /// # Errors
    /// A solver failure.
    pub fn fill_q_by_grasp(&self, problem: &Problem, plan: &mut Plan) -> Result<(), PlanError> {
        self.on_pool(|| fill_q_by_grasp(problem, &mut plan.result))
    }

    /// Runs `f` on the planner's pool (or the current one).
    fn on_pool<T: Send>(
        &self,
        f: impl FnOnce() -> Result<T, PlanError> + Send,
    ) -> Result<T, PlanError> {
        match self.settings.threads {
            None => f(),
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n.get())
                .build()
                .map_err(|e| PlanError::BadSetting {
                    name: "threads",
                    reason: format!("cannot start {n} threads: {e}"),
                })?
                .install(f),
        }
    }
}

fn stop_if_cancelled(observer: &dyn Observer) -> Result<(), PlanError> {
    if observer.cancelled() {
        Err(PlanError::Cancelled)
    } else {
        Ok(())
    }
}

impl PlanError {
    /// Whether the error is bad input (a placement set that cannot be enumerated or a patch
    /// off the object, a finger that never reaches, bad contacts, a problem or a setting
    /// out of range), as opposed to a solver failure or a cancellation: the CLI's exit
    /// code 2, Python's `InputError`, a batch item's input error.
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            PlanError::Feasible(_)
                | PlanError::Placement(_)
                | PlanError::Contact(_)
                | PlanError::Problem(_)
                | PlanError::BadSetting { .. }
        )
    }

    /// A quality error, cancellation as [`PlanError::Cancelled`].
    fn from_quality(e: QualityError) -> PlanError {
        match e {
            QualityError::Cancelled => PlanError::Cancelled,
            e => PlanError::Quality(e),
        }
    }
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
    /// Q of every feasible grasp, with [`PlannerSettings::all_q`].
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
    if let Some(palm) = grasp.palm.as_ref().filter(|_| contact.palm) {
        let (o, t) = palm.tangents;
        out.push(
            GraspContact::new(
                palm.position,
                palm.inward_normal.into_inner(),
                contact.mu,
                contact.f_max,
            )?
            .with_tangents(o, t)?,
        );
    }
    Ok(out)
}

/// The quality settings of a problem.
pub fn quality_settings(contact: &ContactSettings) -> QualitySettings {
    QualitySettings {
        model: contact.model,
        tangent_basis: contact.tangent_basis,
        record_sigmas: false,
        parallel: true,
    }
}

/// Algorithms 1 and 3 and the cross table on the current rayon pool ([`Planner::plan`]).
fn run(problem: &Problem, all_q: bool, observer: &dyn Observer) -> Result<PlanResult, PlanError> {
    let start = Instant::now();
    let result = search_scene(problem, observer)?;
    let t_feasible = start.elapsed().as_secs_f64();

    let settings = quality_settings(&problem.contact);
    let candidates = every_grasp_contacts(&result.grasps, &problem.contact)?;

    let serial = QualitySettings {
        parallel: false,
        ..settings
    };
    let t1 = Instant::now();
    // With Q of every grasp wanted (`all_q`), every grasp is scanned along every task (in
    // parallel) and Algorithm 3 is replayed on the scans: the same optima and counts
    // without its solves. Otherwise Algorithm 3 runs as such.
    let scans = if all_q {
        let tasks: Vec<&Task> = problem.tasks.iter().collect();
        Some(all_scans(&candidates, &serial, &tasks)?)
    } else {
        None
    };
    stop_if_cancelled(observer)?;
    observer.progress(Phase::Optimum, 0, problem.tasks.len());
    let stop = || observer.cancelled();
    // Without scans, the tasks' searches run side by side (each as it would alone).
    let task_refs: Vec<&Task> = problem.tasks.iter().collect();
    let reports = match &scans {
        Some(by_task) => problem
            .tasks
            .iter()
            .zip(by_task)
            .map(|(task, scans)| {
                optimal_grasp_from_scans_with(&candidates, &settings, task, scans, problem.order)
            })
            .collect::<Result<Vec<_>, _>>()?,
        None => optimal_grasps_observed(&candidates, &settings, &task_refs, problem.order, &stop)
            .map_err(PlanError::from_quality)?,
    };
    let mut tasks = Vec::with_capacity(problem.tasks.len());
    for ((i, task), report) in problem.tasks.iter().enumerate().zip(reports) {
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
    observer.progress(Phase::Optimum, problem.tasks.len(), problem.tasks.len());
    let t_optimum = t1.elapsed().as_secs_f64();

    let t2 = Instant::now();
    let cross = tasks
        .iter()
        .map(|tr| {
            problem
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
/// without [`PlannerSettings::all_q`], leaving its optima, counts and times as they are: the
/// figures' Q maps need every Q, the report keeps Algorithm 3's own cost.
pub fn fill_q_by_grasp(problem: &Problem, result: &mut PlanResult) -> Result<(), PlanError> {
    if result.tasks.iter().all(|t| t.q_by_grasp.is_some()) {
        return Ok(());
    }
    let settings = QualitySettings {
        parallel: false,
        ..quality_settings(&problem.contact)
    };
    let candidates = every_grasp_contacts(&result.search.grasps, &problem.contact)?;
    let tasks: Vec<&Task> = problem.tasks.iter().collect();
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

/// Algorithm 1 over every placement set of a problem.
pub fn search_scene(problem: &Problem, observer: &dyn Observer) -> Result<SearchResult, PlanError> {
    search_sets(problem, &problem.placement_sets, observer)
}

/// Algorithm 1 over the given placement sets, with the scene's object, hand and settings.
pub fn search_sets(
    problem: &Problem,
    sets: &[crate::hand::placement::PlacementSet],
    observer: &dyn Observer,
) -> Result<SearchResult, PlanError> {
    let mut placements = Vec::new();
    let mut dropped = 0;
    for (i, set) in sets.iter().enumerate() {
        let e = set.enumerate(i, &problem.hand.palm().point, &problem.object)?;
        placements.extend(e.placements);
        dropped += e.dropped_placements;
    }
    let total = placements.len();
    let names: Vec<String> = sets.iter().map(|s| s.name.clone()).collect();
    let mut result = search_observed(
        &problem.object,
        &problem.hand,
        placements,
        &names,
        &problem.feasible,
        &|done| observer.progress(Phase::Feasible, done, total),
        &|| observer.cancelled(),
    )
    .map_err(|e| match e {
        FeasibleError::Cancelled => PlanError::Cancelled,
        e => PlanError::Feasible(e),
    })?;
    result.stats.dropped_placements = dropped;
    Ok(result)
}

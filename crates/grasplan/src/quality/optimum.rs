//! Algorithm 3: the globally optimal grasp among candidates, with the pruning of Step 4,
//! in the paper's order or best-first ([`SearchOrder`]).

use super::evaluator::{BoundWorkspace, Bounded, SolveCounts, TaskRhs, TaskScan};
use super::{GraspEvaluator, Quality, QualityError, QualitySettings};
use crate::contact::{GraspContact, Wrench};
use crate::task::Task;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The order in which Algorithm 3 takes its candidates. Both find the same optimum (the
/// lowest index among the smallest Q), with the same Q and critical sample, bit for bit;
/// they differ in the work done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchOrder {
    /// The paper's: candidates in index order, and after each improvement of the incumbent
    /// a cold solve at its critical sample k̂ for every remaining candidate (Step 4). Its
    /// cost grows faster than the number of candidates (every improvement re-checks all of
    /// them); kept for the reproduction of the paper's counts.
    Paper,
    /// Best-first (the default): each candidate's Q is bounded from below by LP solves at
    /// the critical samples found so far (and their duals, which bound σ at every sample),
    /// candidates are evaluated in increasing order of that bound, and the search stops
    /// when the smallest bound left proves Q ≥ Q̂. See [`optimal_grasp_with`].
    #[default]
    BestFirst,
}

/// The optimal grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// Index of the optimal candidate.
    pub index: usize,
    /// Its Q.
    pub q: f64,
    /// Its critical sample k̂.
    pub critical_index: usize,
}

/// What Algorithm 3 found and how much work it took.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimumReport {
    /// The optimum, or `None` when no candidate can hold the task.
    pub optimum: Option<Optimum>,
    /// Number of candidates.
    pub candidates: usize,
    /// Candidates whose Q evaluation along the task was started (Steps 2 and 5).
    pub full_evaluations: usize,
    /// Of those, evaluations stopped early because some σ_min,k reached the incumbent's Q̂.
    pub stopped_early: usize,
    /// Candidates discarded without a full evaluation: by Step 4 from the single solve at
    /// the incumbent's k̂ (σ_min,k̂ ≥ Q̂, or w_k̂ cannot be equilibrated), or best-first by
    /// their lower bound. `full_evaluations + pruned = candidates`.
    pub pruned: usize,
    /// The σ_min solves the search made, summed over the candidates (deterministic, for any
    /// number of threads). Replayed on scans: the scans' solves and the replay's own.
    pub solves: SolveCounts,
}

/// Algorithm 3 over `grasps` (each a list of contacts) for `task`, in the paper's order
/// ([`SearchOrder::Paper`]; see [`optimal_grasp_with`]).
///
/// The optimum is the candidate with the smallest Q; among equal Q the **lowest index**
/// wins (candidates are scanned in index order and the incumbent is replaced only by a
/// strictly smaller Q, so pruning on σ_min,k̂ ≥ Q̂ never removes a winner). The result is the
/// one an exhaustive scan gives, and `settings.parallel` only spreads Step 4's independent
/// solves over threads: the result is identical.
pub fn optimal_grasp(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    task: &Task,
) -> Result<OptimumReport, QualityError> {
    optimal_grasp_with(grasps, settings, task, SearchOrder::Paper)
}

/// Algorithm 3 over `grasps` for `task`, taking the candidates in `order`: the optimum of
/// [`optimal_grasp`] (the lowest index among the smallest Q; its Q and critical sample
/// bit for bit, as both evaluate the optimum with the same solves), the counts of the
/// order's work.
///
/// Best-first keeps, for every candidate, a lower bound of its Q: the largest over the
/// *critical set* (the critical samples of every incumbent so far, and the first failing
/// sample of every candidate found unable to hold the task) of one LP solve each,
/// warm-started from the candidate's previous one, and of its dual bound at every sample
/// ([`GraspEvaluator`]'s lower bound: bᵀz ≤ σ_min(b) for a dual feasible z). Candidates are
/// taken from a heap, smallest bound first (ties to the lower index): one whose bound
/// misses samples of the critical set is checked against all of them at once and put back;
/// one that is up to date is evaluated along the task (stopped at the first σ_min,k ≥ Q̂,
/// or > Q̂ for an index below the incumbent's, which wins a tie). The search ends when the
/// smallest bound left proves Q ≥ Q̂ beyond a margin of 1e-9 (relative and absolute):
/// every candidate left is pruned. A candidate whose bound solve cannot equilibrate its
/// sample cannot hold the task and is pruned. The checks of candidates at the top of the
/// heap are made in blocks, spread over threads with `settings.parallel`; the blocks
/// depend only on the search's state, so results and counts are the same for any number
/// of threads.
pub fn optimal_grasp_with(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    task: &Task,
    order: SearchOrder,
) -> Result<OptimumReport, QualityError> {
    optimal_grasp_observed(grasps, settings, task, order, &|| false)
}

/// [`optimal_grasp_with`], asking `stop` before each candidate's evaluation (and each block
/// of best-first's bounds): [`QualityError::Cancelled`] once it returns true.
pub fn optimal_grasp_observed(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    task: &Task,
    order: SearchOrder,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<OptimumReport, QualityError> {
    let evaluate = |_: usize, bound: f64, ev: &mut Slot<'_>| ev.get()?.quality_bounded(task, bound);
    match order {
        SearchOrder::Paper => search(
            grasps,
            settings,
            task,
            evaluate,
            |_, w, inc, ev| ev.get()?.sigma_below(w, inc.q),
            stop,
        ),
        SearchOrder::BestFirst => search_best_first(grasps, settings, task, evaluate, stop),
    }
}

/// Algorithm 3 for each of `tasks` over the same `grasps` ([`optimal_grasp_with`]), the
/// tasks side by side on the current rayon pool when `settings.parallel` (each task's own
/// blocks spread too). Tasks are independent, so each report is the one
/// [`optimal_grasp_with`] gives alone, for any number of threads; the reports come in the
/// tasks' order.
pub fn optimal_grasps_with(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    tasks: &[&Task],
    order: SearchOrder,
) -> Result<Vec<OptimumReport>, QualityError> {
    optimal_grasps_observed(grasps, settings, tasks, order, &|| false)
}

/// [`optimal_grasps_with`], each task's search asking `stop` as
/// [`optimal_grasp_observed`] does.
pub fn optimal_grasps_observed(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    tasks: &[&Task],
    order: SearchOrder,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<OptimumReport>, QualityError> {
    let one = |task: &&Task| optimal_grasp_observed(grasps, settings, task, order, stop);
    if settings.parallel {
        tasks.par_iter().map(one).collect()
    } else {
        tasks.iter().map(one).collect()
    }
}

/// Algorithm 3 replayed on scans that every candidate has already had
/// ([`GraspEvaluator::scan`], `scans[i]` of `grasps[i]` along `task`), as when Q of every
/// grasp is wanted anyway (`plan --all-q`, the figures' Q maps), in the paper's order: see
/// [`optimal_grasp_from_scans_with`].
///
/// # Errors
/// As [`optimal_grasp`]; scans that do not fit the candidates or the task are a
/// [`QualityError::ScanMismatch`] naming the candidate.
pub fn optimal_grasp_from_scans(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    task: &Task,
    scans: &[TaskScan],
) -> Result<OptimumReport, QualityError> {
    optimal_grasp_from_scans_with(grasps, settings, task, scans, SearchOrder::Paper)
}

/// Algorithm 3 in `order` replayed on scans of every candidate: the same optimum, and the
/// same `full_evaluations`, `stopped_early` and `pruned`, as [`optimal_grasp_with`], with
/// few solves (`solves` counts the scans' and the replay's own).
///
/// - Steps 2 and 5 (a candidate's Q, stopped once some σ_min,k ≥ Q̂): the scan is the same
///   sequence of solves as the evaluation, so its σ's decide bit for bit: stopped early
///   when a recorded σ_min,k ≥ Q̂ (> Q̂ where the candidate would win a tie, best-first;
///   before the first sample that cannot be equilibrated), else the scan's outcome.
/// - Step 4 of the paper's order (one cold solve at the incumbent's k̂ per remaining
///   candidate): the scan's σ_min,k̂ is a warm-started solve of the same LP, equal to the
///   cold one to the solver's tolerance (about 1e-10 relative). It decides when it is
///   farther than [`REPLAY_MARGIN`] (relative) from Q̂; otherwise, and where the scan has
///   no σ at k̂ (skipped, or at or after a failing sample), the cold solve is made, as
///   Algorithm 3 makes it.
/// - Best-first's lower bounds are solved as [`optimal_grasp_with`] solves them (about
///   one LP solve per candidate): they decide the order, which the scans cannot replay
///   bit for bit.
///
/// # Errors
/// As [`optimal_grasp`]; scans that do not fit the candidates or the task are a
/// [`QualityError::ScanMismatch`] naming the candidate.
pub fn optimal_grasp_from_scans_with(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    task: &Task,
    scans: &[TaskScan],
    order: SearchOrder,
) -> Result<OptimumReport, QualityError> {
    let k = task.samples().len();
    if scans.len() != grasps.len() {
        return Err(QualityError::ScanMismatch(format!(
            "{} scans for {} candidates",
            scans.len(),
            grasps.len()
        )));
    }
    if let Some(i) = scans.iter().position(|s| s.sigmas.len() != k) {
        return Err(QualityError::ScanMismatch(format!(
            "the scan of candidate {i} has {} σ's for a task of {k} samples",
            scans[i].sigmas.len()
        )));
    }
    let evaluate = |idx: usize, bound: f64, _: &mut Slot<'_>| -> Result<Bounded, QualityError> {
        Ok(replay_evaluation(&scans[idx], bound))
    };
    let mut report = match order {
        SearchOrder::Paper => {
            search_unstoppable(grasps, settings, task, evaluate, |j, w, inc, ev| {
                let s = scans[j].sigmas[inc.critical_index];
                if s.is_finite() && (s - inc.q).abs() > REPLAY_MARGIN * inc.q.abs() {
                    Ok(s < inc.q)
                } else {
                    ev.get()?.sigma_below(w, inc.q)
                }
            })?
        }
        SearchOrder::BestFirst => search_best_first(grasps, settings, task, evaluate, &|| false)?,
    };
    report.solves += scans.iter().map(|s| s.solves).sum();
    Ok(report)
}

/// Step 4's recorded σ decides only when it is farther than this (relative) from Q̂: four
/// orders of magnitude above the difference between a warm-started and a cold solve.
pub const REPLAY_MARGIN: f64 = 1e-6;

/// What `quality_bounded(task, bound)` returns, read from a scan.
fn replay_evaluation(scan: &TaskScan, bound: f64) -> Bounded {
    let end = match scan.quality {
        Quality::CannotHold {
            first_failing_index,
        } => first_failing_index,
        Quality::Holds { .. } => scan.sigmas.len(),
    };
    if scan.sigmas[..end].iter().any(|&s| s >= bound) {
        Bounded::AtLeastBound
    } else {
        Bounded::Done(scan.quality.clone())
    }
}

/// A candidate's evaluator, built with the search's settings on first use and kept.
struct Slot<'a> {
    ev: &'a mut Option<GraspEvaluator>,
    contacts: &'a [GraspContact],
    settings: &'a QualitySettings,
}

impl Slot<'_> {
    fn get(&mut self) -> Result<&mut GraspEvaluator, QualityError> {
        if self.ev.is_none() {
            *self.ev = Some(GraspEvaluator::new(self.contacts, self.settings)?);
        }
        Ok(self.ev.as_mut().expect("just built"))
    }
}

/// Algorithm 3's loop, with the evaluation of Steps 2/5 (`evaluate(candidate, Q̂, its
/// evaluator)`) and Step 4's test (`keep(candidate, w_k̂, incumbent, its evaluator)`)
/// given. The evaluator argument builds the candidate's evaluator (with `settings`, σ's not
/// recorded)
/// on its first call and returns it; it is kept for later steps.
fn search_unstoppable<E, K>(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    task: &Task,
    evaluate: E,
    keep: K,
) -> Result<OptimumReport, QualityError>
where
    E: FnMut(usize, f64, &mut Slot<'_>) -> Result<Bounded, QualityError>,
    K: Fn(usize, &Wrench, &Optimum, &mut Slot<'_>) -> Result<bool, QualityError> + Sync,
{
    search(grasps, settings, task, evaluate, keep, &|| false)
}

/// [`search_unstoppable`], asking `stop` before each candidate.
fn search<E, K>(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    task: &Task,
    mut evaluate: E,
    keep: K,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<OptimumReport, QualityError>
where
    E: FnMut(usize, f64, &mut Slot<'_>) -> Result<Bounded, QualityError>,
    K: Fn(usize, &Wrench, &Optimum, &mut Slot<'_>) -> Result<bool, QualityError> + Sync,
{
    if task.samples().is_empty() {
        return Err(QualityError::EmptyTask);
    }
    let quiet = &QualitySettings {
        record_sigmas: false,
        ..*settings
    };
    let mut report = OptimumReport {
        optimum: None,
        candidates: grasps.len(),
        full_evaluations: 0,
        stopped_early: 0,
        pruned: 0,
        solves: SolveCounts::default(),
    };
    // Candidates still in play, in index order, and their evaluators (built on first use and
    // reused: a cold solve ignores the previous basis, so reuse does not change results).
    let mut remaining: Vec<usize> = (0..grasps.len()).collect();
    let mut evaluators: Vec<Option<GraspEvaluator>> = (0..grasps.len()).map(|_| None).collect();
    let mut incumbent: Option<Optimum> = None;
    while !remaining.is_empty() {
        if stop() {
            return Err(QualityError::Cancelled);
        }
        // Steps 2 / 5: evaluate the next remaining candidate in index order.
        let idx = remaining.remove(0);
        let bound = incumbent.as_ref().map_or(f64::INFINITY, |o| o.q);
        // The candidate is done with after this: its solves are counted now.
        let mut slot = evaluators[idx].take();
        let outcome = full_evaluation(
            &mut evaluate,
            grasps,
            quiet,
            idx,
            bound,
            &mut slot,
            &mut report,
        )?;
        let improved = match outcome {
            Bounded::AtLeastBound | Bounded::Done(Quality::CannotHold { .. }) => false,
            Bounded::Done(Quality::Holds {
                q, critical_index, ..
            }) => {
                // Strictly smaller only, so that the lowest index wins ties.
                if q < bound {
                    incumbent = Some(Optimum {
                        index: idx,
                        q,
                        critical_index,
                    });
                    true
                } else {
                    false
                }
            }
        };
        if !improved {
            continue;
        }
        // Step 4: one solve at the new incumbent's critical sample for every other candidate.
        let inc = incumbent.as_ref().expect("just set");
        let w = task.samples()[inc.critical_index].wrench;
        let mut in_play = vec![false; grasps.len()];
        for &j in &remaining {
            in_play[j] = true;
        }
        let test = |(j, slot): (usize, &mut Option<GraspEvaluator>)| -> Result<bool, QualityError> {
            keep(
                j,
                &w,
                inc,
                &mut Slot {
                    ev: slot,
                    contacts: &grasps[j],
                    settings: quiet,
                },
            )
        };
        let flags: Vec<bool> = if settings.parallel {
            evaluators
                .par_iter_mut()
                .enumerate()
                .filter(|(j, _)| in_play[*j])
                .map(test)
                .collect::<Result<_, _>>()?
        } else {
            evaluators
                .iter_mut()
                .enumerate()
                .filter(|(j, _)| in_play[*j])
                .map(test)
                .collect::<Result<_, _>>()?
        };
        let before = remaining.len();
        remaining = remaining
            .into_iter()
            .zip(flags)
            .filter_map(|(j, k)| k.then_some(j))
            .collect();
        report.pruned += before - remaining.len();
    }
    report.solves += evaluators.iter().map(counts_of).sum();
    report.optimum = incumbent;
    Ok(report)
}

/// Steps 2 / 5 of either order: `evaluate(idx, bound, …)` with the candidate's evaluator in
/// `slot` (built on first use), the evaluation, an early stop and the evaluator's solves
/// counted in `report`.
fn full_evaluation<E>(
    evaluate: &mut E,
    grasps: &[Vec<GraspContact>],
    quiet: &QualitySettings,
    idx: usize,
    bound: f64,
    slot: &mut Option<GraspEvaluator>,
    report: &mut OptimumReport,
) -> Result<Bounded, QualityError>
where
    E: FnMut(usize, f64, &mut Slot<'_>) -> Result<Bounded, QualityError>,
{
    report.full_evaluations += 1;
    let outcome = evaluate(
        idx,
        bound,
        &mut Slot {
            ev: slot,
            contacts: &grasps[idx],
            settings: quiet,
        },
    )?;
    report.solves += counts_of(slot);
    if matches!(outcome, Bounded::AtLeastBound) {
        report.stopped_early += 1;
    }
    Ok(outcome)
}

/// The solves of a candidate's evaluator (none if it was never built).
fn counts_of(ev: &Option<GraspEvaluator>) -> SolveCounts {
    ev.as_ref()
        .map_or_else(SolveCounts::default, |e| e.solve_counts())
}

/// The number of candidates checked against the critical set at once (spread over threads
/// with `settings.parallel`).
const BOUND_BLOCK: usize = 256;

/// A candidate on best-first's heap: its lower bound of Q, smallest first, ties to the
/// lower index.
#[derive(Debug, Clone, Copy)]
struct Entry {
    bound: f64,
    index: usize,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    /// Reversed, for `BinaryHeap`'s maximum to be the smallest bound (then the lowest index).
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .bound
            .total_cmp(&self.bound)
            .then(other.index.cmp(&self.index))
    }
}

/// The smallest f64 above `q` (q ≥ 0): an evaluation bound that stops only at σ > q.
fn just_above(q: f64) -> f64 {
    if q == 0.0 {
        f64::from_bits(1)
    } else if q.is_finite() && q > 0.0 {
        f64::from_bits(q.to_bits() + 1)
    } else {
        q
    }
}

/// Best-first Algorithm 3 (see [`optimal_grasp_with`]), with the evaluation of a candidate
/// along the task (`evaluate(candidate, bound, its evaluator)`) given.
fn search_best_first<E>(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    task: &Task,
    mut evaluate: E,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<OptimumReport, QualityError>
where
    E: FnMut(usize, f64, &mut Slot<'_>) -> Result<Bounded, QualityError>,
{
    let samples = task.samples();
    if samples.is_empty() {
        return Err(QualityError::EmptyTask);
    }
    let quiet = &QualitySettings {
        record_sigmas: false,
        ..*settings
    };
    let n = grasps.len();
    let mut report = OptimumReport {
        optimum: None,
        candidates: n,
        full_evaluations: 0,
        stopped_early: 0,
        pruned: 0,
        solves: SolveCounts::default(),
    };
    // b_k = −w_k of every sample, for the bound solves and their duals.
    let rhs = TaskRhs::new(samples);
    // How many samples of the critical set each candidate's bound has seen.
    let mut seen = vec![0usize; n];
    let mut critical: Vec<usize> = Vec::new();
    let mut heap: BinaryHeap<Entry> = (0..n)
        .map(|index| Entry {
            bound: f64::NEG_INFINITY,
            index,
        })
        .collect();
    let mut incumbent: Option<Optimum> = None;
    let pruned_by = |inc: &Option<Optimum>, bound: f64| {
        inc.as_ref()
            .is_some_and(|o| GraspEvaluator::bound_proves_at_least(bound, o.q))
    };
    let mut serial_workspace = BoundWorkspace::default();
    while let Some(&top) = heap.peek() {
        if stop() {
            return Err(QualityError::Cancelled);
        }
        if pruned_by(&incumbent, top.bound) {
            // The smallest bound left proves Q ≥ Q̂: so do all the others.
            report.pruned += heap.len();
            break;
        }
        if seen[top.index] < critical.len() {
            // A block of the candidates at the top whose bounds miss samples of the
            // critical set: checked against all of them (warm-started along them), then
            // put back.
            let mut block: Vec<Entry> = Vec::new();
            while let Some(&e) = heap.peek() {
                if block.len() == BOUND_BLOCK
                    || seen[e.index] == critical.len()
                    || pruned_by(&incumbent, e.bound)
                {
                    break;
                }
                heap.pop();
                block.push(e);
            }
            let check = |ws: &mut BoundWorkspace, e: &Entry| {
                let mut counts = SolveCounts::default();
                let b = ws.q_lower_bound(
                    &grasps[e.index],
                    quiet,
                    &rhs,
                    &critical[seen[e.index]..],
                    &mut counts,
                )?;
                Ok((b, counts))
            };
            let bounds: Vec<(Option<f64>, SolveCounts)> = if settings.parallel {
                block
                    .par_iter()
                    .map_init(BoundWorkspace::default, check)
                    .collect::<Result<_, QualityError>>()?
            } else {
                block
                    .iter()
                    .map(|e| check(&mut serial_workspace, e))
                    .collect::<Result<_, QualityError>>()?
            };
            for (e, (bound, counts)) in block.into_iter().zip(bounds) {
                report.solves += counts;
                match bound {
                    // Some w_k cannot be equilibrated: neither can the task.
                    None => report.pruned += 1,
                    Some(b) => {
                        seen[e.index] = critical.len();
                        heap.push(Entry {
                            bound: e.bound.max(b),
                            index: e.index,
                        });
                    }
                }
            }
            continue;
        }
        // Steps 2 / 5: the candidate of the smallest up-to-date bound, along the task.
        heap.pop();
        let idx = top.index;
        let bound = match &incumbent {
            None => f64::INFINITY,
            // A lower index wins a tie: stop only above Q̂.
            Some(o) if idx < o.index => just_above(o.q),
            Some(o) => o.q,
        };
        let outcome = full_evaluation(
            &mut evaluate,
            grasps,
            quiet,
            idx,
            bound,
            &mut None,
            &mut report,
        )?;
        match outcome {
            Bounded::AtLeastBound => {}
            Bounded::Done(Quality::CannotHold {
                first_failing_index,
            }) => {
                if !critical.contains(&first_failing_index) {
                    critical.push(first_failing_index);
                }
            }
            Bounded::Done(Quality::Holds {
                q, critical_index, ..
            }) => {
                if q < bound {
                    incumbent = Some(Optimum {
                        index: idx,
                        q,
                        critical_index,
                    });
                    if !critical.contains(&critical_index) {
                        critical.push(critical_index);
                    }
                }
            }
        }
    }
    report.optimum = incumbent;
    Ok(report)
}

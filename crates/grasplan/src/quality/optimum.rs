//! Algorithm 3: the globally optimal grasp among candidates, with the pruning of Step 4.

use super::evaluator::{Bounded, TaskScan};
use super::{GraspEvaluator, Quality, QualityError, QualitySettings};
use crate::contact::{GraspContact, Wrench};
use crate::task::Task;
use rayon::prelude::*;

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
    /// Candidates discarded by Step 4 from the single solve at the incumbent's k̂
    /// (σ_min,k̂ ≥ Q̂, or w_k̂ cannot be equilibrated).
    pub pruned: usize,
}

/// Algorithm 3 over `grasps` (each a list of contacts) for `task`.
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
    search(
        grasps,
        settings,
        task,
        |_, bound, ev| ev.get()?.quality_bounded(task, bound),
        |_, w, inc, ev| ev.get()?.sigma_below(w, inc.q),
    )
}

/// Algorithm 3 replayed on scans that every candidate has already had
/// ([`GraspEvaluator::scan`], `scans[i]` of `grasps[i]` along `task`), as when Q of every
/// grasp is wanted anyway (`plan --all-q`, the figures' Q maps): the same optimum, and the
/// same counts, as [`optimal_grasp`], with almost no solve.
///
/// - Steps 2 and 5 (a candidate's Q, stopped once some σ_min,k ≥ Q̂): the scan is the same
///   sequence of solves as the evaluation, so its σ's decide bit for bit: stopped early
///   when a recorded σ_min,k ≥ Q̂ (before the first sample that cannot be equilibrated),
///   else the scan's outcome.
/// - Step 4 (one cold solve at the incumbent's k̂ per remaining candidate): the scan's
///   σ_min,k̂ is a warm-started solve of the same LP, equal to the cold one to the solver's
///   tolerance (about 1e-10 relative). It decides when it is farther than
///   [`REPLAY_MARGIN`] (relative) from Q̂; otherwise, and where the scan has no σ at k̂
///   (skipped, or at or after a failing sample), the cold solve is made, as Algorithm 3
///   makes it.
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
    search(
        grasps,
        settings,
        task,
        |idx, bound, _| Ok(replay_evaluation(&scans[idx], bound)),
        |j, w, inc, ev| {
            let s = scans[j].sigmas[inc.critical_index];
            if s.is_finite() && (s - inc.q).abs() > REPLAY_MARGIN * inc.q.abs() {
                Ok(s < inc.q)
            } else {
                ev.get()?.sigma_below(w, inc.q)
            }
        },
    )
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
fn search<E, K>(
    grasps: &[Vec<GraspContact>],
    settings: &QualitySettings,
    task: &Task,
    mut evaluate: E,
    keep: K,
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
    };
    // Candidates still in play, in index order, and their evaluators (built on first use and
    // reused: a cold solve ignores the previous basis, so reuse does not change results).
    let mut remaining: Vec<usize> = (0..grasps.len()).collect();
    let mut evaluators: Vec<Option<GraspEvaluator>> = (0..grasps.len()).map(|_| None).collect();
    let mut incumbent: Option<Optimum> = None;
    while !remaining.is_empty() {
        // Steps 2 / 5: evaluate the next remaining candidate in index order.
        let idx = remaining.remove(0);
        let bound = incumbent.as_ref().map_or(f64::INFINITY, |o| o.q);
        report.full_evaluations += 1;
        let mut slot = evaluators[idx].take();
        let outcome = evaluate(
            idx,
            bound,
            &mut Slot {
                ev: &mut slot,
                contacts: &grasps[idx],
                settings: quiet,
            },
        )?;
        let improved = match outcome {
            Bounded::AtLeastBound => {
                report.stopped_early += 1;
                false
            }
            Bounded::Done(Quality::CannotHold { .. }) => false,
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
    report.optimum = incumbent;
    Ok(report)
}

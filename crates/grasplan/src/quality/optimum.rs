//! Algorithm 3: the globally optimal grasp among candidates, with the pruning of Step 4.

use super::evaluator::Bounded;
use super::{GraspEvaluator, Quality, QualityError, QualitySettings, SigmaMin};
use crate::contact::GraspContact;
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
    if task.samples().is_empty() {
        return Err(QualityError::EmptyTask);
    }
    let quiet = QualitySettings {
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
        let mut ev = match evaluators[idx].take() {
            Some(ev) => ev,
            None => GraspEvaluator::new(&grasps[idx], &quiet)?,
        };
        report.full_evaluations += 1;
        let improved = match ev.quality_bounded(task, bound)? {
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
        let keep = |(j, slot): (usize, &mut Option<GraspEvaluator>)| -> Result<bool, QualityError> {
            if slot.is_none() {
                *slot = Some(GraspEvaluator::new(&grasps[j], &quiet)?);
            }
            let ev = slot.as_mut().expect("just built");
            Ok(match ev.sigma_cold(&w)? {
                SigmaMin::CannotEquilibrate => false,
                SigmaMin::Equilibrated { sigma } => sigma < inc.q,
            })
        };
        let flags: Vec<bool> = if settings.parallel {
            evaluators
                .par_iter_mut()
                .enumerate()
                .filter(|(j, _)| in_play[*j])
                .map(keep)
                .collect::<Result<_, _>>()?
        } else {
            evaluators
                .iter_mut()
                .enumerate()
                .filter(|(j, _)| in_play[*j])
                .map(keep)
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

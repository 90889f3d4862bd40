//! An optimum off the grid: each task's grid optimum refined by a local search over the
//! continuous placement parameters.
//!
//! Algorithm 3 returns the best grasp of the placement grid; the true optimum lies between
//! grid points. [`refine`] starts from the task's grid optimum and the next best grid grasps
//! on other placements ([`RefineSettings::starts`]) and moves each start's three placement
//! parameters (φ, ψ, θ of a sphere or disc patch; elevation, azimuth, θ of an approach
//! patch; θ alone for explicit poses, which are given, not searched) by a compass search:
//!
//! - the objective at parameters p is f(p) = the smallest Q along the task among the
//!   feasible grasps at the one placement p (Algorithm 1 on that placement, made by the
//!   patch's own formulas through [`PlacementSet::at`], with the scene's settings); +∞ when
//!   there is none, none holds the task, or the placement cannot be made (the palm off the
//!   object, an approach ray that misses): such a step is infeasible and never taken;
//! - from x, poll x ± h_i e_i for every free parameter i (in the fixed order +φ, −φ, +ψ,
//!   −ψ, +θ, −θ), the polls in parallel; move to the poll with the smallest f if it is
//!   strictly below f(x) (ties to the earlier poll), otherwise halve every step h_i;
//! - stop when every h_i is below [`RefineSettings::tolerance`] × the parameter's grid step
//!   (converged), or when the next round of polls would exceed
//!   [`RefineSettings::max_evaluations`] (the budget).
//!
//! The steps start at [`RefineSettings::initial_step`] × the grid steps. A parameter whose
//! grid has one value is held fixed (the scene fixes it). Parameters outside the patch's
//! domain are not evaluated: a sphere patch's φ stays within its grid's first and last φ (and
//! [−π/2, π/2]), a disc's radius φ ≥ 0, an approach elevation within [−π/2, π/2]; the angles
//! ψ, θ and the azimuth wrap and are free (they are reported as searched, possibly outside
//! [0, 2π)).
//!
//! Everything is deterministic for a given scene: no randomness, a fixed poll order, and the
//! choice among the polls made after all of them are evaluated, so the result does not
//! depend on the number of threads. A poll's Q is computed only as far as it can beat the
//! incumbent (Algorithm 2 stopped at the first σ_min,k ≥ f(x)); a Q that is computed to the
//! end is that of [`crate::quality::q`], bit for bit.
//!
//! Why not a crate: argmin's Nelder–Mead (the well-kept candidate) stops on the spread of
//! the cost values at its simplex, not on a tolerance in the parameters, and its
//! reflections and shrinks move through infeasible (+∞) vertices, where this search must
//! take feasible steps only; the compass search below is a few dozen lines.

use super::{every_grasp_contacts, grasp_contacts, quality_settings, PlanError, PlanResult};
use crate::feasible::{search, FeasibleGrasp};
use crate::hand::placement::{Directions, Grid, Patch, Placement, PlacementError, PlacementSet};
use crate::problem::Problem;
use crate::quality::{
    optimal_grasp_with, Bounded, GraspEvaluator, Quality, QualitySettings, SearchOrder,
};
use crate::task::Task;
use rayon::prelude::*;
use std::time::Instant;

/// Settings of [`refine`]. Steps and tolerances are fractions of each parameter's grid step
/// (unit-free).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefineSettings {
    /// Starts per task: the grid optimum, then the next best grid grasps on other
    /// placements (Algorithm 3 again with the earlier starts' placements, and those of the
    /// same hand pose, left out). At least 1. Default 3.
    pub starts: usize,
    /// The first step of each parameter, as a fraction of its grid step. Default 0.5 (the
    /// grid's cell around the start: the neighbouring grid points are already known).
    pub initial_step: f64,
    /// Stop when every step is below this fraction of its parameter's grid step. Default
    /// 1e-3.
    pub tolerance: f64,
    /// At most this many placement evaluations per start (the start's own included).
    /// Default 400.
    pub max_evaluations: usize,
}

impl Default for RefineSettings {
    fn default() -> Self {
        RefineSettings {
            starts: 3,
            initial_step: 0.5,
            tolerance: 1e-3,
            max_evaluations: 400,
        }
    }
}

impl RefineSettings {
    /// Checks every setting: `starts` ≥ 1, `initial_step` finite and > 0, `tolerance` finite,
    /// > 0 and below `initial_step`, `max_evaluations` ≥ 1.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |name: &'static str, reason: String| Err(PlanError::BadSetting { name, reason });
        if self.starts == 0 {
            return bad("refine.starts", "must be at least 1".into());
        }
        if !(self.initial_step.is_finite() && self.initial_step > 0.0) {
            return bad(
                "refine.initial_step",
                format!("must be finite and positive, got {}", self.initial_step),
            );
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return bad(
                "refine.tolerance",
                format!("must be finite and positive, got {}", self.tolerance),
            );
        }
        if self.tolerance >= self.initial_step {
            return bad(
                "refine.tolerance",
                format!(
                    "must be below the initial step {}, got {}",
                    self.initial_step, self.tolerance
                ),
            );
        }
        if self.max_evaluations == 0 {
            return bad("refine.max_evaluations", "must be at least 1".into());
        }
        Ok(())
    }
}

/// One start of a refinement and where its search ended.
#[derive(Debug, Clone, PartialEq)]
pub struct RefineStart {
    /// The grid grasp it started from (an index of the plan's grasps).
    pub grasp: usize,
    /// That grasp's Q (Algorithm 3's).
    pub grid_q: f64,
    /// The smallest Q its search found (≤ `grid_q`).
    pub q: f64,
    /// The parameters it ended at.
    pub params: [f64; 3],
    /// Placement evaluations it made (its start included).
    pub evaluations: usize,
    /// Whether every step fell below the tolerance (otherwise the budget ended it).
    pub converged: bool,
}

/// A task's optimum refined off the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    /// The grid optimum (an index of the plan's grasps).
    pub grid_grasp: usize,
    /// Its Q.
    pub grid_q: f64,
    /// The refined Q: the smallest over the starts (ties to the earlier start); ≤ `grid_q`.
    pub q: f64,
    /// The refined grasp's critical sample k̂.
    pub critical_index: usize,
    /// The refined placement (its `set` an index of the scene's placement sets).
    pub placement: Placement,
    /// The refined grasp (its `placement` is 0: the one placement of its own search).
    pub grasp: FeasibleGrasp,
    /// The start the refined optimum came from (an index of `starts`).
    pub start: usize,
    /// Every start, in order (the first is the grid optimum).
    pub starts: Vec<RefineStart>,
    /// Placement evaluations over every start.
    pub evaluations: usize,
    /// Wall time of the task's refinement \[s\] (the starts' Algorithm 3 included).
    pub seconds: f64,
}

impl Refinement {
    /// The relative improvement (grid Q − refined Q) / grid Q (0 when the grid Q is 0).
    pub fn improvement(&self) -> f64 {
        if self.grid_q > 0.0 {
            (self.grid_q - self.q) / self.grid_q
        } else {
            0.0
        }
    }
}

/// Refines every task's optimum of `plan` (a plan of `scene`): one entry per task, `None`
/// where the task has no optimum. See the module documentation.
///
/// # Errors
/// Bad settings ([`PlanError::BadSetting`]); a solver failure while computing Q. A
/// placement that cannot be made is an infeasible step, not an error.
pub fn refine(
    problem: &Problem,
    plan: &PlanResult,
    settings: &RefineSettings,
) -> Result<Vec<Option<Refinement>>, PlanError> {
    settings.validate()?;
    let candidates = every_grasp_contacts(&plan.search.grasps, &problem.contact)?;
    let names: Vec<String> = problem
        .placement_sets
        .iter()
        .map(|s| s.name.clone())
        .collect();
    plan.tasks
        .iter()
        .zip(&problem.tasks)
        .map(|(tr, task)| {
            let Some(optimum) = &tr.optimum else {
                return Ok(None);
            };
            let start_time = Instant::now();
            let starts = start_grasps(
                problem,
                plan,
                &candidates,
                task,
                (optimum.grasp, optimum.q),
                settings.starts,
            )?;
            let mut outcomes = Vec::with_capacity(starts.len());
            for &(grasp, grid_q) in &starts {
                outcomes.push(refine_start(
                    problem, &names, plan, task, grasp, grid_q, settings,
                )?);
            }
            // The smallest Q over the starts, ties to the earlier start.
            let mut best = 0;
            for (i, (_, found)) in outcomes.iter().enumerate() {
                if found.q < outcomes[best].1.q {
                    best = i;
                }
            }
            let evaluations = outcomes.iter().map(|(s, _)| s.evaluations).sum();
            let found = outcomes[best].1.clone();
            Ok(Some(Refinement {
                grid_grasp: optimum.grasp,
                grid_q: optimum.q,
                q: found.q,
                critical_index: found.critical_index,
                placement: found.placement,
                grasp: found.grasp,
                start: best,
                starts: outcomes.into_iter().map(|(s, _)| s).collect(),
                evaluations,
                seconds: start_time.elapsed().as_secs_f64(),
            }))
        })
        .collect()
}

/// The starts of a task: (grasp, its Q). The grid optimum first, then Algorithm 3
/// (best-first) over the grasps on placements not yet taken (a placement and every
/// placement of the same hand pose are taken together), until `count` starts or no grasp
/// is left that holds the task.
fn start_grasps(
    problem: &Problem,
    plan: &PlanResult,
    candidates: &[Vec<crate::contact::GraspContact>],
    task: &Task,
    optimum: (usize, f64),
    count: usize,
) -> Result<Vec<(usize, f64)>, PlanError> {
    let search = &plan.search;
    let pose_of = |grasp: usize| {
        let p = search.grasps[grasp].placement;
        search.duplicate_of[p].unwrap_or(p)
    };
    let settings = quality_settings(&problem.contact);
    let mut starts = vec![optimum];
    let mut taken = vec![pose_of(optimum.0)];
    while starts.len() < count {
        let left: Vec<usize> = (0..search.grasps.len())
            .filter(|&g| !taken.contains(&pose_of(g)))
            .collect();
        if left.is_empty() {
            break;
        }
        let subset: Vec<_> = left.iter().map(|&g| candidates[g].clone()).collect();
        // Best-first whatever the scene's order: the same optimum, bit for bit, for less work.
        let report = optimal_grasp_with(&subset, &settings, task, SearchOrder::BestFirst)?;
        let Some(o) = report.optimum else { break };
        let grasp = left[o.index];
        starts.push((grasp, o.q));
        taken.push(pose_of(grasp));
    }
    Ok(starts)
}

/// The best grasp found at one placement: its Q, critical sample, placement and grasp.
#[derive(Debug, Clone)]
struct Found {
    q: f64,
    critical_index: usize,
    placement: Placement,
    grasp: FeasibleGrasp,
}

/// One parameter of the search: its grid step (0: held fixed) and its domain.
#[derive(Debug, Clone, Copy)]
struct Axis {
    step: f64,
    lo: f64,
    hi: f64,
}

impl Axis {
    fn free(step: f64) -> Axis {
        Axis {
            step,
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        }
    }
}

/// A grid's step (the mean spacing of explicit values), or 0 when it has one value.
fn grid_step(grid: &Grid, values: &[f64]) -> f64 {
    if values.len() < 2 {
        return 0.0;
    }
    match grid {
        Grid::Range { step, .. } => *step,
        Grid::Values(_) => {
            let (lo, hi) = extent(values);
            (hi - lo) / (values.len() - 1) as f64
        }
    }
}

fn extent(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// The search's parameters of a placement set (see the module documentation).
fn axes(set: &PlacementSet) -> Result<[Axis; 3], PlacementError> {
    use std::f64::consts::{FRAC_PI_2, PI};
    let name = set.name.as_str();
    let theta = set.theta.values(name, "theta")?;
    let theta = Axis::free(grid_step(&set.theta, &theta));
    Ok(match &set.patch {
        Patch::Sphere { phi, psi, .. } => {
            let phis = phi.values(name, "phi")?;
            let (lo, hi) = extent(&phis);
            let psis = psi.values(name, "psi")?;
            [
                Axis {
                    step: grid_step(phi, &phis),
                    lo: lo.max(-FRAC_PI_2),
                    hi: hi.min(FRAC_PI_2),
                },
                Axis::free(grid_step(psi, &psis)),
                theta,
            ]
        }
        Patch::Disc { phi, psi, .. } => {
            let phis = phi.values(name, "phi")?;
            let psis = psi.values(name, "psi")?;
            [
                Axis {
                    step: grid_step(phi, &phis),
                    lo: 0.0,
                    hi: f64::INFINITY,
                },
                Axis::free(grid_step(psi, &psis)),
                theta,
            ]
        }
        // A pose is given, not searched: only the roll θ moves.
        Patch::Poses { .. } => [Axis::free(0.0), Axis::free(0.0), theta],
        Patch::Approach { directions, .. } => {
            let (e, a) = match directions {
                // The mean spacing of `count` nearly uniform directions on the unit sphere.
                &Directions::Fibonacci { count } => {
                    let h = if count > 1 {
                        (4.0 * PI / count as f64).sqrt()
                    } else {
                        0.0
                    };
                    (h, h)
                }
                Directions::Grid { elevation, azimuth } => (
                    grid_step(elevation, &elevation.values(name, "elevation")?),
                    grid_step(azimuth, &azimuth.values(name, "azimuth")?),
                ),
            };
            [
                Axis {
                    step: e,
                    lo: -FRAC_PI_2,
                    hi: FRAC_PI_2,
                },
                Axis::free(a),
                theta,
            ]
        }
    })
}

/// f(p) at one placement of a set, for one task.
struct Objective<'a> {
    problem: &'a Problem,
    names: &'a [String],
    set: &'a PlacementSet,
    set_index: usize,
    task: &'a Task,
    settings: QualitySettings,
}

impl Objective<'_> {
    /// The grasp with the smallest Q below `bound` at the placement `params` (ties to the
    /// first grasp), or `None` (infeasible, or nothing below `bound`).
    fn below(&self, params: [f64; 3], bound: f64) -> Result<Option<Found>, PlanError> {
        let problem = self.problem;
        let one = self.set.at(params);
        let Ok(enumeration) =
            one.enumerate(self.set_index, &problem.hand.palm().point, &problem.object)
        else {
            return Ok(None);
        };
        let Some(placement) = enumeration.placements.first().cloned() else {
            return Ok(None);
        };
        // An error here is about this placement only (the palm off the object, a finger
        // that reaches nothing from it): an infeasible step.
        let Ok(result) = search(
            &problem.object,
            &problem.hand,
            enumeration.placements,
            self.names,
            &problem.feasible,
            &|_| {},
        ) else {
            return Ok(None);
        };
        let mut best: Option<Found> = None;
        let mut bound = bound;
        for grasp in result.grasps {
            let contacts = grasp_contacts(&grasp, &problem.contact)?;
            let mut ev = GraspEvaluator::new(&contacts, &self.settings)?;
            if let Bounded::Done(Quality::Holds {
                q, critical_index, ..
            }) = ev.quality_bounded(self.task, bound)?
            {
                bound = q;
                best = Some(Found {
                    q,
                    critical_index,
                    placement: placement.clone(),
                    grasp,
                });
            }
        }
        Ok(best)
    }
}

/// The compass search from one start (see the module documentation).
fn refine_start(
    problem: &Problem,
    names: &[String],
    plan: &PlanResult,
    task: &Task,
    grasp: usize,
    grid_q: f64,
    settings: &RefineSettings,
) -> Result<(RefineStart, Found), PlanError> {
    let grid_grasp = &plan.search.grasps[grasp];
    let grid_placement = &plan.search.placements[grid_grasp.placement];
    let set_index = grid_placement.set;
    let set = &problem.placement_sets[set_index];
    let axes = axes(set)?;
    let objective = Objective {
        problem,
        names,
        set,
        set_index,
        task,
        settings: QualitySettings {
            parallel: false,
            ..quality_settings(&problem.contact)
        },
    };
    let mut x = grid_placement.params.map(|(_, v)| v);
    // The start as the search makes its placements: on a sphere or disc patch the grid's
    // own placement, bit for bit. An approach direction rebuilt from its angles may differ
    // from the set's in the last bits; should it do worse (or not be made), the grid's grasp
    // is the incumbent.
    let mut best = match objective.below(x, f64::INFINITY)? {
        Some(f) if f.q <= grid_q => f,
        _ => Found {
            q: grid_q,
            critical_index: grid_critical(problem, grid_grasp, task)?,
            placement: grid_placement.clone(),
            grasp: FeasibleGrasp {
                placement: 0,
                ..grid_grasp.clone()
            },
        },
    };
    let mut evaluations = 1;
    let mut steps = axes.map(|a| a.step * settings.initial_step);
    let free: Vec<usize> = (0..3).filter(|&i| axes[i].step > 0.0).collect();
    let converged = loop {
        if free
            .iter()
            .all(|&i| steps[i] < settings.tolerance * axes[i].step)
        {
            break true;
        }
        let polls: Vec<[f64; 3]> = free
            .iter()
            .flat_map(|&i| [1.0, -1.0].map(|sign| (i, sign)))
            .map(|(i, sign)| {
                let mut p = x;
                p[i] += sign * steps[i];
                p
            })
            .filter(|p| (0..3).all(|i| p[i] >= axes[i].lo && p[i] <= axes[i].hi))
            .collect();
        if evaluations + polls.len() > settings.max_evaluations {
            break false;
        }
        let bound = best.q;
        let found = polls
            .par_iter()
            .map(|p| objective.below(*p, bound))
            .collect::<Result<Vec<_>, _>>()?;
        evaluations += polls.len();
        // The smallest f among the polls, ties to the earlier poll; every `Some` is below
        // f(x).
        let mut pick: Option<([f64; 3], Found)> = None;
        for (p, f) in polls.into_iter().zip(found) {
            if let Some(f) = f {
                if pick.as_ref().is_none_or(|(_, b)| f.q < b.q) {
                    pick = Some((p, f));
                }
            }
        }
        match pick {
            Some((p, f)) => {
                x = p;
                best = f;
            }
            None => {
                for h in &mut steps {
                    *h *= 0.5;
                }
            }
        }
    };
    Ok((
        RefineStart {
            grasp,
            grid_q,
            q: best.q,
            params: x,
            evaluations,
            converged,
        },
        best,
    ))
}

/// The critical sample of a grid grasp whose Q is `grid_q` (a fresh evaluation, as
/// Algorithm 3 evaluates its optimum).
fn grid_critical(
    problem: &Problem,
    grasp: &FeasibleGrasp,
    task: &Task,
) -> Result<usize, PlanError> {
    let contacts = grasp_contacts(grasp, &problem.contact)?;
    let settings = QualitySettings {
        parallel: false,
        ..quality_settings(&problem.contact)
    };
    Ok(match crate::quality::q(&contacts, &settings, task)? {
        Quality::Holds { critical_index, .. } => critical_index,
        Quality::CannotHold { .. } => 0,
    })
}

/// The set with its grids divided evenly: every parameter's number of grid intervals (of
/// values, for a half-open grid; a Fibonacci set's direction count by the square) multiplied
/// by the smallest factor s ≥ 1, in steps of 1/100, whose grid has at least
/// `min_placements` placements (the counts rounded, the grids spanning the same ranges).
/// The baseline a refinement is measured against: a finer grid with the same budget of
/// placement evaluations. Returns the set and its number of placements (for an approach
/// set, directions × θ: rays that miss are not subtracted). A pose set keeps its poses and
/// divides θ only.
///
/// # Errors
/// A grid of explicit values (it has no step to divide), or one that is invalid.
pub fn finer_grid(
    set: &PlacementSet,
    min_placements: usize,
) -> Result<(PlacementSet, usize), PlacementError> {
    let name = set.name.as_str();
    let divide = |grid: &Grid, label: &'static str, s: f64| -> Result<Grid, PlacementError> {
        match grid {
            Grid::Values(_) => Err(PlacementError::BadGrid {
                patch: name.into(),
                grid: label,
                reason: "explicit values have no step to divide".into(),
            }),
            &Grid::Range {
                start,
                stop,
                step,
                include_stop,
            } => {
                let n = grid.values(name, label)?.len();
                let intervals = if include_stop { n - 1 } else { n };
                if intervals == 0 {
                    return Ok(grid.clone());
                }
                let finer = ((intervals as f64 * s).round() as usize).max(1);
                Ok(Grid::Range {
                    start,
                    stop,
                    step: step * intervals as f64 / finer as f64,
                    include_stop,
                })
            }
        }
    };
    let count = |set: &PlacementSet| -> Result<usize, PlacementError> {
        let theta = set.theta.values(name, "theta")?.len();
        Ok(theta
            * match &set.patch {
                Patch::Sphere { phi, psi, .. } | Patch::Disc { phi, psi, .. } => {
                    phi.values(name, "phi")?.len() * psi.values(name, "psi")?.len()
                }
                Patch::Approach { directions, .. } => match directions {
                    Directions::Fibonacci { count } => *count,
                    Directions::Grid { elevation, azimuth } => {
                        elevation.values(name, "elevation")?.len()
                            * azimuth.values(name, "azimuth")?.len()
                    }
                },
                Patch::Poses { poses, .. } => poses.len(),
            })
    };
    for k in 0..=100_000usize {
        let s = 1.0 + k as f64 / 100.0;
        let patch = match &set.patch {
            Patch::Sphere {
                center,
                radius,
                phi,
                psi,
            } => Patch::Sphere {
                center: *center,
                radius: *radius,
                phi: divide(phi, "phi", s)?,
                psi: divide(psi, "psi", s)?,
            },
            Patch::Disc {
                center,
                u,
                v,
                o,
                t,
                n,
                phi,
                psi,
            } => Patch::Disc {
                center: *center,
                u: *u,
                v: *v,
                o: *o,
                t: *t,
                n: *n,
                phi: divide(phi, "phi", s)?,
                psi: divide(psi, "psi", s)?,
            },
            Patch::Approach { center, directions } => Patch::Approach {
                center: *center,
                directions: match directions {
                    Directions::Fibonacci { count } => Directions::Fibonacci {
                        count: (*count as f64 * s * s).round() as usize,
                    },
                    Directions::Grid { elevation, azimuth } => Directions::Grid {
                        elevation: divide(elevation, "elevation", s)?,
                        azimuth: divide(azimuth, "azimuth", s)?,
                    },
                },
            },
            // The poses are given: only θ is divided.
            Patch::Poses { .. } => set.patch.clone(),
        };
        let finer = PlacementSet {
            name: set.name.clone(),
            patch,
            theta: divide(&set.theta, "theta", s)?,
        };
        let n = count(&finer)?;
        if n >= min_placements {
            return Ok((finer, n));
        }
    }
    Err(PlacementError::BadGrid {
        patch: name.into(),
        grid: "placements",
        reason: format!(
            "no finer grid of at most 1000 times the steps reaches {min_placements} placements"
        ),
    })
}

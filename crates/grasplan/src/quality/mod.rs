//! Task-oriented grasp quality (paper Section 4): σ_min (eq. 22), Q(G) along a task
//! (eqs. 23/24, Algorithm 2) and the globally optimal grasp (Algorithm 3).
//!
//! # What is σ_min?
//! For a wrench b = −w_ext that the contacts must apply, σ_min(b) is the smallest
//! σ = max_i f_in / f_i^U over all contact forces inside their friction cones whose resultant
//! is b (eq. 22). It is dimensionless: σ ≤ 1 means no contact exceeds its force bound. A
//! task's quality Q(G) = max_k σ_min(−w_k) (smaller is better). When some w_k cannot be
//! equilibrated at all, the outcome is [`Quality::CannotHold`] with the first such k (the
//! paper's Q = −1), never a number.
//!
//! # Solvers
//! Polyhedral models ([`ContactModel::LinearizedFriction`], `Frictionless`, `SoftFinger`)
//! are the compact LP of [`crate::contact::wrench_generators`]: a cold solve at the first
//! sample, warm starts from the previous basis afterwards (Algorithm 2; zero pivots while the
//! basis stays primal feasible, Proposition 5). [`ContactModel::ExactCone`] is a second-order
//! cone programme solved by clarabel ([`reference::sigma_min_exact_cone`]); Q and Algorithm
//! 3 solve it only where the LP pyramids inside and around the cone
//! ([`GraspEvaluator::cone_bounds`]), or failing them [`SigmaBound`], cannot decide, with the
//! results of solving every sample.

pub mod classical;
mod evaluator;
mod optimum;
pub mod reference;

pub(crate) use evaluator::Bounded;
pub use evaluator::{
    GraspEvaluator, SigmaBound, SigmaMin, SolveCounts, TaskScan, CONE_BOUND_EDGES,
    CONE_CURVE_EDGES, CONE_FINE_EDGES,
};
pub use optimum::{
    optimal_grasp, optimal_grasp_from_scans, optimal_grasp_from_scans_with, optimal_grasp_observed,
    optimal_grasp_with, optimal_grasps_observed, optimal_grasps_with, Optimum, OptimumReport,
    SearchOrder, REPLAY_MARGIN,
};

use crate::contact::{ContactError, ContactModel, GraspContact, TangentBasis, Wrench};
use crate::task::Task;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Settings of a quality evaluation (validated when an evaluator is built).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QualitySettings {
    /// The contact model of every contact.
    pub model: ContactModel,
    /// The tangent basis of contacts without explicit tangents.
    pub tangent_basis: TangentBasis,
    /// Keep σ_min of every sample in [`Quality::Holds::sigmas`].
    pub record_sigmas: bool,
    /// Run the independent σ_min solves of Algorithm 3's pruning step on rayon's pool.
    /// The result is identical to the serial one.
    pub parallel: bool,
}

impl Default for QualitySettings {
    /// The paper's model (l = 10) with the frame-independent [`TangentBasis::Centroid`].
    fn default() -> Self {
        QualitySettings {
            model: ContactModel::PAPER,
            tangent_basis: TangentBasis::Centroid,
            record_sigmas: false,
            parallel: false,
        }
    }
}

/// Q(G) of one grasp along a task.
#[derive(Debug, Clone, PartialEq)]
pub enum Quality {
    /// Every sample can be equilibrated.
    Holds {
        /// Q = max_k σ_min,k (dimensionless, smaller is better, > 1 exceeds a force bound).
        q: f64,
        /// The critical sample k̂ with σ_min,k̂ = Q (the lowest such k).
        critical_index: usize,
        /// σ_min,k for every sample, when [`QualitySettings::record_sigmas`] is set.
        sigmas: Option<Vec<f64>>,
    },
    /// Sample `first_failing_index` cannot be equilibrated (the paper's Q = −1).
    CannotHold {
        /// The first sample that cannot be equilibrated.
        first_failing_index: usize,
    },
}

impl Quality {
    /// Q when the grasp holds.
    pub fn value(&self) -> Option<f64> {
        match self {
            Quality::Holds { q, .. } => Some(*q),
            Quality::CannotHold { .. } => None,
        }
    }
}

/// Why a quality could not be computed (bad input or a solver failure; "cannot hold" is an
/// outcome, not an error).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum QualityError {
    /// Bad contact data or model.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// A task with no samples.
    #[error("the task has no samples")]
    EmptyTask,
    /// The LP solver rejected the problem or failed numerically.
    #[error("LP solver: {0}")]
    Lp(String),
    /// Scans given to [`optimal_grasp_from_scans`] that do not fit its candidates or task.
    #[error("scans do not fit: {0}")]
    ScanMismatch(String),
    /// The interior-point solver failed (neither optimal nor infeasible).
    #[error("conic solver: {0}")]
    Solver(String),
    /// The caller stopped the search ([`optimal_grasp_observed`]).
    #[error("cancelled")]
    Cancelled,
}

/// σ_min for one external wrench `w_ext` (cold solve): the contacts apply −w_ext.
pub fn sigma_min(
    contacts: &[GraspContact],
    model: &ContactModel,
    basis: TangentBasis,
    w_ext: &Wrench,
) -> Result<SigmaMin, QualityError> {
    let settings = QualitySettings {
        model: *model,
        tangent_basis: basis,
        ..QualitySettings::default()
    };
    GraspEvaluator::new(contacts, &settings)?.sigma_cold(w_ext)
}

/// Q(G) of `contacts` along `task` (Algorithm 2 with warm starts).
pub fn q(
    contacts: &[GraspContact],
    settings: &QualitySettings,
    task: &Task,
) -> Result<Quality, QualityError> {
    GraspEvaluator::new(contacts, settings)?.quality(task)
}

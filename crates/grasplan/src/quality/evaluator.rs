//! One grasp's σ_min solver, prepared once and reused along a task.

use super::{reference, Quality, QualityError, QualitySettings};
use crate::contact::{
    contact_frames, wrench_generators, ContactFrame, ContactModel, GraspContact, Wrench,
    WrenchGenerators,
};
use crate::lp::{LpError, SigmaOutcome, SigmaProblem, SigmaSolver, SimplexSettings};
use crate::task::Task;

/// σ_min of one wrench.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SigmaMin {
    /// The wrench can be equilibrated; σ_min (dimensionless).
    Equilibrated {
        /// σ_min = min max_i f_in / f_i^U.
        sigma: f64,
    },
    /// No contact forces inside the cones equilibrate the wrench.
    CannotEquilibrate,
}

impl SigmaMin {
    /// σ_min when the wrench can be equilibrated.
    pub fn sigma(&self) -> Option<f64> {
        match self {
            SigmaMin::Equilibrated { sigma } => Some(*sigma),
            SigmaMin::CannotEquilibrate => None,
        }
    }
}

enum Backend {
    Linear(Box<LinearSolver>),
    Cone {
        contacts: Vec<GraspContact>,
        frames: Vec<ContactFrame>,
    },
}

/// The σ_min LP of one grasp (the dense simplex of [`crate::lp`]) with its warm-start basis.
struct LinearSolver {
    solver: SigmaSolver,
}

fn lp_error(e: LpError) -> QualityError {
    QualityError::Lp(e.to_string())
}

impl LinearSolver {
    fn new(gen: WrenchGenerators) -> Result<Self, QualityError> {
        let problem = SigmaProblem::new(gen.columns, gen.group, gen.weight, gen.contacts)
            .map_err(lp_error)?;
        let solver = SigmaSolver::new(&problem, SimplexSettings::default()).map_err(lp_error)?;
        Ok(LinearSolver { solver })
    }
    fn convert(out: SigmaOutcome) -> Result<SigmaMin, QualityError> {
        match out {
            SigmaOutcome::Optimal { sigma } => Ok(SigmaMin::Equilibrated { sigma }),
            SigmaOutcome::Infeasible => Ok(SigmaMin::CannotEquilibrate),
            SigmaOutcome::IterationLimit => Err(QualityError::Lp("iteration limit reached".into())),
        }
    }
    fn cold(&mut self, b: &Wrench) -> Result<SigmaMin, QualityError> {
        Self::convert(self.solver.solve_cold(b).map_err(lp_error)?)
    }
    fn warm(&mut self, b: &Wrench) -> Result<SigmaMin, QualityError> {
        Self::convert(self.solver.solve_warm(b).map_err(lp_error)?)
    }
}

/// Result of a quality evaluation that may stop early once σ_min reaches a bound.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Bounded {
    /// The full quality (every σ_min below the bound).
    Done(Quality),
    /// Some σ_min,k is ≥ the bound, so Q ≥ bound.
    AtLeastBound,
}

/// A grasp prepared for σ_min solves: frames, generators and solver state built once.
///
/// Per-candidate state: cheap to build, not shared between threads.
pub struct GraspEvaluator {
    backend: Backend,
    record_sigmas: bool,
    warm: bool,
    counts: SolveCounts,
}

/// How the σ_min solves of a [`GraspEvaluator`] went (LP models only; the exact cone
/// counts every solve as cold).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SolveCounts {
    /// All solves.
    pub solves: usize,
    /// Solves from the crash basis.
    pub cold: usize,
    /// Warm starts that needed no pivot (Proposition 5).
    pub warm_zero_pivot: usize,
    /// Dual simplex pivots in all solves.
    pub pivots: usize,
}

impl GraspEvaluator {
    /// Builds the frames and generators of `contacts` under `settings`.
    pub fn new(
        contacts: &[GraspContact],
        settings: &QualitySettings,
    ) -> Result<Self, QualityError> {
        settings.model.validate()?;
        let backend = match settings.model {
            ContactModel::ExactCone => Backend::Cone {
                frames: contact_frames(contacts, settings.tangent_basis)?,
                contacts: contacts.to_vec(),
            },
            model => Backend::Linear(Box::new(LinearSolver::new(wrench_generators(
                contacts,
                &model,
                settings.tangent_basis,
            )?)?)),
        };
        Ok(GraspEvaluator {
            backend,
            record_sigmas: settings.record_sigmas,
            warm: false,
            counts: SolveCounts::default(),
        })
    }

    /// Counts of the solves made so far.
    pub fn solve_counts(&self) -> SolveCounts {
        self.counts
    }

    fn count(&mut self) {
        self.counts.solves += 1;
        match &self.backend {
            Backend::Linear(s) => {
                let st = s.solver.stats();
                self.counts.pivots += st.pivots;
                self.counts.cold += usize::from(!st.warm_start || st.restarted);
                self.counts.warm_zero_pivot += usize::from(st.warm_zero_pivot);
            }
            Backend::Cone { .. } => self.counts.cold += 1,
        }
    }

    /// σ_min for the external wrench `w_ext` from a cold start.
    pub fn sigma_cold(&mut self, w_ext: &Wrench) -> Result<SigmaMin, QualityError> {
        self.solve(w_ext, false)
    }

    /// σ_min for `w_ext`, warm-started from the previous solve's basis when there is one.
    pub fn sigma_warm(&mut self, w_ext: &Wrench) -> Result<SigmaMin, QualityError> {
        let warm = self.warm;
        self.solve(w_ext, warm)
    }

    /// One σ_min solve for `w_ext`; the contacts apply −w_ext. The exact-cone backend has no
    /// warm start.
    fn solve(&mut self, w_ext: &Wrench, warm: bool) -> Result<SigmaMin, QualityError> {
        let b = -w_ext;
        let out = match &mut self.backend {
            Backend::Linear(s) if warm => s.warm(&b),
            Backend::Linear(s) => s.cold(&b),
            Backend::Cone { contacts, frames } => {
                reference::sigma_min_exact_cone(contacts, frames, &b)
            }
        }?;
        self.count();
        self.warm = matches!(out, SigmaMin::Equilibrated { .. });
        Ok(out)
    }

    /// Q(G) along `task`: cold start at k = 0, warm starts after (Algorithm 2).
    pub fn quality(&mut self, task: &Task) -> Result<Quality, QualityError> {
        match self.quality_bounded(task, f64::INFINITY)? {
            Bounded::Done(q) => Ok(q),
            Bounded::AtLeastBound => unreachable!("no finite σ reaches an infinite bound"),
        }
    }

    /// Like [`GraspEvaluator::quality`], but stops as soon as some σ_min,k ≥ `bound`.
    pub(crate) fn quality_bounded(
        &mut self,
        task: &Task,
        bound: f64,
    ) -> Result<Bounded, QualityError> {
        let samples = task.samples();
        if samples.is_empty() {
            return Err(QualityError::EmptyTask);
        }
        let mut sigmas = self
            .record_sigmas
            .then(|| Vec::with_capacity(samples.len()));
        let mut q = f64::NEG_INFINITY;
        let mut critical = 0;
        self.warm = false;
        for (k, s) in samples.iter().enumerate() {
            match self.sigma_warm(&s.wrench)? {
                SigmaMin::CannotEquilibrate => {
                    return Ok(Bounded::Done(Quality::CannotHold {
                        first_failing_index: k,
                    }))
                }
                SigmaMin::Equilibrated { sigma } => {
                    if sigma >= bound {
                        return Ok(Bounded::AtLeastBound);
                    }
                    if sigma > q {
                        q = sigma;
                        critical = k;
                    }
                    if let Some(v) = sigmas.as_mut() {
                        v.push(sigma);
                    }
                }
            }
        }
        Ok(Bounded::Done(Quality::Holds {
            q,
            critical_index: critical,
            sigmas,
        }))
    }
}

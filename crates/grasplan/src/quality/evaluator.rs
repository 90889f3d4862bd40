//! One grasp's σ_min solver, prepared once and reused along a task.

use super::{reference, Quality, QualityError, QualitySettings};
use crate::contact::{
    contact_frames, wrench_generators, ContactFrame, ContactModel, GraspContact, Wrench,
    WrenchGenerators,
};
use crate::lp::{LpError, SigmaOutcome, SigmaProblem, SigmaSolver, SimplexSettings};
use crate::task::{Task, TaskSample};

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

/// A sample is skipped only when its bound is below the running maximum by this relative
/// margin, far above the solver's tolerance (about 1e-11 relative), so that a skipped
/// sample cannot hold the maximum.
const SKIP_MARGIN: f64 = 1e-9;

/// Tasks with fewer samples are scanned in full (the bound costs twelve solves per grasp).
const SKIP_MIN_SAMPLES: usize = 32;

/// The stride of the first, coarse pass of [`GraspEvaluator::quality_bounded`]'s skipping
/// scan.
const SKIP_STRIDE: usize = 16;

/// An upper bound of σ_min(w + d) − σ_min(w) for any change d of the external wrench.
///
/// σ_min is the gauge of the grasp's wrench set: positively homogeneous (σ(λw) = λσ(w),
/// λ ≥ 0) and subadditive (σ(w + d) ≤ σ(w) + σ(d): the sum of the two force systems
/// equilibrates w + d, stays in the cones, and its largest normalised normal force is at
/// most the sum of the two). Writing d = Σ_i |d_i| (±e_i),
///
/// ```text
///   σ(w + d) ≤ σ(w) + Σ_i |d_i| σ(sign(d_i) e_i),
/// ```
///
/// with the twelve constants σ(±e_i) solved once per grasp
/// ([`GraspEvaluator::sigma_bound`]). A direction that cannot be equilibrated has σ = ∞ and
/// the bound is infinite whenever d has a component along it. Units: e_i is one newton
/// (i < 3) or one moment unit of the scene (i ≥ 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SigmaBound {
    /// σ_min(+e_i).
    pub plus: [f64; 6],
    /// σ_min(−e_i).
    pub minus: [f64; 6],
}

impl SigmaBound {
    /// The bound Σ_i |d_i| σ(sign(d_i) e_i) of σ_min(d) (components d_i = 0 add nothing,
    /// even along a direction that cannot be equilibrated).
    pub fn sigma_upper(&self, d: &Wrench) -> f64 {
        let mut u = 0.0;
        for i in 0..6 {
            let di = d[i];
            if di > 0.0 {
                u += di * self.plus[i];
            } else if di < 0.0 {
                u -= di * self.minus[i];
            }
        }
        u
    }
}

/// One grasp's Q along a task with σ_min of every sample it solved
/// ([`GraspEvaluator::scan`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TaskScan {
    /// Q as [`GraspEvaluator::quality`] finds it without σ of every sample.
    pub quality: Quality,
    /// σ_min,k of every sample (one per sample): NaN where the scan skipped the sample (the
    /// exact cone's bound proved it below Q), at the first sample that cannot be
    /// equilibrated and after it.
    pub sigmas: Vec<f64>,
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
    /// The constants of [`SigmaBound`], once solved.
    bound: Option<SigmaBound>,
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
    /// Samples not solved because [`SigmaBound`] proved them below Q (exact cone only).
    pub skipped: usize,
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
            bound: None,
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

    /// The constants of [`SigmaBound`] for this grasp: σ_min of the twelve unit external
    /// wrenches ±e_i (cold solves; `f64::INFINITY` where one cannot be equilibrated),
    /// solved on the first call and kept.
    pub fn sigma_bound(&mut self) -> Result<SigmaBound, QualityError> {
        if let Some(b) = self.bound {
            return Ok(b);
        }
        let mut plus = [0.0; 6];
        let mut minus = [0.0; 6];
        for i in 0..6 {
            for (sign, out) in [(1.0, &mut plus[i]), (-1.0, &mut minus[i])] {
                let mut e = Wrench::zeros();
                e[i] = sign;
                *out = self.sigma_cold(&e)?.sigma().unwrap_or(f64::INFINITY);
            }
        }
        self.warm = false;
        let b = SigmaBound { plus, minus };
        self.bound = Some(b);
        Ok(b)
    }

    /// Whether Q along a task of `samples` samples is found without solving every sample:
    /// only for the exact cone (each solve an interior-point run; the LP's warm starts make
    /// a solve along the task cheaper than the bound pays back), for tasks long enough to repay the twelve solves of [`SigmaBound`], and for grasps
    /// in force closure (every σ(±e_i) finite), so that every sample is proven to be
    /// equilibrated and the outcome is that of the full scan.
    fn skips_samples(&mut self, samples: usize) -> Result<Option<SigmaBound>, QualityError> {
        if samples < SKIP_MIN_SAMPLES || !matches!(self.backend, Backend::Cone { .. }) {
            return Ok(None);
        }
        let b = self.sigma_bound()?;
        Ok(b.plus
            .iter()
            .chain(&b.minus)
            .all(|c| c.is_finite())
            .then_some(b))
    }

    /// Q along `samples` for a grasp in force closure, solving only the samples that
    /// [`SigmaBound`] cannot prove to be below the running maximum: every
    /// [`SKIP_STRIDE`]-th sample and the last first, then, inside each gap, a sample whose
    /// bounds from the nearest solved samples on both sides both exceed the maximum so far.
    /// A skipped sample's σ_min is below the final Q, so Q and the critical sample (the
    /// lowest k with σ_min,k = Q) are those of the full scan, bit for bit (every exact-cone
    /// solve is independent of the ones before). Stops at the first σ_min ≥ `bound`.
    fn quality_skipping(
        &mut self,
        samples: &[TaskSample],
        sb: &SigmaBound,
        bound: f64,
        record: Option<&mut Vec<f64>>,
    ) -> Result<Bounded, QualityError> {
        let n = samples.len();
        let mut sigma = vec![f64::NAN; n];
        // The running maximum; the critical sample is read from `sigma` at the end.
        let mut best = f64::NEG_INFINITY;
        let mut coarse: Vec<usize> = (0..n).step_by(SKIP_STRIDE).collect();
        if coarse.last() != Some(&(n - 1)) {
            coarse.push(n - 1);
        }
        for &k in &coarse {
            let s = self.equilibrated(&samples[k].wrench)?;
            if s >= bound {
                return Ok(Bounded::AtLeastBound);
            }
            sigma[k] = s;
            best = best.max(s);
        }
        for gap in coarse.windows(2) {
            let (mut left, right) = (gap[0], gap[1]);
            for k in gap[0] + 1..right {
                let w = &samples[k].wrench;
                let from_left = sigma[left] + sb.sigma_upper(&(w - samples[left].wrench));
                let from_right = sigma[right] + sb.sigma_upper(&(w - samples[right].wrench));
                if from_left.min(from_right) <= best * (1.0 - SKIP_MARGIN) {
                    self.counts.skipped += 1;
                    continue;
                }
                let s = self.equilibrated(w)?;
                if s >= bound {
                    return Ok(Bounded::AtLeastBound);
                }
                sigma[k] = s;
                left = k;
                best = best.max(s);
            }
        }
        // The lowest solved k with σ = Q (skipped samples are below Q, NaN equals nothing).
        let critical = sigma.iter().position(|&s| s == best).unwrap_or(0);
        if let Some(r) = record {
            *r = sigma;
        }
        Ok(Bounded::Done(Quality::Holds {
            q: best,
            critical_index: critical,
            sigmas: None,
        }))
    }

    /// σ_min of `w_ext` for a grasp in force closure, where every wrench can be
    /// equilibrated (a solver that says otherwise has failed).
    fn equilibrated(&mut self, w_ext: &Wrench) -> Result<f64, QualityError> {
        self.sigma_cold(w_ext)?.sigma().ok_or_else(|| {
            QualityError::Solver(
                "a wrench of a grasp in force closure was reported as not equilibrated".into(),
            )
        })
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
        if !self.record_sigmas {
            return self.run(task, bound, None, true);
        }
        let mut sigmas = Vec::with_capacity(task.samples().len());
        Ok(match self.run(task, bound, Some(&mut sigmas), false)? {
            Bounded::Done(Quality::Holds {
                q, critical_index, ..
            }) => Bounded::Done(Quality::Holds {
                q,
                critical_index,
                sigmas: Some(sigmas),
            }),
            other => other,
        })
    }

    /// Q along `task` as [`GraspEvaluator::quality`] finds it without σ of every sample
    /// (the exact cone skipping samples), with σ_min of each sample it solved: the record
    /// that [`super::optimal_grasp_from_scans`] replays Algorithm 3 on.
    pub fn scan(&mut self, task: &Task) -> Result<TaskScan, QualityError> {
        let mut sigmas = Vec::with_capacity(task.samples().len());
        match self.run(task, f64::INFINITY, Some(&mut sigmas), true)? {
            Bounded::Done(quality) => {
                sigmas.resize(task.samples().len(), f64::NAN);
                Ok(TaskScan { quality, sigmas })
            }
            Bounded::AtLeastBound => unreachable!("no finite σ reaches an infinite bound"),
        }
    }

    /// The scan behind [`GraspEvaluator::quality_bounded`] and [`GraspEvaluator::scan`]:
    /// σ_min of each solved sample goes to `record` (NaN for a skipped one); samples are
    /// skipped only when `may_skip` (and [`GraspEvaluator::skips_samples`] allows it). The
    /// returned quality carries no σ's.
    fn run(
        &mut self,
        task: &Task,
        bound: f64,
        mut record: Option<&mut Vec<f64>>,
        may_skip: bool,
    ) -> Result<Bounded, QualityError> {
        let samples = task.samples();
        if samples.is_empty() {
            return Err(QualityError::EmptyTask);
        }
        if may_skip {
            if let Some(sb) = self.skips_samples(samples.len())? {
                return self.quality_skipping(samples, &sb, bound, record);
            }
        }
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
                    if let Some(v) = record.as_mut() {
                        v.push(sigma);
                    }
                }
            }
        }
        Ok(Bounded::Done(Quality::Holds {
            q,
            critical_index: critical,
            sigmas: None,
        }))
    }
}

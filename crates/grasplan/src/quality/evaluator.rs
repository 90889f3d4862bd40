//! One grasp's σ_min solver, prepared once and reused along a task.

use super::{reference, Quality, QualityError, QualitySettings};
use crate::contact::{
    contact_frames, wrench_generators, ContactFrame, ContactModel, GraspContact, TangentBasis,
    Wrench, WrenchGenerators,
};
use crate::lp::{LpError, SigmaOutcome, SigmaProblem, SigmaSolver, SimplexSettings};
use crate::task::{SampleAt, Task, TaskSample};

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
    Cone(Box<ConeBackend>),
}

/// The exact cone's data: the contacts and their frames for the interior-point solve, and
/// the LP pyramids that bound it ([`Pyramids`]).
struct ConeBackend {
    contacts: Vec<GraspContact>,
    frames: Vec<ContactFrame>,
    tangent_basis: TangentBasis,
    /// The pair of [`CONE_BOUND_EDGES`] edges.
    coarse: Pyramids,
    /// The pair of [`CONE_FINE_EDGES`] edges, built on first use.
    fine: Option<Pyramids>,
    /// The pair of [`CONE_CURVE_EDGES`] edges, built on first use.
    curve: Option<Pyramids>,
}

impl ConeBackend {
    fn new(contacts: &[GraspContact], basis: TangentBasis) -> Result<Self, QualityError> {
        Ok(ConeBackend {
            frames: contact_frames(contacts, basis)?,
            coarse: Pyramids::new(contacts, basis, CONE_BOUND_EDGES)?,
            contacts: contacts.to_vec(),
            tangent_basis: basis,
            fine: None,
            curve: None,
        })
    }

    /// The finer pair, built on first use.
    fn fine(&mut self) -> Result<&mut Pyramids, QualityError> {
        Self::built(
            &mut self.fine,
            &self.contacts,
            self.tangent_basis,
            CONE_FINE_EDGES,
        )
    }

    /// The pair of the σ curves, built on first use.
    fn curve(&mut self) -> Result<&mut Pyramids, QualityError> {
        Self::built(
            &mut self.curve,
            &self.contacts,
            self.tangent_basis,
            CONE_CURVE_EDGES,
        )
    }

    fn built<'a>(
        slot: &'a mut Option<Pyramids>,
        contacts: &[GraspContact],
        basis: TangentBasis,
        edges: usize,
    ) -> Result<&'a mut Pyramids, QualityError> {
        if slot.is_none() {
            *slot = Some(Pyramids::new(contacts, basis, edges)?);
        }
        Ok(slot.as_mut().expect("just built"))
    }
}

/// The number of edges of the polyhedral cones that bound the exact one along a whole task
/// ([`GraspEvaluator::cone_bounds`]): the outer pyramid's edges are 1/cos(π/16) ≈ 1.020
/// times as far out as the inner one's. (On the bulb and the bottle, 16 with the finer pair
/// of [`CONE_FINE_EDGES`] measured faster than 12, 24 or 32.)
pub const CONE_BOUND_EDGES: usize = 16;

/// The number of edges of the finer pair of pyramids that tightens the bounds of the samples
/// the coarse pair cannot rule out (1/cos(π/64) ≈ 1.0012).
pub const CONE_FINE_EDGES: usize = 64;

/// The number of edges of the pair of pyramids that brackets σ_min of every sample for
/// [`GraspEvaluator::sigmas_within`] (1/cos(π/128) ≈ 1.0003; the bracket's width falls as
/// 1/l²: on the bulb's optima at most 9.4e-5 with 128 edges, 3.7e-4 with 64).
pub const CONE_CURVE_EDGES: usize = 128;

/// σ_min of the exact cone bounded by two LPs: σ_outer(w) ≤ σ_exact(w) ≤ σ_inner(w).
///
/// The inner pyramid (the edges f^U [1, μ cos(2hπ/l), μ sin(2hπ/l)] of
/// [`ContactModel::LinearizedFriction`], on the cone's boundary) lies inside the Coulomb
/// cone, and the outer one (the same with μ / cos(π/l), whose faces touch the cone) holds
/// it; σ measures the same normalised normal force in all three. So fewer force systems
/// equilibrate w inside the inner pyramid and more inside the outer one: the inner LP's σ
/// is an upper bound of the exact σ, the outer LP's a lower bound, and a wrench the outer
/// pyramid cannot equilibrate the exact cone cannot either. The inner LP is warm-started
/// along a task (22 ns a solve without a pivot), against an interior-point solve of about
/// 0.1 ms; the outer one is solved where a lower bound is wanted.
struct Pyramids {
    inner: LinearSolver,
    outer: LinearSolver,
}

impl Pyramids {
    fn new(
        contacts: &[GraspContact],
        basis: TangentBasis,
        edges: usize,
    ) -> Result<Self, QualityError> {
        let model = ContactModel::LinearizedFriction { edges };
        let widen = 1.0 / (std::f64::consts::PI / edges as f64).cos();
        let outer: Vec<GraspContact> = contacts
            .iter()
            .map(|c| GraspContact {
                mu: c.mu * widen,
                ..c.clone()
            })
            .collect();
        Ok(Pyramids {
            inner: LinearSolver::new(wrench_generators(contacts, &model, basis)?)?,
            outer: LinearSolver::new(wrench_generators(&outer, &model, basis)?)?,
        })
    }
}

/// Absolute slack (σ is dimensionless) added to [`SKIP_MARGIN`] where an exact-cone σ is
/// decided from its LP bounds: far above clarabel's tolerance ([`reference::CLARABEL_TOLERANCE`]),
/// so that a wrench of σ near 0 is never decided on a bound.
const BOUND_SLACK: f64 = 1e-9;

/// Whether a lower bound `lower` of an exact-cone σ proves σ ≥ `q`, beyond the margins.
fn proves_at_least(lower: f64, q: f64) -> bool {
    lower >= q * (1.0 + SKIP_MARGIN) + BOUND_SLACK
}

/// Whether an upper bound `upper` of an exact-cone σ proves σ < `q`, beyond the margins.
fn proves_below(upper: f64, q: f64) -> bool {
    upper < q * (1.0 - SKIP_MARGIN) - BOUND_SLACK
}

/// The σ_min LP of one grasp (the dense simplex of [`crate::lp`]) with its warm-start basis.
struct LinearSolver {
    solver: SigmaSolver,
    problem: SigmaProblem,
}

/// Whether `samples` are the samples of a trajectory (in time), not a polytope's vertices.
fn along_a_trajectory(samples: &[TaskSample]) -> bool {
    samples.iter().all(|s| matches!(s.at, SampleAt::Time(_)))
}

fn lp_error(e: LpError) -> QualityError {
    QualityError::Lp(e.to_string())
}

impl LinearSolver {
    fn new(gen: WrenchGenerators) -> Result<Self, QualityError> {
        let problem = SigmaProblem::new(gen.columns, gen.group, gen.weight, gen.contacts)
            .map_err(lp_error)?;
        let solver = SigmaSolver::new(&problem, SimplexSettings::default()).map_err(lp_error)?;
        Ok(LinearSolver { solver, problem })
    }
    fn cold(&mut self, b: &Wrench) -> Result<SigmaMin, QualityError> {
        let out = self.solver.solve_cold(b).map_err(lp_error)?;
        convert_outcome(&self.problem, out, b)
    }
    fn warm(&mut self, b: &Wrench) -> Result<SigmaMin, QualityError> {
        let out = self.solver.solve_warm(b).map_err(lp_error)?;
        convert_outcome(&self.problem, out, b)
    }
}

/// The simplex's outcome; where it ran out of iterations even under Bland's rule (a
/// degenerate grasp: e.g. two links touching at nearly one point), the same LP solved by
/// clarabel, and an error only if that is inaccurate too.
fn convert_outcome(
    problem: &SigmaProblem,
    out: SigmaOutcome,
    b: &Wrench,
) -> Result<SigmaMin, QualityError> {
    use crate::lp::reference::{sigma_min_clarabel, ReferenceStatus};
    match out {
        SigmaOutcome::Optimal { sigma } => Ok(SigmaMin::Equilibrated { sigma }),
        SigmaOutcome::Infeasible => Ok(SigmaMin::CannotEquilibrate),
        SigmaOutcome::IterationLimit => {
            let r = sigma_min_clarabel(problem, b);
            match r.status {
                ReferenceStatus::Optimal => Ok(SigmaMin::Equilibrated { sigma: r.sigma }),
                ReferenceStatus::Infeasible => Ok(SigmaMin::CannotEquilibrate),
                ReferenceStatus::Inaccurate => Err(QualityError::Lp(format!(
                    "iteration limit reached, and the interior-point solver ended {:?}",
                    r.raw_status
                ))),
            }
        }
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

/// The right-hand sides b_k = −w_k of a task's samples, by component (for the dual bounds
/// of [`BoundWorkspace::q_lower_bound`], which take bᵀz at every sample).
pub(crate) struct TaskRhs {
    /// `b[k]` of every sample.
    b: Vec<Wrench>,
    /// `by_row[i][k]` = b_k[i].
    by_row: [Vec<f64>; 6],
}

impl TaskRhs {
    pub(crate) fn new(samples: &[TaskSample]) -> Self {
        let b: Vec<Wrench> = samples.iter().map(|s| -s.wrench).collect();
        let by_row = std::array::from_fn(|i| b.iter().map(|w| w[i]).collect());
        TaskRhs { b, by_row }
    }

    /// max_k b_kᵀz (−∞ for a task without samples).
    fn max_dot(&self, z: &Wrench) -> f64 {
        const LANES: usize = 4;
        let n = self.b.len();
        let mut best = [f64::NEG_INFINITY; LANES];
        let r = &self.by_row;
        let full = n - n % LANES;
        for k0 in (0..full).step_by(LANES) {
            for (l, m) in best.iter_mut().enumerate() {
                let k = k0 + l;
                let v = z[0] * r[0][k]
                    + z[1] * r[1][k]
                    + z[2] * r[2][k]
                    + z[3] * r[3][k]
                    + z[4] * r[4][k]
                    + z[5] * r[5][k];
                *m = if v > *m { v } else { *m };
            }
        }
        let mut m = best.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
        for b in &self.b[full..] {
            m = m.max(b.dot(z));
        }
        m
    }
}

/// A reusable LP workspace for lower bounds of Q of many grasps (one per thread): the
/// solver's buffers are kept from one grasp to the next.
#[derive(Default)]
pub(crate) struct BoundWorkspace {
    solver: Option<SigmaSolver>,
}

impl BoundWorkspace {
    /// A lower bound of Q of `contacts` along a task (`rhs`) from one LP solve at each of
    /// its samples `ks`, in order, each warm-started from the one before (the first cold):
    /// `None` when some w_k cannot be equilibrated (so neither can the task), else the
    /// largest over the solves of max(σ, max_i b_iᵀz), z the solve's optimal dual. Any dual
    /// feasible z has b_iᵀz ≤ σ_min(b_i) ≤ Q at every sample i (weak duality, see
    /// [`crate::lp`]), so one solve bounds Q along the whole task. The LP models solve
    /// their own LP; the exact cone the pyramid of [`CONE_BOUND_EDGES`] edges around its
    /// cone (σ_outer ≤ σ_exact, and a wrench that pyramid cannot equilibrate the cone
    /// cannot either). The bound holds to the LP's tolerances (about 1e-11 relative): it
    /// prunes only beyond a margin ([`GraspEvaluator::bound_proves_at_least`]). The solves
    /// are added to `counts` (the exact cone's as `bound_solves`).
    pub(crate) fn q_lower_bound(
        &mut self,
        contacts: &[GraspContact],
        settings: &QualitySettings,
        rhs: &TaskRhs,
        ks: &[usize],
        counts: &mut SolveCounts,
    ) -> Result<Option<f64>, QualityError> {
        let (gen, cone) = match settings.model {
            ContactModel::ExactCone => {
                let edges = CONE_BOUND_EDGES;
                let widen = 1.0 / (std::f64::consts::PI / edges as f64).cos();
                let outer: Vec<GraspContact> = contacts
                    .iter()
                    .map(|c| GraspContact {
                        mu: c.mu * widen,
                        ..c.clone()
                    })
                    .collect();
                let model = ContactModel::LinearizedFriction { edges };
                (
                    wrench_generators(&outer, &model, settings.tangent_basis)?,
                    true,
                )
            }
            model => (
                wrench_generators(contacts, &model, settings.tangent_basis)?,
                false,
            ),
        };
        let problem = SigmaProblem::new(gen.columns, gen.group, gen.weight, gen.contacts)
            .map_err(lp_error)?;
        let solver = match &mut self.solver {
            Some(s) => {
                s.set_problem(&problem);
                s
            }
            slot => slot
                .insert(SigmaSolver::new(&problem, SimplexSettings::default()).map_err(lp_error)?),
        };
        let mut bound = f64::NEG_INFINITY;
        for (i, &k) in ks.iter().enumerate() {
            let out = if i == 0 {
                solver.solve_cold(&rhs.b[k])
            } else {
                solver.solve_warm(&rhs.b[k])
            }
            .map_err(lp_error)?;
            if cone {
                counts.bound_solves += 1;
            } else {
                let st = solver.stats();
                counts.solves += 1;
                counts.pivots += st.pivots;
                counts.cold += usize::from(!st.warm_start || st.restarted);
                counts.warm_zero_pivot += usize::from(st.warm_zero_pivot);
            }
            let SigmaMin::Equilibrated { sigma } = convert_outcome(&problem, out, &rhs.b[k])?
            else {
                return Ok(None);
            };
            bound = bound.max(sigma);
            if let Some(d) = solver.dual() {
                bound = bound.max(rhs.max_dot(&d.z));
            }
        }
        Ok(Some(bound))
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
    /// The solves the scan made.
    pub solves: SolveCounts,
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
    /// Samples not solved because a bound proved them below Q (exact cone only: the LP
    /// bounds of [`GraspEvaluator::cone_bounds`], or [`SigmaBound`]).
    pub skipped: usize,
    /// LP solves of the exact cone's bounds ([`GraspEvaluator::cone_bounds`]), not counted
    /// in `solves`.
    pub bound_solves: usize,
    /// Exact-cone σ's decided from their LP bounds alone (Step 4 of Algorithm 3, see
    /// [`GraspEvaluator::sigma_below`], and wrenches the pyramid around the cone cannot
    /// equilibrate), not counted in `solves`.
    pub decided_by_bounds: usize,
}

impl std::ops::Add for SolveCounts {
    type Output = SolveCounts;
    fn add(self, o: SolveCounts) -> SolveCounts {
        SolveCounts {
            solves: self.solves + o.solves,
            cold: self.cold + o.cold,
            warm_zero_pivot: self.warm_zero_pivot + o.warm_zero_pivot,
            pivots: self.pivots + o.pivots,
            skipped: self.skipped + o.skipped,
            bound_solves: self.bound_solves + o.bound_solves,
            decided_by_bounds: self.decided_by_bounds + o.decided_by_bounds,
        }
    }
}

impl std::ops::AddAssign for SolveCounts {
    fn add_assign(&mut self, o: SolveCounts) {
        *self = *self + o;
    }
}

impl std::ops::Sub for SolveCounts {
    type Output = SolveCounts;
    /// The solves made between two readings of one evaluator's counts (`later − earlier`).
    fn sub(self, o: SolveCounts) -> SolveCounts {
        SolveCounts {
            solves: self.solves - o.solves,
            cold: self.cold - o.cold,
            warm_zero_pivot: self.warm_zero_pivot - o.warm_zero_pivot,
            pivots: self.pivots - o.pivots,
            skipped: self.skipped - o.skipped,
            bound_solves: self.bound_solves - o.bound_solves,
            decided_by_bounds: self.decided_by_bounds - o.decided_by_bounds,
        }
    }
}

impl std::iter::Sum for SolveCounts {
    fn sum<I: Iterator<Item = SolveCounts>>(iter: I) -> SolveCounts {
        iter.fold(SolveCounts::default(), |a, b| a + b)
    }
}

impl SolveCounts {
    /// The linear programmes solved: every solve of the LP models, the exact cone's LP bounds
    /// (its pyramids).
    pub fn lp_solves(&self, model: &ContactModel) -> usize {
        match model {
            ContactModel::ExactCone => self.bound_solves,
            _ => self.solves + self.bound_solves,
        }
    }

    /// The exact cone's interior-point solves (0 for the LP models).
    pub fn cone_solves(&self, model: &ContactModel) -> usize {
        match model {
            ContactModel::ExactCone => self.solves,
            _ => 0,
        }
    }
}

impl GraspEvaluator {
    /// Builds the frames and generators of `contacts` under `settings`.
    pub fn new(
        contacts: &[GraspContact],
        settings: &QualitySettings,
    ) -> Result<Self, QualityError> {
        settings.model.validate()?;
        let backend = match settings.model {
            ContactModel::ExactCone => Backend::Cone(Box::new(ConeBackend::new(
                contacts,
                settings.tangent_basis,
            )?)),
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
            Backend::Cone(_) => self.counts.cold += 1,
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
    /// warm start; a wrench that the pyramid around the cone cannot equilibrate
    /// ([`GraspEvaluator::cone_bounds`]) the cone cannot either, and is answered so without
    /// the interior-point solve (which can end at its iteration limit on such a wrench,
    /// instead of proving it infeasible: a regression test).
    fn solve(&mut self, w_ext: &Wrench, warm: bool) -> Result<SigmaMin, QualityError> {
        let b = -w_ext;
        if let Backend::Cone(cone) = &mut self.backend {
            self.counts.bound_solves += 1;
            if cone.coarse.outer.cold(&b)? == SigmaMin::CannotEquilibrate {
                self.counts.decided_by_bounds += 1;
                self.warm = false;
                return Ok(SigmaMin::CannotEquilibrate);
            }
        }
        self.solve_unchecked(&b, warm)
    }

    /// The solve of [`GraspEvaluator::solve`] for b = −w_ext, without the exact cone's check
    /// on the outer pyramid.
    fn solve_unchecked(&mut self, b: &Wrench, warm: bool) -> Result<SigmaMin, QualityError> {
        let out = match &mut self.backend {
            Backend::Linear(s) if warm => s.warm(b),
            Backend::Linear(s) => s.cold(b),
            Backend::Cone(c) => reference::sigma_min_exact_cone(&c.contacts, &c.frames, b),
        }?;
        self.count();
        self.warm = matches!(out, SigmaMin::Equilibrated { .. });
        Ok(out)
    }

    /// The exact cone's bounds (lower, upper) of σ_min(`w_ext`): σ_min of the pyramid of
    /// [`CONE_BOUND_EDGES`] edges around the Coulomb cone (μ / cos(π/l), its faces touching
    /// the cone) and of the one inside it (the edges of
    /// [`ContactModel::LinearizedFriction`], on the cone), cold solves: σ_outer ≤ σ_exact ≤
    /// σ_inner, and a wrench the outer pyramid cannot equilibrate the cone cannot either.
    /// `None` for the LP models.
    pub fn cone_bounds(
        &mut self,
        w_ext: &Wrench,
    ) -> Result<Option<(SigmaMin, SigmaMin)>, QualityError> {
        let Backend::Cone(cone) = &mut self.backend else {
            return Ok(None);
        };
        let b = -w_ext;
        let lower = cone.coarse.outer.cold(&b)?;
        let upper = cone.coarse.inner.cold(&b)?;
        self.counts.bound_solves += 2;
        Ok(Some((lower, upper)))
    }

    /// Whether a lower bound of Q from [`BoundWorkspace::q_lower_bound`] proves Q ≥ `q`,
    /// beyond a relative margin of 1e-9 and an absolute one of 1e-9 (far above the LP's
    /// tolerance, so that a grasp of Q = `q` is never pruned on its bound).
    pub(crate) fn bound_proves_at_least(lower: f64, q: f64) -> bool {
        proves_at_least(lower, q)
    }

    /// Whether σ_min(`w_ext`) < `q` (false when `w_ext` cannot be equilibrated): Step 4 of
    /// Algorithm 3. A cold solve; with the exact cone, the bounds of
    /// [`GraspEvaluator::cone_bounds`] decide first (a wrench the outer pyramid cannot
    /// equilibrate, a lower bound at least `q`, or an upper bound below it, each beyond a
    /// relative margin of 1e-9 and an absolute one of 1e-9), and the interior-point solve is
    /// made only between them: the same verdict as the solve's.
    pub fn sigma_below(&mut self, w_ext: &Wrench, q: f64) -> Result<bool, QualityError> {
        let s = match self.cone_bounds(w_ext)? {
            None => self.sigma_cold(w_ext)?,
            Some((lower, upper)) => {
                let decided = match (lower, upper) {
                    (SigmaMin::CannotEquilibrate, _) => Some(false),
                    (SigmaMin::Equilibrated { sigma }, _) if proves_at_least(sigma, q) => {
                        Some(false)
                    }
                    (_, SigmaMin::Equilibrated { sigma }) if proves_below(sigma, q) => Some(true),
                    _ => None,
                };
                if let Some(keep) = decided {
                    self.counts.decided_by_bounds += 1;
                    return Ok(keep);
                }
                // The outer pyramid has just equilibrated w_ext: no need to ask it again.
                self.solve_unchecked(&-w_ext, false)?
            }
        };
        Ok(matches!(s, SigmaMin::Equilibrated { sigma } if sigma < q))
    }

    /// Whether [`GraspEvaluator::sigmas_within`] under contact model `model` brackets the σ
    /// of `samples` with a positive tolerance (the exact cone along a trajectory); otherwise
    /// it solves every sample.
    pub fn brackets_sigmas(model: &ContactModel, samples: &[TaskSample]) -> bool {
        matches!(model, ContactModel::ExactCone) && along_a_trajectory(samples)
    }

    /// σ_min of every sample of `samples` (`None` where it cannot be equilibrated), each
    /// within `tolerance` / 2 of the exact value (σ is dimensionless): what a plot of σ along
    /// a task draws. The LP models solve every sample, warm-started along the task (their
    /// σ is exact). The exact cone brackets every sample between its pyramids of
    /// [`CONE_CURVE_EDGES`] edges (each warm-started along the task), σ_outer ≤ σ_exact ≤
    /// σ_inner, and reports the bracket's midpoint where it is at most `tolerance` wide;
    /// the other samples get the interior-point solve. A sample the outer pyramid cannot
    /// equilibrate the cone cannot either. `tolerance` = 0 solves every sample exactly, and
    /// so do the vertices of a wrench polytope: one far from the next, their LPs gain nothing
    /// from the warm start, and with many edges cost as much as the interior-point solve
    /// (measured on the bottle's, about 0.5 ms each).
    pub fn sigmas_within(
        &mut self,
        samples: &[TaskSample],
        tolerance: f64,
    ) -> Result<Vec<Option<f64>>, QualityError> {
        let cone = match &mut self.backend {
            Backend::Cone(cone) if tolerance > 0.0 && along_a_trajectory(samples) => cone,
            _ => {
                self.warm = false;
                return samples
                    .iter()
                    .map(|s| Ok(self.sigma_warm(&s.wrench)?.sigma()))
                    .collect();
            }
        };
        // The brackets along the task (`None`: too wide, solved below).
        let pair = cone.curve()?;
        let mut out = Vec::with_capacity(samples.len());
        for (k, s) in samples.iter().enumerate() {
            let b = -s.wrench;
            let (lower, upper) = if k == 0 {
                (pair.outer.cold(&b)?, pair.inner.cold(&b)?)
            } else {
                (pair.outer.warm(&b)?, pair.inner.warm(&b)?)
            };
            out.push(match (lower, upper) {
                (SigmaMin::CannotEquilibrate, _) => Some(None),
                (SigmaMin::Equilibrated { sigma: l }, SigmaMin::Equilibrated { sigma: u })
                    if u - l <= tolerance =>
                {
                    Some(Some(0.5 * (l + u)))
                }
                _ => None,
            });
        }
        self.counts.bound_solves += 2 * samples.len();
        self.counts.decided_by_bounds += out.iter().filter(|o| o.is_some()).count();
        samples
            .iter()
            .zip(out)
            .map(|(s, o)| match o {
                Some(sigma) => Ok(sigma),
                None => Ok(self.solve_unchecked(&-s.wrench, false)?.sigma()),
            })
            .collect()
    }

    /// The exact cone's LP bounds of Q along a task: the inner pyramid's upper bound of σ_min
    /// at every sample (warm-started along the task), and a lower bound of Q, the outer
    /// pyramid's σ at the sample of the largest upper bound (−∞ if it cannot be solved
    /// there). `None` for the LP models, and where the inner pyramid cannot equilibrate some
    /// sample (the exact cone may, and only its solve can tell).
    fn bound_scan(
        &mut self,
        samples: &[TaskSample],
    ) -> Result<Option<(Vec<f64>, f64)>, QualityError> {
        let Backend::Cone(cone) = &mut self.backend else {
            return Ok(None);
        };
        let pyramids = &mut cone.coarse;
        let mut upper = Vec::with_capacity(samples.len());
        for (k, s) in samples.iter().enumerate() {
            let b = -s.wrench;
            self.counts.bound_solves += 1;
            let u = if k == 0 {
                pyramids.inner.cold(&b)?
            } else {
                pyramids.inner.warm(&b)?
            };
            match u {
                SigmaMin::Equilibrated { sigma } => upper.push(sigma),
                SigmaMin::CannotEquilibrate => return Ok(None),
            }
        }
        let top = (0..samples.len())
            .max_by(|&a, &b| upper[a].total_cmp(&upper[b]).then(b.cmp(&a)))
            .expect("a task has samples");
        self.counts.bound_solves += 1;
        let floor = pyramids
            .outer
            .cold(&-samples[top].wrench)?
            .sigma()
            .unwrap_or(f64::NEG_INFINITY);
        Ok(Some((upper, floor)))
    }

    /// Tightens the upper bounds of the samples `open` with the pair of [`CONE_FINE_EDGES`]
    /// edges (left as they are where that pair cannot equilibrate a sample), each LP
    /// warm-started from the previous such sample; returns the largest of their lower
    /// bounds (a lower bound of Q; −∞ if none).
    fn refine_bounds(
        &mut self,
        samples: &[TaskSample],
        open: &[usize],
        upper: &mut [f64],
    ) -> Result<f64, QualityError> {
        let Backend::Cone(cone) = &mut self.backend else {
            return Ok(f64::NEG_INFINITY);
        };
        let fine = cone.fine()?;
        let mut floor = f64::NEG_INFINITY;
        for (i, &k) in open.iter().enumerate() {
            let b = -samples[k].wrench;
            let (l, u) = if i == 0 {
                (fine.outer.cold(&b)?, fine.inner.cold(&b)?)
            } else {
                (fine.outer.warm(&b)?, fine.inner.warm(&b)?)
            };
            if let (SigmaMin::Equilibrated { sigma: l }, SigmaMin::Equilibrated { sigma: u }) =
                (l, u)
            {
                floor = floor.max(l);
                upper[k] = upper[k].min(u);
            }
        }
        self.counts.bound_solves += 2 * open.len();
        Ok(floor)
    }

    /// Q along `samples` with the exact cone, from its LP bounds ([`Pyramids`]): the
    /// samples are solved in decreasing order of their upper bound until the next upper
    /// bound is below the largest σ found (by [`SKIP_MARGIN`] and [`BOUND_SLACK`]); every
    /// sample left has σ_min below it. Q and the critical sample (the lowest k with
    /// σ_min,k = Q) are the full scan's, bit for bit (each exact solve is independent of
    /// the ones before). Returns [`Bounded::AtLeastBound`] at once when a lower bound
    /// proves Q ≥ `bound`, or at the first solve that reaches it. `None` when the bounds
    /// are not available ([`GraspEvaluator::bound_scan`]).
    fn quality_from_bounds(
        &mut self,
        samples: &[TaskSample],
        bound: f64,
        record: Option<&mut Vec<f64>>,
    ) -> Result<Option<Bounded>, QualityError> {
        let Some((mut upper, mut floor)) = self.bound_scan(samples)? else {
            return Ok(None);
        };
        let n = samples.len();
        if proves_at_least(floor, bound) {
            return Ok(Some(Bounded::AtLeastBound));
        }
        // The samples the coarse bounds cannot rule out get the finer pair's bounds, which
        // keep the tighter of the two.
        let open: Vec<usize> = (0..n).filter(|&k| !proves_below(upper[k], floor)).collect();
        if open.len() > 1 {
            floor = floor.max(self.refine_bounds(samples, &open, &mut upper)?);
            if proves_at_least(floor, bound) {
                return Ok(Some(Bounded::AtLeastBound));
            }
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_unstable_by(|&a, &b| upper[b].total_cmp(&upper[a]).then(a.cmp(&b)));
        let mut sigma = vec![f64::NAN; n];
        let mut best = f64::NEG_INFINITY;
        for (solved, &k) in order.iter().enumerate() {
            if proves_below(upper[k], best) {
                self.counts.skipped += n - solved;
                break;
            }
            let s = self.equilibrated(&samples[k].wrench)?;
            if s >= bound {
                return Ok(Some(Bounded::AtLeastBound));
            }
            sigma[k] = s;
            best = best.max(s);
        }
        let critical = sigma.iter().position(|&s| s == best).unwrap_or(0);
        if let Some(r) = record {
            *r = sigma;
        }
        Ok(Some(Bounded::Done(Quality::Holds {
            q: best,
            critical_index: critical,
            sigmas: None,
        })))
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
        if samples < SKIP_MIN_SAMPLES || !matches!(self.backend, Backend::Cone(_)) {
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
        let before = self.counts;
        match self.run(task, f64::INFINITY, Some(&mut sigmas), true)? {
            Bounded::Done(quality) => {
                sigmas.resize(task.samples().len(), f64::NAN);
                Ok(TaskScan {
                    quality,
                    sigmas,
                    solves: self.counts - before,
                })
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
            if let Some(out) = self.quality_from_bounds(samples, bound, record.as_deref_mut())? {
                return Ok(out);
            }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Point3, Vector3};

    /// Four contacts on a sphere of radius 20 mm, in force closure with μ = 0.3.
    fn tetrahedral_grasp() -> Vec<GraspContact> {
        let s = 20.0 / 3f64.sqrt();
        [
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ]
        .iter()
        .map(|d| {
            let p = Vector3::new(d[0], d[1], d[2]) * s;
            GraspContact::new(Point3::from(p), -p.normalize(), 0.3, 10.0).unwrap()
        })
        .collect()
    }

    /// The scan that skips on [`SigmaBound`] (the exact cone's path where its LP bounds are
    /// not available) finds the full scan's Q and critical sample, bit for bit, and skips.
    #[test]
    fn the_skipping_scan_on_sigma_bound_equals_the_full_scan() {
        let settings = QualitySettings {
            model: ContactModel::ExactCone,
            tangent_basis: TangentBasis::Centroid,
            record_sigmas: false,
            parallel: false,
        };
        let task = Task::from_formulas(
            "wave",
            [
                "0.8 * sin(2 * t)",
                "0.5 * cos(3 * t) - 0.2",
                "-1.2 + 0.3 * sin(t)",
                "6 * sin(1.5 * t)",
                "-4 * cos(t)",
                "2 * sin(4 * t + 1)",
            ],
            4.0,
            300,
        )
        .unwrap();
        let g = tetrahedral_grasp();
        let mut fast = GraspEvaluator::new(&g, &settings).unwrap();
        let sb = fast.sigma_bound().unwrap();
        assert!(sb.plus.iter().chain(&sb.minus).all(|c| c.is_finite()));
        let mut record = Vec::new();
        let Bounded::Done(Quality::Holds {
            q, critical_index, ..
        }) = fast
            .quality_skipping(task.samples(), &sb, f64::INFINITY, Some(&mut record))
            .unwrap()
        else {
            panic!("the grasp holds the task");
        };
        let mut full = GraspEvaluator::new(&g, &settings).unwrap();
        let Bounded::Done(Quality::Holds {
            q: q_full,
            critical_index: k_full,
            ..
        }) = full.run(&task, f64::INFINITY, None, false).unwrap()
        else {
            panic!("the grasp holds the task");
        };
        assert_eq!((q.to_bits(), critical_index), (q_full.to_bits(), k_full));
        let skipped = fast.solve_counts().skipped;
        assert!(skipped > 150, "only {skipped} of 300 samples skipped");
        assert_eq!(record.iter().filter(|s| s.is_nan()).count(), skipped);
    }
}

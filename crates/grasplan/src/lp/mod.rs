//! A small dense simplex for the σ_min linear programme (the "compact LP").
//!
//! This module knows only matrices: no contacts, no geometry. The contact and quality
//! modules turn a grasp into generator columns and call it.
//!
//! # The linear programme
//!
//! Given generator columns a_j ∈ R⁶ (j = 0..n), a partition of the columns into groups
//! g = 0..m (one group per contact), a weight c_j > 0 per column (the normal force that one
//! unit of λ_j puts on its contact, divided by that contact's bound f^U; with the paper's
//! edge scaling, eq. 26, every c_j = 1) and a right-hand side b ∈ R⁶ (b = −w_ext):
//!
//! ```text
//!   σ_min(b) = min σ   s.t.   Σ_j a_j λ_j = b,                      (6 equality rows)
//!                             Σ_{j ∈ g} c_j λ_j ≤ σ   for every g,  (m inequality rows)
//!                             λ ≥ 0.
//! ```
//!
//! This is eq. (22) of the paper with the linearised cones (26)–(28): σ is the largest
//! normalised normal force. σ ≥ 0 follows from the group rows. The programme has 6 + m
//! rows, not the (l + 1)^m − 1 constraints of the paper's dual (31).
//!
//! # Its dual, and why it is never unbounded
//!
//! ```text
//!   max bᵀz   s.t.   a_jᵀ z ≤ c_j v_{g(j)}  for every j,   Σ_g v_g ≤ 1,   v ≥ 0.
//! ```
//!
//! (At an optimum with σ > 0, Σ_g v_g = 1.) z = 0, v = 0 is dual feasible, so the primal is
//! either optimal or infeasible; it is infeasible exactly when b is not in the cone
//! spanned by the generators (Farkas: some z has a_jᵀz ≤ 0 for all j and bᵀz > 0), which
//! is the paper's "cannot be equilibrated" (Q = −1, eq. 25). Here that is the outcome
//! [`SigmaOutcome::Infeasible`], with [`SigmaSolver::infeasibility_certificate`] giving z.
//! With c_j = 1 and one group, the dual is the paper's (31) read as a cone over the
//! generators: z_k of (31) is our z, and the generators with a_jᵀz = c_j v_g are the
//! columns of the paper's P_k.
//!
//! # The algorithm: a dual simplex on a dense tableau
//!
//! The solver works in standard form with one slack s_g per group row, σ as a
//! non-negative variable (valid because σ ≥ 0 is implied) and one artificial variable per
//! equality row, fixed at zero (it may sit in the basis at value 0, must leave it when
//! non-zero, and never re-enters). It keeps the full tableau B⁻¹[A | I], so the
//! columns of the slacks and artificials hold B⁻¹ itself.
//!
//! - **Cold start** ([`SigmaSolver::solve_cold`]): no phase 1 and no big-M. The crash basis
//!   {artificials in the equality rows, σ in the first group row, slacks in the other
//!   group rows} is *dual feasible* for every b (the reduced costs are 1 for the columns
//!   of group 0 and for s_0, 0 elsewhere), so the dual simplex starts from it directly.
//! - **Warm start along a task** ([`SigmaSolver::solve_warm`]): b enters only the primal
//!   values x_B = B⁻¹b; the reduced costs do not depend on b, so the previous basis (optimal
//!   or a proof of infeasibility, both dual feasible) stays dual feasible. If
//!   B⁻¹b ≥ 0 it is optimal with **zero pivots**: this is the paper's Proposition 5 — the
//!   basic generators are the columns of P_k, B⁻¹ plays the role of P_k⁺ (with the group
//!   rows folded in, which is the paper's Q_k), and "P_k⁺ w_{k+1} not positive" is the sign
//!   check of x_B (the paper's w is our −b). Otherwise dual simplex pivots restore primal
//!   feasibility. A zero-pivot step costs one (6 + m) × 6 matrix–vector product and a sign
//!   check.
//! - **Infeasibility is exact**: when a primal-infeasible row has no eligible entering
//!   column, that row of B⁻¹ is a Farkas certificate and the outcome is
//!   [`SigmaOutcome::Infeasible`]. The verdict is only taken from a tableau freshly
//!   recomputed from the data (the solver refactorises first if it has pivoted since).
//! - **Refactorisation**: B⁻¹ (and so the tableau) is recomputed from the original data by
//!   Gauss–Jordan elimination with partial pivoting every
//!   [`SimplexSettings::refactor_period`] pivots, and whenever the residual
//!   ‖B x_B − b‖∞ of a solution exceeds [`SimplexSettings::residual_tol`] (relative to
//!   max(1, ‖x_B‖∞)).
//! - **Pricing and anti-cycling**: the leaving row maximises infeasibility² / ‖row of
//!   B⁻¹‖² (dual steepest edge with exact weights, read from the tableau); the entering
//!   column is the one of largest |pivot| among the tolerance-widened ratio ties (Harris);
//!   after [`SimplexSettings::bland_after_degenerate`] consecutive degenerate pivots the
//!   solver switches to Bland's rule (smallest index) for the rest of the solve. If a solve
//!   still exhausts [`SimplexSettings::max_iterations`] or meets a singular basis, it is
//!   restarted cold under Bland's rule, then reported as
//!   [`SigmaOutcome::IterationLimit`].
//!
//! # Scaling and tolerances
//!
//! Force rows are in N and moment rows in N·m or N·mm: a change of length unit multiplies
//! three rows by 1000. Before solving, the solver
//!
//! 1. divides each column by its weight c_j (so every group row has unit coefficients) and
//!    drops entries below [`SimplexSettings::drop_tol`] (1e-12) of their column's largest
//!    entry — rounding noise such as the moment r × f of a force whose line passes through
//!    the origin, which row scaling would otherwise amplify into a constraint;
//! 2. scales each equality row to unit max-norm, but by no more than
//!    1 / ([`SimplexSettings::row_scale_floor`] × largest row) (1e-6), and scales an
//!    all-zero row like the largest row;
//! 3. normalises b to unit max-norm after row scaling (σ_min is positively homogeneous).
//!
//! The tableau entries B⁻¹A and B⁻¹b are invariant under row scaling, so results in mm and
//! in m agree to rounding (tested to 1e-9 relative on 15,000 cases). Every tolerance in
//! [`SimplexSettings`] is dimensionless and applies to the scaled problem: primal and dual
//! feasibility 1e-11 (so σ is exact to about 1e-11 relative, and warm and cold starts
//! agree to about 1e-10: 1.8e-10 at worst on 105,000 random cases, `tests/lp_random.rs`),
//! pivots above 1e-9, residual 1e-10.
//!
//! # Conventions
//!
//! - λ_j ≥ 0 multiplies generator j; σ is in units of the weights (1 = some contact at
//!   its bound f^U when c_j = normal force / f^U).
//! - b is the wrench the contacts must produce, i.e. −w_ext; the paper's w is our −b.
//! - n = 0 (no generators, e.g. every contact removed) is a valid problem: σ = 0 for
//!   b = 0, infeasible otherwise. `num_groups = 0` is an error.
//! - Bad input (non-finite data, bad group index, non-positive weight, non-finite b,
//!   invalid settings) is an [`LpError`]; infeasibility and an exhausted iteration budget
//!   are outcomes ([`SigmaOutcome`]).
//!
//! # Example
//!
//! ```
//! use grasplan::lp::{SigmaOutcome, SigmaProblem, SigmaSolver, SimplexSettings, Wrench};
//! use nalgebra::Matrix6xX;
//!
//! // Two frictionless fingers pinching along x at x = ∓1: generators [±1, 0, 0, 0, 0, 0].
//! let columns = Matrix6xX::from_column_slice(&[
//!     1.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
//!     -1.0, 0.0, 0.0, 0.0, 0.0, 0.0,
//! ]);
//! let problem = SigmaProblem::with_unit_weights(columns, vec![0, 1], 2)?;
//! let mut solver = SigmaSolver::new(&problem, SimplexSettings::default())?;
//!
//! let b = Wrench::new(2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
//! assert_eq!(solver.solve_cold(&b)?, SigmaOutcome::Optimal { sigma: 2.0 });
//! // Along a task: warm starts; this one needs no pivot (Proposition 5).
//! let b = Wrench::new(2.5, 0.0, 0.0, 0.0, 0.0, 0.0);
//! assert_eq!(solver.solve_warm(&b)?, SigmaOutcome::Optimal { sigma: 2.5 });
//! assert!(solver.stats().warm_zero_pivot);
//! // A sideways force cannot be equilibrated.
//! let b = Wrench::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
//! assert_eq!(solver.solve_warm(&b)?, SigmaOutcome::Infeasible);
//! # Ok::<(), grasplan::lp::LpError>(())
//! ```
//!
//! # The reference
//!
//! [`reference::sigma_min_clarabel`] solves the same LP with the interior-point solver
//! clarabel. It is the slow cross-check used by the tests of this and other modules.

mod error;
mod problem;
pub mod reference;
mod settings;
mod solver;

pub use error::LpError;
pub use problem::SigmaProblem;
pub use settings::SimplexSettings;
pub use solver::{SigmaDual, SigmaOutcome, SigmaSolver, SolveStats};

/// σ_min(b) for one right-hand side with default settings: a cold start in a fresh
/// workspace. For many right-hand sides keep a [`SigmaSolver`] and use
/// [`SigmaSolver::solve_warm`].
pub fn sigma_min(problem: &SigmaProblem, b: &Wrench) -> Result<SigmaOutcome, LpError> {
    SigmaSolver::new(problem, SimplexSettings::default())?.solve_cold(b)
}

/// The dimension of a wrench: force (3) then moment (3).
pub const WRENCH_DIM: usize = 6;

/// A wrench or right-hand side: `[f; m]`, force first, moment about the object's origin.
pub type Wrench = nalgebra::Vector6<f64>;

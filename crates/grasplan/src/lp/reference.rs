//! The slow cross-check: the same σ_min LP solved by the interior-point solver clarabel.
//!
//! Use it in tests, never on a hot path (≈ 50–200 µs per solve in release, and it
//! allocates). Variables x = [λ (n); σ]; constraints, in clarabel's `Ax + s = b, s ∈ K`:
//! the 6 equality rows in a `ZeroConeT(6)`, then `Σ_{j∈g} c_j λ_j − σ ≤ 0` (m rows) and
//! `−λ ≤ 0` (n rows) in one `NonnegativeConeT(m + n)`; objective σ.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::{SigmaProblem, Wrench, WRENCH_DIM};

/// How clarabel ended, reduced to what the σ_min tests need.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceStatus {
    /// `Solved`.
    Optimal,
    /// `PrimalInfeasible`: b is not in the cone.
    Infeasible,
    /// Anything else (`AlmostSolved`, `AlmostPrimalInfeasible`, iteration limits,
    /// numerical errors): decide by a certificate instead.
    Inaccurate,
}

/// clarabel's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceSolution {
    /// The reduced status.
    pub status: ReferenceStatus,
    /// clarabel's own status.
    pub raw_status: SolverStatus,
    /// σ (meaningful when `status` is `Optimal`, approximate when `Inaccurate`).
    pub sigma: f64,
    /// λ (same caveat).
    pub lambda: Vec<f64>,
}

/// Solves min σ s.t. Σ a_j λ_j = b, Σ_{j∈g} c_j λ_j ≤ σ, λ ≥ 0 with clarabel (tolerances
/// tightened to 1e-10; rows equilibrated and b normalised, σ and λ scaled back). The slow
/// reference for [`SigmaSolver`](super::SigmaSolver).
pub fn sigma_min_clarabel(problem: &SigmaProblem, b: &Wrench) -> ReferenceSolution {
    let n = problem.num_columns();
    let m = problem.num_groups();
    let cols = problem.columns();
    let groups = problem.groups();
    let weights = problem.weights();
    let nvar = n + 1;
    let ncon = WRENCH_DIM + m + n;

    // Row equilibration of the equality rows (unit max-norm, a zero row scaled like the
    // largest, tiny rows floored at 1e-6 of the largest) and b normalised: clarabel's
    // absolute tolerances then mean the same for every unit and scale.
    let mut row_max = [0.0f64; WRENCH_DIM];
    for j in 0..n {
        for (i, rm) in row_max.iter_mut().enumerate() {
            *rm = rm.max((cols[(i, j)] / weights[j]).abs());
        }
    }
    let largest = row_max.iter().fold(0.0f64, |a, &v| a.max(v));
    let row_scale = row_max.map(|rm| {
        let rm = if rm > 0.0 {
            rm.max(1e-6 * largest)
        } else {
            largest
        };
        if rm > 0.0 {
            1.0 / rm
        } else {
            1.0
        }
    });
    // Column-major sparse A.
    let mut colptr = Vec::with_capacity(nvar + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for j in 0..n {
        for i in 0..WRENCH_DIM {
            let v = cols[(i, j)] * row_scale[i];
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        rowval.push(WRENCH_DIM + groups[j]);
        nzval.push(weights[j]);
        rowval.push(WRENCH_DIM + m + j);
        nzval.push(-1.0);
        colptr.push(rowval.len());
    }
    for g in 0..m {
        rowval.push(WRENCH_DIM + g);
        nzval.push(-1.0);
    }
    colptr.push(rowval.len());
    let a = CscMatrix::new(ncon, nvar, colptr, rowval, nzval);
    let p = CscMatrix::<f64>::zeros((nvar, nvar));
    let mut q = vec![0.0; nvar];
    q[n] = 1.0;
    // σ_min is positively homogeneous in b: solve for the scaled b over its max-norm.
    let scaled_b: [f64; WRENCH_DIM] = std::array::from_fn(|i| b[i] * row_scale[i]);
    let b_norm = scaled_b.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let b_norm = if b_norm > 0.0 { b_norm } else { 1.0 };
    let mut rhs = vec![0.0; ncon];
    for i in 0..WRENCH_DIM {
        rhs[i] = scaled_b[i] / b_norm;
    }
    let cones = [
        SupportedConeT::ZeroConeT(WRENCH_DIM),
        SupportedConeT::NonnegativeConeT(m + n),
    ];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .build()
        .expect("fixed clarabel settings are valid");
    let mut solver = match DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings) {
        Ok(s) => s,
        Err(_) => {
            return ReferenceSolution {
                status: ReferenceStatus::Inaccurate,
                raw_status: SolverStatus::NumericalError,
                sigma: f64::NAN,
                lambda: vec![f64::NAN; n],
            }
        }
    };
    solver.solve();
    let sol = &solver.solution;
    let status = match sol.status {
        SolverStatus::Solved => ReferenceStatus::Optimal,
        SolverStatus::PrimalInfeasible => ReferenceStatus::Infeasible,
        _ => ReferenceStatus::Inaccurate,
    };
    ReferenceSolution {
        status,
        raw_status: sol.status,
        sigma: sol.x[n] * b_norm,
        lambda: sol.x[..n].iter().map(|v| v * b_norm).collect(),
    }
}

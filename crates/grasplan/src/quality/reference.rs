//! Interior-point (clarabel) formulations of σ_min: the exact friction cone (SOCP), a
//! reference for the linearised LP, and the paper's dual (31) over the Minkowski sum.
//!
//! All take b = −w_ext, the wrench the contacts must apply.

use super::{QualityError, SigmaMin};
use crate::contact::{ContactFrame, GraspContact, Wrench, WrenchGenerators};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT::{NonnegativeConeT, SecondOrderConeT, ZeroConeT},
};
use nalgebra::DMatrix;

/// Interior-point tolerances used for every clarabel solve here: tighter than clarabel's
/// defaults (1e-8) so that the references can check the simplex to ~1e-9.
pub const CLARABEL_TOLERANCE: f64 = 1e-11;

fn settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(CLARABEL_TOLERANCE)
        .tol_gap_rel(CLARABEL_TOLERANCE)
        .tol_feas(CLARABEL_TOLERANCE)
        .tol_ktratio(1e-8)
        .max_iter(400)
        .build()
        .expect("static clarabel settings are valid")
}

fn csc(m: &DMatrix<f64>) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(m.ncols() + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for c in 0..m.ncols() {
        for r in 0..m.nrows() {
            let v = m[(r, c)];
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(m.nrows(), m.ncols(), colptr, rowval, nzval)
}

fn run(
    n: usize,
    q: &[f64],
    a: &DMatrix<f64>,
    rhs: &[f64],
    cones: &[clarabel::solver::SupportedConeT<f64>],
) -> Result<(SolverStatus, Vec<f64>, f64), QualityError> {
    let p = CscMatrix::new(n, n, vec![0; n + 1], vec![], vec![]);
    let mut solver = DefaultSolver::new(&p, q, &csc(a), rhs, cones, settings())
        .map_err(|e| QualityError::Solver(format!("clarabel setup: {e}")))?;
    solver.solve();
    Ok((
        solver.solution.status,
        solver.solution.x.clone(),
        solver.solution.obj_val,
    ))
}

fn outcome(status: SolverStatus, sigma: f64) -> Result<SigmaMin, QualityError> {
    match status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(SigmaMin::Equilibrated {
            sigma: sigma.max(0.0),
        }),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Ok(SigmaMin::CannotEquilibrate)
        }
        s => Err(QualityError::Solver(format!("clarabel ended with {s:?}"))),
    }
}

/// σ_min(b) with the exact Coulomb cones: min σ s.t. Σ_i G_i f_i = b,
/// ‖(f_io, f_it)‖ ≤ μ_i f_in, 0 ≤ f_in ≤ σ f_i^U.
pub fn sigma_min_exact_cone(
    contacts: &[GraspContact],
    frames: &[ContactFrame],
    b: &Wrench,
) -> Result<SigmaMin, QualityError> {
    let m = contacts.len();
    let n = 3 * m + 1;
    let rows = 6 + 3 * m + 2 * m;
    let mut a = DMatrix::zeros(rows, n);
    let mut rhs = vec![0.0; rows];
    rhs[..6].copy_from_slice(b.as_slice());
    for (i, (c, fr)) in contacts.iter().zip(frames).enumerate() {
        let g = crate::contact::grasp_matrix(&c.position.coords, fr);
        a.view_mut((0, 3 * i), (6, 3)).copy_from(&g);
        // SOC: s = (μ f_n, f_o, f_t)
        let r = 6 + 3 * i;
        a[(r, 3 * i)] = -c.mu;
        a[(r + 1, 3 * i + 1)] = -1.0;
        a[(r + 2, 3 * i + 2)] = -1.0;
        // s = σ − f_n/f^U ≥ 0 and s = f_n ≥ 0
        let r = 6 + 3 * m + 2 * i;
        a[(r, 3 * i)] = 1.0 / c.f_max;
        a[(r, n - 1)] = -1.0;
        a[(r + 1, 3 * i)] = -1.0;
    }
    let mut cones = vec![ZeroConeT(6)];
    cones.extend((0..m).map(|_| SecondOrderConeT(3)));
    cones.push(NonnegativeConeT(2 * m));
    let mut q = vec![0.0; n];
    q[n - 1] = 1.0;
    let (status, x, _) = run(n, &q, &a, &rhs, &cones)?;
    outcome(status, x.get(n - 1).copied().unwrap_or(0.0))
}

/// σ_min(b) of the compact LP (the one the simplex solves) by clarabel:
/// min σ s.t. Σ_j λ_j a_j = b, Σ_{j∈i} c_j λ_j ≤ σ, λ ≥ 0.
pub fn sigma_min_lp(gen: &WrenchGenerators, b: &Wrench) -> Result<SigmaMin, QualityError> {
    let k = gen.columns.ncols();
    let n = k + 1;
    let m = gen.contacts;
    let rows = 6 + m + k;
    let mut a = DMatrix::zeros(rows, n);
    let mut rhs = vec![0.0; rows];
    rhs[..6].copy_from_slice(b.as_slice());
    a.view_mut((0, 0), (6, k)).copy_from(&gen.columns);
    for j in 0..k {
        a[(6 + gen.group[j], j)] = gen.weight[j];
        a[(6 + m + j, j)] = -1.0;
    }
    for g in 0..m {
        a[(6 + g, n - 1)] = -1.0;
    }
    let cones = [ZeroConeT(6), NonnegativeConeT(m + k)];
    let mut q = vec![0.0; n];
    q[n - 1] = 1.0;
    let (status, x, _) = run(n, &q, &a, &rhs, &cones)?;
    outcome(status, x.get(n - 1).copied().unwrap_or(0.0))
}

/// The points w_j of the Minkowski sum W = (Σ_i W_i) \ {0}, W_i = {0} ∪ {a_{i,h}} (eq. 30):
/// (l+1)^m − 1 points for m contacts of l generators each. Only for small grasps.
pub fn minkowski_points(gen: &WrenchGenerators) -> Vec<Wrench> {
    let mut points = vec![Wrench::zeros()];
    for g in 0..gen.contacts {
        let cols: Vec<Wrench> = (0..gen.columns.ncols())
            .filter(|&j| gen.group[j] == g)
            .map(|j| Wrench::from_iterator(gen.columns.column(j).iter().copied()) / gen.weight[j])
            .collect();
        let mut next = Vec::with_capacity(points.len() * (cols.len() + 1));
        for p in &points {
            next.push(*p);
            for c in &cols {
                next.push(p + c);
            }
        }
        points = next;
    }
    points.remove(0);
    points
}

/// σ_min by the paper's dual (31): maximise bᵀz = −w_extᵀz s.t. zᵀw_j ≤ 1 for every
/// Minkowski-sum point w_j ([`minkowski_points`]); z ∈ R⁶. An unbounded dual means b cannot
/// be equilibrated.
pub fn sigma_min_dual31(gen: &WrenchGenerators, b: &Wrench) -> Result<SigmaMin, QualityError> {
    let pts = minkowski_points(gen);
    let mut a = DMatrix::zeros(pts.len(), 6);
    for (r, p) in pts.iter().enumerate() {
        a.row_mut(r).copy_from(&p.transpose());
    }
    let rhs = vec![1.0; pts.len()];
    let q: Vec<f64> = b.iter().map(|v| -v).collect();
    let (status, _, obj) = run(6, &q, &a, &rhs, &[NonnegativeConeT(pts.len())])?;
    match status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(SigmaMin::Equilibrated {
            sigma: (-obj).max(0.0),
        }),
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
            Ok(SigmaMin::CannotEquilibrate)
        }
        s => Err(QualityError::Solver(format!("clarabel ended with {s:?}"))),
    }
}

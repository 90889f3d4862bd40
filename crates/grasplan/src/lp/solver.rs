//! The dual simplex workspace.
//!
//! Internal column layout of the standard form (rows: 6 equality rows, then m group rows):
//!
//! | columns            | variable            | column of A                      |
//! |--------------------|---------------------|----------------------------------|
//! | 0..n               | μ_j = c_j λ_j       | [D a_j / c_j ; e_{g(j)}]          |
//! | n                  | σ                   | [0 ; −1]                         |
//! | n+1 .. n+1+m       | slack s_g           | [0 ; e_g]                        |
//! | n+1+m .. n+7+m     | artificial (fixed 0)| [e_i ; 0]                        |
//!
//! where D is the diagonal row scaling. The last 6 + m columns form the identity, so their
//! tableau columns are B⁻¹.

use super::{LpError, SigmaProblem, SimplexSettings, Wrench, WRENCH_DIM};

/// Marks a non-basic column in `pos`.
const NONBASIC: usize = usize::MAX;
/// Pivots smaller than this (relative to the largest entry of their column of B) make
/// Gauss–Jordan declare the basis singular. A numerical guard, not a modelling tolerance.
const SINGULAR_PIVOT: f64 = 1e-13;

/// The outcome of one solve. `Infeasible` is the paper's Q = −1 (eq. 25) for this wrench.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SigmaOutcome {
    /// b is in the cone of the generators; `sigma` is σ_min(b) ≥ 0 in the units of the
    /// weights (1 = every contact at its bound). λ: [`SigmaSolver::lambda`].
    Optimal {
        /// σ_min(b).
        sigma: f64,
    },
    /// b is not in the cone of the generators: the wrench cannot be equilibrated. A
    /// Farkas certificate: [`SigmaSolver::infeasibility_certificate`].
    Infeasible,
    /// The iteration limit was reached even after a cold restart under Bland's rule.
    /// Not expected for well-scaled data; reported rather than guessed.
    IterationLimit,
}

impl SigmaOutcome {
    /// σ_min if optimal.
    pub fn sigma(&self) -> Option<f64> {
        match *self {
            SigmaOutcome::Optimal { sigma } => Some(sigma),
            _ => None,
        }
    }
    /// True for [`SigmaOutcome::Infeasible`].
    pub fn is_infeasible(&self) -> bool {
        matches!(self, SigmaOutcome::Infeasible)
    }
}

/// Statistics of the last solve.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolveStats {
    /// Dual simplex pivots in this solve.
    pub pivots: usize,
    /// Of those, pivots made under Bland's rule.
    pub bland_pivots: usize,
    /// Refactorisations of the basis inverse in this solve (periodic, residual-triggered
    /// or after loading a basis).
    pub refactorisations: usize,
    /// The solve started from the previous basis.
    pub warm_start: bool,
    /// A warm start that needed no pivot (Proposition 5 applied).
    pub warm_zero_pivot: bool,
    /// The solve fell back to a cold start (singular basis or iteration limit).
    pub restarted: bool,
    /// Residual ‖B x_B − b‖∞ of the final basis on the scaled problem, computed when an
    /// optimal solve pivoted (`None` otherwise: a zero-pivot step reuses a basis checked
    /// when it was reached, and an infeasible outcome has no solution to check).
    pub residual: Option<f64>,
}

/// An optimal dual solution, in the caller's units: bᵀz = σ_min,
/// a_jᵀz ≤ c_j v_{g(j)} for every j, v ≥ 0, Σ v ≤ 1 (within the tolerances).
#[derive(Debug, Clone, PartialEq)]
pub struct SigmaDual {
    /// The wrench-space multiplier z (the paper's z_k of (31) when every c_j = 1).
    pub z: Wrench,
    /// One multiplier per group.
    pub v: Vec<f64>,
}

/// Workspace of the dual simplex for one [`SigmaProblem`]: scaled data, basis and dense
/// tableau. Create once per problem (or reuse with [`SigmaSolver::set_problem`]); solves
/// do not allocate. Not shared between threads: make one per thread.
#[derive(Debug, Clone)]
pub struct SigmaSolver {
    settings: SimplexSettings,
    /// Generator count n.
    n: usize,
    /// Group count m.
    m: usize,
    /// Rows 6 + m.
    rows: usize,
    /// Columns n + 1 + m + 6.
    cols: usize,
    /// Scaled generator columns D a_j / c_j.
    a: Vec<[f64; WRENCH_DIM]>,
    /// The same matrix by rows: `a_rows[i * n + j]` = `a[j][i]` (for loops over columns).
    a_rows: Vec<f64>,
    group: Vec<usize>,
    weight: Vec<f64>,
    /// Row scaling D.
    row_scale: [f64; WRENCH_DIM],
    /// Scaled, normalised right-hand side of the current solve, and the normalising factor.
    b: [f64; WRENCH_DIM],
    b_norm: f64,
    /// Tableau B⁻¹A, row-major rows × cols.
    t: Vec<f64>,
    /// Primal basic values B⁻¹b.
    beta: Vec<f64>,
    /// Column basic in each row.
    basis: Vec<usize>,
    /// Row of each basic column, `NONBASIC` otherwise.
    pos: Vec<usize>,
    /// Scratch: a pivot row; the basis matrix and its inverse for refactorisation.
    scratch_row: Vec<f64>,
    /// Scratch: reduced costs of one iteration.
    scratch_d: Vec<f64>,
    bmat: Vec<f64>,
    binv: Vec<f64>,
    /// A usable (dual feasible) basis is loaded.
    has_basis: bool,
    pivots_since_refactor: usize,
    last: Last,
    stats: SolveStats,
}

/// What the last solve ended with.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Last {
    None,
    Optimal,
    /// Infeasible, proved by this tableau row with this sign (+1: x_r > 0 on an artificial,
    /// −1: x_r < 0).
    Infeasible {
        row: usize,
        sign: f64,
    },
    IterationLimit,
}

/// What one run of the dual simplex loop ended with.
enum Run {
    Optimal,
    Infeasible { row: usize, sign: f64 },
    IterationLimit,
    Singular,
}

impl SigmaSolver {
    /// Builds the workspace for `problem`. Errors only on invalid `settings`.
    pub fn new(problem: &SigmaProblem, settings: SimplexSettings) -> Result<Self, LpError> {
        settings.validate()?;
        let mut solver = Self {
            settings,
            n: 0,
            m: 0,
            rows: 0,
            cols: 0,
            a: Vec::new(),
            a_rows: Vec::new(),
            group: Vec::new(),
            weight: Vec::new(),
            row_scale: [1.0; WRENCH_DIM],
            b: [0.0; WRENCH_DIM],
            b_norm: 0.0,
            t: Vec::new(),
            beta: Vec::new(),
            basis: Vec::new(),
            pos: Vec::new(),
            scratch_row: Vec::new(),
            scratch_d: Vec::new(),
            bmat: Vec::new(),
            binv: Vec::new(),
            has_basis: false,
            pivots_since_refactor: 0,
            last: Last::None,
            stats: SolveStats::default(),
        };
        solver.set_problem(problem);
        Ok(solver)
    }

    /// Replaces the problem, reusing the buffers (no allocation when the new problem is
    /// not larger). The next solve is a cold start.
    pub fn set_problem(&mut self, problem: &SigmaProblem) {
        let n = problem.num_columns();
        let m = problem.num_groups();
        self.n = n;
        self.m = m;
        self.rows = WRENCH_DIM + m;
        self.cols = n + 1 + m + WRENCH_DIM;
        let columns = problem.columns();
        let weights = problem.weights();

        // Columns A·diag(1/c), with rounding noise dropped.
        self.a.clear();
        self.a.extend((0..n).map(|j| {
            let mut col = [0.0; WRENCH_DIM];
            for (i, c) in col.iter_mut().enumerate() {
                *c = columns[(i, j)] / weights[j];
            }
            let cmax = col.iter().fold(0.0f64, |a, &v| a.max(v.abs()));
            for c in &mut col {
                if c.abs() <= self.settings.drop_tol * cmax {
                    *c = 0.0;
                }
            }
            col
        }));
        // Row scaling: unit max-norm of each row, down to a floor.
        let mut row_max = [0.0f64; WRENCH_DIM];
        for col in &self.a {
            for (rm, v) in row_max.iter_mut().zip(col) {
                *rm = rm.max(v.abs());
            }
        }
        // Rows far below the largest are not amplified beyond the floor; a zero row is
        // scaled like the largest row, so that b's entry there is judged against the
        // other rows (not blown up, not shrunk).
        let largest = row_max.iter().fold(0.0f64, |a, &v| a.max(v));
        let floor = self.settings.row_scale_floor * largest;
        for (scale, rm) in self.row_scale.iter_mut().zip(row_max) {
            let rm = if rm > 0.0 { rm.max(floor) } else { largest };
            *scale = if rm > 0.0 { 1.0 / rm } else { 1.0 };
        }
        for col in &mut self.a {
            for (c, d) in col.iter_mut().zip(self.row_scale) {
                *c *= d;
            }
        }
        self.a_rows.clear();
        self.a_rows
            .extend((0..WRENCH_DIM).flat_map(|i| self.a.iter().map(move |col| col[i])));
        self.group.clear();
        self.group.extend_from_slice(problem.groups());
        self.weight.clear();
        self.weight.extend_from_slice(weights);

        let (rows, cols) = (self.rows, self.cols);
        resize(&mut self.t, rows * cols);
        resize(&mut self.beta, rows);
        self.basis.clear();
        self.basis.resize(rows, 0);
        self.pos.clear();
        self.pos.resize(cols, NONBASIC);
        resize(&mut self.scratch_row, cols);
        resize(&mut self.scratch_d, cols);
        resize(&mut self.bmat, rows * rows);
        resize(&mut self.binv, rows * rows);
        self.has_basis = false;
        self.pivots_since_refactor = 0;
        self.last = Last::None;
        self.stats = SolveStats::default();
    }

    /// The settings in use.
    pub fn settings(&self) -> &SimplexSettings {
        &self.settings
    }

    /// Solves from the crash basis, ignoring any previous basis.
    pub fn solve_cold(&mut self, b: &Wrench) -> Result<SigmaOutcome, LpError> {
        self.load_rhs(b)?;
        self.stats = SolveStats::default();
        self.load_crash_basis();
        Ok(self.run_and_finish())
    }

    /// Solves from the basis left by the previous solve (a cold start if there is none).
    /// When that basis is still primal feasible for `b` the answer needs no pivot
    /// (Proposition 5); otherwise dual simplex pivots follow.
    pub fn solve_warm(&mut self, b: &Wrench) -> Result<SigmaOutcome, LpError> {
        if !self.has_basis {
            return self.solve_cold(b);
        }
        self.load_rhs(b)?;
        self.stats = SolveStats {
            warm_start: true,
            ..SolveStats::default()
        };
        // Proposition 5: if the previous basis is primal feasible for b it is optimal.
        if self.compute_beta_feasible() {
            self.stats.warm_zero_pivot = true;
            self.last = Last::Optimal;
            return Ok(SigmaOutcome::Optimal {
                sigma: self.sigma_value(),
            });
        }
        Ok(self.run_and_finish())
    }

    /// Statistics of the last solve.
    pub fn stats(&self) -> &SolveStats {
        &self.stats
    }

    /// σ_min of the last solve if it was optimal.
    pub fn sigma(&self) -> Option<f64> {
        match self.last {
            Last::Optimal => Some(self.sigma_value()),
            _ => None,
        }
    }

    /// Writes λ of the last optimal solve into `out` (length n; entries within the primal
    /// tolerance of 0 below are reported as 0). Returns false, leaving `out` untouched, if
    /// the last solve was not optimal.
    ///
    /// # Panics
    /// If `out.len()` is not the number of columns n.
    pub fn lambda_into(&self, out: &mut [f64]) -> bool {
        assert_eq!(out.len(), self.n, "lambda_into: output length must be n");
        if self.last != Last::Optimal {
            return false;
        }
        for (j, o) in out.iter_mut().enumerate() {
            let r = self.pos[j];
            *o = if r == NONBASIC {
                0.0
            } else {
                self.beta[r].max(0.0) * self.b_norm / self.weight[j]
            };
        }
        true
    }

    /// λ of the last optimal solve (allocates; see [`SigmaSolver::lambda_into`]).
    pub fn lambda(&self) -> Option<Vec<f64>> {
        let mut out = vec![0.0; self.n];
        self.lambda_into(&mut out).then_some(out)
    }

    /// The optimal dual of the last solve, in the caller's units (see [`SigmaDual`]).
    pub fn dual(&self) -> Option<SigmaDual> {
        if self.last != Last::Optimal {
            return None;
        }
        let mut z = Wrench::zeros();
        let mut v = vec![0.0; self.m];
        let rs = self.pos[self.sigma_col()];
        if rs != NONBASIC {
            let row = &self.t[rs * self.cols..(rs + 1) * self.cols];
            for i in 0..WRENCH_DIM {
                z[i] = row[self.art_col(i)] * self.row_scale[i];
            }
            for (g, vg) in v.iter_mut().enumerate() {
                *vg = -row[self.slack_col(g)];
            }
        }
        Some(SigmaDual { z, v })
    }

    /// After an [`SigmaOutcome::Infeasible`] solve: a unit z with a_jᵀz ≤ 0 for every
    /// generator and bᵀz > 0 (within the tolerances), proving b is not in their cone.
    pub fn infeasibility_certificate(&self) -> Option<Wrench> {
        let Last::Infeasible { row, sign } = self.last else {
            return None;
        };
        // u = −sign · (row of B⁻¹) has uᵀA_j ≥ 0 and uᵀb < 0; z = −D u_eq.
        let t = &self.t[row * self.cols..(row + 1) * self.cols];
        let mut z = Wrench::zeros();
        for i in 0..WRENCH_DIM {
            z[i] = sign * t[self.art_col(i)] * self.row_scale[i];
        }
        let norm = z.norm();
        if norm > 0.0 {
            z /= norm;
        }
        Some(z)
    }

    // ----- internals -------------------------------------------------------------------

    #[inline]
    fn sigma_col(&self) -> usize {
        self.n
    }
    #[inline]
    fn slack_col(&self, g: usize) -> usize {
        self.n + 1 + g
    }
    #[inline]
    fn art_col(&self, i: usize) -> usize {
        self.n + 1 + self.m + i
    }
    #[inline]
    fn is_art(&self, j: usize) -> bool {
        j >= self.n + 1 + self.m
    }

    fn sigma_value(&self) -> f64 {
        let r = self.pos[self.sigma_col()];
        if r == NONBASIC {
            0.0
        } else {
            self.beta[r].max(0.0) * self.b_norm
        }
    }

    /// Validates, scales and normalises b.
    #[inline]
    fn load_rhs(&mut self, b: &Wrench) -> Result<(), LpError> {
        let mut norm = 0.0f64;
        for i in 0..WRENCH_DIM {
            let value = b[i];
            if !value.is_finite() {
                return Err(LpError::NonFiniteRhs { row: i, value });
            }
            self.b[i] = value * self.row_scale[i];
            norm = norm.max(self.b[i].abs());
        }
        if norm > 0.0 {
            let inv = 1.0 / norm;
            for v in &mut self.b {
                *v *= inv;
            }
            self.b_norm = norm;
        } else {
            self.b_norm = 1.0;
        }
        Ok(())
    }

    /// β = B⁻¹ [b; 0], read from the artificial columns of the tableau.
    #[inline]
    fn compute_beta(&mut self) {
        let cols = self.cols;
        let b = self.b;
        // The artificial columns are the last six of each row.
        for (beta, row) in self.beta.iter_mut().zip(self.t.chunks_exact(cols)) {
            let art: &[f64; WRENCH_DIM] = row[cols - WRENCH_DIM..].try_into().unwrap();
            *beta = dot6(art, &b);
        }
    }

    /// [`Self::compute_beta`], returning whether the basis is primal feasible.
    #[inline]
    fn compute_beta_feasible(&mut self) -> bool {
        let cols = self.cols;
        let b = self.b;
        let art0 = self.art_col(0);
        let tol = self.settings.primal_feasibility_tol;
        let mut feasible = true;
        for ((beta, row), &j) in self
            .beta
            .iter_mut()
            .zip(self.t.chunks_exact(cols))
            .zip(&self.basis)
        {
            let art: &[f64; WRENCH_DIM] = row[cols - WRENCH_DIM..].try_into().unwrap();
            let x = dot6(art, &b);
            *beta = x;
            let infeas = if j >= art0 { x.abs() } else { -x };
            feasible &= infeas <= tol;
        }
        feasible
    }

    /// Entry (i, j) of the (scaled) standard-form constraint matrix.
    #[inline]
    fn a_entry(&self, i: usize, j: usize) -> f64 {
        let n = self.n;
        if j < n {
            if i < WRENCH_DIM {
                self.a[j][i]
            } else if self.group[j] == i - WRENCH_DIM {
                1.0
            } else {
                0.0
            }
        } else if j == n {
            if i < WRENCH_DIM {
                0.0
            } else {
                -1.0
            }
        } else {
            let k = j - n - 1; // index into the identity block: slacks then artificials
            let row = if k < self.m {
                WRENCH_DIM + k
            } else {
                k - self.m
            };
            if i == row {
                1.0
            } else {
                0.0
            }
        }
    }

    /// The crash basis: artificials in the equality rows, σ in group row 0, slacks in the
    /// other group rows. Dual feasible for every b; its tableau is written directly.
    fn load_crash_basis(&mut self) {
        let (rows, cols) = (self.rows, self.cols);
        self.pos.fill(NONBASIC);
        for i in 0..WRENCH_DIM {
            let j = self.art_col(i);
            self.basis[i] = j;
            self.pos[j] = i;
        }
        let sc = self.sigma_col();
        self.basis[WRENCH_DIM] = sc;
        self.pos[sc] = WRENCH_DIM;
        for g in 1..self.m {
            let j = self.slack_col(g);
            self.basis[WRENCH_DIM + g] = j;
            self.pos[j] = WRENCH_DIM + g;
        }
        // Tableau = B⁻¹A with B⁻¹ of the group block: σ = −y_0, s_g = y_g − y_0.
        let (n, m) = (self.n, self.m);
        self.t[..rows * cols].fill(0.0);
        for i in 0..WRENCH_DIM {
            let row = &mut self.t[i * cols..(i + 1) * cols];
            for (j, a) in self.a.iter().enumerate() {
                row[j] = a[i];
            }
            row[n + 1 + m + i] = 1.0;
        }
        for g in 0..m {
            let row = &mut self.t[(WRENCH_DIM + g) * cols..(WRENCH_DIM + g + 1) * cols];
            if g == 0 {
                // σ's row: −(row of group 0).
                for (j, &gj) in self.group.iter().enumerate() {
                    if gj == 0 {
                        row[j] = -1.0;
                    }
                }
                row[n] = 1.0;
                row[n + 1] = -1.0;
            } else {
                for (j, &gj) in self.group.iter().enumerate() {
                    if gj == g {
                        row[j] = 1.0;
                    } else if gj == 0 {
                        row[j] = -1.0;
                    }
                }
                row[n + 1] = -1.0;
                row[n + 1 + g] = 1.0;
            }
        }
        self.compute_beta();
        self.has_basis = true;
        self.pivots_since_refactor = 0;
    }

    /// Recomputes B⁻¹, the tableau and β from the original (scaled) data. Returns false if
    /// the basis is numerically singular.
    fn refactor(&mut self) -> bool {
        let r = self.rows;
        self.stats.refactorisations += 1;
        self.pivots_since_refactor = 0;
        // B column by column (see the layout table at the top), and I.
        let (n, m) = (self.n, self.m);
        self.bmat[..r * r].fill(0.0);
        self.binv[..r * r].fill(0.0);
        for (k, &j) in self.basis.iter().enumerate() {
            self.binv[k * r + k] = 1.0;
            if j < n {
                for (i, &v) in self.a[j].iter().enumerate() {
                    self.bmat[i * r + k] = v;
                }
                self.bmat[(WRENCH_DIM + self.group[j]) * r + k] = 1.0;
            } else if j == n {
                for i in WRENCH_DIM..r {
                    self.bmat[i * r + k] = -1.0;
                }
            } else if j < n + 1 + m {
                self.bmat[(WRENCH_DIM + j - n - 1) * r + k] = 1.0;
            } else {
                self.bmat[(j - n - 1 - m) * r + k] = 1.0;
            }
        }
        debug_assert!((0..r * r).all(|e| self.bmat[e] == self.a_entry(e / r, self.basis[e % r])));
        // Gauss–Jordan with partial pivoting on [B | I].
        let (bm, bi) = (&mut self.bmat, &mut self.binv);
        for c in 0..r {
            let mut best = c;
            let mut best_abs = bm[c * r + c].abs();
            let mut col_max = best_abs;
            for i in c + 1..r {
                let v = bm[i * r + c].abs();
                col_max = col_max.max(v);
                if v > best_abs {
                    best = i;
                    best_abs = v;
                }
            }
            if best_abs <= SINGULAR_PIVOT * col_max.max(1.0) {
                return false;
            }
            if best != c {
                for k in 0..r {
                    bm.swap(c * r + k, best * r + k);
                    bi.swap(c * r + k, best * r + k);
                }
            }
            // Columns of B left of c are eliminated and never read again: skip them.
            let inv = 1.0 / bm[c * r + c];
            for k in c..r {
                bm[c * r + k] *= inv;
            }
            for k in 0..r {
                bi[c * r + k] *= inv;
            }
            for i in 0..r {
                if i == c {
                    continue;
                }
                let f = bm[i * r + c];
                if f != 0.0 {
                    for k in c..r {
                        bm[i * r + k] -= f * bm[c * r + k];
                    }
                    for k in 0..r {
                        bi[i * r + k] -= f * bi[c * r + k];
                    }
                }
            }
        }
        // Tableau = B⁻¹ A.
        let cols = self.cols;
        for i in 0..r {
            let brow = &self.binv[i * r..(i + 1) * r];
            let trow = &mut self.t[i * cols..(i + 1) * cols];
            // trow_j = brow_{g(j)} + Σ_k brow_k a_kj, summed in k order, column-vectorised.
            for (tj, &g) in trow[..n].iter_mut().zip(&self.group) {
                *tj = brow[WRENCH_DIM + g];
            }
            for (k, &bk) in brow[..WRENCH_DIM].iter().enumerate() {
                let a_row = &self.a_rows[k * n..(k + 1) * n];
                for (tj, a) in trow[..n].iter_mut().zip(a_row) {
                    *tj += bk * a;
                }
            }
            let mut sum_groups = 0.0;
            for g in 0..m {
                sum_groups += brow[WRENCH_DIM + g];
                trow[n + 1 + g] = brow[WRENCH_DIM + g];
            }
            trow[n] = -sum_groups;
            for k in 0..WRENCH_DIM {
                trow[n + 1 + m + k] = brow[k];
            }
        }
        // Exact unit columns for the basic variables.
        for (row, &j) in self.basis.iter().enumerate() {
            for i in 0..r {
                self.t[i * cols + j] = if i == row { 1.0 } else { 0.0 };
            }
        }
        self.compute_beta();
        true
    }

    /// ‖B β − b‖∞ on the scaled problem, in one pass over the basis (the group-row sums
    /// go to `scratch_d`, free between iterations).
    fn residual(&mut self) -> f64 {
        let (n, m, art0) = (self.n, self.m, self.art_col(0));
        let mut eq = self.b.map(|v| -v);
        // Group rows: Σ_{j∈g} μ_j − σ + s_g = 0; σ is subtracted at the end.
        let groups = &mut self.scratch_d[..m];
        groups.fill(0.0);
        let mut sigma = 0.0;
        for (&j, &x) in self.basis.iter().zip(&self.beta) {
            if j < n {
                for (v, a) in eq.iter_mut().zip(&self.a[j]) {
                    *v += a * x;
                }
                groups[self.group[j]] += x;
            } else if j == n {
                sigma = x;
            } else if j < art0 {
                groups[j - n - 1] += x;
            } else {
                eq[j - art0] += x;
            }
        }
        let worst = eq.iter().fold(0.0f64, |w, v| w.max(v.abs()));
        groups.iter().fold(worst, |w, s| w.max((s - sigma).abs()))
    }

    /// Runs the dual simplex from the loaded basis and records the outcome; restarts cold
    /// under Bland's rule if the basis goes singular or the iteration limit is hit.
    fn run_and_finish(&mut self) -> SigmaOutcome {
        let mut run = self.run(false);
        if matches!(run, Run::Singular | Run::IterationLimit) {
            self.stats.restarted = true;
            self.stats.warm_zero_pivot = false;
            self.load_crash_basis();
            run = self.run(true);
        }
        self.stats.warm_zero_pivot = self.stats.warm_start && self.stats.pivots == 0;
        match run {
            Run::Optimal => {
                self.last = Last::Optimal;
                SigmaOutcome::Optimal {
                    sigma: self.sigma_value(),
                }
            }
            Run::Infeasible { row, sign } => {
                self.last = Last::Infeasible { row, sign };
                SigmaOutcome::Infeasible
            }
            Run::IterationLimit | Run::Singular => {
                self.last = Last::IterationLimit;
                self.has_basis = false;
                SigmaOutcome::IterationLimit
            }
        }
    }

    /// The dual simplex loop.
    fn run(&mut self, bland_from_start: bool) -> Run {
        let s = self.settings;
        let (rows, cols) = (self.rows, self.cols);
        let mut bland = bland_from_start;
        let mut degenerate_run = 0usize;
        let mut iterations = 0usize;
        let mut refactored_for_residual = false;
        loop {
            // Leaving row: largest infeasibility² / ‖row of B⁻¹‖² (dual steepest edge, exact
            // weights read from the identity columns); Bland: smallest basic column index.
            let id0 = self.n + 1;
            let mut leave = usize::MAX;
            let mut leave_key = 0.0f64;
            let mut leave_col = usize::MAX;
            for r in 0..rows {
                let x = self.beta[r];
                let j = self.basis[r];
                let infeas = if self.is_art(j) { x.abs() } else { -x };
                if infeas > s.primal_feasibility_tol {
                    if bland {
                        if j < leave_col {
                            leave_col = j;
                            leave = r;
                        }
                    } else {
                        let brow = &self.t[r * cols + id0..(r + 1) * cols];
                        let w: f64 = brow.iter().map(|v| v * v).sum();
                        let key = infeas * infeas / w;
                        if key > leave_key {
                            leave_key = key;
                            leave = r;
                        }
                    }
                }
            }
            if leave == usize::MAX {
                // Primal feasible: optimal, if the solution is accurate.
                // The residual is checked after pivots; a zero-pivot step reuses a basis
                // that was checked when it was reached.
                if self.stats.pivots > 0 || self.stats.restarted {
                    let residual = self.residual();
                    self.stats.residual = Some(residual);
                    let x_max = self.beta.iter().fold(1.0f64, |a, v| a.max(v.abs()));
                    if residual > s.residual_tol * x_max && !refactored_for_residual {
                        refactored_for_residual = true;
                        if !self.refactor() {
                            return Run::Singular;
                        }
                        continue;
                    }
                }
                return Run::Optimal;
            }
            if iterations >= s.max_iterations {
                return Run::IterationLimit;
            }
            let r = leave;
            // sign = −1: x_r < 0, entering needs α_rj < 0; +1: artificial x_r > 0, α_rj > 0.
            let sign = if self.beta[r] < 0.0 { -1.0 } else { 1.0 };
            let trow = &self.t[r * cols..(r + 1) * cols];
            let sc = self.sigma_col();
            let rs = self.pos[sc];
            // Reduced costs d_j = c_j − (row of σ)_j: c is 1 for σ, 0 elsewhere. Basic
            // columns have exact unit tableau columns, so α_rj = 0 for every basic j but
            // the leaving one (which is excluded by the sign, or is artificial).
            let sig_row = (rs != NONBASIC).then(|| &self.t[rs * cols..(rs + 1) * cols]);
            let n_entering = self.n + 1 + self.m; // artificials never enter
            let d = &mut self.scratch_d[..n_entering];
            match sig_row {
                Some(row) => {
                    for (dj, &t) in d.iter_mut().zip(&row[..n_entering]) {
                        *dj = (-t).max(0.0);
                    }
                    d[sc] = (1.0 - row[sc]).max(0.0);
                }
                None => {
                    d.fill(0.0);
                    d[sc] = 1.0;
                }
            }
            // Pass 1: the widened ratio bound θ = num / den = min (d_j + tol) / a_j,
            // kept as a fraction to avoid divisions.
            let (mut num, mut den) = (f64::INFINITY, 1.0f64);
            for (&alpha, &dj) in trow[..n_entering].iter().zip(d.iter()) {
                let a = sign * alpha;
                if a > s.pivot_tol {
                    let cand = dj + s.dual_feasibility_tol;
                    if cand * den < num * a {
                        num = cand;
                        den = a;
                    }
                }
            }
            if num == f64::INFINITY {
                // Only a tableau fresh from the data may prove infeasibility.
                if self.pivots_since_refactor > 0 {
                    if !self.refactor() {
                        return Run::Singular;
                    }
                    continue;
                }
                return Run::Infeasible { row: r, sign };
            }
            // Pass 2: within the bound, the largest |α| (Bland: the smallest index).
            let mut enter = usize::MAX;
            let mut best_alpha = 0.0f64;
            let mut enter_d = 0.0f64;
            for (j, (&alpha, &dj)) in trow[..n_entering].iter().zip(d.iter()).enumerate() {
                let a = sign * alpha;
                if a > s.pivot_tol && dj * den <= num * a {
                    if bland {
                        enter = j;
                        enter_d = dj;
                        break;
                    }
                    if a > best_alpha {
                        best_alpha = a;
                        enter = j;
                        enter_d = dj;
                    }
                }
            }
            debug_assert!(enter != usize::MAX);
            if enter_d <= s.dual_feasibility_tol {
                degenerate_run += 1;
                if degenerate_run >= s.bland_after_degenerate {
                    bland = true;
                }
            } else {
                degenerate_run = 0;
            }
            self.pivot(r, enter);
            iterations += 1;
            self.stats.pivots += 1;
            if bland {
                self.stats.bland_pivots += 1;
            }
            if self.pivots_since_refactor >= s.refactor_period && !self.refactor() {
                return Run::Singular;
            }
        }
    }

    /// Pivots column `q` into row `r`.
    fn pivot(&mut self, r: usize, q: usize) {
        let (rows, cols) = (self.rows, self.cols);
        let inv = 1.0 / self.t[r * cols + q];
        {
            let prow = &mut self.t[r * cols..(r + 1) * cols];
            for (dst, v) in self.scratch_row.iter_mut().zip(prow.iter_mut()) {
                *v *= inv;
                *dst = *v;
            }
            prow[q] = 1.0;
            self.scratch_row[q] = 1.0;
        }
        self.beta[r] *= inv;
        let beta_r = self.beta[r];
        for i in 0..rows {
            if i == r {
                continue;
            }
            let f = self.t[i * cols + q];
            if f != 0.0 {
                let row = &mut self.t[i * cols..(i + 1) * cols];
                for (v, p) in row.iter_mut().zip(self.scratch_row.iter()) {
                    *v -= f * p;
                }
                row[q] = 0.0;
                self.beta[i] -= f * beta_r;
            }
        }
        let old = self.basis[r];
        self.pos[old] = NONBASIC;
        self.basis[r] = q;
        self.pos[q] = r;
        self.pivots_since_refactor += 1;
    }
}

/// aᵀb summed pairwise, ((a₀b₀ + a₂b₂) + a₄b₄) + ((a₁b₁ + a₃b₃) + a₅b₅): two SIMD lanes
/// and a short dependency chain. The one formula for β, so that every path computes the
/// same bits.
#[inline(always)]
fn dot6(a: &[f64; WRENCH_DIM], b: &[f64; WRENCH_DIM]) -> f64 {
    let even = a[0] * b[0] + a[2] * b[2] + a[4] * b[4];
    let odd = a[1] * b[1] + a[3] * b[3] + a[5] * b[5];
    even + odd
}

fn resize(v: &mut Vec<f64>, len: usize) {
    v.clear();
    v.resize(len, 0.0);
}

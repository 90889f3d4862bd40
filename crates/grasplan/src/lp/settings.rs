//! Simplex settings: every tolerance named, documented and validated.

use serde::{Deserialize, Serialize};

use super::LpError;

/// Tolerances and limits of [`SigmaSolver`](super::SigmaSolver).
///
/// All tolerances are dimensionless: they apply to the internally scaled problem (each
/// equality row scaled to unit max-norm, each column divided by its weight, b normalised to
/// unit max-norm), where primal values are in units of σ_min / ‖b‖ and reduced costs in
/// units of σ. Build with [`Default`] and change fields, then pass to the solver, which
/// calls [`SimplexSettings::validate`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimplexSettings {
    /// A basic variable counts as non-negative when ≥ −`primal_feasibility_tol`, and an
    /// artificial (equality-row) variable as zero when |x| ≤ this. Default 1e-11: σ is then
    /// exact to ~1e-11 relative (a basis accepted with x_B ≥ −tol underestimates σ by about
    /// that much), which keeps warm and cold starts within about 1e-10 of each other.
    pub primal_feasibility_tol: f64,
    /// A reduced cost counts as non-negative when ≥ −`dual_feasibility_tol`; also the width
    /// of the ratio-test window in which the largest pivot is preferred (Harris). Default
    /// 1e-11, for the same reason as `primal_feasibility_tol`.
    pub dual_feasibility_tol: f64,
    /// Smallest |tableau entry| accepted as a pivot. A primal-infeasible row with no entry
    /// beyond this (of the right sign) proves infeasibility. Default 1e-9.
    pub pivot_tol: f64,
    /// Largest accepted residual ‖B x_B − b‖∞ of a solution (scaled problem), relative
    /// to max(1, ‖x_B‖∞); beyond it the basis is refactorised and the solve resumed (once
    /// per solve). Default 1e-10.
    pub residual_tol: f64,
    /// Pivots between two refactorisations of the basis inverse. Default 32.
    pub refactor_period: usize,
    /// Pivots allowed in one solve before giving up with
    /// [`SigmaOutcome::IterationLimit`](super::SigmaOutcome::IterationLimit). Default 1000.
    pub max_iterations: usize,
    /// Entries of a column below this fraction of its largest |entry| are treated as zero:
    /// rounding noise, e.g. the moment r × f of a force whose line passes through the
    /// origin. Default 1e-12.
    pub drop_tol: f64,
    /// Row-scaling floor: an equality row whose largest |entry| is below this fraction of
    /// the largest |entry| of the whole matrix is scaled as if it were at that fraction, so
    /// rounding noise (e.g. the moments of forces through the origin, ~1e-17) is not
    /// amplified into constraints. Rows within this ratio of the largest row are scaled to
    /// unit max-norm exactly, which is what makes the result independent of the length
    /// unit. Default 1e-6.
    pub row_scale_floor: f64,
    /// Consecutive degenerate pivots (no change in σ) after which Bland's rule is used for
    /// the rest of the solve. Default 16.
    pub bland_after_degenerate: usize,
}

impl Default for SimplexSettings {
    fn default() -> Self {
        Self {
            primal_feasibility_tol: 1e-11,
            dual_feasibility_tol: 1e-11,
            pivot_tol: 1e-9,
            residual_tol: 1e-10,
            refactor_period: 32,
            max_iterations: 1000,
            drop_tol: 1e-12,
            row_scale_floor: 1e-6,
            bland_after_degenerate: 16,
        }
    }
}

impl SimplexSettings {
    /// Checks every field: tolerances finite, positive and below 1e-2; the periods and
    /// limits at least 1.
    pub fn validate(&self) -> Result<(), LpError> {
        let tols = [
            ("primal_feasibility_tol", self.primal_feasibility_tol),
            ("dual_feasibility_tol", self.dual_feasibility_tol),
            ("pivot_tol", self.pivot_tol),
            ("residual_tol", self.residual_tol),
            ("drop_tol", self.drop_tol),
            ("row_scale_floor", self.row_scale_floor),
        ];
        for (name, value) in tols {
            if !(value.is_finite() && value > 0.0 && value < 1e-2) {
                return Err(LpError::InvalidSetting {
                    name,
                    value,
                    reason: "must be finite, positive and below 1e-2",
                });
            }
        }
        let counts = [
            ("refactor_period", self.refactor_period),
            ("max_iterations", self.max_iterations),
            ("bland_after_degenerate", self.bland_after_degenerate),
        ];
        for (name, value) in counts {
            if value == 0 {
                return Err(LpError::InvalidSetting {
                    name,
                    value: 0.0,
                    reason: "must be at least 1",
                });
            }
        }
        Ok(())
    }
}

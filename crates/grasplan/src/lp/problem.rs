//! Validated problem data of the σ_min LP.

use nalgebra::Matrix6xX;
use serde::{Deserialize, Serialize};

use super::{LpError, WRENCH_DIM};

/// The data of one σ_min LP: generator columns, their groups and weights.
///
/// - `columns` (6 × n): generator wrenches a_j = [force; moment], in the caller's units
///   (e.g. N and N·mm); only consistency between columns and right-hand sides matters.
/// - `groups[j]` ∈ 0..`num_groups`: the contact of column j. Groups may be empty (their
///   row only says σ ≥ 0).
/// - `weights[j]` > 0 (c_j): how much one unit of λ_j counts towards its group's σ
///   (normal force over f^U; 1 with the paper's eq. 26 scaling).
///
/// n = 0 is allowed and has a defined outcome: σ = 0 for b = 0, infeasible otherwise.
/// `num_groups = 0` is an error. The type serialises to JSON so that a failing case can be
/// reproduced alone; deserialising validates again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawSigmaProblem")]
pub struct SigmaProblem {
    columns: Matrix6xX<f64>,
    groups: Vec<usize>,
    weights: Vec<f64>,
    num_groups: usize,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSigmaProblem {
    columns: Matrix6xX<f64>,
    groups: Vec<usize>,
    weights: Vec<f64>,
    num_groups: usize,
}

impl TryFrom<RawSigmaProblem> for SigmaProblem {
    type Error = LpError;
    fn try_from(raw: RawSigmaProblem) -> Result<Self, LpError> {
        SigmaProblem::new(raw.columns, raw.groups, raw.weights, raw.num_groups)
    }
}

impl SigmaProblem {
    /// Validates and stores the data. Errors: [`LpError::NoGroups`],
    /// [`LpError::LengthMismatch`], [`LpError::NonFiniteColumn`],
    /// [`LpError::GroupOutOfRange`], [`LpError::NonPositiveWeight`].
    pub fn new(
        columns: Matrix6xX<f64>,
        groups: Vec<usize>,
        weights: Vec<f64>,
        num_groups: usize,
    ) -> Result<Self, LpError> {
        let n = columns.ncols();
        if num_groups == 0 {
            return Err(LpError::NoGroups);
        }
        if groups.len() != n || weights.len() != n {
            return Err(LpError::LengthMismatch {
                columns: n,
                groups: groups.len(),
                weights: weights.len(),
            });
        }
        for j in 0..n {
            for row in 0..WRENCH_DIM {
                let value = columns[(row, j)];
                if !value.is_finite() {
                    return Err(LpError::NonFiniteColumn {
                        column: j,
                        row,
                        value,
                    });
                }
            }
            if groups[j] >= num_groups {
                return Err(LpError::GroupOutOfRange {
                    column: j,
                    group: groups[j],
                    num_groups,
                });
            }
            let weight = weights[j];
            if !(weight.is_finite() && weight > 0.0) {
                return Err(LpError::NonPositiveWeight { column: j, weight });
            }
        }
        Ok(Self {
            columns,
            groups,
            weights,
            num_groups,
        })
    }

    /// [`SigmaProblem::new`] with every weight 1 (the paper's eq. 26 scaling).
    pub fn with_unit_weights(
        columns: Matrix6xX<f64>,
        groups: Vec<usize>,
        num_groups: usize,
    ) -> Result<Self, LpError> {
        let weights = vec![1.0; columns.ncols()];
        Self::new(columns, groups, weights, num_groups)
    }

    /// [`SigmaProblem::with_unit_weights`] for groups of `per_group` consecutive columns
    /// each (column j is in group j / per_group), e.g. m contacts × l cone edges. Errors
    /// with [`LpError::BadGroupSize`] unless n is a positive multiple of `per_group`.
    pub fn with_uniform_groups(columns: Matrix6xX<f64>, per_group: usize) -> Result<Self, LpError> {
        let n = columns.ncols();
        if per_group == 0 || n % per_group != 0 {
            return Err(LpError::BadGroupSize {
                columns: n,
                per_group,
            });
        }
        let groups = (0..n).map(|j| j / per_group).collect();
        Self::with_unit_weights(columns, groups, n / per_group)
    }

    /// The generator columns (6 × n).
    pub fn columns(&self) -> &Matrix6xX<f64> {
        &self.columns
    }
    /// The group of each column.
    pub fn groups(&self) -> &[usize] {
        &self.groups
    }
    /// The weight c_j of each column.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// The number of groups m.
    pub fn num_groups(&self) -> usize {
        self.num_groups
    }
    /// The number of columns n.
    pub fn num_columns(&self) -> usize {
        self.columns.ncols()
    }
}

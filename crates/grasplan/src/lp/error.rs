//! Errors for bad LP input. Infeasibility is an outcome, not an error.

use thiserror::Error;

/// Why a [`SigmaProblem`](super::SigmaProblem), a [`SimplexSettings`](super::SimplexSettings)
/// or a right-hand side was rejected. A well-formed problem never fails to solve: "cannot
/// be equilibrated" is [`SigmaOutcome::Infeasible`](super::SigmaOutcome::Infeasible).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LpError {
    /// `num_groups` is zero: with no group row σ would be unbounded below.
    #[error("the problem needs at least one group (contact)")]
    NoGroups,
    /// The group or weight list does not have one entry per column.
    #[error("{columns} columns but {groups} group indices and {weights} weights")]
    LengthMismatch {
        /// Number of generator columns.
        columns: usize,
        /// Number of group indices given.
        groups: usize,
        /// Number of weights given.
        weights: usize,
    },
    /// [`SigmaProblem::with_uniform_groups`](super::SigmaProblem::with_uniform_groups):
    /// the column count is not a positive multiple of the group size.
    #[error("{columns} columns cannot be split into groups of {per_group}")]
    BadGroupSize {
        /// Number of generator columns.
        columns: usize,
        /// The requested group size.
        per_group: usize,
    },
    /// A generator entry is NaN or infinite.
    #[error("column {column}, row {row}: non-finite entry {value}")]
    NonFiniteColumn {
        /// Column index.
        column: usize,
        /// Row index (0..6).
        row: usize,
        /// The entry.
        value: f64,
    },
    /// A column's group index is not below `num_groups`.
    #[error("column {column}: group {group} is not below num_groups = {num_groups}")]
    GroupOutOfRange {
        /// Column index.
        column: usize,
        /// Its group index.
        group: usize,
        /// Number of groups.
        num_groups: usize,
    },
    /// A column weight is zero, negative or not finite.
    #[error("column {column}: weight must be finite and positive, got {weight}")]
    NonPositiveWeight {
        /// Column index.
        column: usize,
        /// Its weight.
        weight: f64,
    },
    /// A right-hand-side entry is NaN or infinite.
    #[error("right-hand side row {row}: non-finite entry {value}")]
    NonFiniteRhs {
        /// Row index (0..6).
        row: usize,
        /// The entry.
        value: f64,
    },
    /// A simplex setting is out of its valid range.
    #[error("setting `{name}` = {value}: {reason}")]
    InvalidSetting {
        /// The setting's field name.
        name: &'static str,
        /// Its value (integers converted to f64).
        value: f64,
        /// The rule it breaks.
        reason: &'static str,
    },
}

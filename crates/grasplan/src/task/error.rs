//! Errors raised when a task is built from bad data.

use thiserror::Error;

/// Why a task could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TaskError {
    /// A formula does not parse.
    #[error("formula for `{component}` (`{formula}`) does not parse: {message}")]
    Parse {
        /// The component, e.g. "fx".
        component: &'static str,
        /// The formula as given.
        formula: String,
        /// The parser's message.
        message: String,
    },
    /// A formula uses a variable other than `t` (and the constant `pi`).
    #[error("formula for `{component}` uses unknown variable `{variable}` (only `t` and `pi` are allowed)")]
    UnknownVariable {
        /// The component.
        component: &'static str,
        /// The variable.
        variable: String,
    },
    /// A trajectory with K = 0 samples.
    #[error("a trajectory needs at least one sample (K = 0)")]
    ZeroSamples,
    /// The period is not finite and positive.
    #[error("the period must be finite and positive, got {0}")]
    BadPeriod(f64),
    /// A value is not finite.
    #[error("`{component}` is not finite at {at}")]
    NonFinite {
        /// The component.
        component: &'static str,
        /// Where (a time, a vertex or a box limit).
        at: String,
    },
    /// A box with lo > hi.
    #[error("`{component}`: lower limit {lo} exceeds upper limit {hi}")]
    InvertedLimits {
        /// The component.
        component: &'static str,
        /// Lower limit.
        lo: f64,
        /// Upper limit.
        hi: f64,
    },
    /// No samples (an empty table or vertex list).
    #[error("the task has no wrenches (empty table or vertex list)")]
    Empty,
    /// The CSV header is missing or wrong.
    #[error("CSV line 1: expected the header `t,fx,fy,fz,mx,my,mz`, found `{found}`")]
    CsvHeader {
        /// The header found.
        found: String,
    },
    /// A CSV row is malformed.
    #[error("CSV line {line}: {message}")]
    Csv {
        /// 1-based line number.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A formula uses a function without a derivative (a motion's formulas are
    /// differentiated twice).
    #[error("formula for `{component}` (`{formula}`) cannot be differentiated: {message}")]
    NoDerivative {
        /// The component, e.g. "z".
        component: &'static str,
        /// The formula as given.
        formula: String,
        /// exmex's message.
        message: String,
    },
    /// A motion task is inconsistent (too few points, times out of order, a sample time
    /// outside the points' times, a non-finite pivot or gravity).
    #[error("{0}")]
    Motion(String),
}

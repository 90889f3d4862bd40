//! Six formulas in t, parsed once by `exmex`.

use super::{TaskError, COMPONENTS};
use crate::contact::Wrench;
use exmex::prelude::*;

/// Parses one formula, naming `component` in the error.
pub(crate) fn parse_formula(component: &'static str, text: &str) -> Result<FlatEx<f64>, TaskError> {
    exmex::parse::<f64>(text).map_err(|e| TaskError::Parse {
        component,
        formula: text.to_string(),
        message: e.to_string(),
    })
}

/// Checks that a formula uses no variable but `t` and `pi`.
pub(crate) fn check_variables(
    component: &'static str,
    expr: &FlatEx<f64>,
) -> Result<(), TaskError> {
    match expr.var_names().iter().find(|v| *v != "t" && *v != "pi") {
        Some(v) => Err(TaskError::UnknownVariable {
            component,
            variable: v.clone(),
        }),
        None => Ok(()),
    }
}

/// A wrench trajectory w_ext(t) given by six formulas, parsed once.
#[derive(Debug, Clone)]
pub struct FormulaTrajectory {
    formulas: [String; 6],
    parsed: Vec<FlatEx<f64>>,
    period: f64,
    samples: usize,
}

impl FormulaTrajectory {
    /// Parses the formulas (see [`super::Task::from_formulas`]).
    pub fn new(formulas: [&str; 6], period: f64, samples: usize) -> Result<Self, TaskError> {
        if samples == 0 {
            return Err(TaskError::ZeroSamples);
        }
        if !(period.is_finite() && period > 0.0) {
            return Err(TaskError::BadPeriod(period));
        }
        let mut parsed = Vec::with_capacity(6);
        for (c, text) in formulas.iter().enumerate() {
            let expr = parse_formula(COMPONENTS[c], text)?;
            check_variables(COMPONENTS[c], &expr)?;
            parsed.push(expr);
        }
        Ok(FormulaTrajectory {
            formulas: formulas.map(str::to_string),
            parsed,
            period,
            samples,
        })
    }

    /// The formulas as given.
    pub fn formulas(&self) -> &[String; 6] {
        &self.formulas
    }

    /// The period T (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The number of samples K.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// t_k = k·T/K.
    pub fn sample_time(&self, k: usize) -> f64 {
        k as f64 * self.period / self.samples as f64
    }

    /// w_ext(t).
    ///
    /// # Errors
    /// [`TaskError::NonFinite`] when a component evaluates to ±∞ or NaN.
    pub fn wrench_at(&self, t: f64) -> Result<Wrench, TaskError> {
        let mut w = Wrench::zeros();
        for (c, expr) in self.parsed.iter().enumerate() {
            let vars: Vec<f64> = expr
                .var_names()
                .iter()
                .map(|v| if v == "t" { t } else { std::f64::consts::PI })
                .collect();
            let value = expr.eval(&vars).map_err(|e| TaskError::Parse {
                component: COMPONENTS[c],
                formula: self.formulas[c].clone(),
                message: e.to_string(),
            })?;
            if !value.is_finite() {
                return Err(TaskError::NonFinite {
                    component: COMPONENTS[c],
                    at: format!("t = {t}"),
                });
            }
            w[c] = value;
        }
        Ok(w)
    }
}

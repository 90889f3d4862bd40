//! The JSON report (schema documented in the README).

use grasplan::plan::report::Report;
use serde_json::Value;

/// The report as JSON; `grasplan feasible` drops the task sections.
pub fn report_value(report: &Report, feasible_only: bool) -> Value {
    let mut v = serde_json::to_value(report).expect("the report serialises");
    if feasible_only {
        if let Value::Object(map) = &mut v {
            map.remove("tasks");
            map.remove("cross");
        }
    }
    v
}

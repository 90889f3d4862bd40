//! The JSON report (schema documented in the README).

use grasplan::plan::report::Report;
use serde_json::Value;

/// The report as JSON; `grasplan feasible` drops the task sections, and Q of every grasp
/// (`q_by_grasp`, which `--figures` computes for its Q maps) is shown only with `--all-q`.
pub fn report_value(report: &Report, feasible_only: bool, all_q: bool) -> Value {
    let mut v = serde_json::to_value(report).expect("the report serialises");
    if let Value::Object(map) = &mut v {
        if feasible_only {
            map.remove("tasks");
            map.remove("cross");
        } else if !all_q {
            if let Some(Value::Array(tasks)) = map.get_mut("tasks") {
                for t in tasks.iter_mut().filter_map(Value::as_object_mut) {
                    t.remove("q_by_grasp");
                }
            }
        }
    }
    v
}

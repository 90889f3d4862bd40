//! The JSON report (schema documented in the README).

use grasplan::plan::report::Report;
use std::borrow::Cow;

/// The report as written: Q of every grasp (`q_by_grasp`, which `--figures` computes for
/// its Q maps) only with `--all-q`. (`grasplan feasible`'s report has no task sections: they
/// are empty, and empty ones are not written.)
pub fn shown_report(report: &Report, all_q: bool) -> Cow<'_, Report> {
    if all_q || report.tasks.iter().all(|t| t.q_by_grasp.is_none()) {
        return Cow::Borrowed(report);
    }
    let mut shown = report.clone();
    for t in &mut shown.tasks {
        t.q_by_grasp = None;
    }
    Cow::Owned(shown)
}

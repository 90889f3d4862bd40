//! Output formats: a readable text summary (the JSON report is the library's
//! `plan::report::report_json`); the `quality` command; the figures (`plan --figures`,
//! `render`).

pub mod figures;
pub mod quality;
pub mod text;

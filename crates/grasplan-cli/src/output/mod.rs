//! Output formats: a readable text summary and the JSON report; the `quality` command; the
//! figures (`plan --figures`, `render`).

pub mod figures;
pub mod json;
pub mod quality;
pub mod text;

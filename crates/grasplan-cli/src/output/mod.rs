//! Output formats: a readable text summary and the JSON report; and the `quality` command.

pub mod json;
pub mod quality;
pub mod text;

//! Why figures could not be made.

use grasplan::contact::ContactError;
use grasplan::geometry::GeometryError;
use grasplan::hand::placement::PlacementError;
use grasplan::quality::QualityError;
use std::path::PathBuf;
use thiserror::Error;

/// Why figures could not be made: a report that does not fit its scene, bad contact data,
/// a solver failure, or a file that cannot be written.
#[derive(Debug, Error)]
pub enum Error {
    /// The report is not a plan of this scene (schema, name, settings, tasks, placements or
    /// hand differ).
    #[error("the report does not fit the scene: {0}")]
    Mismatch(String),
    /// A value of the report is invalid: an index past the end of its list, a list of the
    /// wrong length, a number out of range (a report edited by hand, or corrupted).
    #[error("field `{field}`: {message}")]
    Report {
        /// The field, a path such as `tasks[0].optimum.grasp`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A reported contact is invalid.
    #[error("grasp {grasp}, contact of {by}: {source}")]
    Contact {
        /// The grasp id.
        grasp: usize,
        /// The finger's name or "palm".
        by: String,
        /// What is wrong.
        source: ContactError,
    },
    /// The scene's placements cannot be enumerated.
    #[error(transparent)]
    Placement(#[from] PlacementError),
    /// Q or σ_min could not be computed.
    #[error(transparent)]
    Quality(#[from] QualityError),
    /// A shape could not be tessellated.
    #[error("cannot tessellate {what}: {source}")]
    Geometry {
        /// The part or fingertip.
        what: String,
        /// Why.
        source: GeometryError,
    },
    /// A picture's PNG could not be rendered from its SVG document.
    #[error("cannot render {}: {source}", path.display())]
    Png {
        /// The PNG file.
        path: PathBuf,
        /// Why.
        source: crate::canvas::PngError,
    },
    /// A file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

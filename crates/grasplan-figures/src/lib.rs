//! Figures of a grasplan plan, drawn from a scene and its report
//! ([`grasplan::plan::report::Report`]):
//!
//! - [`view`]: the drawable scene data (object parts as triangle meshes, the hand at a grasp's
//!   pose, contacts with their normals and friction cones), in the object frame and the
//!   scene's length unit. Every figure is drawn from it.
//! - [`html`]: the interactive 3-D view, one self-contained HTML file (inline viewer, data
//!   as JSON; works offline) in which one orbits, zooms and switches tasks and grasps.

pub mod html;
pub mod view;

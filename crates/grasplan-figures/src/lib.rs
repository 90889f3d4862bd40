//! Figures of a grasplan plan, drawn from a scene and its report
//! ([`grasplan::plan::report::Report`]):
//!
//! - [`view`]: the drawable scene data (object parts as triangle meshes, the hand at a grasp's
//!   pose, contacts with their normals and friction cones), in the object frame and the
//!   scene's length unit. Every figure is drawn from it.

pub mod view;

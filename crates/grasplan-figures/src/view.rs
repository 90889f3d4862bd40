//! The drawable scene (schema `grasplan-view/1`): what every figure draws, and the data the
//! interactive HTML view embeds as JSON.
//!
//! Frame and units: every point and vector is in the object frame F_O, in the scene's length
//! unit (`length_unit`); angles are in radians. Normals of contacts point *into* the object
//! (the paper's n_i). Triangles are counter-clockwise seen from outside.

use serde::{Deserialize, Serialize};

/// The schema identifier of [`ViewData`].
pub const VIEW_SCHEMA: &str = "grasplan-view/1";

/// A triangle mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshView {
    /// A name (the object part's, or "palm", "finger 1 tip", …).
    pub name: String,
    /// Vertex positions, each coordinate with 6 significant digits
    /// ([`crate::model::VERTEX_DIGITS`]; the JSON is less than half as long).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as indices into `vertices`, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

/// One contact of a grasp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactView {
    /// The finger's name, or "palm".
    pub by: String,
    /// Contact point r_i.
    pub position: [f64; 3],
    /// Unit inward normal n_i (into the object).
    pub normal: [f64; 3],
    /// Half-angle of the friction cone, atan μ (0 when frictionless) \[rad\].
    pub cone_half_angle: f64,
    /// Length to draw the normal and the cone with (length unit).
    pub arrow_length: f64,
}

/// The hand at a grasp's pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HandView {
    /// The palm: a disc about the palm point, normal to the hand's axle.
    pub palm: MeshView,
    /// The axle: from the hand frame's origin to the palm point.
    pub axle: [[f64; 3]; 2],
    /// One polyline per finger: the joint origins in chain order, then the fingertip's
    /// reference point.
    pub links: Vec<Vec<[f64; 3]>>,
    /// Radius to draw links and the axle with (length unit).
    pub link_radius: f64,
    /// One mesh per fingertip, at its joint values.
    pub tips: Vec<MeshView>,
    /// A hand with link geometry (whole-hand closing): every convex piece of every link and
    /// of the palm, at the grasp's joint values (absent for a fingertip-only hand).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<MeshView>,
}

/// One grasp of a task, ranked by Q.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspView {
    /// The grasp id in the report.
    pub id: usize,
    /// Rank under this task: 1 is the optimum.
    pub rank: usize,
    /// Q under this task (`None`: cannot hold it).
    pub q: Option<f64>,
    /// The placement, for a legend (e.g. "sphere: φ = 0°, ψ = 180°, θ = 0°").
    pub placement: String,
    /// The hand.
    pub hand: HandView,
    /// Finger contacts, then the palm's.
    pub contacts: Vec<ContactView>,
}

/// A task with its best grasps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskView {
    /// The task's name.
    pub name: String,
    /// "trajectory", "table", "box" or "vertices".
    pub kind: String,
    /// The best few grasps, best first (`grasps[0]` is the optimum). Empty when no grasp holds
    /// the task.
    pub grasps: Vec<GraspView>,
}

/// Everything a 3-D figure draws.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViewData {
    /// [`VIEW_SCHEMA`].
    pub schema: String,
    /// The scene's name.
    pub scene: String,
    /// "mm" or "m".
    pub length_unit: String,
    /// The object's convex parts (with their rounding), one mesh each: its part of the
    /// surface of the union of the parts (open where another part covers it; empty for a
    /// part inside another).
    pub object: Vec<MeshView>,
    /// Centre of a ball that contains the object and every drawn hand.
    pub center: [f64; 3],
    /// Radius of that ball.
    pub radius: f64,
    /// The tasks, in scene order.
    pub tasks: Vec<TaskView>,
}

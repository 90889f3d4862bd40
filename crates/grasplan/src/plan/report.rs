//! The plan report: a serialisable view of a [`PlanResult`] (schema `grasplan-report/1`).
//! Lengths are in the scene's length unit, angles in radians, forces in N, moments in
//! N·(length unit); the report states them in `units`.

use super::{PlanResult, Timing};
use crate::contact::ContactModel;
use crate::feasible::{FeasibleGrasp, SearchResult};
use crate::hand::placement::Placement;
use crate::problem::Problem;
use crate::quality::classical::{
    classical_metrics, default_torque_scale, ClassicalError, ClassicalMetrics, ClassicalSettings,
};
use crate::quality::Quality;
use crate::task::{SampleAt, Task, TaskKind};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::collections::BTreeMap;

/// The report's schema identifier.
pub const REPORT_SCHEMA: &str = "grasplan-report/1";

/// Units of every number in the report.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct UnitsReport {
    /// Length unit ("mm" or "m").
    pub length: String,
    /// Always "rad".
    pub angle: String,
    /// Always "N".
    pub force: String,
    /// "N·mm" or "N·m".
    pub moment: String,
}

/// The settings the run used.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SettingsReport {
    /// Coupling tolerance on max |β_i − β_j| \[rad\].
    pub coupling_tolerance: f64,
    /// Contact model: "linearized", "exact", "frictionless" or "soft_finger".
    pub contact_model: String,
    /// Number of cone edges, for linearised models.
    pub edges: Option<usize>,
    /// "paper" or "centroid".
    pub tangent_basis: String,
    /// Friction coefficient.
    pub mu: f64,
    /// Force bound \[N\].
    pub f_max: f64,
    /// Whether the palm is a contact.
    pub palm_contact: bool,
    /// Algorithm 3's order, "paper" or "best-first" (empty in older reports).
    #[serde(default)]
    pub search_order: String,
}

/// Counts of Algorithm 1.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SearchReport {
    /// Placements searched.
    pub placements: usize,
    /// Placements with a hand pose that no earlier placement has.
    pub distinct_poses: usize,
    /// Feasible grasps counting every placement (as the paper counts).
    pub grasps: usize,
    /// Feasible grasps on distinct poses only.
    pub grasps_on_distinct_poses: usize,
    /// Placements where every finger touched with its open hemisphere.
    pub placements_all_fingers_touch: usize,
    /// Evaluations of ρ.
    pub distance_evaluations: u64,
    /// Approach placements left out because their palm point is not on the object's surface
    /// (absent from reports of earlier versions: read as 0).
    #[serde(default)]
    pub dropped_placements: usize,
    /// First-contact closing: placements and grasps left out, by rule (absent under the
    /// paper's rule).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rejected: Option<RejectedReport>,
}

/// What first-contact closing left out, by rule.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
pub struct RejectedReport {
    /// Placements where the open hand intersects the object (approach `as-placed`).
    pub open_hand_intersecting: usize,
    /// Placements whose approach line never brings the hand to the object.
    pub approach_missed: usize,
    /// Closed hands with fewer than two contacts.
    pub too_few_contacts: usize,
    /// Closed hands where two fingers' links, or a finger's link and the palm, intersect.
    pub fingers_colliding: usize,
}

/// A link's signed distance to the object in a grasp's final configuration.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ClearanceReport {
    /// The finger's name, or "palm".
    pub by: String,
    /// The link's name (the robot file's).
    pub link: String,
    /// ρ(link, O) (length unit; negative inside).
    pub distance: f64,
}

/// A contact of a grasp.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ContactReport {
    /// The finger's name, or "palm".
    pub by: String,
    /// Position r_i (object frame).
    pub position: [f64; 3],
    /// Unit inward normal n_i.
    pub normal: [f64; 3],
    /// The object part it lies on (`null` for the palm).
    pub part: Option<String>,
    /// The contact's fixed cone tangents (o, t), for the palm only (its printed frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tangents: Option<[[f64; 3]; 2]>,
    /// The link that touches (first-contact closing; absent under the paper's rule).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link: Option<String>,
}

/// A rigid pose `object_from_hand`: x_object = rotation · x_hand + translation.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct PoseReport {
    /// Translation (length unit).
    pub translation: [f64; 3],
    /// Rotation matrix, by rows.
    pub rotation: [[f64; 3]; 3],
}

impl PoseReport {
    /// The pose of an isometry.
    pub fn from_isometry(iso: &crate::geometry::Isometry3) -> Self {
        let r = iso.rotation.to_rotation_matrix();
        let m = r.matrix();
        PoseReport {
            translation: iso.translation.vector.into(),
            rotation: [0, 1, 2].map(|i| [m[(i, 0)], m[(i, 1)], m[(i, 2)]]),
        }
    }

    /// The isometry of this pose (the rotation is re-orthonormalised).
    pub fn to_isometry(&self) -> crate::geometry::Isometry3 {
        let m = nalgebra::Matrix3::from_fn(|i, j| self.rotation[i][j]);
        let rot = nalgebra::Rotation3::from_matrix(&m);
        crate::geometry::Isometry3::from_parts(
            nalgebra::Translation3::from(nalgebra::Vector3::from(self.translation)),
            nalgebra::UnitQuaternion::from_rotation_matrix(&rot),
        )
    }
}

/// One feasible grasp.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GraspReport {
    /// Its id (index in `grasps`).
    pub id: usize,
    /// The placement: its set's name and parameters by name.
    pub placement: BTreeMap<String, ParamValue>,
    /// Index of the placement in the scene's enumeration of placements (sets in order, each
    /// in its own parameter order).
    #[serde(default)]
    pub placement_index: usize,
    /// The hand's pose `object_from_hand` at this placement.
    pub hand_pose: PoseReport,
    /// The first earlier placement with the same hand pose, if any (index of placement).
    pub same_pose_as_placement: Option<usize>,
    /// Joint values per finger [rad or length].
    pub joints: Vec<Vec<f64>>,
    /// Finger contacts, then the palm.
    pub contacts: Vec<ContactReport>,
    /// First-contact closing: every joint's value by the robot file's joint name (absent
    /// under the paper's rule).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub joint_values: BTreeMap<String, f64>,
    /// First-contact closing: every link's signed distance to the object, the palm's first
    /// (absent under the paper's rule).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub clearances: Vec<ClearanceReport>,
}

/// Where the critical sample is.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CriticalReport {
    /// Sample index k̂ (0-based).
    pub index: usize,
    /// Its time \[s\], for trajectories.
    pub time: Option<f64>,
    /// Its vertex index, for polytopes.
    pub vertex: Option<usize>,
    /// The external wrench there.
    pub wrench: [f64; 6],
}

/// The optimum of a task.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct OptimumReport {
    /// The grasp id.
    pub grasp: usize,
    /// Q of the grasp.
    pub q: f64,
    /// The critical sample.
    pub critical: CriticalReport,
}

/// One task's result.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TaskReport {
    /// Name.
    pub name: String,
    /// "trajectory", "table", "box", "vertices" or "motion".
    pub kind: String,
    /// Number of samples or vertices.
    pub samples: usize,
    /// The optimum, `null` when no feasible grasp holds the task.
    pub optimum: Option<OptimumReport>,
    /// Algorithm 3: candidates whose Q evaluation was started.
    pub full_evaluations: usize,
    /// Algorithm 3: candidates discarded from one solve at the incumbent's k̂.
    pub pruned: usize,
    /// Algorithm 3: the LP solves it made (for the exact cone, those of its pyramids; with
    /// `--all-q`, the scans' of this task and the replay's). Absent from older reports.
    #[serde(default)]
    pub lp_solves: usize,
    /// Algorithm 3: the exact cone's interior-point solves (0 for the LP models).
    #[serde(default)]
    pub cone_solves: usize,
    /// Q of every grasp by id (`null`: cannot hold the task), with `--all-q`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub q_by_grasp: Option<Vec<Option<f64>>>,
    /// A motion task's mass properties, as given or computed (absent for other kinds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_properties: Option<MassReport>,
    /// The optimum refined off the grid (`plan --refine`; absent without it, and when the
    /// task has no optimum).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refined: Option<RefinedReport>,
}

/// A task's optimum refined off the placement grid ([`super::refine`]).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RefinedReport {
    /// The grid optimum's grasp id.
    pub grid_grasp: usize,
    /// The grid optimum's Q.
    pub grid_q: f64,
    /// The refined Q (≤ `grid_q`).
    pub q: f64,
    /// (grid_q − q) / grid_q.
    pub improvement: f64,
    /// The refined grasp's critical sample.
    pub critical: CriticalReport,
    /// The refined placement: its set's name and parameters by name (as searched: wrapping
    /// angles may lie outside [0, 2π)).
    pub placement: BTreeMap<String, ParamValue>,
    /// The hand's pose `object_from_hand` there.
    pub hand_pose: PoseReport,
    /// Joint values per finger [rad or length].
    pub joints: Vec<Vec<f64>>,
    /// Finger contacts, then the palm.
    pub contacts: Vec<ContactReport>,
    /// The start the refined optimum came from (an index of `starts`).
    pub start: usize,
    /// Every start: the grid grasp, its Q, the Q its search reached, its evaluations.
    pub starts: Vec<RefineStartReport>,
    /// Placement evaluations over every start.
    pub evaluations: usize,
    /// Wall time of the task's refinement \[s\] (varies between runs).
    pub time_s: f64,
}

/// One start of a refinement.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RefineStartReport {
    /// The grid grasp's id.
    pub grasp: usize,
    /// Its Q.
    pub grid_q: f64,
    /// The Q its search reached.
    pub q: f64,
    /// Its placement evaluations (its start included).
    pub evaluations: usize,
    /// Whether every step fell below the tolerance (`false`: the budget ended it).
    pub converged: bool,
}

/// The report of a refinement of `task` (in `scene`).
pub fn refined_report(
    problem: &Problem,
    task: &Task,
    r: &super::refine::Refinement,
) -> RefinedReport {
    RefinedReport {
        grid_grasp: r.grid_grasp,
        grid_q: r.grid_q,
        q: r.q,
        improvement: r.improvement(),
        critical: critical(task, r.critical_index),
        placement: placement_map(problem, &r.placement),
        hand_pose: PoseReport::from_isometry(&r.grasp.hand_pose),
        joints: r.grasp.joint_values.clone(),
        contacts: contact_reports(problem, &r.grasp),
        start: r.start,
        starts: r
            .starts
            .iter()
            .map(|s| RefineStartReport {
                grasp: s.grasp,
                grid_q: s.grid_q,
                q: s.q,
                evaluations: s.evaluations,
                converged: s.converged,
            })
            .collect(),
        evaluations: r.evaluations,
        time_s: r.seconds,
    }
}

/// The mass properties a motion task used, in F_O.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct MassReport {
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass (length unit).
    pub center: [f64; 3],
    /// Inertia tensor about the centre, row by row \[kg·(length unit)²\].
    pub inertia: [[f64; 3]; 3],
}

fn mass_report(task: &Task) -> Option<MassReport> {
    let TaskKind::Motion { motion, .. } = task.kind() else {
        return None;
    };
    let m = motion.mass();
    let (c, i) = (m.center(), m.inertia());
    Some(MassReport {
        mass: m.mass(),
        center: [c.x, c.y, c.z],
        inertia: [0, 1, 2].map(|r| [0, 1, 2].map(|k| i[(r, k)])),
    })
}

/// Each task's optimum under every task.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CrossReport {
    /// The task whose optimum is evaluated.
    pub optimum_of: String,
    /// Its grasp id.
    pub grasp: Option<usize>,
    /// Q under each task by name (`null`: cannot hold, or no optimum).
    pub q: BTreeMap<String, Option<f64>>,
}

/// Phase wall times \[s\].
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TimingReport {
    /// Algorithm 1.
    pub feasible_s: f64,
    /// Algorithm 3 for every task.
    pub optimum_s: f64,
    /// Cross table (and `--all-q`).
    pub cross_s: f64,
    /// Whole plan.
    pub total_s: f64,
}

/// The whole report.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Report {
    /// `grasplan-report/1`.
    pub schema: String,
    /// The scene's name.
    pub scene: String,
    /// The scene file, as an absolute path when it could be resolved (`grasplan render`
    /// reloads the object, hand and tasks from it); empty for a problem built in code.
    #[serde(default)]
    pub scene_file: String,
    /// Units.
    pub units: UnitsReport,
    /// Settings used.
    pub settings: SettingsReport,
    /// Number of feasible grasps (every placement counted).
    pub feasible_count: usize,
    /// Counts of Algorithm 1.
    pub search: SearchReport,
    /// The feasible grasps.
    pub grasps: Vec<GraspReport>,
    /// The tasks (absent from `grasplan feasible`'s report, which has none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tasks: Vec<TaskReport>,
    /// The cross table (absent with the tasks).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cross: Vec<CrossReport>,
    /// Phase times (with `meshes[].decomposition_s` and `meshes[].cached`, the only parts
    /// that differ between runs).
    pub timing: TimingReport,
    /// The object's meshes and their decompositions (absent when the object has none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub meshes: Vec<MeshReport>,
    /// Warnings from loading the scene (absent when there are none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// The classical metrics beside Q (absent from reports without them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub classical: Option<ClassicalReport>,
}

/// The classical metrics of one grasp ([`crate::quality::classical`]).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ClassicalGraspReport {
    /// The grasp id.
    pub grasp: usize,
    /// Whether the grasp is force closure.
    pub force_closure: bool,
    /// The force-closure test's signed margin (ε₁ when positive).
    pub force_closure_margin: f64,
    /// Ferrari–Canny ε, L1 (hull of the union of the primitive wrenches).
    pub eps_l1: f64,
    /// Ferrari–Canny ε, L∞ (hull of their Minkowski sum); `null` when not computed (`plan`
    /// without `--eps-linf`, past the point limit, or a sum qhull cannot hull).
    pub eps_linf: Option<f64>,
    /// The 6-volume of the L1 grasp wrench space.
    pub gws_volume: f64,
}

/// A ranking of the feasible grasps by a classical metric (`plan --rank-by`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RankReport {
    /// "eps_l1" or "eps_linf".
    pub metric: String,
    /// The ε-optimal grasp (the lowest id among equals), `null` when no grasp has the metric.
    pub grasp: Option<usize>,
    /// Its ε.
    pub value: Option<f64>,
    /// Its Q under each task by name (`null`: cannot hold).
    pub q: BTreeMap<String, Option<f64>>,
    /// Every grasp id, best ε first (grasps without the metric last).
    pub order: Vec<usize>,
}

/// The classical metrics of the evaluated grasps: each task's optimum, or every feasible
/// grasp (`--all-q`, `--rank-by`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ClassicalReport {
    /// The torque scale ρ (length unit): moments are divided by it before the hulls.
    pub torque_scale: f64,
    /// Where ρ came from: "centroid_to_surface" (the default) or "given".
    pub torque_scale_from: String,
    /// Cone edges per frictional contact (`null`: frictionless).
    pub edges: Option<usize>,
    /// The grasps, by id.
    pub grasps: Vec<ClassicalGraspReport>,
    /// The ranking by ε, with `--rank-by`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rank_by: Option<RankReport>,
}

/// The classical metric a plan's grasps are ranked by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RankBy {
    /// ε₁.
    EpsL1,
    /// ε∞.
    EpsLinf,
}

impl RankBy {
    /// The report's name of the metric.
    pub fn name(self) -> &'static str {
        match self {
            RankBy::EpsL1 => "eps_l1",
            RankBy::EpsLinf => "eps_linf",
        }
    }
}

/// What [`classical_report`] evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClassicalOptions {
    /// ρ; `None`: [`default_torque_scale`] of the scene's object.
    pub torque_scale: Option<f64>,
    /// Every feasible grasp, not only the tasks' optima.
    pub all_grasps: bool,
    /// Rank every feasible grasp by this metric.
    pub rank_by: Option<RankBy>,
    /// Also compute ε∞ ([`ClassicalSettings::linf`]: the hull of the Minkowski sum, up to
    /// seconds per grasp); implied by ranking by ε∞.
    pub linf: bool,
}

/// The classical metrics of `result`'s grasps: each task's optimum by default, every
/// feasible grasp with `all_grasps` or `rank_by` (in parallel on rayon's pool; the result
/// does not depend on the number of threads).
pub fn classical_report(
    problem: &Problem,
    result: &PlanResult,
    options: &ClassicalOptions,
) -> Result<ClassicalReport, super::PlanError> {
    use rayon::prelude::*;
    let (rho, from) = match options.torque_scale {
        Some(r) => (r, "given"),
        None => (
            default_torque_scale(&problem.object).map_err(classical_error)?,
            "centroid_to_surface",
        ),
    };
    let settings = ClassicalSettings {
        linf: options.linf || options.rank_by == Some(RankBy::EpsLinf),
        ..ClassicalSettings::with_torque_scale(rho)
    };
    let ids: Vec<usize> = if options.all_grasps || options.rank_by.is_some() {
        (0..result.search.grasps.len()).collect()
    } else {
        let mut v: Vec<usize> = result
            .tasks
            .iter()
            .filter_map(|t| t.optimum.as_ref().map(|o| o.grasp))
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let metrics = ids
        .par_iter()
        .map(|&id| {
            let contacts = super::grasp_contacts(&result.search.grasps[id], &problem.contact)?;
            classical_metrics(
                &contacts,
                &problem.contact.model,
                problem.contact.tangent_basis,
                &settings,
            )
            .map_err(classical_error)
        })
        .collect::<Result<Vec<ClassicalMetrics>, super::PlanError>>()?;
    let edges = match problem.contact.model {
        ContactModel::Frictionless => None,
        ContactModel::ExactCone => Some(settings.exact_cone_edges),
        ContactModel::LinearizedFriction { edges } | ContactModel::SoftFinger { edges, .. } => {
            Some(edges)
        }
    };
    let grasps: Vec<ClassicalGraspReport> = ids
        .iter()
        .zip(&metrics)
        .map(|(&grasp, m)| ClassicalGraspReport {
            grasp,
            force_closure: m.force_closure,
            force_closure_margin: m.force_closure_margin,
            eps_l1: m.eps_l1,
            eps_linf: m.eps_linf,
            gws_volume: m.gws_volume,
        })
        .collect();
    let rank_by = match options.rank_by {
        None => None,
        Some(by) => {
            let value = |g: &ClassicalGraspReport| match by {
                RankBy::EpsL1 => Some(g.eps_l1),
                RankBy::EpsLinf => g.eps_linf,
            };
            let mut order: Vec<&ClassicalGraspReport> = grasps.iter().collect();
            // Best ε first, grasps without it last, ties by id (a stable sort of ids).
            order.sort_by(|a, b| match (value(a), value(b)) {
                (Some(x), Some(y)) => y.total_cmp(&x),
                (Some(_), None) => std::cmp::Ordering::Less,
                (None, Some(_)) => std::cmp::Ordering::Greater,
                (None, None) => std::cmp::Ordering::Equal,
            });
            let best = order.first().filter(|g| value(g).is_some());
            let q = match best {
                Some(g) => {
                    let contacts =
                        super::grasp_contacts(&result.search.grasps[g.grasp], &problem.contact)?;
                    let qs = super::quality_settings(&problem.contact);
                    problem
                        .tasks
                        .iter()
                        .map(|t| {
                            Ok((
                                t.name().to_string(),
                                crate::quality::q(&contacts, &qs, t)?.value(),
                            ))
                        })
                        .collect::<Result<BTreeMap<_, _>, crate::quality::QualityError>>()?
                }
                None => BTreeMap::new(),
            };
            Some(RankReport {
                metric: by.name().to_string(),
                grasp: best.map(|g| g.grasp),
                value: best.and_then(|g| value(g)),
                q,
                order: order.iter().map(|g| g.grasp).collect(),
            })
        }
    };
    Ok(ClassicalReport {
        torque_scale: rho,
        torque_scale_from: from.to_string(),
        edges,
        grasps,
        rank_by,
    })
}

pub(crate) fn classical_error(e: ClassicalError) -> super::PlanError {
    match e {
        ClassicalError::Contact(c) => super::PlanError::Contact(c),
        e => super::PlanError::Quality(crate::quality::QualityError::Solver(e.to_string())),
    }
}

/// One mesh of the object: what was loaded and how well its convex parts match it.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct MeshReport {
    /// The mesh entry's name (its parts are `NAME#i`).
    pub name: String,
    /// The mesh file.
    pub file: String,
    /// Vertices (after welding).
    pub vertices: usize,
    /// Triangles (after dropping zero-area ones).
    pub triangles: usize,
    /// Whether the mesh was convex (one part, no V-HACD).
    pub convex: bool,
    /// Number of convex parts.
    pub parts: usize,
    /// The mesh's volume (length unit³); `null` for a mesh that is not closed (as are the
    /// four fields below: an open surface has no inside to compare the parts with).
    pub volume: Option<f64>,
    /// |M △ U| / |M|: the volume error of the parts' union U against the mesh M.
    pub volume_error: Option<f64>,
    /// |M ∩ U| / |M|.
    pub covered_fraction: Option<f64>,
    /// |U ∖ M| / |M|.
    pub excess_fraction: Option<f64>,
    /// The estimate's own quadrature error (grid volume of M vs its exact volume).
    pub grid_volume_check: Option<f64>,
    /// Seconds spent on the parts in this run (decomposition, or reading the cache); varies.
    pub decomposition_s: f64,
    /// Whether the parts came from the cache; varies.
    pub cached: bool,
}

/// A placement parameter in the report: the set's name, or a number.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum ParamValue {
    /// A number (an angle in radians or a length).
    Number(f64),
    /// A name.
    Text(String),
}

fn model_name(m: &ContactModel) -> (&'static str, Option<usize>) {
    match *m {
        ContactModel::LinearizedFriction { edges } => ("linearized", Some(edges)),
        ContactModel::ExactCone => ("exact", None),
        ContactModel::Frictionless => ("frictionless", None),
        ContactModel::SoftFinger { edges, .. } => ("soft_finger", Some(edges)),
    }
}

/// The kind of a task, by name.
pub fn task_kind(task: &Task) -> &'static str {
    match task.kind() {
        TaskKind::Formulas(_) => "trajectory",
        TaskKind::Table => "table",
        TaskKind::Box { .. } => "box",
        TaskKind::Vertices => "vertices",
        TaskKind::Motion { .. } => "motion",
    }
}

/// The critical sample `k` of `task`.
pub fn critical(task: &Task, k: usize) -> CriticalReport {
    let s = &task.samples()[k];
    let (time, vertex) = match s.at {
        SampleAt::Time(t) => (Some(t), None),
        SampleAt::Vertex(v) => (None, Some(v)),
    };
    let w = &s.wrench;
    CriticalReport {
        index: k,
        time,
        vertex,
        wrench: [w[0], w[1], w[2], w[3], w[4], w[5]],
    }
}

/// One grasp as reported.
pub fn grasp_report(
    problem: &Problem,
    search: &SearchResult,
    id: usize,
    g: &FeasibleGrasp,
) -> GraspReport {
    let pl = &search.placements[g.placement];
    GraspReport {
        id,
        placement: placement_map(problem, pl),
        placement_index: g.placement,
        hand_pose: PoseReport::from_isometry(&g.hand_pose),
        same_pose_as_placement: search.duplicate_of[g.placement],
        joints: g.joint_values.clone(),
        contacts: contact_reports(problem, g),
        joint_values: joint_values(problem, g),
        clearances: clearance_reports(problem, g),
    }
}

/// First-contact closing: the joint values by name (empty under the paper's rule).
pub fn joint_values(problem: &Problem, g: &FeasibleGrasp) -> BTreeMap<String, f64> {
    if problem.feasible.closing_for(&problem.hand) != crate::feasible::Closing::FirstContact {
        return BTreeMap::new();
    }
    let mut out = BTreeMap::new();
    for (f, values) in problem.hand.fingers().iter().zip(&g.joint_values) {
        for (name, &q) in f.joint_names().iter().zip(values) {
            out.insert(name.clone(), q);
        }
    }
    out
}

/// First-contact closing: each link's clearance, by name.
pub fn clearance_reports(problem: &Problem, g: &FeasibleGrasp) -> Vec<ClearanceReport> {
    let hand = &problem.hand;
    g.clearances
        .iter()
        .map(|c| match c.finger {
            None => ClearanceReport {
                by: "palm".into(),
                link: hand.palm_links()[c.link].name.clone(),
                distance: c.distance,
            },
            Some(f) => ClearanceReport {
                by: hand.fingers()[f].name().to_string(),
                link: hand.fingers()[f].links()[c.link].name.clone(),
                distance: c.distance,
            },
        })
        .collect()
}

/// A placement as reported: its set's name and its parameters by name.
pub fn placement_map(problem: &Problem, pl: &Placement) -> BTreeMap<String, ParamValue> {
    let mut placement = BTreeMap::new();
    placement.insert(
        "set".to_string(),
        ParamValue::Text(problem.placement_sets[pl.set].name.clone()),
    );
    for (name, v) in pl.params {
        if !name.is_empty() {
            placement.insert(name.to_string(), ParamValue::Number(v));
        }
    }
    placement
}

/// A grasp's contacts as reported: the fingers', then the palm's if it is a contact.
pub fn contact_reports(problem: &Problem, g: &FeasibleGrasp) -> Vec<ContactReport> {
    let mut contacts: Vec<ContactReport> = g
        .fingers
        .iter()
        .map(|f| ContactReport {
            by: problem.hand.fingers()[f.finger].name().to_string(),
            position: f.position.coords.into(),
            normal: f.inward_normal.into_inner().into(),
            part: Some(problem.object.parts()[f.part].name.clone()),
            tangents: None,
            link: f
                .link
                .map(|l| problem.hand.fingers()[f.finger].links()[l].name.clone()),
        })
        .collect();
    if let Some(palm) = g.palm.as_ref().filter(|_| problem.contact.palm) {
        contacts.push(ContactReport {
            by: "palm".into(),
            position: palm.position.coords.into(),
            normal: palm.inward_normal.into_inner().into(),
            part: None,
            tangents: Some([palm.tangents.0.into(), palm.tangents.1.into()]),
            link: None,
        });
    }
    contacts
}

/// Sets each task's `refined` from [`super::refine::refine`]'s result (one entry per
/// task, in order).
pub fn attach_refinements(
    report: &mut Report,
    problem: &Problem,
    refinements: &[Option<super::refine::Refinement>],
) {
    for ((tr, task), r) in report.tasks.iter_mut().zip(&problem.tasks).zip(refinements) {
        tr.refined = r.as_ref().map(|r| refined_report(problem, task, r));
    }
}

impl Report {
    /// Builds the report of `result` for `problem`, read from `scene_file` (its absolute
    /// path when it resolves; `scene_file` is empty for a problem built in code).
    pub fn new(
        problem: &Problem,
        scene_file: Option<&std::path::Path>,
        result: &PlanResult,
    ) -> Report {
        let unit = problem.length_unit.symbol();
        let (contact_model, edges) = model_name(&problem.contact.model);
        let s = &result.search.stats;
        let Timing {
            feasible,
            optimum,
            cross,
            total,
        } = result.timing;
        Report {
            schema: REPORT_SCHEMA.to_string(),
            scene: problem.name.clone(),
            scene_file: scene_file
                .map(|p| {
                    std::fs::canonicalize(p)
                        .unwrap_or_else(|_| p.to_path_buf())
                        .display()
                        .to_string()
                })
                .unwrap_or_default(),
            units: UnitsReport {
                length: unit.to_string(),
                angle: "rad".to_string(),
                force: "N".to_string(),
                moment: format!("N·{unit}"),
            },
            settings: SettingsReport {
                coupling_tolerance: problem.feasible.coupling_tolerance,
                contact_model: contact_model.to_string(),
                edges,
                tangent_basis: match problem.contact.tangent_basis {
                    crate::contact::TangentBasis::Paper => "paper",
                    crate::contact::TangentBasis::Centroid => "centroid",
                }
                .to_string(),
                mu: problem.contact.mu,
                f_max: problem.contact.f_max,
                palm_contact: problem.contact.palm,
                search_order: match problem.order {
                    crate::quality::SearchOrder::Paper => "paper",
                    crate::quality::SearchOrder::BestFirst => "best-first",
                }
                .to_string(),
            },
            feasible_count: result.search.grasps.len(),
            search: SearchReport {
                placements: s.placements,
                distinct_poses: s.distinct_poses,
                grasps: s.grasps,
                grasps_on_distinct_poses: s.grasps_on_distinct_poses,
                placements_all_fingers_touch: s.placements_all_fingers_touch,
                distance_evaluations: s.distance_evaluations,
                dropped_placements: s.dropped_placements,
                rejected: (problem.feasible.closing_for(&problem.hand)
                    == crate::feasible::Closing::FirstContact)
                    .then_some(RejectedReport {
                        open_hand_intersecting: s.rejected.open_hand_intersecting,
                        approach_missed: s.rejected.approach_missed,
                        too_few_contacts: s.rejected.too_few_contacts,
                        fingers_colliding: s.rejected.fingers_colliding,
                    }),
            },
            grasps: result
                .search
                .grasps
                .iter()
                .enumerate()
                .map(|(id, g)| grasp_report(problem, &result.search, id, g))
                .collect(),
            tasks: result
                .tasks
                .iter()
                .zip(&problem.tasks)
                .map(|(tr, task)| TaskReport {
                    name: tr.name.clone(),
                    kind: task_kind(task).to_string(),
                    samples: task.samples().len(),
                    optimum: tr.optimum.as_ref().map(|o| OptimumReport {
                        grasp: o.grasp,
                        q: o.q,
                        critical: critical(task, o.critical_index),
                    }),
                    full_evaluations: tr.report.full_evaluations,
                    pruned: tr.report.pruned,
                    lp_solves: tr.report.solves.lp_solves(&problem.contact.model),
                    cone_solves: tr.report.solves.cone_solves(&problem.contact.model),
                    q_by_grasp: tr
                        .q_by_grasp
                        .as_ref()
                        .map(|v| v.iter().map(Quality::value).collect()),
                    mass_properties: mass_report(task),
                    refined: None,
                })
                .collect(),
            cross: result
                .tasks
                .iter()
                .zip(&result.cross)
                .map(|(tr, row)| CrossReport {
                    optimum_of: tr.name.clone(),
                    grasp: tr.optimum.as_ref().map(|o| o.grasp),
                    q: problem
                        .tasks
                        .iter()
                        .zip(row)
                        .map(|(t, q)| (t.name().to_string(), q.as_ref().and_then(Quality::value)))
                        .collect(),
                })
                .collect(),
            timing: TimingReport {
                feasible_s: feasible,
                optimum_s: optimum,
                cross_s: cross,
                total_s: total,
            },
            meshes: problem
                .meshes
                .iter()
                .map(|m| MeshReport {
                    name: m.name.clone(),
                    file: m.file.display().to_string(),
                    vertices: m.vertices,
                    triangles: m.triangles,
                    convex: m.convex,
                    parts: m.parts,
                    volume: m.volume,
                    volume_error: m.volume_error.map(|e| e.error),
                    covered_fraction: m.volume_error.map(|e| e.covered_fraction),
                    excess_fraction: m.volume_error.map(|e| e.excess_fraction),
                    grid_volume_check: m.volume_error.map(|e| e.grid_volume_check),
                    decomposition_s: m.decomposition_s,
                    cached: m.cached,
                })
                .collect(),
            warnings: problem.warnings.clone(),
            classical: None,
        }
    }
}

/// The report as `plan` writes it: Q of every grasp (`q_by_grasp`, which `plan --figures`
/// computes for its Q maps) only with `all_q`. (A feasible-only report has no task
/// sections: they are empty, and empty ones are not written.)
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

/// The JSON text of [`shown_report`] as `plan --json` prints it (pretty, with a final
/// newline): the CLI and the Python package write it through this one function.
///
/// # Errors
/// Only if serialisation fails (it does not for a report built by [`Report::new`]).
pub fn report_json(report: &Report, all_q: bool) -> Result<String, serde_json::Error> {
    Ok(serde_json::to_string_pretty(&shown_report(report, all_q))? + "\n")
}

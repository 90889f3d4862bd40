//! From a scene and its report to what the figures draw: [`PlanData`] (the report checked
//! against the scene, with the placements re-enumerated and Q of every grasp under every
//! task) and [`ViewData`] (meshes of the object and of the hand at the best grasps).
//!
//! Tessellation is generic, through support points: for unit directions z_k on a Fibonacci
//! sphere, the support point of the rounded part, s(z_k) = s_core(z_k) + r z_k, then the
//! convex hull of these points ([`ConvexPolytope::from_points`]) with its faces
//! fan-triangulated. A polytope's corners are support points, so its mesh is exact (but for
//! rounding); a curved part gets a fine inscribed surface.

use crate::error::Error;
use crate::view::{ContactView, GraspView, HandView, MeshView, TaskView, ViewData, VIEW_SCHEMA};
use grasplan::contact::{ContactModel, GraspContact, TangentBasis};
use grasplan::files::limits::MAX_NUMBER;
use grasplan::geometry::{fibonacci_directions, ConvexPolytope, Isometry3, Part, Point3, Vector3};
use grasplan::hand::placement::{Patch, Placement};
use grasplan::hand::Fingertip;
use grasplan::plan::report::{GraspReport, Report, REPORT_SCHEMA};
use grasplan::plan::{all_scans, quality_settings};
use grasplan::problem::Problem;
use grasplan::quality::QualitySettings;
use grasplan::task::Task;
use rayon::prelude::*;

/// Directions sampled on the sphere to tessellate an object part.
pub const PART_DIRECTIONS: usize = 400;
/// Directions sampled to tessellate a fingertip.
pub const TIP_DIRECTIONS: usize = 160;
/// Sides of the palm disc.
const PALM_SIDES: usize = 24;

/// The report checked against its scene, with what every figure needs.
#[derive(Debug)]
pub struct PlanData<'a> {
    /// The scene.
    pub problem: &'a Problem,
    /// Its report.
    pub report: &'a Report,
    /// The scene's placements in report order (`GraspReport::placement_index` indexes it).
    pub placements: Vec<Placement>,
    /// The contacts of every grasp, as the quality criterion takes them.
    pub contacts: Vec<Vec<GraspContact>>,
    /// `q[task][grasp]`: Q of every grasp under every task (`None`: cannot hold it).
    pub q: Vec<Vec<Option<f64>>>,
}

/// The scene's contact model, edges and tangent basis as the report names them.
fn contact_names(problem: &Problem) -> (&'static str, Option<usize>, &'static str) {
    let (model, edges) = match problem.contact.model {
        ContactModel::LinearizedFriction { edges } => ("linearized", Some(edges)),
        ContactModel::ExactCone => ("exact", None),
        ContactModel::Frictionless => ("frictionless", None),
        ContactModel::SoftFinger { edges, .. } => ("soft_finger", Some(edges)),
    };
    let basis = match problem.contact.tangent_basis {
        TangentBasis::Paper => "paper",
        TangentBasis::Centroid => "centroid",
    };
    (model, edges, basis)
}

fn mismatch(msg: impl Into<String>) -> Error {
    Error::Mismatch(msg.into())
}

fn report_err(field: impl Into<String>, message: impl Into<String>) -> Error {
    Error::Report {
        field: field.into(),
        message: message.into(),
    }
}

/// Whether every entry of `v` is at most [`MAX_NUMBER`] in magnitude (and so finite).
fn in_range(v: &[f64]) -> bool {
    v.iter().all(|x| x.abs() <= MAX_NUMBER)
}

/// Checks every index, length and number of `report` that the figures read against the
/// scene (`placements` placements): grasp ids, placement indices, joints per finger and
/// within the joints' limits, contacts per finger and the palm, poses (finite, rotations
/// orthonormal), each task's optimum and critical sample, `q_by_grasp` (one value per grasp,
/// each finite and ≥ 0) and the cross table's grasps. The error names the field.
pub fn check_report(problem: &Problem, report: &Report, placements: usize) -> Result<(), Error> {
    let fingers = problem.hand.fingers();
    let n_grasps = report.grasps.len();
    let contacts_expected = fingers.len() + usize::from(problem.contact.palm);
    let whole_hand = report.search.rejected.is_some();
    for (i, g) in report.grasps.iter().enumerate() {
        let field = |f: &str| format!("grasps[{i}].{f}");
        if g.id != i {
            return Err(report_err(
                field("id"),
                format!("{} (a grasp's id is its index in `grasps`, {i})", g.id),
            ));
        }
        if g.placement_index >= placements {
            return Err(report_err(
                field("placement_index"),
                format!(
                    "placement {} does not exist (the scene has {placements} placements)",
                    g.placement_index
                ),
            ));
        }
        if let Some(p) = g.same_pose_as_placement {
            if p >= placements {
                return Err(report_err(
                    field("same_pose_as_placement"),
                    format!("placement {p} does not exist (the scene has {placements} placements)"),
                ));
            }
        }
        if g.joints.len() != fingers.len() {
            return Err(report_err(
                field("joints"),
                format!(
                    "{} fingers' joint values, the hand has {} fingers",
                    g.joints.len(),
                    fingers.len()
                ),
            ));
        }
        for (fi, (values, finger)) in g.joints.iter().zip(fingers).enumerate() {
            let joints = finger.joints();
            if values.len() != joints.len() {
                return Err(report_err(
                    field(&format!("joints[{fi}]")),
                    format!(
                        "{} joint values, finger `{}` has {} joints",
                        values.len(),
                        finger.name(),
                        joints.len()
                    ),
                ));
            }
            for (ji, (&v, j)) in values.iter().zip(joints).enumerate() {
                let slack = JOINT_SLACK * (1.0 + (j.upper - j.lower).abs());
                if !(v >= j.lower - slack && v <= j.upper + slack) {
                    return Err(report_err(
                        field(&format!("joints[{fi}][{ji}]")),
                        format!(
                            "{v} is outside the joint's limits [{}, {}]",
                            j.lower, j.upper
                        ),
                    ));
                }
            }
        }
        let pose = &g.hand_pose;
        if !in_range(&pose.translation) {
            return Err(report_err(
                field("hand_pose.translation"),
                format!(
                    "{:?} is out of range (at most {MAX_NUMBER:e})",
                    pose.translation
                ),
            ));
        }
        let r = nalgebra::Matrix3::from_fn(|a, b| pose.rotation[a][b]);
        let off = (r.transpose() * r - nalgebra::Matrix3::identity())
            .abs()
            .max();
        if !(off <= ROTATION_TOLERANCE && r.determinant() > 0.0) {
            return Err(report_err(
                field("hand_pose.rotation"),
                format!(
                    "not a rotation (|RᵀR − I| = {off:e}, det R = {})",
                    r.determinant()
                ),
            ));
        }
        if whole_hand {
            // Whole-hand closing: any number of contacts per finger, in finger order, then
            // the palm's if it touches.
            let mut at = 0;
            for (ci, c) in g.contacts.iter().enumerate() {
                let index = fingers
                    .iter()
                    .position(|f| f.name() == c.by)
                    .or_else(|| (c.by == "palm").then_some(fingers.len()));
                match index {
                    Some(k) if k >= at && (k < fingers.len() || ci + 1 == g.contacts.len()) => {
                        at = k
                    }
                    _ => {
                        return Err(report_err(
                            field(&format!("contacts[{ci}].by")),
                            format!(
                                "`{}`: not a finger of the hand in finger order, or the palm last",
                                c.by
                            ),
                        ))
                    }
                }
            }
        } else {
            if g.contacts.len() != contacts_expected {
                return Err(report_err(
                    field("contacts"),
                    format!(
                        "{} contacts, the scene's grasps have {contacts_expected} (one per finger{})",
                        g.contacts.len(),
                        if problem.contact.palm {
                            " and the palm"
                        } else {
                            ""
                        }
                    ),
                ));
            }
            let names = fingers
                .iter()
                .map(|f| f.name())
                .chain(std::iter::once("palm"));
            for (ci, (c, name)) in g.contacts.iter().zip(names).enumerate() {
                if c.by != name {
                    return Err(report_err(
                        field(&format!("contacts[{ci}].by")),
                        format!("`{}`, expected `{name}`", c.by),
                    ));
                }
            }
        }
        for (ci, c) in g.contacts.iter().enumerate() {
            let tangents = c.tangents.map_or(Vec::new(), |[o, t]| [o, t].concat());
            if !(in_range(&c.position) && in_range(&tangents)) {
                return Err(report_err(
                    field(&format!("contacts[{ci}]")),
                    format!("a position or tangent is out of range (at most {MAX_NUMBER:e})"),
                ));
            }
        }
        // Unit normals, orthonormal tangents: what the quality criterion needs.
        if let Err(Error::Contact { by, source, .. }) = report_contacts(problem, g) {
            let ci = g.contacts.iter().position(|c| c.by == by).unwrap_or(0);
            return Err(report_err(
                field(&format!("contacts[{ci}]")),
                source.to_string(),
            ));
        }
    }
    for (ti, (t, st)) in report.tasks.iter().zip(&problem.tasks).enumerate() {
        let field = |f: &str| format!("tasks[{ti}].{f}");
        if let Some(o) = &t.optimum {
            if o.grasp >= n_grasps {
                return Err(report_err(
                    field("optimum.grasp"),
                    format!(
                        "grasp {} does not exist (the report has {n_grasps} grasps)",
                        o.grasp
                    ),
                ));
            }
            if !(o.q.is_finite() && o.q >= 0.0) {
                return Err(report_err(
                    field("optimum.q"),
                    format!("{} (Q is finite and ≥ 0)", o.q),
                ));
            }
            if o.critical.index >= st.samples().len() {
                return Err(report_err(
                    field("optimum.critical.index"),
                    format!(
                        "sample {} does not exist (the task has {} samples)",
                        o.critical.index,
                        st.samples().len()
                    ),
                ));
            }
        }
        if let Some(q) = &t.q_by_grasp {
            if q.len() != n_grasps {
                return Err(report_err(
                    field("q_by_grasp"),
                    format!("{} values, the report has {n_grasps} grasps", q.len()),
                ));
            }
            if let Some(k) = q
                .iter()
                .position(|v| v.is_some_and(|v| !(v.is_finite() && v >= 0.0)))
            {
                return Err(report_err(
                    field(&format!("q_by_grasp[{k}]")),
                    format!("{} (Q is finite and ≥ 0)", q[k].unwrap_or_default()),
                ));
            }
        }
    }
    for (ci, c) in report.cross.iter().enumerate() {
        if let Some(g) = c.grasp {
            if g >= n_grasps {
                return Err(report_err(
                    format!("cross[{ci}].grasp"),
                    format!("grasp {g} does not exist (the report has {n_grasps} grasps)"),
                ));
            }
        }
    }
    Ok(())
}

/// How far (relative to 1 + the joint's range) a reported joint value may lie outside the
/// joint's limits: the search's roots lie within them up to rounding.
pub const JOINT_SLACK: f64 = 1e-6;

/// The largest |RᵀR − I| entry of a reported rotation (the report writes 17 digits).
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// The contacts of a reported grasp: the scene's μ and f^U, the palm with its tangents.
pub fn report_contacts(problem: &Problem, g: &GraspReport) -> Result<Vec<GraspContact>, Error> {
    g.contacts
        .iter()
        .map(|c| {
            let gc = GraspContact::new(
                Point3::from(c.position),
                Vector3::from(c.normal),
                problem.contact.mu,
                problem.contact.f_max,
            );
            let gc = match (gc, c.tangents) {
                (Ok(gc), Some([o, t])) => gc.with_tangents(Vector3::from(o), Vector3::from(t)),
                (r, _) => r,
            };
            gc.map_err(|source| Error::Contact {
                grasp: g.id,
                by: c.by.clone(),
                source,
            })
        })
        .collect()
}

/// The settings of the quality criterion for the figures: the scene's, serial (the figures
/// parallelise over grasps), no σ of every sample.
pub fn figure_quality_settings(problem: &Problem) -> QualitySettings {
    QualitySettings {
        record_sigmas: false,
        parallel: false,
        ..quality_settings(&problem.contact)
    }
}

impl<'a> PlanData<'a> {
    /// Checks that `report` is a plan of `scene` (schema, name, settings, tasks, placements,
    /// hand) and computes Q of every grasp under every task, unless the report carries it
    /// (`q_by_grasp`, from `--all-q`).
    pub fn new(problem: &'a Problem, report: &'a Report) -> Result<PlanData<'a>, Error> {
        if report.schema != REPORT_SCHEMA {
            return Err(mismatch(format!(
                "report schema \"{}\", expected \"{REPORT_SCHEMA}\"",
                report.schema
            )));
        }
        if report.scene != problem.name {
            return Err(mismatch(format!(
                "the report is of scene \"{}\", the scene file is \"{}\"",
                report.scene, problem.name
            )));
        }
        let s = &report.settings;
        if s.mu != problem.contact.mu
            || s.f_max != problem.contact.f_max
            || s.palm_contact != problem.contact.palm
        {
            return Err(mismatch(
                "the report's mu, f_max or palm contact differ from the scene's",
            ));
        }
        let expect = contact_names(problem);
        if (expect.0, expect.1, expect.2)
            != (s.contact_model.as_str(), s.edges, s.tangent_basis.as_str())
        {
            return Err(mismatch(format!(
                "the report used contact model {} (edges {:?}, tangent basis {}), the scene gives {} (edges {:?}, tangent basis {})",
                s.contact_model, s.edges, s.tangent_basis, expect.0, expect.1, expect.2
            )));
        }
        if report.tasks.len() != problem.tasks.len() {
            return Err(mismatch(format!(
                "the report has {} tasks, the scene {}",
                report.tasks.len(),
                problem.tasks.len()
            )));
        }
        for (t, st) in report.tasks.iter().zip(&problem.tasks) {
            if t.name != st.name() || t.samples != st.samples().len() {
                return Err(mismatch(format!(
                    "report task \"{}\" ({} samples) is scene task \"{}\" ({} samples)",
                    t.name,
                    t.samples,
                    st.name(),
                    st.samples().len()
                )));
            }
        }
        let mut placements = Vec::new();
        for (i, set) in problem.placement_sets.iter().enumerate() {
            placements.extend(set.placements(i, &problem.hand.palm().point, &problem.object)?);
        }
        check_report(problem, report, placements.len())?;
        let contacts = report
            .grasps
            .iter()
            .map(|g| report_contacts(problem, g))
            .collect::<Result<Vec<_>, _>>()?;
        let settings = figure_quality_settings(problem);
        // The tasks whose Q of every grasp the report does not carry.
        let missing: Vec<usize> = report
            .tasks
            .iter()
            .enumerate()
            .filter(|(_, tr)| tr.q_by_grasp.is_none())
            .map(|(i, _)| i)
            .collect();
        // Q as `plan --all-q` computes it (one evaluator per grasp for every missing task).
        let computed: Vec<Vec<Option<f64>>> = if missing.is_empty() {
            Vec::new()
        } else {
            let tasks: Vec<&Task> = missing.iter().map(|&ti| &problem.tasks[ti]).collect();
            all_scans(&contacts, &settings, &tasks)?
                .iter()
                .map(|by_grasp| by_grasp.iter().map(|s| s.quality.value()).collect())
                .collect()
        };
        let q = report
            .tasks
            .iter()
            .enumerate()
            .map(|(ti, tr)| match missing.iter().position(|&m| m == ti) {
                Some(k) => computed[k].clone(),
                None => tr.q_by_grasp.clone().unwrap_or_default(),
            })
            .collect();
        Ok(PlanData {
            problem,
            report,
            placements,
            contacts,
            q,
        })
    }

    /// The grasps of task `task` that hold it, best first: the report's optimum, then by Q,
    /// ties by lower id.
    pub fn ranking(&self, task: usize) -> Vec<usize> {
        let optimum = self.report.tasks[task].optimum.as_ref().map(|o| o.grasp);
        let mut ids: Vec<usize> = (0..self.contacts.len())
            .filter(|&id| self.q[task][id].is_some() && Some(id) != optimum)
            .collect();
        ids.sort_by(|&a, &b| {
            self.q[task][a]
                .unwrap_or(f64::INFINITY)
                .total_cmp(&self.q[task][b].unwrap_or(f64::INFINITY))
                .then(a.cmp(&b))
        });
        optimum.into_iter().chain(ids).collect()
    }

    /// A legend text for a placement, e.g. "sphere S: φ = 0°, ψ = 180°, θ = 0°".
    pub fn placement_label(&self, index: usize) -> String {
        placement_label(self.problem, &self.placements[index])
    }
}

/// A number with at most `decimals` decimals, trailing zeros dropped.
pub fn short_number(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// The Greek letter of a placement parameter's name, or the name.
pub fn param_symbol(name: &str) -> &str {
    match name {
        "phi" => "φ",
        "psi" => "ψ",
        "theta" => "θ",
        other => other,
    }
}

/// Whether parameter `k` of a placement of `set` is a length (the radius φ of a disc patch);
/// the others are angles.
pub fn param_is_length(problem: &Problem, set: usize, k: usize) -> bool {
    k == 0 && matches!(problem.placement_sets[set].patch, Patch::Disc { .. })
}

/// Whether parameter `k` of a placement of `set` is a pose's index (of a pose patch).
pub fn param_is_index(problem: &Problem, set: usize, k: usize) -> bool {
    k == 0 && matches!(problem.placement_sets[set].patch, Patch::Poses { .. })
}

/// A parameter's axis label, `φ [rad]`, `φ [mm]` or `pose [index]`; empty for the empty
/// parameter of a pose patch.
pub fn param_axis_label(problem: &Problem, set: usize, k: usize, name: &str) -> String {
    if name.is_empty() {
        String::new()
    } else if param_is_index(problem, set, k) {
        format!("{} [index]", param_symbol(name))
    } else if param_is_length(problem, set, k) {
        format!("{} [{}]", param_symbol(name), problem.length_unit.symbol())
    } else {
        format!("{} [rad]", param_symbol(name))
    }
}

/// A parameter value in display units: degrees for angles, the scene's unit for lengths,
/// a pose's index as an integer.
pub fn param_text(problem: &Problem, set: usize, k: usize, value: f64) -> String {
    if param_is_index(problem, set, k) {
        format!("{value}")
    } else if param_is_length(problem, set, k) {
        format!(
            "{} {}",
            short_number(value, 2),
            problem.length_unit.symbol()
        )
    } else {
        format!("{}°", short_number(value.to_degrees(), 2))
    }
}

/// A legend text for a placement.
pub fn placement_label(problem: &Problem, p: &Placement) -> String {
    let params: Vec<String> = p
        .params
        .iter()
        .enumerate()
        .filter(|(_, (name, _))| !name.is_empty())
        .map(|(k, (name, v))| {
            format!(
                "{} = {}",
                param_symbol(name),
                param_text(problem, p.set, k, *v)
            )
        })
        .collect();
    format!(
        "{}: {}",
        problem.placement_sets[p.set].name,
        params.join(", ")
    )
}

/// The hull of `points`, named `name`: faces of up to 4 corners fanned from a corner, larger
/// faces fanned about their centroid (an added vertex).
pub fn hull_mesh(name: &str, points: &[Point3]) -> Result<MeshView, Error> {
    let hull = ConvexPolytope::from_points(points).map_err(|source| Error::Geometry {
        what: name.to_string(),
        source,
    })?;
    let mut vertices: Vec<[f64; 3]> = hull.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
    let mut triangles = Vec::new();
    for f in 0..hull.faces().len() {
        let v = hull.face_vertices(f);
        if v.len() <= 4 {
            for k in 1..v.len().saturating_sub(1) {
                triangles.push([v[0] as u32, v[k] as u32, v[k + 1] as u32]);
            }
        } else {
            // A large face (a disc cap): a fan about its centroid, without slivers.
            let n = v.len() as f64;
            let c = v.iter().fold([0.0; 3], |acc, &i| {
                let p = hull.vertices()[i];
                [acc[0] + p.x / n, acc[1] + p.y / n, acc[2] + p.z / n]
            });
            let ci = vertices.len() as u32;
            vertices.push(c);
            for k in 0..v.len() {
                triangles.push([ci, v[k] as u32, v[(k + 1) % v.len()] as u32]);
            }
        }
    }
    Ok(MeshView {
        name: name.to_string(),
        vertices: vertices.into_iter().map(rounded).collect(),
        triangles,
    })
}

/// Significant digits of the mesh vertex coordinates in [`ViewData`] (and so in `view.json`
/// and `view.html`): a relative resolution of 10⁻⁵, far below a pixel of any figure, and
/// less than half the digits of a full `f64`, so the files are less than half the size.
pub const VERTEX_DIGITS: i32 = 6;

/// `v` rounded to `digits` significant digits (the double nearest that decimal, so JSON
/// writes it as the decimal and reads back the same double). Zero, non-finite values and
/// magnitudes beyond 10^±(22 − digits) (where the power of ten is not exact) are kept as
/// they are.
pub fn round_significant(v: f64, digits: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let k = digits - 1 - v.abs().log10().floor() as i32;
    match k {
        0..=22 => {
            let s = 10f64.powi(k);
            (v * s).round() / s
        }
        -22..=-1 => {
            let s = 10f64.powi(-k);
            (v / s).round() * s
        }
        _ => v,
    }
}

/// A vertex with [`VERTEX_DIGITS`] significant digits per coordinate.
fn rounded(p: [f64; 3]) -> [f64; 3] {
    p.map(|c| round_significant(c, VERTEX_DIGITS))
}

/// Minimum spacing of a part's support points, relative to its bounding radius: support
/// points of directions in one normal cone coincide (a polytope's corner) or crowd (the rim
/// of a frustum); closer points add slivers, not shape.
pub const POINT_SPACING: f64 = 0.05;

/// `points` thinned greedily (in order) so that no two kept points are closer than `spacing`.
pub fn thinned(points: &[Point3], spacing: f64) -> Vec<Point3> {
    let s2 = spacing * spacing;
    let mut kept: Vec<Point3> = Vec::with_capacity(points.len());
    for p in points {
        if kept.iter().all(|q| (p - q).norm_squared() >= s2) {
            kept.push(*p);
        }
    }
    kept
}

/// The mesh of an object part (with its rounding), in the object frame.
pub fn part_mesh(part: &Part, directions: &[Vector3]) -> Result<MeshView, Error> {
    let points: Vec<Point3> = directions
        .iter()
        .map(|d| part.shape.support_point(&part.pose, d) + d * part.rounding)
        .collect();
    let spacing = POINT_SPACING * (part.shape.bounding_radius() + part.rounding);
    // A part thinner than the spacing (a slab of a decomposed mesh's wall) would thin to a
    // flat point set: it keeps every support point instead.
    hull_mesh(&part.name, &thinned(&points, spacing)).or_else(|_| hull_mesh(&part.name, &points))
}

/// The mesh of a fingertip in its link frame.
pub fn tip_mesh(name: &str, tip: &Fingertip, directions: &[Vector3]) -> Result<MeshView, Error> {
    let points: Vec<Point3> = match tip {
        Fingertip::Ball { center, radius } => {
            directions.iter().map(|d| center + d * *radius).collect()
        }
        Fingertip::Shape { shape, pose } => directions
            .iter()
            .map(|d| shape.support_point(pose, d))
            .collect(),
    };
    hull_mesh(name, &points)
}

fn transformed(mesh: &MeshView, iso: &Isometry3) -> MeshView {
    MeshView {
        name: mesh.name.clone(),
        vertices: mesh
            .vertices
            .iter()
            .map(|v| {
                let p = iso * Point3::from(*v);
                rounded([p.x, p.y, p.z])
            })
            .collect(),
        triangles: mesh.triangles.clone(),
    }
}

fn to_array(p: &Point3) -> [f64; 3] {
    [p.x, p.y, p.z]
}

/// The hand of `scene` at `object_from_hand` with joint values `joints` (per finger), the
/// meshes of the fingertips (and of the links and the palm, for a hand with link geometry)
/// given in their link frames.
pub fn hand_view(
    problem: &Problem,
    object_from_hand: &Isometry3,
    joints: &[Vec<f64>],
    meshes: &SceneMeshes,
) -> HandView {
    let tips = &meshes.tips;
    let hand = &problem.hand;
    let palm_point = hand.palm().point;
    let axis = if palm_point.coords.norm() > 0.0 {
        palm_point.coords.normalize()
    } else {
        Vector3::z()
    };
    let u = if axis.x.abs() < 0.9 {
        axis.cross(&Vector3::x()).normalize()
    } else {
        axis.cross(&Vector3::y()).normalize()
    };
    let v = axis.cross(&u);
    let tip_radius = hand
        .fingers()
        .iter()
        .map(|f| f.tip().bounding_radius())
        .fold(f64::INFINITY, f64::min);
    let palm_radius = if palm_point.coords.norm() > 0.0 {
        0.3 * palm_point.coords.norm()
    } else {
        tip_radius
    };
    let mut vertices = vec![rounded(to_array(&(object_from_hand * palm_point)))];
    for k in 0..PALM_SIDES {
        let a = std::f64::consts::TAU * k as f64 / PALM_SIDES as f64;
        let p = palm_point + (u * a.cos() + v * a.sin()) * palm_radius;
        vertices.push(rounded(to_array(&(object_from_hand * p))));
    }
    // Counter-clockwise about the axle: seen from the object (beyond the palm), outside.
    let triangles = (0..PALM_SIDES as u32)
        .map(|k| [0, 1 + k, 1 + (k + 1) % PALM_SIDES as u32])
        .collect();
    let mut links = Vec::new();
    let mut tip_meshes = Vec::new();
    let mut bodies: Vec<MeshView> = meshes
        .palm
        .iter()
        .map(|m| transformed(m, object_from_hand))
        .collect();
    for (fi, ((finger, values), tip)) in hand.fingers().iter().zip(joints).zip(tips).enumerate() {
        let mut acc = Isometry3::identity();
        let mut line = Vec::new();
        let mut frames = vec![acc];
        for (j, &qv) in finger.joints().iter().zip(values) {
            line.push(to_array(
                &(object_from_hand * Point3::from((acc * j.origin).translation.vector)),
            ));
            acc *= j.transform(qv);
            frames.push(acc);
        }
        if let Some(pieces) = meshes.links.get(fi) {
            for (link, mesh) in pieces {
                let k = finger.links()[*link].joints;
                bodies.push(transformed(mesh, &(object_from_hand * frames[k])));
            }
        }
        line.push(to_array(
            &(object_from_hand * (acc * finger.tip().reference_point())),
        ));
        links.push(line);
        tip_meshes.push(transformed(tip, &(object_from_hand * acc)));
    }
    HandView {
        palm: MeshView {
            name: "palm".into(),
            vertices,
            triangles,
        },
        axle: [
            to_array(&(object_from_hand * Point3::origin())),
            to_array(&(object_from_hand * palm_point)),
        ],
        links,
        link_radius: 0.15 * tip_radius,
        tips: tip_meshes,
        bodies,
    }
}

/// The meshes of a scene that do not depend on the plan: the object's parts (in the object
/// frame) and the fingertips (in their link frames), in scene order.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneMeshes {
    /// One mesh per object part: its visible surface in the union of the parts
    /// ([`crate::union::visible_surface`]).
    pub object: Vec<MeshView>,
    /// One mesh per finger's tip, in its link frame.
    pub tips: Vec<MeshView>,
    /// A hand with link geometry: per finger, every convex piece of its links as (link
    /// index, mesh in the link's frame); empty for a fingertip-only hand.
    pub links: Vec<Vec<(usize, MeshView)>>,
    /// A hand with link geometry: every convex piece of the palm, in the hand frame.
    pub palm: Vec<MeshView>,
}

/// Tessellates the scene's parts and fingertips, in parallel (the first error in scene
/// order is returned), and cuts the parts to the surface of their union.
pub fn scene_meshes(problem: &Problem) -> Result<SceneMeshes, Error> {
    let dirs = fibonacci_directions(PART_DIRECTIONS);
    let tip_dirs = fibonacci_directions(TIP_DIRECTIONS);
    let (object, tips) = rayon::join(
        || {
            problem
                .object
                .parts()
                .par_iter()
                .map(|p| part_mesh(p, &dirs))
                .collect::<Vec<_>>()
        },
        || {
            // Equal tips (the paper's three equal balls) are tessellated once, then renamed.
            let fingers = problem.hand.fingers();
            let first_equal: Vec<usize> = fingers
                .iter()
                .enumerate()
                .map(|(i, f)| {
                    fingers[..i]
                        .iter()
                        .position(|g| same_tip(g.tip(), f.tip()))
                        .unwrap_or(i)
                })
                .collect();
            let unique: Vec<Option<Result<MeshView, Error>>> = fingers
                .par_iter()
                .enumerate()
                .map(|(i, f)| {
                    (first_equal[i] == i)
                        .then(|| tip_mesh(&format!("{} tip", f.name()), f.tip(), &tip_dirs))
                })
                .collect();
            // In finger order, so the first error is the first tip's that fails.
            let mut meshes: Vec<MeshView> = Vec::with_capacity(fingers.len());
            for (i, (f, m)) in fingers.iter().zip(unique).enumerate() {
                let mesh = match m {
                    Some(m) => m?,
                    None => MeshView {
                        name: format!("{} tip", f.name()),
                        ..meshes[first_equal[i]].clone()
                    },
                };
                meshes.push(mesh);
            }
            Ok::<_, Error>(meshes)
        },
    );
    let object: Vec<MeshView> = object.into_iter().collect::<Result<_, _>>()?;
    let hand = &problem.hand;
    let tip_dirs = &tip_dirs;
    let links = hand
        .fingers()
        .iter()
        .map(|f| {
            f.links()
                .iter()
                .enumerate()
                .flat_map(|(li, l)| {
                    l.shapes.iter().enumerate().map(move |(pi, piece)| {
                        tip_mesh(&format!("{} {} {pi}", f.name(), l.name), piece, tip_dirs)
                            .map(|m| (li, m))
                    })
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    let palm = hand
        .palm_links()
        .iter()
        .flat_map(|l| {
            l.shapes
                .iter()
                .enumerate()
                .map(|(pi, piece)| tip_mesh(&format!("palm {} {pi}", l.name), piece, tip_dirs))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(SceneMeshes {
        object: crate::union::visible_surface(&object, rounded),
        tips: tips?,
        links,
        palm,
    })
}

/// Whether two fingertips are the same shape at the same place in their link frames, so
/// that their meshes are equal: balls of equal centre and radius, or one shared shape at
/// equal poses.
fn same_tip(a: &Fingertip, b: &Fingertip) -> bool {
    match (a, b) {
        (
            Fingertip::Ball { center, radius },
            Fingertip::Ball {
                center: c2,
                radius: r2,
            },
        ) => center == c2 && radius == r2,
        (
            Fingertip::Shape { shape, pose },
            Fingertip::Shape {
                shape: s2,
                pose: p2,
            },
        ) => std::sync::Arc::ptr_eq(shape, s2) && pose == p2,
        _ => false,
    }
}

/// The drawable scene: the object, and for every task its best `best_n` grasps (the
/// optimum first) with the hand at their poses.
pub fn view_data(data: &PlanData, best_n: usize) -> Result<ViewData, Error> {
    view_data_with(data, scene_meshes(data.problem)?, best_n)
}

/// [`view_data`] from the scene's meshes, computed beforehand ([`scene_meshes`], which
/// needs no Q and so can run alongside [`PlanData::new`]).
pub fn view_data_with(
    data: &PlanData,
    meshes: SceneMeshes,
    best_n: usize,
) -> Result<ViewData, Error> {
    let problem = data.problem;
    let report = data.report;
    let object = meshes.object.clone();
    let frictionless = report.settings.contact_model == "frictionless";
    let half_angle = if frictionless {
        0.0
    } else {
        problem.contact.mu.atan()
    };
    let arrow_length = 0.4 * problem.object.bounding_radius();
    let tasks = report
        .tasks
        .iter()
        .enumerate()
        .map(|(ti, tr)| {
            let grasps = data
                .ranking(ti)
                .into_iter()
                .take(best_n)
                .enumerate()
                .map(|(rank, id)| {
                    let g = &report.grasps[id];
                    GraspView {
                        id,
                        rank: rank + 1,
                        q: data.q[ti][id],
                        placement: data.placement_label(g.placement_index),
                        hand: hand_view(problem, &g.hand_pose.to_isometry(), &g.joints, &meshes),
                        contacts: g
                            .contacts
                            .iter()
                            .map(|c| ContactView {
                                by: c.by.clone(),
                                position: c.position,
                                normal: c.normal,
                                cone_half_angle: half_angle,
                                arrow_length,
                            })
                            .collect(),
                    }
                })
                .collect();
            TaskView {
                name: tr.name.clone(),
                kind: tr.kind.clone(),
                grasps,
            }
        })
        .collect::<Vec<_>>();
    let mut all: Vec<[f64; 3]> = object
        .iter()
        .flat_map(|m| m.vertices.iter().copied())
        .collect();
    for t in &tasks {
        for g in &t.grasps {
            all.extend(g.hand.palm.vertices.iter().copied());
            all.extend(g.hand.axle.iter().copied());
            all.extend(g.hand.links.iter().flatten().copied());
            all.extend(g.hand.tips.iter().flat_map(|m| m.vertices.iter().copied()));
            all.extend(
                g.hand
                    .bodies
                    .iter()
                    .flat_map(|m| m.vertices.iter().copied()),
            );
        }
    }
    let (center, radius) = bounding_ball(&all);
    Ok(ViewData {
        schema: VIEW_SCHEMA.to_string(),
        scene: problem.name.clone(),
        length_unit: problem.length_unit.symbol().to_string(),
        object,
        center,
        radius,
        tasks,
    })
}

/// The centre of the bounding box of `points` and the radius of the ball about it that
/// contains them.
pub fn bounding_ball(points: &[[f64; 3]]) -> ([f64; 3], f64) {
    if points.is_empty() {
        return ([0.0; 3], 0.0);
    }
    let mut lo = [f64::MAX; 3];
    let mut hi = [f64::MIN; 3];
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let c = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
    let r = points
        .iter()
        .map(|p| ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2)).sqrt())
        .fold(0.0, f64::max);
    (c, r)
}

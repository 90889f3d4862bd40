//! The scene file (TOML, schema `grasplan-scene/1`): the object, the hand, the placements, the
//! contact model and the tasks of one planning problem.
//!
//! ```toml
//! schema = "grasplan-scene/1"
//! name = "bulb"
//! units = { length = "mm", angle = "deg" }   # every length and angle in this file
//! hand = "hands/paper_hand.toml"             # relative to this file
//!
//! [object]                                   # inline parts, or `file = "bulb.object.toml"`
//! [[object.part]]
//! name = "sphere"
//! shape = { kind = "ball", radius = 20 }
//! [[object.mesh]]                            # and/or meshes (see `files::object`)
//! name = "mug"
//! file = "meshes/mug.obj"
//!
//! [[placements]]                             # see `files::placement`
//! ...
//!
//! [search]
//! coupling_tolerance = 1e-3                  # radians, on max |β_i − β_j| (not converted)
//! order = "best-first"                       # Algorithm 3's order: best-first | paper
//! closing = "auto"                           # auto | first-contact | all-roots (the paper's)
//! approach = "to-contact"                    # first contact: to-contact | as-placed
//! standoff = 0                               # first contact: back-off after the approach
//! distal = "stop"                            # first contact: stop | continue (distal joints
//!                                            #   close on after a link touched)
//! contact_tolerance = 1e-6                   # first contact: of the hand's outer radius
//!
//! [contact]
//! model = "linearized"                       # linearized | exact | frictionless | soft_finger
//! edges = 10                                 # linearized, soft_finger
//! torsion_coefficient = 0                    # soft_finger (length unit)
//! mu = 0.2
//! f_max = 10                                 # N
//! tangent_basis = "paper"                    # paper | centroid
//! palm = true                                # the palm is a contact like the fingertips
//!
//! [[task]]
//! name = "a"
//! kind = "trajectory"                        # trajectory | table | box | vertices | motion
//! period = 5                                 # s
//! samples = 500
//! wrench = ["0.5*cos(2.4*pi*t) + 10", "...", "...", "...", "...", "..."]  # N, N·length
//! ```
//!
//! Tasks: `trajectory` {period, samples, wrench = six formulas in t}; `table` {file = CSV with
//! header `t,fx,fy,fz,mx,my,mz`}; `box` {lower, upper: six limits each}; `vertices`
//! {vertices: list of six-component wrenches}. Forces in N, moments in N·(length unit).
//!
//! A `motion` task gives the object's motion instead of its wrench; the wrench follows by
//! Newton–Euler ([`crate::task::motion`]), sampled at t_k = k·period/samples:
//!
//! ```toml
//! [[task]]
//! name = "lift and pour"
//! kind = "motion"
//! period = 4                                 # s
//! samples = 400
//! gravity = [0, 0, -9810]                    # world frame, length unit/s² (9.81 m/s² in mm)
//! mass = { density = 2400 }                  # kg/m³, of the object's solid
//! # mass = { mass = 0.3, center = [0, 0, 25], inertia = [[60, 0, 0], [0, 60, 0], [0, 0, 40]] }
//! #                                          # kg, length unit, kg·length² about the centre
//! pivot = "center_of_mass"                   # or [x, y, z] in F_O (default the origin)
//! position = ["0", "0", "750*t^2"]           # the pivot in the world frame (length unit)
//! rotation = ["0", "45*(1 - cos(0.25*pi*t))", "0"]  # rotation vector (angle unit)
//! ```
//!
//! or, instead of `position` and `rotation`, points interpolated by cubic splines (position,
//! and rotation vector relative to the first point):
//!
//! ```toml
//! ends = "rest"                              # rest (zero velocity) | natural (zero acceleration)
//! [[task.point]]
//! t = 0                                      # s; the first point at 0, the last ≥ period
//! position = [0, 0, 0]                       # the pivot in the world frame (length unit)
//! rotation = [0, 0, 0]                       # world_from_object, rotation vector (angle unit)
//! ```
//!
//! The pose is world_from_object: R(t) = exp([r(t)]×), the pivot (a point fixed in F_O) at
//! `position`. Formulas are in `t` (s) like a trajectory's; their values are lengths in the
//! scene's unit and angles in its angle unit (trigonometric functions still take radians);
//! they are differentiated twice symbolically, so functions without a derivative (`abs`,
//! `signum`, `round`, ...) are errors. `mass.density` takes the object's solid: each mesh's
//! own closed surface (not its convex parts) and each primitive part's closed form, summed;
//! parts that overlap count twice (a warning names the pairs whose bounding boxes meet); a
//! rounded part or mesh has no closed form (give the values instead). Given values are
//! checked: mass > 0, inertia symmetric with principal moments ≥ 0 satisfying the triangle
//! inequality.

use super::limits::{MAX_EDGES, MAX_NUMBER, MAX_PLACEMENTS, MAX_SAMPLES};
use super::object::{
    build_object, load_object, units_hint, BuiltObject, MeshContext, MeshEntryFile, ObjectSolid,
    PartFile,
};
use super::placement::PlacementFile;
use super::{parse_toml, read, FileError, LengthUnit, Units};
use crate::contact::ContactModel;
use crate::contact::TangentBasis;
use crate::feasible::{Approach, Closing, Distal, FeasibleSettings};
use crate::geometry::{Point3, Vector3};
use crate::mass::{MassError, MassProperties};
pub use crate::problem::ContactSettings;
use crate::problem::Problem;
use crate::quality::SearchOrder;
use crate::task::motion::{FormulaPath, MotionPath, MotionPoint, PointPath, SplineEnds};
use crate::task::{Motion, SampleAt, Task, TaskError};
use nalgebra::Matrix3;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The schema identifier of scene files.
pub const SCENE_SCHEMA: &str = "grasplan-scene/1";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    schema: String,
    name: String,
    units: Units,
    hand: String,
    object: ObjectSection,
    placements: Vec<PlacementFile>,
    #[serde(default)]
    search: SearchSection,
    contact: ContactSection,
    #[serde(default)]
    task: Vec<TaskFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectSection {
    file: Option<String>,
    #[serde(default)]
    part: Vec<PartFile>,
    #[serde(default)]
    mesh: Vec<MeshEntryFile>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchSection {
    coupling_tolerance: Option<f64>,
    #[serde(default)]
    order: SearchOrder,
    #[serde(default)]
    closing: ClosingFile,
    #[serde(default)]
    approach: ApproachFile,
    #[serde(default)]
    distal: DistalFile,
    standoff: Option<f64>,
    contact_tolerance: Option<f64>,
}

#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
enum ClosingFile {
    #[default]
    Auto,
    AllRoots,
    FirstContact,
}

#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
enum DistalFile {
    #[default]
    Stop,
    Continue,
}

#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
enum ApproachFile {
    #[default]
    ToContact,
    AsPlaced,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
enum ModelFile {
    Linearized,
    Exact,
    Frictionless,
    SoftFinger,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactSection {
    model: ModelFile,
    edges: Option<usize>,
    torsion_coefficient: Option<f64>,
    mu: f64,
    f_max: f64,
    #[serde(default)]
    tangent_basis: TangentBasis,
    #[serde(default = "yes")]
    palm: bool,
}

fn yes() -> bool {
    true
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub(crate) enum TaskFile {
    Trajectory {
        name: String,
        period: f64,
        samples: usize,
        wrench: Vec<String>,
    },
    Table {
        name: String,
        file: String,
    },
    Box {
        name: String,
        lower: [f64; 6],
        upper: [f64; 6],
    },
    Vertices {
        name: String,
        vertices: Vec<[f64; 6]>,
    },
    Motion {
        name: String,
        period: f64,
        samples: usize,
        gravity: [f64; 3],
        pivot: Option<PivotFile>,
        position: Option<Vec<String>>,
        rotation: Option<Vec<String>>,
        #[serde(default)]
        point: Vec<MotionPointFile>,
        ends: Option<EndsFile>,
        mass: MassFile,
    },
}

/// `pivot`: a point of F_O, or the centre of mass.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(crate) enum PivotFile {
    Point([f64; 3]),
    Named(String),
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum EndsFile {
    Rest,
    Natural,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MotionPointFile {
    t: f64,
    position: [f64; 3],
    #[serde(default)]
    rotation: [f64; 3],
}

/// `mass`: `{ density }` (kg/m³, of the object's solid) or `{ mass, center, inertia }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MassFile {
    density: Option<f64>,
    mass: Option<f64>,
    center: Option<[f64; 3]>,
    inertia: Option<[[f64; 3]; 3]>,
}

/// What the tasks of a file need to know besides their entries.
pub(crate) struct TaskContext<'a> {
    /// The file's length unit.
    pub length_unit: LengthUnit,
    /// Radians per angle unit of the file.
    pub angle: f64,
    /// The object's solid (`None` in a file without an object).
    pub solid: Option<&'a ObjectSolid>,
    /// Non-fatal problems of the tasks (parts that may overlap under a density), filled by
    /// [`build_tasks`].
    pub warnings: Vec<String>,
}

impl TaskFile {
    fn name(&self) -> &str {
        match self {
            TaskFile::Trajectory { name, .. }
            | TaskFile::Table { name, .. }
            | TaskFile::Box { name, .. }
            | TaskFile::Vertices { name, .. }
            | TaskFile::Motion { name, .. } => name,
        }
    }
}

/// Values given on the command line, which win over the scene's.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SceneOverrides {
    /// `search.coupling_tolerance` \[rad\].
    pub coupling_tolerance: Option<f64>,
    /// `contact.tangent_basis`.
    pub tangent_basis: Option<TangentBasis>,
    /// `contact.model` (with its edges).
    pub model: Option<ContactModel>,
    /// The edges of the linearised cones of the model (the scene's, or `model`): an error
    /// for a model without edges (`exact`, `frictionless`).
    pub edges: Option<usize>,
    /// `samples` of every trajectory task given by formulas and every motion task.
    pub samples: Option<usize>,
}

/// A loaded, validated scene: the [`Problem`] it describes (everything converted to the
/// scene's length unit and radians), and where it came from.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene file.
    pub path: PathBuf,
    /// The angle unit the scene file was written in (values are stored in radians).
    pub angle_unit: super::AngleUnit,
    /// The hand file it was loaded from.
    pub hand_path: PathBuf,
    /// The problem.
    pub problem: Problem,
}

/// The decomposition cache directory beside a scene file.
pub fn cache_dir(scene_path: &Path) -> PathBuf {
    scene_path
        .parent()
        .unwrap_or(Path::new("."))
        .join(crate::mesh::cache::DIR_NAME)
}

/// An error about `field` of the scene file (its line is found from the field when the
/// error leaves [`load_scene`]).
fn field_err(path: &Path, field: impl Into<String>, msg: impl Into<String>) -> FileError {
    FileError::field(path, field, msg)
}

/// Loads a scene file and everything it names (hand file, object file, CSV tables), applying
/// `overrides`.
pub fn load_scene(path: &Path, overrides: &SceneOverrides) -> Result<Scene, FileError> {
    let text = read(path)?;
    let (file, doc) = parse_toml::<SceneFile>(path, &text)?;
    build_scene(path, file, overrides).map_err(|e| doc.locate(path, e))
}

/// Loads the scene file `template` with its object replaced by one mesh (`mesh`, its
/// coordinates × `scale` in the template's length unit; relative to the working directory)
/// and its name by `name`: every object of a dataset planned with one hand, placements,
/// contact model and tasks ([`super::batch`]). The template's own object is ignored, but it
/// must be valid TOML like the rest.
pub fn load_scene_with_mesh(
    template: &Path,
    name: &str,
    mesh: &Path,
    scale: f64,
    overrides: &SceneOverrides,
) -> Result<Scene, FileError> {
    let text = read(template)?;
    let (mut file, doc) = parse_toml::<SceneFile>(template, &text)?;
    let mesh_file = std::path::absolute(mesh).unwrap_or_else(|_| mesh.to_path_buf());
    file.name = name.to_string();
    file.object = ObjectSection {
        file: None,
        part: Vec::new(),
        mesh: vec![MeshEntryFile {
            name: name.to_string(),
            file: mesh_file.display().to_string(),
            scale,
            pose: Default::default(),
            rounding: 0.0,
            decomposition: Default::default(),
            memory: None,
        }],
    };
    build_scene(template, file, overrides).map_err(|e| doc.locate(template, e))
}

/// [`load_scene_with_mesh`] with a mesh built in code (validated by
/// [`crate::mesh::TriMesh::from_raw`], with its notes): the template scene with `mesh` ×
/// `scale` as its object, named `name`, decomposed with the default settings and no cache.
/// `label` stands for the mesh's file in messages and in the report (e.g. `<arrays>`).
/// The tasks are the template's, computed for this object (a motion task's mass and
/// inertia from its volume).
///
/// # Errors
/// As [`load_scene_with_mesh`]; a mesh that cannot be decomposed names `label`.
pub fn load_scene_with_trimesh(
    template: &Path,
    name: &str,
    label: &str,
    mesh: std::sync::Arc<(crate::mesh::TriMesh, crate::mesh::MeshNotes)>,
    scale: f64,
    overrides: &SceneOverrides,
) -> Result<Scene, FileError> {
    let text = read(template)?;
    let (mut file, doc) = parse_toml::<SceneFile>(template, &text)?;
    file.name = name.to_string();
    file.object = ObjectSection {
        file: None,
        part: Vec::new(),
        mesh: vec![MeshEntryFile {
            name: name.to_string(),
            file: label.to_string(),
            scale,
            pose: Default::default(),
            rounding: 0.0,
            decomposition: Default::default(),
            memory: Some(mesh),
        }],
    };
    build_scene(template, file, overrides).map_err(|e| doc.locate(template, e))
}

fn build_scene(
    path: &Path,
    file: SceneFile,
    overrides: &SceneOverrides,
) -> Result<Scene, FileError> {
    if file.schema != SCENE_SCHEMA {
        return Err(field_err(
            path,
            "schema",
            format!("expected \"{SCENE_SCHEMA}\", found \"{}\"", file.schema),
        ));
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let unit = file.units.length;
    let a = file.units.angle.radians();

    // Hand.
    let hand_path = dir.join(&file.hand);
    if !hand_path.is_file() {
        return Err(field_err(
            path,
            "hand",
            format!("hand file {} does not exist", hand_path.display()),
        ));
    }
    let (hand, hand_warnings) = super::hand::load_any_hand(&hand_path, unit)?;

    // Object.
    let cache = cache_dir(path);
    let has_inline = !(file.object.part.is_empty() && file.object.mesh.is_empty());
    let BuiltObject {
        object,
        meshes,
        mut warnings,
        solid,
    } = match (&file.object.file, has_inline) {
        (Some(f), false) => {
            let p = dir.join(f);
            if !p.is_file() {
                return Err(field_err(
                    path,
                    "object.file",
                    format!("object file {} does not exist", p.display()),
                ));
            }
            load_object(&p, unit, Some(&cache))?
        }
        (None, true) => build_object(
            path,
            &file.object.part,
            &file.object.mesh,
            1.0,
            a,
            "object",
            MeshContext {
                dir,
                cache_dir: Some(&cache),
            },
        )?,
        (Some(_), true) => {
            return Err(field_err(
                path,
                "object",
                "give either `file` or `part`/`mesh` entries, not both",
            ))
        }
        (None, false) => {
            return Err(field_err(
                path,
                "object",
                "an object needs `file` or at least one `[[object.part]]` or `[[object.mesh]]`",
            ))
        }
    };
    warnings.extend(hand_warnings);
    let reach = hand.reach();
    warnings.extend(meshes.iter().filter_map(|m| units_hint(m, reach, unit)));

    // Placements.
    if file.placements.is_empty() {
        return Err(FileError::field(
            path,
            "placements",
            "at least one `[[placements]]` is needed",
        ));
    }
    let placement_sets = file
        .placements
        .iter()
        .enumerate()
        .map(|(i, p)| p.to_set(path, i, 1.0, a))
        .collect::<Result<Vec<_>, _>>()?;
    let mut total = 0usize;
    for (i, set) in placement_sets.iter().enumerate() {
        total = total.saturating_add(super::placement::placement_count(set));
        if total > MAX_PLACEMENTS {
            return Err(FileError::field(
                path,
                format!("placements[{i}]"),
                format!(
                    "the placement sets up to this one have {total} placements, more than the \
                     limit of {MAX_PLACEMENTS}"
                ),
            ));
        }
    }
    for (i, set) in placement_sets.iter().enumerate() {
        set.placements(i, &hand.palm().point, &object)
            .map_err(|e| field_err(path, format!("placements[{i}]"), e.to_string()))?;
    }

    // Search settings.
    let mut feasible = FeasibleSettings::default();
    if let Some(t) = overrides
        .coupling_tolerance
        .or(file.search.coupling_tolerance)
    {
        feasible.coupling_tolerance = t;
    }
    feasible.closing = match file.search.closing {
        ClosingFile::Auto => Closing::Auto,
        ClosingFile::AllRoots => Closing::AllRoots,
        ClosingFile::FirstContact => Closing::FirstContact,
    };
    feasible.approach = match file.search.approach {
        ApproachFile::ToContact => Approach::ToContact,
        ApproachFile::AsPlaced => Approach::AsPlaced,
    };
    feasible.distal = match file.search.distal {
        DistalFile::Stop => Distal::Stop,
        DistalFile::Continue => Distal::Continue,
    };
    if let Some(x) = file.search.standoff {
        feasible.standoff = x;
    }
    if let Some(x) = file.search.contact_tolerance {
        feasible.contact_tolerance = x;
    }
    if let Err(e) = feasible.validate() {
        let name = match &e {
            crate::feasible::FeasibleError::BadSetting { name, .. } => *name,
            _ => "coupling_tolerance",
        };
        return Err(field_err(path, format!("search.{name}"), e.to_string()));
    }
    if feasible.closing_for(&hand) == Closing::FirstContact && !hand.has_link_geometry() {
        return Err(field_err(
            path,
            "search.closing",
            "first-contact closing needs the hand's link geometry; this hand has fingertips \
             only (a grasplan hand file, or a manifest with `geometry = \"fingertips\"`)",
        ));
    }

    // Contact model.
    let c = &file.contact;
    let model = match c.model {
        ModelFile::Linearized => ContactModel::LinearizedFriction {
            edges: c.edges.unwrap_or(10),
        },
        ModelFile::Exact => ContactModel::ExactCone,
        ModelFile::Frictionless => ContactModel::Frictionless,
        ModelFile::SoftFinger => ContactModel::SoftFinger {
            edges: c.edges.unwrap_or(10),
            torsion_coefficient: c.torsion_coefficient.unwrap_or(0.0),
        },
    };
    if c.edges.is_some() && !matches!(c.model, ModelFile::Linearized | ModelFile::SoftFinger) {
        return Err(field_err(
            path,
            "contact.edges",
            "only for `linearized` and `soft_finger`",
        ));
    }
    if c.torsion_coefficient.is_some() && c.model != ModelFile::SoftFinger {
        return Err(field_err(
            path,
            "contact.torsion_coefficient",
            "only for `soft_finger`",
        ));
    }
    let mut model = overrides.model.unwrap_or(model);
    if let Some(n) = overrides.edges {
        match &mut model {
            ContactModel::LinearizedFriction { edges } | ContactModel::SoftFinger { edges, .. } => {
                *edges = n
            }
            ContactModel::ExactCone | ContactModel::Frictionless => {
                return Err(field_err(
                    path,
                    "contact.edges",
                    format!(
                        "cannot set {n} edges: the contact model `{}` has no linearised cone",
                        match model {
                            ContactModel::ExactCone => "exact",
                            _ => "frictionless",
                        }
                    ),
                ))
            }
        }
    }
    model
        .validate()
        .map_err(|e| field_err(path, "contact.model", e.to_string()))?;
    check_edges(&model).map_err(|e| FileError::field(path, "contact.edges", e))?;
    if !(c.mu.is_finite() && c.mu >= 0.0) {
        return Err(field_err(
            path,
            "contact.mu",
            format!("must be finite and ≥ 0, got {}", c.mu),
        ));
    }
    if !(c.f_max.is_finite() && c.f_max > 0.0) {
        return Err(field_err(
            path,
            "contact.f_max",
            format!("must be finite and > 0, got {}", c.f_max),
        ));
    }
    let contact = ContactSettings {
        model,
        mu: c.mu,
        f_max: c.f_max,
        tangent_basis: overrides.tangent_basis.unwrap_or(c.tangent_basis),
        palm: c.palm,
    };

    // Tasks.
    if file.task.is_empty() {
        return Err(FileError::field(
            path,
            "task",
            "at least one `[[task]]` is needed",
        ));
    }
    let mut ctx = TaskContext {
        length_unit: unit,
        angle: a,
        solid: Some(&solid),
        warnings: Vec::new(),
    };
    // A task computed from the object's geometry (its mass properties) fails on a mesh in
    // the wrong units: the error says what was warned of before it.
    let tasks = build_tasks(path, dir, &file.task, overrides.samples, &mut ctx)
        .map_err(|e| with_warnings(e, &warnings))?;
    warnings.extend(ctx.warnings);

    Ok(Scene {
        path: path.to_path_buf(),
        angle_unit: file.units.angle,
        hand_path,
        problem: Problem {
            name: file.name,
            length_unit: unit,
            object,
            meshes,
            hand,
            placement_sets,
            feasible,
            contact,
            order: file.search.order,
            tasks,
            warnings,
        },
    })
}

/// A task's sample count: `samples_override` (the CLI's `--samples`) or the file's, at most
/// [`MAX_SAMPLES`].
fn sample_count(given: usize, samples_override: Option<usize>) -> Result<usize, String> {
    let samples = samples_override.unwrap_or(given);
    if samples > MAX_SAMPLES {
        return Err(format!(
            "{samples} samples exceed the limit of {MAX_SAMPLES}"
        ));
    }
    Ok(samples)
}

/// `err` with the scene's warnings so far appended to its message.
fn with_warnings(mut err: FileError, warnings: &[String]) -> FileError {
    for w in warnings {
        err.message.push_str(&format!(" (after the warning: {w})"));
    }
    err
}

/// Checks that a linearised model has at most [`MAX_EDGES`] edges.
pub(crate) fn check_edges(model: &ContactModel) -> Result<(), String> {
    match *model {
        ContactModel::LinearizedFriction { edges } | ContactModel::SoftFinger { edges, .. }
            if edges > MAX_EDGES =>
        {
            Err(format!(
                "{edges} edges exceed the limit of {MAX_EDGES} edges of a linearised cone"
            ))
        }
        _ => Ok(()),
    }
}

/// Builds the `[[task]]` entries of a file (`dir` resolves table files).
pub(crate) fn build_tasks(
    path: &Path,
    dir: &Path,
    entries: &[TaskFile],
    samples_override: Option<usize>,
    ctx: &mut TaskContext<'_>,
) -> Result<Vec<Task>, FileError> {
    let mut tasks = Vec::with_capacity(entries.len());
    for (i, t) in entries.iter().enumerate() {
        let name = t.name();
        let field = format!("task[{i}] (`{name}`)");
        let err = |msg: String| FileError::field(path, field.clone(), msg);
        let sub_err =
            |sub: &str, msg: String| FileError::field(path, format!("{field}.{sub}"), msg);
        if tasks.iter().any(|x: &Task| x.name() == name) {
            return Err(err(format!("duplicate task name `{name}`")));
        }
        let task = match t {
            TaskFile::Trajectory {
                period,
                samples,
                wrench,
                ..
            } => {
                let formulas: [&str; 6] = match wrench.len() {
                    6 => std::array::from_fn(|k| wrench[k].as_str()),
                    n => {
                        return Err(err(format!(
                            "`wrench` needs 6 formulas (fx, fy, fz, mx, my, mz), got {n}"
                        )))
                    }
                };
                let samples =
                    sample_count(*samples, samples_override).map_err(|m| sub_err("samples", m))?;
                let task =
                    Task::from_formulas(name, formulas, *period, samples).map_err(|e| match e {
                        TaskError::ZeroSamples => sub_err("samples", e.to_string()),
                        TaskError::BadPeriod(_) => sub_err("period", e.to_string()),
                        _ => sub_err("wrench", e.to_string()),
                    })?;
                check_wrenches(&task)
                    .map_err(|(_, c, msg)| sub_err(&format!("wrench[{c}]"), msg))?;
                task
            }
            TaskFile::Table { file: csv, .. } => {
                let p = dir.join(csv);
                let data = std::fs::read_to_string(&p)
                    .map_err(|e| err(format!("cannot read table {}: {e}", p.display())))?;
                // Errors in the table name the table file and its line.
                let task = Task::from_csv_str(name, &data)
                    .map_err(|e| FileError::file(&p, e.to_string()))?;
                // Row k of the table is on line k + 2 (after the header).
                check_wrenches(&task).map_err(|(k, _, msg)| FileError {
                    line: Some(k + 2),
                    ..FileError::file(&p, msg)
                })?;
                task
            }
            TaskFile::Box { lower, upper, .. } => {
                Task::from_box(name, *lower, *upper).map_err(|e| err(e.to_string()))?
            }
            TaskFile::Vertices { vertices, .. } => Task::from_vertices(
                name,
                vertices
                    .iter()
                    .map(|v| crate::contact::Wrench::from_row_slice(v))
                    .collect(),
            )
            .map_err(|e| err(e.to_string()))?,
            TaskFile::Motion {
                period,
                samples,
                gravity,
                pivot,
                position,
                rotation,
                point,
                ends,
                mass,
                ..
            } => {
                let sub = |f: &str, msg: String| sub_err(f, msg);
                let motion = build_motion(
                    MotionEntry {
                        name,
                        gravity,
                        pivot: pivot.as_ref(),
                        position: position.as_deref(),
                        rotation: rotation.as_deref(),
                        points: point,
                        ends: *ends,
                        mass,
                    },
                    ctx,
                    &sub,
                )?;
                let samples =
                    sample_count(*samples, samples_override).map_err(|m| sub_err("samples", m))?;
                let task =
                    Task::from_motion(name, motion, *period, samples).map_err(|e| match e {
                        TaskError::BadPeriod(_) => sub("period", e.to_string()),
                        TaskError::ZeroSamples => sub("samples", e.to_string()),
                        _ => err(e.to_string()),
                    })?;
                check_wrenches(&task)
                    .map_err(|(_, c, msg)| sub_err(&format!("wrench[{c}]"), msg))?;
                task
            }
        };
        tasks.push(task);
    }

    Ok(tasks)
}

/// Checks that every component of every wrench of `task` is finite and at most
/// [`MAX_NUMBER`] in magnitude; the error gives the sample, the component and a message.
pub(crate) fn check_wrenches(task: &Task) -> Result<(), (usize, usize, String)> {
    const NAMES: [&str; 6] = ["fx", "fy", "fz", "mx", "my", "mz"];
    for (k, s) in task.samples().iter().enumerate() {
        if let Some(c) =
            (0..6).find(|&c| !(s.wrench[c].is_finite() && s.wrench[c].abs() <= MAX_NUMBER))
        {
            let at = match s.at {
                SampleAt::Time(t) => format!("sample {k} (t = {t})"),
                SampleAt::Vertex(v) => format!("vertex {v}"),
            };
            return Err((
                k,
                c,
                format!(
                    "`{}` = {:e} at {at} is out of range: every wrench component must be \
                     finite and at most {MAX_NUMBER:e} in magnitude",
                    NAMES[c], s.wrench[c]
                ),
            ));
        }
    }
    Ok(())
}

struct MotionEntry<'a> {
    name: &'a str,
    gravity: &'a [f64; 3],
    pivot: Option<&'a PivotFile>,
    position: Option<&'a [String]>,
    rotation: Option<&'a [String]>,
    points: &'a [MotionPointFile],
    ends: Option<EndsFile>,
    mass: &'a MassFile,
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// A `motion` task's motion: its path, pivot, mass properties and gravity, every field
/// checked with errors naming it (through `sub(field, message)`).
fn build_motion(
    e: MotionEntry<'_>,
    ctx: &mut TaskContext<'_>,
    sub: &dyn Fn(&str, String) -> FileError,
) -> Result<Motion, FileError> {
    let lambda = ctx.length_unit.metres();
    let unit = ctx.length_unit.symbol();
    // Mass properties.
    let m = e.mass;
    let mass = match (m.density, m.mass, m.center, m.inertia) {
        (Some(density), None, None, None) => {
            if !(density.is_finite() && density > 0.0) {
                return Err(sub(
                    "mass.density",
                    format!("must be finite and > 0 kg/m³, got {density}"),
                ));
            }
            let Some(solid) = ctx.solid else {
                return Err(sub(
                    "mass.density",
                    "this file has no object to compute mass properties from: give `mass`, \
                     `center` and `inertia`"
                        .into(),
                ));
            };
            let moments = solid.moments.as_ref().map_err(|why| {
                sub(
                    "mass.density",
                    format!(
                        "the object's mass properties cannot be computed ({why}): give `mass`, \
                         `center` and `inertia`"
                    ),
                )
            })?;
            let props = moments
                .mass_properties(density * lambda.powi(3))
                .map_err(|x| sub("mass.density", x.to_string()))?;
            for (a, b) in &solid.overlaps {
                ctx.warnings.push(format!(
                    "task `{}`: the mass properties sum the object's parts, and {a} and {b} \
                     may overlap (their bounding boxes do): an overlap counts twice",
                    e.name
                ));
            }
            props
        }
        (None, Some(mass), Some(center), Some(inertia)) => {
            if !finite3(&center) {
                return Err(sub("mass.center", "a coordinate is not finite".into()));
            }
            MassProperties::new(
                mass,
                Point3::from(center),
                Matrix3::from_fn(|i, j| inertia[i][j]),
            )
            .map_err(|x| {
                let f = match x {
                    MassError::Mass(_) => "mass.mass",
                    _ => "mass.inertia",
                };
                sub(f, x.to_string())
            })?
        }
        _ => {
            return Err(sub(
                "mass",
                format!(
                    "give either `density` (kg/m³, from the object's geometry) or all of `mass` \
                     (kg), `center` ({unit}) and `inertia` (kg·{unit}², about the centre)"
                ),
            ))
        }
    };
    // Gravity and pivot.
    if !finite3(e.gravity) {
        return Err(sub("gravity", "a component is not finite".into()));
    }
    let pivot = match e.pivot {
        None => Point3::origin(),
        Some(PivotFile::Point(p)) if finite3(p) => Point3::from(*p),
        Some(PivotFile::Point(_)) => return Err(sub("pivot", "a coordinate is not finite".into())),
        Some(PivotFile::Named(n)) if n == "center_of_mass" => mass.center(),
        Some(PivotFile::Named(n)) => {
            return Err(sub(
                "pivot",
                format!("expected [x, y, z] or \"center_of_mass\", found \"{n}\""),
            ))
        }
    };
    // The path.
    let path = match (e.position, e.rotation, e.points.is_empty()) {
        (Some(p), Some(r), true) => {
            if e.ends.is_some() {
                return Err(sub(
                    "ends",
                    "only for a motion through `[[task.point]]`s".into(),
                ));
            }
            let three = |f: &str, v: &'_ [String]| -> Result<[String; 3], FileError> {
                match v.len() {
                    3 => Ok([v[0].clone(), v[1].clone(), v[2].clone()]),
                    n => Err(sub(
                        f,
                        format!("needs 3 formulas (x, y, z components), got {n}"),
                    )),
                }
            };
            let (p, r) = (three("position", p)?, three("rotation", r)?);
            let f = FormulaPath::new(
                [&p[0], &p[1], &p[2]].map(String::as_str),
                [&r[0], &r[1], &r[2]].map(String::as_str),
                ctx.angle,
            )
            .map_err(|x| {
                let f = match &x {
                    TaskError::Parse { component, .. }
                    | TaskError::UnknownVariable { component, .. }
                    | TaskError::NoDerivative { component, .. }
                        if component.starts_with('r') =>
                    {
                        "rotation"
                    }
                    _ => "position",
                };
                sub(f, x.to_string())
            })?;
            MotionPath::Formulas(f)
        }
        (None, None, false) => {
            let points = e
                .points
                .iter()
                .map(|p| MotionPoint {
                    t: p.t,
                    position: Vector3::from(p.position),
                    rotation: Vector3::from(p.rotation) * ctx.angle,
                })
                .collect();
            let ends = match e.ends {
                None | Some(EndsFile::Rest) => SplineEnds::Rest,
                Some(EndsFile::Natural) => SplineEnds::Natural,
            };
            let path = PointPath::new(points, ends).map_err(|x| sub("point", x.to_string()))?;
            if path.span().0 != 0.0 {
                return Err(sub(
                    "point",
                    format!("the first point's time must be 0, got {}", path.span().0),
                ));
            }
            MotionPath::Points(path)
        }
        _ => {
            return Err(sub(
                "position",
                "give either `position` and `rotation` (three formulas in t each) or \
                 `[[task.point]]` entries, not both"
                    .into(),
            ))
        }
    };
    Motion::new(path, pivot, mass, Vector3::from(*e.gravity), lambda)
        .map_err(|x| sub("gravity", x.to_string()))
}

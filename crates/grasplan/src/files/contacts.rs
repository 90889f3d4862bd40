//! The contacts file (TOML, schema `grasplan-contacts/1`): any contact set, e.g. from another
//! planner or a simulator, to be judged by the task criterion (`grasplan quality --contacts`).
//!
//! ```toml
//! schema = "grasplan-contacts/1"
//! units = { length = "mm", angle = "deg" }
//! model = "linearized"          # linearized | exact | frictionless | soft_finger
//! edges = 10                    # linearized, soft_finger
//! torsion_coefficient = 0       # soft_finger (length unit)
//! tangent_basis = "centroid"    # paper | centroid (contacts without explicit o, t)
//!
//! [[contact]]
//! position = [6.764, 0, 18.821] # object frame
//! normal = [-0.338, 0, -0.941]  # unit, into the object
//! mu = 0.2
//! f_max = 10                    # N
//! # o = [...], t = [...]        # optional explicit tangent basis (o × t = normal)
//!
//! [[task]]                      # as in scene files
//! ...
//! ```

use super::scene::{build_tasks, TaskContext, TaskFile};
use super::{parse_toml, read, FileError, LengthUnit, Units};
use crate::contact::{ContactError, ContactModel, GraspContact, TangentBasis};
use crate::geometry::{Point3, Vector3};
use crate::task::Task;
use serde::Deserialize;
use std::path::Path;

/// The schema identifier of contacts files.
pub const CONTACTS_SCHEMA: &str = "grasplan-contacts/1";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactsFile {
    schema: String,
    units: Units,
    model: String,
    edges: Option<usize>,
    torsion_coefficient: Option<f64>,
    #[serde(default)]
    tangent_basis: TangentBasis,
    contact: Vec<ContactEntry>,
    #[serde(default)]
    task: Vec<TaskFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactEntry {
    position: [f64; 3],
    normal: [f64; 3],
    mu: f64,
    f_max: f64,
    o: Option<[f64; 3]>,
    t: Option<[f64; 3]>,
}

/// A loaded contact set with its model and tasks.
#[derive(Debug, Clone)]
pub struct ContactSet {
    /// The length unit of positions (and of the tasks' moments).
    pub length_unit: LengthUnit,
    /// The contact model.
    pub model: ContactModel,
    /// The tangent basis of contacts without explicit tangents.
    pub tangent_basis: TangentBasis,
    /// The contacts.
    pub contacts: Vec<GraspContact>,
    /// The tasks given in the file.
    pub tasks: Vec<Task>,
}

/// Parses a contact model name and its parameters.
pub fn parse_model(
    name: &str,
    edges: Option<usize>,
    torsion: Option<f64>,
) -> Result<ContactModel, String> {
    let m = match name {
        "linearized" => ContactModel::LinearizedFriction {
            edges: edges.unwrap_or(10),
        },
        "exact" => ContactModel::ExactCone,
        "frictionless" => ContactModel::Frictionless,
        "soft_finger" => ContactModel::SoftFinger {
            edges: edges.unwrap_or(10),
            torsion_coefficient: torsion.unwrap_or(0.0),
        },
        other => {
            return Err(format!(
                "unknown model `{other}`; expected linearized, exact, frictionless or soft_finger"
            ))
        }
    };
    m.validate().map_err(|e| e.to_string())?;
    Ok(m)
}

/// Loads a contacts file.
pub fn load_contacts(path: &Path) -> Result<ContactSet, FileError> {
    let text = read(path)?;
    let (file, doc) = parse_toml::<ContactsFile>(path, &text)?;
    build_contacts(path, file).map_err(|e| doc.locate(path, e))
}

fn build_contacts(path: &Path, file: ContactsFile) -> Result<ContactSet, FileError> {
    if file.schema != CONTACTS_SCHEMA {
        return Err(FileError::field(
            path,
            "schema",
            format!("expected \"{CONTACTS_SCHEMA}\", found \"{}\"", file.schema),
        ));
    }
    let model = parse_model(&file.model, file.edges, file.torsion_coefficient)
        .map_err(|e| FileError::field(path, "model", e))?;
    super::scene::check_edges(&model).map_err(|e| FileError::field(path, "edges", e))?;
    if file.contact.is_empty() {
        return Err(FileError::field(
            path,
            "contact",
            "at least one `[[contact]]` is needed",
        ));
    }
    let mut contacts = Vec::with_capacity(file.contact.len());
    for (i, c) in file.contact.iter().enumerate() {
        let err = |e: String| FileError::field(path, format!("contact[{i}]"), e);
        // The field of the contact an error is about.
        let sub = |e: ContactError| {
            let key = match e {
                ContactError::BadFriction(_) => "mu",
                ContactError::BadForceBound(_) => "f_max",
                ContactError::NonFinite { field: "position" } => "position",
                ContactError::NonFinite { .. } | ContactError::NotUnitNormal(_) => "normal",
                ContactError::BadTangents(_) => "o",
                _ => return err(e.to_string()),
            };
            FileError::field(path, format!("contact[{i}].{key}"), e.to_string())
        };
        let mut gc = GraspContact::new(
            Point3::from(c.position),
            Vector3::from(c.normal),
            c.mu,
            c.f_max,
        )
        .map_err(sub)?;
        match (c.o, c.t) {
            (Some(o), Some(t)) => {
                gc = gc
                    .with_tangents(Vector3::from(o), Vector3::from(t))
                    .map_err(sub)?
            }
            (None, None) => {}
            _ => return Err(err("give both `o` and `t`, or neither".into())),
        }
        contacts.push(gc);
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut ctx = TaskContext {
        length_unit: file.units.length,
        angle: file.units.angle.radians(),
        solid: None,
        warnings: Vec::new(),
    };
    let tasks = build_tasks(path, dir, &file.task, None, &mut ctx)?;
    Ok(ContactSet {
        length_unit: file.units.length,
        model,
        tangent_basis: file.tangent_basis,
        contacts,
        tasks,
    })
}

//! Q of a given contact set under tasks, with its classical metrics: a grasp from a
//! simulator or another planner, or a grasp of a plan. This is `grasplan quality`'s report
//! (schema `grasplan-quality/1`); the CLI and the Python package only print it.
//!
//! ```
//! use grasplan::contact::{ContactModel, GraspContact, TangentBasis};
//! use grasplan::geometry::Point3;
//! use grasplan::plan::evaluate::{evaluate_contacts, TorqueScale};
//! use grasplan::quality::QualitySettings;
//! use grasplan::task::Task;
//! use nalgebra::Vector3;
//!
//! // Two opposite frictional fingertips on a 20 mm ball, squeezing along x.
//! let contacts = vec![
//!     GraspContact::new(Point3::new(20.0, 0.0, 0.0), -Vector3::x(), 0.5, 10.0)?,
//!     GraspContact::new(Point3::new(-20.0, 0.0, 0.0), Vector3::x(), 0.5, 10.0)?,
//! ];
//! let settings = QualitySettings {
//!     model: ContactModel::LinearizedFriction { edges: 8 },
//!     tangent_basis: TangentBasis::Centroid,
//!     ..QualitySettings::default()
//! };
//! let weight = Task::from_vertices("weight", vec![[0.0, 0.0, -2.0, 0.0, 0.0, 0.0].into()])?;
//! let r = evaluate_contacts(&contacts, &settings, &[weight], TorqueScale::OfContacts)?;
//! assert!(r.tasks[0].holds);
//! assert_eq!(r.classical.torque_scale_from, "contacts_centroid");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::report::{critical, CriticalReport, GraspReport};
use super::PlanError;
use crate::contact::GraspContact;
use crate::quality::classical::{classical_metrics, ClassicalMetrics, ClassicalSettings};
use crate::quality::{q, Quality, QualitySettings};
use crate::task::Task;
use serde::{Deserialize, Serialize};

/// The schema identifier of the quality report.
pub const QUALITY_SCHEMA: &str = "grasplan-quality/1";

/// Q of a contact set under one task.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TaskQuality {
    /// The task's name.
    pub task: String,
    /// Whether every sample can be equilibrated.
    pub holds: bool,
    /// Q, when it holds.
    pub q: Option<f64>,
    /// The critical sample, when it holds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub critical: Option<CriticalReport>,
    /// The first sample that cannot be equilibrated, when it does not hold.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_failing: Option<CriticalReport>,
    /// σ_min,k of every sample, when the settings record them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigmas: Option<Vec<f64>>,
}

impl TaskQuality {
    /// The entry of `quality`, Q of a contact set under `task`.
    pub fn new(task: &Task, quality: &Quality) -> TaskQuality {
        match quality {
            Quality::Holds {
                q,
                critical_index,
                sigmas,
            } => TaskQuality {
                task: task.name().to_string(),
                holds: true,
                q: Some(*q),
                critical: Some(critical(task, *critical_index)),
                first_failing: None,
                sigmas: sigmas.clone(),
            },
            Quality::CannotHold {
                first_failing_index,
            } => TaskQuality {
                task: task.name().to_string(),
                holds: false,
                q: None,
                critical: None,
                first_failing: Some(critical(task, *first_failing_index)),
                sigmas: None,
            },
        }
    }
}

/// The classical metrics of a contact set (see [`ClassicalMetrics`]) and where its torque
/// scale came from.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ContactClassical {
    /// Whether the contacts are in force closure.
    pub force_closure: bool,
    /// The force-closure margin.
    pub force_closure_margin: f64,
    /// ε₁.
    pub eps_l1: f64,
    /// ε∞, when computed.
    pub eps_linf: Option<f64>,
    /// The GWS volume.
    pub gws_volume: f64,
    /// ρ (length unit).
    pub torque_scale: f64,
    /// `given`, `centroid_to_surface` (of an object) or `contacts_centroid`.
    pub torque_scale_from: String,
    /// The edges of the linearised cones of the metrics.
    pub edges: Option<usize>,
}

impl ContactClassical {
    fn new(m: &ClassicalMetrics, from: &str) -> ContactClassical {
        ContactClassical {
            force_closure: m.force_closure,
            force_closure_margin: m.force_closure_margin,
            eps_l1: m.eps_l1,
            eps_linf: m.eps_linf,
            gws_volume: m.gws_volume,
            torque_scale: m.torque_scale,
            torque_scale_from: from.to_string(),
            edges: m.edges,
        }
    }
}

/// The torque scale ρ of the classical metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TorqueScale {
    /// Given by the caller (length unit, finite and > 0).
    Given(f64),
    /// The largest distance from an object's centroid of volume to its surface
    /// ([`crate::quality::classical::default_torque_scale`], computed by the caller).
    OfObject(f64),
    /// The largest distance from the contacts' centroid to a contact (1 if they coincide):
    /// for a contact set without an object.
    OfContacts,
}

impl TorqueScale {
    fn resolve(self, contacts: &[GraspContact]) -> Result<(f64, &'static str), PlanError> {
        match self {
            TorqueScale::Given(r) | TorqueScale::OfObject(r) if !(r.is_finite() && r > 0.0) => {
                Err(PlanError::BadSetting {
                    name: "torque_scale",
                    reason: format!("must be a positive finite length, got {r}"),
                })
            }
            TorqueScale::Given(r) => Ok((r, "given")),
            TorqueScale::OfObject(r) => Ok((r, "centroid_to_surface")),
            TorqueScale::OfContacts => Ok((contacts_torque_scale(contacts), "contacts_centroid")),
        }
    }
}

/// The largest distance from the contacts' centroid to a contact, 1 if they coincide.
fn contacts_torque_scale(contacts: &[GraspContact]) -> f64 {
    let n = contacts.len().max(1) as f64;
    let c = contacts
        .iter()
        .map(|c| c.position.coords)
        .sum::<crate::geometry::Vector3>()
        / n;
    let r = contacts
        .iter()
        .map(|p| (p.position.coords - c).norm())
        .fold(0.0, f64::max);
    if r > 0.0 {
        r
    } else {
        1.0
    }
}

/// Q of a contact set under each task, and its classical metrics.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ContactSetQuality {
    /// One entry per task, in order.
    pub tasks: Vec<TaskQuality>,
    /// The classical metrics.
    pub classical: ContactClassical,
}

impl ContactSetQuality {
    /// Whether some task cannot be held.
    pub fn any_cannot_hold(&self) -> bool {
        self.tasks.iter().any(|t| !t.holds)
    }
}

/// Q of `contacts` under each of `tasks` (each evaluated whole, [`q`]; the tasks in
/// parallel with `settings.parallel`) and its classical metrics with the torque scale
/// `torque_scale`.
///
/// # Errors
/// A torque scale that is not a positive finite length; invalid contacts; a solver failure.
pub fn evaluate_contacts(
    contacts: &[GraspContact],
    settings: &QualitySettings,
    tasks: &[Task],
    torque_scale: TorqueScale,
) -> Result<ContactSetQuality, PlanError> {
    use rayon::prelude::*;
    let (rho, from) = torque_scale.resolve(contacts)?;
    let one = |t: &Task| {
        q(
            contacts,
            &QualitySettings {
                parallel: false,
                ..*settings
            },
            t,
        )
        .map(|qv| TaskQuality::new(t, &qv))
    };
    let tasks = if settings.parallel {
        tasks.par_iter().map(one).collect::<Result<Vec<_>, _>>()?
    } else {
        tasks.iter().map(one).collect::<Result<Vec<_>, _>>()?
    };
    let metrics = classical_metrics(
        contacts,
        &settings.model,
        settings.tangent_basis,
        &ClassicalSettings::with_torque_scale(rho),
    )
    .map_err(super::report::classical_error)?;
    Ok(ContactSetQuality {
        tasks,
        classical: ContactClassical::new(&metrics, from),
    })
}

/// Units of a quality report.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct QualityUnits {
    /// "mm" or "m".
    pub length: String,
    /// "rad", for a report of a scene's grasps.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<String>,
    /// "N".
    pub force: String,
}

/// One grasp of a scene in a quality report.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GraspQuality {
    /// The grasp, as in the plan's report.
    pub grasp: GraspReport,
    /// Q under each task of the scene, and the classical metrics.
    #[serde(flatten)]
    pub quality: ContactSetQuality,
}

/// The report of `grasplan quality` (`grasplan-quality/1`): of a contacts file (`contacts`,
/// `tasks`, `classical`) or of grasps of a scene (`scene`, `grasps`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct QualityReport {
    /// [`QUALITY_SCHEMA`].
    pub schema: String,
    /// The contacts file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contacts: Option<String>,
    /// The scene's name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene: Option<String>,
    /// Units.
    pub units: QualityUnits,
    /// Q of the contact set under each task, and its classical metrics (a contacts file).
    #[serde(flatten)]
    pub contact_set: Option<ContactSetQuality>,
    /// The grasps evaluated (a scene).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grasps: Option<Vec<GraspQuality>>,
}

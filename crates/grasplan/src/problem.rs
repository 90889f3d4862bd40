//! One planning problem, built in code: the object, the hand, where the palm may be placed,
//! how contacts transmit force, and the tasks. Scene files ([`crate::files::scene`]) are one
//! way to build it; a [`Problem`] knows nothing of files.
//!
//! Every length is in the problem's [`LengthUnit`], every angle in radians, forces in N and
//! moments in N·(length unit).
//!
//! ```
//! use grasplan::contact::ContactModel;
//! use grasplan::geometry::paper_objects;
//! use grasplan::hand::{placement::paper_bulb_placements, HandModel};
//! use grasplan::problem::{ContactSettings, Problem};
//! use grasplan::task::Task;
//! use grasplan::units::LengthUnit;
//!
//! let contact = ContactSettings::new(ContactModel::LinearizedFriction { edges: 10 }, 0.2, 10.0)?;
//! let lift = Task::from_box("hold", [-1.0; 6], [1.0; 6])?;
//! let problem = Problem::new("bulb", LengthUnit::Millimetre, paper_objects::bulb(), HandModel::paper_hand())
//!     .with_contact(contact)
//!     .with_placements(paper_bulb_placements())
//!     .with_task(lift);
//! problem.validate()?;
//! assert_eq!(problem.tasks.len(), 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::contact::{ContactError, ContactModel, TangentBasis};
use crate::feasible::{FeasibleError, FeasibleSettings};
use crate::geometry::object::Object;
use crate::hand::placement::PlacementSet;
use crate::hand::HandModel;
use crate::mesh::MeshStats;
use crate::quality::SearchOrder;
use crate::task::Task;
pub use crate::units::LengthUnit;
use thiserror::Error;

/// Why a [`Problem`] cannot be planned: a value out of range, named by its field.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("`{field}`: {reason}")]
pub struct ProblemError {
    /// The field, e.g. `contact.mu` or `tasks`.
    pub field: String,
    /// What is wrong.
    pub reason: String,
}

impl ProblemError {
    fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        ProblemError {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

impl From<ContactError> for ProblemError {
    fn from(e: ContactError) -> Self {
        ProblemError::new("contact.model", e.to_string())
    }
}

impl From<FeasibleError> for ProblemError {
    fn from(e: FeasibleError) -> Self {
        ProblemError::new("feasible", e.to_string())
    }
}

/// How each contact transmits force, and the bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSettings {
    /// The contact model of every contact (fingertips and palm).
    pub model: ContactModel,
    /// Coulomb friction coefficient μ of every contact.
    pub mu: f64,
    /// Force bound f^U of every contact \[N\].
    pub f_max: f64,
    /// The tangent basis of the fingertip contacts (the palm keeps its printed o_p, t_p).
    pub tangent_basis: TangentBasis,
    /// Whether the palm is a contact.
    pub palm: bool,
}

impl ContactSettings {
    /// `model` with friction coefficient `mu` and force bound `f_max` \[N\], the paper's
    /// tangent basis, and the palm a contact (the paper's choices).
    ///
    /// # Errors
    /// A model out of range (fewer than 3 edges, a negative torsion coefficient), μ not
    /// finite and ≥ 0, f^U not finite and > 0.
    pub fn new(model: ContactModel, mu: f64, f_max: f64) -> Result<Self, ProblemError> {
        let s = ContactSettings {
            model,
            mu,
            f_max,
            tangent_basis: TangentBasis::default(),
            palm: true,
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks the values (see [`ContactSettings::new`]).
    ///
    /// # Errors
    /// The first value out of range, named by its field (`contact.mu`, ...).
    pub fn validate(&self) -> Result<(), ProblemError> {
        self.model.validate()?;
        if !(self.mu.is_finite() && self.mu >= 0.0) {
            return Err(ProblemError::new(
                "contact.mu",
                format!("must be finite and ≥ 0, got {}", self.mu),
            ));
        }
        if !(self.f_max.is_finite() && self.f_max > 0.0) {
            return Err(ProblemError::new(
                "contact.f_max",
                format!("must be finite and > 0, got {}", self.f_max),
            ));
        }
        Ok(())
    }
}

/// A planning problem (see the module documentation). The fields are public and a problem
/// is checked by [`Problem::validate`] (the planner checks it before planning).
#[derive(Debug, Clone)]
pub struct Problem {
    /// The problem's name (the report's `scene`).
    pub name: String,
    /// The length unit of every length in the problem and of its report.
    pub length_unit: LengthUnit,
    /// The object, a union of convex parts (frame F_O).
    pub object: Object,
    /// What each mesh of the object gave (empty without meshes).
    pub meshes: Vec<MeshStats>,
    /// The hand.
    pub hand: HandModel,
    /// Where the palm may be placed: every placement of every set is tried.
    pub placement_sets: Vec<PlacementSet>,
    /// Settings of Algorithm 1.
    pub feasible: FeasibleSettings,
    /// The contact model.
    pub contact: ContactSettings,
    /// The order in which Algorithm 3 takes the candidates (the optimum is the same in
    /// both).
    pub order: SearchOrder,
    /// The tasks, each planned for.
    pub tasks: Vec<Task>,
    /// Non-fatal problems found while building it (repaired meshes, unusable caches, a mesh
    /// far from the hand's size), each a sentence naming its source.
    pub warnings: Vec<String>,
}

impl Problem {
    /// A problem of `object` and `hand` without placements and tasks (add them with
    /// [`Problem::with_placements`] and [`Problem::with_task`]), with the paper's contact
    /// model (linearised cones of 10 edges, μ = 0.2, f^U = 10 N, the palm a contact), the
    /// default settings of Algorithm 1 and the best-first order of Algorithm 3.
    pub fn new(
        name: impl Into<String>,
        length_unit: LengthUnit,
        object: Object,
        hand: HandModel,
    ) -> Problem {
        Problem {
            name: name.into(),
            length_unit,
            object,
            meshes: Vec::new(),
            hand,
            placement_sets: Vec::new(),
            feasible: FeasibleSettings::default(),
            contact: ContactSettings {
                model: ContactModel::LinearizedFriction { edges: 10 },
                mu: 0.2,
                f_max: 10.0,
                tangent_basis: TangentBasis::default(),
                palm: true,
            },
            order: SearchOrder::default(),
            tasks: Vec::new(),
            warnings: Vec::new(),
        }
    }

    /// With one more placement set.
    pub fn with_placements(mut self, set: PlacementSet) -> Problem {
        self.placement_sets.push(set);
        self
    }

    /// With one more task.
    pub fn with_task(mut self, task: Task) -> Problem {
        self.tasks.push(task);
        self
    }

    /// With this contact model.
    pub fn with_contact(mut self, contact: ContactSettings) -> Problem {
        self.contact = contact;
        self
    }

    /// With these settings of Algorithm 1.
    pub fn with_feasible(mut self, feasible: FeasibleSettings) -> Problem {
        self.feasible = feasible;
        self
    }

    /// With this order of Algorithm 3.
    pub fn with_order(mut self, order: SearchOrder) -> Problem {
        self.order = order;
        self
    }

    /// The task named `name`.
    pub fn task(&self, name: &str) -> Option<&Task> {
        self.tasks.iter().find(|t| t.name() == name)
    }

    /// Checks what a plan needs before it starts: at least one placement set and one task,
    /// tasks with distinct names and at least one sample, the contact settings and the
    /// settings of Algorithm 1 in range. (Placements off the object are found when they
    /// are enumerated.)
    ///
    /// # Errors
    /// The first problem, named by its field.
    pub fn validate(&self) -> Result<(), ProblemError> {
        if self.placement_sets.is_empty() {
            return Err(ProblemError::new(
                "placement_sets",
                "at least one placement set is needed",
            ));
        }
        if self.tasks.is_empty() {
            return Err(ProblemError::new("tasks", "at least one task is needed"));
        }
        for (i, t) in self.tasks.iter().enumerate() {
            if t.samples().is_empty() {
                return Err(ProblemError::new(
                    format!("tasks[{i}]"),
                    format!("task `{}` has no samples", t.name()),
                ));
            }
            if self.tasks[..i].iter().any(|u| u.name() == t.name()) {
                return Err(ProblemError::new(
                    format!("tasks[{i}]"),
                    format!("two tasks are named `{}`", t.name()),
                ));
            }
        }
        self.contact.validate()?;
        self.feasible
            .validate()
            .map_err(|e| ProblemError::new("feasible", e.to_string()))?;
        Ok(())
    }
}

//! # grasplan
//!
//! Task-oriented optimal grasp planning, after "On some weaknesses existing in optimal grasp
//! planning" (the paper). The crate is layered; a module only uses the modules above it in
//! this list (see `ARCHITECTURE.md`):
//!
//! 0. [`mass`]: volume moments of solids (closed meshes, primitives) and mass properties.
//! 1. [`geometry`]: convex shapes through support functions, objects as unions of (rounded)
//!    convex parts, and the signed L2 distance ρ of Section 3.1.
//! 2. [`mesh`]: triangle meshes (STL, OBJ) validated and decomposed into convex parts, with
//!    the volume error of the decomposition and a cache of decompositions.
//! 3. [`lp`]: a small dense simplex for the σ_min linear programme; it knows only matrices.
//! 4. [`hand`]: hands as data (kinematic chains, fingertips, coupling) and palm placements.
//! 5. [`contact`]: contact models, tangent bases and wrench generators (grasp matrix, eq. 21).
//! 6. [`task`]: external wrench tasks: trajectories in time, wrench polytopes, and an
//!    object's motion with its mass properties (Newton–Euler).
//! 7. [`feasible`]: Algorithm 1, every grasp the hand can reach.
//! 8. [`quality`]: σ_min, Q(G) (Algorithm 2) and the global optimum (Algorithm 3).
//! 9. [`problem`]: one planning problem built in code (object, hand, placements, contact
//!    model, tasks).
//! 10. [`plan`]: the [`plan::Planner`]: Algorithms 1 and 3 over a problem, the cross table,
//!     the refinement off the grid, the classical metrics, and the JSON report.
//! 11. [`files`]: the file formats (scene, hand, object, contacts files): one way to build a
//!     problem. Nothing above it knows of files.
//!
//! [`atomic_file`] (writing a file whole or not at all) and [`units`] stand below them all.
//!
//! # Planning without files
//!
//! The paper's bulb (Example 1) with a wrench box as its task, planned on the current
//! thread pool:
//!
//! ```
//! use grasplan::geometry::paper_objects;
//! use grasplan::hand::{placement::paper_bulb_placements, HandModel};
//! use grasplan::plan::{Planner, PlannerSettings};
//! use grasplan::problem::Problem;
//! use grasplan::task::Task;
//! use grasplan::units::LengthUnit;
//!
//! let problem = Problem::new("bulb", LengthUnit::Millimetre, paper_objects::bulb(), HandModel::paper_hand())
//!     .with_placements(paper_bulb_placements())
//!     .with_task(Task::from_box("shake", [-0.5; 6], [0.5; 6])?);
//! let mut feasible = problem.feasible.clone();
//! feasible.coupling_tolerance = 0.05; // rad, the bulb scene's choice
//! let problem = problem.with_feasible(feasible);
//! let plan = Planner::new(PlannerSettings::default()).plan(&problem)?;
//! assert_eq!(plan.result.search.grasps.len(), 216);
//! let best = plan.result.tasks[0].optimum.as_ref().expect("a grasp holds the box");
//! assert!(best.q > 0.0 && best.q < 1.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod atomic_file;
pub mod contact;
pub mod feasible;
pub mod files;
pub mod geometry;
pub mod hand;
pub mod lp;
pub mod mass;
pub mod mesh;
pub mod plan;
pub mod problem;
pub mod quality;
pub mod task;
pub mod units;

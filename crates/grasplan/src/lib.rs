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
//!
//! [`atomic_file`] (writing a file whole or not at all) stands below them all.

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
pub mod quality;
pub mod task;

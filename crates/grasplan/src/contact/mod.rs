//! Contacts and the wrenches they can apply (paper Section 4.1).
//!
//! # Conventions
//!
//! - A contact `i` sits at `position` r_i (object frame, a length unit of your choice, e.g. mm)
//!   and pushes along its **inward** normal n_i (pointing into the object).
//! - The local force is f_i = f_in n_i + f_io o_i + f_it t_i (eq. 17); (o_i, t_i, n_i) is a
//!   right-handed orthonormal frame (o × t = n).
//! - A wrench is w = [f; r × f] about the object's origin (eq. 21): forces in N, moments in
//!   N·(length unit). Nothing here converts units; convert once at the file boundary.
//! - σ (eq. 19) is max_i f_in / f_i^U, dimensionless.
//!
//! The linear programme of [`crate::quality`] needs wrench *generators*: columns a_j ∈ R⁶,
//! the contact each belongs to, and a weight c_j so that Σ_{j∈i} c_j λ_j = f_in / f_i^U.
//! [`wrench_generators`] builds them for the polyhedral models; the exact cone is a
//! second-order cone handled by [`crate::quality`] directly.

mod basis;
mod error;
mod model;

pub use basis::{contact_frames, ContactFrame, TangentBasis};
pub use error::ContactError;
pub use model::{ContactModel, GraspContact};

use crate::geometry::Vector3;
use nalgebra::{Matrix6x3, Vector6};
use std::ops::AddAssign;

/// A 6-D wrench [f; m] (force in N, moment in N·length about the object's origin).
pub type Wrench = Vector6<f64>;

/// The grasp matrix G_i (eq. 21): columns [n; r × n], [o; r × o], [t; r × t], so that the
/// wrench of a local force (f_n, f_o, f_t) is G_i [f_n, f_o, f_t]ᵀ.
pub fn grasp_matrix(position: &Vector3, frame: &ContactFrame) -> Matrix6x3<f64> {
    let mut g = Matrix6x3::zeros();
    for (c, axis) in [frame.normal, frame.o, frame.t].iter().enumerate() {
        g.fixed_view_mut::<3, 1>(0, c).copy_from(axis);
        g.fixed_view_mut::<3, 1>(3, c)
            .copy_from(&position.cross(axis));
    }
    g
}

/// The wrench [f; r × f] of a force `force` applied at `position`, about the origin.
pub fn wrench_of_force(position: &Vector3, force: &Vector3) -> Wrench {
    let m = position.cross(force);
    Wrench::new(force.x, force.y, force.z, m.x, m.y, m.z)
}

/// Wrench generators of a grasp for the σ_min linear programme.
///
/// Column `j` of `columns` is a_j ∈ R⁶; `group[j]` is the contact it belongs to and
/// `weight[j]` is c_j, with Σ_{j ∈ group i} c_j λ_j = f_in / f_i^U for λ ≥ 0. Any
/// non-negative combination Σ_j λ_j a_j is a wrench the contacts can apply within their
/// (linearised) friction constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct WrenchGenerators {
    /// 6 × n generator columns.
    pub columns: nalgebra::Matrix6xX<f64>,
    /// The contact index of each column.
    pub group: Vec<usize>,
    /// The weight c_j of each column in its contact's σ row.
    pub weight: Vec<f64>,
    /// Number of contacts (groups).
    pub contacts: usize,
}

/// Builds the generator columns of `contacts` under a polyhedral `model`.
///
/// - `LinearizedFriction { edges: l }`: a_{i,h} = G_i s_{i,h} with
///   s_{i,h} = f_i^U [1, μ_i cos(2hπ/l), μ_i sin(2hπ/l)] in (n, o, t), h = 1..l (eq. 26), weight 1.
/// - `Frictionless`: a_i = G_i f_i^U [1, 0, 0], weight 1.
/// - `SoftFinger { edges, torsion_coefficient: γ }`: the `edges` friction edges above plus two
///   torsion edges f_i^U [n; r × n ± γ n] (a pure normal push with a torsional moment ±γ f_n
///   about n), weight 1. See [`ContactModel::SoftFinger`].
///
/// # Errors
/// [`ContactError::NotPolyhedral`] for `ExactCone`, [`ContactError::TooFewEdges`] for
/// fewer than 3 edges, [`ContactError::NoContacts`] for an empty grasp, and the errors of
/// [`contact_frames`].
pub fn wrench_generators(
    contacts: &[GraspContact],
    model: &ContactModel,
    basis: TangentBasis,
) -> Result<WrenchGenerators, ContactError> {
    model.validate()?;
    if contacts.is_empty() {
        return Err(ContactError::NoContacts);
    }
    let frames = contact_frames(contacts, basis)?;
    let per_contact = match *model {
        ContactModel::LinearizedFriction { edges } => edges,
        ContactModel::Frictionless => 1,
        ContactModel::SoftFinger { edges, .. } => edges + 2,
        ContactModel::ExactCone => return Err(ContactError::NotPolyhedral),
    };
    let n = per_contact * contacts.len();
    let mut columns = nalgebra::Matrix6xX::zeros(n);
    let mut group = Vec::with_capacity(n);
    let mut weight = Vec::with_capacity(n);
    let mut j = 0;
    for (i, (c, frame)) in contacts.iter().zip(&frames).enumerate() {
        let r = c.position.coords;
        let g = grasp_matrix(&r, frame);
        let mut push = |col: Wrench| {
            columns.set_column(j, &col);
            group.push(i);
            weight.push(1.0);
            j += 1;
        };
        match *model {
            ContactModel::Frictionless => push(g * nalgebra::Vector3::new(c.f_max, 0.0, 0.0)),
            ContactModel::LinearizedFriction { edges } | ContactModel::SoftFinger { edges, .. } => {
                for h in 1..=edges {
                    let a = 2.0 * std::f64::consts::PI * h as f64 / edges as f64;
                    let s = nalgebra::Vector3::new(1.0, c.mu * a.cos(), c.mu * a.sin()) * c.f_max;
                    push(g * s);
                }
                if let ContactModel::SoftFinger {
                    torsion_coefficient,
                    ..
                } = *model
                {
                    let base = g * nalgebra::Vector3::new(c.f_max, 0.0, 0.0);
                    for sign in [1.0, -1.0] {
                        let mut col = base;
                        let torque = frame.normal * (sign * torsion_coefficient * c.f_max);
                        col.fixed_rows_mut::<3>(3).add_assign(&torque);
                        push(col);
                    }
                }
            }
            ContactModel::ExactCone => unreachable!("rejected above"),
        }
    }
    debug_assert_eq!(j, n);
    Ok(WrenchGenerators {
        columns,
        group,
        weight,
        contacts: contacts.len(),
    })
}

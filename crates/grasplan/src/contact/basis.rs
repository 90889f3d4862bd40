//! Tangent bases (o_i, t_i) that orient the linearised friction cones.

use super::{ContactError, GraspContact};
use crate::geometry::Vector3;
use serde::{Deserialize, Serialize};

/// The frame (n, o, t) at one contact: n the inward normal, (o, t) the tangents, o × t = n.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactFrame {
    /// Inward unit normal n.
    pub normal: Vector3,
    /// First tangent o (edge h = l of eq. 26 points along +o).
    pub o: Vector3,
    /// Second tangent t = n × o.
    pub t: Vector3,
}

/// How the tangents (o, t) of contacts without an explicit override are chosen.
///
/// An explicit [`GraspContact::tangent`] always wins (the palm keeps its printed o_p, t_p).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TangentBasis {
    /// The rule behind the paper's palm frame (Example 1): with the inward normal
    /// n = −z(α1, α2), z = [cos α1 cos α2, cos α1 sin α2, sin α1],
    /// o = ∂z/∂α1 = [−sin α1 cos α2, −sin α1 sin α2, cos α1] and
    /// t = (∂z/∂α2)/cos α1 = [−sin α2, cos α2, 0].
    ///
    /// Depends on the object frame. At the poles (|z_x|, |z_y| ≤ 1e-12, α1 = ±π/2) α2 is
    /// undefined; we take the limit along the meridian α2 = 0: o = [∓1, 0, 0], t = [0, 1, 0].
    /// (The bottle's printed palm frame, n = [0, 0, −1], o = [0, 1, 0], t = [1, 0, 0],
    /// is the limit along α2 = −π/2 instead; it is given explicitly, so this does not matter.)
    Paper,
    /// Frame-independent default: o_i is the tangential part of the direction from r_i to
    /// the centroid of the grasp's contact points, t_i = n_i × o_i. It is built from the
    /// grasp's own geometry only, so Q does not depend on the object's frame or unit.
    ///
    /// Fallbacks, in order, when the tangential part is shorter than 1e-9 × the grasp's
    /// size (the largest distance of a contact from the centroid): the tangential part of
    /// the direction to the contact j with the largest one (lowest j on ties); if all
    /// vanish (one contact, or all contacts on the normal's line), the coordinate axis
    /// least aligned with n (lowest axis on ties). Only that last, degenerate case depends
    /// on the frame.
    #[default]
    Centroid,
}

/// Tolerance of the pole test of [`TangentBasis::Paper`] on |(z_x, z_y)|.
const POLE_TOLERANCE: f64 = 1e-12;
/// Relative length below which a tangential direction is treated as zero (see
/// [`TangentBasis::Centroid`]).
const DEGENERATE_TANGENT: f64 = 1e-9;

/// The (n, o, t) frame of every contact of a grasp.
pub fn contact_frames(
    contacts: &[GraspContact],
    basis: TangentBasis,
) -> Result<Vec<ContactFrame>, ContactError> {
    if contacts.is_empty() {
        return Err(ContactError::NoContacts);
    }
    let centroid = contacts
        .iter()
        .fold(Vector3::zeros(), |a, c| a + c.position.coords)
        / contacts.len() as f64;
    let size = contacts
        .iter()
        .map(|c| (c.position.coords - centroid).norm())
        .fold(0.0_f64, f64::max);
    Ok(contacts
        .iter()
        .map(|c| {
            let n = c.inward_normal.into_inner();
            if let Some((o, t)) = c.tangent {
                return ContactFrame { normal: n, o, t };
            }
            let o = match basis {
                TangentBasis::Paper => paper_o(&n),
                TangentBasis::Centroid => centroid_o(c, &n, &centroid, size, contacts),
            };
            ContactFrame {
                normal: n,
                o,
                t: n.cross(&o),
            }
        })
        .collect())
}

fn paper_o(n: &Vector3) -> Vector3 {
    let z = -n;
    let rho = z.x.hypot(z.y);
    let sin_a1 = z.z.clamp(-1.0, 1.0);
    let cos_a1 = rho;
    let (cos_a2, sin_a2) = if rho <= POLE_TOLERANCE {
        (1.0, 0.0)
    } else {
        (z.x / rho, z.y / rho)
    };
    Vector3::new(-sin_a1 * cos_a2, -sin_a1 * sin_a2, cos_a1).normalize()
}

fn tangential(v: &Vector3, n: &Vector3) -> Vector3 {
    v - n * n.dot(v)
}

fn centroid_o(
    c: &GraspContact,
    n: &Vector3,
    centroid: &Vector3,
    size: f64,
    contacts: &[GraspContact],
) -> Vector3 {
    let threshold = DEGENERATE_TANGENT * size;
    let r = c.position.coords;
    let to_centroid = tangential(&(centroid - r), n);
    if size > 0.0 && to_centroid.norm() > threshold {
        return to_centroid.normalize();
    }
    let mut best: Option<Vector3> = None;
    for other in contacts {
        let d = tangential(&(other.position.coords - r), n);
        if size > 0.0 && d.norm() > threshold && best.is_none_or(|b| d.norm() > b.norm()) {
            best = Some(d);
        }
    }
    if let Some(d) = best {
        return d.normalize();
    }
    let mut axis = 0;
    for k in 1..3 {
        if n[k].abs() < n[axis].abs() {
            axis = k;
        }
    }
    tangential(&Vector3::ith(axis, 1.0), n).normalize()
}

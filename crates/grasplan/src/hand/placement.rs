//! Palm placements: the set of hand poses relative to the object that Algorithm 1 searches
//! (Step 1 and Step 5), given as surface patches with a parameter grid and the roll θ.
//!
//! For a palm contact point r_p on the object with inward unit normal n_p and tangents
//! (o_p, t_p) (a right-handed frame, o_p × t_p = n_p), the hand pose is (Section 5)
//!
//! ```text
//! R_OH = [o_p  t_p  n_p] R(θ),      p_OH = r_p − R_OH · palm_point
//! ```
//!
//! With the palm point [0, 0, h] this is the paper's p_OH = r_p − h n_p. `object_from_hand`
//! is the isometry (R_OH, p_OH).
//!
//! # Approach placements
//!
//! [`Patch::Approach`] needs no hand-written patch: for each unit direction u of a set of
//! directions (a Fibonacci sphere or an elevation × azimuth grid), the palm point starts at
//! c + R u, outside the object (c the centre, R 1.01 × the largest distance from c to a corner
//! of the object's bounding box), and moves along −u until it first touches the object
//! ([`Object::first_hit`], exact). Then r_p is the hit, n_p = −(the object's outward normal
//! there), o_p the projection of the object's z axis on the tangent plane (of its x axis when
//! n_p is within [`POLE_TOLERANCE`] of ±z), normalised, and t_p = n_p × o_p. On a sphere this
//! is exactly the sphere patch's frame at the same latitude and longitude (away from the
//! poles). A ray that misses the object is skipped and counted. A hit whose palm point is
//! not on the object's surface (farther than [`APPROACH_SURFACE_TOLERANCE`] × the object's
//! bounding radius from it, which a part whose distance query is off could cause) is
//! dropped with its θ values and counted ([`Enumeration::dropped_placements`]): one
//! placement that cannot be made does not sink the set.

use crate::geometry::{Isometry3, Object, Point3, UnitVector3, Vector3};
use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion};
use thiserror::Error;

/// Why a placement set could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlacementError {
    /// A grid that yields no value.
    #[error("{patch}: grid `{grid}` is empty ({reason})")]
    EmptyGrid {
        /// Which patch.
        patch: String,
        /// Which parameter grid.
        grid: &'static str,
        /// Why.
        reason: String,
    },
    /// A grid with a non-finite or non-positive step, or non-finite bounds, or too many values.
    #[error("{patch}: grid `{grid}`: {reason}")]
    BadGrid {
        /// Which patch.
        patch: String,
        /// Which parameter grid.
        grid: &'static str,
        /// Why.
        reason: String,
    },
    /// Bad patch geometry (a radius ≤ 0, axes that are not orthonormal, non-finite values).
    #[error("{patch}: {reason}")]
    BadPatch {
        /// Which patch.
        patch: String,
        /// Why.
        reason: String,
    },
    /// No approach ray touches the object.
    #[error("{patch}: none of the {rays} approach directions reaches the object")]
    NoHit {
        /// Which patch.
        patch: String,
        /// How many rays were cast.
        rays: usize,
    },
}

/// Below this |n_pᵀz| − 1 (in absolute value), an approach placement's o_p is the projection
/// of the object's x axis instead of its z axis (the z axis is nearly normal to the surface).
pub const POLE_TOLERANCE: f64 = 1e-6;

/// How an approach patch chooses its unit directions u (object frame).
#[derive(Debug, Clone, PartialEq)]
pub enum Directions {
    /// `count` directions of the Fibonacci (golden-spiral) sphere: for k = 0..count,
    /// u_z = 1 − (2k + 1)/count, azimuth k · π(3 − √5). Nearly uniform for any count.
    Fibonacci {
        /// How many directions, ≥ 1.
        count: usize,
    },
    /// u = [cos e cos a, cos e sin a, sin e] for every elevation e (outer) and azimuth a.
    Grid {
        /// Elevation grid e (rad), in −π/2..=π/2.
        elevation: Grid,
        /// Azimuth grid a (rad).
        azimuth: Grid,
    },
}

/// The placements of a set, with the approach rays that missed the object and the
/// placements dropped because their palm point is not on the object's surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Enumeration {
    /// The placements, in the set's order.
    pub placements: Vec<Placement>,
    /// Approach directions whose ray missed the object (0 for the other patches).
    pub missed_rays: usize,
    /// Approach placements (directions × θ) left out because the hit's palm point is
    /// farther than [`APPROACH_SURFACE_TOLERANCE`] × the bounding radius from the object's
    /// surface (0 for the other patches).
    pub dropped_placements: usize,
}

/// An approach hit whose palm point is farther than this × the object's bounding radius from
/// the object's surface is dropped. A thousandth of the search's default
/// `palm_on_surface_tolerance` (1e-6), so that every placement kept passes the search's
/// check; a thousand times the ray cast's own tolerance (1e-12).
pub const APPROACH_SURFACE_TOLERANCE: f64 = 1e-9;

/// The largest number of values one grid may produce.
pub const MAX_GRID_VALUES: usize = 1_000_000;

/// A one-dimensional parameter grid: `start + k·step` for k = 0, 1, ... while the value is
/// below `stop` (or equal to it, within 1e-9 of a step, when `include_stop`); or explicit values.
#[derive(Debug, Clone, PartialEq)]
pub enum Grid {
    /// An arithmetic grid.
    Range {
        /// First value.
        start: f64,
        /// Bound.
        stop: f64,
        /// Step, > 0.
        step: f64,
        /// Whether `stop` itself is a grid value (closed range, e.g. φ ∈ [0, π/2]) or not
        /// (half-open, e.g. ψ ∈ [0, 2π)).
        include_stop: bool,
    },
    /// Explicit values, in order.
    Values(Vec<f64>),
}

impl Grid {
    /// The grid's values, computed as `start + k·step` (no accumulated rounding).
    pub fn values(&self, patch: &str, grid: &'static str) -> Result<Vec<f64>, PlacementError> {
        match self {
            Grid::Values(v) => {
                if v.is_empty() {
                    return Err(PlacementError::EmptyGrid {
                        patch: patch.into(),
                        grid,
                        reason: "no values given".into(),
                    });
                }
                if v.iter().any(|x| !x.is_finite()) {
                    return Err(PlacementError::BadGrid {
                        patch: patch.into(),
                        grid,
                        reason: "non-finite value".into(),
                    });
                }
                Ok(v.clone())
            }
            &Grid::Range {
                start,
                stop,
                step,
                include_stop,
            } => {
                if !(start.is_finite() && stop.is_finite()) {
                    return Err(PlacementError::BadGrid {
                        patch: patch.into(),
                        grid,
                        reason: "bounds must be finite".into(),
                    });
                }
                if !(step.is_finite() && step > 0.0) {
                    return Err(PlacementError::BadGrid {
                        patch: patch.into(),
                        grid,
                        reason: format!("step must be finite and positive, got {step}"),
                    });
                }
                let span = (stop - start) / step;
                let eps = 1e-9;
                let count = if include_stop {
                    (span + eps).floor() + 1.0
                } else {
                    (span - eps).ceil()
                };
                if count < 1.0 {
                    return Err(PlacementError::EmptyGrid {
                        patch: patch.into(),
                        grid,
                        reason: format!(
                            "start {start}, stop {stop}, step {step} give no value{}",
                            if include_stop { "" } else { " below stop" }
                        ),
                    });
                }
                if count > MAX_GRID_VALUES as f64 {
                    return Err(PlacementError::BadGrid {
                        patch: patch.into(),
                        grid,
                        reason: format!("{count} values exceed the limit of {MAX_GRID_VALUES}"),
                    });
                }
                Ok((0..count as usize)
                    .map(|k| start + k as f64 * step)
                    .collect())
            }
        }
    }
}

/// A surface patch of palm contact points, with its parameterisation.
#[derive(Debug, Clone, PartialEq)]
pub enum Patch {
    /// A sphere patch (Example 1): r_p = c + R z(φ, ψ), z = [cos φ cos ψ, cos φ sin ψ, sin φ],
    /// n_p = −z, o_p = ∂z/∂φ = [−sin φ cos ψ, −sin φ sin ψ, cos φ], t_p = [−sin ψ, cos ψ, 0].
    Sphere {
        /// Centre of the sphere (object frame).
        center: Point3,
        /// Radius \[length\], > 0.
        radius: f64,
        /// Latitude grid φ \[rad\].
        phi: Grid,
        /// Longitude grid ψ \[rad\].
        psi: Grid,
    },
    /// A planar disc patch (Example 2): r_p = c + φ (cos ψ u + sin ψ v), with a fixed palm
    /// frame (o_p, t_p, n_p).
    Disc {
        /// Centre of the disc (object frame).
        center: Point3,
        /// In-plane unit axis for ψ = 0.
        u: Vector3,
        /// In-plane unit axis for ψ = π/2.
        v: Vector3,
        /// Palm tangent o_p.
        o: Vector3,
        /// Palm tangent t_p.
        t: Vector3,
        /// Inward normal n_p (into the object); (o, t, n) right-handed orthonormal.
        n: Vector3,
        /// Radius grid φ \[length\].
        phi: Grid,
        /// Angle grid ψ \[rad\].
        psi: Grid,
    },
    /// Approach directions around the object (see the module documentation): the palm moves
    /// along −u until it touches the object. Parameters: elevation, azimuth (of u), θ.
    Approach {
        /// The centre c the directions start from (object frame); `None`: the centre of the
        /// object's bounding box. Must lie in the bounding box.
        center: Option<Point3>,
        /// The directions.
        directions: Directions,
    },
    /// Explicit hand poses (from another planner, a dataset, a teleoperation log): each is
    /// `object_from_hand` (R_OH, p_OH) at θ = 0. The palm point r_p = R_OH · palm_point +
    /// p_OH must lie on the object's surface (the search checks it, as for every patch), n_p
    /// is the hand's z axis R_OH e_z and (o_p, t_p) its x and y axes; θ rolls the hand about
    /// n_p through r_p, as for the other patches. Parameters: `pose` (the index), θ.
    Poses {
        /// The hand poses, object frame.
        poses: Vec<Isometry3>,
        /// The `pose` parameter of the first pose (the others follow): 0 for a set of its
        /// own; the one-pose set of [`PlacementSet::at`] keeps its pose's index.
        first: usize,
    },
}

/// A named set of placements: a patch and the roll grid θ \[rad\].
#[derive(Debug, Clone, PartialEq)]
pub struct PlacementSet {
    /// A name for reports and errors.
    pub name: String,
    /// The patch.
    pub patch: Patch,
    /// Roll about n_p \[rad\].
    pub theta: Grid,
}

/// One palm placement: the palm contact and the hand pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// Index of the placement set it comes from.
    pub set: usize,
    /// The parameters by name, e.g. `[("phi", 0.0), ("psi", π), ("theta", 0.0)]`; a pose
    /// patch's are `[("pose", index), ("", 0.0), ("theta", θ)]` (an empty name is no
    /// parameter: reports leave it out).
    pub params: [(&'static str, f64); 3],
    /// Palm contact point r_p (object frame).
    pub palm_point: Point3,
    /// Inward unit normal n_p at r_p.
    pub palm_normal: UnitVector3,
    /// Palm tangents (o_p, t_p) as printed by the paper (the palm's cone basis).
    pub palm_tangents: (Vector3, Vector3),
    /// `object_from_hand` = (R_OH, p_OH).
    pub object_from_hand: Isometry3,
}

/// Frame at a patch point: (r_p, o_p, t_p, n_p), for the sphere and disc patches.
fn patch_frame(patch: &Patch, phi: f64, psi: f64) -> (Point3, Vector3, Vector3, Vector3) {
    match patch {
        Patch::Sphere { center, radius, .. } => {
            let (sf, cf) = phi.sin_cos();
            let (ss, cs) = psi.sin_cos();
            let z = Vector3::new(cf * cs, cf * ss, sf);
            let o = Vector3::new(-sf * cs, -sf * ss, cf);
            let t = Vector3::new(-ss, cs, 0.0);
            (center + *radius * z, o, t, -z)
        }
        Patch::Disc {
            center,
            u,
            v,
            o,
            t,
            n,
            ..
        } => {
            let (ss, cs) = psi.sin_cos();
            (center + phi * (cs * u + ss * v), *o, *t, *n)
        }
        Patch::Approach { .. } | Patch::Poses { .. } => {
            unreachable!("approach and pose frames come from `approach_frames` and `pose_frames`")
        }
    }
}

/// The palm tangents of an approach placement at inward normal `n`: o_p the normalised
/// projection of the z axis on the tangent plane (the x axis near the poles, see
/// [`POLE_TOLERANCE`]), t_p = n × o_p, so that o_p × t_p = n.
pub fn approach_tangents(n: &Vector3) -> (Vector3, Vector3) {
    let axis = if (n.z.abs() - 1.0).abs() <= POLE_TOLERANCE {
        Vector3::x()
    } else {
        Vector3::z()
    };
    let o = (axis - n * n.dot(&axis)).normalize();
    (o, n.cross(&o))
}

/// One approach direction with its (elevation, azimuth) \[rad\].
fn approach_directions(
    name: &str,
    directions: &Directions,
) -> Result<Vec<(f64, f64, Vector3)>, PlacementError> {
    match directions {
        &Directions::Fibonacci { count } => {
            if count == 0 {
                return Err(PlacementError::EmptyGrid {
                    patch: name.into(),
                    grid: "count",
                    reason: "an approach patch needs at least one direction".into(),
                });
            }
            if count > MAX_GRID_VALUES {
                return Err(PlacementError::BadGrid {
                    patch: name.into(),
                    grid: "count",
                    reason: format!("{count} directions exceed the limit of {MAX_GRID_VALUES}"),
                });
            }
            Ok((0..count)
                .map(|k| {
                    let u = crate::geometry::fibonacci_direction(k, count);
                    let elevation = u.z.clamp(-1.0, 1.0).asin();
                    let azimuth = u.y.atan2(u.x).rem_euclid(std::f64::consts::TAU);
                    (elevation, azimuth, u)
                })
                .collect())
        }
        Directions::Grid { elevation, azimuth } => {
            let es = elevation.values(name, "elevation")?;
            let azs = azimuth.values(name, "azimuth")?;
            let half_pi = std::f64::consts::FRAC_PI_2 * (1.0 + 1e-12);
            if let Some(e) = es.iter().find(|e| e.abs() > half_pi) {
                return Err(PlacementError::BadGrid {
                    patch: name.into(),
                    grid: "elevation",
                    reason: format!("elevation {}° is outside [−90°, 90°]", e.to_degrees()),
                });
            }
            if es.len() * azs.len() > MAX_GRID_VALUES {
                return Err(PlacementError::BadGrid {
                    patch: name.into(),
                    grid: "elevation × azimuth",
                    reason: format!(
                        "{} directions exceed the limit of {MAX_GRID_VALUES}",
                        es.len() * azs.len()
                    ),
                });
            }
            let mut out = Vec::with_capacity(es.len() * azs.len());
            for &e in &es {
                for &a in &azs {
                    let (se, ce) = e.sin_cos();
                    let (sa, ca) = a.sin_cos();
                    out.push((e, a, Vector3::new(ce * ca, ce * sa, se)));
                }
            }
            Ok(out)
        }
    }
}

/// The parameter names of a pose patch: the pose's index and θ (an empty name is no
/// parameter).
const POSE_PARAMS: [&str; 3] = ["pose", "", "theta"];

/// The frames (index, 0, r_p, o_p, t_p, n_p) of explicit poses.
fn pose_frames(
    name: &str,
    poses: &[Isometry3],
    first: usize,
    palm_point: &Point3,
) -> Result<Vec<PatchPoint>, PlacementError> {
    if poses.is_empty() {
        return Err(PlacementError::BadPatch {
            patch: name.into(),
            reason: "a pose patch needs at least one pose".into(),
        });
    }
    poses
        .iter()
        .enumerate()
        .map(|(i, pose)| {
            let finite = pose.translation.vector.iter().all(|c| c.is_finite())
                && pose.rotation.coords.iter().all(|c| c.is_finite());
            if !finite {
                return Err(PlacementError::BadPatch {
                    patch: name.into(),
                    reason: format!("pose {i} is not finite"),
                });
            }
            let m = pose.rotation.to_rotation_matrix().into_inner();
            Ok((
                (first + i) as f64,
                0.0,
                pose * palm_point,
                m.column(0).into_owned(),
                m.column(1).into_owned(),
                m.column(2).into_owned(),
            ))
        })
        .collect()
}

/// A patch point before the roll: (first parameter, second parameter, r_p, o_p, t_p, n_p).
type PatchPoint = (f64, f64, Point3, Vector3, Vector3, Vector3);

/// The frames (elevation, azimuth, r_p, o_p, t_p, n_p) of an approach patch, the number of
/// rays that missed and the number of hits dropped as not on the surface.
fn approach_frames(
    name: &str,
    center: &Option<Point3>,
    directions: &Directions,
    object: &Object,
) -> Result<(Vec<PatchPoint>, usize, usize), PlacementError> {
    let (box_centre, half) = object.bounding_box();
    let c = match center {
        Some(c) => {
            if !c.iter().all(|x| x.is_finite()) {
                return Err(PlacementError::BadPatch {
                    patch: name.into(),
                    reason: "centre must be finite".into(),
                });
            }
            let off = c - box_centre;
            if (0..3).any(|i| off[i].abs() > half[i] * (1.0 + 1e-12)) {
                return Err(PlacementError::BadPatch {
                    patch: name.into(),
                    reason: format!(
                        "centre [{}, {}, {}] is outside the object's bounding box",
                        c.x, c.y, c.z
                    ),
                });
            }
            *c
        }
        None => box_centre,
    };
    // The farthest bounding-box corner from c, with a margin: the start is outside.
    let reach = Vector3::new(
        (c.x - box_centre.x).abs() + half.x,
        (c.y - box_centre.y).abs() + half.y,
        (c.z - box_centre.z).abs() + half.z,
    )
    .norm();
    let start_radius = 1.01 * reach + f64::MIN_POSITIVE;
    let dirs = approach_directions(name, directions)?;
    let mut frames = Vec::with_capacity(dirs.len());
    let mut missed = 0;
    let mut dropped = 0;
    let on_surface = APPROACH_SURFACE_TOLERANCE * object.bounding_radius();
    for (e, a, u) in &dirs {
        let origin = c + u * start_radius;
        let down = UnitVector3::new_unchecked(-u);
        match object.first_hit(&origin, &down, 2.0 * start_radius) {
            Some(hit) => {
                let d = object.ball_contact(&hit.point, 0.0).contact.dist;
                // NaN counts as off the surface.
                if d.is_nan() || d.abs() > on_surface {
                    dropped += 1;
                    continue;
                }
                let n = -hit.normal.into_inner();
                let (o, t) = approach_tangents(&n);
                frames.push((*e, *a, hit.point, o, t, n));
            }
            None => missed += 1,
        }
    }
    if frames.is_empty() {
        // Every ray missed, or hit off the surface.
        return Err(PlacementError::NoHit {
            patch: name.into(),
            rays: dirs.len(),
        });
    }
    Ok((frames, missed, dropped))
}

fn check_frame(name: &str, vecs: &[(&str, &Vector3)]) -> Result<(), PlacementError> {
    for (label, v) in vecs {
        if !v.iter().all(|c| c.is_finite()) || (v.norm() - 1.0).abs() > 1e-9 {
            return Err(PlacementError::BadPatch {
                patch: name.into(),
                reason: format!("`{label}` must be a unit vector"),
            });
        }
    }
    Ok(())
}

impl PlacementSet {
    /// Every placement of this set: sphere and disc patches in the order φ (outer), ψ, θ
    /// (inner); approach patches in the order of their directions, then θ; pose patches in the order of their poses, then θ. `object` is the
    /// object the palm approaches (used by approach patches only).
    pub fn placements(
        &self,
        set_index: usize,
        palm_point: &Point3,
        object: &Object,
    ) -> Result<Vec<Placement>, PlacementError> {
        Ok(self.enumerate(set_index, palm_point, object)?.placements)
    }

    /// [`Self::placements`], with the number of approach rays that missed the object.
    pub fn enumerate(
        &self,
        set_index: usize,
        palm_point: &Point3,
        object: &Object,
    ) -> Result<Enumeration, PlacementError> {
        let name = self.name.as_str();
        let mut missed_rays = 0;
        let mut dropped_directions = 0;
        let (frames, names): (Vec<PatchPoint>, _) = match &self.patch {
            Patch::Sphere {
                center,
                radius,
                phi,
                psi,
            } => {
                if !(radius.is_finite() && *radius > 0.0 && center.iter().all(|c| c.is_finite())) {
                    return Err(PlacementError::BadPatch {
                        patch: name.into(),
                        reason: format!("sphere radius must be finite and positive, got {radius}"),
                    });
                }
                (self.grid_frames(phi, psi)?, ["phi", "psi", "theta"])
            }
            Patch::Disc {
                center,
                u,
                v,
                o,
                t,
                n,
                phi,
                psi,
            } => {
                if !center.iter().all(|c| c.is_finite()) {
                    return Err(PlacementError::BadPatch {
                        patch: name.into(),
                        reason: "centre must be finite".into(),
                    });
                }
                check_frame(name, &[("u", u), ("v", v), ("o", o), ("t", t), ("n", n)])?;
                if u.dot(v).abs() > 1e-9 || u.dot(n).abs() > 1e-9 || v.dot(n).abs() > 1e-9 {
                    return Err(PlacementError::BadPatch {
                        patch: name.into(),
                        reason: "u and v must be orthogonal to each other and to n".into(),
                    });
                }
                if o.dot(t).abs() > 1e-9 || (o.cross(t) - n).norm() > 1e-9 {
                    return Err(PlacementError::BadPatch {
                        patch: name.into(),
                        reason: "(o, t, n) must be a right-handed orthonormal frame".into(),
                    });
                }
                (self.grid_frames(phi, psi)?, ["phi", "psi", "theta"])
            }
            Patch::Approach { center, directions } => {
                let (frames, missed, dropped) = approach_frames(name, center, directions, object)?;
                missed_rays = missed;
                dropped_directions = dropped;
                (frames, ["elevation", "azimuth", "theta"])
            }
            Patch::Poses { poses, first } => {
                (pose_frames(name, poses, *first, palm_point)?, POSE_PARAMS)
            }
        };
        let theta = self.theta.values(name, "theta")?;
        let total = frames.len() * theta.len();
        if total > MAX_GRID_VALUES {
            return Err(PlacementError::BadGrid {
                patch: name.into(),
                grid: "placements × theta",
                reason: format!("{total} placements exceed the limit of {MAX_GRID_VALUES}"),
            });
        }
        let mut out = Vec::with_capacity(total);
        for (f, p, r_p, o, t, n) in frames {
            let frame = Matrix3::from_columns(&[o, t, n]);
            for &th in &theta {
                let roll = Rotation3::from_axis_angle(&Vector3::z_axis(), th);
                let r_oh = Rotation3::from_matrix_unchecked(frame) * roll;
                let rot = UnitQuaternion::from_rotation_matrix(&r_oh);
                let p_oh = r_p - (rot * palm_point.coords);
                out.push(Placement {
                    set: set_index,
                    params: [(names[0], f), (names[1], p), (names[2], th)],
                    palm_point: r_p,
                    palm_normal: UnitVector3::new_normalize(n),
                    palm_tangents: (o, t),
                    object_from_hand: Isometry3::from_parts(Translation3::from(p_oh), rot),
                });
            }
        }
        Ok(Enumeration {
            placements: out,
            missed_rays,
            dropped_placements: dropped_directions * theta.len(),
        })
    }

    /// The set of the one placement of this set's patch at `params` (φ, ψ, θ, or
    /// elevation, azimuth, θ for an approach patch, pose, 0, θ for a pose patch, as in
    /// [`Placement::params`], in radians and the length unit): the same patch with one-value grids, so that the placement is
    /// made by the same formulas as the set's own (bit for bit at a grid point of a sphere
    /// or disc patch). An approach patch's direction is then given by its elevation and
    /// azimuth, whatever its set of directions.
    pub fn at(&self, params: [f64; 3]) -> PlacementSet {
        let one = |x: f64| Grid::Values(vec![x]);
        let patch = match &self.patch {
            Patch::Sphere { center, radius, .. } => Patch::Sphere {
                center: *center,
                radius: *radius,
                phi: one(params[0]),
                psi: one(params[1]),
            },
            Patch::Disc {
                center,
                u,
                v,
                o,
                t,
                n,
                ..
            } => Patch::Disc {
                center: *center,
                u: *u,
                v: *v,
                o: *o,
                t: *t,
                n: *n,
                phi: one(params[0]),
                psi: one(params[1]),
            },
            Patch::Approach { center, .. } => Patch::Approach {
                center: *center,
                directions: Directions::Grid {
                    elevation: one(params[0]),
                    azimuth: one(params[1]),
                },
            },
            // The pose of that index (none: an index out of range, an empty set).
            Patch::Poses { poses, first } => {
                let k = params[0] - *first as f64;
                let pose = (k >= 0.0 && k.fract() == 0.0)
                    .then(|| poses.get(k as usize))
                    .flatten();
                Patch::Poses {
                    poses: pose.into_iter().copied().collect(),
                    first: params[0].max(0.0) as usize,
                }
            }
        };
        PlacementSet {
            name: self.name.clone(),
            patch,
            theta: one(params[2]),
        }
    }

    /// The frames of a sphere or disc patch over its φ × ψ grid.
    fn grid_frames(&self, phi: &Grid, psi: &Grid) -> Result<Vec<PatchPoint>, PlacementError> {
        let name = self.name.as_str();
        let phi = phi.values(name, "phi")?;
        let psi = psi.values(name, "psi")?;
        if phi.len() * psi.len() > MAX_GRID_VALUES {
            return Err(PlacementError::BadGrid {
                patch: name.into(),
                grid: "phi × psi",
                reason: format!(
                    "{} placements exceed the limit of {MAX_GRID_VALUES}",
                    phi.len() * psi.len()
                ),
            });
        }
        let mut frames = Vec::with_capacity(phi.len() * psi.len());
        for &f in &phi {
            for &p in &psi {
                let (r_p, o, t, n) = patch_frame(&self.patch, f, p);
                frames.push((f, p, r_p, o, t, n));
            }
        }
        Ok(frames)
    }
}

/// For every placement, the index of the first earlier placement with the same hand pose
/// (position within `position_tolerance`, rotation matrix entries within 1e-9), or `None`.
/// Such placements arise at the pole of a sphere patch and at the centre of a disc.
pub fn identical_poses(placements: &[Placement], position_tolerance: f64) -> Vec<Option<usize>> {
    use std::collections::HashMap;
    let key = |pl: &Placement| -> [i64; 12] {
        let m = pl.object_from_hand.rotation.to_rotation_matrix();
        let p = pl.object_from_hand.translation.vector;
        let mut k = [0i64; 12];
        for (i, c) in p.iter().enumerate() {
            k[i] = (c / position_tolerance).round() as i64;
        }
        for (i, c) in m.matrix().iter().enumerate() {
            k[3 + i] = (c / 1e-9).round() as i64;
        }
        k
    };
    let mut first: HashMap<[i64; 12], usize> = HashMap::with_capacity(placements.len());
    placements
        .iter()
        .enumerate()
        .map(|(i, pl)| {
            let k = key(pl);
            match first.get(&k) {
                Some(&j) => Some(j),
                None => {
                    first.insert(k, i);
                    None
                }
            }
        })
        .collect()
}

/// θ ∈ [0, 2π/3) in steps of π/12, the roll grid of both case studies (Section 5).
fn paper_theta() -> Grid {
    Grid::Range {
        start: 0.0,
        stop: 2.0 * std::f64::consts::PI / 3.0,
        step: std::f64::consts::PI / 12.0,
        include_stop: false,
    }
}

/// Example 1's placements (mm): the palm on the bulb's sphere S (R0 = 20), φ ∈ [0, π/2] in
/// steps of π/8, ψ ∈ [0, 2π) in steps of π/4, θ ∈ [0, 2π/3) in steps of π/12: 320 placements.
/// `examples/bulb.toml` describes the same set.
pub fn paper_bulb_placements() -> PlacementSet {
    use std::f64::consts::PI;
    PlacementSet {
        name: "sphere S".into(),
        patch: Patch::Sphere {
            center: Point3::origin(),
            radius: 20.0,
            phi: Grid::Range {
                start: 0.0,
                stop: PI / 2.0,
                step: PI / 8.0,
                include_stop: true,
            },
            psi: Grid::Range {
                start: 0.0,
                stop: 2.0 * PI,
                step: PI / 4.0,
                include_stop: false,
            },
        },
        theta: paper_theta(),
    }
}

/// Example 2's placements (mm): the palm on the bottle's upper face z = 10, r_p =
/// [φ cos ψ, φ sin ψ, 10], φ ∈ [0, 8] in steps of 2, ψ ∈ [0, 2π) in steps of π/8, with the
/// printed frame n_p = [0 0 −1], o_p = [0 1 0], t_p = [1 0 0]: 640 placements.
/// `examples/bottle.toml` describes the same set.
pub fn paper_bottle_placements() -> PlacementSet {
    use std::f64::consts::PI;
    PlacementSet {
        name: "upper face of E".into(),
        patch: Patch::Disc {
            center: Point3::new(0.0, 0.0, 10.0),
            u: Vector3::x(),
            v: Vector3::y(),
            o: Vector3::y(),
            t: Vector3::x(),
            n: -Vector3::z(),
            phi: Grid::Range {
                start: 0.0,
                stop: 8.0,
                step: 2.0,
                include_stop: true,
            },
            psi: Grid::Range {
                start: 0.0,
                stop: 2.0 * PI,
                step: PI / 8.0,
                include_stop: false,
            },
        },
        theta: paper_theta(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn bulb_set() -> PlacementSet {
        paper_bulb_placements()
    }

    #[test]
    fn bulb_grid_has_5_by_8_by_8_placements() {
        let pls = bulb_set()
            .placements(
                0,
                &Point3::new(0.0, 0.0, 30.0),
                &crate::geometry::paper_objects::bulb(),
            )
            .unwrap();
        assert_eq!(pls.len(), 320);
    }

    #[test]
    fn sphere_patch_frame_is_right_handed_and_matches_example_1() {
        let pls = bulb_set()
            .placements(
                0,
                &Point3::new(0.0, 0.0, 30.0),
                &crate::geometry::paper_objects::bulb(),
            )
            .unwrap();
        for pl in &pls {
            let (o, t) = pl.palm_tangents;
            assert!((o.cross(&t) - pl.palm_normal.into_inner()).norm() < 1e-12);
            // p_OH = r_p − h n_p
            let expect = pl.palm_point - 30.0 * pl.palm_normal.into_inner();
            assert!((pl.object_from_hand.translation.vector - expect.coords).norm() < 1e-12);
            // R_OH e_z = n_p
            let ez = pl.object_from_hand.rotation * Vector3::z();
            assert!((ez - pl.palm_normal.into_inner()).norm() < 1e-12);
        }
        // φ = 0, ψ = π: r_p = [−20, 0, 0], n_p = [1, 0, 0].
        let pl = pls
            .iter()
            .find(|p| {
                p.params[0].1 == 0.0 && (p.params[1].1 - PI).abs() < 1e-12 && p.params[2].1 == 0.0
            })
            .unwrap();
        assert!((pl.palm_point - Point3::new(-20.0, 0.0, 0.0)).norm() < 1e-12);
        assert!((pl.palm_normal.into_inner() - Vector3::x()).norm() < 1e-12);
    }

    #[test]
    fn pole_placements_collapse_to_distinct_roll_angles() {
        let pls = bulb_set()
            .placements(
                0,
                &Point3::new(0.0, 0.0, 30.0),
                &crate::geometry::paper_objects::bulb(),
            )
            .unwrap();
        let dup = identical_poses(&pls, 1e-9);
        // At φ = π/2 the pose depends on ψ − θ only: 64 placements, 24 distinct poses
        // (ψ − θ = (3a − b)π/12 covers every residue mod 24). Elsewhere all poses differ.
        let pole: Vec<_> = (0..pls.len())
            .filter(|&i| (pls[i].params[0].1 - PI / 2.0).abs() < 1e-12)
            .collect();
        assert_eq!(pole.len(), 64);
        assert_eq!(pole.iter().filter(|&&i| dup[i].is_none()).count(), 24);
        assert_eq!(dup.iter().filter(|d| d.is_some()).count(), 64 - 24);
    }

    #[test]
    fn empty_and_bad_grids_are_errors() {
        let g = Grid::Range {
            start: 1.0,
            stop: 1.0,
            step: 0.1,
            include_stop: false,
        };
        assert!(matches!(
            g.values("p", "psi"),
            Err(PlacementError::EmptyGrid { .. })
        ));
        let g = Grid::Range {
            start: 0.0,
            stop: 1.0,
            step: 0.0,
            include_stop: true,
        };
        assert!(matches!(
            g.values("p", "psi"),
            Err(PlacementError::BadGrid { .. })
        ));
        assert!(matches!(
            Grid::Values(vec![]).values("p", "phi"),
            Err(PlacementError::EmptyGrid { .. })
        ));
        let g = Grid::Range {
            start: 0.0,
            stop: 8.0,
            step: 2.0,
            include_stop: true,
        };
        assert_eq!(g.values("p", "phi").unwrap(), vec![0.0, 2.0, 4.0, 6.0, 8.0]);
    }
}

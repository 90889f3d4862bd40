//! Hands as data: a palm, fingers as serial chains of revolute or prismatic joints, a convex
//! fingertip on each last link, and the coupling between fingers (paper Section 2.1, eq. 1–3).
//!
//! # Model, state, frames
//!
//! [`HandModel`] is immutable, `Send + Sync`, and shared by every thread of a search; the
//! joint *state* is a plain `f64` per finger (the finger's closing variable `s`, see
//! [`Finger`]), created per candidate at no cost.
//!
//! Frames: the hand frame F_H is the frame of the palm. Each joint's `origin` is the rigid
//! transform from its parent link (the hand frame for the first joint) to the joint frame at
//! zero motion; a revolute joint then rotates about `axis` (a unit vector in the joint frame)
//! by its value \[rad\], a prismatic one translates along it by its value \[length\]. The
//! fingertip and its direction `d` are given in the last joint's frame. The palm contact point
//! is given in the hand frame, and the hand's +z axis is the approach direction: a placement
//! puts +z along the object's inward normal at the palm contact (Section 5).
//!
//! Lengths are in one unit chosen by the caller (the scene's); angles in radians.

pub mod placement;

use crate::geometry::{ConvexShape, Isometry3, Point3, UnitVector3, Vector3};
use nalgebra::{Translation3, UnitQuaternion};
use std::sync::Arc;
use thiserror::Error;

/// Why a hand could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HandError {
    /// A hand needs at least one finger.
    #[error("hand has no fingers")]
    NoFingers,
    /// A finger needs at least one joint.
    #[error("finger `{finger}` has no joints")]
    NoJoints {
        /// The finger's name.
        finger: String,
    },
    /// `lower > upper`, or a limit is not finite.
    #[error(
        "finger `{finger}`, joint {joint}: limits [{lower}, {upper}] are inverted or not finite"
    )]
    BadLimits {
        /// The finger's name.
        finger: String,
        /// The joint's index in the chain (0-based).
        joint: usize,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A joint axis that is zero or not finite.
    #[error("finger `{finger}`, joint {joint}: axis must be a finite non-zero vector")]
    BadAxis {
        /// The finger's name.
        finger: String,
        /// The joint's index.
        joint: usize,
    },
    /// A joint's coupling ratio is not finite, or every ratio of a finger is zero.
    #[error("finger `{finger}`: {reason}")]
    BadCoupling {
        /// The finger's name.
        finger: String,
        /// What is wrong.
        reason: String,
    },
    /// The joint limits leave no value of the finger's closing variable.
    #[error("finger `{finger}`: the joint limits leave an empty closing range")]
    EmptyRange {
        /// The finger's name.
        finger: String,
    },
    /// A fingertip that is degenerate (zero or negative size), or a bad direction `d`.
    #[error("finger `{finger}`: fingertip {reason}")]
    BadFingertip {
        /// The finger's name.
        finger: String,
        /// What is wrong.
        reason: String,
    },
    /// A link's collision geometry that cannot be used.
    #[error("finger `{finger}`, link `{link}`: {reason}")]
    BadLink {
        /// The finger's name (`palm` for the palm's links).
        finger: String,
        /// The link's name.
        link: String,
        /// What is wrong.
        reason: String,
    },
    /// A non-finite number in a pose or the palm.
    #[error("{what}: non-finite value")]
    NonFinite {
        /// Where.
        what: String,
    },
}

/// The kind of a joint (a closed set).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis by the joint value \[rad\].
    Revolute,
    /// Translation along the axis by the joint value \[length\].
    Prismatic,
}

/// One joint of a finger's serial chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// `parent_from_joint` at zero joint value.
    pub origin: Isometry3,
    /// The unit axis, in the joint frame.
    pub axis: UnitVector3,
    /// Lower joint limit [rad or length].
    pub lower: f64,
    /// Upper joint limit [rad or length].
    pub upper: f64,
    /// The joint value as a function of the finger's closing variable s:
    /// `q = offset + ratio · s`. For the paper's hand, ratio 1 and offset 0 (q = β).
    pub ratio: f64,
    /// See `ratio`.
    pub offset: f64,
}

impl Joint {
    /// `parent_from_child` at joint value `q`.
    pub fn transform(&self, q: f64) -> Isometry3 {
        match self.kind {
            JointKind::Revolute => {
                self.origin
                    * Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&self.axis, q),
                    )
            }
            JointKind::Prismatic => {
                self.origin
                    * Isometry3::from_parts(
                        Translation3::from(self.axis.into_inner() * q),
                        UnitQuaternion::identity(),
                    )
            }
        }
    }
}

/// The convex fingertip on a finger's last link.
#[derive(Debug, Clone)]
pub enum Fingertip {
    /// A ball: the paper's fingertips (a hemisphere modelled as a sphere, Section 5). The
    /// exact ball path of the geometry is used.
    Ball {
        /// Centre, in the last joint's frame.
        center: Point3,
        /// Radius \[length\], > 0.
        radius: f64,
    },
    /// Any convex shape, placed at `pose` (`link_from_shape`); the general path is used.
    Shape {
        /// The shape.
        shape: Arc<dyn ConvexShape>,
        /// `link_from_shape`.
        pose: Isometry3,
    },
}

impl Fingertip {
    /// A reference point of the tip in the link frame (the ball's centre, the shape's origin).
    pub fn reference_point(&self) -> Point3 {
        match self {
            Fingertip::Ball { center, .. } => *center,
            Fingertip::Shape { pose, .. } => Point3::from(pose.translation.vector),
        }
    }

    /// Radius of a ball about `reference_point` that contains the tip.
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Fingertip::Ball { radius, .. } => *radius,
            Fingertip::Shape { shape, .. } => shape.bounding_radius(),
        }
    }
}

/// A link's collision geometry, for whole-hand closing (a finger's link, or a piece of the
/// palm): convex pieces in the link's frame.
#[derive(Debug, Clone)]
pub struct Link {
    /// Its name (the robot file's).
    pub name: String,
    /// How many of the finger's joints move it: its frame is the frame after the finger's
    /// first `joints` joints (≥ 1 for a finger's link); 0 for the palm's (the hand frame).
    pub joints: usize,
    /// The name of its parent link in the robot file: a pair of adjacent links is never
    /// checked for collision (they touch at their joint by design).
    pub parent: Option<String>,
    /// Its convex pieces, each a ball or a shape at its pose, in the link's frame.
    pub shapes: Vec<Fingertip>,
}

impl Link {
    /// The radius of a ball about the link frame's origin that holds every piece.
    pub fn reach(&self) -> f64 {
        self.shapes
            .iter()
            .map(|s| s.reference_point().coords.norm() + s.bounding_radius())
            .fold(0.0, f64::max)
    }

    fn check(&self, finger: &str, max_joints: usize) -> Result<(), HandError> {
        let bad = |reason: String| HandError::BadLink {
            finger: finger.to_string(),
            link: self.name.clone(),
            reason,
        };
        if self.joints > max_joints {
            return Err(bad(format!(
                "rides on {} joints, the chain has {max_joints}",
                self.joints
            )));
        }
        if self.shapes.is_empty() {
            return Err(bad("has no collision geometry".into()));
        }
        for shape in &self.shapes {
            match shape {
                Fingertip::Ball { center, radius } => {
                    if !(radius.is_finite() && *radius > 0.0) {
                        return Err(bad(format!("a ball of radius {radius}")));
                    }
                    if !center.iter().all(|c| c.is_finite()) {
                        return Err(bad("a ball centre is not finite".into()));
                    }
                }
                Fingertip::Shape { pose, shape } => {
                    if !is_finite_iso(pose) || !shape.bounding_radius().is_finite() {
                        return Err(bad("a shape's pose or size is not finite".into()));
                    }
                }
            }
        }
        Ok(())
    }
}

/// How far joint `k` can carry what lies beyond it from its parent's frame: its origin's
/// offset, plus a prismatic joint's longest travel.
fn joint_extent(k: &Joint) -> f64 {
    k.origin.translation.vector.norm()
        + if k.kind == JointKind::Prismatic {
            k.lower.abs().max(k.upper.abs())
        } else {
            0.0
        }
}

/// The speed bound of the points within `reach` of the frame after `joints` (base first):
/// joint j moves such a point with speed ≤ |ratio_j| · arm_j, where arm_j bounds the distance
/// from joint j's axis to the point (revolute) or is 1 (prismatic).
fn chain_speed_bound(joints: &[Joint], reach: f64) -> f64 {
    let mut speed_bound = 0.0;
    for (j, joint) in joints.iter().enumerate() {
        let arm = match joint.kind {
            JointKind::Prismatic => 1.0,
            JointKind::Revolute => {
                let downstream: f64 = joints[j + 1..].iter().map(joint_extent).sum();
                downstream + reach
            }
        };
        speed_bound += joint.ratio.abs() * arm;
    }
    speed_bound
}

/// One finger: a serial chain, a fingertip and the side of it that may touch.
///
/// Every joint value is an affine function of one *closing variable* `s` (see
/// [`Joint::ratio`]); [`Finger::s_range`] is the range of `s` the joint limits allow. Closing
/// the finger means sweeping `s` over that range.
#[derive(Debug, Clone)]
pub struct Finger {
    name: String,
    joints: Vec<Joint>,
    tip: Fingertip,
    /// Unit direction `d` of the fingertip, in the last joint's frame: a contact is valid only
    /// on the open hemisphere that `d` points into (ẑᵀ R d < 0, Section 5, condition 2).
    direction: UnitVector3,
    s_lower: f64,
    s_upper: f64,
    /// Bound on |d(tip point)/ds| for every point of the tip (a Lipschitz constant of ρ in s).
    speed_bound: f64,
    /// The links with collision geometry (whole-hand closing); empty for a fingertip-only
    /// finger.
    links: Vec<Link>,
    /// For each link, the bound on the speed of its points per unit of s.
    link_speed: Vec<f64>,
    /// For each link, [`Link::reach`].
    link_reach: Vec<f64>,
    /// The joints' names (the robot file's; `joint j` otherwise).
    joint_names: Vec<String>,
}

impl Finger {
    /// Builds a finger, checking limits, axes, coupling and the fingertip.
    pub fn new(
        name: impl Into<String>,
        joints: Vec<Joint>,
        tip: Fingertip,
        direction: Vector3,
    ) -> Result<Self, HandError> {
        let name = name.into();
        if joints.is_empty() {
            return Err(HandError::NoJoints { finger: name });
        }
        let (mut s_lower, mut s_upper) = (f64::NEG_INFINITY, f64::INFINITY);
        let mut any_moving = false;
        for (j, joint) in joints.iter().enumerate() {
            if !(joint.lower.is_finite() && joint.upper.is_finite()) || joint.lower > joint.upper {
                return Err(HandError::BadLimits {
                    finger: name,
                    joint: j,
                    lower: joint.lower,
                    upper: joint.upper,
                });
            }
            if !joint.axis.iter().all(|c| c.is_finite()) || (joint.axis.norm() - 1.0).abs() > 1e-9 {
                return Err(HandError::BadAxis {
                    finger: name,
                    joint: j,
                });
            }
            if !is_finite_iso(&joint.origin) {
                return Err(HandError::NonFinite {
                    what: format!("finger `{name}`, joint {j} origin"),
                });
            }
            if !(joint.ratio.is_finite() && joint.offset.is_finite()) {
                return Err(HandError::BadCoupling {
                    finger: name,
                    reason: format!("joint {j}: ratio and offset must be finite"),
                });
            }
            // lower ≤ offset + ratio·s ≤ upper
            if joint.ratio != 0.0 {
                any_moving = true;
                let a = (joint.lower - joint.offset) / joint.ratio;
                let b = (joint.upper - joint.offset) / joint.ratio;
                s_lower = s_lower.max(a.min(b));
                s_upper = s_upper.min(a.max(b));
            } else if joint.offset < joint.lower || joint.offset > joint.upper {
                return Err(HandError::EmptyRange { finger: name });
            }
        }
        if !any_moving {
            return Err(HandError::BadCoupling {
                finger: name,
                reason: "every joint ratio is zero: the finger cannot move".into(),
            });
        }
        if s_lower > s_upper {
            return Err(HandError::EmptyRange { finger: name });
        }
        match &tip {
            Fingertip::Ball { center, radius } => {
                if !(radius.is_finite() && *radius > 0.0) {
                    return Err(HandError::BadFingertip {
                        finger: name,
                        reason: format!("ball radius must be finite and positive, got {radius}"),
                    });
                }
                if !center.iter().all(|c| c.is_finite()) {
                    return Err(HandError::NonFinite {
                        what: format!("finger `{name}` fingertip centre"),
                    });
                }
            }
            Fingertip::Shape { pose, .. } => {
                if !is_finite_iso(pose) {
                    return Err(HandError::NonFinite {
                        what: format!("finger `{name}` fingertip pose"),
                    });
                }
            }
        }
        let norm = direction.norm();
        if !(norm.is_finite() && norm > 1e-12) {
            return Err(HandError::BadFingertip {
                finger: name,
                reason: "direction d must be a finite non-zero vector".into(),
            });
        }
        let direction = UnitVector3::new_normalize(direction);

        // Speed bound: joint j moves the tip with speed ≤ |ratio_j| · arm_j, where arm_j bounds
        // the distance from joint j's axis to any tip point (revolute) or is 1 (prismatic).
        let tip_reach = tip.reference_point().coords.norm() + tip.bounding_radius();
        let speed_bound = chain_speed_bound(&joints, tip_reach);
        let joint_names = (0..joints.len()).map(|j| format!("joint {j}")).collect();
        Ok(Finger {
            name,
            joints,
            tip,
            direction,
            s_lower,
            s_upper,
            speed_bound,
            links: Vec::new(),
            link_speed: Vec::new(),
            link_reach: Vec::new(),
            joint_names,
        })
    }

    /// The finger's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The joints, base first.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The finger with the collision geometry of its links (whole-hand closing).
    ///
    /// # Errors
    /// A link riding on more joints than the chain has, or with no or degenerate geometry.
    pub fn with_links(mut self, links: Vec<Link>) -> Result<Self, HandError> {
        for link in &links {
            link.check(&self.name, self.joints.len())?;
        }
        self.link_speed = links
            .iter()
            .map(|l| chain_speed_bound(&self.joints[..l.joints], l.reach()))
            .collect();
        self.link_reach = links.iter().map(Link::reach).collect();
        self.links = links;
        Ok(self)
    }

    /// The finger with its joints' names (one per joint).
    ///
    /// # Errors
    /// A count that differs from the joints'.
    pub fn with_joint_names(mut self, names: Vec<String>) -> Result<Self, HandError> {
        if names.len() != self.joints.len() {
            return Err(HandError::BadLink {
                finger: self.name.clone(),
                link: String::new(),
                reason: format!(
                    "{} joint names for {} joints",
                    names.len(),
                    self.joints.len()
                ),
            });
        }
        self.joint_names = names;
        Ok(self)
    }

    /// The links with collision geometry (empty for a fingertip-only finger).
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The bound on the speed of link `i`'s points per unit of the closing variable.
    pub fn link_speed_bound(&self, i: usize) -> f64 {
        self.link_speed[i]
    }

    /// [`Link::reach`] of link `i`, computed once.
    pub fn link_reach(&self, i: usize) -> f64 {
        self.link_reach[i]
    }

    /// The joints' names.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// The closing variable of the open finger: 0 (the open pose of every closing joint),
    /// clamped to [`Finger::s_range`].
    pub fn open_s(&self) -> f64 {
        0.0f64.clamp(self.s_lower, self.s_upper)
    }

    /// `hand_from_frame` after each number of joints at closing variable `s`: element k is
    /// the frame after the first k joints (element 0 the hand frame).
    pub fn frames(&self, s: f64) -> Vec<Isometry3> {
        self.frames_at(self.joint_values(s))
    }

    /// `hand_from_frame` after each number of joints at the given joint values (one per
    /// joint, base first): as [`Finger::frames`], for values off the closing motion.
    pub fn frames_at(&self, values: impl IntoIterator<Item = f64>) -> Vec<Isometry3> {
        let mut out = Vec::with_capacity(self.joints.len() + 1);
        let mut acc = Isometry3::identity();
        out.push(acc);
        for (j, q) in self.joints.iter().zip(values) {
            acc *= j.transform(q);
            out.push(acc);
        }
        out
    }

    /// A bound on the distance of every point of every link (and the fingertip) from the
    /// hand frame's origin, at any value of the closing variable.
    pub fn outer_radius(&self) -> f64 {
        let chain: f64 = self.joints.iter().map(joint_extent).sum();
        let reach = self.link_reach.iter().copied().fold(
            self.tip.reference_point().coords.norm() + self.tip.bounding_radius(),
            f64::max,
        );
        chain + reach
    }

    /// The fingertip.
    pub fn tip(&self) -> &Fingertip {
        &self.tip
    }

    /// The fingertip direction `d`, in the last joint's frame.
    pub fn direction(&self) -> UnitVector3 {
        self.direction
    }

    /// The range `[lower, upper]` of the closing variable allowed by every joint's limits.
    pub fn s_range(&self) -> (f64, f64) {
        (self.s_lower, self.s_upper)
    }

    /// An upper bound on the speed |dx/ds| of every point of the fingertip (any frame): the
    /// Lipschitz constant that makes the root search of Algorithm 1 exhaustive.
    pub fn speed_bound(&self) -> f64 {
        self.speed_bound
    }

    /// The joint values at closing variable `s`.
    pub fn joint_values(&self, s: f64) -> impl Iterator<Item = f64> + '_ {
        self.joints.iter().map(move |j| j.offset + j.ratio * s)
    }

    /// `hand_from_link`: the pose of the last link (the fingertip's frame) in the hand frame
    /// at closing variable `s` (eq. 1: p_i(β_i), R_i(β_i)).
    pub fn link_pose(&self, s: f64) -> Isometry3 {
        self.joints.iter().fold(Isometry3::identity(), |acc, j| {
            acc * j.transform(j.offset + j.ratio * s)
        })
    }

    /// The fingertip reference point (the ball's centre) in the hand frame: p_iH(β).
    pub fn tip_point(&self, s: f64) -> Point3 {
        self.link_pose(s) * self.tip.reference_point()
    }

    /// The fingertip direction in the hand frame: d_iH(β).
    pub fn tip_direction(&self, s: f64) -> UnitVector3 {
        self.link_pose(s).rotation * self.direction
    }
}

/// How the fingers' closing variables are tied together (eq. 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// One shared actuator: every finger's closing variable is the same value (the paper's
    /// hand: g(β) = Σ (β_i − β_j)² = 0, checked with a tolerance on max |s_i − s_j|).
    SharedActuator,
    /// Each finger closes on its own; no coupling condition.
    Independent,
}

/// The palm: where it touches the object, in the hand frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Palm {
    /// The palm's contact point in the hand frame. The paper's hand: [0, 0, h], h = 30 mm.
    pub point: Point3,
}

/// An immutable hand model, shared across threads.
#[derive(Debug, Clone)]
pub struct HandModel {
    name: String,
    palm: Palm,
    fingers: Vec<Finger>,
    coupling: Coupling,
    /// The palm's collision geometry (whole-hand closing), in the hand frame.
    palm_links: Vec<Link>,
    /// [`Link::reach`] of each palm link.
    palm_reach: Vec<f64>,
}

impl HandModel {
    /// Builds a hand from its parts.
    pub fn new(
        name: impl Into<String>,
        palm: Palm,
        fingers: Vec<Finger>,
        coupling: Coupling,
    ) -> Result<Self, HandError> {
        if fingers.is_empty() {
            return Err(HandError::NoFingers);
        }
        if !palm.point.iter().all(|c| c.is_finite()) {
            return Err(HandError::NonFinite {
                what: "palm point".into(),
            });
        }
        Ok(HandModel {
            name: name.into(),
            palm,
            fingers,
            coupling,
            palm_links: Vec::new(),
            palm_reach: Vec::new(),
        })
    }

    /// The hand with the palm's collision geometry (links fixed to the hand frame).
    ///
    /// # Errors
    /// A link with no or degenerate geometry, or one that rides on a joint.
    pub fn with_palm_links(mut self, links: Vec<Link>) -> Result<Self, HandError> {
        for link in &links {
            link.check("palm", 0)?;
        }
        self.palm_reach = links.iter().map(Link::reach).collect();
        self.palm_links = links;
        Ok(self)
    }

    /// [`Link::reach`] of palm link `i`, computed once.
    pub fn palm_link_reach(&self, i: usize) -> f64 {
        self.palm_reach[i]
    }

    /// The palm's collision geometry, in the hand frame (empty for a fingertip-only hand).
    pub fn palm_links(&self) -> &[Link] {
        &self.palm_links
    }

    /// Whether the hand has collision geometry beyond its fingertips (a hand from a robot
    /// file): whole-hand closing needs it.
    pub fn has_link_geometry(&self) -> bool {
        !self.palm_links.is_empty() || self.fingers.iter().any(|f| !f.links.is_empty())
    }

    /// A bound on the distance of every point of the hand from the hand frame's origin, at
    /// any joint values.
    pub fn outer_radius(&self) -> f64 {
        self.palm_reach
            .iter()
            .copied()
            .chain(self.fingers.iter().map(Finger::outer_radius))
            .fold(self.palm.point.coords.norm(), f64::max)
    }

    /// The hand's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The palm.
    pub fn palm(&self) -> &Palm {
        &self.palm
    }

    /// The fingers.
    pub fn fingers(&self) -> &[Finger] {
        &self.fingers
    }

    /// The coupling between the fingers.
    pub fn coupling(&self) -> Coupling {
        self.coupling
    }

    /// A length scale of the hand (the largest fingertip reach from the hand origin), used to
    /// scale tolerances and to warn about unit mistakes.
    pub fn reach(&self) -> f64 {
        self.fingers
            .iter()
            .map(|f| {
                let (lo, hi) = f.s_range();
                let mid = 0.5 * (lo + hi);
                [lo, mid, hi]
                    .iter()
                    .map(|&s| f.tip_point(s).coords.norm() + f.tip.bounding_radius())
                    .fold(0.0, f64::max)
            })
            .fold(self.palm.point.coords.norm(), f64::max)
    }

    /// The paper's hand (Section 5, Fig. 3) in millimetres: three fingers hinged at radius
    /// R = 10 mm about the axle at 0, 2π/3, 4π/3, link length L = 60 mm, ball fingertips of
    /// r = 5 mm, fingertip direction tilted by α = π/3, palm at h = 30 mm, one actuator.
    ///
    /// The paper prints d_3H with cos/sin(2π/3), which would put finger 3's direction in
    /// finger 2's plane; finger 3 uses 4π/3, as p_3H does. The paper gives no joint limits:
    /// β ∈ [0, π/2] (fingers from parallel to the axle to perpendicular to it). The bundled
    /// hand file `examples/hands/paper_hand.toml` describes the same hand.
    pub fn paper_hand() -> HandModel {
        let (l, r_hinge, r_tip, alpha, h) = (60.0, 10.0, 5.0, std::f64::consts::FRAC_PI_3, 30.0);
        let fingers = (0..3)
            .map(|i| {
                let angle = 2.0 * std::f64::consts::PI * i as f64 / 3.0;
                let origin = Isometry3::from_parts(
                    Translation3::new(r_hinge * angle.cos(), r_hinge * angle.sin(), 0.0),
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
                );
                let joint = Joint {
                    kind: JointKind::Revolute,
                    origin,
                    axis: Vector3::y_axis(),
                    lower: 0.0,
                    upper: std::f64::consts::FRAC_PI_2,
                    ratio: 1.0,
                    offset: 0.0,
                };
                Finger::new(
                    format!("finger {}", i + 1),
                    vec![joint],
                    Fingertip::Ball {
                        center: Point3::new(0.0, 0.0, l),
                        radius: r_tip,
                    },
                    Vector3::new(-alpha.sin(), 0.0, alpha.cos()),
                )
                .expect("the paper's hand is valid")
            })
            .collect();
        HandModel::new(
            "paper three-finger hand",
            Palm {
                point: Point3::new(0.0, 0.0, h),
            },
            fingers,
            Coupling::SharedActuator,
        )
        .expect("the paper's hand is valid")
    }
}

pub(crate) fn is_finite_iso(iso: &Isometry3) -> bool {
    iso.translation.vector.iter().all(|c| c.is_finite())
        && iso.rotation.coords.iter().all(|c| c.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Section 5: p_iH(β) and d_iH(β) in closed form (with 4π/3 in d_3H).
    fn paper_closed_form(i: usize, beta: f64) -> (Vector3, Vector3) {
        let (l, r, alpha) = (60.0, 10.0, PI / 3.0);
        let a = 2.0 * PI * i as f64 / 3.0;
        let p = Vector3::new(
            (l * beta.sin() + r) * a.cos(),
            (l * beta.sin() + r) * a.sin(),
            l * beta.cos(),
        );
        let d = Vector3::new(
            (beta - alpha).sin() * a.cos(),
            (beta - alpha).sin() * a.sin(),
            (beta - alpha).cos(),
        );
        (p, d)
    }

    #[test]
    fn paper_hand_kinematics_match_the_closed_forms_of_section_5() {
        let hand = HandModel::paper_hand();
        for (i, finger) in hand.fingers().iter().enumerate() {
            for k in 0..=50 {
                let beta = k as f64 / 50.0 * PI / 2.0;
                let (p, d) = paper_closed_form(i, beta);
                assert!((finger.tip_point(beta).coords - p).norm() < 1e-12);
                assert!((finger.tip_direction(beta).into_inner() - d).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn speed_bound_bounds_the_fingertip_speed() {
        let hand = HandModel::paper_hand();
        let f = &hand.fingers()[0];
        // True speed of the centre is L = 60; every ball point moves at most L + r.
        assert!(f.speed_bound() >= 60.0 + 5.0 - 1e-12);
        let ds = 1e-6;
        for k in 0..20 {
            let s = k as f64 * 0.07;
            let v = (f.tip_point(s + ds) - f.tip_point(s)).norm() / ds;
            assert!(v <= f.speed_bound());
        }
    }

    #[test]
    fn inverted_limits_are_rejected() {
        let joint = Joint {
            kind: JointKind::Revolute,
            origin: Isometry3::identity(),
            axis: Vector3::y_axis(),
            lower: 1.0,
            upper: 0.0,
            ratio: 1.0,
            offset: 0.0,
        };
        let tip = Fingertip::Ball {
            center: Point3::new(0.0, 0.0, 1.0),
            radius: 0.1,
        };
        let err = Finger::new("f", vec![joint], tip, Vector3::z()).unwrap_err();
        assert!(matches!(err, HandError::BadLimits { .. }), "{err}");
    }

    #[test]
    fn degenerate_fingertip_is_rejected() {
        let joint = Joint {
            kind: JointKind::Revolute,
            origin: Isometry3::identity(),
            axis: Vector3::y_axis(),
            lower: 0.0,
            upper: 1.0,
            ratio: 1.0,
            offset: 0.0,
        };
        for radius in [0.0, -1.0, f64::NAN] {
            let tip = Fingertip::Ball {
                center: Point3::new(0.0, 0.0, 1.0),
                radius,
            };
            let err = Finger::new("f", vec![joint.clone()], tip, Vector3::z()).unwrap_err();
            assert!(matches!(err, HandError::BadFingertip { .. }), "{err}");
        }
        let tip = Fingertip::Ball {
            center: Point3::new(0.0, 0.0, 1.0),
            radius: 0.1,
        };
        let err = Finger::new("f", vec![joint], tip, Vector3::zeros()).unwrap_err();
        assert!(matches!(err, HandError::BadFingertip { .. }), "{err}");
    }
}

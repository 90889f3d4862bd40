//! The hand file (TOML, schema `grasplan-hand/1`).
//!
//! ```toml
//! schema = "grasplan-hand/1"
//! name = "paper three-finger hand"
//! coupling = "shared"            # one actuator; or "independent"
//! units = { length = "mm", angle = "deg" }
//!
//! [palm]
//! point = [0, 0, 30]             # palm contact point, hand frame; +z is the approach axis
//!
//! [[finger]]
//! name = "finger 1"
//! [[finger.joint]]
//! kind = "revolute"              # or "prismatic"
//! xyz = [10, 0, 0]               # parent_from_joint translation
//! rpy = [0, 0, 0]                # parent_from_joint rotation, R = Rz(yaw) Ry(pitch) Rx(roll)
//! axis = [0, 1, 0]               # joint frame
//! limits = [0, 90]               # angle unit (revolute) or length unit (prismatic)
//! ratio = 1                      # joint = offset + ratio · s (optional, default 1)
//! offset = 0                     # optional, default 0
//! [finger.tip]
//! ball = { center = [0, 0, 60], radius = 5 }   # last joint's frame
//! direction = [-0.8660254037844386, 0, 0.5]    # d: the side that may touch
//! ```
//!
//! Instead of `ball`, a fingertip may be any convex shape of the object file format,
//! `shape = { kind = "capsule", radius = 5, half_height = 3 }`, placed by `pose = { xyz, rpy }`
//! in the last joint's frame; it is then searched on the general (GJK/EPA) path. A
//! `polytope` tip whose points are not all vertices of their hull is rejected as non-convex.

use super::object::{PoseFile, ShapeFile};
use super::{parse_toml, read, FileError, LengthUnit, Units};
use crate::geometry::{Isometry3, Point3, Vector3};
use crate::hand::{Coupling, Finger, Fingertip, HandModel, Joint, JointKind, Palm};
use nalgebra::{Translation3, UnitQuaternion};
use serde::Deserialize;
use std::path::Path;

/// The schema identifier this version reads.
pub const HAND_SCHEMA: &str = "grasplan-hand/1";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct HandFile {
    schema: String,
    name: String,
    coupling: CouplingFile,
    units: Units,
    palm: PalmFile,
    finger: Vec<FingerFile>,
}

/// A hand's `coupling` (hand files and hand manifests).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum CouplingFile {
    Shared,
    Independent,
}

impl CouplingFile {
    pub(crate) fn coupling(self) -> Coupling {
        match self {
            CouplingFile::Shared => Coupling::SharedActuator,
            CouplingFile::Independent => Coupling::Independent,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PalmFile {
    point: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FingerFile {
    name: String,
    joint: Vec<JointFile>,
    tip: TipFile,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
enum JointKindFile {
    Revolute,
    Prismatic,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointFile {
    kind: JointKindFile,
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
    axis: [f64; 3],
    limits: [f64; 2],
    #[serde(default = "one")]
    ratio: f64,
    #[serde(default)]
    offset: f64,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TipFile {
    ball: Option<BallTipFile>,
    shape: Option<ShapeFile>,
    #[serde(default)]
    pose: PoseFile,
    direction: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BallTipFile {
    center: [f64; 3],
    radius: f64,
}

/// Loads a hand file, converting lengths to `length_unit` and angles to radians.
pub fn load_hand(path: &Path, length_unit: LengthUnit) -> Result<HandModel, FileError> {
    let text = read(path)?;
    parse_hand(path, &text, length_unit)
}

/// A hand of any kind a scene's `hand` may name, told apart by content: a grasplan hand
/// file (`grasplan-hand/1`), a hand manifest (`grasplan-hand-manifest/1`, naming its robot
/// file), or a robot file (URDF) with its manifest beside it
/// ([`super::robot::manifest_path`]). Returns the hand and the warnings of loading it.
///
/// # Errors
/// As [`load_hand`], [`super::robot::load_manifest`] and [`super::robot::load_robot`].
pub fn load_any_hand(
    path: &Path,
    length_unit: LengthUnit,
) -> Result<(HandModel, Vec<String>), FileError> {
    Ok(match load_hand_or_robot(path, length_unit)? {
        AnyHand::File(hand) => (hand, Vec::new()),
        AnyHand::Robot(r) => (r.hand, r.warnings),
    })
}

/// A hand as [`load_any_hand`] finds it: from a grasplan hand file, or a robot hand (with
/// what its robot file and manifest say).
enum AnyHand {
    File(HandModel),
    Robot(Box<super::robot::RobotHand>),
}

/// Tells the kinds of [`load_any_hand`] apart by content and loads the hand.
fn load_hand_or_robot(path: &Path, length_unit: LengthUnit) -> Result<AnyHand, FileError> {
    let text = read(path)?;
    if super::robot::is_xml(&text) {
        let r = super::robot::load_robot(path, length_unit)?;
        return Ok(AnyHand::Robot(Box::new(r)));
    }
    let schema = toml::from_str::<toml::Table>(&text)
        .ok()
        .and_then(|t| t.get("schema").and_then(|s| s.as_str().map(String::from)));
    if schema.as_deref() == Some(super::robot::MANIFEST_SCHEMA) {
        let r = super::robot::load_manifest(path, length_unit)?;
        return Ok(AnyHand::Robot(Box::new(r)));
    }
    Ok(AnyHand::File(parse_hand(path, &text, length_unit)?))
}

/// Parses the text of a hand file (`path` is used in errors only).
pub fn parse_hand(
    path: &Path,
    text: &str,
    length_unit: LengthUnit,
) -> Result<HandModel, FileError> {
    let (file, doc) = parse_toml::<HandFile>(path, text)?;
    build_hand(path, file, length_unit).map_err(|e| doc.locate(path, e))
}

fn build_hand(
    path: &Path,
    file: HandFile,
    length_unit: LengthUnit,
) -> Result<HandModel, FileError> {
    if file.schema != HAND_SCHEMA {
        return Err(FileError::field(
            path,
            "schema",
            format!("expected \"{HAND_SCHEMA}\", found \"{}\"", file.schema),
        ));
    }
    let k = file.units.length.to(length_unit);
    let a = file.units.angle.radians();
    let v3 = |v: [f64; 3], s: f64| Vector3::new(v[0] * s, v[1] * s, v[2] * s);
    if file.finger.is_empty() {
        return Err(FileError::field(
            path,
            "finger",
            "a hand needs at least one finger",
        ));
    }
    let mut fingers = Vec::with_capacity(file.finger.len());
    for (fi, f) in file.finger.iter().enumerate() {
        let mut joints = Vec::with_capacity(f.joint.len());
        for (ji, j) in f.joint.iter().enumerate() {
            let field = |name: &str| format!("finger[{fi}].joint[{ji}].{name}");
            let axis = Vector3::from(j.axis);
            let norm = axis.norm();
            if !(norm.is_finite() && norm > 1e-12) {
                return Err(FileError::field(
                    path,
                    field("axis"),
                    "must be a finite non-zero vector",
                ));
            }
            let (kind, limit_scale) = match j.kind {
                JointKindFile::Revolute => (JointKind::Revolute, a),
                JointKindFile::Prismatic => (JointKind::Prismatic, k),
            };
            let rpy = v3(j.rpy, a);
            let lower = j.limits[0] * limit_scale;
            let upper = j.limits[1] * limit_scale;
            if !(lower.is_finite() && upper.is_finite()) || lower > upper {
                return Err(FileError::field(
                    path,
                    field("limits"),
                    format!(
                        "[{}, {}] are inverted or not finite",
                        j.limits[0], j.limits[1]
                    ),
                ));
            }
            joints.push(Joint {
                kind,
                origin: Isometry3::from_parts(
                    Translation3::from(v3(j.xyz, k)),
                    UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z),
                ),
                axis: nalgebra::Unit::new_normalize(axis),
                lower,
                upper,
                ratio: j.ratio,
                offset: j.offset * limit_scale,
            });
        }
        let tip_field = format!("finger[{fi}].tip");
        let tip = match (&f.tip.ball, &f.tip.shape) {
            (Some(ball), None) => Fingertip::Ball {
                center: Point3::from(v3(ball.center, k)),
                radius: ball.radius * k,
            },
            (None, Some(shape)) => {
                let built = shape.build(k).map_err(|e| {
                    FileError::field(path, format!("{tip_field}.shape"), format!("fingertip {e}"))
                })?;
                if let ShapeFile::Polytope { points } = shape {
                    let hull = crate::geometry::shapes::ConvexPolytope::from_points(
                        &points
                            .iter()
                            .map(|p| Point3::from(v3(*p, k)))
                            .collect::<Vec<_>>(),
                    )
                    .map_err(|e| {
                        FileError::field(path, format!("{tip_field}.shape"), e.to_string())
                    })?;
                    if hull.vertices().len() < points.len() {
                        return Err(FileError::field(
                            path,
                            format!("{tip_field}.shape.points"),
                            format!(
                                "the fingertip must be convex: {} of its {} points are not vertices \
                                 of their convex hull (a non-convex tip must be split into fingers \
                                 or given as its hull)",
                                points.len() - hull.vertices().len(),
                                points.len()
                            ),
                        ));
                    }
                }
                Fingertip::Shape {
                    shape: built,
                    pose: f.tip.pose.to_isometry(k, a),
                }
            }
            _ => {
                return Err(FileError::field(
                    path,
                    tip_field,
                    "give exactly one of `ball = { center, radius }` and `shape = { kind = ... }`",
                ))
            }
        };
        let finger = Finger::new(f.name.clone(), joints, tip, Vector3::from(f.tip.direction))
            .map_err(|e| FileError::field(path, format!("finger[{fi}]"), e.to_string()))?;
        fingers.push(finger);
    }
    let palm = Palm {
        point: Point3::from(v3(file.palm.point, k)),
    };
    let coupling = file.coupling.coupling();
    HandModel::new(file.name, palm, fingers, coupling)
        .map_err(|e| FileError::file(path, e.to_string()))
}

/// A hand as grasplan understood it (`grasplan hand`): fingers, joints with limits and
/// couplings, the closing range, fingertips, the palm, the reach, warnings. Lengths in the
/// unit it was loaded in, angles in radians.
#[derive(Debug, Clone, serde::Serialize)]
pub struct HandSummary {
    /// The file read (the robot file for a robot hand).
    pub file: String,
    /// The manifest, for a robot hand.
    pub manifest: Option<String>,
    /// The hand's name.
    pub name: String,
    /// "mm" or "m".
    pub length_unit: String,
    /// `shared` (one actuator) or `independent`.
    pub coupling: String,
    /// The palm contact point in the hand frame.
    pub palm_point: [f64; 3],
    /// The approach axis in the hand frame (+z).
    pub approach_axis: [f64; 3],
    /// The largest fingertip reach from the hand origin.
    pub reach: f64,
    /// The fingers.
    pub fingers: Vec<FingerSummary>,
    /// The palm's collision geometry (empty for a fingertip-only hand).
    pub palm_links: Vec<LinkSummary>,
    /// The closing rule a scene gives this hand by default (`search.closing = "auto"`):
    /// `first-contact` with link geometry, else `all-roots`.
    pub closing: String,
    /// Non-fatal findings.
    pub warnings: Vec<String>,
}

/// A link's collision geometry in a [`HandSummary`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct LinkSummary {
    /// The robot file's name of the link.
    pub name: String,
    /// How many of its finger's joints move it (0 for the palm's).
    pub joints: usize,
    /// Each convex piece's kind (`ball`, or the shape's: `box`, `cylinder`, `capsule`,
    /// `polytope` for a mesh's hull) and bounding radius.
    pub pieces: Vec<(String, f64)>,
    /// The bound on its points' speed per unit of the closing variable.
    pub speed_bound: f64,
}

/// One finger of a [`HandSummary`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct FingerSummary {
    /// Its name.
    pub name: String,
    /// Its joints, palm first.
    pub joints: Vec<JointSummary>,
    /// The range of its closing variable s.
    pub closing_range: [f64; 2],
    /// `ball` or `shape`.
    pub tip: String,
    /// The tip's bounding radius.
    pub tip_radius: f64,
    /// The fingertip direction d in its link's frame.
    pub direction: [f64; 3],
    /// The tip's reference point in the hand frame, open and closed.
    pub tip_open: [f64; 3],
    /// See `tip_open`.
    pub tip_closed: [f64; 3],
    /// Its links' collision geometry (empty for a fingertip-only finger).
    pub links: Vec<LinkSummary>,
}

/// One joint of a [`FingerSummary`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct JointSummary {
    /// Its name (the robot file's; `joint i` for a grasplan hand file).
    pub name: String,
    /// `revolute` or `prismatic`.
    pub kind: String,
    /// Its limits.
    pub limits: [f64; 2],
    /// q = offset + ratio · s.
    pub ratio: f64,
    /// See `ratio`.
    pub offset: f64,
}

/// Loads any hand ([`load_any_hand`]) and describes it.
///
/// # Errors
/// As [`load_any_hand`].
pub fn describe_hand(path: &Path, length_unit: LengthUnit) -> Result<HandSummary, FileError> {
    let (hand, names, manifest, warnings) = match load_hand_or_robot(path, length_unit)? {
        AnyHand::File(hand) => (hand, None, None, Vec::new()),
        AnyHand::Robot(r) => (
            r.hand,
            Some(r.joint_names),
            Some(r.manifest_path.display().to_string()),
            r.warnings,
        ),
    };
    let v = |p: &crate::geometry::Point3| [p.x, p.y, p.z];
    let fingers = hand
        .fingers()
        .iter()
        .enumerate()
        .map(|(fi, f)| {
            let (lo, hi) = f.s_range();
            FingerSummary {
                name: f.name().to_string(),
                joints: f
                    .joints()
                    .iter()
                    .enumerate()
                    .map(|(ji, j)| JointSummary {
                        name: names
                            .as_ref()
                            .map_or_else(|| format!("joint {ji}"), |n| n[fi][ji].clone()),
                        kind: match j.kind {
                            JointKind::Revolute => "revolute",
                            JointKind::Prismatic => "prismatic",
                        }
                        .to_string(),
                        limits: [j.lower, j.upper],
                        ratio: j.ratio,
                        offset: j.offset,
                    })
                    .collect(),
                closing_range: [lo, hi],
                tip: match f.tip() {
                    Fingertip::Ball { .. } => "ball",
                    Fingertip::Shape { .. } => "shape",
                }
                .to_string(),
                tip_radius: f.tip().bounding_radius(),
                direction: f.direction().into_inner().into(),
                tip_open: v(&f.tip_point(lo)),
                tip_closed: v(&f.tip_point(hi)),
                links: f
                    .links()
                    .iter()
                    .enumerate()
                    .map(|(i, l)| link_summary(l, f.link_speed_bound(i)))
                    .collect(),
            }
        })
        .collect();
    Ok(HandSummary {
        file: path.display().to_string(),
        manifest,
        name: hand.name().to_string(),
        length_unit: length_unit.symbol().to_string(),
        coupling: match hand.coupling() {
            Coupling::SharedActuator => "shared",
            Coupling::Independent => "independent",
        }
        .to_string(),
        palm_point: v(&hand.palm().point),
        approach_axis: [0.0, 0.0, 1.0],
        reach: hand.reach(),
        fingers,
        palm_links: hand
            .palm_links()
            .iter()
            .map(|l| link_summary(l, 0.0))
            .collect(),
        closing: if hand.has_link_geometry() {
            "first-contact"
        } else {
            "all-roots"
        }
        .to_string(),
        warnings,
    })
}

fn link_summary(l: &crate::hand::Link, speed_bound: f64) -> LinkSummary {
    LinkSummary {
        name: l.name.clone(),
        joints: l.joints,
        pieces: l
            .shapes
            .iter()
            .map(|p| match p {
                Fingertip::Ball { radius, .. } => ("ball".to_string(), *radius),
                Fingertip::Shape { shape, .. } => {
                    (shape.kind().to_string(), shape.bounding_radius())
                }
            })
            .collect(),
        speed_bound,
    }
}

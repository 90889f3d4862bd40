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

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "lowercase")]
enum CouplingFile {
    Shared,
    Independent,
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
    let coupling = match file.coupling {
        CouplingFile::Shared => Coupling::SharedActuator,
        CouplingFile::Independent => Coupling::Independent,
    };
    HandModel::new(file.name, palm, fingers, coupling)
        .map_err(|e| FileError::file(path, e.to_string()))
}

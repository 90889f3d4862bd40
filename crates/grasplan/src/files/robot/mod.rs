//! Real hands from robot files: a URDF ([`urdf`]) or MJCF ([`mjcf`]) file and a grasplan hand manifest beside it
//! (TOML, schema `grasplan-hand-manifest/1`) that says what the robot file cannot: which
//! link is the palm and where it touches, the fingers (each the chain from the palm link to
//! its distal link), the fingertip direction, the open pose and the closing motion.
//!
//! ```toml
//! schema = "grasplan-hand-manifest/1"
//! robot = "paper_hand.urdf"          # the robot file, relative to the manifest
//! name = "paper three-finger hand"   # default: the robot's name
//! coupling = "shared"                # shared (one actuator) | independent
//! palm = { link = "palm", point = [0, 0, 0.03] }  # the palm contact, palm link frame (m)
//! # hand_frame = { xyz = [0, 0, 0], rpy = [0, 0, 0] }  # palm_link_from_hand; +z approaches
//! # geometry = "links"              # links: every link's collision geometry and the palm's
//! #                                  #   (whole-hand closing); fingertips: the paper's model
//! # [packages]                       # `package://NAME/...` mesh paths, relative to the manifest
//! # barrett_hand_description = "barrett_hand_description"
//! # [meshes]                         # a mesh as the robot file names it → the file to read
//! # "package://x/meshes/tip.dae" = "meshes/stl/tip.stl"   #   (e.g. an STL copy of a DAE)
//!
//! [[finger]]
//! name = "finger 1"
//! distal = "link_1"                  # the chain palm → ... → distal
//! direction = [-0.866, 0, 0.5]       # the fingertip's touching side d, distal link frame
//! # tip = 0                          # which collision of the distal link (default: its only one)
//! # open = { joint_1 = 0 }           # values of the open pose (rad or m)
//! # [[finger.close]]                 # the closing motion; default: every movable joint of the
//! # joint = "joint_1"                #   chain that mimics none, lower → upper at rate 1
//! # toward = "upper"                 # upper | lower
//! # rate = 1
//! ```
//!
//! The finger's joints become the joints of a [`Finger`]: a closing joint's value is
//! open + rate·s toward its closed limit (s in radians, or in the scene's length unit when
//! the finger's first closing joint is prismatic), a `<mimic>` joint follows its joint (multiplier,
//! offset), any other joint of the chain stays at its open value (default: its lower limit,
//! 0 if that is in range). Fixed joints are folded into the next origin. Lengths are
//! converted from metres to the scene's unit. The fingertip is the distal link's collision
//! geometry: a sphere is a ball fingertip (the exact distance path), a box, cylinder,
//! capsule or mesh (the hull of its vertices) a convex shape.

pub mod mjcf;
pub mod urdf;

use super::hand::CouplingFile;
use super::object::PoseFile;
use super::{parse_toml, read, FileError, LengthUnit};
use crate::geometry::shapes::{Capsule, ConvexPolytope, Cuboid, Cylinder};
use crate::geometry::{ConvexShape, Isometry3, Point3, Vector3};
use crate::hand::{Coupling, Finger, Fingertip, HandModel, Joint, JointKind, Link, Palm};
use nalgebra::{Translation3, Unit};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use urdf::{Urdf, UrdfJointKind, UrdfShape};

/// The schema identifier of hand manifests.
pub const MANIFEST_SCHEMA: &str = "grasplan-hand-manifest/1";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestFile {
    schema: String,
    robot: String,
    name: Option<String>,
    coupling: CouplingFile,
    palm: PalmFile,
    hand_frame: Option<PoseFile>,
    #[serde(default)]
    packages: BTreeMap<String, String>,
    #[serde(default)]
    meshes: BTreeMap<String, String>,
    #[serde(default)]
    geometry: GeometryFile,
    finger: Vec<FingerFile>,
}

/// Which collision geometry the hand has for the planner.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum GeometryFile {
    /// Every link's collision geometry, and the palm's (whole-hand closing).
    #[default]
    Links,
    /// The fingertips only, the palm always touching: the paper's model of a hand.
    Fingertips,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PalmFile {
    link: String,
    point: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FingerFile {
    name: String,
    distal: String,
    direction: [f64; 3],
    tip: Option<usize>,
    #[serde(default)]
    open: BTreeMap<String, f64>,
    #[serde(default)]
    close: Vec<CloseFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CloseFile {
    joint: String,
    #[serde(default = "upper")]
    toward: Toward,
    #[serde(default = "one")]
    rate: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Toward {
    Upper,
    Lower,
}

fn upper() -> Toward {
    Toward::Upper
}

fn one() -> f64 {
    1.0
}

/// The manifest of a robot file: `NAME.grasplan.toml` beside `NAME.urdf`.
pub fn manifest_path(robot: &Path) -> PathBuf {
    let stem = robot
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    robot.with_file_name(format!("{stem}.grasplan.toml"))
}

/// Whether `text` is XML (a robot file) rather than TOML: its first non-blank character is
/// `<`.
pub fn is_xml(text: &str) -> bool {
    text.trim_start().starts_with('<')
}

/// Whether the XML `text` is MJCF (root element `<mujoco>`) rather than URDF.
pub fn is_mjcf(text: &str) -> bool {
    roxmltree::Document::parse(text)
        .map(|d| d.root_element().tag_name().name() == "mujoco")
        .unwrap_or(false)
}

/// A hand loaded from a robot file and its manifest.
#[derive(Debug, Clone)]
pub struct RobotHand {
    /// The hand model the planner uses.
    pub hand: HandModel,
    /// The robot file.
    pub robot_path: PathBuf,
    /// The manifest.
    pub manifest_path: PathBuf,
    /// The robot as read.
    pub urdf: Urdf,
    /// For each finger, the names of its joints (in chain order, fixed joints left out),
    /// as in the robot file.
    pub joint_names: Vec<Vec<String>>,
    /// Non-fatal findings, each a sentence.
    pub warnings: Vec<String>,
}

/// Loads the hand whose manifest is `manifest` (TOML), with lengths in `unit`.
///
/// # Errors
/// A manifest or robot file that cannot be read or is malformed, a manifest naming a link
/// or joint the robot does not have, a finger whose distal link is not below the palm, a
/// joint of a chain that cannot move as the manifest says; each naming its file and field
/// or element.
pub fn load_manifest(manifest: &Path, unit: LengthUnit) -> Result<RobotHand, FileError> {
    let text = read(manifest)?;
    let (file, doc) = parse_toml::<ManifestFile>(manifest, &text)?;
    build(manifest, file, unit).map_err(|e| doc.locate(manifest, e))
}

/// Loads a robot file (by content: URDF) with the manifest beside it ([`manifest_path`]).
///
/// # Errors
/// As [`load_manifest`]; a robot file without its manifest.
pub fn load_robot(robot: &Path, unit: LengthUnit) -> Result<RobotHand, FileError> {
    let manifest = manifest_path(robot);
    if !manifest.is_file() {
        return Err(FileError::file(
            robot,
            format!(
                "a robot file needs its grasplan hand manifest beside it: {} does not exist",
                manifest.display()
            ),
        ));
    }
    let hand = load_manifest(&manifest, unit)?;
    let same = |a: &Path, b: &Path| match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    };
    if !same(&hand.robot_path, robot) {
        return Err(FileError::field(
            &manifest,
            "robot",
            format!(
                "names {}, but the manifest was found beside {}",
                hand.robot_path.display(),
                robot.display()
            ),
        ));
    }
    Ok(hand)
}

fn build(path: &Path, file: ManifestFile, unit: LengthUnit) -> Result<RobotHand, FileError> {
    if file.schema != MANIFEST_SCHEMA {
        return Err(FileError::field(
            path,
            "schema",
            format!("expected \"{MANIFEST_SCHEMA}\", found \"{}\"", file.schema),
        ));
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let robot_path = dir.join(&file.robot);
    if !robot_path.is_file() {
        return Err(FileError::field(
            path,
            "robot",
            format!("the robot file {} does not exist", robot_path.display()),
        ));
    }
    let robot_text = read(&robot_path)?;
    if !is_xml(&robot_text) {
        return Err(FileError::field(
            path,
            "robot",
            format!("{} is not an XML robot file", robot_path.display()),
        ));
    }
    let urdf = if is_mjcf(&robot_text) {
        mjcf::parse_mjcf(&robot_path, &robot_text)?
    } else {
        urdf::parse_urdf(&robot_path, &robot_text)?
    };
    let k = LengthUnit::Metre.to(unit);
    let field = |f: String, msg: String| FileError::field(path, f, msg);
    let palm_link = &file.palm.link;
    if urdf.link(palm_link).is_none() {
        return Err(field(
            "palm.link".into(),
            format!("the robot has no link `{palm_link}`"),
        ));
    }
    for name in file.packages.keys() {
        if name.is_empty() {
            return Err(field("packages".into(), "an empty package name".into()));
        }
    }
    let scale = |v: [f64; 3]| Vector3::new(v[0] * k, v[1] * k, v[2] * k);
    // palm_link_from_hand, and its inverse applied to every first joint.
    let hand_from_palm = file.hand_frame.map(|p| p.to_isometry(k, 1.0).inverse());
    let palm_point = Point3::from(scale(file.palm.point));
    let palm_point = match &hand_from_palm {
        Some(t) => t * palm_point,
        None => palm_point,
    };
    if file.finger.is_empty() {
        return Err(field(
            "finger".into(),
            "a hand needs at least one finger".into(),
        ));
    }
    // First the chains and closing motions of every finger (a <mimic> may follow a joint
    // of another finger's chain).
    let mut plans: Vec<ChainPlan> = Vec::with_capacity(file.finger.len());
    for (fi, f) in file.finger.iter().enumerate() {
        let ff = |s: &str| format!("finger[{fi}].{s}");
        if urdf.link(&f.distal).is_none() {
            return Err(field(
                ff("distal"),
                format!("the robot has no link `{}`", f.distal),
            ));
        }
        // The chain, palm first.
        let mut chain = Vec::new();
        let mut at = f.distal.as_str();
        while at != palm_link {
            let Some(j) = urdf.parent_joint(at) else {
                return Err(field(
                    ff("distal"),
                    format!(
                        "link `{}` is not below the palm link `{palm_link}`",
                        f.distal
                    ),
                ));
            };
            chain.push(j);
            at = &j.parent;
        }
        chain.reverse();
        let chain_names: Vec<&str> = chain.iter().map(|j| j.name.as_str()).collect();
        for name in f.open.keys().chain(f.close.iter().map(|c| &c.joint)) {
            match urdf.joint(name) {
                None => {
                    return Err(field(
                        ff("open"),
                        format!("the robot has no joint `{name}`"),
                    ))
                }
                Some(_) if !chain_names.contains(&name.as_str()) => {
                    return Err(field(
                        ff("close"),
                        format!(
                            "joint `{name}` is not on the chain from `{palm_link}` to `{}`",
                            f.distal
                        ),
                    ))
                }
                _ => {}
            }
        }
        // Closing joints: the manifest's, or every movable joint that mimics none.
        let closing: Vec<(String, Toward, f64)> = if f.close.is_empty() {
            chain
                .iter()
                .filter(|j| j.kind != UrdfJointKind::Fixed && j.mimic.is_none())
                .map(|j| (j.name.clone(), Toward::Upper, 1.0))
                .collect()
        } else {
            f.close
                .iter()
                .map(|c| (c.joint.clone(), c.toward, c.rate))
                .collect()
        };
        for (name, _, rate) in &closing {
            if !(rate.is_finite() && *rate > 0.0) {
                return Err(field(
                    ff("close"),
                    format!("joint `{name}`: rate must be > 0"),
                ));
            }
        }
        plans.push(ChainPlan {
            chain,
            closing,
            open: &f.open,
        });
    }
    let coupling = file.coupling.coupling();
    let mut fingers = Vec::with_capacity(file.finger.len());
    let mut joint_names = Vec::with_capacity(file.finger.len());
    let mut warnings = Vec::new();
    let mut hulls = HullCache::new();
    for (fi, f) in file.finger.iter().enumerate() {
        let ff = |s: &str| format!("finger[{fi}].{s}");
        let chain = &plans[fi].chain;
        // The closing variable s is in the unit of the finger's first closing joint: radians,
        // or the scene's length unit for a prismatic one (a parallel jaw's opening); a finger
        // that only follows another's joints takes that finger's unit.
        let s_unit = |g: usize| -> f64 {
            let first = plans[g].closing.first().map(|c| c.0.clone()).or_else(|| {
                plans[g].chain.iter().find_map(|j| {
                    let m = j.mimic.as_ref()?;
                    let owner = plans
                        .iter()
                        .find(|p| p.chain.iter().any(|c| c.name == m.joint))?;
                    owner.closing.first().map(|c| c.0.clone())
                })
            });
            match first.and_then(|n| urdf.joint(&n)).map(|j| j.kind) {
                Some(UrdfJointKind::Prismatic) => k,
                _ => 1.0,
            }
        };
        let s_unit = s_unit(fi);
        let mut joints = Vec::new();
        let mut names = Vec::new();
        // The links after the first movable joint with their collision geometry: (name,
        // parent, movable joints before it, frame_from_link).
        let mut chain_links: Vec<(&str, &str, usize, Isometry3)> = Vec::new();
        // The scaled origins of fixed joints not yet folded into a movable one.
        let mut pending: Option<Isometry3> = None;
        for j in chain {
            let scaled = Isometry3::from_parts(
                Translation3::from(j.origin.translation.vector * k),
                j.origin.rotation,
            );
            let origin = pending.take().map_or(scaled, |p| p * scaled);
            if j.kind == UrdfJointKind::Fixed {
                pending = Some(origin);
                if !joints.is_empty() {
                    chain_links.push((&j.child, &j.parent, joints.len(), origin));
                }
                continue;
            }
            chain_links.push((&j.child, &j.parent, joints.len() + 1, Isometry3::identity()));
            let (ratio, offset) = match &j.mimic {
                Some(m) => {
                    let owner = plans
                        .iter()
                        .position(|p| p.chain.iter().any(|c| c.name == m.joint));
                    let (r, o) = match owner {
                        Some(g) => plans[g].affine(&urdf, &m.joint),
                        // A joint on no finger's chain stays at its open value.
                        None => ChainPlan::held(&urdf, &m.joint),
                    };
                    if owner != Some(fi) && r != 0.0 && coupling == Coupling::Independent {
                        return Err(field(
                            ff("distal"),
                            format!(
                                "joint `{}` mimics `{}` of another finger, which closes: the \
                                 fingers move together (`coupling = \"shared\"`)",
                                j.name, m.joint
                            ),
                        ));
                    }
                    if owner.is_none() {
                        warnings.push(format!(
                            "{}: finger `{}`: joint `{}` mimics `{}`, on no finger's chain; it \
                             stays at {}",
                            path.display(),
                            f.name,
                            j.name,
                            m.joint,
                            m.multiplier * o + m.offset
                        ));
                    }
                    (m.multiplier * r, m.multiplier * o + m.offset)
                }
                None => plans[fi].affine(&urdf, &j.name),
            };
            let (lo, hi) = limits_of(j);
            let (kind, s) = match j.kind {
                UrdfJointKind::Prismatic => (JointKind::Prismatic, k),
                _ => (JointKind::Revolute, 1.0),
            };
            joints.push(Joint {
                kind,
                origin,
                axis: Unit::new_normalize(j.axis),
                lower: lo * s,
                upper: hi * s,
                ratio: ratio * s / s_unit,
                offset: offset * s,
            });
            names.push(j.name.clone());
        }
        if joints.is_empty() {
            return Err(field(
                ff("distal"),
                format!(
                    "the chain from `{palm_link}` to `{}` has no movable joint",
                    f.distal
                ),
            ));
        }
        if let Some(t) = &hand_from_palm {
            joints[0].origin = t * joints[0].origin;
        }
        // The fingertip: a collision geometry of the distal link, after the chain's trailing
        // fixed joints.
        let link = urdf.link(&f.distal).expect("checked");
        let index = match (f.tip, link.collision.len()) {
            (Some(i), n) if i < n => i,
            (Some(i), n) => {
                return Err(field(
                    ff("tip"),
                    format!("link `{}` has {n} collision elements, no {i}", f.distal),
                ))
            }
            (None, 1) => 0,
            (None, n) => {
                return Err(field(
                    ff("tip"),
                    format!(
                        "link `{}` has {n} collision elements: say which is the fingertip",
                        f.distal
                    ),
                ))
            }
        };
        let g = &link.collision[index];
        let g_origin = Isometry3::from_parts(
            Translation3::from(g.origin.translation.vector * k),
            g.origin.rotation,
        );
        let pose = pending.map_or(g_origin, |p| p * g_origin);
        let tip = fingertip(&robot_path, dir, &file, &g.shape, pose, k, &mut hulls).map_err(
            |e| match e {
                TipError::File(e) => e,
                TipError::Msg(m) => FileError {
                    path: robot_path.clone(),
                    line: Some(g.line),
                    field: Some(format!("<link name=\"{}\"> <collision>", f.distal)),
                    message: m,
                },
            },
        )?;
        // Every link of the chain after its first movable joint, with its collision geometry.
        let mut links = Vec::new();
        for (name, parent, joints_before, frame_from_link) in chain_links {
            let link = urdf.link(name).expect("a joint's child is a link");
            if link.collision.is_empty() {
                continue;
            }
            let shapes = link_shapes(
                &robot_path,
                dir,
                &file,
                link,
                &frame_from_link,
                k,
                &mut hulls,
            )?;
            links.push(Link {
                name: name.to_string(),
                joints: joints_before,
                parent: Some(parent.to_string()),
                shapes,
            });
        }
        if file.geometry == GeometryFile::Fingertips {
            links.clear();
        }
        let finger = Finger::new(f.name.clone(), joints, tip, Vector3::from(f.direction))
            .and_then(|f| f.with_links(links))
            .and_then(|f| f.with_joint_names(names.clone()))
            .map_err(|e| field(format!("finger[{fi}]"), e.to_string()))?;
        fingers.push(finger);
        joint_names.push(names);
    }
    let name = file.name.clone().unwrap_or_else(|| urdf.name.clone());
    // The palm's geometry: the palm link and every link fixed to it (through fixed joints
    // only), in the hand frame.
    let mut palm_links = Vec::new();
    let mut todo: Vec<(&str, Option<&str>, Isometry3)> = vec![(
        palm_link.as_str(),
        None,
        hand_from_palm.unwrap_or_else(Isometry3::identity),
    )];
    while let Some((name, parent, hand_from_link)) = todo.pop() {
        let link = urdf.link(name).expect("a joint's child is a link");
        if !link.collision.is_empty() {
            let shapes = link_shapes(
                &robot_path,
                dir,
                &file,
                link,
                &hand_from_link,
                k,
                &mut hulls,
            )?;
            palm_links.push(Link {
                name: name.to_string(),
                joints: 0,
                parent: parent.map(str::to_string),
                shapes,
            });
        }
        for j in urdf.joints.iter().rev() {
            if j.parent == name && j.kind == UrdfJointKind::Fixed {
                let scaled = Isometry3::from_parts(
                    Translation3::from(j.origin.translation.vector * k),
                    j.origin.rotation,
                );
                todo.push((&j.child, Some(name), hand_from_link * scaled));
            }
        }
    }
    if file.geometry == GeometryFile::Fingertips {
        palm_links.clear();
    }
    let hand = HandModel::new(name, Palm { point: palm_point }, fingers, coupling)
        .and_then(|h| h.with_palm_links(palm_links))
        .map_err(|e| FileError::file(path, e.to_string()))?;
    Ok(RobotHand {
        hand,
        robot_path,
        manifest_path: path.to_path_buf(),
        urdf,
        joint_names,
        warnings,
    })
}

/// A finger's chain (palm first), its closing joints (name, direction, rate) and the open
/// values its manifest gives.
struct ChainPlan<'a> {
    chain: Vec<&'a urdf::UrdfJoint>,
    closing: Vec<(String, Toward, f64)>,
    open: &'a BTreeMap<String, f64>,
}

impl ChainPlan<'_> {
    /// The joint's (ratio, offset) in the finger's closing variable s, in the robot's units
    /// (rad or m): a closing joint from its open value toward its closed limit; any other
    /// joint held at its open value.
    fn affine(&self, urdf: &Urdf, name: &str) -> (f64, f64) {
        let j = urdf.joint(name).expect("checked");
        let (lo, hi) = limits_of(j);
        if let Some((_, toward, rate)) = self.closing.iter().find(|c| c.0 == name) {
            let open = self.open.get(name).copied().unwrap_or(match toward {
                Toward::Upper => lo,
                Toward::Lower => hi,
            });
            let sign = if *toward == Toward::Upper { 1.0 } else { -1.0 };
            return (sign * rate, open);
        }
        match self.open.get(name) {
            Some(&v) => (0.0, v),
            None => Self::held(urdf, name),
        }
    }

    /// A joint no manifest moves: held at 0 if its limits allow, else at its lower limit.
    fn held(urdf: &Urdf, name: &str) -> (f64, f64) {
        let (lo, hi) = limits_of(urdf.joint(name).expect("checked"));
        (0.0, if lo <= 0.0 && 0.0 <= hi { 0.0 } else { lo })
    }
}

fn limits_of(j: &urdf::UrdfJoint) -> (f64, f64) {
    match (j.kind, j.limits) {
        (UrdfJointKind::Continuous, _) => (-std::f64::consts::PI, std::f64::consts::PI),
        (_, Some(l)) => l,
        (_, None) => (0.0, 0.0),
    }
}

/// The collision geometry of `link`, each piece at frame_from_link · its origin (scaled to
/// the scene's unit): a sphere a ball, a box, cylinder or capsule exact, a mesh its hull.
fn link_shapes(
    robot: &Path,
    manifest_dir: &Path,
    manifest: &ManifestFile,
    link: &urdf::UrdfLink,
    frame_from_link: &Isometry3,
    k: f64,
    hulls: &mut HullCache,
) -> Result<Vec<Fingertip>, FileError> {
    link.collision
        .iter()
        .map(|g| {
            let g_origin = Isometry3::from_parts(
                Translation3::from(g.origin.translation.vector * k),
                g.origin.rotation,
            );
            fingertip(
                robot,
                manifest_dir,
                manifest,
                &g.shape,
                frame_from_link * g_origin,
                k,
                hulls,
            )
            .map_err(|e| match e {
                TipError::File(e) => e,
                TipError::Msg(m) => FileError {
                    path: robot.to_path_buf(),
                    line: Some(g.line),
                    field: Some(format!("<link name=\"{}\"> <collision>", link.name)),
                    message: m,
                },
            })
        })
        .collect()
}

enum TipError {
    File(FileError),
    Msg(String),
}

/// The hulls of the fingertip meshes loaded so far, by file and scale (fingers with the
/// same tip mesh share one hull).
type HullCache = std::collections::HashMap<(PathBuf, u64), Arc<dyn ConvexShape>>;

/// The fingertip of collision `shape` at `pose` (link_from_shape, scaled).
fn fingertip(
    robot: &Path,
    manifest_dir: &Path,
    manifest: &ManifestFile,
    shape: &UrdfShape,
    pose: Isometry3,
    k: f64,
    hulls: &mut HullCache,
) -> Result<Fingertip, TipError> {
    let msg = |e: crate::geometry::GeometryError| TipError::Msg(e.to_string());
    let shape: Arc<dyn ConvexShape> = match shape {
        UrdfShape::Sphere(r) => {
            // A rotated ball is the same ball: its centre is all that matters.
            return Ok(Fingertip::Ball {
                center: Point3::from(pose.translation.vector),
                radius: r * k,
            });
        }
        UrdfShape::Box(size) => {
            Arc::new(Cuboid::new(Vector3::new(size[0], size[1], size[2]) * (0.5 * k)).map_err(msg)?)
        }
        UrdfShape::Cylinder { radius, length } => {
            Arc::new(Cylinder::new(radius * k, 0.5 * length * k).map_err(msg)?)
        }
        UrdfShape::Capsule { radius, length } => {
            Arc::new(Capsule::new(radius * k, 0.5 * length * k).map_err(msg)?)
        }
        UrdfShape::Mesh { filename, scale } => {
            if scale[0] != scale[1] || scale[1] != scale[2] {
                return Err(TipError::Msg(format!(
                    "mesh `{filename}`: a fingertip mesh needs a uniform scale, got {scale:?}"
                )));
            }
            let file = resolve_mesh(robot, manifest_dir, manifest, filename)?;
            let key = (file.clone(), (scale[0] * k).to_bits());
            match hulls.get(&key) {
                Some(hull) => hull.clone(),
                None => {
                    let (mesh, _) =
                        crate::mesh::TriMesh::load(&file, scale[0] * k).map_err(|e| {
                            TipError::File(FileError::file(&file, format!("fingertip mesh: {e}")))
                        })?;
                    let hull: Arc<dyn ConvexShape> =
                        Arc::new(ConvexPolytope::from_points(&mesh.vertices).map_err(msg)?);
                    hulls.insert(key, hull.clone());
                    hull
                }
            }
        }
    };
    Ok(Fingertip::Shape { shape, pose })
}

/// The file of a mesh reference: the manifest's `meshes` entry for it, `package://NAME/rest`
/// through the manifest's `packages`, `file://path`, or a path relative to the robot file.
fn resolve_mesh(
    robot: &Path,
    manifest_dir: &Path,
    manifest: &ManifestFile,
    filename: &str,
) -> Result<PathBuf, TipError> {
    let packages = &manifest.packages;
    let path = if let Some(file) = manifest.meshes.get(filename) {
        manifest_dir.join(file)
    } else if let Some(rest) = filename.strip_prefix("package://") {
        let (pkg, rel) = rest.split_once('/').unwrap_or((rest, ""));
        let Some(dir) = packages.get(pkg) else {
            return Err(TipError::Msg(format!(
                "mesh `{filename}`: package `{pkg}` is not in the manifest's [packages]"
            )));
        };
        manifest_dir.join(dir).join(rel)
    } else if let Some(rest) = filename.strip_prefix("file://") {
        PathBuf::from(rest)
    } else {
        robot.parent().unwrap_or(Path::new(".")).join(filename)
    };
    if !path.is_file() {
        return Err(TipError::Msg(format!(
            "mesh `{filename}`: {} does not exist",
            path.display()
        )));
    }
    Ok(path)
}

//! MJCF (MuJoCo) robot files, read into the same robot description as URDF ([`Urdf`]):
//! bodies become links, each body's joint the joint to its parent (a body without a joint
//! is fixed to its parent), geoms the links' collision or visual geometry, and
//! `<equality><joint>` couplings `<mimic>`s. Read with roxmltree, so that every error names
//! its element and line.
//!
//! What is read, as MuJoCo defines it:
//! - `<compiler>`: `angle` (`degree`, MuJoCo's default, or `radian`) for hinge ranges and
//!   `axisangle`/`euler`, `eulerseq` (default `xyz`; a lower-case axis turns with the frame,
//!   an upper-case one is fixed), `meshdir`, `autolimits` (default true: a `range` limits
//!   its joint).
//! - `<default>` classes, nested, and `class`/`childclass`: an attribute an element does
//!   not give comes from its class (its own `class`, else the `childclass` of the nearest
//!   body that has one, else `main`), then that class's parents.
//! - Bodies: `pos` and one of `quat` (w x y z), `axisangle`, `euler`, `xyaxes`, `zaxis`.
//!   Joints: `type` hinge (revolute; continuous without a range) or slide (prismatic),
//!   `pos`, `axis`, `range`, `limited`; one joint per body. The joint's frame is the body's
//!   moved to the joint's `pos` (so that the joint turns about its own axis line, as a URDF
//!   joint does at its origin); the body's geoms are expressed in it.
//! - Geoms: sphere, box, capsule, cylinder (`size`, or `fromto` for the last two) and mesh
//!   (`<asset><mesh file scale>` under `meshdir`). A geom with `contype` and `conaffinity`
//!   both 0 is visual (for pictures only), any other a collision geom. A collision mesh geom
//!   with its own pose is an error: MuJoCo moves a mesh to its inertial frame first, which
//!   grasplan does not reproduce.
//! - `<equality><joint joint1 joint2 polycoef>`: joint1 = c0 + c1 · joint2 (a `<mimic>`); a
//!   non-zero c2, c3 or c4 (a nonlinear coupling), a joint pinned without joint2, and every
//!   other equality (connect, weld: closed loops) are errors naming the element.
//!
//! Elements that carry no kinematics or geometry (inertial, site, camera, light; option,
//! size, visual, statistic, actuator, sensor, keyframe, contact, tendon, custom, material
//! and texture assets) are read past; any other element, and any attribute grasplan does not
//! know, is an error. Lengths are in metres, as MuJoCo's models are by convention.

use super::super::FileError;
use super::urdf::{
    children, Ctx, Mimic, Urdf, UrdfGeometry, UrdfJoint, UrdfJointKind, UrdfLink, UrdfShape,
};
use crate::geometry::{Isometry3, Vector3};
use nalgebra::{Matrix3, Rotation3, Translation3, Unit, UnitQuaternion};
use roxmltree::Node;
use std::collections::HashMap;
use std::path::Path;

/// Attributes of a body that carry nothing grasplan uses.
const BODY_IGNORED: &[&str] = &["gravcomp", "user", "mocap"];
/// Attributes of a joint that carry dynamics only.
const JOINT_IGNORED: &[&str] = &[
    "stiffness",
    "springref",
    "damping",
    "armature",
    "frictionloss",
    "margin",
    "solreflimit",
    "solimplimit",
    "solreffriction",
    "solimpfriction",
    "group",
    "user",
    "actuatorfrclimited",
    "actuatorfrcrange",
    "actuatorgravcomp",
    "springdamper",
];
/// Attributes of a geom that carry dynamics or looks only.
const GEOM_IGNORED: &[&str] = &[
    "condim",
    "group",
    "priority",
    "material",
    "rgba",
    "friction",
    "mass",
    "density",
    "shellinertia",
    "solmix",
    "solref",
    "solimp",
    "margin",
    "gap",
    "user",
    "fluidshape",
    "fluidcoef",
];
const POSE: &[&str] = &["pos", "quat", "axisangle", "euler", "xyaxes", "zaxis"];

/// The `<compiler>` settings grasplan reads.
struct Compiler {
    /// Radians per unit of the file's angles.
    angle: f64,
    eulerseq: Vec<char>,
    meshdir: String,
    autolimits: bool,
}

/// One default class: its parent and, per element tag, its attributes.
struct Class<'a> {
    parent: Option<String>,
    elements: HashMap<&'a str, HashMap<&'a str, &'a str>>,
}

struct Reader<'c, 'a, 'input> {
    cx: &'c Ctx<'a, 'input>,
    compiler: Compiler,
    classes: HashMap<String, Class<'a>>,
    meshes: HashMap<String, (String, [f64; 3])>,
}

fn class_tree<'a>(
    cx: &Ctx<'a, '_>,
    node: Node<'a, '_>,
    parent: Option<String>,
    classes: &mut HashMap<String, Class<'a>>,
) -> Result<(), FileError> {
    cx.check_attributes(node, &["class"])?;
    let name = match (node.attribute("class"), &parent) {
        (Some(c), _) => c.to_string(),
        (None, None) => "main".to_string(),
        (None, Some(_)) => return Err(cx.err(node, "a nested <default> needs a `class`")),
    };
    if classes.contains_key(&name) {
        return Err(cx.err(node, format!("a second default class `{name}`")));
    }
    let mut elements = HashMap::new();
    for c in node.children().filter(Node::is_element) {
        let tag = c.tag_name().name();
        if tag == "default" {
            continue;
        }
        let attrs: HashMap<&'a str, &'a str> =
            c.attributes().map(|a| (a.name(), a.value())).collect();
        elements.insert(tag, attrs);
    }
    classes.insert(
        name.clone(),
        Class {
            parent: parent.clone(),
            elements,
        },
    );
    for c in children(node, "default") {
        class_tree(cx, c, Some(name.clone()), classes)?;
    }
    Ok(())
}

impl<'a> Reader<'_, 'a, '_> {
    /// The class of element `n`: its own, else its nearest body's `childclass`, else `main`.
    fn class_of(&self, n: Node<'a, '_>) -> Result<String, FileError> {
        let class = n.attribute("class").map(str::to_string).or_else(|| {
            n.ancestors()
                .skip(usize::from(n.tag_name().name() != "body"))
                .filter(|a| a.tag_name().name() == "body")
                .find_map(|a| a.attribute("childclass").map(str::to_string))
        });
        let class = class.unwrap_or_else(|| "main".to_string());
        if class != "main" && !self.classes.contains_key(&class) {
            return Err(self.cx.err(n, format!("no default class `{class}`")));
        }
        Ok(class)
    }

    /// Attribute `attr` of `n`, or of its class's defaults for its tag.
    fn attr(&self, n: Node<'a, '_>, class: &str, attr: &str) -> Option<&'a str> {
        if let Some(v) = n.attribute(attr) {
            return Some(v);
        }
        let tag = n.tag_name().name();
        let mut at = Some(class.to_string());
        while let Some(c) = at {
            let class = self.classes.get(&c)?;
            if let Some(v) = class.elements.get(tag).and_then(|e| e.get(attr)) {
                return Some(v);
            }
            at = class.parent.clone();
        }
        None
    }

    /// Checks the attributes of `n` and of the defaults it takes.
    fn check(&self, n: Node<'a, '_>, class: &str, known: &[&str]) -> Result<(), FileError> {
        self.cx.check_attributes(n, known)?;
        let tag = n.tag_name().name();
        let mut at = Some(class.to_string());
        while let Some(c) = at {
            let Some(cl) = self.classes.get(&c) else {
                break;
            };
            if let Some(e) = cl.elements.get(tag) {
                if let Some(a) = e.keys().find(|a| !known.contains(a)) {
                    return Err(self.cx.err(
                        n,
                        format!("unsupported attribute `{a}` (from default class `{c}`)"),
                    ));
                }
            }
            at = cl.parent.clone();
        }
        Ok(())
    }

    fn nums<const N: usize>(&self, n: Node, attr: &str, text: &str) -> Result<[f64; N], FileError> {
        self.cx.numbers::<N>(n, attr, text)
    }

    /// The pose of `n` (`pos` and one orientation), from it or its defaults.
    fn pose(&self, n: Node<'a, '_>, class: &str) -> Result<Isometry3, FileError> {
        let pos = match self.attr(n, class, "pos") {
            Some(t) => self.nums::<3>(n, "pos", t)?,
            None => [0.0; 3],
        };
        let given: Vec<&str> = ["quat", "axisangle", "euler", "xyaxes", "zaxis"]
            .into_iter()
            .filter(|a| self.attr(n, class, a).is_some())
            .collect();
        if given.len() > 1 {
            return Err(self.cx.err(
                n,
                format!("more than one orientation: {}", given.join(", ")),
            ));
        }
        let rot = match given.first().copied() {
            None => UnitQuaternion::identity(),
            Some(a) => {
                let t = self.attr(n, class, a).expect("given");
                self.orientation(n, a, t)?
            }
        };
        Ok(Isometry3::from_parts(
            Translation3::new(pos[0], pos[1], pos[2]),
            rot,
        ))
    }

    fn orientation(&self, n: Node, attr: &str, t: &str) -> Result<UnitQuaternion<f64>, FileError> {
        let unit = |v: Vector3, what: &str| {
            if v.norm() > 1e-12 {
                Ok(v.normalize())
            } else {
                Err(self.cx.err(n, format!("`{attr}`: a zero {what}")))
            }
        };
        Ok(match attr {
            "quat" => {
                let q = self.nums::<4>(n, attr, t)?;
                let q = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
                if q.norm() < 1e-12 {
                    return Err(self.cx.err(n, "`quat`: a zero quaternion"));
                }
                UnitQuaternion::from_quaternion(q)
            }
            "axisangle" => {
                let v = self.nums::<4>(n, attr, t)?;
                let axis = unit(Vector3::new(v[0], v[1], v[2]), "axis")?;
                UnitQuaternion::from_axis_angle(
                    &Unit::new_unchecked(axis),
                    v[3] * self.compiler.angle,
                )
            }
            "euler" => {
                let v = self.nums::<3>(n, attr, t)?;
                let mut r = UnitQuaternion::identity();
                for (c, angle) in self.compiler.eulerseq.iter().zip(v) {
                    let axis = match c.to_ascii_lowercase() {
                        'x' => Vector3::x_axis(),
                        'y' => Vector3::y_axis(),
                        _ => Vector3::z_axis(),
                    };
                    let step = UnitQuaternion::from_axis_angle(&axis, angle * self.compiler.angle);
                    // A lower-case axis turns with the frame, an upper-case one is fixed.
                    r = if c.is_ascii_lowercase() {
                        r * step
                    } else {
                        step * r
                    };
                }
                r
            }
            "xyaxes" => {
                let v = self.nums::<6>(n, attr, t)?;
                let x = unit(Vector3::new(v[0], v[1], v[2]), "x axis")?;
                let y = Vector3::new(v[3], v[4], v[5]);
                let y = unit(y - x * x.dot(&y), "y axis (or one along x)")?;
                let m = Matrix3::from_columns(&[x, y, x.cross(&y)]);
                UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
            }
            _ => {
                // zaxis: the smallest rotation taking z to it.
                let v = self.nums::<3>(n, attr, t)?;
                let z = unit(Vector3::new(v[0], v[1], v[2]), "axis")?;
                UnitQuaternion::rotation_between(&Vector3::z(), &z).unwrap_or_else(|| {
                    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
                })
            }
        })
    }

    fn joint(
        &self,
        j: Node<'a, '_>,
        parent: &str,
        child: &str,
        origin: Isometry3,
    ) -> Result<(UrdfJoint, Vector3), FileError> {
        let class = self.class_of(j)?;
        let mut known = vec![
            "name", "class", "type", "pos", "axis", "range", "limited", "ref",
        ];
        known.extend_from_slice(JOINT_IGNORED);
        self.check(j, &class, &known)?;
        let name = self.cx.required(j, "name")?.to_string();
        let kind = self.attr(j, &class, "type").unwrap_or("hinge");
        let pos = match self.attr(j, &class, "pos") {
            Some(t) => self.nums::<3>(j, "pos", t)?,
            None => [0.0; 3],
        };
        let axis = match self.attr(j, &class, "axis") {
            Some(t) => self.nums::<3>(j, "axis", t)?,
            None => [0.0, 0.0, 1.0],
        };
        let axis = Vector3::from(axis);
        if axis.norm() < 1e-12 {
            return Err(self.cx.err(j, "`axis` is zero"));
        }
        if let Some(r) = self.attr(j, &class, "ref") {
            if self.nums::<1>(j, "ref", r)?[0] != 0.0 {
                return Err(self.cx.err(
                    j,
                    "a non-zero `ref` (a shifted joint zero) is not supported",
                ));
            }
        }
        let range = self
            .attr(j, &class, "range")
            .map(|t| self.nums::<2>(j, "range", t))
            .transpose()?;
        let limited = match self.attr(j, &class, "limited").unwrap_or("auto") {
            "true" => true,
            "false" => false,
            "auto" => range.is_some() && self.compiler.autolimits,
            other => {
                return Err(self.cx.err(
                    j,
                    format!("`limited` is true, false or auto, not `{other}`"),
                ))
            }
        };
        if limited && range.is_none() {
            return Err(self.cx.err(j, "a limited joint needs a `range`"));
        }
        let (kind, scale) = match kind {
            "hinge" if limited => (UrdfJointKind::Revolute, self.compiler.angle),
            "hinge" => (UrdfJointKind::Continuous, self.compiler.angle),
            "slide" if limited => (UrdfJointKind::Prismatic, 1.0),
            "slide" => return Err(self.cx.err(j, "a slide joint needs its limits (`range`)")),
            other => {
                return Err(self.cx.err(
                    j,
                    format!("joint type `{other}` is not supported (hinge and slide are)"),
                ))
            }
        };
        let limits = if limited {
            let [lo, hi] = range.expect("checked");
            if lo > hi {
                return Err(self.cx.err(j, format!("`range` {lo} > {hi}")));
            }
            Some((lo * scale, hi * scale))
        } else {
            None
        };
        let jpos = Vector3::from(pos);
        Ok((
            UrdfJoint {
                name,
                line: self.cx.line(j),
                kind,
                parent: parent.to_string(),
                child: child.to_string(),
                origin: origin * Translation3::from(jpos),
                axis: axis.normalize(),
                limits,
                mimic: None,
            },
            jpos,
        ))
    }

    fn geom(
        &self,
        g: Node<'a, '_>,
        link_from_body: &Isometry3,
    ) -> Result<(UrdfGeometry, bool), FileError> {
        let class = self.class_of(g)?;
        let mut known = vec![
            "name",
            "class",
            "type",
            "size",
            "fromto",
            "mesh",
            "contype",
            "conaffinity",
        ];
        known.extend_from_slice(POSE);
        known.extend_from_slice(GEOM_IGNORED);
        self.check(g, &class, &known)?;
        let kind = self.attr(g, &class, "type").unwrap_or("sphere");
        let int = |a: &str| -> Result<i64, FileError> {
            match self.attr(g, &class, a) {
                None => Ok(1),
                Some(t) => t
                    .trim()
                    .parse()
                    .map_err(|_| self.cx.err(g, format!("`{a}`: `{t}` is not an integer"))),
            }
        };
        let visual = int("contype")? == 0 && int("conaffinity")? == 0;
        let size = |count: usize| -> Result<Vec<f64>, FileError> {
            let t = self
                .attr(g, &class, "size")
                .ok_or_else(|| self.cx.err(g, format!("a {kind} geom needs its `size`")))?;
            let v: Vec<&str> = t.split_whitespace().collect();
            if v.len() < count {
                return Err(self.cx.err(
                    g,
                    format!("`size` of a {kind} geom needs {count} numbers, found `{t}`"),
                ));
            }
            v[..count]
                .iter()
                .map(|s| {
                    s.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite() && *x > 0.0)
                        .ok_or_else(|| {
                            self.cx
                                .err(g, format!("`size`: `{s}` is not a positive number"))
                        })
                })
                .collect()
        };
        let fromto = self
            .attr(g, &class, "fromto")
            .map(|t| self.nums::<6>(g, "fromto", t))
            .transpose()?;
        let (mut pose, half_from_fromto) = match fromto {
            Some(f) => {
                if !matches!(kind, "capsule" | "cylinder") {
                    return Err(self
                        .cx
                        .err(g, format!("`fromto` on a {kind} geom is not supported")));
                }
                let a = Vector3::new(f[0], f[1], f[2]);
                let b = Vector3::new(f[3], f[4], f[5]);
                let d = b - a;
                if d.norm() < 1e-12 {
                    return Err(self.cx.err(g, "`fromto`: both ends are the same point"));
                }
                let rot =
                    UnitQuaternion::rotation_between(&Vector3::z(), &d).unwrap_or_else(|| {
                        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
                    });
                (
                    Isometry3::from_parts(Translation3::from(0.5 * (a + b)), rot),
                    Some(0.5 * d.norm()),
                )
            }
            None => (self.pose(g, &class)?, None),
        };
        let shape = match kind {
            "sphere" => UrdfShape::Sphere(size(1)?[0]),
            "box" => {
                let s = size(3)?;
                UrdfShape::Box([2.0 * s[0], 2.0 * s[1], 2.0 * s[2]])
            }
            "capsule" | "cylinder" => {
                let (radius, half) = match half_from_fromto {
                    Some(h) => (size(1)?[0], h),
                    None => {
                        let s = size(2)?;
                        (s[0], s[1])
                    }
                };
                if kind == "capsule" {
                    UrdfShape::Capsule {
                        radius,
                        length: 2.0 * half,
                    }
                } else {
                    UrdfShape::Cylinder {
                        radius,
                        length: 2.0 * half,
                    }
                }
            }
            "mesh" => {
                let name = self
                    .attr(g, &class, "mesh")
                    .ok_or_else(|| self.cx.err(g, "a mesh geom needs its `mesh`"))?;
                let (file, scale) = self.meshes.get(name).ok_or_else(|| {
                    self.cx.err(g, format!("no <mesh> asset named `{name}`"))
                })?;
                let posed = POSE.iter().any(|a| self.attr(g, &class, a).is_some());
                if posed && !visual {
                    return Err(self.cx.err(
                        g,
                        "a collision mesh geom with its own pose: MuJoCo first moves a mesh to \
                         its inertial frame, which grasplan does not reproduce",
                    ));
                }
                if !posed {
                    pose = Isometry3::identity();
                }
                UrdfShape::Mesh {
                    filename: file.clone(),
                    scale: *scale,
                }
            }
            other => {
                return Err(self.cx.err(
                    g,
                    format!("geom type `{other}` is not supported (sphere, box, capsule, cylinder, mesh are)"),
                ))
            }
        };
        Ok((
            UrdfGeometry {
                origin: link_from_body * pose,
                shape,
                line: self.cx.line(g),
            },
            visual,
        ))
    }

    /// Reads `body` (a child of the link `parent`, whose frame is `parent_from_body_parent`
    /// away from the parent body's frame) and its subtree.
    fn body(
        &self,
        b: Node<'a, '_>,
        parent: Option<(&str, Isometry3)>,
        links: &mut Vec<UrdfLink>,
        joints: &mut Vec<UrdfJoint>,
    ) -> Result<(), FileError> {
        let mut known = vec!["name", "childclass"];
        known.extend_from_slice(POSE);
        known.extend_from_slice(BODY_IGNORED);
        self.cx.check_attributes(b, &known)?;
        self.cx.only(
            b,
            &["body", "joint", "geom"],
            &["inertial", "site", "camera", "light"],
        )?;
        let name = self.cx.required(b, "name")?.to_string();
        if links.iter().any(|l| l.name == name) {
            return Err(self.cx.err(b, format!("a second body named `{name}`")));
        }
        if let Some(c) = b.attribute("childclass") {
            if !self.classes.contains_key(c) {
                return Err(self.cx.err(b, format!("no default class `{c}`")));
            }
        }
        // The body's pose in its parent body's frame (not read from a class: MuJoCo's
        // defaults have no body element).
        let body_pose = self.pose_of_body(b)?;
        let body_joints: Vec<Node> = children(b, "joint").collect();
        if body_joints.len() > 1 {
            return Err(self.cx.err(
                body_joints[1],
                format!(
                    "body `{name}` has {} joints; grasplan takes one per body",
                    body_joints.len()
                ),
            ));
        }
        // link_from_body: the link frame is the body frame moved to the joint's position.
        let mut link_from_body = Isometry3::identity();
        if let Some((parent_name, parent_link_from_parent_body)) = parent {
            let origin = parent_link_from_parent_body * body_pose;
            match body_joints.first() {
                Some(j) => {
                    let (joint, jpos) = self.joint(*j, parent_name, &name, origin)?;
                    if joints.iter().any(|o| o.name == joint.name) {
                        return Err(self
                            .cx
                            .err(*j, format!("a second joint named `{}`", joint.name)));
                    }
                    link_from_body = Isometry3::from_parts(
                        Translation3::from(-jpos),
                        UnitQuaternion::identity(),
                    );
                    joints.push(joint);
                }
                None => joints.push(UrdfJoint {
                    name: format!("{name} (fixed)"),
                    line: self.cx.line(b),
                    kind: UrdfJointKind::Fixed,
                    parent: parent_name.to_string(),
                    child: name.clone(),
                    origin,
                    axis: Vector3::x(),
                    limits: None,
                    mimic: None,
                }),
            }
        } else if let Some(j) = body_joints.first() {
            return Err(self.cx.err(
                *j,
                "the root body of the hand cannot move (a joint to the world)",
            ));
        }
        let mut collision = Vec::new();
        let mut visual = Vec::new();
        for g in children(b, "geom") {
            let (geom, is_visual) = self.geom(g, &link_from_body)?;
            if is_visual {
                visual.push(geom);
            } else {
                collision.push(geom);
            }
        }
        links.push(UrdfLink {
            name: name.clone(),
            line: self.cx.line(b),
            collision,
            visual,
        });
        for c in children(b, "body") {
            self.body(c, Some((&name, link_from_body)), links, joints)?;
        }
        Ok(())
    }

    fn pose_of_body(&self, b: Node<'a, '_>) -> Result<Isometry3, FileError> {
        // A body takes no class: its own attributes only.
        let pos = match b.attribute("pos") {
            Some(t) => self.nums::<3>(b, "pos", t)?,
            None => [0.0; 3],
        };
        let given: Vec<&str> = ["quat", "axisangle", "euler", "xyaxes", "zaxis"]
            .into_iter()
            .filter(|a| b.attribute(*a).is_some())
            .collect();
        if given.len() > 1 {
            return Err(self.cx.err(
                b,
                format!("more than one orientation: {}", given.join(", ")),
            ));
        }
        let rot = match given.first() {
            Some(a) => self.orientation(b, a, b.attribute(*a).expect("given"))?,
            None => UnitQuaternion::identity(),
        };
        Ok(Isometry3::from_parts(
            Translation3::new(pos[0], pos[1], pos[2]),
            rot,
        ))
    }
}

/// Parses MJCF `text` of `path` (see the module documentation).
///
/// # Errors
/// Malformed XML (with its line), an unsupported element, attribute, joint or geom type, a
/// missing or bad attribute, a missing class or mesh asset, a body with several joints, a
/// nonlinear or unsupported equality; each naming its element and line.
pub fn parse_mjcf(path: &Path, text: &str) -> Result<Urdf, FileError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| FileError {
        path: path.to_path_buf(),
        line: Some(e.pos().row as usize),
        field: None,
        message: format!("not well-formed XML: {e}"),
    })?;
    let cx = Ctx { path, doc: &doc };
    let root = doc.root_element();
    if root.tag_name().name() != "mujoco" {
        return Err(cx.err(root, "an MJCF file's root element is <mujoco>"));
    }
    cx.check_attributes(root, &["model"])?;
    cx.only(
        root,
        &["compiler", "default", "asset", "worldbody", "equality"],
        &[
            "option",
            "size",
            "visual",
            "statistic",
            "actuator",
            "sensor",
            "keyframe",
            "contact",
            "tendon",
            "custom",
        ],
    )?;
    // The compiler.
    let mut compiler = Compiler {
        angle: std::f64::consts::PI / 180.0,
        eulerseq: vec!['x', 'y', 'z'],
        meshdir: String::new(),
        autolimits: true,
    };
    for c in children(root, "compiler") {
        cx.check_attributes(
            c,
            &[
                "angle",
                "eulerseq",
                "meshdir",
                "autolimits",
                "assetdir",
                "texturedir",
                "inertiafromgeom",
                "balanceinertia",
                "boundmass",
                "boundinertia",
                "discardvisual",
                "fusestatic",
                "inertiagrouprange",
                "usethread",
                "alignfree",
                "strippath",
            ],
        )?;
        match c.attribute("angle") {
            None => {}
            Some("degree") => compiler.angle = std::f64::consts::PI / 180.0,
            Some("radian") => compiler.angle = 1.0,
            Some(o) => return Err(cx.err(c, format!("`angle` is degree or radian, not `{o}`"))),
        }
        if let Some(seq) = c.attribute("eulerseq") {
            let s: Vec<char> = seq.chars().collect();
            if s.len() != 3 || !s.iter().all(|c| "xyzXYZ".contains(*c)) {
                return Err(cx.err(
                    c,
                    format!("`eulerseq` is three of x, y, z, X, Y, Z, not `{seq}`"),
                ));
            }
            compiler.eulerseq = s;
        }
        if let Some(d) = c.attribute("meshdir").or(c.attribute("assetdir")) {
            compiler.meshdir = d.to_string();
        }
        match c.attribute("autolimits") {
            None | Some("true") => {}
            Some("false") => compiler.autolimits = false,
            Some(o) => return Err(cx.err(c, format!("`autolimits` is true or false, not `{o}`"))),
        }
    }
    // The default classes.
    let mut classes = HashMap::new();
    for d in children(root, "default") {
        class_tree(&cx, d, None, &mut classes)?;
    }
    if !classes.contains_key("main") {
        classes.insert(
            "main".to_string(),
            Class {
                parent: None,
                elements: HashMap::new(),
            },
        );
    }
    // The mesh assets.
    let mut meshes = HashMap::new();
    for a in children(root, "asset") {
        cx.only(a, &["mesh"], &["material", "texture", "hfield", "skin"])?;
        for m in children(a, "mesh") {
            cx.check_attributes(
                m,
                &[
                    "name",
                    "file",
                    "scale",
                    "class",
                    "refpos",
                    "refquat",
                    "inertia",
                    "maxhullvert",
                ],
            )?;
            let file = cx.required(m, "file")?;
            let name = m.attribute("name").map(str::to_string).unwrap_or_else(|| {
                Path::new(file)
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default()
            });
            let scale = match m.attribute("scale") {
                Some(t) => cx.numbers::<3>(m, "scale", t)?,
                None => [1.0; 3],
            };
            let rel = if compiler.meshdir.is_empty() {
                file.to_string()
            } else {
                format!("{}/{file}", compiler.meshdir.trim_end_matches('/'))
            };
            if meshes.insert(name.clone(), (rel, scale)).is_some() {
                return Err(cx.err(m, format!("a second mesh named `{name}`")));
            }
        }
    }
    let reader = Reader {
        cx: &cx,
        compiler,
        classes,
        meshes,
    };
    // The bodies: the hand is the one body tree of the worldbody.
    let world: Vec<Node> = children(root, "worldbody").collect();
    let Some(world) = world.first() else {
        return Err(cx.err(root, "no <worldbody>"));
    };
    cx.only(*world, &["body"], &["geom", "site", "camera", "light"])?;
    let bodies: Vec<Node> = children(*world, "body").collect();
    if bodies.len() != 1 {
        return Err(cx.err(
            *world,
            format!(
                "the worldbody holds {} bodies; a hand is one body tree",
                bodies.len()
            ),
        ));
    }
    let mut links = Vec::new();
    let mut joints = Vec::new();
    reader.body(bodies[0], None, &mut links, &mut joints)?;
    // Couplings.
    for e in children(root, "equality") {
        cx.only(e, &["joint"], &[])?;
        for q in children(e, "joint") {
            cx.check_attributes(
                q,
                &[
                    "name", "class", "joint1", "joint2", "polycoef", "active", "solref", "solimp",
                ],
            )?;
            if q.attribute("active") == Some("false") {
                continue;
            }
            let j1 = cx.required(q, "joint1")?;
            let Some(j2) = q.attribute("joint2") else {
                return Err(cx.err(
                    q,
                    "a joint pinned to a constant (no `joint2`) is not supported",
                ));
            };
            let c = match q.attribute("polycoef") {
                Some(t) => cx.numbers::<5>(q, "polycoef", t)?,
                None => [0.0, 1.0, 0.0, 0.0, 0.0],
            };
            if c[2..].iter().any(|x| *x != 0.0) {
                return Err(cx.err(
                    q,
                    format!("a nonlinear coupling (polycoef {c:?}): grasplan takes c0 + c1 · joint2 only"),
                ));
            }
            if !joints.iter().any(|j| j.name == j2) {
                return Err(cx.err(q, format!("names joint `{j2}`, which does not exist")));
            }
            let Some(joint) = joints.iter_mut().find(|j| j.name == j1) else {
                return Err(cx.err(q, format!("names joint `{j1}`, which does not exist")));
            };
            if joint.mimic.is_some() {
                return Err(cx.err(q, format!("joint `{j1}` is coupled twice")));
            }
            joint.mimic = Some(Mimic {
                joint: j2.to_string(),
                multiplier: c[1],
                offset: c[0],
            });
        }
    }
    // A mimic chain must end.
    for j in &joints {
        let mut at = j;
        for _ in 0..=joints.len() {
            match &at.mimic {
                Some(m) => at = joints.iter().find(|o| o.name == m.joint).expect("checked"),
                None => break,
            }
        }
        if at.mimic.is_some() {
            return Err(FileError {
                path: path.to_path_buf(),
                line: Some(j.line),
                field: Some(format!("<joint name=\"{}\">", j.name)),
                message: "on a cycle of <equality><joint> couplings".into(),
            });
        }
    }
    Ok(Urdf {
        name: root.attribute("model").unwrap_or("mjcf").to_string(),
        links,
        joints,
    })
}

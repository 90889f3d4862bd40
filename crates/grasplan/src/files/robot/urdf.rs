//! URDF (ROS) robot files: links with their collision and visual geometry, and joints
//! (revolute, continuous, prismatic, fixed) with origins, axes, limits and `<mimic>`
//! couplings, read with roxmltree so that every error names its element and line.
//!
//! Lengths are in metres and angles in radians, as URDF defines them. Elements that carry
//! no kinematics or geometry (`<inertial>`, `<material>`, `<dynamics>`, `<safety_controller>`,
//! `<calibration>`, `<transmission>`, `<gazebo>`) are read past; any other element, and any
//! attribute of a supported element that grasplan does not know, is an error.

use super::super::FileError;
use crate::geometry::{Isometry3, Vector3};
use nalgebra::{Translation3, UnitQuaternion};
use roxmltree::Node;
use std::path::Path;

/// A joint's kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UrdfJointKind {
    /// Rotation about the axis, within limits.
    Revolute,
    /// Rotation about the axis without limits.
    Continuous,
    /// Translation along the axis, within limits.
    Prismatic,
    /// No motion.
    Fixed,
}

/// A `<mimic>` coupling: value = multiplier · value(joint) + offset.
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    /// The joint mimicked.
    pub joint: String,
    /// Default 1.
    pub multiplier: f64,
    /// Default 0 \[rad or m\].
    pub offset: f64,
}

/// A joint.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfJoint {
    /// Its name.
    pub name: String,
    /// Its line in the file.
    pub line: usize,
    /// Its kind.
    pub kind: UrdfJointKind,
    /// The parent link.
    pub parent: String,
    /// The child link.
    pub child: String,
    /// `parent_from_joint` (`<origin xyz rpy>`, R = Rz(yaw) Ry(pitch) Rx(roll)).
    pub origin: Isometry3,
    /// The axis in the joint frame (default x), normalised.
    pub axis: Vector3,
    /// `(lower, upper)` of `<limit>` (revolute and prismatic).
    pub limits: Option<(f64, f64)>,
    /// The coupling, if any.
    pub mimic: Option<Mimic>,
}

/// A geometry of a link.
#[derive(Debug, Clone, PartialEq)]
pub enum UrdfShape {
    /// `<box size>`: full side lengths.
    Box([f64; 3]),
    /// `<sphere radius>`.
    Sphere(f64),
    /// `<cylinder radius length>` about z, centred.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length along z.
        length: f64,
    },
    /// `<capsule radius length>` (an extension some files use): a cylinder of `length` with
    /// hemispherical ends.
    Capsule {
        /// Radius.
        radius: f64,
        /// Length of the cylinder part.
        length: f64,
    },
    /// `<mesh filename scale>`.
    Mesh {
        /// The file name as written (`package://...` or a path relative to the URDF).
        filename: String,
        /// Scale per axis (default 1).
        scale: [f64; 3],
    },
}

/// A collision or visual element.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfGeometry {
    /// `link_from_geometry`.
    pub origin: Isometry3,
    /// The shape.
    pub shape: UrdfShape,
    /// Its line in the file.
    pub line: usize,
}

/// A link.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfLink {
    /// Its name.
    pub name: String,
    /// Its line.
    pub line: usize,
    /// Its collision geometry.
    pub collision: Vec<UrdfGeometry>,
    /// Its visual geometry (for pictures only).
    pub visual: Vec<UrdfGeometry>,
}

/// A URDF robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Urdf {
    /// The robot's name.
    pub name: String,
    /// The links, in file order.
    pub links: Vec<UrdfLink>,
    /// The joints, in file order.
    pub joints: Vec<UrdfJoint>,
}

impl Urdf {
    /// The link named `name`.
    pub fn link(&self, name: &str) -> Option<&UrdfLink> {
        self.links.iter().find(|l| l.name == name)
    }

    /// The joint named `name`.
    pub fn joint(&self, name: &str) -> Option<&UrdfJoint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The joint whose child is `link` (none for the root).
    pub fn parent_joint(&self, link: &str) -> Option<&UrdfJoint> {
        self.joints.iter().find(|j| j.child == link)
    }
}

/// Errors about one element, located (shared with the MJCF reader).
pub(super) struct Ctx<'a, 'input> {
    pub(super) path: &'a Path,
    pub(super) doc: &'a roxmltree::Document<'input>,
}

impl Ctx<'_, '_> {
    pub(super) fn line(&self, n: Node) -> usize {
        self.doc.text_pos_at(n.range().start).row as usize
    }

    /// `<joint name="j1">` or `<axis>`, for messages.
    pub(super) fn describe(n: Node) -> String {
        match n.attribute("name") {
            Some(name) => format!("<{} name=\"{name}\">", n.tag_name().name()),
            None => format!("<{}>", n.tag_name().name()),
        }
    }

    pub(super) fn err(&self, n: Node, msg: impl Into<String>) -> FileError {
        // The element and its enclosing named element.
        let mut what = Self::describe(n);
        if n.attribute("name").is_none() {
            if let Some(p) = n
                .ancestors()
                .skip(1)
                .find(|a| a.attribute("name").is_some())
            {
                what = format!("{} {what}", Self::describe(p));
            }
        }
        FileError {
            path: self.path.to_path_buf(),
            line: Some(self.line(n)),
            field: Some(what),
            message: msg.into(),
        }
    }

    pub(super) fn check_attributes(&self, n: Node, allowed: &[&str]) -> Result<(), FileError> {
        for a in n.attributes() {
            if !allowed.contains(&a.name()) {
                return Err(self.err(
                    n,
                    format!(
                        "unsupported attribute `{}` (this element takes: {})",
                        a.name(),
                        if allowed.is_empty() {
                            "none".to_string()
                        } else {
                            allowed.join(", ")
                        }
                    ),
                ));
            }
        }
        Ok(())
    }

    pub(super) fn required<'n>(&self, n: Node<'n, '_>, attr: &str) -> Result<&'n str, FileError> {
        n.attribute(attr)
            .ok_or_else(|| self.err(n, format!("missing attribute `{attr}`")))
    }

    pub(super) fn numbers<const N: usize>(
        &self,
        n: Node,
        attr: &str,
        text: &str,
    ) -> Result<[f64; N], FileError> {
        let v: Vec<&str> = text.split_whitespace().collect();
        if v.len() != N {
            return Err(self.err(
                n,
                format!("`{attr}` needs {N} numbers, found {} (`{text}`)", v.len()),
            ));
        }
        let mut out = [0.0; N];
        for (o, s) in out.iter_mut().zip(v) {
            let x: f64 = s
                .parse()
                .map_err(|_| self.err(n, format!("`{attr}`: `{s}` is not a number")))?;
            if !x.is_finite() || x.abs() > super::super::limits::MAX_NUMBER {
                return Err(self.err(
                    n,
                    format!("`{attr}`: `{s}` is not a finite number in range"),
                ));
            }
            *o = x;
        }
        Ok(out)
    }

    pub(super) fn number(&self, n: Node, attr: &str) -> Result<Option<f64>, FileError> {
        match n.attribute(attr) {
            None => Ok(None),
            Some(t) => Ok(Some(self.numbers::<1>(n, attr, t)?[0])),
        }
    }

    fn origin(&self, parent: Node) -> Result<Isometry3, FileError> {
        let mut origins = children(parent, "origin");
        let Some(o) = origins.next() else {
            return Ok(Isometry3::identity());
        };
        if let Some(second) = origins.next() {
            return Err(self.err(second, "a second <origin>"));
        }
        self.check_attributes(o, &["xyz", "rpy"])?;
        let xyz = match o.attribute("xyz") {
            Some(t) => self.numbers::<3>(o, "xyz", t)?,
            None => [0.0; 3],
        };
        let rpy = match o.attribute("rpy") {
            Some(t) => self.numbers::<3>(o, "rpy", t)?,
            None => [0.0; 3],
        };
        Ok(Isometry3::from_parts(
            Translation3::new(xyz[0], xyz[1], xyz[2]),
            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        ))
    }

    pub(super) fn only(
        &self,
        n: Node,
        allowed: &[&str],
        ignored: &[&str],
    ) -> Result<(), FileError> {
        for c in n.children().filter(Node::is_element) {
            let t = c.tag_name().name();
            if !allowed.contains(&t) && !ignored.contains(&t) {
                return Err(self.err(
                    c,
                    format!(
                        "unsupported element <{t}> in {} (grasplan reads: {})",
                        Self::describe(n),
                        allowed.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    fn geometry(&self, g: Node) -> Result<UrdfGeometry, FileError> {
        self.only(
            g,
            &["origin", "geometry"],
            &["material", "contact_coefficients"],
        )?;
        let origin = self.origin(g)?;
        let mut geos = children(g, "geometry");
        let geo = geos
            .next()
            .ok_or_else(|| self.err(g, "missing <geometry>"))?;
        if let Some(second) = geos.next() {
            return Err(self.err(second, "a second <geometry>"));
        }
        let shapes: Vec<Node> = geo.children().filter(Node::is_element).collect();
        let [s] = shapes[..] else {
            return Err(self.err(
                geo,
                format!("needs exactly one shape, found {}", shapes.len()),
            ));
        };
        let positive = |n: Node, attr: &str| -> Result<f64, FileError> {
            let x = self
                .number(n, attr)?
                .ok_or_else(|| self.err(n, format!("missing attribute `{attr}`")))?;
            if x > 0.0 {
                Ok(x)
            } else {
                Err(self.err(n, format!("`{attr}` must be > 0, got {x}")))
            }
        };
        let shape = match s.tag_name().name() {
            "box" => {
                self.check_attributes(s, &["size"])?;
                let size = self.numbers::<3>(s, "size", self.required(s, "size")?)?;
                if size.iter().any(|&x| x <= 0.0) {
                    return Err(self.err(s, "`size` must be > 0 on every axis"));
                }
                UrdfShape::Box(size)
            }
            "sphere" => {
                self.check_attributes(s, &["radius"])?;
                UrdfShape::Sphere(positive(s, "radius")?)
            }
            "cylinder" => {
                self.check_attributes(s, &["radius", "length"])?;
                UrdfShape::Cylinder {
                    radius: positive(s, "radius")?,
                    length: positive(s, "length")?,
                }
            }
            "capsule" => {
                self.check_attributes(s, &["radius", "length"])?;
                UrdfShape::Capsule {
                    radius: positive(s, "radius")?,
                    length: positive(s, "length")?,
                }
            }
            "mesh" => {
                self.check_attributes(s, &["filename", "scale"])?;
                let scale = match s.attribute("scale") {
                    Some(t) => self.numbers::<3>(s, "scale", t)?,
                    None => [1.0; 3],
                };
                if scale.iter().any(|&x| x <= 0.0) {
                    return Err(self.err(s, "`scale` must be > 0 on every axis"));
                }
                UrdfShape::Mesh {
                    filename: self.required(s, "filename")?.to_string(),
                    scale,
                }
            }
            other => {
                return Err(self.err(
                    s,
                    format!("unsupported shape <{other}> (box, sphere, cylinder, capsule, mesh)"),
                ))
            }
        };
        Ok(UrdfGeometry {
            origin,
            shape,
            line: self.line(g),
        })
    }

    fn link(&self, n: Node) -> Result<UrdfLink, FileError> {
        self.check_attributes(n, &["name", "type"])?;
        self.only(n, &["collision", "visual"], &["inertial", "gazebo"])?;
        let name = self.required(n, "name")?.to_string();
        let mut collision = Vec::new();
        let mut visual = Vec::new();
        for c in n.children().filter(Node::is_element) {
            match c.tag_name().name() {
                "collision" => {
                    self.check_attributes(c, &["name"])?;
                    collision.push(self.geometry(c)?)
                }
                "visual" => {
                    self.check_attributes(c, &["name"])?;
                    visual.push(self.geometry(c)?)
                }
                _ => {}
            }
        }
        Ok(UrdfLink {
            name,
            line: self.line(n),
            collision,
            visual,
        })
    }

    fn joint(&self, n: Node) -> Result<UrdfJoint, FileError> {
        self.check_attributes(n, &["name", "type"])?;
        self.only(
            n,
            &["origin", "parent", "child", "axis", "limit", "mimic"],
            &["dynamics", "safety_controller", "calibration"],
        )?;
        let name = self.required(n, "name")?.to_string();
        let kind = match self.required(n, "type")? {
            "revolute" => UrdfJointKind::Revolute,
            "continuous" => UrdfJointKind::Continuous,
            "prismatic" => UrdfJointKind::Prismatic,
            "fixed" => UrdfJointKind::Fixed,
            t @ ("floating" | "planar") => {
                return Err(self.err(n, format!("a {t} joint cannot be part of a hand")))
            }
            t => {
                return Err(self.err(
                    n,
                    format!("unknown joint type `{t}` (revolute, continuous, prismatic, fixed)"),
                ))
            }
        };
        let link_of = |tag: &str| -> Result<String, FileError> {
            let mut it = children(n, tag);
            let c = it
                .next()
                .ok_or_else(|| self.err(n, format!("missing <{tag}>")))?;
            if let Some(second) = it.next() {
                return Err(self.err(second, format!("a second <{tag}>")));
            }
            self.check_attributes(c, &["link"])?;
            Ok(self.required(c, "link")?.to_string())
        };
        let parent = link_of("parent")?;
        let child = link_of("child")?;
        let origin = self.origin(n)?;
        let axis = match children(n, "axis").next() {
            None => Vector3::x(),
            Some(a) => {
                self.check_attributes(a, &["xyz"])?;
                let v = self.numbers::<3>(a, "xyz", self.required(a, "xyz")?)?;
                let v = Vector3::from(v);
                let norm = v.norm();
                if norm <= 1e-12 && kind != UrdfJointKind::Fixed {
                    return Err(self.err(a, "the axis must be a non-zero vector"));
                }
                if norm > 1e-12 {
                    v / norm
                } else {
                    Vector3::x()
                }
            }
        };
        let limits = match children(n, "limit").next() {
            None => None,
            Some(l) => {
                self.check_attributes(l, &["lower", "upper", "effort", "velocity"])?;
                let lower = self.number(l, "lower")?.unwrap_or(0.0);
                let upper = self.number(l, "upper")?.unwrap_or(0.0);
                Some((lower, upper))
            }
        };
        if matches!(kind, UrdfJointKind::Revolute | UrdfJointKind::Prismatic) {
            match limits {
                None => {
                    return Err(
                        self.err(n, "a revolute or prismatic joint needs <limit lower upper>")
                    )
                }
                Some((lo, hi)) if lo > hi => {
                    return Err(self.err(n, format!("limits [{lo}, {hi}] are inverted")))
                }
                _ => {}
            }
        }
        let mimic = match children(n, "mimic").next() {
            None => None,
            Some(m) => {
                self.check_attributes(m, &["joint", "multiplier", "offset"])?;
                Some(Mimic {
                    joint: self.required(m, "joint")?.to_string(),
                    multiplier: self.number(m, "multiplier")?.unwrap_or(1.0),
                    offset: self.number(m, "offset")?.unwrap_or(0.0),
                })
            }
        };
        Ok(UrdfJoint {
            name,
            line: self.line(n),
            kind,
            parent,
            child,
            origin,
            axis,
            limits,
            mimic,
        })
    }
}

pub(super) fn children<'a, 'input: 'a>(
    n: Node<'a, 'input>,
    tag: &'a str,
) -> impl Iterator<Item = Node<'a, 'input>> + 'a {
    n.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == tag)
}

/// Parses URDF `text` of `path` and checks the tree: unique names, every joint between
/// links that exist, no link with two parents, one root, no loop, `<mimic>` naming a joint
/// that exists, no mimic cycle.
///
/// # Errors
/// Malformed XML (with its line), an unsupported element, attribute, joint type or shape,
/// a missing or bad attribute, or a tree defect; each naming its element and line.
pub fn parse_urdf(path: &Path, text: &str) -> Result<Urdf, FileError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| FileError {
        path: path.to_path_buf(),
        line: Some(e.pos().row as usize),
        field: None,
        message: format!("not well-formed XML: {e}"),
    })?;
    let cx = Ctx { path, doc: &doc };
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(cx.err(root, "a URDF file's root element is <robot>"));
    }
    cx.check_attributes(root, &["name", "version"])?;
    cx.only(
        root,
        &["link", "joint"],
        &["material", "transmission", "gazebo"],
    )?;
    let name = root.attribute("name").unwrap_or("robot").to_string();
    let mut links = Vec::new();
    let mut joints = Vec::new();
    let mut link_nodes = Vec::new();
    let mut joint_nodes = Vec::new();
    for c in root.children().filter(Node::is_element) {
        match c.tag_name().name() {
            "link" => {
                let l = cx.link(c)?;
                if links.iter().any(|o: &UrdfLink| o.name == l.name) {
                    return Err(cx.err(c, format!("a second link named `{}`", l.name)));
                }
                links.push(l);
                link_nodes.push(c);
            }
            "joint" => {
                let j = cx.joint(c)?;
                if joints.iter().any(|o: &UrdfJoint| o.name == j.name) {
                    return Err(cx.err(c, format!("a second joint named `{}`", j.name)));
                }
                joints.push(j);
                joint_nodes.push(c);
            }
            _ => {}
        }
    }
    if links.is_empty() {
        return Err(cx.err(root, "the robot has no <link>"));
    }
    for (j, n) in joints.iter().zip(&joint_nodes) {
        for l in [&j.parent, &j.child] {
            if !links.iter().any(|k| &k.name == l) {
                return Err(cx.err(*n, format!("names link `{l}`, which does not exist")));
            }
        }
        if j.parent == j.child {
            return Err(cx.err(*n, "a joint from a link to itself"));
        }
        if let Some(first) = joints.iter().position(|o| o.child == j.child) {
            if joints[first].name != j.name {
                return Err(cx.err(
                    *n,
                    format!(
                        "link `{}` has two parents (joints `{}` and `{}`)",
                        j.child, joints[first].name, j.name
                    ),
                ));
            }
        }
        if let Some(m) = &j.mimic {
            if !joints.iter().any(|o| o.name == m.joint) {
                return Err(cx.err(
                    *n,
                    format!("<mimic> names joint `{}`, which does not exist", m.joint),
                ));
            }
        }
    }
    // One root, and every link reaches it (a loop leaves links without a root).
    let roots: Vec<&UrdfLink> = links
        .iter()
        .filter(|l| !joints.iter().any(|j| j.child == l.name))
        .collect();
    if roots.len() != 1 {
        return Err(cx.err(
            root,
            format!(
                "the links form {} trees (roots {}); a hand is one tree",
                roots.len(),
                roots
                    .iter()
                    .map(|l| format!("`{}`", l.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    for (l, n) in links.iter().zip(&link_nodes) {
        let mut at = l.name.as_str();
        for _ in 0..=links.len() {
            match joints.iter().find(|j| j.child == at) {
                Some(j) => at = &j.parent,
                None => break,
            }
        }
        if at != roots[0].name {
            return Err(cx.err(*n, format!("link `{}` is on a loop of joints", l.name)));
        }
    }
    // Mimic chains end.
    for (j, n) in joints.iter().zip(&joint_nodes) {
        let mut at = j;
        for _ in 0..=joints.len() {
            match &at.mimic {
                Some(m) => at = joints.iter().find(|o| o.name == m.joint).expect("checked"),
                None => break,
            }
        }
        if at.mimic.is_some() {
            return Err(cx.err(*n, format!("joint `{}` is on a cycle of <mimic>", j.name)));
        }
    }
    Ok(Urdf {
        name,
        links,
        joints,
    })
}

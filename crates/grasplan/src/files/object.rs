//! Objects in files: a list of convex parts, inline in a scene (`[[object.part]]`) or in an
//! object file (schema `grasplan-object/1`, with its own `units` and `[[part]]` list).
//!
//! ```toml
//! [[part]]
//! name = "cone"
//! shape = { kind = "frustum", radius_bottom = 6.93, z_bottom = -28, radius_top = 17.32, z_top = -10 }
//! pose = { xyz = [0, 0, 0], rpy = [0, 0, 0] }   # optional: object_from_part
//! rounding = 0                                   # optional: spherical extension radius
//! ```
//!
//! Shape kinds and their fields (lengths in the file's unit): `ball` {radius}, `ellipsoid`
//! {semi_axes}, `box` {half_extents}, `polytope` {points}, `cylinder` {radius, half_height},
//! `capsule` {radius, half_height}, `frustum` {radius_bottom, z_bottom, radius_top, z_top},
//! `capped_ellipsoid` {a, b, z_lo, z_hi}.

use super::{read, FileError, LengthUnit, Units};
use crate::geometry::object::{Object, Part};
use crate::geometry::shapes::{
    Ball, CappedEllipsoid, Capsule, ConvexPolytope, Cuboid, Cylinder, Ellipsoid, Frustum,
};
use crate::geometry::{ConvexShape, GeometryError, Isometry3, Point3, Vector3};
use nalgebra::{Translation3, UnitQuaternion};
use serde::Deserialize;
use std::path::Path;
use std::sync::Arc;

/// The schema identifier of object files.
pub const OBJECT_SCHEMA: &str = "grasplan-object/1";

/// A pose in a file: translation `xyz` (length unit) and roll-pitch-yaw `rpy` (angle unit),
/// R = Rz(yaw) Ry(pitch) Rx(roll).
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseFile {
    /// Translation.
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw.
    #[serde(default)]
    pub rpy: [f64; 3],
}

impl PoseFile {
    /// The isometry, with lengths scaled by `k` and angles by `a`.
    pub fn to_isometry(self, k: f64, a: f64) -> Isometry3 {
        Isometry3::from_parts(
            Translation3::new(self.xyz[0] * k, self.xyz[1] * k, self.xyz[2] * k),
            UnitQuaternion::from_euler_angles(self.rpy[0] * a, self.rpy[1] * a, self.rpy[2] * a),
        )
    }
}

/// A convex shape in a file.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeFile {
    /// A ball at the part origin.
    Ball {
        /// Radius.
        radius: f64,
    },
    /// An ellipsoid with semi-axes along the part's x, y, z.
    Ellipsoid {
        /// Semi-axes.
        semi_axes: [f64; 3],
    },
    /// A box.
    Box {
        /// Half extents.
        half_extents: [f64; 3],
    },
    /// The convex hull of points.
    Polytope {
        /// The points.
        points: Vec<[f64; 3]>,
    },
    /// A cylinder along z.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Half height.
        half_height: f64,
    },
    /// A capsule along z.
    Capsule {
        /// Radius.
        radius: f64,
        /// Half height of the core segment.
        half_height: f64,
    },
    /// The convex hull of two circles about z.
    Frustum {
        /// Radius of the lower circle.
        radius_bottom: f64,
        /// Height of the lower circle.
        z_bottom: f64,
        /// Radius of the upper circle.
        radius_top: f64,
        /// Height of the upper circle.
        z_top: f64,
    },
    /// A spheroid (equatorial semi-axis a, polar b) cut by z = z_lo and z = z_hi.
    CappedEllipsoid {
        /// Equatorial semi-axis.
        a: f64,
        /// Polar semi-axis.
        b: f64,
        /// Lower cap plane.
        z_lo: f64,
        /// Upper cap plane.
        z_hi: f64,
    },
}

impl ShapeFile {
    /// Builds the shape with lengths scaled by `k`.
    pub fn build(&self, k: f64) -> Result<Arc<dyn ConvexShape>, GeometryError> {
        let v = |a: &[f64; 3]| Vector3::new(a[0] * k, a[1] * k, a[2] * k);
        Ok(match self {
            ShapeFile::Ball { radius } => Arc::new(Ball::new(radius * k)?),
            ShapeFile::Ellipsoid { semi_axes } => Arc::new(Ellipsoid::new(v(semi_axes))?),
            ShapeFile::Box { half_extents } => Arc::new(Cuboid::new(v(half_extents))?),
            ShapeFile::Polytope { points } => {
                let pts: Vec<Point3> = points.iter().map(|p| Point3::from(v(p))).collect();
                Arc::new(ConvexPolytope::from_points(&pts)?)
            }
            ShapeFile::Cylinder {
                radius,
                half_height,
            } => Arc::new(Cylinder::new(radius * k, half_height * k)?),
            ShapeFile::Capsule {
                radius,
                half_height,
            } => Arc::new(Capsule::new(radius * k, half_height * k)?),
            ShapeFile::Frustum {
                radius_bottom,
                z_bottom,
                radius_top,
                z_top,
            } => Arc::new(Frustum::new(
                radius_bottom * k,
                z_bottom * k,
                radius_top * k,
                z_top * k,
            )?),
            ShapeFile::CappedEllipsoid { a, b, z_lo, z_hi } => {
                Arc::new(CappedEllipsoid::new(a * k, b * k, z_lo * k, z_hi * k)?)
            }
        })
    }
}

/// One part in a file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartFile {
    /// Name for reports.
    pub name: String,
    /// The convex core.
    pub shape: ShapeFile,
    /// `object_from_part`.
    #[serde(default)]
    pub pose: PoseFile,
    /// Spherical extension radius.
    #[serde(default)]
    pub rounding: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectFile {
    schema: String,
    #[serde(default)]
    name: Option<String>,
    units: Units,
    part: Vec<PartFile>,
}

/// Builds an object from parts read from `path`, lengths scaled by `k`, angles by `a`.
/// `prefix` names the list in errors (`object.part` or `part`).
pub fn build_object(
    path: &Path,
    text: &str,
    parts: &[PartFile],
    k: f64,
    a: f64,
    prefix: &str,
) -> Result<Object, FileError> {
    if parts.is_empty() {
        return Err(
            FileError::field(path, prefix, "an object needs at least one part")
                .with_line_of_key(text, prefix),
        );
    }
    let mut out = Vec::with_capacity(parts.len());
    for (i, p) in parts.iter().enumerate() {
        let field = format!("{prefix}[{i}] (`{}`)", p.name);
        let shape = p
            .shape
            .build(k)
            .map_err(|e| FileError::field(path, format!("{field}.shape"), e.to_string()))?;
        let part = Part::new(
            p.name.clone(),
            shape,
            p.pose.to_isometry(k, a),
            p.rounding * k,
        )
        .map_err(|e| FileError::field(path, field.clone(), e.to_string()))?;
        out.push(part);
    }
    Object::new(out).map_err(|e| FileError::field(path, prefix, e.to_string()))
}

/// Loads an object file, converting lengths to `length_unit`.
pub fn load_object(path: &Path, length_unit: LengthUnit) -> Result<Object, FileError> {
    let text = read(path)?;
    let file: ObjectFile = toml::from_str(&text).map_err(|e| FileError::toml(path, &text, &e))?;
    if file.schema != OBJECT_SCHEMA {
        return Err(FileError::field(
            path,
            "schema",
            format!("expected \"{OBJECT_SCHEMA}\", found \"{}\"", file.schema),
        )
        .with_line_of_key(&text, "schema"));
    }
    let _ = file.name;
    build_object(
        path,
        &text,
        &file.part,
        file.units.length.to(length_unit),
        file.units.angle.radians(),
        "part",
    )
}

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
//!
//! # Meshes
//!
//! Beside (or instead of) the parts, an object may list triangle meshes (`[[object.mesh]]` in
//! a scene, `[[mesh]]` in an object file); each becomes convex parts by
//! [`crate::mesh::load_decomposed`], named `NAME#0`, `NAME#1`, ...:
//!
//! ```toml
//! [[mesh]]
//! name = "mug"
//! file = "meshes/mug.obj"            # .stl (binary or ASCII) or .obj, relative to this file
//! scale = 1.0                        # optional: coordinates × scale are in this file's length unit
//! pose = { xyz = [0, 0, 0], rpy = [0, 0, 0] }   # optional: object_from_mesh
//! rounding = 0                       # optional: spherical extension of every part
//! decomposition = { resolution = 64, concavity = 0.01, max_parts = 32 }    # optional
//! ```
//!
//! `decomposition` takes `resolution` (voxels along the longest side, 8..=512, default 64),
//! `concavity` (fraction of the mesh's volume, 0..=1, default 0.01), `max_parts` (default
//! 32), `max_hull_vertices` (default 64) and `volume_grid` (columns per side of the
//! volume-error estimate, default 128); see [`DecompositionSettings`]. The parts are cached
//! in `.grasplan-cache/` beside the scene file (see [`crate::mesh::cache`]). A mesh that is
//! empty or corrupt is an error naming this file, the field and the mesh file; a mesh that is not closed or not manifold is decomposed as a triangle soup with a
//! warning naming what is wrong (see [`crate::mesh::decompose`]); a repaired mesh
//! (degenerate triangles dropped, orientation fixed) and a mesh of a size far from the
//! hand's (a unit mistake) give warnings.

use super::{parse_toml, read, FileError, LengthUnit, Units};
use crate::geometry::object::{Object, Part};
use crate::geometry::shapes::{
    Ball, CappedEllipsoid, Capsule, ConvexPolytope, Cuboid, Cylinder, Ellipsoid, Frustum,
};
use crate::geometry::{ConvexShape, GeometryError, Isometry3, Point3, Vector3};
use crate::mass::VolumeMoments;
pub use crate::mesh::MeshStats;
use crate::mesh::{decompose_mesh, load_decomposed, DecompositionSettings};
use nalgebra::{Translation3, UnitQuaternion};
use serde::Deserialize;
use std::path::{Path, PathBuf};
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

fn one() -> f64 {
    1.0
}

/// One mesh in a file (see the module doc).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshEntryFile {
    /// Name for reports; the parts are `NAME#i`.
    pub name: String,
    /// The mesh file (.stl or .obj), relative to the file that names it.
    pub file: String,
    /// Coordinates × scale are in the declaring file's length unit.
    #[serde(default = "one")]
    pub scale: f64,
    /// `object_from_mesh`.
    #[serde(default)]
    pub pose: PoseFile,
    /// Spherical extension radius of every part.
    #[serde(default)]
    pub rounding: f64,
    /// Decomposition settings (defaults for those not given).
    #[serde(default)]
    pub decomposition: DecompositionFile,
    /// A mesh given in memory (by a program, not a file): used instead of reading `file`,
    /// which then only names it in messages and reports; decomposed without a cache. Its
    /// coordinates are scaled by `scale` as a file's are.
    #[serde(skip)]
    pub memory: Option<std::sync::Arc<(crate::mesh::TriMesh, crate::mesh::MeshNotes)>>,
}

/// The `decomposition` table of a mesh entry.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DecompositionFile {
    /// See [`DecompositionSettings::resolution`].
    pub resolution: Option<u32>,
    /// See [`DecompositionSettings::concavity`].
    pub concavity: Option<f64>,
    /// See [`DecompositionSettings::max_parts`].
    pub max_parts: Option<u32>,
    /// See [`DecompositionSettings::max_hull_vertices`].
    pub max_hull_vertices: Option<usize>,
    /// See [`DecompositionSettings::volume_grid`].
    pub volume_grid: Option<u32>,
}

impl DecompositionFile {
    /// The settings, defaults filled in.
    pub fn settings(&self) -> DecompositionSettings {
        let d = DecompositionSettings::default();
        DecompositionSettings {
            resolution: self.resolution.unwrap_or(d.resolution),
            concavity: self.concavity.unwrap_or(d.concavity),
            max_parts: self.max_parts.unwrap_or(d.max_parts),
            max_hull_vertices: self.max_hull_vertices.unwrap_or(d.max_hull_vertices),
            volume_grid: self.volume_grid.unwrap_or(d.volume_grid),
        }
    }
}

/// An object built from a file, with what its meshes gave.
#[derive(Debug, Clone)]
pub struct BuiltObject {
    /// The object.
    pub object: Object,
    /// One entry per mesh, in file order.
    pub meshes: Vec<MeshStats>,
    /// Non-fatal problems, each a full sentence naming the file.
    pub warnings: Vec<String>,
    /// The object as a solid, for mass properties from a density.
    pub solid: ObjectSolid,
}

/// The volume moments of an object (F_O, length unit): the sum over its primitive parts
/// (closed forms) and its meshes (each mesh's own surface, not its convex parts, whose hulls
/// overlap and exceed it). Parts and meshes that overlap count twice: `overlaps` names the
/// pairs whose bounding boxes intersect.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectSolid {
    /// The moments, or why there are none (a rounded part or mesh, a shape without them).
    pub moments: Result<VolumeMoments, String>,
    /// Pairs of pieces (part or mesh names) whose bounding boxes intersect.
    pub overlaps: Vec<(String, String)>,
}

/// One piece of an object's solid: its name, its moments (or why none), its bounding box.
type SolidPiece = (String, Result<VolumeMoments, String>, (Point3, Point3));

fn solid_of(pieces: Vec<SolidPiece>) -> ObjectSolid {
    let mut overlaps = Vec::new();
    for (i, a) in pieces.iter().enumerate() {
        for b in &pieces[i + 1..] {
            let (lo_a, hi_a) = a.2;
            let (lo_b, hi_b) = b.2;
            if (0..3).all(|k| lo_a[k] < hi_b[k] && lo_b[k] < hi_a[k]) {
                overlaps.push((a.0.clone(), b.0.clone()));
            }
        }
    }
    let moments = pieces
        .into_iter()
        .try_fold(VolumeMoments::zero(), |sum, (_, m, _)| Ok(sum.sum(&m?)));
    ObjectSolid { moments, overlaps }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectFile {
    schema: String,
    #[serde(default)]
    name: Option<String>,
    units: Units,
    #[serde(default)]
    part: Vec<PartFile>,
    #[serde(default)]
    mesh: Vec<MeshEntryFile>,
}

/// Where the parts of a file's meshes come from and go.
#[derive(Debug, Clone, Copy)]
pub struct MeshContext<'a> {
    /// The directory mesh file names are relative to.
    pub dir: &'a Path,
    /// The decomposition cache directory (`None`: no cache).
    pub cache_dir: Option<&'a Path>,
}

/// Builds an object from the parts and meshes read from `path`, lengths scaled by `k`, angles
/// by `a`. `prefix` names the lists in errors (`object` in a scene, empty in an object file).
pub fn build_object(
    path: &Path,
    parts: &[PartFile],
    meshes: &[MeshEntryFile],
    k: f64,
    a: f64,
    prefix: &str,
    ctx: MeshContext<'_>,
) -> Result<BuiltObject, FileError> {
    let key = |list: &str| {
        if prefix.is_empty() {
            list.to_string()
        } else {
            format!("{prefix}.{list}")
        }
    };
    if parts.is_empty() && meshes.is_empty() {
        let list = key("part");
        return Err(FileError::field(
            path,
            list,
            "an object needs at least one part or mesh",
        ));
    }
    let mut out = Vec::with_capacity(parts.len());
    let mut pieces = Vec::new();
    for (i, p) in parts.iter().enumerate() {
        let field = format!("{}[{i}] (`{}`)", key("part"), p.name);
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
        let moments = if part.rounding > 0.0 {
            Err(format!("part `{}` is rounded (no closed form)", p.name))
        } else {
            part.shape
                .volume_moments()
                .map(|m| m.transformed(&part.pose))
                .ok_or_else(|| format!("part `{}` has no volume moments", p.name))
        };
        let axis = |k: usize| Vector3::from_fn(|i, _| if i == k { 1.0 } else { 0.0 });
        let lo = Point3::from(Vector3::from_fn(|k, _| -part.support_function(&-axis(k))));
        let hi = Point3::from(Vector3::from_fn(|k, _| part.support_function(&axis(k))));
        pieces.push((format!("part `{}`", p.name), moments, (lo, hi)));
        out.push(part);
    }
    let mut stats = Vec::with_capacity(meshes.len());
    let mut warnings = Vec::new();
    let list = key("mesh");
    for (i, m) in meshes.iter().enumerate() {
        let field = format!("{list}[{i}] (`{}`)", m.name);
        let err = |sub: &str, msg: String| FileError::field(path, format!("{field}{sub}"), msg);
        if !(m.scale.is_finite() && m.scale > 0.0) {
            return Err(err(
                ".scale",
                format!("must be finite and > 0, got {}", m.scale),
            ));
        }
        let settings = m.decomposition.settings();
        settings
            .validate()
            .map_err(|e| err(".decomposition", e.to_string()))?;
        let (file, loaded) = match &m.memory {
            Some(mem) => {
                let file = PathBuf::from(&m.file);
                let (mesh, notes) = &**mem;
                let loaded = decompose_mesh(&file, mesh.scaled(m.scale * k), *notes, &settings)
                    .map_err(|e| err(".file", e.to_string()))?;
                (file, loaded)
            }
            None => {
                let file = ctx.dir.join(&m.file);
                if !file.is_file() {
                    return Err(err(
                        ".file",
                        format!("mesh file {} does not exist", file.display()),
                    ));
                }
                let loaded = load_decomposed(&file, m.scale * k, &settings, ctx.cache_dir)
                    .map_err(|e| err(".file", e.to_string()))?;
                (file, loaded)
            }
        };
        let pose = m.pose.to_isometry(k, a);
        out.extend(
            loaded
                .parts(&m.name, pose, m.rounding * k)
                .map_err(|e| err("", e.to_string()))?,
        );
        let n = loaded.notes;
        let shown = file.display();
        if n.dropped_degenerate > 0 {
            warnings.push(format!(
                "mesh `{}` ({shown}): dropped {} zero-area triangle(s)",
                m.name, n.dropped_degenerate
            ));
        }
        if n.flipped_for_consistency > 0 {
            warnings.push(format!(
                "mesh `{}` ({shown}): {} triangle(s) flipped to agree with their neighbours' orientation",
                m.name, n.flipped_for_consistency
            ));
        }
        if n.reversed_inward {
            warnings.push(format!(
                "mesh `{}` ({shown}): the normals pointed inward (negative volume); the mesh was flipped",
                m.name
            ));
        }
        warnings.extend(
            loaded
                .warnings
                .iter()
                .map(|w| format!("mesh `{}`: {w}", m.name)),
        );
        let moments = if m.rounding > 0.0 {
            Err(format!("mesh `{}` is rounded (no closed form)", m.name))
        } else {
            let mesh = &loaded.mesh;
            Ok(
                VolumeMoments::of_closed_surface(mesh.triangles.iter().map(|t| mesh.corners(t)))
                    .transformed(&pose),
            )
        };
        let (lo, hi) = loaded.mesh.bounds();
        let corners = (0..8).map(|c| {
            pose * Point3::new(
                if c & 1 == 0 { lo.x } else { hi.x },
                if c & 2 == 0 { lo.y } else { hi.y },
                if c & 4 == 0 { lo.z } else { hi.z },
            )
        });
        let box_lo = corners
            .clone()
            .fold(Point3::from([f64::INFINITY; 3]), |a, p| a.inf(&p));
        let box_hi = corners.fold(Point3::from([f64::NEG_INFINITY; 3]), |a, p| a.sup(&p));
        pieces.push((format!("mesh `{}`", m.name), moments, (box_lo, box_hi)));
        stats.push(loaded.stats(&m.name, file));
    }
    let object =
        Object::new(out).map_err(|e| FileError::field(path, key("part"), e.to_string()))?;
    Ok(BuiltObject {
        object,
        meshes: stats,
        warnings,
        solid: solid_of(pieces),
    })
}

/// The warning for a mesh whose size is far from the hand's (`reach`, same unit): at least
/// [`UNITS_HINT_RATIO`] times larger or smaller, with the likely unit mistake named.
pub fn units_hint(mesh: &MeshStats, reach: f64, scene_unit: LengthUnit) -> Option<String> {
    if !(reach > 0.0 && mesh.half_size > 0.0) {
        return None;
    }
    let ratio = mesh.half_size / reach;
    if ratio < UNITS_HINT_RATIO && ratio > 1.0 / UNITS_HINT_RATIO {
        return None;
    }
    let (other, factor) = match scene_unit {
        LengthUnit::Millimetre => ("m", 1000.0),
        LengthUnit::Metre => ("mm", 0.001),
    };
    let scene = scene_unit.symbol();
    let cause = if ratio >= UNITS_HINT_RATIO {
        // Too large: the file's numbers are in a smaller unit than the scene's.
        match scene_unit {
            LengthUnit::Metre => {
                format!("the mesh may be in mm while the scene is in m: set `scale = {factor}`")
            }
            LengthUnit::Millimetre => {
                "the mesh may be in a smaller unit than the scene's mm: set `scale`".to_string()
            }
        }
    } else {
        match scene_unit {
            LengthUnit::Millimetre => format!(
                "the mesh may be in {other} while the scene is in {scene}: set `scale = {factor}`"
            ),
            LengthUnit::Metre => {
                "the mesh may be in a larger unit than the scene's m: set `scale`".to_string()
            }
        }
    };
    Some(format!(
        "mesh `{}` ({}) is {} the hand's size (half-diagonal {:.4} {scene} vs hand reach {:.4} {scene}): {cause}",
        mesh.name,
        mesh.file.display(),
        if ratio >= 1.0 {
            format!("{ratio:.0}× larger than")
        } else {
            format!("{:.0}× smaller than", 1.0 / ratio)
        },
        mesh.half_size,
        reach,
    ))
}

/// A mesh at least this many times larger (or smaller) than the hand's reach draws the units
/// warning of [`units_hint`].
pub const UNITS_HINT_RATIO: f64 = 100.0;

/// Loads an object file, converting lengths to `length_unit`; its meshes are cached in
/// `cache_dir`.
pub fn load_object(
    path: &Path,
    length_unit: LengthUnit,
    cache_dir: Option<&Path>,
) -> Result<BuiltObject, FileError> {
    let text = read(path)?;
    let (file, doc) = parse_toml::<ObjectFile>(path, &text)?;
    if file.schema != OBJECT_SCHEMA {
        return Err(doc.locate(
            path,
            FileError::field(
                path,
                "schema",
                format!("expected \"{OBJECT_SCHEMA}\", found \"{}\"", file.schema),
            ),
        ));
    }
    let _ = file.name;
    build_object(
        path,
        &file.part,
        &file.mesh,
        file.units.length.to(length_unit),
        file.units.angle.radians(),
        "",
        MeshContext {
            dir: path.parent().unwrap_or(Path::new(".")),
            cache_dir,
        },
    )
    .map_err(|e| doc.locate(path, e))
}

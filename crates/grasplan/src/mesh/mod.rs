//! Triangle meshes as objects: loading (STL binary and ASCII, OBJ), validation, volume,
//! convex decomposition into [`ConvexPolytope`] parts, the volume error of a decomposition,
//! and a cache of decompositions.
//!
//! # From a mesh file to convex parts
//!
//! 1. [`TriMesh::parse`] reads the file (format from the extension: `.stl` or `.obj`),
//!    multiplies every coordinate by `scale` (the caller's length unit per mesh unit) and
//!    validates it ([`TriMesh::from_raw`]): vertices with identical coordinates are welded,
//!    zero-area triangles are dropped and counted, boundary edges (used by one triangle),
//!    non-manifold edges (used by more than two) and connected pieces are counted, the
//!    triangles are oriented consistently across every edge of two triangles, and a closed
//!    mesh (no boundary or non-manifold edge, no orientation conflict) of negative signed
//!    volume (normals inward) is flipped. What was repaired and what is wrong is in
//!    [`MeshNotes`]. Only an empty mesh, a non-finite coordinate, a bad index, all triangles
//!    degenerate or a closed mesh of zero volume are errors.
//! 2. [`decompose`] turns the mesh into convex parts: a convex closed mesh (every vertex on
//!    the inner side of every triangle's plane within [`CONVEX_RELATIVE_TOLERANCE`]), or a
//!    mesh that is not closed whose vertices are in convex position, is one part, the hull of
//!    its vertices; any other mesh goes through V-HACD (parry's port of Mamou's volumetric
//!    hierarchical approximate convex decomposition), with the [`DecompositionSettings`];
//!    V-HACD works on a triangle soup as well (its inside is what a flood fill of the voxels
//!    from outside does not reach). A mesh that gives no part with a volume (a flat sheet)
//!    is an error.
//! 3. [`volume_error`] measures how well the union of the parts matches the mesh (see
//!    [`VolumeError`] for the estimator); only for a closed mesh, whose inside it needs.
//! 4. [`load_decomposed`] does all three with a cache ([`cache`]): the parts are stored in a
//!    directory keyed by a hash of the mesh file's bytes, the scale and every setting, so a
//!    second load skips V-HACD.
//!
//! Lengths are in the caller's unit after `scale`; the mesh frame is the frame of the file's
//! coordinates (placing the mesh in an object is the caller's business).

pub mod cache;
mod decompose;
mod load;
pub mod procedural;
mod volume;

pub use decompose::{decompose, Decomposition, DecompositionSettings, CONVEX_RELATIVE_TOLERANCE};
pub use load::MeshFormat;
pub use volume::{volume_error, VolumeError};

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use thiserror::Error;

use crate::geometry::object::Part;
use crate::geometry::shapes::ConvexPolytope;
use crate::geometry::{GeometryError, Isometry3, Point3, Vector3};
use std::sync::Arc;

/// A triangle whose doubled area is at most this × (bounding-box diagonal)² is degenerate
/// (zero area) and dropped.
pub const DEGENERATE_RELATIVE_TOLERANCE: f64 = 1e-12;

/// A problem with a mesh file. Every variant names the file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshError {
    /// The file cannot be read, or its content is not a valid mesh of its format.
    #[error("{}: cannot read the mesh: {message}", path.display())]
    Read {
        /// The mesh file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The extension is not one of the supported formats.
    #[error("{}: unknown mesh format (extension `{extension}`): expected .stl or .obj", path.display())]
    UnknownFormat {
        /// The mesh file.
        path: PathBuf,
        /// The extension found.
        extension: String,
    },
    /// No triangles (or none left after dropping the degenerate ones).
    #[error("{}: the mesh is empty: {detail}", path.display())]
    Empty {
        /// The mesh file.
        path: PathBuf,
        /// Why (no triangle, or every triangle degenerate).
        detail: String,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("{}: vertex {vertex} has a non-finite coordinate {coords:?}", path.display())]
    NonFinite {
        /// The mesh file.
        path: PathBuf,
        /// Index of the vertex in the file.
        vertex: usize,
        /// Its coordinates (after scale).
        coords: [f64; 3],
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("{}: triangle {triangle} refers to vertex {index}, but there are {vertices} vertices", path.display())]
    IndexOutOfRange {
        /// The mesh file.
        path: PathBuf,
        /// The triangle.
        triangle: usize,
        /// The bad index.
        index: usize,
        /// The number of vertices.
        vertices: usize,
    },
    /// A closed mesh that encloses no volume (a flat, doubled surface).
    #[error("{}: the mesh encloses no volume (signed volume {volume:e})", path.display())]
    ZeroVolume {
        /// The mesh file.
        path: PathBuf,
        /// The signed volume found.
        volume: f64,
    },
    /// A decomposition setting is out of range.
    #[error("decomposition setting `{field}`: {message}")]
    Setting {
        /// The setting.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The convex parts could not be built (a degenerate hull).
    #[error("{}: convex decomposition failed: {message}", path.display())]
    Decomposition {
        /// The mesh file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// What validation repaired in a mesh, and what is wrong with it that no repair fixes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MeshNotes {
    /// Vertices of the file merged into another with identical coordinates.
    pub welded_vertices: usize,
    /// Zero-area triangles dropped.
    pub dropped_degenerate: usize,
    /// Triangles flipped to agree with their neighbours' orientation (across edges of two
    /// triangles).
    pub flipped_for_consistency: usize,
    /// Whether the whole mesh was flipped because its normals pointed inward (closed meshes
    /// only: an open one has no signed volume to tell).
    pub reversed_inward: bool,
    /// Edges used by a single triangle (a hole's rim): the mesh is not closed.
    pub boundary_edges: usize,
    /// Edges used by more than two triangles: the mesh is not manifold.
    pub non_manifold_edges: usize,
    /// Edges of two triangles whose orientations conflict after the repair (a Möbius-like
    /// surface, or pieces glued across non-manifold edges): the mesh cannot be oriented.
    pub orientation_conflicts: usize,
    /// Connected pieces (triangles joined through shared edges).
    pub components: usize,
}

impl MeshNotes {
    /// Whether the mesh bounds a solid: closed (no boundary edge), manifold and consistently
    /// oriented. Only then does it have an inside, a volume and a volume error.
    pub fn is_closed(&self) -> bool {
        self.boundary_edges == 0 && self.non_manifold_edges == 0 && self.orientation_conflicts == 0
    }

    /// What is wrong with a mesh that is not closed, e.g. "not closed: 3 boundary edges (used
    /// by one triangle)"; `None` for a closed mesh.
    pub fn defects(&self) -> Option<String> {
        let mut what = Vec::new();
        let s = |n: usize| if n == 1 { "" } else { "s" };
        if self.boundary_edges > 0 {
            what.push(format!(
                "not closed: {} boundary edge{} (used by one triangle)",
                self.boundary_edges,
                s(self.boundary_edges)
            ));
        }
        if self.non_manifold_edges > 0 {
            what.push(format!(
                "not manifold: {} edge{} used by more than two triangles",
                self.non_manifold_edges,
                s(self.non_manifold_edges)
            ));
        }
        if self.orientation_conflicts > 0 {
            what.push(format!(
                "not orientable: {} edge{} where the triangles' orientations conflict",
                self.orientation_conflicts,
                s(self.orientation_conflicts)
            ));
        }
        (!what.is_empty()).then(|| what.join("; "))
    }
}

/// A validated triangle mesh (caller's length unit): welded, without degenerate triangles,
/// oriented consistently where its edges allow. A closed one ([`MeshNotes::is_closed`]) is
/// oriented outward; an open, non-manifold or non-orientable one is a triangle soup whose
/// orientation means nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    /// The vertices, each used by at least one triangle.
    pub vertices: Vec<Point3>,
    /// The triangles as vertex indices, counter-clockwise seen from outside (for a closed
    /// mesh).
    pub triangles: Vec<[u32; 3]>,
}

fn coords(p: &Point3) -> [f64; 3] {
    [p.x, p.y, p.z]
}

impl TriMesh {
    /// Reads a mesh from the bytes of `path` (the format from its extension), every
    /// coordinate multiplied by `scale`, and validates it ([`TriMesh::from_raw`]).
    pub fn parse(path: &Path, bytes: &[u8], scale: f64) -> Result<(Self, MeshNotes), MeshError> {
        let format = MeshFormat::from_path(path)?;
        let (vertices, triangles) = load::read(path, bytes, format)?;
        let vertices: Vec<Point3> = vertices.into_iter().map(|p| p * scale).collect();
        Self::from_raw(path, vertices, triangles)
    }

    /// The mesh with every vertex × `scale` (the same triangles).
    pub fn scaled(&self, scale: f64) -> TriMesh {
        TriMesh {
            vertices: self.vertices.iter().map(|p| p * scale).collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// Reads and validates the mesh file `path` ([`TriMesh::parse`]).
    pub fn load(path: &Path, scale: f64) -> Result<(Self, MeshNotes), MeshError> {
        let bytes = read_bytes(path)?;
        Self::parse(path, &bytes, scale)
    }

    /// Validates a triangle soup (`path` names it in errors): welds vertices with identical
    /// coordinates, drops zero-area triangles ([`DEGENERATE_RELATIVE_TOLERANCE`]), counts
    /// boundary and non-manifold edges and connected pieces, orients the triangles
    /// consistently across every edge of two triangles (counting the edges where that
    /// conflicts) and, if the mesh is closed ([`MeshNotes::is_closed`]), outward (flipping all
    /// if the signed volume is negative; a closed mesh of zero volume is
    /// [`MeshError::ZeroVolume`]). A mesh that is not closed is kept, with its defects in the
    /// notes: only an empty mesh, a non-finite coordinate, a bad index or all triangles
    /// degenerate are errors here.
    pub fn from_raw(
        path: &Path,
        vertices: Vec<Point3>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<(Self, MeshNotes), MeshError> {
        let mut notes = MeshNotes::default();
        if triangles.is_empty() {
            return Err(MeshError::Empty {
                path: path.to_path_buf(),
                detail: "no triangles".into(),
            });
        }
        for (i, v) in vertices.iter().enumerate() {
            if !(v.x.is_finite() && v.y.is_finite() && v.z.is_finite()) {
                return Err(MeshError::NonFinite {
                    path: path.to_path_buf(),
                    vertex: i,
                    coords: coords(v),
                });
            }
        }
        for (t, tri) in triangles.iter().enumerate() {
            for &i in tri {
                if i as usize >= vertices.len() {
                    return Err(MeshError::IndexOutOfRange {
                        path: path.to_path_buf(),
                        triangle: t,
                        index: i as usize,
                        vertices: vertices.len(),
                    });
                }
            }
        }
        // Weld identical coordinates (0.0 and −0.0 are one point).
        let key = |p: &Point3| [p.x + 0.0, p.y + 0.0, p.z + 0.0].map(f64::to_bits);
        let mut first: HashMap<[u64; 3], u32> = HashMap::new();
        let mut remap = Vec::with_capacity(vertices.len());
        let mut welded: Vec<Point3> = Vec::new();
        for v in &vertices {
            let id = *first.entry(key(v)).or_insert_with(|| {
                welded.push(*v);
                (welded.len() - 1) as u32
            });
            remap.push(id);
        }
        notes.welded_vertices = vertices.len() - welded.len();
        let (lo, hi) = bounds(&welded);
        let diag = (hi - lo).norm();
        let area_tol = DEGENERATE_RELATIVE_TOLERANCE * diag * diag;
        let mut tris: Vec<[u32; 3]> = Vec::with_capacity(triangles.len());
        for t in &triangles {
            let t = t.map(|i| remap[i as usize]);
            let [a, b, c] = t.map(|i| welded[i as usize]);
            let doubled_area = (b - a).cross(&(c - a)).norm();
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || doubled_area <= area_tol {
                notes.dropped_degenerate += 1;
            } else {
                tris.push(t);
            }
        }
        if tris.is_empty() {
            return Err(MeshError::Empty {
                path: path.to_path_buf(),
                detail: format!("all {} triangles have zero area", triangles.len()),
            });
        }
        // Keep only used vertices, in order of first use.
        let mut new_id = vec![u32::MAX; welded.len()];
        let mut used = Vec::new();
        for t in &mut tris {
            for i in t.iter_mut() {
                if new_id[*i as usize] == u32::MAX {
                    new_id[*i as usize] = used.len() as u32;
                    used.push(welded[*i as usize]);
                }
                *i = new_id[*i as usize];
            }
        }
        let mut mesh = TriMesh {
            vertices: used,
            triangles: tris,
        };
        mesh.orient_consistently(&mut notes);
        if !notes.is_closed() {
            return Ok((mesh, notes));
        }
        let volume = mesh.volume();
        let (lo, hi) = mesh.bounds();
        let scale3 = (hi - lo).iter().fold(0.0_f64, |m, &x| m.max(x)).powi(3);
        if volume.abs() <= 1e-9 * scale3 {
            return Err(MeshError::ZeroVolume {
                path: path.to_path_buf(),
                volume,
            });
        }
        if volume < 0.0 {
            for t in &mut mesh.triangles {
                t.swap(1, 2);
            }
            notes.reversed_inward = true;
        }
        Ok((mesh, notes))
    }

    /// Counts boundary and non-manifold edges and connected pieces, then flips triangles
    /// (breadth-first from the first triangle of each piece, across edges of exactly two
    /// triangles) so that every such edge is traversed once in each direction, counting the
    /// edges where that conflicts. Fills those fields of `notes`.
    fn orient_consistently(&mut self, notes: &mut MeshNotes) {
        let mut edges: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
        for (ti, t) in self.triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                edges.entry((a.min(b), a.max(b))).or_default().push(ti);
            }
        }
        notes.boundary_edges = edges.values().filter(|t| t.len() == 1).count();
        notes.non_manifold_edges = edges.values().filter(|t| t.len() > 2).count();
        // Whether triangle t traverses a → b (as opposed to b → a).
        let forward =
            |t: &[u32; 3], a: u32, b: u32| (0..3).any(|k| t[k] == a && t[(k + 1) % 3] == b);
        let n = self.triangles.len();
        let mut state: Vec<Option<bool>> = vec![None; n]; // Some(flipped)
        let mut piece: Vec<bool> = vec![false; n];
        let mut flips = 0;
        let mut conflicts = std::collections::BTreeSet::new();
        let mut components = 0;
        let mut queue = std::collections::VecDeque::new();
        for seed in 0..n {
            if !piece[seed] {
                // A new connected piece (through any shared edge).
                components += 1;
                piece[seed] = true;
                queue.push_back(seed);
                while let Some(ti) = queue.pop_front() {
                    let t = self.triangles[ti];
                    for k in 0..3 {
                        let (a, b) = (t[k], t[(k + 1) % 3]);
                        for &nb in &edges[&(a.min(b), a.max(b))] {
                            if !piece[nb] {
                                piece[nb] = true;
                                queue.push_back(nb);
                            }
                        }
                    }
                }
            }
            if state[seed].is_some() {
                continue;
            }
            state[seed] = Some(false);
            queue.push_back(seed);
            while let Some(ti) = queue.pop_front() {
                let mut t = self.triangles[ti];
                if state[ti] == Some(true) {
                    t.swap(1, 2);
                }
                for k in 0..3 {
                    let (a, b) = (t[k], t[(k + 1) % 3]);
                    let key = (a.min(b), a.max(b));
                    let users = &edges[&key];
                    if users.len() != 2 {
                        continue; // a boundary or non-manifold edge orients nothing
                    }
                    let nb = if users[0] == ti { users[1] } else { users[0] };
                    // The neighbour must traverse b → a; as stored, does it go a → b?
                    let same_dir = forward(&self.triangles[nb], a, b);
                    match state[nb] {
                        None => {
                            state[nb] = Some(same_dir);
                            if same_dir {
                                flips += 1;
                            }
                            queue.push_back(nb);
                        }
                        Some(f) if f != same_dir => {
                            conflicts.insert(key);
                        }
                        Some(_) => {}
                    }
                }
            }
        }
        for (t, s) in self.triangles.iter_mut().zip(&state) {
            if *s == Some(true) {
                t.swap(1, 2);
            }
        }
        notes.flipped_for_consistency = flips;
        notes.orientation_conflicts = conflicts.len();
        notes.components = components;
    }

    /// The signed volume by the divergence theorem, Σ a·(b × c) / 6 over the triangles
    /// (positive for an outward-oriented closed mesh; caller's length unit cubed).
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t);
                a.coords.dot(&b.coords.cross(&c.coords))
            })
            .sum::<f64>()
            / 6.0
    }

    /// The three corners of a triangle.
    #[inline]
    pub fn corners(&self, t: &[u32; 3]) -> [Point3; 3] {
        t.map(|i| self.vertices[i as usize])
    }

    /// The axis-aligned bounding box (min corner, max corner).
    pub fn bounds(&self) -> (Point3, Point3) {
        bounds(&self.vertices)
    }

    /// The length of the bounding box diagonal.
    pub fn diagonal(&self) -> f64 {
        let (lo, hi) = self.bounds();
        (hi - lo).norm()
    }

    /// Whether the mesh bounds a solid as it stands: every edge used by two triangles, once
    /// in each direction, and a positive signed volume. [`TriMesh::from_raw`] gives such a
    /// mesh exactly when its notes say [`MeshNotes::is_closed`].
    pub fn is_closed_solid(&self) -> bool {
        let mut directed: HashMap<(u32, u32), i32> = HashMap::new();
        for t in &self.triangles {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let e = directed.entry((a.min(b), a.max(b))).or_insert(0);
                // +1 for a → b with a < b, +16 for the other direction.
                *e += if a < b { 1 } else { 16 };
            }
        }
        directed.values().all(|&c| c == 17) && self.volume() > 0.0
    }

    /// Whether every vertex lies on one side of every triangle's plane (either side, so the
    /// triangles' orientation does not matter), within `relative_tolerance` × the
    /// bounding-box diagonal: the vertices are in convex position and the triangles lie on
    /// their hull's surface.
    pub fn in_convex_position(&self, relative_tolerance: f64) -> bool {
        let tol = relative_tolerance * self.diagonal();
        self.triangle_planes().all(|(n, off)| {
            let (mut lo, mut hi) = (0.0_f64, 0.0_f64);
            for v in &self.vertices {
                let d = n.dot(&v.coords) - off;
                lo = lo.min(d);
                hi = hi.max(d);
                if lo < -tol && hi > tol {
                    return false;
                }
            }
            true
        })
    }

    /// Whether every vertex lies on the inner side of every triangle's plane, within
    /// `relative_tolerance` × the bounding-box diagonal.
    pub fn is_convex(&self, relative_tolerance: f64) -> bool {
        let tol = relative_tolerance * self.diagonal();
        self.triangle_planes()
            .all(|(n, off)| self.vertices.iter().all(|v| n.dot(&v.coords) - off <= tol))
    }

    /// The unit normal n and offset nᵀa of every triangle's plane (a, b, c its corners,
    /// n ∥ (b − a) × (c − a)); degenerate triangles, which have no plane, are skipped.
    fn triangle_planes(&self) -> impl Iterator<Item = (Vector3, f64)> + '_ {
        self.triangles.iter().filter_map(|t| {
            let [a, b, c] = self.corners(t);
            let n = (b - a).cross(&(c - a));
            let len = n.norm();
            (len != 0.0).then(|| {
                let n: Vector3 = n / len;
                (n, n.dot(&a.coords))
            })
        })
    }
}

impl TriMesh {
    /// Writes the mesh as Wavefront OBJ text (`v` and `f` lines, 1-based indices), every
    /// coordinate in the shortest form that reads back to the same `f64`.
    pub fn write_obj(&self, w: &mut impl std::io::Write, comment: &str) -> std::io::Result<()> {
        for line in comment.lines() {
            writeln!(w, "# {line}")?;
        }
        for v in &self.vertices {
            writeln!(w, "v {:e} {:e} {:e}", v.x, v.y, v.z)?;
        }
        for t in &self.triangles {
            writeln!(w, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
        }
        Ok(())
    }

    /// The triangles as STL facets (single precision, unit normals).
    fn stl_triangles(&self) -> Vec<stl_io::Triangle> {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t);
                let n = (b - a).cross(&(c - a)).normalize();
                let f = |p: Vector3| stl_io::Vector::new([p.x as f32, p.y as f32, p.z as f32]);
                stl_io::Triangle {
                    normal: f(n),
                    vertices: [f(a.coords), f(b.coords), f(c.coords)],
                }
            })
            .collect()
    }

    /// Writes the mesh as binary STL (coordinates rounded to single precision).
    pub fn write_stl_binary(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
        let tris = self.stl_triangles();
        stl_io::write_stl(w, tris.iter())
    }

    /// Writes the mesh as ASCII STL (coordinates rounded to single precision, printed so they
    /// read back to the same single-precision values).
    pub fn write_stl_ascii(&self, w: &mut impl std::io::Write, name: &str) -> std::io::Result<()> {
        writeln!(w, "solid {name}")?;
        for t in self.stl_triangles() {
            let n = t.normal;
            writeln!(w, "  facet normal {:e} {:e} {:e}", n[0], n[1], n[2])?;
            writeln!(w, "    outer loop")?;
            for p in t.vertices {
                writeln!(w, "      vertex {:e} {:e} {:e}", p[0], p[1], p[2])?;
            }
            writeln!(w, "    endloop")?;
            writeln!(w, "  endfacet")?;
        }
        writeln!(w, "endsolid {name}")
    }
}

pub(crate) fn bounds(points: &[Point3]) -> (Point3, Point3) {
    let mut lo = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut hi = Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// Reads a file's bytes, with a [`MeshError::Read`] naming it.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, MeshError> {
    std::fs::read(path).map_err(|e| MeshError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Where a decomposition came from.
#[derive(Debug, Clone, PartialEq)]
pub enum CacheOutcome {
    /// Read from this cache file.
    Hit(PathBuf),
    /// Computed, and written to this cache file.
    Written(PathBuf),
    /// Computed; no cache was asked for, or it could not be written (see the warnings).
    NotCached,
}

/// A mesh, its convex parts and what it took to get them.
#[derive(Debug, Clone)]
pub struct DecomposedMesh {
    /// The validated mesh.
    pub mesh: TriMesh,
    /// What validation repaired.
    pub notes: MeshNotes,
    /// The parts (and whether the mesh was convex).
    pub decomposition: Decomposition,
    /// How well the union of the parts matches the mesh; `None` for a mesh that is not
    /// closed ([`MeshNotes::is_closed`]): the estimate compares the parts with the mesh's
    /// inside, which an open surface or a soup does not have (a warning says so).
    pub volume_error: Option<VolumeError>,
    /// Wall-clock seconds spent getting the parts in this load: V-HACD, hulls and volume
    /// error when computed, reading the cache file on a hit.
    pub decomposition_s: f64,
    /// Where the parts came from.
    pub cache: CacheOutcome,
    /// Non-fatal problems, for the caller to show: what is wrong with a mesh that is not
    /// closed and how it was decomposed, several components, a corrupt or unwritable cache.
    pub warnings: Vec<String>,
}

/// The warnings of a mesh's defects ([`MeshNotes::defects`], several components), with how
/// it was decomposed (`convex`: its vertices' hull).
fn defect_warnings(notes: &MeshNotes, convex: bool) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(what) = notes.defects() {
        out.push(format!(
            "{what}; decomposed as a triangle soup ({}); no volume error (the mesh has no inside \
             to compare the parts with)",
            if convex {
                "its vertices are in convex position: one part, their hull"
            } else {
                "V-HACD: inside is what a flood fill of the voxels from outside does not reach"
            }
        ));
    }
    if notes.components > 1 {
        out.push(format!(
            "{} separate components (triangles joined by no edge); decomposed together, the \
             parts cover their union",
            notes.components
        ));
    }
    out
}

/// Loads the mesh file `path` (coordinates × `scale`) and its convex parts, from the cache
/// in `cache_dir` when a matching entry exists (see [`cache`]), else by [`decompose`] and
/// [`volume_error`], then stores them there. A corrupt or mismatched cache entry is
/// recomputed and an unwritable cache directory skipped, each with a warning; neither is an
/// error.
pub fn load_decomposed(
    path: &Path,
    scale: f64,
    settings: &DecompositionSettings,
    cache_dir: Option<&Path>,
) -> Result<DecomposedMesh, MeshError> {
    settings.validate()?;
    let bytes = read_bytes(path)?;
    let (mesh, notes) = TriMesh::parse(path, &bytes, scale)?;
    let mut warnings = Vec::new();
    let key = cache::key(&bytes, scale, settings);
    let entry = cache_dir.map(|d| cache::entry_path(d, path, &key));
    if let Some(file) = &entry {
        let start = Instant::now();
        match cache::read(file, &key) {
            Ok(Some(hit)) => {
                let parts = hit
                    .parts
                    .iter()
                    .map(|pts| ConvexPolytope::from_points(pts))
                    .collect::<Result<Vec<_>, _>>();
                match parts {
                    Ok(parts) => {
                        warnings.extend(defect_warnings(&notes, hit.convex));
                        return Ok(DecomposedMesh {
                            mesh,
                            notes,
                            decomposition: Decomposition {
                                parts,
                                part_points: hit.parts,
                                convex: hit.convex,
                            },
                            volume_error: hit.volume_error,
                            decomposition_s: start.elapsed().as_secs_f64(),
                            cache: CacheOutcome::Hit(file.clone()),
                            warnings,
                        });
                    }
                    Err(e) => warnings.push(format!(
                        "cache file {} holds a degenerate part ({e}); recomputing",
                        file.display()
                    )),
                }
            }
            Ok(None) => {}
            Err(msg) => warnings.push(format!(
                "cache file {} is unusable ({msg}); recomputing",
                file.display()
            )),
        }
    }
    let mut out = decompose_mesh(path, mesh, notes, settings)?;
    warnings.append(&mut out.warnings);
    out.warnings = warnings;
    if let Some(file) = entry {
        let stored = cache::Entry {
            parts: out.decomposition.part_points.clone(),
            convex: out.decomposition.convex,
            volume_error: out.volume_error,
        };
        match cache::write(&file, &key, &stored) {
            Ok(()) => out.cache = CacheOutcome::Written(file),
            Err(e) => out.warnings.push(format!(
                "cannot write the decomposition cache {}: {e} (the next run decomposes again)",
                file.display()
            )),
        }
    }
    Ok(out)
}

/// The convex parts of a validated mesh (`path` names it in errors and warnings: a file, or
/// a label for a mesh built in code), by [`decompose`] and [`volume_error`], without a
/// cache: what [`load_decomposed`] computes on a cache miss.
///
/// A problem whose object is a mesh built in code (an L-shaped block, two convex parts),
/// planned without a file:
///
/// ```
/// use grasplan::geometry::{Isometry3, Object};
/// use grasplan::hand::{placement::{Directions, Grid, Patch, PlacementSet}, HandModel};
/// use grasplan::mesh::{decompose_mesh, procedural, DecompositionSettings, TriMesh};
/// use grasplan::plan::Planner;
/// use grasplan::problem::Problem;
/// use grasplan::task::Task;
/// use grasplan::units::LengthUnit;
/// use std::path::{Path, PathBuf};
///
/// let raw = procedural::l_block(40.0, 20.0, 20.0)?;
/// let (mesh, notes) = TriMesh::from_raw(Path::new("<code>"), raw.vertices, raw.triangles)?;
/// let block = decompose_mesh(Path::new("<code>"), mesh, notes, &DecompositionSettings::default())?;
/// assert!(block.decomposition.parts.len() >= 2);
/// let object = Object::new(block.parts("block", Isometry3::identity(), 0.0)?)?;
/// let around = PlacementSet {
///     name: "around".into(),
///     patch: Patch::Approach { center: None, directions: Directions::Fibonacci { count: 60 } },
///     theta: Grid::Values(vec![0.0, 0.5, 1.0]),
/// };
/// let mut problem = Problem::new("block", LengthUnit::Millimetre, object, HandModel::paper_hand())
///     .with_placements(around)
///     .with_task(Task::from_box("shake", [-0.5; 6], [0.5; 6])?);
/// problem.feasible.coupling_tolerance = 0.1;
/// problem.meshes.push(block.stats("block", PathBuf::from("<code>")));
/// let plan = Planner::default().plan(&problem)?;
/// assert!(!plan.result.search.grasps.is_empty());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// As [`decompose`].
pub fn decompose_mesh(
    path: &Path,
    mesh: TriMesh,
    notes: MeshNotes,
    settings: &DecompositionSettings,
) -> Result<DecomposedMesh, MeshError> {
    settings.validate()?;
    let start = Instant::now();
    let decomposition = decompose(path, &mesh, settings)?;
    let error = notes
        .is_closed()
        .then(|| volume_error(&mesh, &decomposition.parts, settings.volume_grid));
    let warnings = defect_warnings(&notes, decomposition.convex);
    Ok(DecomposedMesh {
        mesh,
        notes,
        decomposition,
        volume_error: error,
        decomposition_s: start.elapsed().as_secs_f64(),
        cache: CacheOutcome::NotCached,
        warnings,
    })
}

impl DecomposedMesh {
    /// The convex parts as the object's parts: `NAME#0`, `NAME#1`, ..., each at `pose`
    /// (`object_from_mesh`) with the spherical extension `rounding`.
    ///
    /// # Errors
    /// A pose or rounding that [`Part::new`] rejects.
    pub fn parts(
        &self,
        name: &str,
        pose: Isometry3,
        rounding: f64,
    ) -> Result<Vec<Part>, GeometryError> {
        self.decomposition
            .parts
            .iter()
            .enumerate()
            .map(|(j, poly)| {
                Part::new(
                    format!("{name}#{j}"),
                    Arc::new(poly.clone()),
                    pose,
                    rounding,
                )
            })
            .collect()
    }

    /// What this mesh gave, for a problem's [`crate::problem::Problem::meshes`], the summary
    /// and the report: named `name`, from `file` (a path, or a label for a mesh built in
    /// code).
    pub fn stats(&self, name: &str, file: PathBuf) -> MeshStats {
        let (lo, hi) = self.mesh.bounds();
        MeshStats {
            name: name.to_string(),
            file,
            vertices: self.mesh.vertices.len(),
            triangles: self.mesh.triangles.len(),
            convex: self.decomposition.convex,
            parts: self.decomposition.parts.len(),
            volume: self.volume_error.map(|e| e.mesh_volume),
            volume_error: self.volume_error,
            decomposition_s: self.decomposition_s,
            cached: matches!(self.cache, CacheOutcome::Hit(_)),
            half_size: 0.5 * (hi - lo).norm(),
        }
    }
}

/// What loading one mesh of an object gave (for the summary and the report).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshStats {
    /// The entry's name.
    pub name: String,
    /// The mesh's source: its file (or, for a mesh built in code, the path its maker gives).
    pub file: PathBuf,
    /// Vertices after welding.
    pub vertices: usize,
    /// Triangles after dropping the degenerate ones.
    pub triangles: usize,
    /// Whether the mesh was convex (one part, no V-HACD).
    pub convex: bool,
    /// Number of convex parts.
    pub parts: usize,
    /// The mesh's volume (length unit³, after scale); `None` if the mesh is not closed.
    pub volume: Option<f64>,
    /// The decomposition's volume error (see [`VolumeError`]); `None` if the
    /// mesh is not closed (it has no inside to compare with).
    pub volume_error: Option<VolumeError>,
    /// Seconds spent on the parts in this load (decomposition, or reading the cache).
    pub decomposition_s: f64,
    /// Whether the parts came from the cache.
    pub cached: bool,
    /// The half-diagonal of the mesh's bounding box (length unit), its size for the units
    /// check.
    pub half_size: f64,
}

//! Convex decomposition of a mesh: one hull for a convex mesh, V-HACD otherwise.

use std::path::Path;

use parry3d_f64::math::Vector as PVector;
use parry3d_f64::transformation::vhacd::{VHACDParameters, VHACD};

use super::{MeshError, TriMesh};
use crate::geometry::shapes::ConvexPolytope;
use crate::geometry::{Point3, Vector3};

/// A mesh is convex when every vertex is on the inner side of every triangle's plane within
/// this × its bounding-box diagonal (allows for rounding in the file's coordinates, e.g.
/// STL's single precision).
pub const CONVEX_RELATIVE_TOLERANCE: f64 = 1e-6;

/// A mesh whose hull's volume exceeds its own by more than this fraction is taken as not
/// convex without the plane test of [`TriMesh::is_convex`].
const CONVEX_VOLUME_MARGIN: f64 = 1e-3;

/// Settings of the convex decomposition. Every one enters the cache key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecompositionSettings {
    /// V-HACD's voxel resolution: voxels along the longest side of the bounding box
    /// (8..=512; default 64). Finer follows thin walls and handles better, slower.
    pub resolution: u32,
    /// V-HACD's allowed concavity: a part is cut further while the volume between it and its
    /// hull exceeds this fraction of the mesh's volume (0..=1; default 0.01).
    pub concavity: f64,
    /// The most parts V-HACD may return (≥ 1; default 32).
    pub max_parts: u32,
    /// The most vertices a V-HACD part's hull keeps (≥ 4; default 64; the one part of a
    /// convex mesh keeps all its vertices); larger hulls are reduced by
    /// keeping, one at a time, the vertex farthest outside the hull of those kept (the
    /// reduced hull lies inside the full one, and [`super::VolumeError`] counts the loss).
    pub max_hull_vertices: usize,
    /// Columns per side of the grid of the volume-error estimate (16..=2048; default 128);
    /// see [`super::VolumeError`].
    pub volume_grid: u32,
}

impl Default for DecompositionSettings {
    fn default() -> Self {
        DecompositionSettings {
            resolution: 64,
            concavity: 0.01,
            max_parts: 32,
            max_hull_vertices: 64,
            volume_grid: 128,
        }
    }
}

impl DecompositionSettings {
    /// Checks every setting's range.
    pub fn validate(&self) -> Result<(), MeshError> {
        let bad = |field, message: String| Err(MeshError::Setting { field, message });
        if !(8..=512).contains(&self.resolution) {
            return bad(
                "resolution",
                format!("must be in 8..=512, got {}", self.resolution),
            );
        }
        if !(self.concavity.is_finite() && (0.0..=1.0).contains(&self.concavity)) {
            return bad(
                "concavity",
                format!("must be in [0, 1], got {}", self.concavity),
            );
        }
        if self.max_parts == 0 {
            return bad("max_parts", "must be ≥ 1".into());
        }
        if self.max_hull_vertices < 4 {
            return bad(
                "max_hull_vertices",
                format!("must be ≥ 4, got {}", self.max_hull_vertices),
            );
        }
        if !(16..=2048).contains(&self.volume_grid) {
            return bad(
                "volume_grid",
                format!("must be in 16..=2048, got {}", self.volume_grid),
            );
        }
        Ok(())
    }
}

/// The convex parts of a mesh (in the mesh's frame and unit).
#[derive(Debug, Clone)]
pub struct Decomposition {
    /// The parts.
    pub parts: Vec<ConvexPolytope>,
    /// For each part, the exact point list it was built from with
    /// [`ConvexPolytope::from_points`] (the cache stores these).
    pub part_points: Vec<Vec<Point3>>,
    /// Whether the mesh was convex (then `parts` is its hull alone and V-HACD did not run).
    pub convex: bool,
}

/// Decomposes `mesh` (`path` names it in errors) into convex parts.
///
/// A mesh that does not bound a solid ([`TriMesh::is_closed_solid`] false: holes,
/// non-manifold or conflicting edges, a triangle soup) is decomposed as a soup: if its
/// vertices are in convex position (every vertex on one side of every triangle's plane,
/// whichever way the triangle faces, within [`CONVEX_RELATIVE_TOLERANCE`]) the one part is
/// their hull; otherwise V-HACD runs on the triangles as they are. V-HACD needs no
/// orientation: it marks the voxels the triangles cross, then fills from outside every voxel
/// reachable without crossing one; what the fill does not reach is inside. A hole wider than
/// a voxel lets the fill in, so such a mesh gives parts that hug its surface (about a voxel
/// thick) rather than its enclosed volume.
///
/// A convex closed mesh ([`TriMesh::is_convex`] with [`CONVEX_RELATIVE_TOLERANCE`]) gives one part,
/// the hull of its vertices. Otherwise V-HACD runs with the `settings`, and each part is the
/// hull of the mesh's surface pieces inside that part's voxels (parry's "exact" hulls),
/// falling back to the hull of the part's voxels when those pieces are flat (a part with
/// neither is left out). Each part's hull vertices are found by parry's hull (reduced to
/// `max_hull_vertices`), then built into a [`ConvexPolytope`] and checked: every hull vertex
/// inside every face plane, and the face polygons enclosing the hull's volume (an ordering of
/// the points that fails is replaced by another). [`Decomposition::part_points`] keeps the exact input of each
/// part, so the part rebuilt from it (the cache) is bit-identical.
pub fn decompose(
    path: &Path,
    mesh: &TriMesh,
    settings: &DecompositionSettings,
) -> Result<Decomposition, MeshError> {
    settings.validate()?;
    let fail = |message: String| MeshError::Decomposition {
        path: path.to_path_buf(),
        message,
    };
    let to_pv = |p: &Point3| PVector::new(p.x, p.y, p.z);
    // A quick reject before the O(vertices × triangles) plane test: a mesh whose hull has
    // clearly more volume than the mesh is not convex (a mesh passing the plane test differs
    // from its hull by about its area × the tolerance, far below this margin).
    let all: Vec<PVector> = mesh.vertices.iter().map(to_pv).collect();
    let convex = if mesh.is_closed_solid() {
        let clearly_concave = hull_vertices(&all).is_some_and(|(_, hull_volume)| {
            hull_volume > (1.0 + CONVEX_VOLUME_MARGIN) * mesh.volume()
        });
        !clearly_concave && mesh.is_convex(CONVEX_RELATIVE_TOLERANCE)
    } else {
        mesh.in_convex_position(CONVEX_RELATIVE_TOLERANCE)
    };
    if convex {
        let pts: Vec<PVector> = mesh.vertices.iter().map(to_pv).collect();
        // The mesh's own hull, never reduced: it is the mesh.
        let (part, input) = build_part(&pts, usize::MAX)
            .ok_or_else(|| fail("the hull of the convex mesh is degenerate".into()))?;
        return Ok(Decomposition {
            parts: vec![part],
            part_points: vec![input],
            convex: true,
        });
    }
    let points: Vec<PVector> = mesh.vertices.iter().map(to_pv).collect();
    let params = VHACDParameters {
        resolution: settings.resolution,
        concavity: settings.concavity,
        max_convex_hulls: settings.max_parts,
        ..VHACDParameters::default()
    };
    let vhacd = VHACD::decompose(&params, &points, &mesh.triangles, true);
    let exact = vhacd.compute_exact_convex_hulls(&points, &mesh.triangles);
    let voxel = vhacd.compute_convex_hulls(1);
    let mut parts = Vec::with_capacity(exact.len());
    let mut part_points = Vec::with_capacity(exact.len());
    for (i, (hull, _)) in exact.iter().enumerate() {
        let built = build_part(hull, settings.max_hull_vertices).or_else(|| {
            voxel
                .get(i)
                .and_then(|h| build_part(&h.0, settings.max_hull_vertices))
        });
        // Otherwise V-HACD's part holds no volume (no surface piece, flat voxels): it is
        // left out, and the volume error counts whatever it would have covered.
        if let Some((part, input)) = built {
            parts.push(part);
            part_points.push(input);
        }
    }
    if parts.is_empty() {
        return Err(fail("V-HACD returned no part with a volume".into()));
    }
    Ok(Decomposition {
        parts,
        part_points,
        convex: false,
    })
}

/// Relative tolerance (× the hull's bounding-box diagonal) of the [`consistent`] check.
const CONSISTENCY_RELATIVE_TOLERANCE: f64 = 1e-8;

/// The [`consistent`] check's volume tolerance, as a fraction of the hull's volume, on top of
/// the diagonal-based one: faces that are flat only to single precision (a tessellated face
/// of a binary STL) enclose a volume that differs from parry's by about 1e-7 of it, while a
/// wrongly built hull differs by percents.
const CONSISTENCY_VOLUME_FRACTION: f64 = 1e-6;

/// The hull of `points` as a checked polytope and the exact point list it was built from.
/// `None` if the points span no volume.
fn build_part(points: &[PVector], max_vertices: usize) -> Option<(ConvexPolytope, Vec<Point3>)> {
    let (hull, volume) = hull_vertices(points)?;
    let (hull, volume) = if hull.len() > max_vertices {
        let reduced = reduce_hull(&hull, max_vertices);
        let pv: Vec<PVector> = reduced
            .iter()
            .map(|p| PVector::new(p.x, p.y, p.z))
            .collect();
        hull_vertices(&pv)?
    } else {
        (hull, volume)
    };
    // The polytope's own hull is tried on a few orderings of the same points, and the first
    // that passes the check is kept (a guard against a hull built wrongly from nearly
    // coplanar points).
    let mut orders = vec![hull.clone()];
    let mut rev = hull.clone();
    rev.reverse();
    orders.push(rev);
    let mut sorted = hull.clone();
    sorted.sort_by(|a, b| {
        a.x.total_cmp(&b.x)
            .then(a.y.total_cmp(&b.y))
            .then(a.z.total_cmp(&b.z))
    });
    orders.push(sorted);
    let half = hull.len() / 2;
    orders.push(hull[half..].iter().chain(&hull[..half]).copied().collect());
    orders.into_iter().find_map(|input| {
        let part = ConvexPolytope::from_points(&input).ok()?;
        consistent(&part, &input, volume).then_some((part, input))
    })
}

/// The vertices of the hull of `points` (parry's hull, unused points dropped) and its volume.
fn hull_vertices(points: &[PVector]) -> Option<(Vec<Point3>, f64)> {
    if points.len() < 4 {
        return None;
    }
    let (v, t) = parry3d_f64::transformation::try_convex_hull(points).ok()?;
    if t.len() < 4 {
        return None;
    }
    let mut used = vec![false; v.len()];
    for tri in &t {
        for &i in tri {
            used[i as usize] = true;
        }
    }
    let volume = t
        .iter()
        .map(|tri| {
            let [a, b, c] = tri.map(|i| v[i as usize]);
            a.dot(b.cross(c))
        })
        .sum::<f64>()
        / 6.0;
    let pts: Vec<Point3> = v
        .iter()
        .zip(&used)
        .filter(|(_, &u)| u)
        .map(|(p, _)| Point3::new(p.x, p.y, p.z))
        .collect();
    (volume.abs() > 0.0).then_some((pts, volume.abs()))
}

/// Whether a polytope agrees with the hull of `points` of volume `volume`: every point on
/// the inner side of every face plane, and the face polygons enclosing `volume`, both within
/// [`CONSISTENCY_RELATIVE_TOLERANCE`].
pub(crate) fn consistent(part: &ConvexPolytope, points: &[Point3], volume: f64) -> bool {
    let (lo, hi) = super::bounds(points);
    let diag = (hi - lo).norm();
    let tol = CONSISTENCY_RELATIVE_TOLERANCE * diag;
    let inside = points.iter().all(|p| {
        part.faces()
            .iter()
            .all(|f| f.normal.dot(&p.coords) - f.offset <= tol)
    });
    inside
        && (polytope_volume(part) - volume).abs()
            <= CONSISTENCY_RELATIVE_TOLERANCE * diag.powi(3) + CONSISTENCY_VOLUME_FRACTION * volume
}

/// The volume enclosed by a polytope's face polygons.
pub(crate) fn polytope_volume(p: &ConvexPolytope) -> f64 {
    let c = p.vertices()[0];
    (0..p.faces().len())
        .map(|f| {
            let fv = p.face_vertices(f);
            (1..fv.len().saturating_sub(1))
                .map(|k| {
                    let (a, b, d) = (
                        p.vertices()[fv[0]] - c,
                        p.vertices()[fv[k]] - c,
                        p.vertices()[fv[k + 1]] - c,
                    );
                    a.dot(&b.cross(&d))
                })
                .sum::<f64>()
        })
        .sum::<f64>()
        / 6.0
}

/// Reduces a hull's vertex set to at most `max` vertices: the extreme points along ±x, ±y,
/// ±z first, then repeatedly the vertex farthest outside the hull of those kept.
fn reduce_hull(vertices: &[Point3], max: usize) -> Vec<Point3> {
    let mut keep: Vec<usize> = Vec::new();
    for k in 0..3 {
        for sign in [1.0, -1.0] {
            let best = (0..vertices.len())
                .max_by(|&a, &b| (sign * vertices[a][k]).total_cmp(&(sign * vertices[b][k])))
                .unwrap_or(0);
            if !keep.contains(&best) {
                keep.push(best);
            }
        }
    }
    while keep.len() < max {
        let pv: Vec<PVector> = keep
            .iter()
            .map(|&i| PVector::new(vertices[i].x, vertices[i].y, vertices[i].z))
            .collect();
        // The planes of the kept hull; while it is flat, the distance to the kept points.
        let planes: Vec<(Vector3, f64)> = match parry3d_f64::transformation::try_convex_hull(&pv) {
            Ok((v, t)) if keep.len() >= 4 => t
                .iter()
                .filter_map(|tri| {
                    let [a, b, c] = tri.map(|i| {
                        let q = v[i as usize];
                        Vector3::new(q.x, q.y, q.z)
                    });
                    let n = (b - a).cross(&(c - a));
                    let len = n.norm();
                    (len > 0.0).then(|| (n / len, (n / len).dot(&a)))
                })
                .collect(),
            _ => Vec::new(),
        };
        let outside = |p: &Point3| {
            if planes.is_empty() {
                keep.iter()
                    .map(|&i| (vertices[i] - p).norm())
                    .fold(f64::INFINITY, f64::min)
            } else {
                planes
                    .iter()
                    .map(|(n, off)| n.dot(&p.coords) - off)
                    .fold(f64::NEG_INFINITY, f64::max)
            }
        };
        let next = (0..vertices.len())
            .filter(|i| !keep.contains(i))
            .map(|i| (i, outside(&vertices[i])))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((next, d)) = next else { break };
        if d <= 0.0 {
            break;
        }
        keep.push(next);
    }
    keep.iter().map(|&i| vertices[i]).collect()
}

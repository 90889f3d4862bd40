//! Convex polytopes given as the convex hull of a point set.
//!
//! The hull is computed once, when the shape is built, by an incremental (beneath–beyond)
//! algorithm: start from a tetrahedron of well-separated points, add the remaining points one
//! by one, replacing the faces a point sees by a cone to the horizon. Coplanar triangles are
//! then merged into polygonal faces, so a box built from its 8 corners has 6 square faces.

use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

use super::check_finite;
use crate::geometry::{
    ConvexShape, GeometryError, Point3, PointProjection, SupportMap, UnitVector3, Vector3,
};
use crate::mass::VolumeMoments;

/// Hull tolerance, relative to the diagonal of the points' bounding box: a point closer than
/// this to a face plane is taken to lie on it (not beyond it), and a point set whose hull is
/// thinner than this in some direction is degenerate.
pub const HULL_RELATIVE_TOLERANCE: f64 = 1e-9;

/// A built hull is accepted only if no input point lies beyond one of its faces by more than
/// this many hull tolerances.
pub const HULL_CHECK_FACTOR: f64 = 10.0;

/// One face of a [`ConvexPolytope`]: the polygon of its vertices in the plane
/// `normalᵀx = offset`; the polytope lies on the side `normalᵀx ≤ offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct PolytopeFace {
    /// The outward unit normal.
    pub normal: UnitVector3,
    /// The plane offset (caller's length unit): `normalᵀx = offset` on the face.
    pub offset: f64,
    start: usize,
    len: usize,
}

/// The convex hull of a finite point set with a non-empty interior (caller's length unit).
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPolytope {
    vertices: Vec<Point3>,
    faces: Vec<PolytopeFace>,
    /// Vertex indices of every face, counter-clockwise seen from outside, face after face.
    face_vertices: Vec<usize>,
    /// For the face-vertex slot k of a face, the edge from that vertex to the next one (the
    /// query's hot data, stored contiguously).
    edge_slots: Vec<EdgeSlot>,
    edges: Vec<[usize; 2]>,
    bounding_radius: f64,
    /// The query's adjacency and lookup data (see [`Adjacency`]).
    adjacency: Adjacency,
}

/// Hulls with at most this many faces answer point queries by scanning every face plane
/// (then the descent, outside), which is faster than the start-face search for them.
const DIRECT_SCAN_FACES: usize = 32;

/// Sub-bins per cube face side of the cube map of directions (start vertices, clusters).
const START_BINS: usize = 4;

/// Cells of the cube map, and clusters of face planes.
const CLUSTERS: usize = 6 * START_BINS * START_BINS;

/// An endpoint parameter of an edge within this of 0 or 1 counts as the corner: the descent
/// then also tries every face around that corner (trying more faces never loses exactness).
const CORNER_PARAMETER_TOLERANCE: f64 = 1e-12;

/// A face plane's bound may be off by rounding; a cluster is skipped only when its bound is
/// below the best plane distance found by more than this, relative to the hull's size.
const CLUSTER_BOUND_MARGIN: f64 = 1e-12;

/// What the point query needs besides the faces: the face planes grouped into clusters of
/// similar normals (the cube-map cell of the normal) with a bound per cluster, the face across
/// every edge slot, the faces around every vertex and the vertex neighbours (compressed rows),
/// an interior point, and the start vertex for each cell of a cube map of directions.
#[derive(Debug, Clone, PartialEq)]
struct Adjacency {
    /// Face plane normals' x, y, z and offsets relative to `interior` (all > 0), cluster
    /// after cluster; `plane_face` maps them back to face indices.
    plane_x: Vec<f64>,
    plane_y: Vec<f64>,
    plane_z: Vec<f64>,
    plane_offset: Vec<f64>,
    plane_face: Vec<u32>,
    /// Planes of cluster k: `cluster_start[k]..cluster_start[k + 1]`.
    cluster_start: Vec<u32>,
    /// Per cluster: the unit mean normal a, the cosine and sine of the largest angle α
    /// between a and a member normal, and the smallest offset, so that every plane distance
    /// of the cluster is at most ‖q‖ cos(max(0, ∠(a, q) − α)) − offset (q relative to
    /// `interior`).
    cluster_x: Vec<f64>,
    cluster_y: Vec<f64>,
    cluster_z: Vec<f64>,
    cluster_cos: Vec<f64>,
    cluster_sin: Vec<f64>,
    cluster_min_offset: Vec<f64>,
    /// The plane of face f in the cluster layout (to evaluate single faces).
    face_plane: Vec<u32>,
    /// For each edge slot (indexed as `edge_slots`), the face on the other side of the edge.
    across: Vec<u32>,
    /// Faces around vertex v: `vertex_faces[vertex_faces_start[v]..vertex_faces_start[v + 1]]`.
    vertex_faces_start: Vec<u32>,
    vertex_faces: Vec<u32>,
    /// Neighbours of vertex v along hull edges, in the same compressed layout.
    vertex_neighbours_start: Vec<u32>,
    vertex_neighbours: Vec<u32>,
    /// The vertex centroid, an interior point.
    interior: Point3,
    /// The support vertex of the centre direction of each cube-map cell (6 × bins × bins).
    start_vertex: Vec<u32>,
    /// The hull's size (bounding radius about `interior`), for [`CLUSTER_BOUND_MARGIN`].
    size: f64,
}

/// Where the closest point of a face polygon lies.
#[derive(Debug, Clone, Copy, PartialEq)]
enum FaceFeature {
    /// Inside the polygon: the projection on the plane.
    Interior,
    /// Inside edge slot `slot`.
    Edge(usize),
    /// At (or within [`CORNER_PARAMETER_TOLERANCE`] of) vertex `v`.
    Corner(usize),
}

/// Hulls of more vertices than this find support points by a hill climb on their vertex
/// graph rather than a scan of every vertex.
const HILL_CLIMB_MIN_VERTICES: usize = 32;

/// The cube-map cell of a non-zero direction.
#[inline]
fn cube_cell(d: &Vector3) -> usize {
    let (ax, ay, az) = (d.x.abs(), d.y.abs(), d.z.abs());
    let (face, m, a, b) = if ax >= ay && ax >= az {
        (usize::from(d.x < 0.0), ax, d.y, d.z)
    } else if ay >= az {
        (2 + usize::from(d.y < 0.0), ay, d.x, d.z)
    } else {
        (4 + usize::from(d.z < 0.0), az, d.x, d.y)
    };
    if m <= 0.0 || m.is_nan() {
        return 0;
    }
    let bin = |c: f64| {
        let t = ((c / m + 1.0) * 0.5 * START_BINS as f64) as usize;
        t.min(START_BINS - 1)
    };
    (face * START_BINS + bin(a)) * START_BINS + bin(b)
}

/// The centre direction of cube-map cell `cell` (inverse of [`cube_cell`]).
fn cell_direction(cell: usize) -> Vector3 {
    let face = cell / (START_BINS * START_BINS);
    let centre = |i: usize| (i as f64 + 0.5) / START_BINS as f64 * 2.0 - 1.0;
    let a = centre((cell / START_BINS) % START_BINS);
    let b = centre(cell % START_BINS);
    let sign = if face % 2 == 0 { 1.0 } else { -1.0 };
    match face / 2 {
        0 => Vector3::new(sign, a, b),
        1 => Vector3::new(a, sign, b),
        _ => Vector3::new(a, b, sign),
    }
}

/// Compressed rows from per-key lists.
fn compress(lists: &[Vec<u32>]) -> (Vec<u32>, Vec<u32>) {
    let mut start = Vec::with_capacity(lists.len() + 1);
    let mut flat = Vec::new();
    start.push(0);
    for l in lists {
        flat.extend_from_slice(l);
        start.push(flat.len() as u32);
    }
    (start, flat)
}

impl Adjacency {
    fn new(
        vertices: &[Point3],
        faces: &[PolytopeFace],
        face_vertices: &[usize],
        edges: &[[usize; 2]],
    ) -> Self {
        let interior = Point3::from(
            vertices
                .iter()
                .fold(Vector3::zeros(), |acc, v| acc + v.coords)
                / vertices.len() as f64,
        );
        let size = vertices
            .iter()
            .map(|v| (v - interior).norm())
            .fold(0.0, f64::max);
        let cells = CLUSTERS;
        let mut members = vec![Vec::new(); cells];
        for (fi, f) in faces.iter().enumerate() {
            members[cube_cell(&f.normal)].push(fi as u32);
        }
        let (cluster_start, plane_face) = compress(&members);
        let mut face_plane = vec![0u32; faces.len()];
        for (k, &fi) in plane_face.iter().enumerate() {
            face_plane[fi as usize] = k as u32;
        }
        let plane_x = plane_face
            .iter()
            .map(|&f| faces[f as usize].normal.x)
            .collect();
        let plane_y = plane_face
            .iter()
            .map(|&f| faces[f as usize].normal.y)
            .collect();
        let plane_z = plane_face
            .iter()
            .map(|&f| faces[f as usize].normal.z)
            .collect();
        let plane_offset = plane_face
            .iter()
            .map(|&f| {
                let f = &faces[f as usize];
                f.offset - f.normal.dot(&interior.coords)
            })
            .collect();
        let mut cluster_x = Vec::with_capacity(cells);
        let mut cluster_y = Vec::with_capacity(cells);
        let mut cluster_z = Vec::with_capacity(cells);
        let mut cluster_cos = Vec::with_capacity(cells);
        let mut cluster_sin = Vec::with_capacity(cells);
        let mut cluster_min_offset = Vec::with_capacity(cells);
        for m in &members {
            let sum = m.iter().fold(Vector3::zeros(), |a, &f| {
                a + faces[f as usize].normal.into_inner()
            });
            let axis = if sum.norm() > 0.0 {
                sum.normalize()
            } else {
                Vector3::zeros()
            };
            // cos α, the smallest cosine (clamped: rounding must not make α smaller).
            let cos = m
                .iter()
                .map(|&f| faces[f as usize].normal.dot(&axis))
                .fold(1.0, f64::min)
                .clamp(-1.0, 1.0);
            let min_offset = m
                .iter()
                .map(|&f| {
                    let f = &faces[f as usize];
                    f.offset - f.normal.dot(&interior.coords)
                })
                .fold(f64::INFINITY, f64::min);
            cluster_x.push(axis.x);
            cluster_y.push(axis.y);
            cluster_z.push(axis.z);
            cluster_cos.push(cos);
            cluster_sin.push((1.0 - cos * cos).max(0.0).sqrt());
            cluster_min_offset.push(min_offset);
        }
        let mut slot_of_edge: HashMap<(usize, usize), usize> = HashMap::default();
        let mut slot_face = vec![0usize; face_vertices.len()];
        for (fi, f) in faces.iter().enumerate() {
            for k in 0..f.len {
                let (a, b) = (
                    face_vertices[f.start + k],
                    face_vertices[f.start + (k + 1) % f.len],
                );
                slot_of_edge.insert((a, b), f.start + k);
                slot_face[f.start + k] = fi;
            }
        }
        let mut across = vec![0u32; face_vertices.len()];
        let mut vertex_faces = vec![Vec::new(); vertices.len()];
        for (fi, f) in faces.iter().enumerate() {
            for k in 0..f.len {
                let (a, b) = (
                    face_vertices[f.start + k],
                    face_vertices[f.start + (k + 1) % f.len],
                );
                // A closed hull has every directed edge's twin; a missing one (which the
                // hull construction does not produce) points back to the face itself, which
                // the descent skips.
                across[f.start + k] =
                    slot_of_edge.get(&(b, a)).map_or(fi, |&s| slot_face[s]) as u32;
                vertex_faces[a].push(fi as u32);
            }
        }
        let mut neighbours = vec![Vec::new(); vertices.len()];
        for &[a, b] in edges {
            neighbours[a].push(b as u32);
            neighbours[b].push(a as u32);
        }
        let (vertex_faces_start, vertex_faces) = compress(&vertex_faces);
        let (vertex_neighbours_start, vertex_neighbours) = compress(&neighbours);
        let start_vertex = (0..6 * START_BINS * START_BINS)
            .map(|cell| {
                let d = cell_direction(cell);
                let mut best = 0;
                for (i, v) in vertices.iter().enumerate() {
                    if d.dot(&(v - interior)) > d.dot(&(vertices[best] - interior)) {
                        best = i;
                    }
                }
                best as u32
            })
            .collect();
        Self {
            plane_x,
            plane_y,
            plane_z,
            plane_offset,
            plane_face,
            cluster_start,
            cluster_x,
            cluster_y,
            cluster_z,
            cluster_cos,
            cluster_sin,
            cluster_min_offset,
            face_plane,
            across,
            vertex_faces_start,
            vertex_faces,
            vertex_neighbours_start,
            vertex_neighbours,
            interior,
            start_vertex,
            size,
        }
    }

    #[inline]
    fn faces_around(&self, v: usize) -> &[u32] {
        &self.vertex_faces
            [self.vertex_faces_start[v] as usize..self.vertex_faces_start[v + 1] as usize]
    }

    #[inline]
    fn neighbours(&self, v: usize) -> &[u32] {
        &self.vertex_neighbours
            [self.vertex_neighbours_start[v] as usize..self.vertex_neighbours_start[v + 1] as usize]
    }

    /// The signed distance of `q` to the plane of face `fi`.
    #[inline]
    fn plane_distance(&self, fi: usize, q: &Point3) -> f64 {
        let k = self.face_plane[fi] as usize;
        let r = q - self.interior;
        self.plane_x[k] * r.x + self.plane_y[k] * r.y + self.plane_z[k] * r.z - self.plane_offset[k]
    }

    /// The largest plane distance within cluster `c` (lanes of 4, which vectorise).
    #[inline]
    fn cluster_max_value(&self, c: usize, r: &Vector3) -> f64 {
        let range = self.cluster_start[c] as usize..self.cluster_start[c + 1] as usize;
        let (x, y, z, o) = (
            &self.plane_x[range.clone()],
            &self.plane_y[range.clone()],
            &self.plane_z[range.clone()],
            &self.plane_offset[range],
        );
        let mut lanes = [f64::NEG_INFINITY; 4];
        let full = x.len() / 4 * 4;
        for k in (0..full).step_by(4) {
            for l in 0..4 {
                let s = x[k + l] * r.x + y[k + l] * r.y + z[k + l] * r.z - o[k + l];
                lanes[l] = if s > lanes[l] { s } else { lanes[l] };
            }
        }
        for k in full..x.len() {
            let s = x[k] * r.x + y[k] * r.y + z[k] * r.z - o[k];
            lanes[0] = if s > lanes[0] { s } else { lanes[0] };
        }
        lanes[0].max(lanes[1]).max(lanes[2].max(lanes[3]))
    }

    /// The first plane of cluster `c` at distance `value` (from [`Self::cluster_max_value`]).
    #[inline]
    fn cluster_argmax(&self, c: usize, r: &Vector3, value: f64) -> usize {
        let range = self.cluster_start[c] as usize..self.cluster_start[c + 1] as usize;
        let start = range.start;
        range
            .into_iter()
            .find(|&k| {
                self.plane_x[k] * r.x + self.plane_y[k] * r.y + self.plane_z[k] * r.z
                    - self.plane_offset[k]
                    == value
            })
            .unwrap_or(start)
    }

    /// The largest plane distance within cluster `c`, and the plane attaining it first.
    #[inline]
    fn cluster_max(&self, c: usize, r: &Vector3) -> (f64, usize) {
        let value = self.cluster_max_value(c, r);
        (value, self.cluster_argmax(c, r, value))
    }

    /// The largest signed plane distance over all faces and a face attaining it. Exact: the
    /// cluster with the largest bound is scanned first, then every cluster whose bound could
    /// beat the best distance found (by more than rounding).
    fn max_plane_distance(&self, q: &Point3) -> (f64, usize) {
        let r = q - self.interior;
        let rn = r.norm();
        // Every cluster's bound, in a branch-free loop over the cluster arrays (vectorised).
        let mut bounds = [0.0; CLUSTERS];
        for (c, b) in bounds.iter_mut().enumerate() {
            let ar = self.cluster_x[c] * r.x + self.cluster_y[c] * r.y + self.cluster_z[c] * r.z;
            // ‖r‖ cos(∠(a, r) − α) when the angle exceeds α, ‖r‖ otherwise.
            let across = (rn * rn - ar * ar).max(0.0).sqrt();
            let tilted = ar * self.cluster_cos[c] + across * self.cluster_sin[c];
            let reach = if ar >= rn * self.cluster_cos[c] {
                rn
            } else {
                tilted
            };
            *b = reach - self.cluster_min_offset[c];
        }
        let mut first = 0;
        for c in 1..CLUSTERS {
            if bounds[c] > bounds[first] {
                first = c;
            }
        }
        let mut best = self.cluster_max(first, &r);
        let margin = CLUSTER_BOUND_MARGIN * (rn + self.size);
        for (c, &b) in bounds.iter().enumerate() {
            if c != first && b + margin >= best.0 {
                let m = self.cluster_max_value(c, &r);
                if m > best.0 {
                    best = (m, self.cluster_argmax(c, &r, m));
                }
            }
        }
        (best.0, self.plane_face[best.1] as usize)
    }
}

/// One directed edge of a face polygon.
#[derive(Debug, Clone, Copy, PartialEq)]
struct EdgeSlot {
    /// The edge's first vertex.
    start: Point3,
    /// Next vertex − `start`.
    dir: Vector3,
    /// 1 / ‖dir‖².
    inv_len2: f64,
    /// The in-plane outward unit normal of the edge.
    normal: Vector3,
}

#[derive(Debug, Clone, Copy)]
struct Tri {
    v: [usize; 3],
    n: Vector3,
    off: f64,
}

fn make_tri(pts: &[Point3], a: usize, b: usize, c: usize) -> Tri {
    let n = (pts[b] - pts[a]).cross(&(pts[c] - pts[a]));
    let len = n.norm();
    let n = if len > 0.0 { n / len } else { n };
    Tri {
        v: [a, b, c],
        n,
        off: n.dot(&pts[a].coords),
    }
}

fn degenerate(reason: &str) -> GeometryError {
    GeometryError::DegeneratePolytope {
        reason: reason.to_string(),
    }
}

/// Incremental 3D hull: the triangles, oriented outwards.
fn hull_triangles(pts: &[Point3], tol: f64) -> Result<Vec<Tri>, GeometryError> {
    let n = pts.len();
    // The initial tetrahedron.
    let i0 = (0..n)
        .min_by(|&a, &b| pts[a].x.total_cmp(&pts[b].x))
        .unwrap_or(0);
    let far = |f: &dyn Fn(&Point3) -> f64| {
        (0..n)
            .map(|i| (i, f(&pts[i])))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0))
    };
    let (i1, d1) = far(&|p| (p - pts[i0]).norm());
    if d1 <= tol {
        return Err(degenerate("all points coincide"));
    }
    let axis = (pts[i1] - pts[i0]) / d1;
    let (i2, d2) = far(&|p| {
        let w = p - pts[i0];
        (w - axis * axis.dot(&w)).norm()
    });
    if d2 <= tol {
        return Err(degenerate("all points are collinear"));
    }
    let plane_n = axis.cross(&(pts[i2] - pts[i0])).normalize();
    let (i3, d3) = far(&|p| plane_n.dot(&(p - pts[i0])).abs());
    if d3 <= tol {
        return Err(degenerate("all points are coplanar"));
    }
    let centroid =
        Point3::from((pts[i0].coords + pts[i1].coords + pts[i2].coords + pts[i3].coords) / 4.0);
    let mut faces: Vec<Option<Tri>> = Vec::new();
    let mut edge_face: HashMap<(usize, usize), usize> = HashMap::default();
    let add =
        |faces: &mut Vec<Option<Tri>>, edge_face: &mut HashMap<(usize, usize), usize>, t: Tri| {
            let id = faces.len();
            for k in 0..3 {
                edge_face.insert((t.v[k], t.v[(k + 1) % 3]), id);
            }
            faces.push(Some(t));
        };
    for [a, b, c] in [[i0, i1, i2], [i0, i1, i3], [i0, i2, i3], [i1, i2, i3]] {
        let mut t = make_tri(pts, a, b, c);
        if t.n.dot(&(centroid - pts[a])) > 0.0 {
            t = make_tri(pts, a, c, b);
        }
        add(&mut faces, &mut edge_face, t);
    }
    let seed = [i0, i1, i2, i3];
    let mut visible: Vec<usize> = Vec::new();
    let mut in_visible: HashSet<usize> = HashSet::default();
    for (pi, p) in pts.iter().enumerate() {
        if seed.contains(&pi) {
            continue;
        }
        // The face that sees the point most, then its visible connected neighbourhood.
        let mut start = None;
        let mut best = tol;
        for (fi, f) in faces.iter().enumerate() {
            if let Some(t) = f {
                let s = t.n.dot(&p.coords) - t.off;
                if s > best {
                    best = s;
                    start = Some(fi);
                }
            }
        }
        let Some(start) = start else { continue };
        visible.clear();
        in_visible.clear();
        visible.push(start);
        in_visible.insert(start);
        let mut k = 0;
        while k < visible.len() {
            let Some(t) = faces[visible[k]] else { break };
            for e in 0..3 {
                let (a, b) = (t.v[e], t.v[(e + 1) % 3]);
                if let Some(&nb) = edge_face.get(&(b, a)) {
                    if !in_visible.contains(&nb) {
                        if let Some(nt) = faces[nb] {
                            if nt.n.dot(&p.coords) - nt.off > tol {
                                visible.push(nb);
                                in_visible.insert(nb);
                            }
                        }
                    }
                }
            }
            k += 1;
        }
        let mut horizon = Vec::new();
        for &fi in &visible {
            if let Some(t) = faces[fi] {
                for e in 0..3 {
                    let (a, b) = (t.v[e], t.v[(e + 1) % 3]);
                    let across = edge_face.get(&(b, a)).copied();
                    if across.is_none_or(|nb| !in_visible.contains(&nb)) {
                        horizon.push((a, b));
                    }
                }
            }
        }
        for &fi in &visible {
            if let Some(t) = faces[fi].take() {
                for e in 0..3 {
                    let key = (t.v[e], t.v[(e + 1) % 3]);
                    if edge_face.get(&key) == Some(&fi) {
                        edge_face.remove(&key);
                    }
                }
            }
        }
        for (a, b) in horizon {
            add(&mut faces, &mut edge_face, make_tri(pts, a, b, pi));
        }
    }
    Ok(faces.into_iter().flatten().collect())
}

/// Why [`ConvexPolytope::assemble`] gave no polytope.
enum AssemblyError {
    /// The triangles bound no volume (an input error).
    Degenerate(GeometryError),
    /// The triangles are not the hull: an input point lies beyond a face (the message says
    /// which). Another construction may succeed.
    NotTheHull(String),
}

impl AssemblyError {
    fn into_geometry(self) -> GeometryError {
        match self {
            AssemblyError::Degenerate(e) => e,
            AssemblyError::NotTheHull(why) => degenerate(&format!(
                "the hull of these points could not be built reliably: {why}"
            )),
        }
    }
}

/// The hull of `points` by parry's quickhull: its vertices (identical ones merged) and
/// outward triangles, or `None` if parry finds no hull with an interior.
fn parry_hull(points: &[Point3]) -> Option<(Vec<Point3>, Vec<Tri>)> {
    use parry3d_f64::math::Vector as PVector;
    let pv: Vec<PVector> = points.iter().map(|p| PVector::new(p.x, p.y, p.z)).collect();
    let (v, t) = parry3d_f64::transformation::try_convex_hull(&pv).ok()?;
    // Identical vertices under different indices would hide shared edges from the face merge.
    let mut index: HashMap<[u64; 3], usize> = HashMap::default();
    let mut pts: Vec<Point3> = Vec::with_capacity(v.len());
    let remap: Vec<usize> = v
        .iter()
        .map(|p| {
            *index
                .entry([p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                .or_insert_with(|| {
                    pts.push(Point3::new(p.x, p.y, p.z));
                    pts.len() - 1
                })
        })
        .collect();
    if pts.len() < 4 {
        return None;
    }
    let centroid =
        Point3::from(pts.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / pts.len() as f64);
    let tris: Vec<Tri> = t
        .iter()
        .map(|&[a, b, c]| [remap[a as usize], remap[b as usize], remap[c as usize]])
        .filter(|[a, b, c]| a != b && b != c && a != c)
        .map(|[a, b, c]| {
            let tri = make_tri(&pts, a, b, c);
            if tri.n.dot(&(centroid - pts[a])) > 0.0 {
                make_tri(&pts, a, c, b)
            } else {
                tri
            }
        })
        .collect();
    (tris.len() >= 4).then_some((pts, tris))
}

/// Orders coplanar points counter-clockwise around `normal` and drops those inside the polygon
/// or on its sides (Andrew's monotone chain in the face plane).
fn order_face(pts: &[Point3], ids: &[usize], normal: &Vector3, tol: f64) -> Vec<usize> {
    let u = if normal.x.abs() < 0.9 {
        Vector3::x().cross(normal).normalize()
    } else {
        Vector3::y().cross(normal).normalize()
    };
    let v = normal.cross(&u);
    let mut p2: Vec<(f64, f64, usize)> = ids
        .iter()
        .map(|&i| (pts[i].coords.dot(&u), pts[i].coords.dot(&v), i))
        .collect();
    p2.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let cross = |o: &(f64, f64, usize), a: &(f64, f64, usize), b: &(f64, f64, usize)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    // Left turns only (counter-clockwise in the (u, v) frame, i.e. around `normal`).
    let turn_tol = tol * tol;
    let mut hull: Vec<(f64, f64, usize)> = Vec::with_capacity(2 * p2.len());
    for pass in 0..2 {
        let base = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64, usize)>> = if pass == 0 {
            Box::new(p2.iter())
        } else {
            Box::new(p2.iter().rev())
        };
        for p in iter {
            while hull.len() >= base + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], p) <= turn_tol
            {
                hull.pop();
            }
            hull.push(*p);
        }
        hull.pop();
    }
    hull.into_iter().map(|p| p.2).collect()
}

impl ConvexPolytope {
    /// The convex hull of `points`. Errors with [`GeometryError::NonFinite`] on a non-finite
    /// coordinate and [`GeometryError::DegeneratePolytope`] if the hull has no interior (fewer
    /// than 4 points, all coincident, collinear or coplanar, within
    /// [`HULL_RELATIVE_TOLERANCE`]), and also when the construction loses convexity on nearly
    /// coplanar input (an input point beyond a face by more than [`HULL_CHECK_FACTOR`]
    /// tolerances).
    pub fn from_points(points: &[Point3]) -> Result<Self, GeometryError> {
        for p in points {
            for c in p.iter() {
                check_finite("polytope", "points", *c)?;
            }
        }
        if points.len() < 4 {
            return Err(degenerate(&format!(
                "{} points, at least 4 are needed",
                points.len()
            )));
        }
        let (mut lo, mut hi) = (points[0].coords, points[0].coords);
        for p in points {
            lo = lo.inf(&p.coords);
            hi = hi.sup(&p.coords);
        }
        let scale = (hi - lo).norm();
        if !scale.is_finite() {
            return Err(GeometryError::NonFinite {
                shape: "polytope",
                field: "points (extent overflows)",
            });
        }
        let tol = HULL_RELATIVE_TOLERANCE * scale;
        let tris = hull_triangles(points, tol)?;
        match Self::assemble(points, &tris, points, tol) {
            // The incremental construction lost convexity on nearly coplanar points (e.g. the
            // tessellated flat faces of a mesh in single precision): parry's quickhull of the
            // same points, checked the same way.
            Err(first @ AssemblyError::NotTheHull(_)) => match parry_hull(points) {
                Some((hull_points, tris)) => Self::assemble(&hull_points, &tris, points, tol)
                    .map_err(AssemblyError::into_geometry),
                None => Err(first.into_geometry()),
            },
            other => other.map_err(AssemblyError::into_geometry),
        }
    }

    /// The polytope of hull triangles `tris` over `points`: coplanar neighbours merged into
    /// polygonal faces, then checked against every `input` point.
    fn assemble(
        points: &[Point3],
        tris: &[Tri],
        input: &[Point3],
        tol: f64,
    ) -> Result<Self, AssemblyError> {
        // Merge adjacent coplanar triangles into polygonal faces (union-find on shared edges).
        let mut parent: Vec<usize> = (0..tris.len()).collect();
        fn find(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        let mut edge_owner: HashMap<(usize, usize), usize> = HashMap::default();
        for (ti, t) in tris.iter().enumerate() {
            for k in 0..3 {
                edge_owner.insert((t.v[k], t.v[(k + 1) % 3]), ti);
            }
        }
        for (ti, t) in tris.iter().enumerate() {
            for k in 0..3 {
                if let Some(&nb) = edge_owner.get(&(t.v[(k + 1) % 3], t.v[k])) {
                    let o = &tris[nb];
                    let coplanar =
                        o.v.iter()
                            .all(|&i| (t.n.dot(&points[i].coords) - t.off).abs() <= tol)
                            && t.v
                                .iter()
                                .all(|&i| (o.n.dot(&points[i].coords) - o.off).abs() <= tol)
                            && t.n.dot(&o.n) > 0.0;
                    if coplanar {
                        let (ra, rb) = (find(&mut parent, ti), find(&mut parent, nb));
                        parent[ra] = rb;
                    }
                }
            }
        }
        let mut groups: HashMap<usize, Vec<usize>> = HashMap::default();
        for ti in 0..tris.len() {
            let r = find(&mut parent, ti);
            groups.entry(r).or_default().push(ti);
        }
        let mut roots: Vec<usize> = groups.keys().copied().collect();
        roots.sort_unstable();

        // Re-index the hull vertices.
        let mut remap: HashMap<usize, usize> = HashMap::default();
        let mut vertices = Vec::new();
        let mut faces = Vec::new();
        let mut face_vertices = Vec::new();
        let mut push_face = |ordered: &[usize], normal: Vector3, offset: f64| {
            let start = face_vertices.len();
            for &i in ordered {
                let next = vertices.len();
                let id = *remap.entry(i).or_insert(next);
                if id == next {
                    vertices.push(points[i]);
                }
                face_vertices.push(id);
            }
            faces.push(PolytopeFace {
                normal: UnitVector3::new_unchecked(normal),
                offset,
                start,
                len: ordered.len(),
            });
        };
        for r in roots {
            let group = &groups[&r];
            let mut ids: Vec<usize> = group.iter().flat_map(|&ti| tris[ti].v).collect();
            ids.sort_unstable();
            ids.dedup();
            // Area-weighted normal of the group.
            let mut nsum = Vector3::zeros();
            for &ti in group {
                let [a, b, c] = tris[ti].v;
                nsum += (points[b] - points[a]).cross(&(points[c] - points[a]));
            }
            // A group of zero area (slivers of coincident points) bounds nothing.
            let nlen = nsum.norm();
            if !(nlen > 0.0 && nlen.is_finite()) {
                continue;
            }
            let normal = nsum / nlen;
            let ordered = order_face(points, &ids, &normal, tol);
            if ordered.len() < 3 {
                continue;
            }
            // A group is one face only if its triangles tile the convex polygon of its
            // vertices. A group that does not (a fragment of a face that is flat only to
            // rounding, e.g. a tessellated face of a mesh in single precision) keeps its
            // triangles as faces: its polygon would overlap the neighbouring fragments.
            let polygon_area = 0.5
                * (1..ordered.len() - 1)
                    .map(|k| {
                        let (a, b, c) = (
                            points[ordered[0]],
                            points[ordered[k]],
                            points[ordered[k + 1]],
                        );
                        (b - a).cross(&(c - a)).dot(&normal)
                    })
                    .sum::<f64>();
            let group_area = 0.5 * nsum.norm();
            if polygon_area > group_area * (1.0 + 1e-9) + tol * tol {
                for &ti in group {
                    let t = &tris[ti];
                    if t.n.norm_squared() > 0.0 && t.n.iter().all(|c| c.is_finite()) {
                        push_face(&t.v, t.n, t.off);
                    }
                }
                continue;
            }
            let offset = ordered
                .iter()
                .map(|&i| normal.dot(&points[i].coords))
                .fold(f64::NEG_INFINITY, f64::max);
            push_face(&ordered, normal, offset);
        }
        if faces.len() < 4 {
            return Err(AssemblyError::Degenerate(degenerate(
                "hull has fewer than 4 faces",
            )));
        }
        // The incremental construction is not robust to every nearly coplanar input: check
        // that the result is the hull (no input point beyond a face) rather than return a
        // wrong one.
        for (pi, p) in input.iter().enumerate() {
            for f in &faces {
                let beyond = f.normal.dot(&p.coords) - f.offset;
                if beyond > HULL_CHECK_FACTOR * tol {
                    return Err(AssemblyError::NotTheHull(format!(
                        "point {pi} lies {beyond:e} beyond a hull face (nearly coplanar \
                         points?)"
                    )));
                }
            }
        }
        let mut edge_slots = Vec::with_capacity(face_vertices.len());
        let mut edge_set = HashSet::default();
        for f in &faces {
            let ids = &face_vertices[f.start..f.start + f.len];
            for k in 0..f.len {
                let (a, b) = (ids[k], ids[(k + 1) % f.len]);
                let e = vertices[b] - vertices[a];
                edge_slots.push(EdgeSlot {
                    start: vertices[a],
                    dir: e,
                    inv_len2: 1.0 / e.norm_squared(),
                    normal: e.cross(&f.normal).normalize(),
                });
                edge_set.insert([a.min(b), a.max(b)]);
            }
        }
        let mut edges: Vec<[usize; 2]> = edge_set.into_iter().collect();
        edges.sort_unstable();
        let bounding_radius = vertices.iter().map(|v| v.coords.norm()).fold(0.0, f64::max);
        let adjacency = Adjacency::new(&vertices, &faces, &face_vertices, &edges);
        Ok(Self {
            vertices,
            faces,
            face_vertices,
            edge_slots,
            edges,
            bounding_radius,
            adjacency,
        })
    }

    /// The hull's vertices (input points that are hull corners).
    pub fn vertices(&self) -> &[Point3] {
        &self.vertices
    }

    /// The faces (outward unit normal and plane offset).
    pub fn faces(&self) -> &[PolytopeFace] {
        &self.faces
    }

    /// Indices into [`Self::vertices`] of the corners of face `face`, counter-clockwise seen
    /// from outside. Panics if `face` is out of range.
    pub fn face_vertices(&self, face: usize) -> &[usize] {
        let f = &self.faces[face];
        &self.face_vertices[f.start..f.start + f.len]
    }

    /// The hull's edges as vertex index pairs (smaller index first).
    pub fn edges(&self) -> &[[usize; 2]] {
        &self.edges
    }

    /// The closest point of face `fi`'s polygon to `q` (at signed distance `plane_dist` from
    /// its plane), with the squared distance and the feature it lies on.
    #[inline]
    fn closest_on_face(
        &self,
        fi: usize,
        q: &Point3,
        plane_dist: f64,
    ) -> (Point3, f64, FaceFeature) {
        let f = &self.faces[fi];
        let mut best: Option<(Point3, f64, usize, f64)> = None;
        for (k, slot) in self.edge_slots[f.start..f.start + f.len].iter().enumerate() {
            // The edge normal is orthogonal to the face normal, so testing q is testing its
            // projection on the face plane.
            let w = q - slot.start;
            if slot.normal.dot(&w) > 0.0 {
                let t = (w.dot(&slot.dir) * slot.inv_len2).clamp(0.0, 1.0);
                let d2 = (w - slot.dir * t).norm_squared();
                if best.is_none_or(|b| d2 < b.1) {
                    best = Some((slot.start + slot.dir * t, d2, k, t));
                }
            }
        }
        match best {
            Some((c, d2, k, t)) => {
                let feature = if t <= CORNER_PARAMETER_TOLERANCE {
                    FaceFeature::Corner(self.face_vertices[f.start + k])
                } else if t >= 1.0 - CORNER_PARAMETER_TOLERANCE {
                    FaceFeature::Corner(self.face_vertices[f.start + (k + 1) % f.len])
                } else {
                    FaceFeature::Edge(f.start + k)
                };
                (c, d2, feature)
            }
            None => (
                q - f.normal.into_inner() * plane_dist,
                plane_dist * plane_dist,
                FaceFeature::Interior,
            ),
        }
    }

    /// A face that sees `q` (positive plane distance), found near the vertex closest to `q`
    /// on a short descent over the vertex graph from the cube-map start vertex, or `None`.
    #[inline]
    fn visible_face_near(&self, q: &Point3) -> Option<(usize, f64)> {
        let adj = &self.adjacency;
        let mut v = adj.start_vertex[cube_cell(&(q - adj.interior))] as usize;
        let mut d2 = (q - self.vertices[v]).norm_squared();
        // Bounded by the strict decrease of d2; the cap only guards the cost.
        for _ in 0..self.vertices.len() {
            let mut next = None;
            for &w in adj.neighbours(v) {
                let dw = (q - self.vertices[w as usize]).norm_squared();
                if dw < d2 {
                    d2 = dw;
                    next = Some(w as usize);
                }
            }
            match next {
                Some(w) => v = w,
                None => break,
            }
        }
        let mut best: Option<(usize, f64)> = None;
        for &fi in adj.faces_around(v) {
            let s = adj.plane_distance(fi as usize, q);
            if s > 0.0 && best.is_none_or(|b| s > b.1) {
                best = Some((fi as usize, s));
            }
        }
        best
    }

    /// The exact closest boundary point to an outside point `q`, by descent over the faces
    /// that see it, from `face` (which must see `q`, at plane distance `plane_dist`).
    ///
    /// The squared distance is convex, so a point x of the polytope is its minimiser as soon as
    /// no face incident to x holds a closer point; and because the current face sees q, the
    /// cone of the polytope at x does not contain q, so the projection of q on that cone lies
    /// on an incident face that sees q too (see `ARCHITECTURE.md`, "Ball against a many-vertex
    /// hull"). Each step moves to the incident visible face with the closest point, strictly
    /// closer; no face is visited twice, so the descent ends, at the minimiser.
    fn descend(&self, mut face: usize, mut plane_dist: f64, q: &Point3) -> PointProjection {
        let adj = &self.adjacency;
        let mut current = self.closest_on_face(face, q, plane_dist);
        for _ in 0..self.faces.len() {
            let candidates: &[u32] = match current.2 {
                FaceFeature::Interior => break,
                FaceFeature::Edge(slot) => std::slice::from_ref(&adj.across[slot]),
                FaceFeature::Corner(v) => adj.faces_around(v),
            };
            let mut next: Option<(usize, f64, (Point3, f64, FaceFeature))> = None;
            for &g in candidates {
                let g = g as usize;
                if g == face {
                    continue;
                }
                let s = adj.plane_distance(g, q);
                if s <= 0.0 {
                    continue;
                }
                let c = self.closest_on_face(g, q, s);
                let bound = next.as_ref().map_or(current.1, |n| n.2 .1);
                if c.1 < bound {
                    next = Some((g, s, c));
                }
            }
            match next {
                Some((g, s, c)) => {
                    face = g;
                    plane_dist = s;
                    current = c;
                }
                None => break,
            }
        }
        let (point, d2, feature) = current;
        if feature == FaceFeature::Interior {
            return PointProjection {
                dist: plane_dist,
                point,
                normal: self.faces[face].normal,
            };
        }
        let dist = d2.sqrt();
        let normal = if dist > 0.0 {
            UnitVector3::new_unchecked((q - point) / dist)
        } else {
            self.faces[face].normal
        };
        PointProjection {
            dist,
            point,
            normal,
        }
    }
}

impl SupportMap for ConvexPolytope {
    /// A linear scan for small hulls; for many vertices, a hill climb on the vertex graph
    /// from the cube-map start vertex of `dir`: a vertex none of whose neighbours is
    /// strictly higher along `dir` is a highest vertex of a convex polytope (a linear
    /// function's local maximum on the edge graph is global), so the support value is the
    /// scan's; among tied vertices the one reached may differ.
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
        let adj = &self.adjacency;
        if self.vertices.len() > HILL_CLIMB_MIN_VERTICES
            && !adj.start_vertex.is_empty()
            && dir.iter().all(|c| c.is_finite())
            && dir.norm_squared() > 0.0
        {
            let mut v = adj.start_vertex[cube_cell(dir)] as usize;
            let mut value = dir.dot(&self.vertices[v].coords);
            loop {
                let mut next = v;
                for &n in adj.neighbours(v) {
                    let s = dir.dot(&self.vertices[n as usize].coords);
                    if s > value {
                        value = s;
                        next = n as usize;
                    }
                }
                if next == v {
                    return self.vertices[v];
                }
                v = next;
            }
        }
        let mut best = self.vertices[0];
        let mut best_s = dir.dot(&best.coords);
        for v in &self.vertices[1..] {
            let s = dir.dot(&v.coords);
            if s > best_s {
                best_s = s;
                best = *v;
            }
        }
        best
    }
}

impl ConvexShape for ConvexPolytope {
    /// By the divergence theorem over its faces (each fanned from its first corner).
    fn volume_moments(&self) -> Option<VolumeMoments> {
        let triangles = (0..self.faces.len()).flat_map(|f| {
            let ids = self.face_vertices(f);
            (1..ids.len().saturating_sub(1))
                .map(move |k| [ids[0], ids[k], ids[k + 1]].map(|i| self.vertices[i]))
        });
        Some(VolumeMoments::of_closed_surface(triangles))
    }

    /// Exact. Outside: a descent over the faces that see the query point, from one near the
    /// closest vertex; a few faces are visited whatever the vertex count. Inside (or when no
    /// face near the closest vertex sees the point): the nearest face plane, scanning only the
    /// face-plane clusters whose bound can beat the best distance found.
    fn local_point_signed_distance(&self, q: &Point3) -> Option<PointProjection> {
        if self.faces.len() <= DIRECT_SCAN_FACES {
            // Few faces: scanning their planes is cheaper than finding a start face.
            let (mut max_s, mut max_f) = (f64::NEG_INFINITY, 0);
            for (fi, f) in self.faces.iter().enumerate() {
                let s = f.normal.dot(&q.coords) - f.offset;
                if s > max_s {
                    max_s = s;
                    max_f = fi;
                }
            }
            if max_s <= 0.0 {
                let n = self.faces[max_f].normal;
                return Some(PointProjection {
                    dist: max_s,
                    point: q - n.into_inner() * max_s,
                    normal: n,
                });
            }
            return Some(self.descend(max_f, max_s, q));
        }
        if let Some((face, s)) = self.visible_face_near(q) {
            return Some(self.descend(face, s, q));
        }
        let (max_s, max_f) = self.adjacency.max_plane_distance(q);
        if max_s <= 0.0 {
            let n = self.faces[max_f].normal;
            return Some(PointProjection {
                dist: max_s,
                point: q - n.into_inner() * max_s,
                normal: n,
            });
        }
        Some(self.descend(max_f, max_s, q))
    }

    fn kind(&self) -> &'static str {
        "polytope"
    }

    fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }
}

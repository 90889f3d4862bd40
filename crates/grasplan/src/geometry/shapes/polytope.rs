//! Convex polytopes given as the convex hull of a point set.
//!
//! The hull is computed once, when the shape is built, by an incremental (beneath–beyond)
//! algorithm: start from a tetrahedron of well-separated points, add the remaining points one
//! by one, replacing the faces a point sees by a cone to the horizon. Coplanar triangles are
//! then merged into polygonal faces, so a box built from its 8 corners has 6 square faces.

use std::collections::{HashMap, HashSet};

use super::check_finite;
use crate::geometry::{
    ConvexShape, GeometryError, Point3, PointProjection, SupportMap, UnitVector3, Vector3,
};

/// Hull tolerance, relative to the diagonal of the points' bounding box: a point closer than
/// this to a face plane is taken to lie on it (not beyond it), and a point set whose hull is
/// thinner than this in some direction is degenerate.
pub const HULL_RELATIVE_TOLERANCE: f64 = 1e-9;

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
    let mut edge_face: HashMap<(usize, usize), usize> = HashMap::new();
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
    let mut in_visible: HashSet<usize> = HashSet::new();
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
    /// [`HULL_RELATIVE_TOLERANCE`]).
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

        // Merge adjacent coplanar triangles into polygonal faces (union-find on shared edges).
        let mut parent: Vec<usize> = (0..tris.len()).collect();
        fn find(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        let mut edge_owner: HashMap<(usize, usize), usize> = HashMap::new();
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
        let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
        for ti in 0..tris.len() {
            let r = find(&mut parent, ti);
            groups.entry(r).or_default().push(ti);
        }
        let mut roots: Vec<usize> = groups.keys().copied().collect();
        roots.sort_unstable();

        // Re-index the hull vertices.
        let mut remap: HashMap<usize, usize> = HashMap::new();
        let mut vertices = Vec::new();
        let mut faces = Vec::new();
        let mut face_vertices = Vec::new();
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
            let normal = nsum.normalize();
            let ordered = order_face(points, &ids, &normal, tol);
            if ordered.len() < 3 {
                continue;
            }
            let offset = ordered
                .iter()
                .map(|&i| normal.dot(&points[i].coords))
                .fold(f64::NEG_INFINITY, f64::max);
            let start = face_vertices.len();
            for &i in &ordered {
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
        }
        if faces.len() < 4 {
            return Err(degenerate("hull has fewer than 4 faces"));
        }
        let mut edge_slots = Vec::with_capacity(face_vertices.len());
        let mut edge_set = HashSet::new();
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
        Ok(Self {
            vertices,
            faces,
            face_vertices,
            edge_slots,
            edges,
            bounding_radius,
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
    /// its plane), with the squared distance, and whether it is the projection on the plane.
    #[inline]
    fn closest_on_face(&self, fi: usize, q: &Point3, plane_dist: f64) -> (Point3, f64, bool) {
        let f = &self.faces[fi];
        let mut best: Option<(Point3, f64)> = None;
        for slot in &self.edge_slots[f.start..f.start + f.len] {
            // The edge normal is orthogonal to the face normal, so testing q is testing its
            // projection on the face plane.
            let w = q - slot.start;
            if slot.normal.dot(&w) > 0.0 {
                let t = (w.dot(&slot.dir) * slot.inv_len2).clamp(0.0, 1.0);
                let d2 = (w - slot.dir * t).norm_squared();
                if best.is_none_or(|(_, bd)| d2 < bd) {
                    best = Some((slot.start + slot.dir * t, d2));
                }
            }
        }
        match best {
            Some((c, d2)) => (c, d2, false),
            None => (
                q - f.normal.into_inner() * plane_dist,
                plane_dist * plane_dist,
                true,
            ),
        }
    }
}

impl SupportMap for ConvexPolytope {
    #[inline]
    fn local_support_point(&self, dir: &Vector3) -> Point3 {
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
    /// Exact. Inside: the nearest face plane. Outside: the nearest point of the faces that see
    /// the query point (their polygons, edges and corners).
    fn local_point_signed_distance(&self, q: &Point3) -> Option<PointProjection> {
        let mut max_s = f64::NEG_INFINITY;
        let mut max_f = 0;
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
        // The closest point lies on a face that sees q. If q projects into such a face, that
        // projection is the answer (q − it is along the face normal, which is in the normal
        // cone at every point of the face); the face that sees q most is tried first.
        let first = self.closest_on_face(max_f, q, max_s);
        if first.2 {
            return Some(PointProjection {
                dist: max_s,
                point: first.0,
                normal: self.faces[max_f].normal,
            });
        }
        let mut best = (first.0, first.1);
        for (fi, f) in self.faces.iter().enumerate() {
            let s = f.normal.dot(&q.coords) - f.offset;
            if s > 0.0 && fi != max_f {
                let c = self.closest_on_face(fi, q, s);
                if c.2 {
                    return Some(PointProjection {
                        dist: s,
                        point: c.0,
                        normal: f.normal,
                    });
                }
                if c.1 < best.1 {
                    best = (c.0, c.1);
                }
            }
        }
        let dist = best.1.sqrt();
        let normal = if dist > 0.0 {
            UnitVector3::new_unchecked((q - best.0) / dist)
        } else {
            self.faces[max_f].normal
        };
        Some(PointProjection {
            dist,
            point: best.0,
            normal,
        })
    }

    fn kind(&self) -> &'static str {
        "polytope"
    }

    fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }
}

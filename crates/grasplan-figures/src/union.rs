//! The visible surface of a union of convex parts: each part's triangles with the pieces
//! inside another part cut away.
//!
//! An object is a union of convex parts that may overlap (the bulb's sphere S reaches into
//! its cone C; a decomposed mesh's parts share their cut faces). Drawn whole, a part's faces
//! inside another part are hidden only if every pixel's nearest face is found, which the
//! grasp pictures' painter (sorting faces by depth) does not do: they showed as teeth along
//! the junction of S and C. Cut away, what is left meets along the parts' intersection
//! curves, as the object's surface does.
//!
//! Each triangle is clipped by the face planes of every other part whose box it meets: the
//! pieces outside one of the planes are kept, the rest goes on to the next plane, and what is
//! inside them all (inside the part) is dropped. A piece in a face plane of the other part is
//! dropped if it faces the other way (two parts' shared cut face, inside the union); if it
//! faces the same way (two parts' coplanar outer faces), only the earlier part's is kept. The
//! cut depends on the object only, not on the viewpoint.

use crate::view::MeshView;
use nalgebra::Vector3;
use rayon::prelude::*;
use rustc_hash::FxHashMap as HashMap;

/// Distances below this fraction of the object's size count as zero (the view data's
/// vertices have 6 significant digits).
const RELATIVE_TOLERANCE: f64 = 1e-5;

/// The face planes and box of one convex part.
struct Cell {
    /// (outward unit normal n, offset d): the part is n·x ≤ d for every plane.
    planes: Vec<(Vector3<f64>, f64)>,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
}

impl Cell {
    fn of(mesh: &MeshView, tol: f64) -> Cell {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for v in &mesh.vertices {
            let v = Vector3::from(*v);
            lo = lo.inf(&v);
            hi = hi.sup(&v);
        }
        let mut planes: Vec<(Vector3<f64>, f64)> = Vec::new();
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| Vector3::from(mesh.vertices[i as usize]));
            let n = (b - a).cross(&(c - a));
            let len = n.norm();
            // Slivers give inaccurate planes; their face has better triangles.
            if len <= tol * tol {
                continue;
            }
            let n = n / len;
            // A face of several triangles gives its plane several times: harmless.
            planes.push((n, n.dot(&((a + b + c) / 3.0))));
        }
        Cell { planes, lo, hi }
    }

    /// Whether the box [lo, hi] meets this part's box.
    fn meets(&self, lo: &Vector3<f64>, hi: &Vector3<f64>, tol: f64) -> bool {
        (0..3).all(|k| lo[k] <= self.hi[k] + tol && hi[k] >= self.lo[k] - tol)
    }
}

/// The part of convex polygon `p` with n·x − d ≥ 0 (`keep_above`) or ≤ 0, by
/// Sutherland–Hodgman; `s` holds the vertices' n·x − d.
fn clip(p: &[Vector3<f64>], s: &[f64], keep_above: bool) -> Vec<Vector3<f64>> {
    let mut out = Vec::with_capacity(p.len() + 1);
    let inside = |v: f64| if keep_above { v >= 0.0 } else { v <= 0.0 };
    for i in 0..p.len() {
        let j = (i + 1) % p.len();
        if inside(s[i]) {
            out.push(p[i]);
        }
        if (s[i] < 0.0 && s[j] > 0.0) || (s[i] > 0.0 && s[j] < 0.0) {
            let u = s[i] / (s[i] - s[j]);
            out.push(p[i] + (p[j] - p[i]) * u);
        }
    }
    out
}

/// Another part, as a part's triangles are cut by it.
struct Other<'a> {
    cell: &'a Cell,
    /// Whether the part being cut comes first: of two parts' coplanar outer faces, the
    /// earlier part's is kept.
    first: bool,
    /// The plane that separated the last polygon from the cell.
    hint: usize,
}

/// The pieces of convex polygon `p` (normal `normal`) outside `other`'s cell, appended to
/// `out`. `s` is scratch.
///
/// First the part of `p` inside the cell is found (clipped by every plane); then `p` is cut
/// only by the planes that bound that part, so that what is kept is in as few pieces as the
/// cut needs.
fn subtract(
    p: Vec<Vector3<f64>>,
    normal: &Vector3<f64>,
    other: &mut Other<'_>,
    tol: f64,
    s: &mut Vec<f64>,
    out: &mut Vec<Vec<Vector3<f64>>>,
) {
    let cell = other.cell;
    let range = |p: &[Vector3<f64>], (n, d): &(Vector3<f64>, f64)| {
        p.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                let x = n.dot(v) - d;
                (lo.min(x), hi.max(x))
            })
    };
    // Wholly outside one plane (touching it at most): outside the part, whole. The plane
    // that separated the last polygon is tried first (neighbouring triangles come in turn).
    let separates = |pl: &(Vector3<f64>, f64)| {
        let (lo, hi) = range(&p, pl);
        lo >= -tol && hi > tol
    };
    if cell.planes.get(other.hint).is_some_and(separates) {
        return out.push(p);
    }
    // The part inside the cell, and the planes that cut it.
    let mut inside = p.clone();
    let mut cutting: Vec<usize> = Vec::new();
    for (k, pl) in cell.planes.iter().enumerate() {
        s.clear();
        s.extend(inside.iter().map(|v| pl.0.dot(v) - pl.1));
        let (lo, hi) = s
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        if lo >= -tol && hi <= tol {
            if other.first && pl.0.dot(normal) > 0.0 {
                // On an outer face of the later part, facing the same way: on the surface.
                return out.push(p);
            }
            // On a face of the part facing into it (a shared cut face), or on one of an
            // earlier part's faces facing the same way (drawn there).
            continue;
        }
        if hi <= tol {
            continue;
        }
        if lo >= -tol {
            other.hint = k;
            return out.push(p);
        }
        inside = clip(&inside, s, false);
        cutting.push(k);
        if inside.len() < 3 {
            return out.push(p);
        }
    }
    // `p` less the inside part: cut by the planes along the inside part's edges, the pieces
    // beyond each kept.
    let mut rest = p;
    for k in cutting {
        let pl = &cell.planes[k];
        let on_edge = inside
            .iter()
            .filter(|v| (pl.0.dot(v) - pl.1).abs() <= tol)
            .count()
            >= 2;
        if !on_edge {
            continue;
        }
        s.clear();
        s.extend(rest.iter().map(|v| pl.0.dot(v) - pl.1));
        let above = clip(&rest, s, true);
        if above.len() >= 3 {
            out.push(above);
        }
        rest = clip(&rest, s, false);
        if rest.len() < 3 {
            return;
        }
    }
    // What is left is the inside part: hidden.
}

/// The parts' meshes with the pieces of their triangles inside another part removed (each
/// piece a fan of triangles; vertices rounded with `round`). A part wholly inside another
/// keeps its name and no triangles.
pub fn visible_surface(
    parts: &[MeshView],
    round: impl Fn([f64; 3]) -> [f64; 3] + Sync,
) -> Vec<MeshView> {
    let size = parts
        .iter()
        .flat_map(|m| m.vertices.iter())
        .map(|v| Vector3::from(*v).amax())
        .fold(0.0, f64::max);
    let tol = RELATIVE_TOLERANCE * size.max(1e-300);
    let cells: Vec<Cell> = parts.par_iter().map(|m| Cell::of(m, tol)).collect();
    parts
        .par_iter()
        .enumerate()
        .map(|(i, mesh)| {
            let mut others: Vec<Other> = cells
                .iter()
                .enumerate()
                .filter(|&(j, c)| j != i && c.meets(&cells[i].lo, &cells[i].hi, tol))
                .map(|(j, cell)| Other {
                    cell,
                    first: i < j,
                    hint: 0,
                })
                .collect();
            if others.is_empty() {
                return mesh.clone();
            }
            let mut vertices: Vec<[f64; 3]> = Vec::new();
            let mut triangles = Vec::new();
            // Every vertex once (by its rounded coordinates), so that neighbouring pieces
            // share their corners (and the interactive view shades across them).
            let mut index: HashMap<[u64; 3], u32> = HashMap::default();
            let mut at = |v: [f64; 3], vertices: &mut Vec<[f64; 3]>| -> u32 {
                *index.entry(v.map(f64::to_bits)).or_insert_with(|| {
                    vertices.push(v);
                    vertices.len() as u32 - 1
                })
            };
            let mut cut = false;
            let mut scratch = Vec::new();
            for t in &mesh.triangles {
                let corners = t.map(|k| Vector3::from(mesh.vertices[k as usize]));
                let (lo, hi) = (
                    corners[0].inf(&corners[1]).inf(&corners[2]),
                    corners[0].sup(&corners[1]).sup(&corners[2]),
                );
                let normal = (corners[1] - corners[0]).cross(&(corners[2] - corners[0]));
                let mut pieces = vec![corners.to_vec()];
                for other in others.iter_mut().filter(|o| o.cell.meets(&lo, &hi, tol)) {
                    let mut next = Vec::new();
                    for p in pieces {
                        subtract(p, &normal, other, tol, &mut scratch, &mut next);
                    }
                    pieces = next;
                    if pieces.is_empty() {
                        break;
                    }
                }
                // The triangle whole: its own vertices, shared with its neighbours.
                if pieces.len() == 1 && pieces[0].len() == 3 && pieces[0] == corners.to_vec() {
                    triangles.push(t.map(|k| at(mesh.vertices[k as usize], &mut vertices)));
                    continue;
                }
                cut = true;
                for p in pieces {
                    let ids: Vec<u32> = p
                        .iter()
                        .map(|v| at(round([v.x, v.y, v.z]), &mut vertices))
                        .collect();
                    for k in 1..ids.len() - 1 {
                        let tri = [ids[0], ids[k], ids[k + 1]];
                        // Corners merged by the rounding: no triangle.
                        if tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2] {
                            triangles.push(tri);
                        }
                    }
                }
            }
            if !cut {
                return mesh.clone();
            }
            MeshView {
                name: mesh.name.clone(),
                vertices,
                triangles,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed mesh of the box [lo, hi], outward.
    fn cube(name: &str, lo: [f64; 3], hi: [f64; 3]) -> MeshView {
        let v = |i: usize| {
            [
                if i & 1 == 0 { lo[0] } else { hi[0] },
                if i & 2 == 0 { lo[1] } else { hi[1] },
                if i & 4 == 0 { lo[2] } else { hi[2] },
            ]
        };
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        MeshView {
            name: name.into(),
            vertices: (0..8).map(v).collect(),
            triangles: quads
                .iter()
                .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
                .collect(),
        }
    }

    fn area(m: &MeshView) -> f64 {
        m.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| Vector3::from(m.vertices[i as usize]));
                0.5 * (b - a).cross(&(c - a)).norm()
            })
            .sum()
    }

    #[test]
    fn the_cube_mesh_is_outward() {
        let c = cube("c", [0.0; 3], [1.0; 3]);
        for t in &c.triangles {
            let [a, b, cc] = t.map(|i| Vector3::from(c.vertices[i as usize]));
            let n = (b - a).cross(&(cc - a));
            assert!(n.dot(&((a + b + cc) / 3.0 - Vector3::repeat(0.5))) > 0.0);
        }
    }

    #[test]
    fn overlapping_cubes_keep_the_surface_of_their_union() {
        // Two unit cubes overlapping by half along x: the union is a 1.5 × 1 × 1 box, of area
        // 2·1.5 + 2·1.5 + 2·1 = 8.
        let parts = [
            cube("a", [0.0; 3], [1.0; 3]),
            cube("b", [0.5, 0.0, 0.0], [1.5, 1.0, 1.0]),
        ];
        let out = visible_surface(&parts, |p| p);
        let total: f64 = out.iter().map(area).sum();
        assert!((total - 8.0).abs() < 1e-9, "{total}");
        // No kept piece is strictly inside the other cube.
        for (m, other) in [(&out[0], [0.5, 1.5]), (&out[1], [0.0, 1.0])] {
            for t in &m.triangles {
                let c = t
                    .iter()
                    .map(|&i| Vector3::from(m.vertices[i as usize]))
                    .sum::<Vector3<f64>>()
                    / 3.0;
                let inside = c.x > other[0] + 1e-9
                    && c.x < other[1] - 1e-9
                    && (0..3).skip(1).all(|k| c[k] > 1e-9 && c[k] < 1.0 - 1e-9);
                assert!(!inside, "{} keeps {c:?}", m.name);
            }
        }
    }

    #[test]
    fn a_shared_cut_face_is_dropped_and_coplanar_outer_faces_kept() {
        // Two cubes side by side sharing the face x = 1: the union is a 2 × 1 × 1 box, area 10.
        let parts = [
            cube("a", [0.0; 3], [1.0; 3]),
            cube("b", [1.0, 0.0, 0.0], [2.0, 1.0, 1.0]),
        ];
        let out = visible_surface(&parts, |p| p);
        let total: f64 = out.iter().map(area).sum();
        assert!((total - 10.0).abs() < 1e-9, "{total}");
    }

    #[test]
    fn a_part_inside_another_vanishes_and_apart_parts_are_unchanged() {
        let parts = [
            cube("big", [0.0; 3], [3.0; 3]),
            cube("small", [1.0; 3], [2.0; 3]),
            cube("far", [5.0; 3], [6.0; 3]),
        ];
        let out = visible_surface(&parts, |p| p);
        assert_eq!(out[0], parts[0]);
        assert!(out[1].triangles.is_empty());
        assert_eq!(out[2], parts[2]);
    }
}

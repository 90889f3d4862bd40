//! EPA: the penetration depth and normal of two convex shapes whose Minkowski difference
//! S = S2 − S1 contains (or nearly contains) the origin.
//!
//! # Algorithm
//!
//! The Expanding Polytope Algorithm on the *inflated* difference S_m = S + m·B0, whose support
//! map is s_S(d) + m·d̂ (eq. 9). The caller guarantees that the origin is within m/4 of S
//! (GJK hands over when |v| ≤ m/4), so the ball of radius 3m/4 about the origin lies inside
//! S_m. The initial polytope is therefore the octahedron of radius m/2 about the origin: it
//! lies in S_m and contains the origin well inside, whatever the shapes (flat, thin, touching
//! or deeply penetrating). This is what makes the touching and near-touching cases robust.
//!
//! Each iteration takes the face nearest to the origin, with outward unit normal n and plane
//! distance d_f, and the support point w of S_m in n. Since the polytope lies in S_m,
//! d_f ≤ min_{|z|=1} p_{S_m}(z) ≤ p_{S_m}(n) = nᵀw, so the depth is bracketed; the loop stops
//! when the gap nᵀw − d_f is below the absolute tolerance. This converges for curved shapes
//! too (the polytope is refined around the minimising direction). Otherwise w is added: every
//! face that sees w is removed and the horizon is re-triangulated to w.
//!
//! The result is given for S itself: by eq. (10), ρ(S1, S2) = ρ_m + m, and the normal ẑ = n
//! minimises p_S (Theorem 3); ρ is returned as −p_S(ẑ) with the exact support points of S1 in
//! −ẑ and of S2 in ẑ, so `dist = ẑᵀ(point1 − point2)` holds to rounding.

// `!(x > t)` is used on purpose: it is true for NaN as well, which sends a value spoiled by an
// invalid shape down the safe branch instead of looping on it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::gjk::MinkowskiDifference;
use crate::geometry::{Point3, UnitVector3, Vector3};
use std::collections::HashSet;

/// Tolerances of one EPA run, in the caller's length unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpaTolerances {
    /// Stop when the gap between the support value and the nearest face distance is below this.
    pub abs_tolerance: f64,
    /// The inflation radius m (the origin must be within m/4 of S).
    pub margin: f64,
    /// Iteration cap (support points added).
    pub max_iterations: u32,
}

/// The outcome of EPA, for the un-inflated difference S = S2 − S1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpaResult {
    /// ρ(S1, S2) = −p_S(ẑ).
    pub dist: f64,
    /// A certified upper bound of ρ (from the nearest face, −d_f + m); `dist ≤ upper_bound`.
    pub upper_bound: f64,
    /// ẑ, the minimising direction of p_S (from S2 towards S1).
    pub normal: UnitVector3,
    /// Witness on S1: on the supporting plane of S1 in −ẑ.
    pub point1: Point3,
    /// Witness on S2: on the supporting plane of S2 in ẑ.
    pub point2: Point3,
    /// Whether the gap fell below the tolerance (else an iteration cap or a degenerate
    /// expansion stopped it, and the best face found is returned).
    pub converged: bool,
}

#[derive(Debug, Clone, Copy)]
struct Vertex {
    /// Point of S_m.
    w: Vector3,
    /// The S1 and S2 points it came from (`None` for the initial octahedron).
    source: Option<(Point3, Point3)>,
}

#[derive(Debug, Clone, Copy)]
struct Face {
    v: [usize; 3],
    /// Outward unit normal.
    n: Vector3,
    /// Plane distance nᵀw_v0 (≥ 0 up to rounding: the origin is inside).
    dist: f64,
}

fn make_face(verts: &[Vertex], v: [usize; 3]) -> Option<Face> {
    let (a, b, c) = (verts[v[0]].w, verts[v[1]].w, verts[v[2]].w);
    let n = (b - a).cross(&(c - a));
    let len = n.norm();
    if !(len > 0.0) || !len.is_finite() {
        return None;
    }
    let n = n / len;
    // Average the three plane offsets: less sensitive to which vertex is used.
    let dist = (n.dot(&a) + n.dot(&b) + n.dot(&c)) / 3.0;
    Some(Face { v, n, dist })
}

/// Runs EPA. `diff` is S = S2 − S1; see the module documentation for the requirement on the
/// margin.
pub fn epa(diff: &MinkowskiDifference<'_>, tol: &EpaTolerances) -> EpaResult {
    let m = tol.margin;
    let r0 = 0.5 * m;
    let mut verts: Vec<Vertex> = Vec::with_capacity(64);
    for k in 0..3 {
        for s in [1.0, -1.0] {
            let mut w = Vector3::zeros();
            w[k] = s * r0;
            verts.push(Vertex { w, source: None });
        }
    }
    // Octahedron: vertices 0:+x 1:−x 2:+y 3:−y 4:+z 5:−z; faces oriented outward.
    let oct: [[usize; 3]; 8] = [
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    let mut faces: Vec<Face> = oct.iter().filter_map(|v| make_face(&verts, *v)).collect();
    let mut horizon: Vec<(usize, usize)> = Vec::with_capacity(32);
    let mut removed_edges: HashSet<(usize, usize)> = HashSet::with_capacity(64);
    let vis_eps = 1e-3 * tol.abs_tolerance;

    let mut best = faces[0];
    let mut converged = false;
    for _ in 0..tol.max_iterations {
        let Some(face) = faces
            .iter()
            .copied()
            .min_by(|a, b| a.dist.total_cmp(&b.dist))
        else {
            break;
        };
        best = face;
        let sp = diff.support(&face.n);
        let w = sp.w + face.n * m;
        let gap = face.n.dot(&w) - face.dist;
        if !(gap > tol.abs_tolerance) {
            converged = gap.is_finite();
            break;
        }
        let new_index = verts.len();
        verts.push(Vertex {
            w,
            source: Some((sp.p1, sp.p2)),
        });
        // Remove every face that sees w; the horizon is the set of their edges whose
        // reverse is not also an edge of a removed face.
        removed_edges.clear();
        let mut kept: Vec<Face> = Vec::with_capacity(faces.len() + 8);
        for f in &faces {
            if f.n.dot(&(w - verts[f.v[0]].w)) > vis_eps {
                for e in [(f.v[0], f.v[1]), (f.v[1], f.v[2]), (f.v[2], f.v[0])] {
                    removed_edges.insert(e);
                }
            } else {
                kept.push(*f);
            }
        }
        horizon.clear();
        horizon.extend(
            removed_edges
                .iter()
                .filter(|&&(a, b)| !removed_edges.contains(&(b, a)))
                .copied(),
        );
        let mut ok = !horizon.is_empty();
        for &(a, b) in &horizon {
            match make_face(&verts, [a, b, new_index]) {
                // The origin must stay inside: a face with a negative distance signals a
                // degenerate expansion.
                Some(f) if f.dist > -tol.abs_tolerance => kept.push(f),
                _ => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok {
            break;
        }
        faces = kept;
    }
    let result = finish(diff, &verts, &best, m, converged);
    polish(diff, result, tol.abs_tolerance)
}

/// Cap on the descent steps of [`polish`] (each costs one support call).
const POLISH_MAX_STEPS: usize = 200;
/// [`polish`] stops when a step would turn the normal by less than this angle (rad).
const POLISH_MIN_STEP: f64 = 1e-11;

/// Refines the normal by descent on the unit sphere, accepting only steps that decrease
/// p_S(ẑ) (so the result is never worse than EPA's). The tangential part of the support point
/// of S in ẑ is the gradient of p_S on the sphere for smooth S (a subgradient otherwise); the
/// step length is Barzilai–Borwein with halving. This recovers the accuracy of the normal
/// (EPA alone gives it to about √(tolerance / radius of curvature)) and the value when the
/// minimum is very flat (nearly concentric curved shapes, where EPA cannot close its bracket
/// within its iteration cap).
fn polish(diff: &MinkowskiDifference<'_>, start: EpaResult, abs_tolerance: f64) -> EpaResult {
    let eval = |z: &Vector3| {
        let sp = diff.support(z);
        (z.dot(&sp.w), sp)
    };
    let tangent = |w: &Vector3, z: &Vector3| w - z * w.dot(z);
    let mut z = start.normal.into_inner();
    let (mut f, mut sp) = eval(&z);
    let mut g = tangent(&sp.w, &z);
    let mut eta = 1.0 / sp.w.norm().max(abs_tolerance);
    let mut improved = false;
    for _ in 0..POLISH_MAX_STEPS {
        let g_norm = g.norm();
        if !(eta * g_norm > POLISH_MIN_STEP) {
            break;
        }
        let z_new = (z - g * eta).normalize();
        let (f_new, sp_new) = eval(&z_new);
        if f_new < f {
            let g_new = tangent(&sp_new.w, &z_new);
            let s = z_new - z;
            let y = g_new - g;
            let sy = s.dot(&y);
            eta = if sy > 0.0 {
                s.norm_squared() / sy
            } else {
                2.0 * eta
            };
            z = z_new;
            f = f_new;
            sp = sp_new;
            g = g_new;
            improved = true;
        } else {
            eta *= 0.25;
        }
    }
    if !improved || !(-f > start.dist) {
        return start;
    }
    EpaResult {
        dist: -f,
        upper_bound: start.upper_bound.max(-f),
        normal: UnitVector3::new_unchecked(z),
        point1: sp.p1,
        point2: sp.p2,
        converged: start.converged,
    }
}

fn finish(
    diff: &MinkowskiDifference<'_>,
    verts: &[Vertex],
    face: &Face,
    m: f64,
    converged: bool,
) -> EpaResult {
    let n = face.n;
    let normal = UnitVector3::new_unchecked(n);
    let s1 = diff.s1.support_point(&diff.pose1, &(-n));
    let s2 = diff.s2.support_point(&diff.pose2, &n);
    let dist = n.dot(&(s1 - s2));
    let upper_bound = (m - face.dist).max(dist);
    // Witnesses: the barycentric combination on the nearest face of the projection of the
    // origin, moved onto the supporting planes; the support points when the face still has a
    // vertex of the initial octahedron or is flat.
    let (mut point1, mut point2) = (s1, s2);
    let sources: Option<Vec<(Point3, Point3)>> = face.v.iter().map(|&i| verts[i].source).collect();
    if let (Some(src), Some(bary)) = (sources, barycentric(verts, face)) {
        let mut p1 = Vector3::zeros();
        let mut p2 = Vector3::zeros();
        for (k, (a, b)) in src.iter().enumerate() {
            p1 += a.coords * bary[k];
            p2 += b.coords * bary[k];
        }
        point1 = Point3::from(p1 + n * n.dot(&(s1.coords - p1)));
        point2 = Point3::from(p2 + n * n.dot(&(s2.coords - p2)));
    }
    EpaResult {
        dist,
        upper_bound,
        normal,
        point1,
        point2,
        converged,
    }
}

/// Barycentric coordinates (all in [0, 1]) of the projection of the origin on the face.
fn barycentric(verts: &[Vertex], face: &Face) -> Option<[f64; 3]> {
    let (a, b, c) = (verts[face.v[0]].w, verts[face.v[1]].w, verts[face.v[2]].w);
    let p = face.n * face.dist;
    let v0 = b - a;
    let v1 = c - a;
    let v2 = p - a;
    let d00 = v0.dot(&v0);
    let d01 = v0.dot(&v1);
    let d11 = v1.dot(&v1);
    let d20 = v2.dot(&v0);
    let d21 = v2.dot(&v1);
    let denom = d00 * d11 - d01 * d01;
    if !(denom > f64::EPSILON * d00 * d11) {
        return None;
    }
    let v = (d11 * d20 - d01 * d21) / denom;
    let w = (d00 * d21 - d01 * d20) / denom;
    let u = 1.0 - v - w;
    let clamp = |x: f64| x.clamp(0.0, 1.0);
    let (u, v, w) = (clamp(u), clamp(v), clamp(w));
    let s = u + v + w;
    if !(s > 0.0) {
        return None;
    }
    Some([u / s, v / s, w / s])
}

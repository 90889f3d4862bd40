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
//! minimises p_S (Theorem 3); ρ is returned as −p_S(ẑ) with points on the supporting planes of
//! S1 in −ẑ and of S2 in ẑ, so `dist = ẑᵀ(point1 − point2)` holds to rounding.
//!
//! # Refinement
//!
//! Every direction z gives a lower bound −p_S(z) ≤ ρ, so the normal can be improved after EPA
//! without losing anything. When EPA has closed its bracket, a local minimisation on the
//! sphere (gradient descent, then gradient sampling for the kinks) sharpens the normal (EPA
//! alone gives it to about √(tolerance / curvature radius)); the witness points then follow
//! from it (see [`super::witness`]).
//! When it has not within its iteration cap — curved pairs whose p_S is nearly constant around
//! the minimum, e.g. a ball nearly concentric with an ellipsoid, a cylinder or a capsule,
//! where closing the bracket would need millions of faces — the best few directions EPA
//! sampled each start a local minimisation: gradient descent, then gradient sampling, which
//! follows the ridges of kinks that cylinders, capsules, frusta and boxes give p_S.

// `!(x > t)` is used on purpose: it is true for NaN as well, which sends a value spoiled by an
// invalid shape down the safe branch instead of looping on it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::gjk::{DiffPoint, MinkowskiDifference};
use crate::geometry::{Point3, UnitVector3, Vector3};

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
    /// A point of S1 on its supporting plane in −ẑ. Not necessarily the contact when that
    /// supporting set is flat; [`super::witness::contact_witnesses`] finds the pair.
    pub point1: Point3,
    /// A point of S2 on its supporting plane in ẑ (same caveat as `point1`).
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
    // The removed faces' edges, in order (a handful: a scan finds a reverse faster than a
    // hash, and the horizon's order is the same on every run).
    let mut removed_edges: Vec<(usize, usize)> = Vec::with_capacity(64);
    let vis_eps = 1e-3 * tol.abs_tolerance;

    // The octahedron always has its 8 faces for a positive, normal margin; a margin that
    // underflows leaves none, and then the +x face stands in (never panic).
    let mut best = faces.first().copied().unwrap_or(Face {
        v: [0, 2, 4],
        n: Vector3::x(),
        dist: 0.0,
    });
    let mut converged = false;
    // (p_S(n), n) at every direction tried: the starts of the local refinement when EPA does
    // not close its bracket.
    let mut samples: Vec<(f64, Vector3)> = Vec::with_capacity(tol.max_iterations as usize);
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
        samples.push((face.n.dot(&sp.w), face.n));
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
                    if !removed_edges.contains(&e) {
                        removed_edges.push(e);
                    }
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
    if converged {
        // Certified value; only the normal may still be refined.
        let c = gradient_sampling(
            diff,
            descend(diff, &result.normal.into_inner(), tol.abs_tolerance),
            SAMPLING_INITIAL_RADIUS,
            REFINED_NORMAL_RADIUS,
        );
        return refined(result, &[c]);
    }
    // Not certified (curved shapes with a very flat minimum, e.g. nearly concentric, where EPA
    // would need a vast number of faces): refine locally from the best few, mutually distant,
    // directions sampled by EPA (see the module documentation).
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut starts: Vec<Vector3> = vec![result.normal.into_inner()];
    for (_, n) in &samples {
        if starts.len() >= REFINE_STARTS {
            break;
        }
        if starts
            .iter()
            .all(|s| s.dot(n) < REFINE_START_SEPARATION_COS)
        {
            starts.push(*n);
        }
    }
    let candidates: Vec<Candidate> = starts
        .iter()
        .map(|z0| local_minimum(diff, z0, tol.abs_tolerance))
        .collect();
    refined(result, &candidates)
}

/// Restarts of the descent and gradient-sampling pair in [`local_minimum`].
const LOCAL_RESTARTS: usize = 4;

/// A local minimum of p_S on the sphere from `z0`: gradient descent (fast on smooth parts),
/// then gradient sampling (follows ridges of kinks), restarted while the value improves (a
/// restart resets the sampling radius, which helps on curved ridges).
pub(crate) fn local_minimum(
    diff: &MinkowskiDifference<'_>,
    z0: &Vector3,
    abs_tolerance: f64,
) -> Candidate {
    let mut best = evaluate(diff, z0);
    for _ in 0..LOCAL_RESTARTS {
        let c = gradient_sampling(
            diff,
            descend(diff, &best.z, abs_tolerance),
            SAMPLING_INITIAL_RADIUS,
            SAMPLING_MIN_RADIUS,
        );
        if !(c.f < best.f) {
            break;
        }
        best = c;
    }
    best
}

/// Local refinements started when EPA does not converge (including EPA's own best face).
const REFINE_STARTS: usize = 4;
/// Cosine of the least angle between two starts of the local refinement (≈ 25°).
const REFINE_START_SEPARATION_COS: f64 = 0.9;
/// Cap on the descent steps of [`descend`] (each costs one support call).
const DESCENT_MAX_STEPS: usize = 200;
/// [`descend`] stops when a step would turn the normal by less than this angle (rad).
const DESCENT_MIN_STEP: f64 = 1e-11;

/// A direction, p_S there, and the support point that gives it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Candidate {
    pub(crate) z: Vector3,
    pub(crate) f: f64,
    pub(crate) support: DiffPoint,
}

pub(crate) fn evaluate(diff: &MinkowskiDifference<'_>, z: &Vector3) -> Candidate {
    let support = diff.support(z);
    Candidate {
        z: *z,
        f: z.dot(&support.w),
        support,
    }
}

/// The best of `candidates` if it improves on EPA's `start` (every direction z gives a lower
/// bound −p_S(z) ≤ ρ, so the largest is the closest to ρ).
fn refined(start: EpaResult, candidates: &[Candidate]) -> EpaResult {
    let Some(best) = candidates.iter().min_by(|a, b| a.f.total_cmp(&b.f)) else {
        return start;
    };
    if !(-best.f > start.dist) {
        return start;
    }
    EpaResult {
        dist: -best.f,
        upper_bound: start.upper_bound.max(-best.f),
        normal: UnitVector3::new_unchecked(best.z),
        point1: best.support.p1,
        point2: best.support.p2,
        converged: start.converged,
    }
}

/// Descent on the unit sphere, accepting only steps that decrease p_S. The tangential part of
/// the support point of S in z is the gradient of p_S on the sphere for smooth S (a
/// subgradient otherwise); the step length is Barzilai–Borwein with quartering on failure.
/// This recovers the accuracy of the normal (EPA alone gives it to about
/// √(tolerance / radius of curvature)).
pub(crate) fn descend(
    diff: &MinkowskiDifference<'_>,
    z0: &Vector3,
    abs_tolerance: f64,
) -> Candidate {
    let mut cur = evaluate(diff, z0);
    let mut g = tangential_support(&cur);
    let mut eta = 1.0 / cur.support.w.norm().max(abs_tolerance);
    for _ in 0..DESCENT_MAX_STEPS {
        if !(eta * g.norm() > DESCENT_MIN_STEP) {
            break;
        }
        let next = evaluate(diff, &(cur.z - g * eta).normalize());
        if next.f < cur.f {
            let g_next = tangential_support(&next);
            eta = barzilai_borwein(&(next.z - cur.z), &(g_next - g), eta);
            cur = next;
            g = g_next;
        } else {
            eta *= 0.25;
        }
    }
    cur
}

/// The Barzilai–Borwein step length sᵀs / sᵀy for the step s and gradient change y, or twice
/// the previous step `eta` where the curvature sᵀy is not positive.
fn barzilai_borwein(s: &Vector3, y: &Vector3, eta: f64) -> f64 {
    let sy = s.dot(y);
    if sy > 0.0 {
        s.norm_squared() / sy
    } else {
        2.0 * eta
    }
}

/// The tangential part of the support point of a candidate: the gradient of p_S on the sphere
/// where p_S is smooth, and what certifies a separated pair's normal (see
/// `general::certified_separated`).
pub(crate) fn tangential_support(c: &Candidate) -> Vector3 {
    c.support.w - c.z * c.support.w.dot(&c.z)
}

/// Drives the tangential support point towards zero from `start`: the steps of [`descend`]
/// (Barzilai–Borwein, quartered on failure), but accepting those that shorten the tangential
/// part rather than those that lower p_S, since near the minimum p_S changes by the square of
/// the tangential part and stops resolving it at about √ε of the scale. Stops once that part
/// is no longer than `stop_gradient` (same unit as the shapes) or after `max_steps` support
/// calls, and returns the candidate with the shortest one. No step turns z by more than
/// about `max_step` (rad): a start known to lie that close to the minimum, but whose support
/// point sits across a nearby kink of p_S, is not thrown far away by its large gradient.
pub(crate) fn zero_tangential_support(
    diff: &MinkowskiDifference<'_>,
    start: Candidate,
    stop_gradient: f64,
    max_step: f64,
    max_steps: usize,
) -> Candidate {
    let mut cur = start;
    let mut g = tangential_support(&cur);
    let mut g_norm2 = g.norm_squared();
    let mut eta = 1.0 / cur.support.w.norm().max(f64::MIN_POSITIVE);
    for _ in 0..max_steps {
        if !(g_norm2 > stop_gradient * stop_gradient)
            || !(eta * eta * g_norm2 > DESCENT_MIN_STEP * DESCENT_MIN_STEP)
        {
            break;
        }
        let step_norm = eta * g_norm2.sqrt();
        let step = if step_norm > max_step {
            g * (max_step / g_norm2.sqrt())
        } else {
            g * eta
        };
        let next = evaluate(diff, &(cur.z - step).normalize());
        let g_next = tangential_support(&next);
        let g_next_norm2 = g_next.norm_squared();
        if g_next_norm2 < g_norm2 {
            eta = barzilai_borwein(&(next.z - cur.z), &(g_next - g), eta);
            cur = next;
            g = g_next;
            g_norm2 = g_next_norm2;
        } else {
            eta *= 0.25;
        }
    }
    cur
}

/// An orthonormal tangent pair (u, v) at the unit vector `z`.
fn tangent_pair(z: &Vector3) -> (Vector3, Vector3) {
    let helper = if z.x.abs() < 0.6 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = z.cross(&helper).normalize();
    (u, z.cross(&u))
}

/// The point of the convex hull of 2-D points closest to the origin (exact: vertices, edges,
/// and the containment test over triangles; the sets here have at most 7 points).
fn min_norm_2d(g: &[[f64; 2]]) -> [f64; 2] {
    let norm2 = |p: [f64; 2]| p[0] * p[0] + p[1] * p[1];
    let mut best = g[0];
    for (i, &a) in g.iter().enumerate() {
        if norm2(a) < norm2(best) {
            best = a;
        }
        for &b in &g[i + 1..] {
            let ab = [b[0] - a[0], b[1] - a[1]];
            let len2 = norm2(ab);
            if len2 > 0.0 {
                let t = (-(a[0] * ab[0] + a[1] * ab[1]) / len2).clamp(0.0, 1.0);
                let p = [a[0] + t * ab[0], a[1] + t * ab[1]];
                if norm2(p) < norm2(best) {
                    best = p;
                }
            }
        }
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    for i in 0..g.len() {
        for j in i + 1..g.len() {
            for k in j + 1..g.len() {
                let (a, b, c) = (g[i], g[j], g[k]);
                let o = [0.0, 0.0];
                let (d1, d2, d3) = (cross(a, b, o), cross(b, c, o), cross(c, a, o));
                let has_neg = d1 < 0.0 || d2 < 0.0 || d3 < 0.0;
                let has_pos = d1 > 0.0 || d2 > 0.0 || d3 > 0.0;
                if !(has_neg && has_pos) {
                    return [0.0, 0.0];
                }
            }
        }
    }
    best
}

/// Cap on the iterations of [`gradient_sampling`].
const SAMPLING_MAX_ITERATIONS: usize = 400;
/// Initial sampling radius of [`gradient_sampling`] (rad).
pub(crate) const SAMPLING_INITIAL_RADIUS: f64 = 1e-2;
/// Final sampling radius (rad) when only the normal of a certified ρ is refined (after EPA
/// converged, or GJK closed its bracket): the normal is then accurate to about this angle,
/// well below what the witness points need (see [`super::witness`]).
pub(crate) const REFINED_NORMAL_RADIUS: f64 = 1e-8;
/// [`gradient_sampling`] stops when its sampling radius falls below this (rad).
const SAMPLING_MIN_RADIUS: f64 = 1e-11;

/// Gradient sampling (Burke, Lewis and Overton) on the unit sphere, for p_S with kinks (the
/// ridge of a cylinder's or a capsule's support function, where a gradient step stalls): the
/// gradients (tangential support points) at z and at six points at radius ε around it are
/// collected in the tangent plane at z, the step direction is minus the least-norm element of
/// their convex hull (along the ridge when z sits on it), with a backtracking line search;
/// ε shrinks ×0.1 whenever no sufficient decrease is found, from `initial_radius` until it
/// falls below `final_radius` (rad).
pub(crate) fn gradient_sampling(
    diff: &MinkowskiDifference<'_>,
    start: Candidate,
    initial_radius: f64,
    final_radius: f64,
) -> Candidate {
    let mut cur = start;
    let mut eps = initial_radius;
    let mut last_step: f64 = 0.0;
    for _ in 0..SAMPLING_MAX_ITERATIONS {
        if eps < final_radius {
            break;
        }
        let (u, v) = tangent_pair(&cur.z);
        let project = |c: &Candidate| [c.support.w.dot(&u), c.support.w.dot(&v)];
        let mut grads = [[0.0; 2]; 7];
        grads[0] = project(&cur);
        for (k, g) in grads.iter_mut().enumerate().skip(1) {
            let angle = (k as f64 - 1.0) * std::f64::consts::PI / 3.0 + 0.1;
            let z = (cur.z + (u * angle.cos() + v * angle.sin()) * eps).normalize();
            *g = project(&evaluate(diff, &z));
        }
        let d = min_norm_2d(&grads);
        let d_norm = d[0].hypot(d[1]);
        if !(d_norm > 0.0) {
            eps *= 0.1;
            continue;
        }
        let dir = -(u * d[0] + v * d[1]) / d_norm;
        // Armijo backtracking from a few ε, or from twice the last accepted step (so steps
        // along a ridge can grow beyond the sampling radius).
        let mut t = (4.0 * eps).max(2.0 * last_step);
        let mut moved = false;
        while t > 1e-3 * eps {
            let trial = evaluate(diff, &(cur.z + dir * t).normalize());
            if trial.f < cur.f - 1e-4 * t * d_norm {
                cur = trial;
                moved = true;
                break;
            }
            t *= 0.5;
        }
        last_step = if moved { t } else { 0.0 };
        if !moved {
            eps *= 0.1;
        }
    }
    cur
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
    let s1 = diff.support1(&(-n));
    let s2 = diff.support2(&n);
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

//! GJK: the distance from the origin to the Minkowski difference S = S2 − S1 of two convex
//! shapes, with witness points on both shapes.
//!
//! # Algorithm
//!
//! Gilbert–Johnson–Keerthi on the support map of S (Theorem 4, part 1:
//! s_S(d) = s_{S2}(d) − s_{S1}(−d)). A simplex of at most four support points of S is kept;
//! each iteration replaces the current point v by the point of the simplex closest to the
//! origin (a Voronoi-region sub-algorithm on the segment, triangle and tetrahedron, with an
//! explicit fall-back for flat simplices), then adds the support point w of S in direction −v.
//!
//! After every support call the distance is bracketed (Theorem 3):
//! v̂ᵀw ≤ ρ(S1, S2) ≤ |v| (the upper bound because v ∈ S, the lower bound because
//! −p_S(−v̂) = v̂ᵀw). The loop stops as soon as the bracket is narrower than the absolute
//! tolerance (or a given fraction of |v|, for a coarse run; [`GjkRun`] resumes it), when |v| falls below the hand-over distance (the origin is then within that
//! distance of S: penetration, touching or near touching, which EPA resolves), when a
//! tetrahedron contains the origin, or when no progress is made (the bracket is then limited
//! by rounding).
//!
//! The witness points are the barycentric combinations, with the weights of v, of the S1 and
//! S2 points that produced the simplex vertices.

// `!(x > t)` is used on purpose: it is true for NaN as well, which sends a value spoiled by an
// invalid shape down the safe branch instead of looping on it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::geometry::{ConvexShape, Isometry3, Point3, Vector3};
type Matrix3 = nalgebra::Matrix3<f64>;

/// A support point of the Minkowski difference S = S2 − S1 and the two points that make it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiffPoint {
    /// `p2 − p1`, a point of S.
    pub w: Vector3,
    /// The point of S1 (support point of S1 in −d).
    pub p1: Point3,
    /// The point of S2 (support point of S2 in d).
    pub p2: Point3,
}

/// The Minkowski difference S = S2 − S1 of two shapes, seen through its support map, in the
/// local frame of S1 (S2 placed by `s2_in_s1`). Working in S1's frame keeps the coordinates
/// small when the pair is far from the world origin and saves one transform per support call.
#[derive(Debug, Clone, Copy)]
pub struct MinkowskiDifference<'a> {
    /// The first shape S1 (at the identity).
    pub s1: &'a dyn ConvexShape,
    /// The second shape S2.
    pub s2: &'a dyn ConvexShape,
    /// Rotation of S2 in S1's frame, as a matrix (cheaper to apply than the quaternion).
    rot2: Matrix3,
    /// Translation of S2 in S1's frame.
    t2: Vector3,
}

impl<'a> MinkowskiDifference<'a> {
    /// The difference S2 − S1 with S2 placed at `s2_in_s1` in the frame of S1.
    pub fn new(s1: &'a dyn ConvexShape, s2: &'a dyn ConvexShape, s2_in_s1: &Isometry3) -> Self {
        Self {
            s1,
            s2,
            rot2: s2_in_s1.rotation.to_rotation_matrix().into_inner(),
            t2: s2_in_s1.translation.vector,
        }
    }

    /// The position of S2's local origin in S1's frame.
    pub fn centre_offset(&self) -> Vector3 {
        self.t2
    }

    /// The same difference with S2 translated by `offset` (S1's frame).
    pub fn with_offset(&self, offset: &Vector3) -> Self {
        Self {
            t2: self.t2 + offset,
            ..*self
        }
    }

    /// The support point of S1 in direction `dir` (S1's frame).
    #[inline]
    pub fn support1(&self, dir: &Vector3) -> Point3 {
        self.s1.local_support_point(dir)
    }

    /// The support point of S2 in direction `dir` (S1's frame).
    #[inline]
    pub fn support2(&self, dir: &Vector3) -> Point3 {
        let local = self.s2.local_support_point(&self.rot2.tr_mul(dir));
        Point3::from(self.rot2 * local.coords + self.t2)
    }

    /// The support point of S2 − S1 in direction `dir` (non-zero, need not be unit length).
    #[inline]
    pub fn support(&self, dir: &Vector3) -> DiffPoint {
        let p1 = self.support1(&(-dir));
        let p2 = self.support2(dir);
        DiffPoint { w: p2 - p1, p1, p2 }
    }
}

/// Why GJK stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GjkOutcome {
    /// The shapes are separated by more than the hand-over distance. `dist` is |v| (an upper
    /// bound of ρ), `lower_bound` the best lower bound v̂ᵀw seen; `point1`, `point2` are the
    /// witness points, `point2 − point1 = v`.
    Separated {
        /// |v|, the computed separation distance.
        dist: f64,
        /// A certified lower bound of the separation distance.
        lower_bound: f64,
        /// Witness point on S1.
        point1: Point3,
        /// Witness point on S2.
        point2: Point3,
    },
    /// The origin lies within the hand-over distance of S (or inside S): the shapes touch,
    /// penetrate, or nearly touch.
    Close,
}

/// Tolerances of one GJK run, in the caller's length unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GjkTolerances {
    /// Stop when |v| − v̂ᵀw is below this (absolute distance tolerance).
    pub abs_tolerance: f64,
    /// Stop as well when |v| − v̂ᵀw is below this fraction of |v| (dimensionless; 0 to rely on
    /// `abs_tolerance` alone). A coarse run that another method finishes sets it.
    pub rel_tolerance: f64,
    /// Report [`GjkOutcome::Close`] as soon as |v| is below this.
    pub handover: f64,
    /// Iteration cap (over the whole run, resumed or not).
    pub max_iterations: u32,
}

/// Runs GJK on the Minkowski difference, starting in direction `initial_dir` (non-zero).
pub fn gjk(
    diff: &MinkowskiDifference<'_>,
    initial_dir: &Vector3,
    tol: &GjkTolerances,
) -> GjkOutcome {
    GjkRun::new(diff, initial_dir).run(diff, tol)
}

/// The state of a GJK run, which can be resumed with tighter tolerances: a coarse run
/// followed by a fine one costs the same support calls as the fine run alone.
#[derive(Debug, Clone, Copy)]
pub struct GjkRun {
    simplex: Simplex,
    v: Vector3,
    lower_bound: f64,
    iterations: u32,
}

impl GjkRun {
    /// A run whose first support point is that of the difference in `initial_dir` (non-zero).
    pub fn new(diff: &MinkowskiDifference<'_>, initial_dir: &Vector3) -> Self {
        let first = diff.support(initial_dir);
        Self {
            simplex: Simplex::single(first),
            v: first.w,
            lower_bound: f64::NEG_INFINITY,
            iterations: 0,
        }
    }

    /// Iterates until one of the stopping rules of the module documentation holds for `tol`,
    /// from wherever the run stands.
    pub fn run(&mut self, diff: &MinkowskiDifference<'_>, tol: &GjkTolerances) -> GjkOutcome {
        while self.iterations < tol.max_iterations {
            let v_norm = self.v.norm();
            if !(v_norm > tol.handover) {
                // Also catches a NaN norm, which only invalid shapes can produce.
                return GjkOutcome::Close;
            }
            let bracket_tolerance = tol.abs_tolerance.max(tol.rel_tolerance * v_norm);
            if v_norm - self.lower_bound <= bracket_tolerance {
                // Already closed by an earlier, coarser pass over the same support points.
                return self.simplex.separated(v_norm, self.lower_bound);
            }
            self.iterations += 1;
            let w = diff.support(&(-self.v));
            let lower = self.v.dot(&w.w) / v_norm;
            self.lower_bound = self.lower_bound.max(lower);
            if v_norm - self.lower_bound <= bracket_tolerance {
                return self.simplex.separated(v_norm, self.lower_bound);
            }
            if self.simplex.contains(&w.w) {
                // The new point is already a vertex: rounding limits further progress.
                return self.simplex.separated(v_norm, self.lower_bound);
            }
            match self.simplex.closest_with(w) {
                None => return GjkOutcome::Close,
                Some((sub, v_next)) => {
                    if v_next.norm_squared() >= v_norm * v_norm {
                        // No progress (rounding): keep the previous, consistent simplex.
                        return self.simplex.separated(v_norm, self.lower_bound);
                    }
                    self.simplex.keep(&sub);
                    self.v = v_next;
                }
            }
        }
        let v_norm = self.v.norm();
        if v_norm > tol.handover {
            self.simplex.separated(v_norm, self.lower_bound.min(v_norm))
        } else {
            GjkOutcome::Close
        }
    }
}

/// At most four support points of S, with the barycentric weights of the current closest point.
#[derive(Debug, Clone, Copy)]
struct Simplex {
    pts: [DiffPoint; 4],
    bary: [f64; 4],
    len: usize,
}

impl Simplex {
    fn single(p: DiffPoint) -> Self {
        Self {
            pts: [p; 4],
            bary: [1.0, 0.0, 0.0, 0.0],
            len: 1,
        }
    }

    fn contains(&self, w: &Vector3) -> bool {
        self.pts[..self.len].iter().any(|p| p.w == *w)
    }

    fn separated(&self, dist: f64, lower_bound: f64) -> GjkOutcome {
        let mut p1 = Vector3::zeros();
        let mut p2 = Vector3::zeros();
        for i in 0..self.len {
            p1 += self.pts[i].p1.coords * self.bary[i];
            p2 += self.pts[i].p2.coords * self.bary[i];
        }
        GjkOutcome::Separated {
            dist,
            lower_bound: lower_bound.min(dist),
            point1: Point3::from(p1),
            point2: Point3::from(p2),
        }
    }

    /// The face closest to the origin of the simplex with `w` appended, and its closest point
    /// (`None` if that tetrahedron contains the origin). The simplex itself is unchanged: `w`
    /// goes to the scratch slot past `len`, so no copy is needed to keep the old simplex when
    /// the new point brings no progress.
    fn closest_with(&mut self, w: DiffPoint) -> Option<(Sub, Vector3)> {
        debug_assert!(self.len < 4);
        self.pts[self.len] = w;
        let pts = &self.pts;
        let sub = match self.len + 1 {
            1 => Sub::vertex(0),
            2 => segment([0, 1], pts),
            3 => triangle([0, 1, 2], pts),
            _ => tetrahedron(pts)?,
        };
        Some((sub, sub.point(pts)))
    }

    /// Keeps only the vertices of `sub`, with its weights. Its indices are increasing, so the
    /// vertices can be moved down in place.
    fn keep(&mut self, sub: &Sub) {
        for k in 0..sub.len {
            debug_assert!(sub.idx[k] >= k);
            self.pts[k] = self.pts[sub.idx[k]];
            self.bary[k] = sub.bary[k];
        }
        self.len = sub.len;
    }
}

/// A sub-simplex (indices into the parent) and the barycentric weights of its closest point.
#[derive(Debug, Clone, Copy)]
struct Sub {
    idx: [usize; 4],
    bary: [f64; 4],
    len: usize,
}

impl Sub {
    fn vertex(i: usize) -> Self {
        Self {
            idx: [i, 0, 0, 0],
            bary: [1.0, 0.0, 0.0, 0.0],
            len: 1,
        }
    }
    fn edge(i: usize, j: usize, t: f64) -> Self {
        Self {
            idx: [i, j, 0, 0],
            bary: [1.0 - t, t, 0.0, 0.0],
            len: 2,
        }
    }
    fn point(&self, pts: &[DiffPoint; 4]) -> Vector3 {
        (0..self.len).fold(Vector3::zeros(), |acc, k| {
            acc + pts[self.idx[k]].w * self.bary[k]
        })
    }
}

fn segment([i, j]: [usize; 2], pts: &[DiffPoint; 4]) -> Sub {
    let a = pts[i].w;
    let ab = pts[j].w - a;
    let denom = ab.norm_squared();
    let t = -a.dot(&ab);
    if t <= 0.0 || denom <= 0.0 {
        Sub::vertex(i)
    } else if t >= denom {
        Sub::vertex(j)
    } else {
        Sub::edge(i, j, t / denom)
    }
}

/// Closest point of a triangle to the origin (Voronoi regions, after Ericson, "Real-Time
/// Collision Detection", 5.1.5), with a fall-back to the edges when the triangle is flat.
fn triangle([i, j, k]: [usize; 3], pts: &[DiffPoint; 4]) -> Sub {
    let (a, b, c) = (pts[i].w, pts[j].w, pts[k].w);
    let ab = b - a;
    let ac = c - a;
    let d1 = -ab.dot(&a);
    let d2 = -ac.dot(&a);
    if d1 <= 0.0 && d2 <= 0.0 {
        return Sub::vertex(i);
    }
    let d3 = -ab.dot(&b);
    let d4 = -ac.dot(&b);
    if d3 >= 0.0 && d4 <= d3 {
        return Sub::vertex(j);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return Sub::edge(i, j, d1 / (d1 - d3));
    }
    let d5 = -ab.dot(&c);
    let d6 = -ac.dot(&c);
    if d6 >= 0.0 && d5 <= d6 {
        return Sub::vertex(k);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return Sub::edge(i, k, d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return Sub::edge(j, k, (d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let sum = va + vb + vc;
    // A flat (collinear) triangle has sum ≈ 0: the closest point is then on an edge.
    let area2 = ab.cross(&ac).norm_squared();
    if !(sum > 0.0) || area2 <= f64::EPSILON * ab.norm_squared() * ac.norm_squared() {
        return best_of(
            &[
                segment([i, j], pts),
                segment([i, k], pts),
                segment([j, k], pts),
            ],
            pts,
        );
    }
    let v = vb / sum;
    let w = vc / sum;
    Sub {
        idx: [i, j, k, 0],
        bary: [1.0 - v - w, v, w, 0.0],
        len: 3,
    }
}

fn best_of(cands: &[Sub], pts: &[DiffPoint; 4]) -> Sub {
    let mut best = cands[0];
    let mut best_d = best.point(pts).norm_squared();
    for c in &cands[1..] {
        let d = c.point(pts).norm_squared();
        if d < best_d {
            best = *c;
            best_d = d;
        }
    }
    best
}

/// Closest point of a tetrahedron to the origin, or `None` if the origin is inside it.
fn tetrahedron(pts: &[DiffPoint; 4]) -> Option<Sub> {
    let (a, b, c, d) = (pts[0].w, pts[1].w, pts[2].w, pts[3].w);
    let vol = (b - a).cross(&(c - a)).dot(&(d - a));
    let scale = (b - a).norm().max((c - a).norm()).max((d - a).norm());
    let flat = !(vol.abs() > 1e3 * f64::EPSILON * scale * scale * scale);
    // Faces with the vertex opposite to each.
    let faces: [([usize; 3], usize); 4] = [
        ([0, 1, 2], 3),
        ([0, 1, 3], 2),
        ([0, 2, 3], 1),
        ([1, 2, 3], 0),
    ];
    let mut best: Option<(Sub, f64)> = None;
    for (f, opp) in faces {
        let (p, q, r) = (pts[f[0]].w, pts[f[1]].w, pts[f[2]].w);
        let n = (q - p).cross(&(r - p));
        let side_origin = -n.dot(&p);
        let side_opp = n.dot(&(pts[opp].w - p));
        // The origin is outside this face if it lies on the other side from the opposite vertex.
        if flat || side_origin * side_opp <= 0.0 {
            let s = triangle(f, pts);
            let dist = s.point(pts).norm_squared();
            if best.is_none_or(|(_, bd)| dist < bd) {
                best = Some((s, dist));
            }
        }
    }
    best.map(|(s, _)| s)
}

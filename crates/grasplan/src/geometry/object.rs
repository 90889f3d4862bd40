//! Objects: finite unions of (optionally rounded) convex parts, eq. (7) and (11).

use std::sync::Arc;

use super::query::ball::{ball_vs_support_map, contact_from_projection};
use super::shapes::check_non_negative;
use super::transformed::check_pose;
use super::{
    Contact, ConvexShape, GeometryError, Isometry3, Point3, PointProjection, UnitVector3, Vector3,
};

/// One convex part of an object: `shape` placed at `pose` in the object frame and rounded by
/// `rounding` (the spherical extension S^r of eq. 9).
#[derive(Debug, Clone)]
pub struct Part {
    /// A name for reports, e.g. "sphere" or "cone".
    pub name: String,
    /// The convex core, in its own frame.
    pub shape: Arc<dyn ConvexShape>,
    /// `object_from_part`: the part's frame in the object frame.
    pub pose: Isometry3,
    /// The spherical extension radius r ≥ 0 (caller's length unit) added around the core.
    pub rounding: f64,
}

impl Part {
    /// A part; errors if the pose is not finite or the rounding is negative or not finite.
    pub fn new(
        name: impl Into<String>,
        shape: Arc<dyn ConvexShape>,
        pose: Isometry3,
        rounding: f64,
    ) -> Result<Self, GeometryError> {
        check_pose("part", &pose)?;
        check_non_negative("part", "rounding", rounding)?;
        Ok(Self {
            name: name.into(),
            shape,
            pose,
            rounding,
        })
    }

    /// The support function of the rounded part in the object frame:
    /// p(z) = p_core(Rᵀz) + zᵀt + r‖z‖.
    #[inline]
    pub fn support_function(&self, dir: &Vector3) -> f64 {
        self.shape.support_function(&self.pose, dir) + self.rounding * dir.norm()
    }

    /// The exact signed distance of a point (object frame) to the rounded part, if the core
    /// has an exact point distance.
    #[inline]
    pub fn point_signed_distance(&self, point: &Point3) -> Option<PointProjection> {
        let local = self.pose.inverse_transform_point(point);
        let p = self.shape.local_point_signed_distance(&local)?;
        let normal = self.pose.rotation * p.normal;
        Some(PointProjection {
            dist: p.dist - self.rounding,
            point: self.pose * p.point + normal.into_inner() * self.rounding,
            normal,
        })
    }
}

/// Relative tolerance of [`Object::first_hit`]: a ray point whose signed distance to a part is
/// at most this times the object's bounding radius is on the part.
pub const RAY_HIT_TOLERANCE: f64 = 1e-12;

/// Newton steps per part in [`Object::first_hit`] before a ray is taken to miss the part
/// (only a ray grazing a part tangentially converges slowly).
pub const RAY_MAX_ITERATIONS: usize = 100;

/// Where a ray first meets an object ([`Object::first_hit`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// The ray parameter: the hit is `origin + t · dir` (length unit).
    pub t: f64,
    /// The hit point (object frame).
    pub point: Point3,
    /// Index into [`Object::parts`] of the part hit.
    pub part: usize,
    /// The part's outward unit normal at the hit.
    pub normal: UnitVector3,
}

/// The signed distance of a ball to an object, with the part that attains it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectContact {
    /// Index into [`Object::parts`] of the nearest (or most penetrated) part.
    pub part: usize,
    /// ρ(ball, part) with S1 = the ball and S2 = the part, in the object frame: `point2` on the
    /// rounded part's surface, `point1 = center − radius·normal` on the ball, `normal` the
    /// part's outward normal at `point2`.
    pub contact: Contact,
}

/// A union of convex parts (eq. 11), in its own frame (the object frame).
#[derive(Debug, Clone)]
pub struct Object {
    parts: Vec<Part>,
    /// Per part: its pose is the identity (the paper's objects), so queries skip the
    /// frame changes.
    identity_pose: Vec<bool>,
    /// Per part: a ball (centre, radius) in the object frame that contains the rounded part
    /// (about its bounding box), for culling in [`Object::ball_contact`].
    bounds: Vec<(Point3, f64)>,
}

/// Objects with at least this many parts cull parts by their bounding balls in
/// [`Object::ball_contact`]; smaller ones (the paper's) scan every part.
pub const CULL_MIN_PARTS: usize = 4;

/// The centre and half extents of the axis-aligned bounding box of a convex set with
/// support function `h`: cᵢ = (h(eᵢ) − h(−eᵢ)) / 2, halfᵢ = (h(eᵢ) + h(−eᵢ)) / 2.
fn support_box(h: impl Fn(&Vector3) -> f64) -> (Point3, Vector3) {
    let mut centre = Vector3::zeros();
    let mut half = Vector3::zeros();
    for i in 0..3 {
        let mut e = Vector3::zeros();
        e[i] = 1.0;
        let (hi, lo) = (h(&e), -h(&-e));
        centre[i] = 0.5 * (hi + lo);
        half[i] = 0.5 * (hi - lo);
    }
    (Point3::from(centre), half)
}

impl Object {
    /// An object from its parts; errors with [`GeometryError::EmptyObject`] if there are none.
    pub fn new(parts: Vec<Part>) -> Result<Self, GeometryError> {
        if parts.is_empty() {
            return Err(GeometryError::EmptyObject);
        }
        let identity_pose = parts
            .iter()
            .map(|p| p.pose == Isometry3::identity())
            .collect();
        let bounds = parts
            .iter()
            .map(|p| {
                let (c, h) = support_box(|d| p.support_function(d));
                // Outward rounding of the radius: the ball must contain the box.
                (c, h.norm() * (1.0 + 1e-12))
            })
            .collect();
        Ok(Self {
            parts,
            identity_pose,
            bounds,
        })
    }

    /// The parts.
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    /// The support function of the union in the object frame: the max over the parts
    /// (Theorem 4, part 3), each with its rounding r‖z‖ added (eq. 9).
    pub fn support_function(&self, dir: &Vector3) -> f64 {
        self.parts
            .iter()
            .map(|p| p.support_function(dir))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The radius of a ball centred at the object origin that contains the object.
    pub fn bounding_radius(&self) -> f64 {
        self.parts
            .iter()
            .map(|p| p.pose.translation.vector.norm() + p.shape.bounding_radius() + p.rounding)
            .fold(0.0, f64::max)
    }

    /// ρ(ball, O) by eq. (12) with S1 = the ball, S2 = the object: min over parts of
    /// (exact signed distance of the centre to the part's core) − part.rounding − radius.
    ///
    /// `center` is in the object frame, `radius` ≥ 0 in the object's length unit. Parts whose
    /// core has no exact point distance are answered by
    /// [`ball_vs_support_map`]. Ties go to the
    /// lower part index. No allocation.
    pub fn ball_contact(&self, center: &Point3, radius: f64) -> ObjectContact {
        if self.parts.len() >= CULL_MIN_PARTS {
            return self.ball_contact_culled(center, radius);
        }
        let mut best = ObjectContact {
            part: 0,
            contact: self.part_ball_contact(0, center, radius),
        };
        for i in 1..self.parts.len() {
            let c = self.part_ball_contact(i, center, radius);
            if c.dist < best.contact.dist {
                best = ObjectContact {
                    part: i,
                    contact: c,
                };
            }
        }
        best
    }

    /// [`Object::ball_contact`] for many parts, with the same result: the signed distance of
    /// a point to a set inside the ball (c, R) is at least |p − c| − R (outside and inside
    /// alike), so a part whose bound exceeds the best distance found cannot be the minimum,
    /// nor tie with it. The part with the least bound is evaluated first, then the others in
    /// index order; ties go to the lower index, as in the plain scan.
    fn ball_contact_culled(&self, center: &Point3, radius: f64) -> ObjectContact {
        let bound = |i: usize| {
            let (c, r) = &self.bounds[i];
            (center - c).norm() - r - radius
        };
        let mut first = 0;
        let mut first_bound = bound(0);
        for i in 1..self.parts.len() {
            let b = bound(i);
            if b < first_bound {
                first = i;
                first_bound = b;
            }
        }
        let mut best = ObjectContact {
            part: first,
            contact: self.part_ball_contact(first, center, radius),
        };
        for i in 0..self.parts.len() {
            // NaN bounds are evaluated (never culled).
            if i == first || bound(i) > best.contact.dist {
                continue;
            }
            let c = self.part_ball_contact(i, center, radius);
            if c.dist < best.contact.dist || (c.dist == best.contact.dist && i < best.part) {
                best = ObjectContact {
                    part: i,
                    contact: c,
                };
            }
        }
        best
    }

    /// The centre of the object's axis-aligned bounding box, from the support function:
    /// cᵢ = (p(eᵢ) − p(−eᵢ)) / 2, and the box's half extents.
    pub fn bounding_box(&self) -> (Point3, Vector3) {
        support_box(|d| self.support_function(d))
    }

    /// The first point where the ray `origin + t · dir`, 0 ≤ t ≤ `t_max`, meets the object,
    /// or `None` if it misses. `dir` must be a unit vector and `origin` outside the object.
    ///
    /// Part by part: the signed distance f(t) of the ray point to a convex part is a convex
    /// function of t, so Newton's method from t = 0, t ← t + f / (−f′) with f′ = nᵀdir (n the
    /// part's outward normal at the closest point), never passes the first root and converges
    /// to it (quadratically where the ray crosses the surface); when f′ ≥ 0 the distance can
    /// only grow and the ray misses the part. That holds for exact distances; a part whose
    /// reported outside distance or normal is off (a closest-point search that stops short of
    /// the minimum) can make a step land inside the part, so a step that lands deeper than
    /// the tolerance is taken back by bisection between the last point outside and it (f
    /// changes sign there once, being convex). The hit is the nearest over the parts (ties to
    /// the lower index); then, as a second guard, if the hit lies inside another part (whose
    /// descent stopped early), the first root of that part before it is found by bisection
    /// the same way, until the hit lies inside no part. The hit is on the union's surface
    /// within [`RAY_HIT_TOLERANCE`] × the bounding radius.
    pub fn first_hit(&self, origin: &Point3, dir: &UnitVector3, t_max: f64) -> Option<RayHit> {
        let tol = RAY_HIT_TOLERANCE * self.bounding_radius();
        let mut best: Option<RayHit> = None;
        for i in 0..self.parts.len() {
            let limit = best.map_or(t_max, |b| b.t);
            if let Some(hit) = self.part_first_hit(i, origin, dir, limit, tol) {
                if best.is_none_or(|b| hit.t < b.t) {
                    best = Some(hit);
                }
            }
        }
        // Every part's first root lies at or after the hit: none contains the hit point.
        for _ in 0..self.parts.len() {
            let b = best?;
            let inside = (0..self.parts.len())
                .filter(|&j| j != b.part)
                .map(|j| (j, self.part_ball_contact(j, &b.point, 0.0)))
                .find(|(_, c)| c.dist < -tol);
            let Some((j, _)) = inside else { break };
            best = Some(self.bisect_hit(j, origin, dir, 0.0, b.t, tol));
        }
        best
    }

    /// The first root of part `i` along the ray before `t_limit` (see [`Self::first_hit`]).
    fn part_first_hit(
        &self,
        i: usize,
        origin: &Point3,
        dir: &UnitVector3,
        t_limit: f64,
        tol: f64,
    ) -> Option<RayHit> {
        let mut t = 0.0;
        let mut t_prev = 0.0;
        for _ in 0..RAY_MAX_ITERATIONS {
            let x = origin + dir.into_inner() * t;
            let c = self.part_ball_contact(i, &x, 0.0);
            if c.dist < -tol && t > 0.0 {
                // The step went past the surface: the root is in (t_prev, t).
                return Some(self.bisect_hit(i, origin, dir, t_prev, t, tol));
            }
            if c.dist <= tol {
                return Some(RayHit {
                    t,
                    point: x,
                    part: i,
                    normal: c.normal,
                });
            }
            let slope = c.normal.dot(dir);
            // Not descending (or NaN): the distance cannot reach zero ahead.
            if slope >= 0.0 || slope.is_nan() {
                return None;
            }
            t_prev = t;
            t += c.dist / -slope;
            if t > t_limit || t.is_nan() {
                return None;
            }
        }
        None
    }

    /// The root of part `i`'s signed distance along the ray in (`lo`, `hi`), where it is
    /// positive at `lo` and below −`tol` at `hi`, by bisection to within `tol` (or, if the
    /// bracket shrinks to one ulp first, its inner end `hi`).
    fn bisect_hit(
        &self,
        i: usize,
        origin: &Point3,
        dir: &UnitVector3,
        mut lo: f64,
        mut hi: f64,
        tol: f64,
    ) -> RayHit {
        let at = |t: f64| {
            let x = origin + dir.into_inner() * t;
            (x, self.part_ball_contact(i, &x, 0.0))
        };
        // 200 halvings take any bracket below one ulp of its ends.
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let (x, c) = at(mid);
            if c.dist.abs() <= tol {
                return RayHit {
                    t: mid,
                    point: x,
                    part: i,
                    normal: c.normal,
                };
            }
            if c.dist > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (x, c) = at(hi);
        RayHit {
            t: hi,
            point: x,
            part: i,
            normal: c.normal,
        }
    }

    /// ρ(S1, O) for any convex shape S1 placed at `pose` (object frame), by eq. (12) on the
    /// general path (GJK/EPA, [`signed_distance_rounded`](super::query::general::signed_distance_rounded)):
    /// min over parts of ρ(S1, core) − rounding. Ties go to the lower part index.
    pub fn shape_contact(
        &self,
        shape: &dyn ConvexShape,
        pose: &Isometry3,
        settings: &super::query::general::DistanceSettings,
    ) -> ObjectContact {
        let contact = |i: usize| {
            let part = &self.parts[i];
            super::query::general::signed_distance_rounded(
                shape,
                pose,
                0.0,
                &*part.shape,
                &part.pose,
                part.rounding,
                settings,
            )
        };
        if self.parts.len() >= CULL_MIN_PARTS {
            // As `ball_contact_culled`, with the shape's bounding ball about its origin.
            let centre = Point3::from(pose.translation.vector);
            let radius = shape.bounding_radius();
            let bound = |i: usize| {
                let (c, r) = &self.bounds[i];
                (centre - c).norm() - r - radius
            };
            let first = (0..self.parts.len())
                .min_by(|&a, &b| bound(a).total_cmp(&bound(b)))
                .expect("an object has at least one part");
            let mut best = ObjectContact {
                part: first,
                contact: contact(first),
            };
            for i in 0..self.parts.len() {
                if i == first || bound(i) > best.contact.dist {
                    continue;
                }
                let c = contact(i);
                if c.dist < best.contact.dist || (c.dist == best.contact.dist && i < best.part) {
                    best = ObjectContact {
                        part: i,
                        contact: c,
                    };
                }
            }
            return best;
        }
        let mut best: Option<ObjectContact> = None;
        for i in 0..self.parts.len() {
            let c = contact(i);
            if best.as_ref().is_none_or(|b| c.dist < b.contact.dist) {
                best = Some(ObjectContact {
                    part: i,
                    contact: c,
                });
            }
        }
        best.expect("an object has at least one part")
    }

    /// A lower bound of ρ(S1, O) for a convex shape S1 at `pose` where it is positive, and
    /// −∞ where S1 is within `handover` of a part (touching, penetrating or nearly touching):
    /// GJK alone ([`separation_lower_bound`](super::query::general::separation_lower_bound)),
    /// the parts culled by bounding balls as in [`Self::shape_contact`].
    pub fn shape_clearance(
        &self,
        shape: &dyn ConvexShape,
        pose: &Isometry3,
        handover: f64,
        settings: &super::query::general::DistanceSettings,
    ) -> f64 {
        let centre = Point3::from(pose.translation.vector);
        let radius = shape.bounding_radius();
        let bound = |i: usize| {
            let (c, r) = &self.bounds[i];
            (centre - c).norm() - r - radius
        };
        let clearance = |i: usize| {
            let part = &self.parts[i];
            super::query::general::separation_lower_bound(
                shape,
                pose,
                &*part.shape,
                &part.pose,
                handover + part.rounding,
                radius + self.bounds[i].1,
                settings,
            )
            .map_or(f64::NEG_INFINITY, |d| d - part.rounding)
        };
        // The part of least bound first, then every part whose bound does not exceed the
        // least found (as `ball_contact_culled`).
        let first = (0..self.parts.len())
            .min_by(|&a, &b| bound(a).total_cmp(&bound(b)))
            .expect("an object has at least one part");
        let mut best = clearance(first);
        for i in 0..self.parts.len() {
            if best == f64::NEG_INFINITY {
                break;
            }
            if i != first && bound(i).partial_cmp(&best) != Some(std::cmp::Ordering::Greater) {
                best = best.min(clearance(i));
            }
        }
        best
    }

    /// ρ(ball, part `index`), see [`Self::ball_contact`]. Panics if `index` is out of range.
    #[inline]
    pub fn part_ball_contact(&self, index: usize, center: &Point3, radius: f64) -> Contact {
        let part = &self.parts[index];
        let identity = self.identity_pose[index];
        let local = if identity {
            *center
        } else {
            part.pose.inverse_transform_point(center)
        };
        let proj = match part.shape.local_point_signed_distance(&local) {
            Some(p) => p,
            None => {
                // The general path, expressed as the projection of the centre on the core.
                let c = ball_vs_support_map(&*part.shape, &Isometry3::identity(), &local, 0.0);
                PointProjection {
                    dist: c.dist,
                    point: c.point2,
                    normal: c.normal,
                }
            }
        };
        let world = if identity {
            proj
        } else {
            PointProjection {
                dist: proj.dist,
                point: part.pose * proj.point,
                normal: part.pose.rotation * proj.normal,
            }
        };
        contact_from_projection(&world, center, radius, part.rounding)
    }
}

//! Whole-hand closing ([`super::Closing::FirstContact`]): the open hand approaches to
//! contact, each finger closes until any of its links first touches the object (or the palm,
//! or another finger's links), and a grasp is kept only if no two parts of the hand
//! intersect.
//!
//! # Certified first contact
//!
//! Every point of a finger's link ℓ moves with speed at most Λ_ℓ
//! ([`Finger::link_speed_bound`]) per unit of the closing variable s, and ρ is 1-Lipschitz in
//! every point's position, so ρ_ℓ(s) / Λ_ℓ is 1-Lipschitz in s, and so is their least over
//! the finger's links (and the pairs of its links with others that are watched), f(s).
//! [`first_touch`] finds the smallest s with f(s) ≤ 0: intervals are visited left to right,
//! an interval [a, b] with f(a), f(b) > 0 and f(a) + f(b) > b − a holds no touch, others are
//! bisected; an interval whose right end touches is narrowed (by bisection, or by the free
//! step f(a) when it is longer) until it is narrower than the bracket width, and its right
//! end is the stop. A touch is a distance within the contact tolerance: the search asks GJK
//! alone for a lower bound of each distance where it is larger than that, and takes a
//! closer pair as touching ([`Object::shape_clearance`], `separation_lower_bound`); values
//! that are lower bounds only make the intervals shorter, never a touch missed. The bracket
//! width is half the tolerance over max Λ_ℓ, so a link that touched is never deeper than
//! half the tolerance. The approach is the same search along the approach axis (every point
//! of the rigid hand moves with speed 1 per unit of length).
//!
//! The fingers close in turn, ignoring each other; if two fingers' links then intersect,
//! they close again watching those pairs too (up to [`MAX_PASSES`] passes, the last watching
//! every pair). With [`Distal::Continue`], a finger's joints distal to the most distal link
//! that touched close on, the others held, to a first touch again.
//!
//! Since each finger stops at its first touch, and the hand at the first touch of the
//! approach, no link and no palm geometry penetrates the object by more than the bracket
//! allows; the grasp's clearances ([`FeasibleGrasp::clearances`]) record each link's exact
//! distance, and the tests recompute them from the reported joint values.

use super::{
    Distal, FeasibleError, FeasibleGrasp, FeasibleSettings, FingerContact, LinkClearance,
    PalmContact, PlacementOutcome, Rejections,
};
use crate::geometry::object::{Object, ObjectContact};
use crate::geometry::query::general::{separation_lower_bound, signed_distance, DistanceSettings};
use crate::geometry::shapes::Ball;
use crate::geometry::{ConvexShape, Isometry3, Point3, Vector3};
use crate::hand::placement::{approach_tangents, Placement};
use crate::hand::{Finger, Fingertip, HandModel, Link};
use nalgebra::Translation3;

/// How the hand reaches its placement before it closes ([`FeasibleSettings::approach`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Approach {
    /// Along the placement's approach axis (the hand's +z), the open hand moves in from
    /// outside the object until any part of it first touches, then backs off by
    /// [`FeasibleSettings::standoff`]: approach to contact, then close, the classical
    /// planners' procedure.
    #[default]
    ToContact,
    /// The hand stays where the placement puts it (explicit hand poses); a placement where
    /// the open hand intersects the object is dropped.
    AsPlaced,
}

/// The smallest x in [lo, hi] with f(x) ≤ 0 for a `lipschitz`-Lipschitz f (see the module
/// documentation), with brackets narrowed to `width`; `None` when f > 0 on all of [lo, hi].
/// `n` equal intervals are visited first, left to right.
pub fn first_touch(
    f: &mut impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    lipschitz: f64,
    n: usize,
    width: f64,
) -> Option<f64> {
    let f_lo = f(lo);
    if f_lo.is_nan() || f_lo <= 0.0 {
        return Some(lo);
    }
    if hi <= lo {
        return None;
    }
    let n = n.max(1);
    let mut a = lo;
    let mut fa = f_lo;
    let mut stack: Vec<(f64, f64, f64, f64)> = Vec::new();
    for k in 1..=n {
        let b = if k == n {
            hi
        } else {
            lo + (hi - lo) * k as f64 / n as f64
        };
        // An interval certified free by its left end alone needs no evaluation of its right.
        if fa > lipschitz * (b - a) {
            let free_to = a + fa / lipschitz;
            if free_to >= hi {
                return None;
            }
            if free_to >= b {
                // Advance to the free point (evaluated) and go on from the grid point after it.
                let x = free_to.min(hi);
                let fx = f(x);
                if fx.is_nan() || fx <= 0.0 {
                    return Some(x);
                }
                a = x;
                fa = fx;
                continue;
            }
        }
        if b <= a {
            continue;
        }
        let f_end = f(b);
        stack.push((a, b, fa, f_end));
        while let Some((a, b, fa, fb)) = stack.pop() {
            if fb.is_nan() || fb <= 0.0 {
                if b - a <= width {
                    return Some(b);
                }
                // The free step from a, when it passes the midpoint, else the midpoint.
                let m = (a + fa / lipschitz).max(0.5 * (a + b)).min(b);
                let m = if m >= b { 0.5 * (a + b) } else { m };
                let fm = f(m);
                stack.push((m, b, fm, fb));
                stack.push((a, m, fa, fm));
                continue;
            }
            if fa + fb > lipschitz * (b - a) || b - a <= width {
                continue; // free (or a graze narrower than the bracket, both ends clear)
            }
            let m = 0.5 * (a + b);
            let fm = f(m);
            stack.push((m, b, fm, fb));
            stack.push((a, m, fa, fm));
        }
        // Nothing on [a, b]: its right end is clear (else it would have been returned).
        a = b;
        fa = f_end;
    }
    None
}

/// ρ of one convex piece at `object_from_piece_frame` (its pose is applied on top).
fn piece_contact(
    object: &Object,
    piece: &Fingertip,
    object_from_link: &Isometry3,
    distance: &DistanceSettings,
) -> ObjectContact {
    match piece {
        Fingertip::Ball { center, radius } => {
            object.ball_contact(&(object_from_link * center), *radius)
        }
        Fingertip::Shape { shape, pose } => {
            object.shape_contact(&**shape, &(object_from_link * pose), distance)
        }
    }
}

/// A lower bound of ρ(link, O) where the link is more than `handover` from the object, −∞
/// where it is closer (touching): exact for balls, GJK alone for other pieces
/// ([`Object::shape_clearance`]). What the search needs; the contacts and clearances of a
/// grasp are then computed exactly ([`link_contact`]).
fn link_clearance(
    object: &Object,
    link: &Link,
    object_from_link: &Isometry3,
    handover: f64,
    distance: &DistanceSettings,
) -> f64 {
    let mut best = f64::INFINITY;
    for piece in &link.shapes {
        let d = match piece {
            Fingertip::Ball { center, radius } => {
                let d = object
                    .ball_contact(&(object_from_link * center), *radius)
                    .contact
                    .dist;
                if d > handover {
                    d
                } else {
                    f64::NEG_INFINITY
                }
            }
            Fingertip::Shape { shape, pose } => {
                object.shape_clearance(&**shape, &(object_from_link * pose), handover, distance)
            }
        };
        if d.is_nan() {
            return f64::NAN;
        }
        best = best.min(d);
        if best == f64::NEG_INFINITY {
            break;
        }
    }
    best
}

/// The least ρ over a link's pieces, with the piece's contact.
fn link_contact(
    object: &Object,
    link: &Link,
    object_from_link: &Isometry3,
    distance: &DistanceSettings,
) -> ObjectContact {
    let mut best: Option<ObjectContact> = None;
    for piece in &link.shapes {
        let c = piece_contact(object, piece, object_from_link, distance);
        if best
            .as_ref()
            .is_none_or(|b| c.contact.dist < b.contact.dist)
        {
            best = Some(c);
        }
    }
    best.expect("a link has geometry (checked when the hand is built)")
}

/// Lower bounds on 1-Lipschitz distances (each already divided by its speed bound) from
/// their last evaluation at x₀: f(x) ≥ f(x₀) − |x − x₀|.
struct Memo {
    at: Vec<f64>,
    value: Vec<f64>,
}

impl Memo {
    fn new(n: usize) -> Self {
        Memo {
            at: vec![f64::NAN; n],
            value: vec![f64::NEG_INFINITY; n],
        }
    }

    fn bound(&self, i: usize, x: f64) -> f64 {
        if self.at[i].is_nan() {
            f64::NEG_INFINITY
        } else {
            self.value[i] - (x - self.at[i]).abs()
        }
    }

    fn set(&mut self, i: usize, x: f64, v: f64) {
        self.at[i] = x;
        self.value[i] = v;
    }
}

/// The least of distances, each with a lower bound (`order`: bound and item): the items in
/// order of their bounds,
/// stopping at the first whose bound exceeds the least value found (no later one can be
/// less). `eval` gives an item's distance (or a positive lower bound of it); NaN is returned
/// as soon as one is NaN.
fn least(order: &mut [(f64, usize)], mut eval: impl FnMut(usize) -> f64) -> f64 {
    // The item of least bound first, then, in order, every item whose bound does not exceed
    // the least value found (no sort: the lists are short and evaluated often).
    let Some(first) = (0..order.len()).min_by(|&a, &b| order[a].0.total_cmp(&order[b].0)) else {
        return f64::INFINITY;
    };
    let mut best = eval(order[first].1);
    for (k, &(b, i)) in order.iter().enumerate() {
        if best.is_nan() {
            return f64::NAN;
        }
        if best == f64::NEG_INFINITY {
            break;
        }
        if k != first && b.partial_cmp(&best) != Some(std::cmp::Ordering::Greater) {
            best = best.min(eval(i));
        }
    }
    best
}

/// The lower bound of ρ(link, O) from the link's and the object's bounding balls.
/// (`reach`: the link's, `object_radius`: the object's.)
fn ball_bound(object_radius: f64, reach: f64, object_from_link: &Isometry3) -> f64 {
    object_from_link.translation.vector.norm() - reach - object_radius
}

/// The poses (object frame) of a finger's links at closing variable `s`.
fn finger_link_poses(finger: &Finger, object_from_hand: &Isometry3, s: f64) -> Vec<Isometry3> {
    let frames = finger.frames(s);
    finger
        .links()
        .iter()
        .map(|l| object_from_hand * frames[l.joints])
        .collect()
}

/// ρ between two convex pieces at their links' poses.
///
/// With `fast = Some(handover)`, a lower bound where the pieces are more than `handover`
/// apart and −∞ where they are closer (GJK alone, [`separation_lower_bound`]).
fn pieces_distance(
    a: &Fingertip,
    pa: &Isometry3,
    b: &Fingertip,
    pb: &Isometry3,
    fast: Option<f64>,
) -> f64 {
    let placed = |p: &Fingertip, link: &Isometry3| -> (Point3, f64) {
        match p {
            Fingertip::Ball { center, radius } => (link * center, *radius),
            Fingertip::Shape { shape, pose } => (
                Point3::from((link * pose).translation.vector),
                shape.bounding_radius(),
            ),
        }
    };
    let (ca, ra) = placed(a, pa);
    let (cb, rb) = placed(b, pb);
    let gap = (ca - cb).norm() - ra - rb;
    if gap > 0.0 {
        return gap; // a lower bound, enough to clear the pair
    }
    if let (Fingertip::Ball { .. }, Fingertip::Ball { .. }) = (a, b) {
        return gap;
    }
    let ball_a;
    let ball_b;
    let (sa, posea): (&dyn ConvexShape, Isometry3) = match a {
        Fingertip::Ball { radius, .. } => {
            ball_a = Ball::new(*radius).expect("checked when the hand is built");
            (
                &ball_a,
                Isometry3::from_parts(Translation3::from(ca.coords), pa.rotation),
            )
        }
        Fingertip::Shape { shape, pose } => (&**shape, pa * pose),
    };
    let (sb, poseb): (&dyn ConvexShape, Isometry3) = match b {
        Fingertip::Ball { radius, .. } => {
            ball_b = Ball::new(*radius).expect("checked when the hand is built");
            (
                &ball_b,
                Isometry3::from_parts(Translation3::from(cb.coords), pb.rotation),
            )
        }
        Fingertip::Shape { shape, pose } => (&**shape, pb * pose),
    };
    let settings = DistanceSettings::default();
    match fast {
        Some(handover) => {
            separation_lower_bound(sa, &posea, sb, &poseb, handover, ra + rb, &settings)
                .unwrap_or(f64::NEG_INFINITY)
        }
        None => signed_distance(sa, &posea, sb, &poseb, &settings).dist,
    }
}

/// ρ between two links (the least over their pieces; `fast` as in [`pieces_distance`]).
/// `reaches`: the sum of the two links' [`Link::reach`].
fn links_pair_distance(
    a: &Link,
    pa: &Isometry3,
    b: &Link,
    pb: &Isometry3,
    reaches: f64,
    fast: Option<f64>,
) -> f64 {
    let gap = (pa.translation.vector - pb.translation.vector).norm() - reaches;
    if gap > 0.0 {
        return gap;
    }
    let mut d = f64::INFINITY;
    for x in &a.shapes {
        for y in &b.shapes {
            d = d.min(pieces_distance(x, pa, y, pb, fast));
        }
    }
    d
}

fn adjacent(a: &Link, b: &Link) -> bool {
    a.parent.as_deref() == Some(b.name.as_str()) || b.parent.as_deref() == Some(a.name.as_str())
}

/// A pair of the hand's links checked for collision: (finger, link) each, finger `None` for
/// the palm.
pub type LinkPair = ((Option<usize>, usize), (Option<usize>, usize));

/// The pairs of links whose intersection makes a grasp impossible: a link of one finger and a
/// link of another finger or of the palm, unless they are adjacent (parent and child in the
/// robot file) or already intersect in the open hand (the model's own overlap at a joint, as
/// a robot's collision matrix leaves out the pairs that collide in its default pose).
pub fn checked_pairs(hand: &HandModel, tol: f64) -> Vec<LinkPair> {
    let fingers = hand.fingers();
    let open: Vec<Vec<Isometry3>> = fingers
        .iter()
        .map(|f| finger_link_poses(f, &Isometry3::identity(), f.open_s()))
        .collect();
    let identity = Isometry3::identity();
    let mut pairs = Vec::new();
    for i in 0..fingers.len() {
        for (la, (a, pa)) in fingers[i].links().iter().zip(&open[i]).enumerate() {
            for (lp, palm) in hand.palm_links().iter().enumerate() {
                if !adjacent(a, palm)
                    && links_pair_distance(a, pa, palm, &identity, a.reach() + palm.reach(), None)
                        >= -tol
                {
                    pairs.push(((Some(i), la), (None, lp)));
                }
            }
            for j in i + 1..fingers.len() {
                for (lb, (b, pb)) in fingers[j].links().iter().zip(&open[j]).enumerate() {
                    if !adjacent(a, b)
                        && links_pair_distance(a, pa, b, pb, a.reach() + b.reach(), None) >= -tol
                    {
                        pairs.push(((Some(i), la), (Some(j), lb)));
                    }
                }
            }
        }
    }
    pairs
}

/// Whether any of `pairs` intersects by more than `tol` (finger link poses in `poses`, the
/// palm's at `hand_pose`).
fn hand_self_collides(
    hand: &HandModel,
    pairs: &[LinkPair],
    poses: &[Vec<Isometry3>],
    hand_pose: &Isometry3,
    tol: f64,
) -> bool {
    colliding_pairs(hand, pairs, poses, hand_pose, tol)
        .next()
        .is_some()
}

/// The pairs of `pairs` that intersect by more than `tol`.
fn colliding_pairs<'a>(
    hand: &'a HandModel,
    pairs: &'a [LinkPair],
    poses: &'a [Vec<Isometry3>],
    hand_pose: &'a Isometry3,
    tol: f64,
) -> impl Iterator<Item = LinkPair> + 'a {
    let link = |(f, l): (Option<usize>, usize)| -> (&Link, &Isometry3) {
        match f {
            None => (&hand.palm_links()[l], hand_pose),
            Some(f) => (&hand.fingers()[f].links()[l], &poses[f][l]),
        }
    };
    pairs.iter().copied().filter(move |&(x, y)| {
        let ((a, pa), (b, pb)) = (link(x), link(y));
        links_pair_distance(a, pa, b, pb, a.reach() + b.reach(), None) < -tol
    })
}

/// What whole-hand closing computes once per search, not per placement: the hand's outer
/// radius, the contact tolerance in length, and the pairs of links checked for collision.
pub(super) struct Context {
    radius: f64,
    tol: f64,
    pairs: Vec<LinkPair>,
}

impl Context {
    /// # Errors
    /// A finger without link geometry.
    pub(super) fn new(
        hand: &HandModel,
        settings: &FeasibleSettings,
    ) -> Result<Self, FeasibleError> {
        if let Some(finger) = hand.fingers().iter().find(|f| f.links().is_empty()) {
            return Err(FeasibleError::BadSetting {
                name: "closing",
                reason: format!(
                    "first-contact closing needs every finger's link geometry; finger `{}` has \
                     none (a fingertip-only hand closes with `all-roots`)",
                    finger.name()
                ),
            });
        }
        let radius = hand.outer_radius().max(f64::MIN_POSITIVE);
        let tol = settings.contact_tolerance * radius;
        Ok(Context {
            radius,
            tol,
            pairs: checked_pairs(hand, tol),
        })
    }
}

/// The passes of the fingers' closing at most (see `search_placement`).
pub const MAX_PASSES: usize = 4;

/// One placement under whole-hand closing: at most one grasp.
pub(super) fn search_placement(
    object: &Object,
    hand: &HandModel,
    placement: &Placement,
    index: usize,
    settings: &FeasibleSettings,
    context: &Context,
) -> Result<PlacementOutcome, FeasibleError> {
    let Context { radius, tol, .. } = *context;
    let pairs = &context.pairs[..];
    let distance = DistanceSettings::default();
    let nf = hand.fingers().len();
    let mut evaluations = 0u64;
    let mut rejected = Rejections::default();
    let mut order = Vec::new();
    // A placement left out before the fingers close, with the least distance the open hand
    // had (negative where it intersects: the hand does reach the object).
    let empty = |evaluations, rejected, least: f64| PlacementOutcome {
        grasps: Vec::new(),
        min_rho: vec![least; nf],
        touched: vec![false; nf],
        all_touch: false,
        evaluations,
        rejected,
    };
    // The open hand's links in the hand frame: the palm's, then every finger's.
    let object_radius = object.bounding_radius();
    let mut open_links: Vec<(&Link, Isometry3)> = hand
        .palm_links()
        .iter()
        .map(|l| (l, Isometry3::identity()))
        .collect();
    for finger in hand.fingers() {
        let poses = finger_link_poses(finger, &Isometry3::identity(), finger.open_s());
        open_links.extend(finger.links().iter().zip(poses));
    }

    // The hand's pose: approach to contact, or as placed.
    let start = placement.object_from_hand;
    let axis = start.rotation * Vector3::z();
    let shifted = |t: f64| Translation3::from(axis * t) * start;
    let open_reach: Vec<f64> = open_links.iter().map(|(l, _)| l.reach()).collect();
    let mut memo = Memo::new(open_links.len());
    let mut open_distance = |t: f64, memo: &mut Memo, evaluations: &mut u64| {
        let pose = shifted(t);
        let poses: Vec<Isometry3> = open_links.iter().map(|(_, p)| pose * p).collect();
        order.clear();
        order.extend((0..open_links.len()).map(|i| {
            (
                memo.bound(i, t)
                    .max(ball_bound(object_radius, open_reach[i], &poses[i])),
                i,
            )
        }));
        least(&mut order, |i| {
            *evaluations += 1;
            let d = link_clearance(object, open_links[i].0, &poses[i], tol, &distance);
            memo.set(i, t, d);
            d
        })
    };
    let hand_pose = match settings.approach {
        Approach::AsPlaced => {
            // Exact distances: the search's bounds take a touch within the tolerance as −∞,
            // and a touching open hand does not intersect the object.
            let d = open_links
                .iter()
                .map(|(l, p)| {
                    link_contact(object, l, &(start * p), &distance)
                        .contact
                        .dist
                })
                .fold(f64::INFINITY, f64::min);
            evaluations += open_links.len() as u64;
            if d.is_nan() || d < -tol {
                rejected.open_hand_intersecting = 1;
                return Ok(empty(evaluations, rejected, d));
            }
            start
        }
        Approach::ToContact => {
            // From where the hand's and the object's bounding balls are apart, up to where
            // they are apart again on the far side.
            let far = 2.0 * (object.bounding_radius() + radius) * (1.0 + 1e-6) + tol;
            let mut d = |t: f64| open_distance(t, &mut memo, &mut evaluations);
            let width = (settings.min_bracket_width * radius).max(0.5 * tol);
            match first_touch(&mut d, -far, far, 1.0, settings.initial_intervals, width) {
                Some(t) => shifted(t - settings.standoff),
                None => {
                    rejected.approach_missed = 1;
                    return Ok(empty(evaluations, rejected, f64::INFINITY));
                }
            }
        }
    };

    // The fingers close in turn, each to its first touch of the object or the palm. If two
    // fingers' links then intersect, they close again, each stopping also at its first touch
    // of those links of the others (where they are: open, or closed before it), as fingers
    // block each other; the pairs to watch grow with every pass that ends in a collision,
    // and the last pass watches them all. (Watching every pair from the start costs five
    // times the distance queries on the Allegro hand, whose neighbouring fingers move a
    // millimetre apart.)
    let mut watched: Vec<LinkPair> = Vec::new();
    let mut current: Vec<Vec<Isometry3>> = Vec::new();
    let mut min_rho = Vec::new();
    let mut touched = Vec::new();
    let mut configuration = Vec::new();
    let mut joint_values = Vec::new();
    let mut contacts = Vec::new();
    for pass in 0..MAX_PASSES {
        let last = pass + 1 == MAX_PASSES;
        let watch = |pair: &LinkPair| last || watched.contains(pair);
        current = hand
            .fingers()
            .iter()
            .map(|f| finger_link_poses(f, &hand_pose, f.open_s()))
            .collect();
        min_rho = vec![f64::INFINITY; nf];
        touched = vec![false; nf];
        configuration = Vec::with_capacity(nf);
        joint_values = Vec::with_capacity(nf);
        contacts = Vec::new();
        for (fi, finger) in hand.fingers().iter().enumerate() {
            let nl = finger.links().len();
            // This finger's pairs: (its link, the other link).
            let mine: Vec<(usize, (Option<usize>, usize))> = pairs
                .iter()
                .filter_map(|&(x, y)| match (x, y) {
                    ((Some(f), l), (None, k)) if f == fi => Some((l, (None, k))),
                    ((Some(f), l), other) if f == fi && watch(&(x, y)) => Some((l, other)),
                    (other, (Some(f), l)) if f == fi && watch(&(x, y)) => Some((l, other)),
                    _ => None,
                })
                .collect();
            let reaches: Vec<f64> = mine
                .iter()
                .map(|&(l, o)| {
                    finger.link_reach(l)
                        + match o {
                            (None, k) => hand.palm_link_reach(k),
                            (Some(g), k) => hand.fingers()[g].link_reach(k),
                        }
                })
                .collect();
            let speeds: Vec<f64> = (0..nl)
                .map(|l| finger.link_speed_bound(l))
                .chain(mine.iter().map(|&(l, _)| finger.link_speed_bound(l)))
                .collect();
            let lipschitz = speeds.iter().copied().fold(f64::MIN_POSITIVE, f64::max);
            // Each distance divided by its own speed bound: every term, and so their least, is
            // 1-Lipschitz in s (a link near the palm, slow, does not shorten the steps of the
            // fast fingertip's). The sign is the distance's.
            let speeds: Vec<f64> = speeds.iter().map(|v| v.max(1e-12 * lipschitz)).collect();
            let mut memo = Memo::new(speeds.len());
            let (open, closed) = (finger.open_s(), finger.s_range().1);
            let others = &current;
            let mut least_object = f64::INFINITY;
            let n_joints = finger.joints().len();
            // The joint values: the first `from` joints held where an earlier stage stopped,
            // the others at the closing variable s.
            let at = |held: &[f64], from: usize, s: f64| -> Vec<f64> {
                finger
                    .joints()
                    .iter()
                    .enumerate()
                    .map(|(j, joint)| {
                        if j < from {
                            held[j]
                        } else {
                            joint.offset + joint.ratio * s
                        }
                    })
                    .collect()
            };
            let poses_at = |values: &[f64]| -> Vec<Isometry3> {
                let frames = finger.frames_at(values.iter().copied());
                finger
                    .links()
                    .iter()
                    .map(|l| hand_pose * frames[l.joints])
                    .collect()
            };
            let mut held: Vec<f64> = finger.joint_values(open).collect();
            let mut from = 0usize;
            let mut s_from = open;
            let mut first_stop: Option<f64> = None;
            let width = settings.min_bracket_width.max(0.5 * tol / lipschitz);
            loop {
                // The links the moving joints carry (all of them in the first stage).
                let moving = |i: usize| -> bool {
                    let l = if i < nl { i } else { mine[i - nl].0 };
                    finger.links()[l].joints > from
                };
                let held_now = held.clone();
                let mut f = |s: f64| {
                    let poses = poses_at(&at(&held_now, from, s));
                    let other = |o: (Option<usize>, usize)| -> (&Link, &Isometry3) {
                        match o {
                            (None, l) => (&hand.palm_links()[l], &hand_pose),
                            (Some(g), l) => (&hand.fingers()[g].links()[l], &others[g][l]),
                        }
                    };
                    order.clear();
                    order.extend((0..nl + mine.len()).filter(|&i| moving(i)).map(|i| {
                        let b = memo.bound(i, s);
                        let b = if i < nl {
                            b.max(
                                ball_bound(object_radius, finger.link_reach(i), &poses[i])
                                    / speeds[i],
                            )
                        } else {
                            b
                        };
                        (b, i)
                    }));
                    least(&mut order, |i| {
                        evaluations += 1;
                        let d = if i < nl {
                            let d = link_clearance(
                                object,
                                &finger.links()[i],
                                &poses[i],
                                tol,
                                &distance,
                            );
                            least_object = least_object.min(d);
                            d
                        } else {
                            let (l, o) = mine[i - nl];
                            let (b, pb) = other(o);
                            links_pair_distance(
                                &finger.links()[l],
                                &poses[l],
                                b,
                                pb,
                                reaches[i - nl],
                                Some(tol),
                            )
                        };
                        let d = d / speeds[i];
                        memo.set(i, s, d);
                        d
                    })
                };
                let touch = first_touch(
                    &mut f,
                    s_from,
                    closed,
                    1.0,
                    settings.initial_intervals,
                    width,
                );
                let s = touch.unwrap_or(closed);
                first_stop.get_or_insert(s);
                held = at(&held, from, s);
                let Some(s) = touch else { break };
                if settings.distal == Distal::Stop {
                    break;
                }
                // Distal joints close on: past the most distal link that touches now.
                let poses = poses_at(&held);
                let touching = finger
                    .links()
                    .iter()
                    .zip(&poses)
                    .filter(|(l, p)| {
                        l.joints > from && link_contact(object, l, p, &distance).contact.dist <= tol
                    })
                    .map(|(l, _)| l.joints)
                    .max();
                evaluations += nl as u64;
                match touching {
                    Some(k) if k < n_joints => {
                        from = k;
                        s_from = s;
                        // The held joints changed: the bounds of the last stage do not hold.
                        memo = Memo::new(speeds.len());
                    }
                    // Stopped on the hand (no link on the object), or the distal link touches.
                    _ => break,
                }
            }
            min_rho[fi] = least_object;
            let poses = poses_at(&held);
            for (li, (link, pose)) in finger.links().iter().zip(&poses).enumerate() {
                let oc = link_contact(object, link, pose, &distance);
                evaluations += 1;
                if oc.contact.dist <= tol {
                    touched[fi] = true;
                    contacts.push(FingerContact {
                        finger: fi,
                        s: first_stop.unwrap_or(closed),
                        joints: held.clone(),
                        position: oc.contact.point2,
                        inward_normal: -oc.contact.normal,
                        part: oc.part,
                        residual: oc.contact.dist,
                        link: Some(li),
                    });
                }
            }
            configuration.push(first_stop.unwrap_or(closed));
            joint_values.push(held);
            current[fi] = poses;
        }
        if last {
            break;
        }
        let before = watched.len();
        let found: Vec<LinkPair> =
            colliding_pairs(hand, pairs, &current, &hand_pose, tol).collect();
        for p in found {
            if !watched.contains(&p) {
                watched.push(p);
            }
        }
        if watched.len() == before {
            break; // no (new) collision
        }
    }

    // The palm: a contact where its geometry touches.
    let mut palm: Option<(f64, PalmContact)> = None;
    let mut clearances = Vec::new();
    for (li, link) in hand.palm_links().iter().enumerate() {
        let oc = link_contact(object, link, &hand_pose, &distance);
        evaluations += 1;
        clearances.push(LinkClearance {
            finger: None,
            link: li,
            distance: oc.contact.dist,
        });
        if oc.contact.dist <= tol && palm.as_ref().is_none_or(|(d, _)| oc.contact.dist < *d) {
            let n = -oc.contact.normal;
            palm = Some((
                oc.contact.dist,
                PalmContact {
                    position: oc.contact.point2,
                    inward_normal: n,
                    tangents: approach_tangents(&n),
                },
            ));
        }
    }
    for (fi, finger) in hand.fingers().iter().enumerate() {
        for (li, (link, pose)) in finger.links().iter().zip(&current[fi]).enumerate() {
            evaluations += 1;
            clearances.push(LinkClearance {
                finger: Some(fi),
                link: li,
                distance: link_contact(object, link, pose, &distance).contact.dist,
            });
        }
    }
    let all_touch = touched.iter().all(|&t| t);
    let outcome = |grasps, rejected| PlacementOutcome {
        grasps,
        min_rho: min_rho.clone(),
        touched: touched.clone(),
        all_touch,
        evaluations,
        rejected,
    };
    if contacts.len() + usize::from(palm.is_some()) < 2 {
        rejected.too_few_contacts = 1;
        return Ok(outcome(Vec::new(), rejected));
    }
    // Each finger stopped at its first touch of the others, so this holds by construction;
    // checked again in the final configuration.
    if hand_self_collides(hand, pairs, &current, &hand_pose, tol) {
        rejected.fingers_colliding = 1;
        return Ok(outcome(Vec::new(), rejected));
    }
    let grasp = FeasibleGrasp {
        placement: index,
        fingers: contacts,
        palm: palm.map(|(_, p)| p),
        hand_pose,
        configuration,
        joint_values,
        clearances,
    };
    Ok(outcome(vec![grasp], rejected))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dense scan's first x with f(x) ≤ 0.
    fn scan(f: &impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> Option<f64> {
        (0..=n)
            .map(|k| lo + (hi - lo) * k as f64 / n as f64)
            .find(|&x| f(x) <= 0.0)
    }

    #[test]
    fn the_first_of_several_dips_is_found_not_a_later_deeper_one() {
        // Two dips below zero: a narrow one at 0.3 and a wide, deep one at 0.7. Lipschitz
        // constant 40 (|f'| ≤ 2·20 for the narrow dip's slope).
        let f = |x: f64| {
            let narrow = 20.0 * (x - 0.3).abs() - 0.01;
            let wide = 2.0 * (x - 0.7).abs() - 0.3;
            narrow.min(wide).min(1.0)
        };
        let mut g = f;
        let x = first_touch(&mut g, 0.0, 1.0, 20.0, 4, 1e-12).unwrap();
        assert!((x - (0.3 - 0.01 / 20.0)).abs() < 1e-9, "{x}");
        let dense = scan(&f, 0.0, 1.0, 1_000_000).unwrap();
        assert!(x <= dense + 1e-9);
    }

    #[test]
    fn no_touch_gives_none_and_a_touch_at_the_start_gives_the_start() {
        let mut above = |x: f64| 0.1 + x * x;
        assert_eq!(first_touch(&mut above, -1.0, 1.0, 2.0, 16, 1e-9), None);
        let mut inside = |x: f64| x - 0.5;
        assert_eq!(first_touch(&mut inside, 0.0, 1.0, 1.0, 16, 1e-9), Some(0.0));
    }

    #[test]
    fn random_functions_agree_with_a_dense_scan() {
        // Sums of |x − c| tents with random slopes: Lipschitz with the slopes' bound.
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200 {
            let tents: Vec<(f64, f64, f64)> = (0..4)
                .map(|_| (rnd(), 1.0 + 9.0 * rnd(), 0.05 * rnd() - 0.01))
                .collect();
            let f = |x: f64| {
                tents
                    .iter()
                    .map(|&(c, k, depth)| k * (x - c).abs() - depth)
                    .fold(f64::INFINITY, f64::min)
            };
            let mut g = f;
            let found = first_touch(&mut g, 0.0, 1.0, 10.0, 16, 1e-12);
            let dense = scan(&f, 0.0, 1.0, 100_000);
            match (found, dense) {
                (Some(x), Some(d)) => {
                    assert!(f(x) <= 1e-9, "f({x}) = {}", f(x));
                    assert!(x <= d + 1e-9, "found {x} after the scan's {d}");
                }
                (Some(x), None) => assert!(f(x) <= 1e-9),
                (None, Some(d)) => panic!("missed the touch at {d}"),
                (None, None) => {}
            }
        }
    }
}

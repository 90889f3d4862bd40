//! Algorithm 1: every grasp the hand can actually reach.
//!
//! For each palm placement (a hand pose relative to the object), every finger is closed
//! through its whole closing range and **all** roots of ρ(F_i(s), O) = 0 are found
//! (Proposition 3), each root is kept only if the fingertip touches with its open hemisphere
//! (ẑ_iᵀ R_OH d_iH < 0, Section 5, condition 2), and every combination of one root per finger
//! that satisfies the coupling (eq. 3, with a tolerance) is a feasible grasp (Proposition 4).
//!
//! # Finding all roots
//!
//! ρ is 1-Lipschitz in the position of every fingertip point, and every such point moves with
//! speed at most [`Finger::speed_bound`] = Λ per unit of the closing variable s, so
//! |ρ(s) − ρ(s')| ≤ Λ |s − s'|. An interval [a, b] with ρ(a), ρ(b) of one sign and
//! |ρ(a)| + |ρ(b)| > Λ (b − a) therefore holds no root; other intervals are bisected. This
//! certifies that no simple root is missed; a sign change is then refined by Brent's method
//! to [`FeasibleSettings::root_tolerance`]. A sign change brackets an odd number of roots:
//! by default its interval gives one (the paper's rule, and what its examples were
//! reproduced with). With [`FeasibleSettings::root_separation`] set, the rest of the
//! interval (all of it but that separation on each side of the root) is searched again in
//! the same way, so that an interval holding three roots gives three. It is not the default
//! yet: it takes 2.2 times the distance evaluations on the paper's examples, and next to a
//! grazing root (ρ growing quadratically) the Lipschitz test bounds its evaluations only by
//! the separation. Intervals narrower than
//! [`FeasibleSettings::min_bracket_width`] on which |ρ| stays below
//! [`FeasibleSettings::touch_tolerance`] are grazing contacts (double roots) and count as
//! roots too.

pub mod whole_hand;

pub use whole_hand::Approach;

use crate::geometry::object::{Object, ObjectContact};
use crate::geometry::query::general::DistanceSettings;
use crate::geometry::{Isometry3, Point3, UnitVector3, Vector3};
use crate::hand::placement::{identical_poses, Placement};
use crate::hand::{Coupling, Finger, Fingertip, HandModel};
use rayon::prelude::*;
use thiserror::Error;

/// The most roots one finger's closing motion may have at one placement; more is an error
/// ([`FeasibleError::TooManyRoots`]), not a search that runs out of memory.
pub const MAX_ROOTS_PER_MOTION: usize = 10_000;

/// How the fingers close on the object (the scene's `search.closing`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Closing {
    /// First-contact closing for a hand with link geometry
    /// ([`HandModel::has_link_geometry`](crate::hand::HandModel::has_link_geometry): a robot hand), the paper's rule for a
    /// fingertip-only hand (the paper's).
    #[default]
    Auto,
    /// The paper's Algorithm 1: fingertips only, every root of ρ along each finger's whole
    /// motion (a fingertip may pass through the object and touch behind), the palm always a
    /// contact.
    AllRoots,
    /// Whole-hand closing ([`whole_hand`]): the hand approaches to contact, each finger stops
    /// at the first touch of any of its links (certified), contacts on any link, no two
    /// parts of the hand intersecting; needs the hand's link geometry.
    FirstContact,
}

/// First-contact closing: what a finger's joints distal to a link that touched do (the
/// scene's `search.distal`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Distal {
    /// The whole finger stops at its first touch.
    #[default]
    Stop,
    /// The joints distal to the link that touched close on (underactuated and breakaway
    /// fingers: the Barrett hand's clutch) until a further link touches or they reach
    /// their limits, so a finger can make several contacts.
    Continue,
}

/// Settings of Algorithm 1. Lengths in the scene's unit, angles in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct FeasibleSettings {
    /// The coupling condition g(β) = 0 holds when max_{i,j} |s_i − s_j| ≤ this [rad for the
    /// paper's hand]. The paper states none; the feasible count depends strongly on it.
    pub coupling_tolerance: f64,
    /// Brent's method stops when the bracket is narrower than this \[rad\]. Default 1e-12.
    pub root_tolerance: f64,
    /// Bisection of a root-free-unproven interval stops at this width \[rad\]. Default 1e-9.
    pub min_bracket_width: f64,
    /// A grazing contact: |ρ| below this on an interval of `min_bracket_width`, relative to
    /// the fingertip's bounding radius. Default 1e-9.
    pub touch_tolerance: f64,
    /// A palm point farther than this from the object surface, relative to the object's
    /// bounding radius, is an error (the patch does not lie on the object). Default 1e-6.
    pub palm_on_surface_tolerance: f64,
    /// Number of equal initial subintervals of each finger's closing range. Default 16.
    pub initial_intervals: usize,
    /// `None` (the default): a sign change's interval gives one root. `Some(x)`: after a
    /// sign change's root is found, the rest of its interval but x × the closing range on
    /// each side is searched for more roots (closer roots are one contact, a graze at most
    /// Λ · range · x / 2 deep, Λ the finger's speed bound); see the module documentation
    /// for its cost. x = 1e-6 is a tenth of a micrometre for the paper's fingers.
    pub root_separation: Option<f64>,
    /// How the fingers close. Default: the paper's rule.
    pub closing: Closing,
    /// First-contact closing: how the hand reaches its placement.
    pub approach: Approach,
    /// First-contact closing: whether distal joints close on after a link touched.
    pub distal: Distal,
    /// First-contact closing: how far the hand backs off from its first touch before it
    /// closes \[length\]. Default 0.
    pub standoff: f64,
    /// First-contact closing: a link within this distance of the object touches it, and two
    /// parts of the hand intersect when they overlap by more, relative to the hand's outer
    /// radius ([`HandModel::outer_radius`](crate::hand::HandModel::outer_radius)). Default 1e-6.
    pub contact_tolerance: f64,
}

impl Default for FeasibleSettings {
    fn default() -> Self {
        FeasibleSettings {
            coupling_tolerance: 1e-6,
            root_tolerance: 1e-12,
            min_bracket_width: 1e-9,
            touch_tolerance: 1e-9,
            palm_on_surface_tolerance: 1e-6,
            initial_intervals: 16,
            root_separation: None,
            closing: Closing::Auto,
            approach: Approach::ToContact,
            distal: Distal::Stop,
            standoff: 0.0,
            contact_tolerance: 1e-6,
        }
    }
}

impl FeasibleSettings {
    /// The closing rule for `hand`: [`Closing::Auto`] resolved.
    pub fn closing_for(&self, hand: &HandModel) -> Closing {
        match self.closing {
            Closing::Auto if hand.has_link_geometry() => Closing::FirstContact,
            Closing::Auto => Closing::AllRoots,
            rule => rule,
        }
    }

    /// Checks that every setting is finite and positive.
    pub fn validate(&self) -> Result<(), FeasibleError> {
        for (name, v) in [
            ("coupling_tolerance", self.coupling_tolerance),
            ("root_tolerance", self.root_tolerance),
            ("min_bracket_width", self.min_bracket_width),
            ("touch_tolerance", self.touch_tolerance),
            ("palm_on_surface_tolerance", self.palm_on_surface_tolerance),
            ("root_separation", self.root_separation.unwrap_or(0.0)),
            ("standoff", self.standoff),
            ("contact_tolerance", self.contact_tolerance),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(FeasibleError::BadSetting {
                    name,
                    reason: format!("must be finite and non-negative, got {v}"),
                });
            }
        }
        if self.initial_intervals == 0 {
            return Err(FeasibleError::BadSetting {
                name: "initial_intervals",
                reason: "must be at least 1".into(),
            });
        }
        Ok(())
    }
}

/// Why the search could not run. "No feasible grasp" is not an error: it is an empty result.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FeasibleError {
    /// A setting out of range.
    #[error("setting `{name}` {reason}")]
    BadSetting {
        /// The setting.
        name: &'static str,
        /// Why.
        reason: String,
    },
    /// No placement to search.
    #[error("no placements to search")]
    NoPlacements,
    /// A palm contact point that is not on the object's surface.
    #[error(
        "placement set `{set}` at {params}: the palm point {point:?} is {distance:.6} away from \
         the object surface; the patch does not lie on the object"
    )]
    PalmOffObject {
        /// The placement set's name.
        set: String,
        /// The placement's parameters, formatted.
        params: String,
        /// The palm point.
        point: [f64; 3],
        /// Its signed distance to the object.
        distance: f64,
    },
    /// A finger that touches the object at no placement at all.
    #[error(
        "finger `{finger}` never reaches the object at any placement (closest approach \
         {closest:.6}); check the hand's link lengths, joint limits and units"
    )]
    FingerNeverReaches {
        /// The finger's name.
        finger: String,
        /// The smallest ρ seen over the search.
        closest: f64,
    },
    /// A finger whose closing motion meets the object more than [`MAX_ROOTS_PER_MOTION`]
    /// times (a joint turning round and round: a range of many turns, a huge ratio).
    #[error(
        "finger `{finger}` at {params}: its closing motion meets the object more than {limit} \
         times; check the joints' ranges and ratios (a finger joint turns less than a full turn)"
    )]
    TooManyRoots {
        /// The finger's name.
        finger: String,
        /// The placement's parameters, formatted.
        params: String,
        /// [`MAX_ROOTS_PER_MOTION`].
        limit: usize,
    },
    /// The caller stopped the search ([`search_observed`]).
    #[error("cancelled")]
    Cancelled,
}

/// One fingertip contact of a feasible grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct FingerContact {
    /// Index of the finger in the hand.
    pub finger: usize,
    /// The finger's closing variable at contact [rad for the paper's hand].
    pub s: f64,
    /// The joint values at contact, base first.
    pub joints: Vec<f64>,
    /// The contact point r_i on the object's surface (object frame).
    pub position: Point3,
    /// The unit normal at r_i pointing into the object (−ẑ_i).
    pub inward_normal: UnitVector3,
    /// Index of the object part the contact lies on.
    pub part: usize,
    /// ρ at the root (a measure of the root's accuracy) \[length\].
    pub residual: f64,
    /// The link that touches (an index of [`Finger::links`](crate::hand::Finger::links)) under first-contact closing;
    /// `None` under the paper's rule (the fingertip).
    pub link: Option<usize>,
}

/// The signed distance of one link to the object in a grasp's final configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkClearance {
    /// The finger (`None`: a link of the palm).
    pub finger: Option<usize>,
    /// The link's index ([`Finger::links`](crate::hand::Finger::links) or [`HandModel::palm_links`](crate::hand::HandModel::palm_links)).
    pub link: usize,
    /// ρ(link, O) \[length\]: negative inside the object.
    pub distance: f64,
}

/// The palm contact r_4 = r_p of a grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct PalmContact {
    /// r_p (object frame).
    pub position: Point3,
    /// n_p, into the object.
    pub inward_normal: UnitVector3,
    /// The palm's printed tangents (o_p, t_p).
    pub tangents: (Vector3, Vector3),
}

/// A feasible grasp (Definition 1): where each finger and the palm touch the object.
#[derive(Debug, Clone, PartialEq)]
pub struct FeasibleGrasp {
    /// Index of the placement in [`SearchResult::placements`].
    pub placement: usize,
    /// The fingers' contacts, in finger order: one per finger under the paper's rule; under
    /// first-contact closing every link within the contact tolerance at the finger's stop
    /// (none for a finger that closed without touching).
    pub fingers: Vec<FingerContact>,
    /// The palm contact: always under the paper's rule, where the palm's geometry touches
    /// under first-contact closing.
    pub palm: Option<PalmContact>,
    /// `object_from_hand` of the grasp: the placement's, or where the approach stopped.
    pub hand_pose: Isometry3,
    /// Every finger's closing variable where it (first) stopped, in finger order.
    pub configuration: Vec<f64>,
    /// Every finger's joint values in the grasp, base first: at `configuration` but where a
    /// finger's distal joints closed on after a link touched ([`Distal::Continue`]).
    pub joint_values: Vec<Vec<f64>>,
    /// First-contact closing: every link's signed distance to the object (the palm's, then
    /// each finger's); empty under the paper's rule.
    pub clearances: Vec<LinkClearance>,
}

/// Placements and grasps left out by first-contact closing, by rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Rejections {
    /// Placements where the open hand already intersects the object (approach `as-placed`).
    pub open_hand_intersecting: usize,
    /// Placements whose approach line never brings the hand to touch the object.
    pub approach_missed: usize,
    /// Grasps with fewer than two contacts (the palm's included).
    pub too_few_contacts: usize,
    /// Grasps where two fingers' links, or a finger's link and the palm, intersect.
    pub fingers_colliding: usize,
}

impl Rejections {
    fn add(&mut self, o: &Rejections) {
        self.open_hand_intersecting += o.open_hand_intersecting;
        self.approach_missed += o.approach_missed;
        self.too_few_contacts += o.too_few_contacts;
        self.fingers_colliding += o.fingers_colliding;
    }
}

/// Counts that explain a search result.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SearchStats {
    /// Placements searched.
    pub placements: usize,
    /// Placements whose hand pose differs from every earlier one.
    pub distinct_poses: usize,
    /// Feasible grasps on all placements (the paper's count keeps duplicates).
    pub grasps: usize,
    /// Feasible grasps on distinct poses only (identical placements merged).
    pub grasps_on_distinct_poses: usize,
    /// Placements where every finger touched with its open hemisphere (before coupling).
    pub placements_all_fingers_touch: usize,
    /// Evaluations of ρ over the whole search.
    pub distance_evaluations: u64,
    /// Approach placements left out before the search because their palm point is not on
    /// the object's surface ([`crate::hand::placement::Enumeration::dropped_placements`]);
    /// [`search`] itself leaves it 0, the caller that enumerated the sets fills it in.
    pub dropped_placements: usize,
    /// First-contact closing: what it left out, by rule.
    pub rejected: Rejections,
}

/// The result of Algorithm 1.
#[derive(Debug, Clone)]
pub struct SearchResult {
    /// Every placement searched, in order.
    pub placements: Vec<Placement>,
    /// For every placement, the first earlier placement with the same hand pose.
    pub duplicate_of: Vec<Option<usize>>,
    /// The feasible grasps, ordered by placement, then by the roots' order per finger.
    pub grasps: Vec<FeasibleGrasp>,
    /// Counts.
    pub stats: SearchStats,
}

/// The roots of ρ along one finger's closing range that passed the hemisphere test, in
/// increasing s.
struct FingerOutcome {
    roots: Vec<FingerContact>,
    min_rho: f64,
    evaluations: u64,
}

/// ρ(F_i(s), O) and its witnesses: the exact ball path for ball fingertips, the general
/// path (GJK/EPA) for any other convex fingertip.
fn tip_contact(
    object: &Object,
    finger: &Finger,
    placement: &Placement,
    s: f64,
    distance: &DistanceSettings,
) -> ObjectContact {
    let object_from_link = placement.object_from_hand * finger.link_pose(s);
    match finger.tip() {
        Fingertip::Ball { center, radius } => {
            object.ball_contact(&(object_from_link * center), *radius)
        }
        Fingertip::Shape { shape, pose } => {
            object.shape_contact(&**shape, &(object_from_link * pose), distance)
        }
    }
}

fn brent(
    f: &mut impl FnMut(f64) -> f64,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    tol: f64,
) -> f64 {
    // Brent's method (Brent 1973, "zero"), bracket [a, b] with fa·fb < 0.
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
    }
    b
}

/// Every root s of ρ(F(s), O) along `finger`'s closing range at `placement`, in increasing
/// s, before the hemisphere test of Algorithm 1 (see the module documentation: with
/// [`FeasibleSettings::root_separation`] set, no root farther than it × the range from the
/// others is missed), with the number of distance evaluations it took.
///
/// # Errors
/// More than [`MAX_ROOTS_PER_MOTION`] roots.
pub fn closing_roots(
    object: &Object,
    finger: &Finger,
    placement: &Placement,
    settings: &FeasibleSettings,
) -> Result<(Vec<f64>, u64), FeasibleError> {
    let (roots, _, evaluations) = closing_roots_min(object, finger, placement, settings)?;
    Ok((roots, evaluations))
}

/// [`closing_roots`], with the smallest ρ met.
fn closing_roots_min(
    object: &Object,
    finger: &Finger,
    placement: &Placement,
    settings: &FeasibleSettings,
) -> Result<(Vec<f64>, f64, u64), FeasibleError> {
    let distance = DistanceSettings::default();
    let mut evaluations = 0u64;
    let mut min_rho = f64::INFINITY;
    let mut rho = |s: f64| {
        evaluations += 1;
        let d = tip_contact(object, finger, placement, s, &distance)
            .contact
            .dist;
        if d < min_rho {
            min_rho = d;
        }
        d
    };
    let lipschitz = finger.speed_bound();
    let (lo, hi) = finger.s_range();
    let touch = settings.touch_tolerance * finger.tip().bounding_radius();
    let separation = settings
        .root_separation
        .map(|x| (x * (hi - lo)).max(settings.min_bracket_width));
    let mut roots_s: Vec<f64> = Vec::new();

    if hi - lo <= settings.min_bracket_width {
        let f = rho(lo);
        if f.abs() <= touch {
            roots_s.push(lo);
        }
    } else {
        let n = settings.initial_intervals;
        let grid: Vec<f64> = (0..=n)
            .map(|k| {
                if k == n {
                    hi
                } else {
                    lo + (hi - lo) * k as f64 / n as f64
                }
            })
            .collect();
        let values: Vec<f64> = grid.iter().map(|&s| rho(s)).collect();
        // Depth-first over intervals, left to right, so roots come out sorted.
        let mut stack: Vec<(f64, f64, f64, f64)> = (0..n)
            .rev()
            .map(|k| (grid[k], grid[k + 1], values[k], values[k + 1]))
            .collect();
        if values[0] == 0.0 {
            roots_s.push(lo);
        }
        while let Some((a, b, fa, fb)) = stack.pop() {
            if roots_s.len() > MAX_ROOTS_PER_MOTION {
                return Err(FeasibleError::TooManyRoots {
                    finger: finger.name().to_string(),
                    params: format_params(placement),
                    limit: MAX_ROOTS_PER_MOTION,
                });
            }
            if fb == 0.0 {
                roots_s.push(b);
                continue;
            }
            if fa == 0.0 {
                continue; // recorded as the right end of the previous interval
            }
            if (fa < 0.0) != (fb < 0.0) {
                let r = brent(&mut rho, a, b, fa, fb, settings.root_tolerance);
                roots_s.push(r);
                // A sign change brackets an odd number of roots: with a separation, the
                // rest of the interval, but for it on each side of the root, is searched
                // as any interval (so three roots give three).
                if let Some(w) = separation {
                    if r + w < b {
                        let fr = rho(r + w);
                        stack.push((r + w, b, fr, fb));
                    }
                    if r - w > a {
                        let fl = rho(r - w);
                        stack.push((a, r - w, fa, fl));
                    }
                }
                continue;
            }
            if fa.abs() + fb.abs() > lipschitz * (b - a) {
                continue; // certified root-free
            }
            if b - a <= settings.min_bracket_width {
                if fa.abs().max(fb.abs()) <= touch {
                    roots_s.push(0.5 * (a + b)); // grazing contact
                }
                continue;
            }
            let m = 0.5 * (a + b);
            let fm = rho(m);
            stack.push((m, b, fm, fb));
            stack.push((a, m, fa, fm));
        }
    }
    // In order (a root is recorded before those of the rest of its interval); grazing roots
    // found in adjacent tiny intervals, and the end of a root's bracket, merged.
    roots_s.sort_by(f64::total_cmp);
    roots_s.dedup_by(|b, a| {
        (*b - *a).abs() <= (2.0 * settings.min_bracket_width).max(1.5 * separation.unwrap_or(0.0))
    });
    Ok((roots_s, min_rho, evaluations))
}

/// All roots of ρ along one finger's closing range, filtered by the hemisphere condition.
fn finger_roots(
    object: &Object,
    finger: &Finger,
    finger_index: usize,
    placement: &Placement,
    settings: &FeasibleSettings,
) -> Result<FingerOutcome, FeasibleError> {
    let distance = DistanceSettings::default();
    let (roots_s, min_rho, evaluations) = closing_roots_min(object, finger, placement, settings)?;

    let mut roots = Vec::with_capacity(roots_s.len());
    for s in roots_s {
        let oc = tip_contact(object, finger, placement, s, &distance);
        let z_hat = oc.contact.normal;
        let d_world = placement.object_from_hand.rotation * finger.tip_direction(s);
        if z_hat.dot(&d_world) < 0.0 {
            roots.push(FingerContact {
                finger: finger_index,
                s,
                joints: finger.joint_values(s).collect(),
                position: oc.contact.point2,
                inward_normal: -z_hat,
                part: oc.part,
                residual: oc.contact.dist,
                link: None,
            });
        }
    }
    Ok(FingerOutcome {
        roots,
        min_rho,
        evaluations,
    })
}

/// Advances `idx` (one root index per finger) to the next combination in lexicographic order;
/// `false` after the last one.
fn next_combination(idx: &mut [usize], roots: &[Vec<FingerContact>]) -> bool {
    for f in (0..idx.len()).rev() {
        idx[f] += 1;
        if idx[f] < roots[f].len() {
            return true;
        }
        idx[f] = 0;
    }
    false
}

struct PlacementOutcome {
    grasps: Vec<FeasibleGrasp>,
    min_rho: Vec<f64>,
    touched: Vec<bool>,
    all_touch: bool,
    evaluations: u64,
    rejected: Rejections,
}

fn search_placement(
    object: &Object,
    hand: &HandModel,
    placement: &Placement,
    index: usize,
    settings: &FeasibleSettings,
) -> Result<PlacementOutcome, FeasibleError> {
    let mut per_finger = Vec::with_capacity(hand.fingers().len());
    let mut min_rho = Vec::with_capacity(hand.fingers().len());
    let mut touched = Vec::with_capacity(hand.fingers().len());
    let mut evaluations = 0;
    for (i, finger) in hand.fingers().iter().enumerate() {
        let out = finger_roots(object, finger, i, placement, settings)?;
        evaluations += out.evaluations;
        min_rho.push(out.min_rho);
        touched.push(!out.roots.is_empty());
        per_finger.push(out.roots);
    }
    let all_touch = per_finger.iter().all(|r| !r.is_empty());
    let mut grasps = Vec::new();
    if all_touch {
        // Every combination of one root per finger, lexicographic in root order.
        let mut idx = vec![0usize; per_finger.len()];
        loop {
            let ss: Vec<f64> = idx.iter().zip(&per_finger).map(|(&k, r)| r[k].s).collect();
            let ok = match hand.coupling() {
                Coupling::Independent => true,
                Coupling::SharedActuator => {
                    let max = ss.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                    let min = ss.iter().cloned().fold(f64::INFINITY, f64::min);
                    max - min <= settings.coupling_tolerance
                }
            };
            if ok {
                grasps.push(FeasibleGrasp {
                    placement: index,
                    fingers: idx
                        .iter()
                        .zip(&per_finger)
                        .map(|(&k, r)| r[k].clone())
                        .collect(),
                    palm: Some(PalmContact {
                        position: placement.palm_point,
                        inward_normal: placement.palm_normal,
                        tangents: placement.palm_tangents,
                    }),
                    hand_pose: placement.object_from_hand,
                    joint_values: ss
                        .iter()
                        .zip(hand.fingers())
                        .map(|(&s, f)| f.joint_values(s).collect())
                        .collect(),
                    configuration: ss,
                    clearances: Vec::new(),
                });
            }
            if !next_combination(&mut idx, &per_finger) {
                break;
            }
        }
    }
    Ok(PlacementOutcome {
        grasps,
        min_rho,
        touched,
        all_touch,
        evaluations,
        rejected: Rejections::default(),
    })
}

/// Runs Algorithm 1 over `placements` (in parallel on the current rayon pool; the result is
/// identical, bit for bit and in order, for any number of threads). `progress` is called
/// with the number of placements done so far (from any thread).
pub fn search(
    object: &Object,
    hand: &HandModel,
    placements: Vec<Placement>,
    set_names: &[String],
    settings: &FeasibleSettings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SearchResult, FeasibleError> {
    search_observed(
        object,
        hand,
        placements,
        set_names,
        settings,
        progress,
        &|| false,
    )
}

/// [`search`], asking `stop` before each placement: [`FeasibleError::Cancelled`] once it
/// returns true.
pub fn search_observed(
    object: &Object,
    hand: &HandModel,
    placements: Vec<Placement>,
    set_names: &[String],
    settings: &FeasibleSettings,
    progress: &(dyn Fn(usize) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<SearchResult, FeasibleError> {
    settings.validate()?;
    if placements.is_empty() {
        return Err(FeasibleError::NoPlacements);
    }
    // The palm must touch the object: r_p on its surface.
    let scale = object.bounding_radius().max(f64::MIN_POSITIVE);
    for pl in &placements {
        let d = object.ball_contact(&pl.palm_point, 0.0).contact.dist;
        // NaN counts as off the surface.
        if d.is_nan() || d.abs() > settings.palm_on_surface_tolerance * scale {
            return Err(FeasibleError::PalmOffObject {
                set: set_names.get(pl.set).cloned().unwrap_or_default(),
                params: format_params(pl),
                point: [pl.palm_point.x, pl.palm_point.y, pl.palm_point.z],
                distance: d,
            });
        }
    }
    let closing = settings.closing_for(hand);
    let whole = match closing {
        Closing::FirstContact => Some(whole_hand::Context::new(hand, settings)?),
        _ => None,
    };
    let done = std::sync::atomic::AtomicUsize::new(0);
    let outcomes: Vec<PlacementOutcome> = placements
        .par_iter()
        .enumerate()
        .map(|(i, pl)| {
            if stop() {
                return Err(FeasibleError::Cancelled);
            }
            let out = match closing {
                Closing::Auto | Closing::AllRoots => {
                    search_placement(object, hand, pl, i, settings)
                }
                Closing::FirstContact => whole_hand::search_placement(
                    object,
                    hand,
                    pl,
                    i,
                    settings,
                    whole.as_ref().expect("made for first-contact closing"),
                ),
            };
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(n);
            out
        })
        .collect::<Result<_, _>>()?;

    let nf = hand.fingers().len();
    let mut min_rho = vec![f64::INFINITY; nf];
    let mut touched = vec![false; nf];
    let duplicate_of = identical_poses(&placements, 1e-9 * scale);
    let mut stats = SearchStats {
        placements: placements.len(),
        distinct_poses: duplicate_of.iter().filter(|d| d.is_none()).count(),
        ..Default::default()
    };
    let mut grasps = Vec::new();
    for (i, out) in outcomes.into_iter().enumerate() {
        for f in 0..nf {
            min_rho[f] = min_rho[f].min(out.min_rho[f]);
            touched[f] |= out.touched[f];
        }
        stats.distance_evaluations += out.evaluations;
        stats.rejected.add(&out.rejected);
        stats.placements_all_fingers_touch += usize::from(out.all_touch);
        if duplicate_of[i].is_none() {
            stats.grasps_on_distinct_poses += out.grasps.len();
        }
        grasps.extend(out.grasps);
    }
    stats.grasps = grasps.len();
    // Under first-contact closing a finger may never touch (the palm or the other fingers
    // stop the hand first); only a hand no finger of which ever touches is an error.
    let never = match closing {
        Closing::Auto | Closing::AllRoots => (0..nf).find(|&f| !touched[f] && min_rho[f] > 0.0),
        Closing::FirstContact => (0..nf)
            .all(|f| !touched[f])
            .then(|| (0..nf).min_by(|&a, &b| min_rho[a].total_cmp(&min_rho[b])))
            .flatten()
            .filter(|&f| min_rho[f] > 0.0),
    };
    if let Some(f) = never {
        return Err(FeasibleError::FingerNeverReaches {
            finger: hand.fingers()[f].name().to_string(),
            closest: min_rho[f],
        });
    }
    Ok(SearchResult {
        placements,
        duplicate_of,
        grasps,
        stats,
    })
}

/// `phi = 0, psi = 3.141593, theta = 0` for error messages.
pub fn format_params(pl: &Placement) -> String {
    pl.params
        .iter()
        .filter(|(n, _)| !n.is_empty())
        .map(|(n, v)| format!("{n} = {v:.6}"))
        .collect::<Vec<_>>()
        .join(", ")
}

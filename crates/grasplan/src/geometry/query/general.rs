//! The general path: the signed L2 distance ρ(S1, S2) of Definition 2 for any two convex
//! shapes, from their support maps alone (GJK for separation, EPA for touching and
//! penetration), and the rounding rule of eq. (10).
//!
//! # Conventions
//!
//! The result is a [`Contact`]: `dist` > 0 is the separation distance, = 0 touching, < 0 minus
//! the penetration depth, in the caller's length unit. The normal ẑ points out of S2 into S1
//! (Theorem 5); `point1` lies on the supporting plane of S1 in −ẑ and `point2` on that of S2 in
//! ẑ, and `dist = ẑᵀ(point1 − point2)`. All points are in the world frame.
//!
//! # Accuracy
//!
//! Tolerances are relative to the size of the pair, `scale = r1 + r2` with r the shapes'
//! [`ConvexShape::bounding_radius`], so the same settings serve a 5 mm fingertip and a 2 m
//! shelf. With the default settings ρ is within about `1e-10 · scale` of the exact value for
//! polyhedral and smooth shapes alike: GJK stops on a certified bracket of ρ, EPA too when it
//! converges within its cap; otherwise (deep, nearly concentric curved pairs) a local
//! refinement on the unit sphere finishes the job (see [`super::epa`]); the seeded property
//! tests find agreement with the exact ball path and the support formula to 1e-7 · scale on
//! 80,000 + 16,000 random pairs. GJK and EPA alone give the normal to about
//! √(tolerance / curvature radius) on curved pairs (1e-5 rad by default), so it is then
//! refined on the unit sphere. For separated pairs a descent that drives the tangential part
//! of the support point to zero certifies the normal to 1e-9 rad and ρ to rounding (the bound
//! is derived at `certified_separated`); where it cannot (a kink of p_S at the minimum), and
//! in the other regimes, gradient descent then gradient sampling for the kinks of p_S refine
//! it to about 1e-8 rad.
//!
//! The witnesses are a corresponding pair of the supporting sets, found from the final normal
//! and ρ (see [`super::witness`]), not merely support points: on a flat supporting set (a
//! face, a cone's generator) the contact, not a vertex. For a ball against each primitive
//! they agree with the exact projection to 1e-6 · scale (seeded property tests).
//!
//! # Cost
//!
//! Separated pairs: GJK to a relative bracket of `GJK_HANDOFF_REL_TOLERANCE` (5–15
//! iterations of two support calls each on curved pairs, exact on polytopes), the certified
//! descent (about ten support calls) and the witness GJK (one or two iterations); if the
//! descent does not certify, GJK resumes to the full tolerance and the normal refinement
//! follows. Penetrating pairs: EPA (up to
//! [`DistanceSettings::max_epa_iterations`] support calls, each O(faces)), then the same
//! refinement and witness GJK. See `benches/general_pairs.rs`.

use super::epa::{
    descend, epa, evaluate, gradient_sampling, local_minimum, tangential_support,
    zero_tangential_support, EpaTolerances, REFINED_NORMAL_RADIUS, SAMPLING_INITIAL_RADIUS,
};
use super::gjk::{GjkOutcome, GjkRun, GjkTolerances, MinkowskiDifference};
use super::witness::contact_witnesses;
use crate::geometry::{Contact, ConvexShape, Isometry3, Point3, UnitVector3, Vector3};
use thiserror::Error;

/// Tolerances and iteration caps of [`signed_distance`]; built valid (see [`Self::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistanceSettings {
    rel_tolerance: f64,
    epa_margin: f64,
    max_gjk_iterations: u32,
    max_epa_iterations: u32,
}

/// Why a [`DistanceSettings`] could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DistanceSettingsError {
    /// A relative tolerance or margin is outside its allowed range.
    #[error("distance settings: `{field}` must be finite and in ({min}, {max}], got {value}")]
    OutOfRange {
        /// The offending setting.
        field: &'static str,
        /// Its value.
        value: f64,
        /// Exclusive lower bound.
        min: f64,
        /// Inclusive upper bound.
        max: f64,
    },
    /// An iteration cap is zero.
    #[error("distance settings: `{field}` must be at least 1")]
    ZeroIterations {
        /// The offending setting.
        field: &'static str,
    },
}

impl Default for DistanceSettings {
    fn default() -> Self {
        Self {
            rel_tolerance: Self::DEFAULT_REL_TOLERANCE,
            epa_margin: Self::DEFAULT_EPA_MARGIN,
            max_gjk_iterations: Self::DEFAULT_MAX_GJK_ITERATIONS,
            max_epa_iterations: Self::DEFAULT_MAX_EPA_ITERATIONS,
        }
    }
}

impl DistanceSettings {
    /// Default [`Self::rel_tolerance`]: 1e-10, three orders below the 1e-7 the planner needs,
    /// and well above rounding for pairs within ~10⁴ sizes of the world origin.
    pub const DEFAULT_REL_TOLERANCE: f64 = 1e-10;
    /// Default [`Self::epa_margin`]: 1e-3. Large enough that the initial EPA polytope is well
    /// conditioned, small enough that the inflated corners add few EPA iterations.
    pub const DEFAULT_EPA_MARGIN: f64 = 1e-3;
    /// Default GJK iteration cap (GJK typically needs 5–30 on curved pairs).
    pub const DEFAULT_MAX_GJK_ITERATIONS: u32 = 200;
    /// Default EPA iteration cap (support points added; curved deep penetrations need ~100).
    pub const DEFAULT_MAX_EPA_ITERATIONS: u32 = 512;

    /// Builds settings, checking every value.
    ///
    /// * `rel_tolerance` ∈ (0, 1e-2]: both algorithms stop once ρ is bracketed within
    ///   `rel_tolerance · scale` (dimensionless; `scale` = sum of the bounding radii).
    /// * `epa_margin` ∈ (0, 0.5]: EPA runs on the difference inflated by
    ///   `epa_margin · scale`, and GJK hands over to EPA when the distance is below a quarter of
    ///   that (dimensionless). Must exceed `rel_tolerance`.
    /// * `max_gjk_iterations`, `max_epa_iterations` ≥ 1: caps on support-point additions; when
    ///   hit, the best bracket found is returned.
    pub fn new(
        rel_tolerance: f64,
        epa_margin: f64,
        max_gjk_iterations: u32,
        max_epa_iterations: u32,
    ) -> Result<Self, DistanceSettingsError> {
        check_range("rel_tolerance", rel_tolerance, 0.0, 1e-2)?;
        check_range("epa_margin", epa_margin, rel_tolerance, 0.5)?;
        if max_gjk_iterations == 0 {
            return Err(DistanceSettingsError::ZeroIterations {
                field: "max_gjk_iterations",
            });
        }
        if max_epa_iterations == 0 {
            return Err(DistanceSettingsError::ZeroIterations {
                field: "max_epa_iterations",
            });
        }
        Ok(Self {
            rel_tolerance,
            epa_margin,
            max_gjk_iterations,
            max_epa_iterations,
        })
    }

    /// Stopping tolerance on ρ, relative to the pair's scale (dimensionless).
    pub fn rel_tolerance(&self) -> f64 {
        self.rel_tolerance
    }
    /// EPA inflation radius, relative to the pair's scale (dimensionless).
    pub fn epa_margin(&self) -> f64 {
        self.epa_margin
    }
    /// GJK iteration cap.
    pub fn max_gjk_iterations(&self) -> u32 {
        self.max_gjk_iterations
    }
    /// EPA iteration cap.
    pub fn max_epa_iterations(&self) -> u32 {
        self.max_epa_iterations
    }
}

fn check_range(
    field: &'static str,
    value: f64,
    min: f64,
    max: f64,
) -> Result<(), DistanceSettingsError> {
    if value.is_finite() && value > min && value <= max {
        Ok(())
    } else {
        Err(DistanceSettingsError::OutOfRange {
            field,
            value,
            min,
            max,
        })
    }
}

/// Angular accuracy (rad) of GJK's normal, √(2·bracket / ρ), below which a separated pair's
/// normal is not refined (GJK on polytopes finishes exactly, to rounding).
const SEPARATED_NORMAL_ACCURACY: f64 = 1e-7;

/// Certified angular accuracy (rad) of a separated pair's normal found by the descent on the
/// sphere (see `certified_separated`): ten times below the refinement's final sampling
/// radius; the witness step then moves the pair by at most 1e-9 times its offset
/// |δ − ρ| (see [`super::witness`]). A decade costs about one descent step.
const CERTIFIED_NORMAL_ACCURACY: f64 = 1e-9;

/// Relative distance bracket (|v| − lower bound) / |v| at which GJK hands a separated pair to
/// the certified descent (dimensionless): GJK's direction is then within about
/// √(2·1e-6) ≈ 1.4e-3 rad, close enough for the descent to converge in a few steps, while
/// GJK's slow linear tail on curved pairs (a factor ~2 per iteration) is skipped. Coarser
/// hand-overs (1e-4, 1e-5) leave the bench's box–ellipsoid pair uncertified within
/// [`CERTIFIED_DESCENT_STEPS`] (p_S has a kink, a change of box vertex, about 3e-4 rad from
/// its minimum) and pay for the fallback.
const GJK_HANDOFF_REL_TOLERANCE: f64 = 1e-6;

/// Cap on the support calls of the certified descent before falling back to the full GJK and
/// refinement (a kink at the minimum never certifies).
const CERTIFIED_DESCENT_STEPS: usize = 24;

/// The first sampling radius of the refinement of a separated pair's normal, in multiples of
/// GJK's angular accuracy √(2·tolerance / ρ) (dimensionless): large enough to see the kinks
/// of p_S around GJK's direction, small enough to skip the coarse rounds.
const SEPARATED_SAMPLING_FACTOR: f64 = 2.0;

/// The length scale of a pair, `r1 + r2` from the bounding radii (never zero).
pub fn pair_scale(s1: &dyn ConvexShape, s2: &dyn ConvexShape) -> f64 {
    let s = s1.bounding_radius() + s2.bounding_radius();
    if s.is_finite() && s > 0.0 {
        s
    } else {
        1.0
    }
}

/// The signed L2 distance ρ(S1, S2) of Definition 2 between two placed convex shapes, with
/// the normal and witness points of Theorem 5 (see the module documentation for the
/// conventions and accuracy).
///
/// GJK runs first on S = S2 − S1. If the shapes are separated by more than a quarter of the
/// EPA margin, its result (a bracket of ρ narrower than the tolerance) is kept. Otherwise
/// (near touching, touching, penetrating) EPA runs on S inflated by the margin, which gives
/// the depth, the normal and ρ of either sign. In both cases the normal is then refined on the
/// unit sphere and the witnesses are found from it (see the module documentation). Works for
/// any shapes, including flat or degenerate ones (a segment, a disc); never panics.
pub fn signed_distance(
    s1: &dyn ConvexShape,
    pose1: &Isometry3,
    s2: &dyn ConvexShape,
    pose2: &Isometry3,
    settings: &DistanceSettings,
) -> Contact {
    let scale = pair_scale(s1, s2);
    let abs_tol = settings.rel_tolerance * scale;
    let margin = settings.epa_margin * scale;
    // Work in the frame of S1: coordinates stay small when the pair is far from the origin.
    let diff = MinkowskiDifference::new(s1, s2, &pose1.inv_mul(pose2));
    let centre_offset = diff.centre_offset();
    let initial_dir = if centre_offset.norm_squared() > 0.0 {
        -centre_offset
    } else {
        Vector3::x()
    };
    let gjk_tolerances = GjkTolerances {
        abs_tolerance: abs_tol,
        rel_tolerance: 0.0,
        handover: 0.25 * margin,
        max_iterations: settings.max_gjk_iterations,
    };
    let mut run = GjkRun::new(&diff, &initial_dir);
    // A coarse GJK first: on curved pairs its last iterations converge linearly, while the
    // descent on the sphere from its direction converges fast and certifies itself.
    let coarse = run.run(
        &diff,
        &GjkTolerances {
            rel_tolerance: GJK_HANDOFF_REL_TOLERANCE,
            ..gjk_tolerances
        },
    );
    let separated = match coarse {
        GjkOutcome::Separated {
            dist,
            lower_bound,
            point1,
            point2,
        } => certified_separated(&diff, dist, lower_bound, &point1, &point2)
            .map(|(c, exact)| {
                if exact {
                    c
                } else {
                    with_witnesses(&diff, &c.normal, c.dist, scale, settings)
                }
            })
            .or_else(|| {
                // Not certified (a kink of p_S at the minimum: an edge, a rim): GJK to the
                // full tolerance, then the refinement by gradient sampling.
                match run.run(&diff, &gjk_tolerances) {
                    GjkOutcome::Separated {
                        dist,
                        lower_bound,
                        point1,
                        point2,
                    } => Some(refined_separated(
                        &diff,
                        dist,
                        lower_bound,
                        &point1,
                        &point2,
                        abs_tol,
                        scale,
                        settings,
                    )),
                    GjkOutcome::Close => None,
                }
            }),
        GjkOutcome::Close => None,
    };
    let local = separated.unwrap_or_else(|| {
        let r = epa(
            &diff,
            &EpaTolerances {
                abs_tolerance: abs_tol,
                margin,
                max_iterations: settings.max_epa_iterations,
            },
        );
        // EPA's witnesses are support points at ẑ, a vertex of a flat supporting set rather
        // than the contact: find the corresponding pair (Theorem 5).
        with_witnesses(&diff, &r.normal, r.dist, scale, settings)
    });
    Contact {
        dist: local.dist,
        point1: pose1 * local.point1,
        point2: pose1 * local.point2,
        normal: pose1.rotation * local.normal,
    }
}

/// A certified lower bound of ρ(S1, S2) when the shapes are more than `handover` apart, by
/// GJK alone (no EPA, no witnesses); `None` when they are closer than that, touch or
/// penetrate. The cheap query of a search that needs a distance only where it is positive
/// (whole-hand closing: [`crate::feasible::whole_hand`]). `scale` is the pair's length
/// scale ([`pair_scale`], which the caller may know without asking the shapes).
pub fn separation_lower_bound(
    s1: &dyn ConvexShape,
    pose1: &Isometry3,
    s2: &dyn ConvexShape,
    pose2: &Isometry3,
    handover: f64,
    scale: f64,
    settings: &DistanceSettings,
) -> Option<f64> {
    let diff = MinkowskiDifference::new(s1, s2, &pose1.inv_mul(pose2));
    let centre_offset = diff.centre_offset();
    let initial_dir = if centre_offset.norm_squared() > 0.0 {
        -centre_offset
    } else {
        Vector3::x()
    };
    // A bound within 1 % of the distance is enough to certify an interval of motion free.
    let tolerances = GjkTolerances {
        abs_tolerance: settings.rel_tolerance * scale,
        rel_tolerance: 1e-2,
        handover: handover.max(settings.rel_tolerance * scale),
        max_iterations: settings.max_gjk_iterations,
    };
    match GjkRun::new(&diff, &initial_dir).run(&diff, &tolerances) {
        GjkOutcome::Separated { lower_bound, .. } if lower_bound > 0.0 => Some(lower_bound),
        _ => None,
    }
}

/// The contact of normal `normal` (S1's frame) and signed distance `dist`, with the witness
/// pair of [`contact_witnesses`].
fn with_witnesses(
    diff: &MinkowskiDifference<'_>,
    normal: &UnitVector3,
    dist: f64,
    scale: f64,
    settings: &DistanceSettings,
) -> Contact {
    let (point1, point2) =
        contact_witnesses(diff, normal, dist, scale, settings.max_gjk_iterations);
    Contact {
        dist,
        point1,
        point2,
        normal: *normal,
    }
}

/// A separated pair's contact when a certificate proves ρ and ẑ accurate, from a (possibly
/// coarse) GJK result: v = `point2 − point1` ∈ S, |v| = `dist`, `lower_bound` ≤ ρ. `Some((c,
/// true))` with the witnesses already final when GJK finished exactly; `Some((c, false))`
/// with ρ and ẑ only when the descent certified them; `None` otherwise.
///
/// # The bounds
///
/// Let x* be the point of S = S2 − S1 closest to the origin, ρ = |x*| and ẑ* = −x*/ρ. For any
/// x ∈ S, (x − x*)ᵀx* ≥ 0 (x* is the projection of the origin), hence
/// |x|² ≥ ρ² + |x − x*|², i.e. |x − x*|² ≤ |x|² − ρ².
///
/// * GJK: with x = v and ρ ≥ L (its lower bound), |v − x*|² ≤ |v|² − L² ≤ 2|v|·(|v| − L), so
///   the angle between −v̂ and ẑ* is at most asin(√(2|v|·(|v| − L)) / L) ≈ √(2·bracket/ρ):
///   accepted as it stands below [`SEPARATED_NORMAL_ACCURACY`].
/// * Descent: at a unit z with support point w = s_S(z), f = zᵀw < 0 and tangential part
///   g = w − f·z, −f ≤ ρ ≤ |w| and, with x = w, |w − x*|² ≤ |w|² − ρ² ≤ |w|² − f² = |g|².
///   The part of ẑ* orthogonal to z is that of −(w − (w − x*))/ρ, of length at most 2|g|/ρ,
///   and zᵀẑ* ≥ (−f − |g|)/ρ > 0 when |g| < −f; so sin∠(z, ẑ*) ≤ 2|g|/ρ ≤ 2|g|/(−f). The
///   value is within ρ − (−f) ≤ |w| + f = |g|² / (|w| − f) ≤ |g|² / (−2f) of ρ. Both need no
///   curvature assumption: the descent is accepted when 2|g| ≤ [`CERTIFIED_NORMAL_ACCURACY`]
///   · (−f), which puts ẑ within that angle and ρ within 1e-16·ρ. Where p_S has a kink at
///   its minimum (an edge or a rim against a face) g does not vanish and the certificate
///   fails; the caller then falls back to the full refinement.
fn certified_separated(
    diff: &MinkowskiDifference<'_>,
    dist: f64,
    lower_bound: f64,
    point1: &Point3,
    point2: &Point3,
) -> Option<(Contact, bool)> {
    if let Some(c) = exact_separated(diff, dist, lower_bound, point1, point2) {
        return Some((c, true));
    }
    let start = evaluate(diff, &((point1 - point2) / dist));
    // Stop once the certificate holds for the best lower bound known (ρ ≥ L, so |g| ≤
    // θ·L/2 implies |g| ≤ θ·(−f)/2 once −f ≥ L, checked below).
    let stop_gradient = 0.5 * CERTIFIED_NORMAL_ACCURACY * lower_bound.max(0.0);
    // GJK's direction is within asin(√(2|v|·bracket) / L) of the minimum (see above): steps
    // longer than twice that only overshoot.
    let gjk_angle = (2.0 * dist * (dist - lower_bound).max(0.0)).sqrt() / lower_bound.max(0.0);
    let max_step = 2.0 * gjk_angle.min(1.0);
    let c = zero_tangential_support(
        diff,
        start,
        stop_gradient,
        max_step,
        CERTIFIED_DESCENT_STEPS,
    );
    let f = c.f;
    let g = tangential_support(&c).norm();
    if f < 0.0 && 2.0 * g <= CERTIFIED_NORMAL_ACCURACY * -f {
        Some((
            Contact {
                dist: -f,
                point1: c.support.p1,
                point2: c.support.p2,
                normal: UnitVector3::new_normalize(c.z),
            },
            false,
        ))
    } else {
        None
    }
}

/// The contact of a separated GJK result that is exact to [`SEPARATED_NORMAL_ACCURACY`] (see
/// `certified_separated`), as on polytopes, with GJK's barycentric witnesses put on the
/// supporting planes; `None` if the bracket is too wide for that.
fn exact_separated(
    diff: &MinkowskiDifference<'_>,
    dist: f64,
    lower_bound: f64,
    point1: &Point3,
    point2: &Point3,
) -> Option<Contact> {
    let bracket = dist - lower_bound;
    // Written so that a NaN bracket is not taken as exact.
    let exact = 2.0 * bracket <= SEPARATED_NORMAL_ACCURACY.powi(2) * dist;
    if !exact {
        return None;
    }
    let n = (point1 - point2) / dist;
    let s1 = diff.support1(&(-n));
    let s2 = diff.support2(&n);
    Some(Contact {
        dist: n.dot(&(s1 - s2)),
        point1: point1 + n * n.dot(&(s1 - point1)),
        point2: point2 + n * n.dot(&(s2 - point2)),
        normal: UnitVector3::new_unchecked(n),
    })
}

/// A separated pair's contact from GJK closed to the full tolerance, by the refinement of the
/// normal on the sphere (for pairs the descent alone does not certify).
#[allow(clippy::too_many_arguments)] // The pieces of one GJK outcome and the pair's settings.
fn refined_separated(
    diff: &MinkowskiDifference<'_>,
    dist: f64,
    lower_bound: f64,
    point1: &Point3,
    point2: &Point3,
    abs_tol: f64,
    scale: f64,
    settings: &DistanceSettings,
) -> Contact {
    if let Some(c) = exact_separated(diff, dist, lower_bound, point1, point2) {
        return c;
    }
    // v = point2 − point1 is the closest point of S2 − S1 and ẑ = −v̂, to about
    // √(2·bracket / curvature radius) on curved pairs (GJK stops on the distance bracket,
    // which is quadratic in the angle there). The refinement on the sphere sharpens ẑ: every
    // direction z gives a lower bound −p_S(z) ≤ ρ, the minimum of p_S over the sphere is
    // unique when the sets are separated, and it starts from GJK's direction, so ρ only
    // improves.
    let n = (point1 - point2).normalize();
    let bracket = dist - lower_bound;
    let c = if bracket <= abs_tol {
        // Gradient descent, then gradient sampling for the kinks of p_S (flat faces, edges),
        // from a sampling radius a few times GJK's angular accuracy.
        let radius = SEPARATED_SAMPLING_FACTOR * (2.0 * abs_tol / dist.max(abs_tol)).sqrt();
        gradient_sampling(
            diff,
            descend(diff, &n, abs_tol),
            radius.min(SAMPLING_INITIAL_RADIUS),
            REFINED_NORMAL_RADIUS,
        )
    } else {
        // GJK stopped on rounding (no progress) or its cap before closing its bracket, which
        // happens on curved pairs that nearly touch: the full local refinement.
        local_minimum(diff, &n, abs_tol)
    };
    with_witnesses(
        diff,
        &UnitVector3::new_normalize(c.z),
        -c.f,
        scale,
        settings,
    )
}

/// Applies the rounding rule, eq. (10): from the contact of the cores S1, S2, the contact of
/// their spherical extensions S1^r1 = S1 + r1·B0 and S2^r2 = S2 + r2·B0 (eq. 9).
///
/// ρ(S1^r1, S2^r2) = ρ(S1, S2) − r1 − r2; the normal is unchanged; the witnesses move by the
/// radii along the normal (point1 − r1·ẑ, point2 + r2·ẑ), the support points of the extended
/// sets. `r1`, `r2` ≥ 0 in the caller's length unit.
pub fn round_contact(core: &Contact, r1: f64, r2: f64) -> Contact {
    debug_assert!(r1 >= 0.0 && r2 >= 0.0);
    let n = core.normal.into_inner();
    Contact {
        dist: core.dist - r1 - r2,
        point1: core.point1 - n * r1,
        point2: core.point2 + n * r2,
        normal: core.normal,
    }
}

/// ρ between two rounded shapes S1^r1 and S2^r2 (eq. 9, 10), computed on their cores: the
/// general path on (S1, S2), then [`round_contact`]. This is the per-pair term of eq. (12)
/// for unions of rounded parts. `r1`, `r2` ≥ 0 in the caller's length unit.
pub fn signed_distance_rounded(
    core1: &dyn ConvexShape,
    pose1: &Isometry3,
    r1: f64,
    core2: &dyn ConvexShape,
    pose2: &Isometry3,
    r2: f64,
    settings: &DistanceSettings,
) -> Contact {
    round_contact(
        &signed_distance(core1, pose1, core2, pose2, settings),
        r1,
        r2,
    )
}

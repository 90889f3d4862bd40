//! The classical grasp metrics, for comparison with Q: force closure, the Ferrari–Canny ε in
//! its L1 and L∞ forms, and the volume of the grasp wrench space.
//!
//! # Definitions
//! Each contact i applies wrenches of unit normal force: its *primitive wrenches* are
//! w_ij = [s_ij; (r_i × s_ij) / ρ] for the edges s_ij = n_i + μ_i (cos θ_j o_i + sin θ_j t_i)
//! of its linearised cone (the edges of the σ model with f^U = 1; one edge n_i for
//! frictionless contacts; the soft finger's two torsion edges too), moments divided by the
//! torque scale ρ (a length) so that forces and moments are comparable. f^U is not used: the
//! classical metrics bound the normal forces by 1.
//!
//! - **L1** (Σ_i f_in ≤ 1): the grasp wrench space W₁ = conv(∪_ij w_ij). ε₁ is the radius of
//!   the largest ball about the origin inside W₁, min over W₁'s facets of their distance to
//!   the origin; the **GWS volume** is vol₆(W₁).
//! - **L∞** (every f_in ≤ 1): W∞ = ⊕_i conv({0} ∪ {w_ij}_j), the Minkowski sum of the
//!   contacts' wrench sets (0 included: a contact may push less than the bound, as in the
//!   σ model). ε∞ is its in-radius about the origin. It is the paper's σ seen from every
//!   direction at once: with f^U = 1 and moments scaled by ρ, σ_min(w) is the gauge of W∞,
//!   so ε∞ = 1 / max_{‖u‖=1} σ_min(u).
//! - **Force closure**: the origin strictly inside W₁ (the primitive wrenches positively span
//!   R⁶). Its margin is the signed min over W₁'s facets of the origin's distance to their
//!   planes: ε₁ when positive, ≤ 0 when the origin lies on or outside the hull; 0 when the
//!   primitive wrenches do not span R⁶ (W₁ is flat, no force closure).
//!
//! # Computation
//! The hulls are qhull's (through the `qhull` crate; options `Qt`, triangulated output),
//! never a hand-written hull. The volume is the sum over the triangulated facets of the
//! simplices they span with the centroid of the points. W∞ is the hull of the Minkowski sum
//! of the contacts' point sets, built one contact at a time and reduced to its hull's
//! vertices after each contact: (l+1)^m points for m contacts with l edges at the end
//! (4 contacts of 10 edges: 14 641). Past [`ClassicalSettings::linf_point_limit`] points
//! (counted before any reduction) ε∞ is not computed (`None`), never approximated, and costs
//! nothing.
//!
//! # Torque scale
//! [`default_torque_scale`]: the largest distance from the object's centroid of volume to
//! its surface, from the parts' support points (see there). A caller may give any ρ > 0.

use crate::contact::{wrench_generators, ContactError, ContactModel, GraspContact, TangentBasis};
use crate::geometry::{fibonacci_directions, Object, Point3, Vector3};
use nalgebra::{DMatrix, SMatrix, Vector6};
use qhull::Qh;
use thiserror::Error;

/// A 6-D wrench with its moment divided by the torque scale.
pub type ScaledWrench = Vector6<f64>;

/// The number of cone edges used for an exact (Coulomb) cone, which has no edges of its own.
pub const EXACT_CONE_EDGES: usize = 16;

/// The default largest number of points of the L∞ Minkowski sum, Π (l_i + 1) (before the
/// sum's reduction, see [`linf_points`]): 4,096 admits three contacts of 10 edges (1,331)
/// and twelve frictionless contacts (2¹²), not four contacts of 10 edges (14,641, whose
/// hulls take seconds).
pub const LINF_POINT_LIMIT: usize = 4_096;

/// Relative tolerance of the force-closure test: the margin must exceed this times the
/// largest primitive wrench's norm (qhull's own roundoff is ~1e-15 relative).
pub const FORCE_CLOSURE_TOLERANCE: f64 = 1e-10;

/// Relative tolerance on the singular values below which the primitive wrenches are taken
/// not to span R⁶.
const RANK_TOLERANCE: f64 = 1e-12;

/// Settings of the classical metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassicalSettings {
    /// ρ > 0 (length unit of the contacts): moments are divided by it.
    pub torque_scale: f64,
    /// Edges of the linearised cone for [`ContactModel::ExactCone`] contacts (≥ 3); the
    /// polyhedral models keep their own.
    pub exact_cone_edges: usize,
    /// The largest point count of the L∞ sum that is computed.
    pub linf_point_limit: usize,
    /// Whether to compute ε∞ at all.
    pub linf: bool,
}

impl ClassicalSettings {
    /// Defaults for a torque scale ρ.
    pub fn with_torque_scale(torque_scale: f64) -> Self {
        ClassicalSettings {
            torque_scale,
            exact_cone_edges: EXACT_CONE_EDGES,
            linf_point_limit: LINF_POINT_LIMIT,
            linf: true,
        }
    }
}

/// The classical metrics of one grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassicalMetrics {
    /// Whether the grasp is force closure (margin above [`FORCE_CLOSURE_TOLERANCE`]).
    pub force_closure: bool,
    /// The signed margin of the test (see the module docs), in units of the scaled wrench.
    pub force_closure_margin: f64,
    /// ε₁ = max(margin, 0).
    pub eps_l1: f64,
    /// ε∞, `None` when not computed (not asked for, too many points, or a sum qhull cannot
    /// hull).
    pub eps_linf: Option<f64>,
    /// vol₆(W₁) (0 when W₁ is flat).
    pub gws_volume: f64,
    /// The torque scale ρ used.
    pub torque_scale: f64,
    /// The cone edges per frictional contact (`None` for frictionless contacts).
    pub edges: Option<usize>,
    /// The number of primitive wrenches.
    pub primitive_wrenches: usize,
    /// The points of the last L∞ Minkowski sum given to qhull (0 when not computed).
    pub linf_points: usize,
}

/// Why the metrics could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ClassicalError {
    /// Bad contact data or model.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// A torque scale that is not a positive finite length.
    #[error("torque scale must be a positive finite length, got {0}")]
    BadTorqueScale(f64),
    /// Fewer than 3 edges for the exact cone.
    #[error("exact_cone_edges must be at least 3, got {0}")]
    TooFewEdges(usize),
    /// qhull failed on a full-dimensional point set.
    #[error("qhull: {0}")]
    Qhull(String),
}

/// The metrics of a hull about the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullMetrics {
    /// Whether the points span R⁶ (otherwise the other fields are 0).
    pub full_dimensional: bool,
    /// The signed min over facets of the origin's distance to the facet's plane (positive
    /// inside): the in-radius about the origin when positive.
    pub margin: f64,
    /// The hull's 6-volume.
    pub volume: f64,
    /// The facets of the triangulated hull.
    pub facets: usize,
    /// The outward unit normal of a facet nearest the origin.
    pub nearest_normal: Vector6<f64>,
}

/// The primitive wrenches of `contacts` grouped by contact (see the module docs).
pub fn primitive_wrenches(
    contacts: &[GraspContact],
    model: &ContactModel,
    basis: TangentBasis,
    settings: &ClassicalSettings,
) -> Result<Vec<Vec<ScaledWrench>>, ClassicalError> {
    let rho = settings.torque_scale;
    if !(rho.is_finite() && rho > 0.0) {
        return Err(ClassicalError::BadTorqueScale(rho));
    }
    let model = match *model {
        ContactModel::ExactCone => {
            if settings.exact_cone_edges < 3 {
                return Err(ClassicalError::TooFewEdges(settings.exact_cone_edges));
            }
            ContactModel::LinearizedFriction {
                edges: settings.exact_cone_edges,
            }
        }
        m => m,
    };
    let unit: Vec<GraspContact> = contacts
        .iter()
        .map(|c| GraspContact {
            f_max: 1.0,
            ..c.clone()
        })
        .collect();
    let gen = wrench_generators(&unit, &model, basis)?;
    let mut out = vec![Vec::new(); gen.contacts];
    for (j, &i) in gen.group.iter().enumerate() {
        let mut w: ScaledWrench = gen.columns.column(j).into_owned();
        for r in 3..6 {
            w[r] /= rho;
        }
        out[i].push(w);
    }
    Ok(out)
}

/// Whether `points` span R⁶ affinely (the singular values about their centroid), and the
/// centroid.
fn spans(points: &[ScaledWrench]) -> (bool, ScaledWrench) {
    let n = points.len();
    let centroid = points.iter().sum::<ScaledWrench>() / n.max(1) as f64;
    if n < 7 {
        return (false, centroid);
    }
    let m = DMatrix::from_fn(6, n, |r, c| points[c][r] - centroid[r]);
    let sv = m.singular_values();
    let max = sv.max();
    (max > 0.0 && sv.min() > RANK_TOLERANCE * max, centroid)
}

fn qhull_of(points: &[ScaledWrench]) -> Result<Qh<'static>, ClassicalError> {
    Qh::builder()
        .triangulate(true)
        .build_from_iter(points.iter().map(|p| p.iter().copied().collect::<Vec<_>>()))
        .map_err(|e| ClassicalError::Qhull(e.to_string()))
}

/// Margin, volume and nearest facet of the hull of `points` about the origin (qhull).
pub fn hull_metrics(points: &[ScaledWrench]) -> Result<HullMetrics, ClassicalError> {
    let (full, centroid) = spans(points);
    if !full {
        return Ok(HullMetrics {
            full_dimensional: false,
            margin: 0.0,
            volume: 0.0,
            facets: 0,
            nearest_normal: Vector6::zeros(),
        });
    }
    let qh = qhull_of(points)?;
    let mut margin = f64::INFINITY;
    let mut nearest = Vector6::zeros();
    let mut volume = 0.0;
    let mut facets = 0;
    for f in qh.facets() {
        let normal = f
            .normal()
            .ok_or_else(|| ClassicalError::Qhull("a facet without a normal".into()))?;
        // qhull's plane: normal · x + offset = 0, normal outward and unit, offset < 0 for
        // interior points; the origin's signed distance inside is −offset.
        let d = -f.offset();
        if d < margin {
            margin = d;
            nearest = Vector6::from_column_slice(normal);
        }
        let verts = f
            .vertices()
            .ok_or_else(|| ClassicalError::Qhull("a facet without vertices".into()))?;
        let mut m = SMatrix::<f64, 6, 6>::zeros();
        let mut k = 0;
        for v in verts.iter() {
            let p = v
                .point()
                .ok_or_else(|| ClassicalError::Qhull("a vertex without coordinates".into()))?;
            if k < 6 {
                for r in 0..6 {
                    m[(r, k)] = p[r] - centroid[r];
                }
            }
            k += 1;
        }
        if k != 6 {
            return Err(ClassicalError::Qhull(format!(
                "a triangulated facet with {k} vertices"
            )));
        }
        volume += m.determinant().abs() / 720.0;
        facets += 1;
    }
    Ok(HullMetrics {
        full_dimensional: true,
        margin,
        volume,
        facets,
        nearest_normal: nearest,
    })
}

/// The vertices of the hull of `points`: qhull in the points' affine span (projected onto
/// its principal axes when it is not all of R⁶), the two ends of a segment, or the one point.
fn hull_vertices(points: Vec<ScaledWrench>) -> Result<Vec<ScaledWrench>, ClassicalError> {
    let n = points.len();
    if n <= 2 {
        return Ok(points);
    }
    let centroid = points.iter().sum::<ScaledWrench>() / n as f64;
    let m = DMatrix::from_fn(6, n, |r, c| points[c][r] - centroid[r]);
    let svd = m.svd(true, false);
    let u = svd.u.as_ref().expect("u was asked for");
    let max = svd.singular_values.max();
    let axes: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| max > 0.0 && svd.singular_values[i] > RANK_TOLERANCE * max)
        .collect();
    let coords = |p: &ScaledWrench| -> Vec<f64> {
        axes.iter()
            .map(|&i| u.column(i).dot(&(p - centroid)))
            .collect()
    };
    match axes.len() {
        0 => Ok(vec![points[0]]),
        1 => {
            let t: Vec<f64> = points.iter().map(|p| coords(p)[0]).collect();
            let (mut lo, mut hi) = (0, 0);
            for (i, &x) in t.iter().enumerate() {
                if x < t[lo] {
                    lo = i;
                }
                if x > t[hi] {
                    hi = i;
                }
            }
            Ok(vec![points[lo], points[hi]])
        }
        _ => {
            let qh = Qh::builder()
                .triangulate(true)
                .build_from_iter(points.iter().map(coords))
                .map_err(|e| ClassicalError::Qhull(e.to_string()))?;
            let mut idx: Vec<usize> = qh
                .vertices()
                .map(|v| {
                    v.index(&qh).ok_or_else(|| {
                        ClassicalError::Qhull("a vertex not among the points".into())
                    })
                })
                .collect::<Result<_, _>>()?;
            idx.sort_unstable();
            Ok(idx.into_iter().map(|i| points[i]).collect())
        }
    }
}

/// The points of W∞ = ⊕_i conv({0} ∪ `sets[i]`), reduced to the vertices of their hull
/// after each contact; `None` when the sum has more than `limit` points, counted before it
/// is formed: Π_i of the vertex counts of conv({0} ∪ `sets[i]`) (l + 1 for a cone of l
/// edges; 2 for a frictionless contact, or edges that coincide at μ = 0). A grasp past the
/// limit costs only its contacts' own small hulls.
pub fn linf_points(
    sets: &[Vec<ScaledWrench>],
    limit: usize,
) -> Result<Option<Vec<ScaledWrench>>, ClassicalError> {
    let reduced = sets
        .iter()
        .map(|set| {
            let mut with_zero = Vec::with_capacity(set.len() + 1);
            with_zero.push(ScaledWrench::zeros());
            with_zero.extend_from_slice(set);
            hull_vertices(with_zero)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let count = reduced
        .iter()
        .try_fold(1usize, |n, set| n.checked_mul(set.len()));
    if count.is_none_or(|n| n > limit) {
        return Ok(None);
    }
    let mut acc = vec![ScaledWrench::zeros()];
    for set in &reduced {
        let mut next = Vec::with_capacity(acc.len() * set.len());
        for a in &acc {
            for w in set {
                next.push(a + w);
            }
        }
        acc = hull_vertices(next)?;
    }
    Ok(Some(acc))
}

/// The classical metrics of a grasp (see the module docs).
pub fn classical_metrics(
    contacts: &[GraspContact],
    model: &ContactModel,
    basis: TangentBasis,
    settings: &ClassicalSettings,
) -> Result<ClassicalMetrics, ClassicalError> {
    let sets = primitive_wrenches(contacts, model, basis, settings)?;
    let all: Vec<ScaledWrench> = sets.iter().flatten().copied().collect();
    let l1 = hull_metrics(&all)?;
    let scale = all.iter().map(|w| w.norm()).fold(0.0, f64::max);
    let force_closure = l1.full_dimensional && l1.margin > FORCE_CLOSURE_TOLERANCE * scale;
    // ε∞ is `None` past the point limit, and where qhull cannot make the sum's hull (a
    // topology error on a sum of many coplanar facets): never approximated, and never the
    // end of the other metrics.
    let linf = || -> Result<Option<(f64, usize)>, ClassicalError> {
        let Some(points) = linf_points(&sets, settings.linf_point_limit)? else {
            return Ok(None);
        };
        let h = hull_metrics(&points)?;
        let eps = if h.full_dimensional {
            h.margin.max(0.0)
        } else {
            0.0
        };
        Ok(Some((eps, points.len())))
    };
    let (eps_linf, linf_points_count) = match settings.linf.then(linf) {
        Some(Ok(Some((eps, n)))) => (Some(eps), n),
        Some(Err(ClassicalError::Qhull(_))) | Some(Ok(None)) | None => (None, 0),
        Some(Err(e)) => return Err(e),
    };
    let edges = match *model {
        ContactModel::LinearizedFriction { edges } | ContactModel::SoftFinger { edges, .. } => {
            Some(edges)
        }
        ContactModel::ExactCone => Some(settings.exact_cone_edges),
        ContactModel::Frictionless => None,
    };
    Ok(ClassicalMetrics {
        force_closure,
        force_closure_margin: l1.margin,
        eps_l1: l1.margin.max(0.0),
        eps_linf,
        gws_volume: l1.volume,
        torque_scale: settings.torque_scale,
        edges,
        primitive_wrenches: all.len(),
        linf_points: linf_points_count,
    })
}

/// The number of directions sampled per part by [`default_torque_scale`].
pub const TORQUE_SCALE_DIRECTIONS: usize = 2000;

/// The default torque scale ρ of `object`: the largest distance from its centroid of volume
/// to its surface.
///
/// The centroid is the volume-weighted mean of the parts' centroids (overlapping parts are
/// counted twice where they overlap): from their closed-form volume moments
/// ([`crate::mass`]) when every part has them and none is rounded, otherwise from the hulls
/// of each part's support points in [`TORQUE_SCALE_DIRECTIONS`] Fibonacci directions (qhull
/// in 3-D). ρ is the largest distance from the centroid to a support point in those
/// directions. The farthest point of a convex set from a point is one of its extreme points,
/// so ρ is exact up to the sampling of the extreme points (a relative error of order 1e-3 or
/// less for curved parts, none for polytopes whose vertices are sampled).
pub fn default_torque_scale(object: &Object) -> Result<f64, ClassicalError> {
    let dirs = fibonacci_directions(TORQUE_SCALE_DIRECTIONS);
    let support_points: Vec<Vec<Point3>> = object
        .parts()
        .iter()
        .map(|part| {
            dirs.iter()
                .map(|d| part.shape.support_point(&part.pose, d) + d * part.rounding)
                .collect()
        })
        .collect();
    let closed_forms = object
        .parts()
        .iter()
        .map(|part| {
            (part.rounding == 0.0)
                .then(|| part.shape.volume_moments())
                .flatten()
                .map(|m| m.transformed(&part.pose))
        })
        .collect::<Option<Vec<_>>>()
        .and_then(|ms| {
            ms.iter()
                .fold(crate::mass::VolumeMoments::zero(), |a, m| a.sum(m))
                .centroid()
        });
    let all_points = || support_points.iter().flatten();
    let centre = match closed_forms {
        Some(c) => c.coords,
        None => {
            let mut weighted = Vector3::zeros();
            let mut total = 0.0;
            for pts in &support_points {
                let (vol, c) = hull_volume_centroid(pts)?;
                weighted += c.coords * vol;
                total += vol;
            }
            if total > 0.0 {
                weighted / total
            } else {
                all_points().map(|p| p.coords).sum::<Vector3>()
                    / support_points.iter().map(Vec::len).sum::<usize>().max(1) as f64
            }
        }
    };
    let rho = all_points()
        .map(|p| (p.coords - centre).norm())
        .fold(0.0, f64::max);
    if !(rho.is_finite() && rho > 0.0) {
        return Err(ClassicalError::BadTorqueScale(rho));
    }
    Ok(rho)
}

/// Volume and centroid of the hull of 3-D points (0 and the mean for a flat set).
fn hull_volume_centroid(points: &[Point3]) -> Result<(f64, Point3), ClassicalError> {
    let mean = points.iter().map(|p| p.coords).sum::<Vector3>() / points.len().max(1) as f64;
    let m = DMatrix::from_fn(3, points.len(), |r, c| points[c][r] - mean[r]);
    let sv = m.singular_values();
    if points.len() < 4 || sv.min() <= RANK_TOLERANCE * sv.max() {
        return Ok((0.0, Point3::from(mean)));
    }
    let qh = Qh::builder()
        .triangulate(true)
        .build_from_iter(points.iter().map(|p| [p.x, p.y, p.z]))
        .map_err(|e| ClassicalError::Qhull(e.to_string()))?;
    let mut vol = 0.0;
    let mut moment = Vector3::zeros();
    for f in qh.facets() {
        let verts = f
            .vertices()
            .ok_or_else(|| ClassicalError::Qhull("a facet without vertices".into()))?;
        let v: Vec<Vector3> = verts
            .iter()
            .filter_map(|v| v.point().map(|p| Vector3::new(p[0], p[1], p[2]) - mean))
            .collect();
        if v.len() != 3 {
            return Err(ClassicalError::Qhull(
                "a triangulated facet without 3 vertices".into(),
            ));
        }
        let t = v[0].dot(&v[1].cross(&v[2])).abs() / 6.0;
        vol += t;
        moment += (v[0] + v[1] + v[2]) / 4.0 * t;
    }
    Ok((vol, Point3::from(mean + moment / vol)))
}

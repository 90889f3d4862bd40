//! Shared fixtures of the LP tests: seeded generators of grasp-like and degenerate
//! generator sets and right-hand sides, certificate checks, and the clarabel comparison.
#![allow(dead_code)] // each test binary uses a different subset of the fixtures

use grasplan::lp::reference::{sigma_min_clarabel, ReferenceStatus};
use grasplan::lp::{SigmaOutcome, SigmaProblem, SigmaSolver, SimplexSettings, Wrench};
use nalgebra::{Matrix6xX, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// σ agreement with clarabel, relative to σ (σ is positively homogeneous in b, and the
/// right-hand sides span 1e-6 to 1e6 of the grasps' scale: an error relative to max(1, σ)
/// would accept anything for the small ones).
pub const CLARABEL_TOL: f64 = 1e-8;
/// Warm against cold start, relative to σ: the solver's tolerances (1e-11 on the scaled
/// problem) keep them within about 1e-10; the largest of the 105,000 cases of `lp_random` is
/// 1.8e-10 (an interior b, the next largest 1.5e-11).
pub const WARM_TOL: f64 = 2e-10;

/// |a − b| relative to the larger of |a|, |b| (0 when both are 0).
pub fn rel_err(a: f64, b: f64) -> f64 {
    let scale = a.abs().max(b.abs());
    if scale == 0.0 {
        0.0
    } else {
        (a - b).abs() / scale
    }
}
/// Certificate tolerance on the scaled problem (rows at unit max-norm).
pub const CERT_TOL: f64 = 1e-8;

/// A generator set with its row scale of reference: force rows scale 1, moment rows
/// scale `length`.
pub struct Generators {
    pub cols: Vec<[f64; 6]>,
    pub groups: Vec<usize>,
    pub weights: Vec<f64>,
    pub num_groups: usize,
    pub length: f64,
}

impl Generators {
    pub fn problem(&self) -> SigmaProblem {
        let m = Matrix6xX::from_fn(self.cols.len(), |i, j| self.cols[j][i]);
        SigmaProblem::new(
            m,
            self.groups.clone(),
            self.weights.clone(),
            self.num_groups,
        )
        .unwrap()
    }
}

/// [f; r × f], with moment components at rounding level (≤ 1e-13 |r||f|) set to exactly 0,
/// so that a force through the origin has an exactly zero moment for both solvers.
fn wrench(r: Vector3<f64>, f: Vector3<f64>) -> [f64; 6] {
    let noise = 1e-13 * r.norm() * f.norm();
    let m = r.cross(&f).map(|v| if v.abs() <= noise { 0.0 } else { v });
    [f.x, f.y, f.z, m.x, m.y, m.z]
}

fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

/// Contacts at points `r` with inward normals `n`: a linearised cone of `l` edges
/// s = n + μ(cos θ o + sin θ t) (μ = 0: the normal only, `l` copies of it), weight 1/f^U.
pub fn contacts(
    rng: &mut ChaCha8Rng,
    points: &[Vector3<f64>],
    normals: &[Vector3<f64>],
    mu: f64,
    l: usize,
    length: f64,
) -> Generators {
    let mut g = Generators {
        cols: vec![],
        groups: vec![],
        weights: vec![],
        num_groups: points.len(),
        length,
    };
    for (i, (r, n)) in points.iter().zip(normals).enumerate() {
        let fu = rng.random_range(0.5..20.0);
        let o = n.cross(&unit(rng)).normalize();
        let t = n.cross(&o);
        let phase = rng.random_range(0.0..std::f64::consts::TAU);
        for h in 0..l {
            let th = phase + std::f64::consts::TAU * h as f64 / l as f64;
            let s = n + mu * (th.cos() * o + th.sin() * t);
            g.cols.push(wrench(*r, s * fu));
            g.groups.push(i);
            g.weights.push(1.0);
        }
    }
    g
}

/// m contacts on a sphere of radius `radius` with inward normals (optionally tilted).
pub fn sphere_grasp(rng: &mut ChaCha8Rng, m: usize, l: usize, mu: f64, radius: f64) -> Generators {
    let tilt = if rng.random_bool(0.5) { 0.0 } else { 0.3 };
    let mut pts = vec![];
    let mut nrm = vec![];
    for _ in 0..m {
        let p = unit(rng);
        pts.push(p * radius);
        nrm.push((-p + tilt * unit(rng)).normalize());
    }
    contacts(rng, &pts, &nrm, mu, l, radius)
}

/// m contacts on one line (torque about it cannot be resisted without friction).
pub fn line_grasp(rng: &mut ChaCha8Rng, m: usize, l: usize, mu: f64, radius: f64) -> Generators {
    let d = unit(rng);
    let mut pts = vec![];
    let mut nrm = vec![];
    for i in 0..m {
        let s = if i % 2 == 0 { -1.0 } else { 1.0 } * rng.random_range(0.2..1.0);
        pts.push(d * s * radius);
        let n = if rng.random_bool(0.5) {
            -d * s.signum()
        } else {
            (-d * s.signum() + 0.5 * unit(rng)).normalize()
        };
        nrm.push(n);
    }
    contacts(rng, &pts, &nrm, mu, l, radius)
}

/// Generic Gaussian-like columns in random groups, then degeneracies: repeated, zero
/// and positively parallel columns.
pub fn degenerate_columns(rng: &mut ChaCha8Rng, length: f64) -> Generators {
    let m = rng.random_range(1..=4);
    let n = rng.random_range(1..=16);
    let mut g = Generators {
        cols: vec![],
        groups: vec![],
        weights: vec![],
        num_groups: m,
        length,
    };
    for _ in 0..n {
        let mut c = [0.0; 6];
        for (i, v) in c.iter_mut().enumerate() {
            *v = rng.random_range(-1.0..1.0) * if i < 3 { 1.0 } else { length };
        }
        if rng.random_bool(0.2) {
            // A low-dimensional family: zero some rows.
            c[rng.random_range(0..6)] = 0.0;
        }
        g.cols.push(c);
        g.groups.push(rng.random_range(0..m));
        g.weights.push(rng.random_range(0.2..5.0));
    }
    let extra = rng.random_range(0..=4);
    for _ in 0..extra {
        let k = rng.random_range(0..g.cols.len());
        let c = g.cols[k];
        match rng.random_range(0..3) {
            0 => g.cols.push(c),
            1 => g.cols.push([0.0; 6]),
            _ => {
                let s = rng.random_range(0.1..10.0);
                g.cols.push(c.map(|v| v * s));
            }
        }
        g.groups.push(rng.random_range(0..m));
        g.weights.push(rng.random_range(0.2..5.0));
    }
    g
}

/// A family of right-hand sides for `g`: random, zero, interior, on a face (boundary),
/// the negation of an interior point, very small/large scales, and repeats of the previous
/// one.
pub fn rhs_family(rng: &mut ChaCha8Rng, g: &Generators, count: usize) -> Vec<Wrench> {
    let n = g.cols.len();
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        let kind = rng.random_range(0..10);
        if kind == 9 {
            // A repeated right-hand side (the warm start must reuse its own basis).
            let last = out.last().copied().unwrap_or_else(Wrench::zeros);
            out.push(last);
            continue;
        }
        let mut b = Wrench::zeros();
        match kind {
            0 | 1 => {
                for i in 0..6 {
                    b[i] = rng.random_range(-1.0..1.0) * if i < 3 { 1.0 } else { g.length };
                }
            }
            2 => {}
            3 | 4 => {
                for c in &g.cols {
                    let w = rng.random_range(0.0..1.0);
                    for i in 0..6 {
                        b[i] += w * c[i];
                    }
                }
            }
            5 | 6 => {
                // One or two generators: on the boundary of the cone unless interior.
                let k = rng.random_range(1..=2usize.min(n.max(1)));
                for _ in 0..k {
                    if n == 0 {
                        break;
                    }
                    let c = g.cols[rng.random_range(0..n)];
                    let w = rng.random_range(0.1..2.0);
                    for i in 0..6 {
                        b[i] += w * c[i];
                    }
                }
            }
            7 => {
                for c in &g.cols {
                    let w = rng.random_range(0.0..1.0);
                    for i in 0..6 {
                        b[i] -= w * c[i];
                    }
                }
            }
            _ => {
                // Very small or large: a random b, or an interior point of the cone (a
                // feasible b, so that the small σ's are compared too).
                if rng.random_bool(0.5) {
                    for i in 0..6 {
                        b[i] = rng.random_range(-1.0..1.0) * if i < 3 { 1.0 } else { g.length };
                    }
                } else {
                    for c in &g.cols {
                        let w = rng.random_range(0.0..1.0);
                        for i in 0..6 {
                            b[i] += w * c[i];
                        }
                    }
                }
                b *= if rng.random_bool(0.5) { 1e-6 } else { 1e6 };
            }
        }
        out.push(b);
    }
    out
}

/// Physical row scale: 1 for the force rows, 1/length for the moment rows.
fn phys(length: f64) -> [f64; 6] {
    [1.0, 1.0, 1.0, 1.0 / length, 1.0 / length, 1.0 / length]
}

/// Checks the solver's last Optimal answer by its own certificates, in physically scaled
/// rows (force rows as they are, moment rows divided by the grasp's length): λ ≥ 0 with a
/// backward error of CERT_TOL, group sums ≤ σ, the dual (z, v) feasible, and zero gap.
pub fn certify_optimal(
    p: &SigmaProblem,
    b: &Wrench,
    s: &SigmaSolver,
    length: f64,
) -> Result<(), String> {
    let sigma = s.sigma().ok_or("not optimal")?;
    let lambda = s.lambda().unwrap();
    let d = phys(length);
    let mut res = [0.0; 6];
    let mut mag = (0..6).fold(0.0f64, |a, i| a.max((b[i] * d[i]).abs()));
    let mut terms = 0.0;
    for i in 0..6 {
        res[i] = -b[i] * d[i];
    }
    let mut gsum = vec![0.0; p.num_groups()];
    for (j, &l) in lambda.iter().enumerate() {
        if l < 0.0 {
            return Err(format!("lambda[{j}] = {l} < 0"));
        }
        let mut cmax = 0.0f64;
        for i in 0..6 {
            res[i] += p.columns()[(i, j)] * d[i] * l;
            cmax = cmax.max((p.columns()[(i, j)] * d[i]).abs());
        }
        terms += cmax * l;
        gsum[p.groups()[j]] += p.weights()[j] * l;
    }
    mag = mag.max(terms).max(1e-300);
    for (i, r) in res.iter().enumerate() {
        if r.abs() > CERT_TOL * mag {
            return Err(format!("primal residual row {i}: {}", r / mag));
        }
    }
    for (g, &v) in gsum.iter().enumerate() {
        if v > sigma + CERT_TOL * sigma.max(1e-300) {
            return Err(format!("group {g} sum {v} > sigma {sigma}"));
        }
    }
    let dual = s.dual().unwrap();
    let vsum: f64 = dual.v.iter().sum();
    if dual.v.iter().any(|&v| v < -CERT_TOL) || vsum > 1.0 + CERT_TOL {
        return Err(format!("dual v infeasible: {:?}", dual.v));
    }
    for j in 0..p.num_columns() {
        let c = p.weights()[j];
        let mut az = 0.0;
        let mut mag = 0.0;
        for i in 0..6 {
            az += p.columns()[(i, j)] * dual.z[i] / c;
            mag += (p.columns()[(i, j)] * dual.z[i] / c).abs();
        }
        if az > dual.v[p.groups()[j]] + CERT_TOL * (1.0 + mag) {
            return Err(format!("dual row {j}: {az} > {}", dual.v[p.groups()[j]]));
        }
    }
    let bz = b.dot(&dual.z);
    let bzmag: f64 = (0..6).map(|i| (b[i] * dual.z[i]).abs()).sum();
    if (bz - sigma).abs() > CERT_TOL * sigma.max(bzmag).max(1e-300) {
        return Err(format!("gap: bz {bz} vs sigma {sigma}"));
    }
    Ok(())
}

/// Checks the solver's last Infeasible answer by its Farkas certificate z, in physically
/// scaled rows: every a_jᵀz ≤ CERT_TOL (relative to |a_j| |z|) and bᵀz > 0.
pub fn certify_infeasible(
    p: &SigmaProblem,
    b: &Wrench,
    s: &SigmaSolver,
    length: f64,
) -> Result<(), String> {
    let z = s.infeasibility_certificate().ok_or("not infeasible")?;
    let d = phys(length);
    let mut zp = [0.0; 6];
    for i in 0..6 {
        zp[i] = z[i] / d[i];
    }
    let zn = zp.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if zn == 0.0 {
        return Err("zero certificate".into());
    }
    let mut worst = 0.0f64;
    for j in 0..p.num_columns() {
        let mut az = 0.0;
        let mut cn = 0.0f64;
        for i in 0..6 {
            let a = p.columns()[(i, j)] * d[i];
            az += a * zp[i] / zn;
            cn = cn.max(a.abs());
        }
        if cn > 0.0 {
            worst = worst.max(az / cn);
        }
    }
    let bn = (0..6).fold(0.0f64, |a, i| a.max((b[i] * d[i]).abs()));
    let bz: f64 = (0..6).map(|i| b[i] * d[i] * zp[i] / zn).sum::<f64>() / bn;
    if worst > CERT_TOL {
        return Err(format!("a_j^T z = {worst} > 0"));
    }
    if bz.is_nan() || bz <= 0.0 {
        return Err(format!("b^T z = {bz} <= 0"));
    }
    Ok(())
}

/// Counters of a comparison run.
#[derive(Debug, Default)]
pub struct Tally {
    pub cases: usize,
    pub both_optimal: usize,
    pub both_infeasible: usize,
    /// clarabel not `Solved`/`PrimalInfeasible`: decided by our certificate.
    pub clarabel_inaccurate: usize,
    /// Exact clarabel status that disagrees with ours (tolerance-boundary cases): decided
    /// by our certificate.
    pub disagreements: usize,
    /// Of those: both optimal with different σ; clarabel optimal, ours infeasible; and
    /// the reverse.
    pub disagree_value: usize,
    pub disagree_ours_infeasible: usize,
    pub disagree_ours_optimal: usize,
    pub warm_zero_pivot: usize,
    /// Optimal cases with 0 < σ < 1e-4 (right-hand sides scaled down), compared relatively.
    pub small_sigma: usize,
    /// Cases with b = 0 (σ = 0 exactly).
    pub zero_rhs: usize,
    pub max_rel_err: f64,
    pub max_warm_err: f64,
}

/// Solves every right-hand side cold and warm (the warm start chained along the list),
/// compares with clarabel, and checks certificates where clarabel cannot decide.
pub fn compare(g: &Generators, rhs: &[Wrench], tally: &mut Tally) {
    let p = g.problem();
    let mut cold = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
    let mut warm = SigmaSolver::new(&p, SimplexSettings::default()).unwrap();
    let mut prev: Option<(Wrench, SigmaOutcome)> = None;
    for b in rhs {
        tally.cases += 1;
        let oc = cold.solve_cold(b).unwrap();
        let ow = warm.solve_warm(b).unwrap();
        if let Some((pb, SigmaOutcome::Optimal { .. })) = prev {
            if pb == *b {
                assert!(warm.stats().warm_zero_pivot, "a repeated b needed pivots");
            }
        }
        prev = Some((*b, ow));
        if warm.stats().warm_zero_pivot {
            tally.warm_zero_pivot += 1;
        }
        let ctx = || format!("problem {:?}\nb = {:?}", p, b.as_slice());
        assert!(
            !matches!(oc, SigmaOutcome::IterationLimit)
                && !matches!(ow, SigmaOutcome::IterationLimit),
            "iteration limit\n{}",
            ctx()
        );
        // Warm against cold.
        match (oc, ow) {
            (SigmaOutcome::Optimal { sigma: a }, SigmaOutcome::Optimal { sigma: w }) => {
                assert!(rel_err(a, w) <= WARM_TOL, "warm {w} vs cold {a}\n{}", ctx());
                tally.max_warm_err = tally.max_warm_err.max(rel_err(a, w));
                if a > 0.0 && a < 1e-4 {
                    tally.small_sigma += 1;
                }
            }
            (x, y) if x == y => {}
            _ => {
                // Statuses differ: only acceptable at the tolerance boundary, with both
                // answers certified.
                check_cert(&p, b, &cold, oc, g.length)
                    .unwrap_or_else(|e| panic!("cold: {e}\n{}", ctx()));
                check_cert(&p, b, &warm, ow, g.length)
                    .unwrap_or_else(|e| panic!("warm: {e}\n{}", ctx()));
            }
        }
        let r = sigma_min_clarabel(&p, b);
        if *b == Wrench::zeros() {
            // σ(0) = 0 exactly (λ = 0); clarabel's σ is then zero to its tolerance.
            assert_eq!(oc, SigmaOutcome::Optimal { sigma: 0.0 }, "b = 0\n{}", ctx());
            assert!(
                r.status == ReferenceStatus::Optimal && r.sigma.abs() <= CLARABEL_TOL,
                "b = 0: clarabel {:?} {}\n{}",
                r.raw_status,
                r.sigma,
                ctx()
            );
            tally.both_optimal += 1;
            tally.zero_rhs += 1;
            continue;
        }
        match (r.status, oc) {
            (ReferenceStatus::Optimal, SigmaOutcome::Optimal { sigma }) => {
                let err = rel_err(sigma, r.sigma);
                if err <= CLARABEL_TOL {
                    tally.both_optimal += 1;
                    tally.max_rel_err = tally.max_rel_err.max(err);
                } else {
                    tally.disagreements += 1;
                    tally.disagree_value += 1;
                    if tally.disagree_value <= 3 {
                        eprintln!(
                            "VALUE sigma {sigma} clarabel {} {:?}\n{}",
                            r.sigma,
                            r.raw_status,
                            ctx()
                        );
                    }
                    certify_optimal(&p, b, &cold, g.length).unwrap_or_else(|e| {
                        panic!("sigma {sigma} vs clarabel {}: {e}\n{}", r.sigma, ctx())
                    });
                }
            }
            (ReferenceStatus::Infeasible, SigmaOutcome::Infeasible) => tally.both_infeasible += 1,
            (ReferenceStatus::Inaccurate, _) => {
                tally.clarabel_inaccurate += 1;
                check_cert(&p, b, &cold, oc, g.length).unwrap_or_else(|e| {
                    panic!("clarabel {:?}; ours {oc:?}: {e}\n{}", r.raw_status, ctx())
                });
            }
            _ => {
                tally.disagreements += 1;
                if oc.is_infeasible() {
                    tally.disagree_ours_infeasible += 1;
                    if tally.disagree_ours_infeasible <= 3 {
                        eprintln!(
                            "OURS INF clarabel {} {:?}\n{}",
                            r.sigma,
                            r.raw_status,
                            ctx()
                        );
                    }
                } else {
                    tally.disagree_ours_optimal += 1;
                    if tally.disagree_ours_optimal <= 3 {
                        eprintln!(
                            "OURS OPT {oc:?} clarabel {} {:?}\n{}",
                            r.sigma,
                            r.raw_status,
                            ctx()
                        );
                    }
                }
                check_cert(&p, b, &cold, oc, g.length).unwrap_or_else(|e| {
                    panic!(
                        "clarabel {:?} {}; ours {oc:?}: {e}\n{}",
                        r.raw_status,
                        r.sigma,
                        ctx()
                    )
                });
            }
        }
    }
}

fn check_cert(
    p: &SigmaProblem,
    b: &Wrench,
    s: &SigmaSolver,
    o: SigmaOutcome,
    length: f64,
) -> Result<(), String> {
    match o {
        SigmaOutcome::Optimal { .. } => certify_optimal(p, b, s, length),
        SigmaOutcome::Infeasible => certify_infeasible(p, b, s, length),
        SigmaOutcome::IterationLimit => Err("iteration limit".into()),
    }
}

/// Asserts the tally is sound: disagreements rare, and the run covered what it claims to:
/// both verdicts agreed on (at least a third of the cases optimal, a tenth infeasible), and
/// small σ's (scaled-down right-hand sides, at least 0.5 % of the cases) compared relatively.
pub fn report(name: &str, t: &Tally) {
    eprintln!("{name}: {t:?}");
    assert!(
        t.disagreements * 1000 <= t.cases,
        "{name}: too many certified disagreements: {t:?}"
    );
    assert!(
        t.both_optimal * 3 >= t.cases,
        "{name}: too few optimal cases: {t:?}"
    );
    assert!(
        t.both_infeasible * 10 >= t.cases,
        "{name}: too few infeasible cases: {t:?}"
    );
    assert!(
        t.small_sigma * 200 >= t.cases,
        "{name}: small σ's in fewer than 0.5 % of the cases: {t:?}"
    );
}

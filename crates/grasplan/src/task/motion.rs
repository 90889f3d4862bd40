//! Tasks from an object's motion: the pose over time, gravity and the mass properties give
//! the external wrench by Newton–Euler.
//!
//! # The motion
//! The pose is `world_from_object(t) = (R(t), p(t))`: R(t) the object's orientation in a
//! fixed (inertial) world frame, p(t) the position of the object's *pivot* (a point fixed in
//! F_O, by default its origin; see [`Motion::new`]) in that frame. Two forms
//! ([`MotionPath`]):
//! - **formulas** in `t` for the three coordinates of the pivot and the three components of
//!   the rotation vector r(t) (R = exp(\[r\]×), Rodrigues), differentiated symbolically by
//!   exmex; the derivatives of R follow by second-order forward differentiation (jets)
//!   through Rodrigues' formula, so ω and α are exact to rounding;
//! - **points** (t_i, p_i, R_i) interpolated by cubic splines ([`PointPath`]): each
//!   coordinate of p, and each component of the rotation vector relative to the first point,
//!   ρ_i = log(R_0ᵀ R_i), with R(t) = R_0 exp(\[ρ(t)\]×). A cubic spline is C² (the
//!   acceleration, hence the wrench, is continuous) and the lowest degree that is; ρ_i is
//!   unwrapped (the representative nearest ρ_{i−1}), so the rotation between successive
//!   points is taken the short way and whole turns are allowed.
//!
//! # Newton–Euler, in F_O
//! With ω and α the angular velocity and acceleration in F_O (ω = vee(RᵀṘ),
//! α = vee(RᵀR̈ − \[ω\]ײ)), d = c − pivot (F_O), the acceleration of the centre of mass in F_O
//! is a_c = Rᵀp̈ + α × d + ω × (ω × d), gravity g_O = Rᵀg. The wrench the grasp must apply is
//! m(a_c − g_O) and I·α + ω × I·ω about c. A task wrench in this crate is the *external*
//! wrench the contacts must resist (they apply −w_ext, eq. 20), so
//!
//! f_ext = m (g_O − a_c),  m_ext = c × f_ext − (I·α + ω × I·ω),
//!
//! with moments about the origin of F_O. At rest this is the weight m g_O with its moment
//! c × m g_O. Units: with lengths in L (the scene's unit, λ metres) accelerations are in L/s²
//! and inertias in kg·L², so f = λ·m·a N and the inertial moment λ (I·α + ω × I·ω) N·L.

use super::formula::{check_variables, parse_formula};
use super::TaskError;
use crate::contact::Wrench;
use crate::mass::MassProperties;
use exmex::prelude::*;
use nalgebra::{Matrix3, Point3, Rotation3, Vector3};

/// A value with its first and second derivatives in t (a second-order jet).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Jet {
    v: f64,
    d: f64,
    dd: f64,
}

impl Jet {
    fn constant(v: f64) -> Self {
        Jet { v, d: 0.0, dd: 0.0 }
    }
    fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            d: self.d + o.d,
            dd: self.dd + o.dd,
        }
    }
    fn sub(self, o: Jet) -> Jet {
        Jet {
            v: self.v - o.v,
            d: self.d - o.d,
            dd: self.dd - o.dd,
        }
    }
    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
            dd: self.dd * o.v + 2.0 * self.d * o.d + self.v * o.dd,
        }
    }
    fn scale(self, k: f64) -> Jet {
        Jet {
            v: self.v * k,
            d: self.d * k,
            dd: self.dd * k,
        }
    }
    /// f(self) given f, f′, f″ at self.v (the chain rule to second order).
    fn apply(self, f: f64, f1: f64, f2: f64) -> Jet {
        Jet {
            v: f,
            d: f1 * self.d,
            dd: f2 * self.d * self.d + f1 * self.dd,
        }
    }
}

/// Below this squared angle (rad²) the Rodrigues coefficients come from their series.
const SERIES_BELOW: f64 = 1.0;

/// A(s) = sin(√s)/√s and B(s) = (1 − cos √s)/s as jets of the jet s = θ²: by their power
/// series (entire functions) for s < [`SERIES_BELOW`], where the closed forms cancel, and by
/// the closed forms in θ = √s elsewhere.
fn rodrigues_coefficients(s: Jet) -> (Jet, Jet) {
    if s.v < SERIES_BELOW {
        // A = Σ (−s)ⁿ/(2n+1)!, B = Σ (−s)ⁿ/(2n+2)!; 12 terms: the remainder is below
        // 1/25! ≈ 6e-26 for s < 1.
        let (mut a, mut b) = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0));
        let mut fact_a = 1.0; // (2n+1)!
        let mut fact_b = 2.0; // (2n+2)!
        for n in 0..12i32 {
            let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
            let nf = f64::from(n);
            // Term c sⁿ with its derivatives n c sⁿ⁻¹ and n(n−1) c sⁿ⁻².
            let pow = |k: i32| if n >= k { s.v.powi(n - k) } else { 0.0 };
            let term = |c: f64| (c * pow(0), c * nf * pow(1), c * nf * (nf - 1.0) * pow(2));
            let ta = term(sign / fact_a);
            let tb = term(sign / fact_b);
            a = (a.0 + ta.0, a.1 + ta.1, a.2 + ta.2);
            b = (b.0 + tb.0, b.1 + tb.1, b.2 + tb.2);
            fact_a *= (2.0 * nf + 2.0) * (2.0 * nf + 3.0);
            fact_b *= (2.0 * nf + 3.0) * (2.0 * nf + 4.0);
        }
        (s.apply(a.0, a.1, a.2), s.apply(b.0, b.1, b.2))
    } else {
        let r = s.v.sqrt();
        let theta = s.apply(r, 0.5 / r, -0.25 / (r * s.v));
        let (sin, cos) = theta.v.sin_cos();
        let sin_j = theta.apply(sin, cos, -sin);
        let one_minus_cos = theta.apply(1.0 - cos, sin, cos);
        let inv = |x: Jet| x.apply(1.0 / x.v, -1.0 / (x.v * x.v), 2.0 / (x.v * x.v * x.v));
        (sin_j.mul(inv(theta)), one_minus_cos.mul(inv(s)))
    }
}

/// R = exp(\[r\]×) = 𝟙 + A \[r\]× + B (r rᵀ − s 𝟙) and its first two derivatives, from the jets
/// of the rotation vector r (rad).
fn rotation_jets(r: [Jet; 3]) -> [Matrix3<f64>; 3] {
    let s = r[0].mul(r[0]).add(r[1].mul(r[1])).add(r[2].mul(r[2]));
    let (a, b) = rodrigues_coefficients(s);
    let zero = Jet::constant(0.0);
    let k = [
        [zero, r[2].scale(-1.0), r[1]],
        [r[2], zero, r[0].scale(-1.0)],
        [r[1].scale(-1.0), r[0], zero],
    ];
    let mut out = [Matrix3::zeros(); 3];
    for i in 0..3 {
        for j in 0..3 {
            let mut e = a.mul(k[i][j]).add(b.mul(r[i].mul(r[j])));
            if i == j {
                e = e.add(Jet::constant(1.0)).sub(b.mul(s));
            }
            out[0][(i, j)] = e.v;
            out[1][(i, j)] = e.d;
            out[2][(i, j)] = e.dd;
        }
    }
    out
}

fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    // The skew part's axial vector.
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

/// The pose of the object and its derivatives at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// R = world_from_object's rotation.
    pub rotation: Matrix3<f64>,
    /// The pivot's position in the world frame (L).
    pub position: Vector3<f64>,
    /// The pivot's velocity (world frame, L/s).
    pub velocity: Vector3<f64>,
    /// The pivot's acceleration (world frame, L/s²).
    pub acceleration: Vector3<f64>,
    /// The angular velocity in F_O (rad/s): ω = vee(RᵀṘ).
    pub angular_velocity: Vector3<f64>,
    /// The angular acceleration in F_O (rad/s²): α = dω/dt = vee(RᵀR̈ − \[ω\]ײ).
    pub angular_acceleration: Vector3<f64>,
}

impl Kinematics {
    fn from_jets(p: [Jet; 3], r: [Matrix3<f64>; 3]) -> Self {
        let rt = r[0].transpose();
        let omega = rt * r[1];
        let w = vee(&omega);
        let alpha = vee(&(rt * r[2] - omega * omega));
        Kinematics {
            rotation: r[0],
            position: Vector3::new(p[0].v, p[1].v, p[2].v),
            velocity: Vector3::new(p[0].d, p[1].d, p[2].d),
            acceleration: Vector3::new(p[0].dd, p[1].dd, p[2].dd),
            angular_velocity: w,
            angular_acceleration: alpha,
        }
    }
}

/// One formula with its first and second derivatives in t.
#[derive(Debug, Clone)]
struct FormulaJet {
    exprs: [FlatEx<f64>; 3],
}

impl FormulaJet {
    fn new(component: &'static str, text: &str) -> Result<Self, TaskError> {
        let expr = parse_formula(component, text)?;
        check_variables(component, &expr)?;
        let derivative = |e: &FlatEx<f64>| -> Result<FlatEx<f64>, TaskError> {
            match e.var_names().iter().position(|v| v == "t") {
                Some(i) => e.clone().partial(i).map_err(|err| TaskError::NoDerivative {
                    component,
                    formula: text.to_string(),
                    message: err.to_string(),
                }),
                None => exmex::parse::<f64>("0").map_err(|err| TaskError::Parse {
                    component,
                    formula: text.to_string(),
                    message: err.to_string(),
                }),
            }
        };
        let d1 = derivative(&expr)?;
        let d2 = derivative(&d1)?;
        Ok(FormulaJet {
            exprs: [expr, d1, d2],
        })
    }

    fn at(&self, component: &'static str, t: f64) -> Result<Jet, TaskError> {
        let mut out = [0.0; 3];
        for (o, e) in out.iter_mut().zip(&self.exprs) {
            let vars: Vec<f64> = e
                .var_names()
                .iter()
                .map(|v| if v == "t" { t } else { std::f64::consts::PI })
                .collect();
            *o = e.eval(&vars).map_err(|err| TaskError::Parse {
                component,
                formula: e.unparse().to_string(),
                message: err.to_string(),
            })?;
            if !o.is_finite() {
                return Err(TaskError::NonFinite {
                    component,
                    at: format!("t = {t} (value or derivative)"),
                });
            }
        }
        Ok(Jet {
            v: out[0],
            d: out[1],
            dd: out[2],
        })
    }
}

/// Names of the position and rotation components in errors.
pub const MOTION_COMPONENTS: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// How the end of a spline is fixed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SplineEnds {
    /// Zero first derivative at both ends (clamped): the object starts and ends at rest
    /// (its acceleration there is not zero in general: a cubic cannot fix both).
    #[default]
    Rest,
    /// Zero second derivative at both ends (natural): points on a line at uniform times
    /// give a uniform motion.
    Natural,
}

/// A cubic spline y(t) through (t_i, y_i), i = 0..n.
#[derive(Debug, Clone, PartialEq)]
struct CubicSpline {
    /// The knots' second derivatives M_i.
    m: Vec<f64>,
    y: Vec<f64>,
}

impl CubicSpline {
    /// Solves the tridiagonal system for M (Thomas algorithm; the matrix is strictly
    /// diagonally dominant for both end conditions).
    fn new(t: &[f64], y: &[f64], ends: SplineEnds) -> Self {
        let n = t.len();
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let slope: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        // Rows: sub[i] M_{i−1} + diag[i] M_i + sup[i] M_{i+1} = rhs[i].
        let (mut sub, mut diag, mut sup, mut rhs) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for i in 1..n - 1 {
            sub[i] = h[i - 1];
            diag[i] = 2.0 * (h[i - 1] + h[i]);
            sup[i] = h[i];
            rhs[i] = 6.0 * (slope[i] - slope[i - 1]);
        }
        match ends {
            SplineEnds::Natural => {
                diag[0] = 1.0;
                diag[n - 1] = 1.0;
            }
            SplineEnds::Rest => {
                diag[0] = 2.0 * h[0];
                sup[0] = h[0];
                rhs[0] = 6.0 * slope[0];
                sub[n - 1] = h[n - 2];
                diag[n - 1] = 2.0 * h[n - 2];
                rhs[n - 1] = -6.0 * slope[n - 2];
            }
        }
        for i in 1..n {
            let w = sub[i] / diag[i - 1];
            diag[i] -= w * sup[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
        let mut m = vec![0.0; n];
        m[n - 1] = rhs[n - 1] / diag[n - 1];
        for i in (0..n - 1).rev() {
            m[i] = (rhs[i] - sup[i] * m[i + 1]) / diag[i];
        }
        CubicSpline { m, y: y.to_vec() }
    }

    /// The value and derivatives on interval i (t_i ≤ t ≤ t_{i+1}, width h).
    fn at(&self, i: usize, t0: f64, h: f64, t: f64) -> Jet {
        let (a, b) = ((t0 + h - t) / h, (t - t0) / h);
        let (mi, mj, yi, yj) = (self.m[i], self.m[i + 1], self.y[i], self.y[i + 1]);
        Jet {
            v: a * yi + b * yj + ((a * a * a - a) * mi + (b * b * b - b) * mj) * h * h / 6.0,
            d: (yj - yi) / h + ((1.0 - 3.0 * a * a) * mi + (3.0 * b * b - 1.0) * mj) * h / 6.0,
            dd: a * mi + b * mj,
        }
    }
}

/// One point of a [`PointPath`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionPoint {
    /// Its time (s).
    pub t: f64,
    /// The pivot's position in the world frame (L).
    pub position: Vector3<f64>,
    /// The orientation world_from_object as a rotation vector (rad).
    pub rotation: Vector3<f64>,
}

/// A pose interpolated through points by cubic splines (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PointPath {
    points: Vec<MotionPoint>,
    ends: SplineEnds,
    start: Rotation3<f64>,
    /// Splines of x, y, z, ρx, ρy, ρz.
    splines: Vec<CubicSpline>,
}

impl PointPath {
    /// Splines through at least two points at strictly increasing times.
    ///
    /// # Errors
    /// Fewer than two points, non-finite values, or times not strictly increasing.
    pub fn new(points: Vec<MotionPoint>, ends: SplineEnds) -> Result<Self, TaskError> {
        if points.len() < 2 {
            return Err(TaskError::Motion(format!(
                "a motion through points needs at least two points, got {}",
                points.len()
            )));
        }
        for (i, p) in points.iter().enumerate() {
            let finite = p.t.is_finite()
                && p.position.iter().all(|x| x.is_finite())
                && p.rotation.iter().all(|x| x.is_finite());
            if !finite {
                return Err(TaskError::Motion(format!(
                    "point {i}: a value is not finite"
                )));
            }
            if i > 0 && p.t <= points[i - 1].t {
                return Err(TaskError::Motion(format!(
                    "point {i}: times must increase strictly (t = {} after {})",
                    p.t,
                    points[i - 1].t
                )));
            }
        }
        let start = Rotation3::from_scaled_axis(points[0].rotation);
        let mut rho = vec![Vector3::zeros()];
        for p in &points[1..] {
            let rel = (start.inverse() * Rotation3::from_scaled_axis(p.rotation)).scaled_axis();
            rho.push(unwrap_rotation_vector(rel, rho[rho.len() - 1]));
        }
        let t: Vec<f64> = points.iter().map(|p| p.t).collect();
        let splines = (0..6)
            .map(|c| {
                let y: Vec<f64> = points
                    .iter()
                    .zip(&rho)
                    .map(|(p, r)| if c < 3 { p.position[c] } else { r[c - 3] })
                    .collect();
                CubicSpline::new(&t, &y, ends)
            })
            .collect();
        Ok(PointPath {
            points,
            ends,
            start,
            splines,
        })
    }

    /// The points as given.
    pub fn points(&self) -> &[MotionPoint] {
        &self.points
    }

    /// The end condition of the splines.
    pub fn ends(&self) -> SplineEnds {
        self.ends
    }

    /// The time span [t_0, t_n] of the points.
    pub fn span(&self) -> (f64, f64) {
        (self.points[0].t, self.points[self.points.len() - 1].t)
    }

    fn kinematics_at(&self, t: f64) -> Result<Kinematics, TaskError> {
        let (t0, tn) = self.span();
        if !(t0..=tn).contains(&t) {
            return Err(TaskError::Motion(format!(
                "t = {t} is outside the points' times [{t0}, {tn}]"
            )));
        }
        let i = self.points[1..]
            .iter()
            .position(|p| t <= p.t)
            .unwrap_or(self.points.len() - 2);
        let (ti, h) = (self.points[i].t, self.points[i + 1].t - self.points[i].t);
        let j: Vec<Jet> = self.splines.iter().map(|s| s.at(i, ti, h, t)).collect();
        let mut r = rotation_jets([j[3], j[4], j[5]]);
        let r0 = *self.start.matrix();
        for m in &mut r {
            *m = r0 * *m;
        }
        Ok(Kinematics::from_jets([j[0], j[1], j[2]], r))
    }
}

/// The representative of the rotation `rel` (a rotation vector of angle ≤ π) nearest to
/// `previous`: (θ + 2πk) u over integers k.
fn unwrap_rotation_vector(rel: Vector3<f64>, previous: Vector3<f64>) -> Vector3<f64> {
    let theta = rel.norm();
    let axis = if theta > 0.0 {
        rel / theta
    } else if previous.norm() > 0.0 {
        previous.normalize()
    } else {
        return rel;
    };
    let along = previous.dot(&axis);
    let k = ((along - theta) / std::f64::consts::TAU).round();
    axis * (theta + k * std::f64::consts::TAU)
}

/// Six formulas: the pivot's position (L) and the rotation vector (in `angle_unit` radians
/// per unit of the formulas' values).
#[derive(Debug, Clone)]
pub struct FormulaPath {
    formulas: [String; 6],
    jets: Vec<FormulaJet>,
    angle_unit: f64,
}

impl FormulaPath {
    /// Parses the formulas and their first and second derivatives in t (exmex's symbolic
    /// differentiation). `angle_unit` is the radians per unit of the rotation formulas'
    /// values (1 for radians, π/180 for degrees).
    ///
    /// # Errors
    /// A formula that does not parse, uses a variable other than `t` and `pi`, or uses a
    /// function without a derivative (`abs`, `signum`, `round`, ...), naming the component.
    pub fn new(
        position: [&str; 3],
        rotation: [&str; 3],
        angle_unit: f64,
    ) -> Result<Self, TaskError> {
        let texts = [
            position[0],
            position[1],
            position[2],
            rotation[0],
            rotation[1],
            rotation[2],
        ];
        let jets = texts
            .iter()
            .enumerate()
            .map(|(c, text)| FormulaJet::new(MOTION_COMPONENTS[c], text))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(FormulaPath {
            formulas: texts.map(str::to_string),
            jets,
            angle_unit,
        })
    }

    /// The formulas as given: x, y, z, rx, ry, rz.
    pub fn formulas(&self) -> &[String; 6] {
        &self.formulas
    }

    fn kinematics_at(&self, t: f64) -> Result<Kinematics, TaskError> {
        let mut j = [Jet::constant(0.0); 6];
        for (c, f) in self.jets.iter().enumerate() {
            j[c] = f.at(MOTION_COMPONENTS[c], t)?;
        }
        let a = self.angle_unit;
        let r = rotation_jets([j[3].scale(a), j[4].scale(a), j[5].scale(a)]);
        Ok(Kinematics::from_jets([j[0], j[1], j[2]], r))
    }
}

/// The pose over time, in one of its two forms.
#[derive(Debug, Clone)]
pub enum MotionPath {
    /// Formulas in t.
    Formulas(FormulaPath),
    /// Points interpolated by splines.
    Points(PointPath),
}

impl MotionPath {
    /// The pose and its derivatives at time t (s).
    ///
    /// # Errors
    /// A formula that is not finite at t, or t outside the points' times.
    pub fn kinematics_at(&self, t: f64) -> Result<Kinematics, TaskError> {
        match self {
            MotionPath::Formulas(f) => f.kinematics_at(t),
            MotionPath::Points(p) => p.kinematics_at(t),
        }
    }
}

/// A rigid body's motion with its mass properties and gravity: the source of a task's
/// wrenches (see the module docs for the equations and signs).
#[derive(Debug, Clone)]
pub struct Motion {
    path: MotionPath,
    pivot: Point3<f64>,
    mass: MassProperties,
    gravity: Vector3<f64>,
    metres_per_unit: f64,
}

impl Motion {
    /// A motion: `path` gives the world position of `pivot` (a point of F_O, L) and the
    /// orientation; `mass` in F_O (kg, L, kg·L²); `gravity` the acceleration of gravity in
    /// the world frame (L/s², e.g. [0, 0, −9810] in mm); `metres_per_unit` λ (1e-3 for mm).
    ///
    /// # Errors
    /// A non-finite pivot or gravity, or a unit that is not finite and positive.
    pub fn new(
        path: MotionPath,
        pivot: Point3<f64>,
        mass: MassProperties,
        gravity: Vector3<f64>,
        metres_per_unit: f64,
    ) -> Result<Self, TaskError> {
        if !pivot.iter().all(|x| x.is_finite()) {
            return Err(TaskError::Motion("the pivot is not finite".into()));
        }
        if !gravity.iter().all(|x| x.is_finite()) {
            return Err(TaskError::Motion("gravity is not finite".into()));
        }
        if !(metres_per_unit.is_finite() && metres_per_unit > 0.0) {
            return Err(TaskError::Motion(format!(
                "the length unit must be finite and > 0 metres, got {metres_per_unit}"
            )));
        }
        Ok(Motion {
            path,
            pivot,
            mass,
            gravity,
            metres_per_unit,
        })
    }

    /// The pose over time.
    pub fn path(&self) -> &MotionPath {
        &self.path
    }

    /// The point of F_O whose position the path gives (L).
    pub fn pivot(&self) -> Point3<f64> {
        self.pivot
    }

    /// The mass properties in F_O.
    pub fn mass(&self) -> &MassProperties {
        &self.mass
    }

    /// Gravity in the world frame (L/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// The external wrench at time t, in F_O, moments about its origin (N, N·L):
    /// f = λ m (Rᵀg − a_c), m = c × f − λ (I·α + ω × I·ω).
    ///
    /// # Errors
    /// As [`MotionPath::kinematics_at`].
    pub fn wrench_at(&self, t: f64) -> Result<Wrench, TaskError> {
        let k = self.path.kinematics_at(t)?;
        Ok(self.wrench_of(&k))
    }

    /// The external wrench of the body in the state `k` (see [`Motion::wrench_at`]).
    pub fn wrench_of(&self, k: &Kinematics) -> Wrench {
        let rt = k.rotation.transpose();
        let (w, al) = (k.angular_velocity, k.angular_acceleration);
        let c = self.mass.center().coords;
        let d = c - self.pivot.coords;
        let a_c = rt * k.acceleration + al.cross(&d) + w.cross(&w.cross(&d));
        let lambda = self.metres_per_unit;
        let f = (rt * self.gravity - a_c) * (self.mass.mass() * lambda);
        let i = self.mass.inertia();
        let m = c.cross(&f) - (i * al + w.cross(&(i * w))) * lambda;
        Wrench::new(f.x, f.y, f.z, m.x, m.y, m.z)
    }
}

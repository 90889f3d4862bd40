//! `grasplan.evaluate_contacts`: Q of any contact set along a wrench trajectory, from arrays
//! (the CLI's `quality --contacts` from a file).

use crate::arrays::{float_rows, float_vector, optional_tangents, vector};
use crate::errors::{argument_error, PlanError};
use grasplan::contact::{ContactError, ContactModel, GraspContact, TangentBasis, Wrench};
use grasplan::files::contacts::parse_model;
use grasplan::files::limits::{MAX_EDGES, MAX_SAMPLES};
use grasplan::geometry::{Point3, Vector3};
use grasplan::quality::{q, GraspEvaluator, Quality as RustQuality, QualityError, QualitySettings};
use grasplan::task::Task;
use numpy::PyArray1;
use pyo3::prelude::*;

/// Q of a contact set along a task (``evaluate_contacts``), with σ_min of every sample.
///
/// ``holds`` tells whether every sample can be equilibrated; then ``q`` is
/// Q = max_k σ_min,k (dimensionless: at most 1 holds the task within the force bounds) and
/// ``critical_index`` the lowest k where σ_min,k = Q. Otherwise ``q`` and
/// ``critical_index`` are ``None`` and ``first_failing_index`` is the first sample that
/// cannot be equilibrated (the paper's Q = −1).
#[pyclass(frozen, module = "grasplan")]
pub struct Quality {
    q: Option<f64>,
    critical_index: Option<usize>,
    first_failing_index: Option<usize>,
    sigmas: Vec<f64>,
}

#[pymethods]
impl Quality {
    /// Whether every sample can be equilibrated.
    #[getter]
    fn holds(&self) -> bool {
        self.q.is_some()
    }

    /// Q = max_k σ_min,k, or ``None`` when some sample cannot be equilibrated.
    #[getter]
    fn q(&self) -> Option<f64> {
        self.q
    }

    /// The critical sample k̂ (the lowest k with σ_min,k = Q), or ``None``.
    #[getter]
    fn critical_index(&self) -> Option<usize> {
        self.critical_index
    }

    /// The first sample that cannot be equilibrated, or ``None`` when the grasp holds.
    #[getter]
    fn first_failing_index(&self) -> Option<usize> {
        self.first_failing_index
    }

    /// σ_min of every sample, shape (K,), NaN where a sample cannot be equilibrated (the σ
    /// curve of the task).
    #[getter]
    fn sigmas<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, self.sigmas.clone())
    }

    fn __repr__(&self) -> String {
        match (self.q, self.critical_index, self.first_failing_index) {
            (Some(q), Some(k), _) => format!("Quality(q={q}, critical_index={k})"),
            (_, _, Some(k)) => format!("Quality(holds=False, first_failing_index={k})"),
            _ => "Quality()".into(),
        }
    }
}

/// A contact model by name and parameters, as in a contacts file.
pub fn model_of(
    py: Python<'_>,
    model: &str,
    edges: Option<usize>,
    torsion_coefficient: Option<f64>,
) -> PyResult<ContactModel> {
    if edges.is_some() && !matches!(model, "linearized" | "soft_finger") {
        return Err(argument_error(
            py,
            "edges",
            format!("applies to the `linearized` and `soft_finger` models only, not `{model}`"),
        ));
    }
    if torsion_coefficient.is_some() && model != "soft_finger" {
        return Err(argument_error(
            py,
            "torsion_coefficient",
            format!("applies to the `soft_finger` model only, not `{model}`"),
        ));
    }
    let m = parse_model(model, edges, torsion_coefficient).map_err(|e| {
        // The argument at fault: the name, else the parameter without which it parses.
        let field = if parse_model(model, None, None).is_err() {
            "model"
        } else if parse_model(model, edges, None).is_ok() {
            "torsion_coefficient"
        } else {
            "edges"
        };
        argument_error(py, field, e)
    })?;
    if let Some(e) = edges.filter(|&e| e > MAX_EDGES) {
        return Err(argument_error(
            py,
            "edges",
            format!("{e} edges exceed the limit of {MAX_EDGES} edges of a linearised cone"),
        ));
    }
    Ok(m)
}

/// A tangent basis by name.
pub fn basis_of(py: Python<'_>, name: &str) -> PyResult<TangentBasis> {
    match name {
        "paper" => Ok(TangentBasis::Paper),
        "centroid" => Ok(TangentBasis::Centroid),
        other => Err(argument_error(
            py,
            "tangent_basis",
            format!("unknown basis `{other}`; expected paper or centroid"),
        )),
    }
}

/// μ or f^U: one number for every contact, or one per contact.
fn per_contact(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    // A single number is checked by the contact itself, which names the field.
    match obj.extract::<f64>() {
        Ok(x) => Ok(vec![x; n]),
        Err(_) => float_vector(py, obj, name, n),
    }
}

/// The contact error of contact `i`, as an `InputError` naming the argument at fault.
fn contact_error(py: Python<'_>, i: usize, e: &ContactError) -> PyErr {
    let field = match e {
        ContactError::BadFriction(_) => "mu",
        ContactError::BadForceBound(_) => "f_max",
        ContactError::NonFinite { field: "position" } => "positions",
        ContactError::NonFinite { .. } | ContactError::NotUnitNormal(_) => "normals",
        ContactError::BadTangents(_) => "tangents",
        _ => "positions",
    };
    argument_error(py, field, format!("contact {i}: {e}"))
}

/// The contacts of arrays, validated by the library.
#[allow(clippy::too_many_arguments)] // One argument per array of the Python call.
pub fn contacts_of(
    py: Python<'_>,
    positions: &Bound<'_, PyAny>,
    normals: &Bound<'_, PyAny>,
    tangents: Option<&Bound<'_, PyAny>>,
    mu: &Bound<'_, PyAny>,
    f_max: &Bound<'_, PyAny>,
) -> PyResult<Vec<GraspContact>> {
    let p = float_rows::<3>(py, positions, "positions", None)?;
    if p.is_empty() {
        return Err(argument_error(
            py,
            "positions",
            "needs at least one contact",
        ));
    }
    let n = float_rows::<3>(py, normals, "normals", Some(p.len()))?;
    let tangents = match tangents {
        Some(t) if !t.is_none() => optional_tangents(py, t, "tangents", p.len())?,
        _ => vec![None; p.len()],
    };
    let mu = per_contact(py, mu, "mu", p.len())?;
    let f_max = per_contact(py, f_max, "f_max", p.len())?;
    (0..p.len())
        .map(|i| {
            let c = GraspContact::new(Point3::from(p[i]), Vector3::from(n[i]), mu[i], f_max[i])
                .map_err(|e| contact_error(py, i, &e))?;
            match tangents[i] {
                Some([o, t]) => c
                    .with_tangents(Vector3::from(o), Vector3::from(t))
                    .map_err(|e| contact_error(py, i, &e)),
                None => Ok(c),
            }
        })
        .collect()
}

fn quality_error(e: QualityError) -> PyErr {
    PlanError::new_err(e.to_string())
}

/// Q of the contacts `positions` (n, 3) with inward unit normals `normals` (n, 3) along the
/// external wrenches `wrenches` (K, 6): [f_x, f_y, f_z, m_x, m_y, m_z] in the contacts'
/// frame, forces in N, moments in N·(length unit of the positions) about its origin, the
/// wrench the grasp resists (the contacts apply −w_k). Q = max_k σ_min,k over the rows,
/// solved in order with warm starts (eq. 23 along a trajectory, eq. 24 over the vertices of
/// a wrench polytope: the same maximum). ``times`` (K,), the samples' times in s, makes the
/// rows a trajectory, along which the exact cone skips the samples its bounds prove below
/// Q (with the same Q).
///
/// ``mu`` (friction coefficient) and ``f_max`` (normal force bound, N) are one number or one
/// per contact. ``model``: ``"linearized"`` (the friction cone as a pyramid of ``edges``
/// edges, default 10), ``"exact"`` (the Coulomb cone), ``"frictionless"`` or
/// ``"soft_finger"`` (with ``edges`` and ``torsion_coefficient``, a length). ``tangent_basis``
/// (``"centroid"`` or ``"paper"``) orients the pyramids of contacts without explicit
/// ``tangents`` (n, 2, 3): rows (o, t) with o × t = n, a row of NaNs for none.
///
/// Returns a :class:`Quality` with Q and σ_min of every sample. Raises :class:`InputError`
/// for bad arrays or settings, naming the argument.
#[pyfunction]
#[pyo3(signature = (positions, normals, wrenches, *, mu, f_max, model = "linearized", edges = None, torsion_coefficient = None, tangent_basis = "centroid", tangents = None, times = None))]
#[allow(clippy::too_many_arguments)] // The keywords of the Python call.
pub fn evaluate_contacts(
    py: Python<'_>,
    positions: &Bound<'_, PyAny>,
    normals: &Bound<'_, PyAny>,
    wrenches: &Bound<'_, PyAny>,
    mu: &Bound<'_, PyAny>,
    f_max: &Bound<'_, PyAny>,
    model: &str,
    edges: Option<usize>,
    torsion_coefficient: Option<f64>,
    tangent_basis: &str,
    tangents: Option<&Bound<'_, PyAny>>,
    times: Option<&Bound<'_, PyAny>>,
) -> PyResult<Quality> {
    let model = model_of(py, model, edges, torsion_coefficient)?;
    let tangent_basis = basis_of(py, tangent_basis)?;
    let contacts = contacts_of(py, positions, normals, tangents, mu, f_max)?;
    let task = task_from_arrays(py, "wrenches", wrenches, times)?;
    let settings = QualitySettings {
        model,
        tangent_basis,
        record_sigmas: false,
        parallel: false,
    };
    let (quality, sigmas) = py
        .detach(|| -> Result<_, QualityError> {
            let quality = q(&contacts, &settings, &task)?;
            let sigmas =
                GraspEvaluator::new(&contacts, &settings)?.sigmas_within(task.samples(), 0.0)?;
            Ok((quality, sigmas))
        })
        .map_err(quality_error)?;
    let sigmas = sigmas.into_iter().map(|s| s.unwrap_or(f64::NAN)).collect();
    Ok(match quality {
        RustQuality::Holds {
            q, critical_index, ..
        } => Quality {
            q: Some(q),
            critical_index: Some(critical_index),
            first_failing_index: None,
            sigmas,
        },
        RustQuality::CannotHold {
            first_failing_index,
        } => Quality {
            q: None,
            critical_index: None,
            first_failing_index: Some(first_failing_index),
            sigmas,
        },
    })
}

/// A task from arrays: the wrenches `wrenches` (K, 6), a trajectory with the sample times
/// `times` (K,) in s, or (`times` absent or `None`) a polytope with those vertices.
pub fn task_from_arrays(
    py: Python<'_>,
    name: &str,
    wrenches: &Bound<'_, PyAny>,
    times: Option<&Bound<'_, PyAny>>,
) -> PyResult<Task> {
    let w = float_rows::<6>(py, wrenches, "wrenches", None)?;
    if w.is_empty() {
        return Err(argument_error(py, "wrenches", "needs at least one wrench"));
    }
    if w.len() > MAX_SAMPLES {
        return Err(argument_error(
            py,
            "wrenches",
            format!("{} rows exceed the limit of {MAX_SAMPLES} samples", w.len()),
        ));
    }
    let wrenches: Vec<Wrench> = w.into_iter().map(Wrench::from).collect();
    match times {
        Some(t) if !t.is_none() => {
            let t = float_vector(py, t, "times", wrenches.len())?;
            Task::from_samples(name, t.into_iter().zip(wrenches).collect())
        }
        _ => Task::from_vertices(name, wrenches),
    }
    .map_err(|e| argument_error(py, "wrenches", e))
}

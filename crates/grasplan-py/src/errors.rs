//! The exception hierarchy: `grasplan.Error` (the base), `grasplan.InputError` (bad input: a
//! file, an array or an argument; also a `ValueError`) with `file`, `line` and `field`, and
//! `grasplan.PlanError` (a computation that failed on valid input). Every library error is
//! turned into one of them here, and nowhere else.

use grasplan::files::FileError;
use grasplan::mesh::MeshError;
use grasplan::plan::PlanError as RustPlanError;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

pyo3::create_exception!(
    grasplan,
    Error,
    PyException,
    "The base of every error grasplan raises."
);
pyo3::create_exception!(
    grasplan,
    PlanError,
    Error,
    "A computation that failed on valid input (a solver failure)."
);

/// `grasplan.InputError`, made at module initialisation (it has two bases, which
/// `create_exception!` cannot give).
static INPUT_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

const INPUT_ERROR_DOC: &str = "Bad input: a file, an array or an argument.

Also a ``ValueError``. Attributes (``None`` where unknown):

- ``file``: the file the error is in (a ``str``),
- ``line``: its 1-based line,
- ``field``: the field of the file (a dotted path such as ``finger[1].joint[0].limits``) or
  the argument of the call (``positions``, ``faces``, ...).";

/// `grasplan.InputError`, created on first use.
pub fn input_error_type(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    INPUT_ERROR
        .get_or_try_init(py, || -> PyResult<Py<PyType>> {
            let dict = PyDict::new(py);
            dict.set_item("__module__", "grasplan")?;
            dict.set_item("__doc__", INPUT_ERROR_DOC)?;
            for name in ["file", "line", "field"] {
                dict.set_item(name, py.None())?;
            }
            let bases = PyTuple::new(
                py,
                [
                    py.get_type::<Error>().into_any(),
                    py.get_type::<PyValueError>().into_any(),
                ],
            )?;
            let ty = py
                .get_type::<PyType>()
                .call1(("InputError", bases, dict))?
                .cast_into::<PyType>()?;
            Ok(ty.unbind())
        })
        .map(|t| t.bind(py))
}

/// An `InputError` with its message and location.
pub fn input_error(
    py: Python<'_>,
    message: impl Into<String>,
    file: Option<String>,
    line: Option<usize>,
    field: Option<String>,
) -> PyErr {
    let make = || -> PyResult<PyErr> {
        let ty = input_error_type(py)?;
        let value = ty.call1((message.into(),))?;
        value.setattr("file", file)?;
        value.setattr("line", line)?;
        value.setattr("field", field)?;
        Ok(PyErr::from_value(value))
    };
    make().unwrap_or_else(|e| e)
}

/// An `InputError` about the argument `field` of a call.
pub fn argument_error(py: Python<'_>, field: &str, message: impl std::fmt::Display) -> PyErr {
    input_error(
        py,
        format!("`{field}`: {message}"),
        None,
        None,
        Some(field.to_string()),
    )
}

/// A file error, with its file, line and field.
pub fn file_error(py: Python<'_>, e: &FileError) -> PyErr {
    input_error(
        py,
        e.to_string(),
        Some(e.path.display().to_string()),
        e.line,
        e.field.clone(),
    )
}

/// A plan that failed. Bad input found while planning (a patch off the object, a finger that
/// never reaches, bad contacts or settings) is an `InputError` naming the scene file (for a
/// problem built in code, the problem by name, with no file), as the CLI's exit code 2; a
/// solver failure is a `PlanError`.
pub fn plan_error(
    py: Python<'_>,
    scene: Option<&std::path::Path>,
    problem: &str,
    e: &RustPlanError,
) -> PyErr {
    let message = match scene {
        Some(s) => format!("{}: {e}", s.display()),
        None => format!("problem `{problem}`: {e}"),
    };
    if e.is_bad_input() {
        input_error(
            py,
            message,
            scene.map(|s| s.display().to_string()),
            None,
            None,
        )
    } else {
        PlanError::new_err(message)
    }
}

/// A mesh given as arrays that the library's validation or decomposition rejects (a flat
/// sheet has no convex parts), naming the argument at fault (`vertices` or `faces`).
pub fn mesh_error(py: Python<'_>, e: &MeshError) -> PyErr {
    // The library names the mesh by a path; arrays have none, so the message is rebuilt
    // from the variant's data.
    let (field, message) = match e {
        MeshError::NonFinite { vertex, coords, .. } => (
            "vertices",
            format!("vertex {vertex} has a non-finite coordinate {coords:?}"),
        ),
        MeshError::IndexOutOfRange {
            triangle,
            index,
            vertices,
            ..
        } => (
            "faces",
            format!("face {triangle} refers to vertex {index}, but there are {vertices} vertices"),
        ),
        MeshError::Empty { detail, .. } => ("faces", format!("the mesh is empty: {detail}")),
        MeshError::ZeroVolume { volume, .. } => (
            "faces",
            format!("the mesh encloses no volume (signed volume {volume:e})"),
        ),
        MeshError::Decomposition { message, .. } => {
            ("faces", format!("convex decomposition failed: {message}"))
        }
        other => ("faces", other.to_string()),
    };
    argument_error(py, field, message)
}

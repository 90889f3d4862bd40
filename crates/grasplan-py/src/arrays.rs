//! numpy arrays in: anything `numpy.asarray` reads, checked for its dtype, shape and values
//! before the library sees it, every error an `InputError` naming the argument.

use crate::errors::argument_error;
use grasplan::files::limits::MAX_NUMBER;
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;

/// `numpy.asarray(obj)` as an untyped array, with its dtype kind (`b'f'`, `b'i'`, ...).
fn as_array<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<(Bound<'py, PyUntypedArray>, u8)> {
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj,))
        .map_err(|e| argument_error(py, name, format!("cannot be read as an array: {e}")))?;
    let arr = arr
        .cast_into::<PyUntypedArray>()
        .map_err(|_| argument_error(py, name, "cannot be read as an array"))?;
    let kind = arr.dtype().kind();
    Ok((arr, kind))
}

fn shape_text(shape: &[usize]) -> String {
    let items: Vec<String> = shape.iter().map(|s| s.to_string()).collect();
    if items.len() == 1 {
        format!("({},)", items[0])
    } else {
        format!("({})", items.join(", "))
    }
}

/// Checks the shape of `arr` against `want` (`None`: any length) and returns it.
fn check_shape(
    py: Python<'_>,
    arr: &Bound<'_, PyUntypedArray>,
    name: &str,
    want: &[Option<usize>],
    want_text: &str,
) -> PyResult<Vec<usize>> {
    let shape = arr.shape().to_vec();
    let fits = shape.len() == want.len()
        && shape
            .iter()
            .zip(want)
            .all(|(s, w)| w.is_none_or(|w| w == *s));
    if !fits {
        return Err(argument_error(
            py,
            name,
            format!("must have shape {want_text}, got {}", shape_text(&shape)),
        ));
    }
    Ok(shape)
}

/// A float array of `want` shape, as float64 (integer arrays are converted; booleans,
/// complex numbers, strings and objects are rejected).
fn float_array<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    name: &str,
    want: &[Option<usize>],
    want_text: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let (arr, kind) = as_array(py, obj, name)?;
    if !matches!(kind, b'f' | b'i' | b'u') {
        return Err(argument_error(
            py,
            name,
            format!(
                "must be an array of real numbers, got dtype {}",
                arr.dtype().str()?
            ),
        ));
    }
    check_shape(py, &arr, name, want, want_text)?;
    let np = py.import("numpy")?;
    np.call_method1("ascontiguousarray", (arr, "float64"))
}

/// Checks that every value is finite and at most [`MAX_NUMBER`] in magnitude (the bound of
/// every number of an input file), naming the first bad row.
fn check_values(py: Python<'_>, name: &str, row: usize, values: &[f64]) -> PyResult<()> {
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(argument_error(
            py,
            name,
            format!("row {row} has a non-finite value ({v})"),
        ));
    }
    if let Some(v) = values.iter().find(|v| v.abs() > MAX_NUMBER) {
        return Err(argument_error(
            py,
            name,
            format!("row {row} has a value {v:e} beyond ±{MAX_NUMBER:e}"),
        ));
    }
    Ok(())
}

/// An (n, N) array of finite reals as rows (`rows`: the n required, if any).
pub fn float_rows<const N: usize>(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    rows: Option<usize>,
) -> PyResult<Vec<[f64; N]>> {
    let want_text = match rows {
        Some(n) => format!("({n}, {N})"),
        None => format!("(n, {N})"),
    };
    let arr = float_array(py, obj, name, &[rows, Some(N)], &want_text)?;
    let arr = arr.cast_into::<PyArray2<f64>>()?;
    let view = arr.readonly();
    let view = view.as_array();
    let mut out = Vec::with_capacity(view.nrows());
    for (i, row) in view.rows().into_iter().enumerate() {
        let mut r = [0.0; N];
        for (dst, src) in r.iter_mut().zip(row.iter()) {
            *dst = *src;
        }
        check_values(py, name, i, &r)?;
        out.push(r);
    }
    Ok(out)
}

/// An (n,) array of finite reals.
pub fn float_vector(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    n: usize,
) -> PyResult<Vec<f64>> {
    let arr = float_array(py, obj, name, &[Some(n)], &format!("({n},)"))?;
    let arr = arr.cast_into::<PyArray1<f64>>()?;
    let values = arr.readonly().as_array().to_vec();
    for (i, v) in values.iter().enumerate() {
        check_values(py, name, i, std::slice::from_ref(v))?;
    }
    Ok(values)
}

/// An (n, 2, 3) array of reals (explicit contact tangents o, t): a row of NaNs is "none";
/// any other row must be finite.
pub fn optional_tangents(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    rows: usize,
) -> PyResult<Vec<Option<[[f64; 3]; 2]>>> {
    let arr = float_array(
        py,
        obj,
        name,
        &[Some(rows), Some(2), Some(3)],
        &format!("({rows}, 2, 3)"),
    )?;
    let arr = arr.cast_into::<PyArray3<f64>>()?;
    let view = arr.readonly();
    let view = view.as_array();
    let mut out = Vec::with_capacity(rows);
    for i in 0..rows {
        let v = [0, 1].map(|j| [0, 1, 2].map(|k| view[[i, j, k]]));
        let flat: Vec<f64> = v.iter().flatten().copied().collect();
        if flat.iter().all(|x| x.is_nan()) {
            out.push(None);
        } else {
            check_values(py, name, i, &flat)?;
            out.push(Some(v));
        }
    }
    Ok(out)
}

/// An (n, 3) array of integer vertex indices (any integer dtype), each in
/// 0..`vertices`.
pub fn faces(py: Python<'_>, obj: &Bound<'_, PyAny>, vertices: usize) -> PyResult<Vec<[u32; 3]>> {
    let name = "faces";
    let (arr, kind) = as_array(py, obj, name)?;
    // An empty list reads as float64: let it through to the emptiness check below.
    let empty = arr.len() == 0;
    if !(matches!(kind, b'i' | b'u') || empty) {
        return Err(argument_error(
            py,
            name,
            format!(
                "must be an array of integer vertex indices, got dtype {}",
                arr.dtype().str()?
            ),
        ));
    }
    if !(empty && arr.ndim() == 1) {
        check_shape(py, &arr, name, &[None, Some(3)], "(n, 3)")?;
    }
    if empty {
        return Ok(Vec::new());
    }
    // Unsigned 64-bit indices do not fit int64: read them as they are.
    let np = py.import("numpy")?;
    let rows: Vec<[i128; 3]> = if kind == b'u' {
        let a = np
            .call_method1("ascontiguousarray", (arr, "uint64"))?
            .cast_into::<PyArray2<u64>>()?;
        let v = a.readonly();
        v.as_array()
            .rows()
            .into_iter()
            .map(|r| [r[0] as i128, r[1] as i128, r[2] as i128])
            .collect()
    } else {
        let a = np
            .call_method1("ascontiguousarray", (arr, "int64"))?
            .cast_into::<PyArray2<i64>>()?;
        let v = a.readonly();
        v.as_array()
            .rows()
            .into_iter()
            .map(|r| [r[0] as i128, r[1] as i128, r[2] as i128])
            .collect()
    };
    rows.iter()
        .enumerate()
        .map(|(f, r)| {
            let mut out = [0u32; 3];
            for (dst, &i) in out.iter_mut().zip(r) {
                if i < 0 || i >= vertices as i128 {
                    return Err(argument_error(
                        py,
                        name,
                        format!(
                            "face {f} refers to vertex {i}, but there are {vertices} vertices (indices 0..{})",
                            vertices.saturating_sub(1)
                        ),
                    ));
                }
                // In range of `vertices` ≤ the length of a Vec, and checked against u32 below.
                *dst = u32::try_from(i).map_err(|_| {
                    argument_error(py, name, format!("face {f}: index {i} exceeds 2³² − 1"))
                })?;
            }
            Ok(out)
        })
        .collect()
}

/// A 1-D float64 array of `values`.
pub fn vector<'py>(py: Python<'py>, values: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, values)
}

/// An (n, N) float64 array of `rows`.
pub fn matrix<'py, const N: usize>(
    py: Python<'py>,
    rows: &[[f64; N]],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([rows.len(), N])
}

/// An (n, 4, 4) array of homogeneous rigid transforms: a rotation (orthonormal within 1e-6,
/// determinant +1) and a translation, bottom row [0, 0, 0, 1].
pub fn rigid_transforms(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<Vec<grasplan::geometry::Isometry3>> {
    use nalgebra::{Matrix3, Rotation3, Translation3, UnitQuaternion};
    let arr = float_array(py, obj, name, &[None, Some(4), Some(4)], "(n, 4, 4)")?;
    let arr = arr.cast_into::<PyArray3<f64>>()?;
    let view = arr.readonly();
    let view = view.as_array();
    let mut out = Vec::with_capacity(view.shape()[0]);
    for (i, m) in view.outer_iter().enumerate() {
        let flat: Vec<f64> = m.iter().copied().collect();
        check_values(py, name, i, &flat)?;
        let bottom = [m[[3, 0]], m[[3, 1]], m[[3, 2]], m[[3, 3]]];
        if bottom != [0.0, 0.0, 0.0, 1.0] {
            return Err(argument_error(
                py,
                name,
                format!("pose {i}: the bottom row must be [0, 0, 0, 1], got {bottom:?}"),
            ));
        }
        let r = Matrix3::from_fn(|a, b| m[[a, b]]);
        let off = (r.transpose() * r - Matrix3::identity()).abs().max();
        if off > 1e-6 || r.determinant() < 0.0 {
            return Err(argument_error(
                py,
                name,
                format!(
                    "pose {i}: the upper-left 3 × 3 block is not a rotation (RᵀR − I up to \
                     {off:.1e}, det {:.6})",
                    r.determinant()
                ),
            ));
        }
        let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
        out.push(grasplan::geometry::Isometry3::from_parts(
            Translation3::new(m[[0, 3]], m[[1, 3]], m[[2, 3]]),
            rot,
        ));
    }
    if out.is_empty() {
        return Err(argument_error(py, name, "needs at least one pose"));
    }
    Ok(out)
}

//! numpy ⇄ Rust conversions at the boundary, with clear errors for wrong dtypes and shapes.
//!
//! Inputs: anything `numpy.asarray` accepts (arrays, lists, scalars) whose dtype is real —
//! float, signed or unsigned integer — is converted to contiguous float64 (a copy only when
//! needed: other dtype, non-contiguous, or a list). Complex, boolean, object and string data
//! are rejected with `pvc.InputError` naming the argument. Outputs are new float64 arrays
//! owned by Python.

pub use crate::errors::input_err;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::intern;
use pyo3::prelude::*;

/// A row-major `rows × cols` matrix of float64 copied out of a numpy array.
#[derive(Clone, Debug)]
pub struct Matrix {
    pub data: Vec<f64>,
    pub rows: usize,
    pub cols: usize,
}

/// Converts `obj` to a contiguous float64 numpy array (dtype checked), any shape.
fn as_f64_array<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(arr) = obj.cast::<PyArrayDyn<f64>>() {
        if arr.is_c_contiguous() {
            return Ok(arr.clone());
        }
    }
    let py = obj.py();
    let np = py.import(intern!(py, "numpy"))?;
    let arr = np
        .call_method1(intern!(py, "asarray"), (obj,))
        .map_err(|e| input_err(format!("{name}: not convertible to a numeric array ({e})")))?;
    let kind: String = arr.getattr(intern!(py, "dtype"))?.getattr(intern!(py, "kind"))?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dtype = arr.getattr(intern!(py, "dtype"))?.str()?.to_string();
        return Err(input_err(format!("{name}: expected real numbers (a float or integer array), got dtype {dtype}")));
    }
    // not ascontiguousarray: it turns a 0-d array into 1-d
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item(intern!(py, "dtype"), np.getattr(intern!(py, "float64"))?)?;
    kwargs.set_item(intern!(py, "order"), intern!(py, "C"))?;
    let contiguous = np.call_method(intern!(py, "asarray"), (arr,), Some(&kwargs))?;
    Ok(contiguous.cast_into::<PyArrayDyn<f64>>()?)
}

/// `numpy.ndim(obj)`, with a ragged or unconvertible input reported as `InputError`.
pub fn ndim(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<usize> {
    let py = obj.py();
    py.import(intern!(py, "numpy"))?
        .call_method1(intern!(py, "ndim"), (obj,))
        .and_then(|d| d.extract())
        .map_err(|e| input_err(format!("{name}: not convertible to a numeric array ({e})")))
}

fn shape_str(shape: &[usize]) -> String {
    let parts: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    if parts.len() == 1 {
        format!("({},)", parts[0])
    } else {
        format!("({})", parts.join(", "))
    }
}

/// A 1-D array of any length. A scalar is rejected.
pub fn vector(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let arr = as_f64_array(obj, name)?;
    if arr.ndim() != 1 {
        return Err(input_err(format!("{name}: expected a 1-D array, got shape {}", shape_str(arr.shape()))));
    }
    Ok(arr.readonly().as_slice()?.to_vec())
}

/// A 1-D array of exactly `n` values (one per joint).
pub fn vector_n(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    let v = vector(obj, name)?;
    if v.len() != n {
        return Err(input_err(format!("{name}: expected {n} values (one per joint), got {}", v.len())));
    }
    Ok(v)
}

/// A scalar (broadcast to `n` joints) or a 1-D array of `n` values.
pub fn scalar_or_vector_n(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    let arr = as_f64_array(obj, name)?;
    match arr.ndim() {
        0 => Ok(vec![arr.readonly().as_slice()?[0]; n]),
        _ => vector_n(arr.as_any(), name, n),
    }
}

/// A 1-D array of any length, or a scalar read as a 1-element array (flagged `true`).
pub fn vector_or_scalar(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<f64>, bool)> {
    let arr = as_f64_array(obj, name)?;
    match arr.ndim() {
        0 => Ok((arr.readonly().as_slice()?.to_vec(), true)),
        _ => Ok((vector(arr.as_any(), name)?, false)),
    }
}

/// A 2-D array, copied row-major.
pub fn matrix(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Matrix> {
    let arr = as_f64_array(obj, name)?;
    if arr.ndim() != 2 {
        return Err(input_err(format!("{name}: expected a 2-D array, got shape {}", shape_str(arr.shape()))));
    }
    let (rows, cols) = (arr.shape()[0], arr.shape()[1]);
    Ok(Matrix { data: arr.readonly().as_slice()?.to_vec(), rows, cols })
}

/// A 2-D array of shape `(rows, cols)` exactly; `what` describes the expected shape.
pub fn matrix_shape(obj: &Bound<'_, PyAny>, name: &str, rows: usize, cols: usize, what: &str) -> PyResult<Matrix> {
    let m = matrix(obj, name)?;
    if m.rows != rows || m.cols != cols {
        return Err(input_err(format!("{name}: expected shape ({rows}, {cols}) {what}, got ({}, {})", m.rows, m.cols)));
    }
    Ok(m)
}

/// Rejects a NaN or infinity, naming the argument and the flat index.
pub fn require_finite(values: &[f64], name: &str) -> PyResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(input_err(format!("{name}: non-finite value {} at index {i}", pvc_io::Num(values[i])))),
        None => Ok(()),
    }
}

/// A new 1-D float64 array.
pub fn to_py1<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// A new 2-D float64 array from row-major data of `cols` columns.
pub fn to_py2<'py>(py: Python<'py>, data: Vec<f64>, cols: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = data.len().checked_div(cols).unwrap_or(0);
    let arr = Array2::from_shape_vec((rows, cols), data)
        .map_err(|e| crate::errors::InternalError::new_err(format!("array shape: {e}")))?;
    Ok(arr.into_pyarray(py))
}

/// A Python integer argument that must be at least `min`, as `usize` (InputError otherwise,
/// rather than pyo3's OverflowError for a negative value).
pub fn count(name: &str, v: i64, min: i64) -> PyResult<usize> {
    if v < min {
        return Err(input_err(format!("{name}: must be >= {min}, got {v}")));
    }
    usize::try_from(v).map_err(|_| input_err(format!("{name}: too large ({v})")))
}

/// An optional Python argument converted to `T`, with a wrong type or an out-of-range integer
/// raised as `InputError` naming the argument (not pyo3's bare `TypeError` /
/// `OverflowError`). `expected` says what it must be ("an integer").
pub fn arg<'py, T: pyo3::conversion::FromPyObjectOwned<'py>>(
    obj: Option<&Bound<'py, PyAny>>,
    name: &str,
    expected: &str,
) -> PyResult<Option<T>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else { return Ok(None) };
    obj.extract::<T>().map(Some).map_err(|_| {
        let given = obj.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into());
        let kind = obj.get_type().name().map(|n| n.to_string()).unwrap_or_default();
        input_err(format!("{name}: expected {expected}, got {given} ({kind})"))
    })
}

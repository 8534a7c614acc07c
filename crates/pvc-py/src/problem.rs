//! `pvc.load_problem(file)` → `pvc.Problem`: a problem file read, validated and lowered by
//! pvc-spec — the same object `pvc-cli` solves, so `pvc.solve(problem)` gives the CLI's `T`
//! and profile bit for bit, and `pvc.simulate(result)` runs the file's `[simulate]`.

use std::sync::Arc;

use pvc_spec::{Spec, SpecError};
use pyo3::prelude::*;

use crate::errors::{guarded, InputError, ModelError, PathError};
use crate::paths::Path;

/// Maps a problem-format error to the Python class of its stage, with its located message.
pub fn spec_err(e: SpecError) -> PyErr {
    let msg = e.to_string();
    match e {
        SpecError::Read { .. } | SpecError::Csv { .. } => InputError::new_err(msg),
        SpecError::Invalid { ref key, .. } if key.starts_with("path") => PathError::new_err(msg),
        SpecError::Invalid { ref key, .. } if key.starts_with("constraint") => ModelError::new_err(msg),
        _ => InputError::new_err(msg),
    }
}

/// A problem loaded from a TOML problem file (docs/problem-format.md).
#[pyclass(frozen, module = "pvc")]
pub struct Problem {
    pub spec: Arc<Spec>,
}

#[pymethods]
impl Problem {
    /// The problem's `name` (else its file).
    #[getter]
    fn name(&self) -> String {
        self.spec.name()
    }
    /// The file it was read from.
    #[getter]
    fn file(&self) -> String {
        self.spec.file.display().to_string()
    }
    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.spec.dof()
    }
    /// The path (a pvc.Path).
    #[getter]
    fn path(&self, py: Python<'_>) -> PyResult<Py<Path>> {
        Path::wrap(py, self.spec.path.path.clone())
    }
    /// Grid intervals `N` the problem is solved on (before refinement).
    #[getter]
    fn intervals(&self) -> usize {
        self.spec.settings.intervals
    }
    /// Unit of the model's inputs (`-` without a model).
    #[getter]
    fn input_unit(&self) -> String {
        self.spec.input_unit().to_string()
    }
    /// The constraint kinds, in file order.
    #[getter]
    fn constraints(&self) -> Vec<&'static str> {
        self.spec.tables.constraints.iter().map(|c| c.kind()).collect()
    }
    fn __repr__(&self) -> String {
        format!("Problem({:?}, dof={}, constraints={:?})", self.spec.name(), self.spec.dof(), self.constraints())
    }
}

/// load_problem(file) -> Problem: reads and validates a problem file (relative paths inside
/// it are relative to its directory). Raises pvc.InputError, pvc.PathError or pvc.ModelError
/// with the file, line and column of the offending key.
#[pyfunction]
pub fn load_problem(py: Python<'_>, file: std::path::PathBuf) -> PyResult<Problem> {
    let spec = py.detach(|| guarded("loading a problem", || Spec::load(&file).map_err(spec_err)))?;
    Ok(Problem { spec: Arc::new(spec) })
}

/// defaults() -> dict: every default of the problem format by its dotted key
/// (`"grid.intervals"`, `"simulate.pvc.h"`, …), read from the Rust `Default`s; an argument
/// left out of `solve`, `Smoothing`, `Pvc` or `simulate` takes the same value.
#[pyfunction]
pub fn defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    use pvc_spec::defaults::Value;
    let d = pyo3::types::PyDict::new(py);
    for (key, value) in pvc_spec::defaults::defaults() {
        match value {
            Value::Number(x) => d.set_item(key, x)?,
            Value::Name(n) => d.set_item(key, n)?,
            Value::Bool(b) => d.set_item(key, b)?,
            Value::None => d.set_item(key, py.None())?,
        }
    }
    Ok(d)
}

/// Registers `load_problem`, `Problem`, `defaults`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(load_problem, m)?)?;
    m.add_function(wrap_pyfunction!(defaults, m)?)?;
    m.add_class::<Problem>()?;
    Ok(())
}

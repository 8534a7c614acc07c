//! Python bindings: the `pvc._pvc` native module inside the `pvc` package.
use pyo3::prelude::*;

#[pymodule]
fn _pvc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

//! Python bindings: the `pvc._pvc` native module inside the `pvc` package.
//!
//! Thin wrappers over `pvc-opt` (paths, models, the solve) and `pvc-core` (the PVC, the closed
//! loop), with numpy float64 arrays in and out ([`arrays`]) and every Rust error or panic
//! turned into a `pvc.PvcError` subclass ([`errors`]). The Python-facing docs live in
//! `python/pvc/_pvc.pyi`; keep both in step.
use pyo3::prelude::*;

pub mod arrays;
pub mod errors;
pub mod follower;
pub mod models;
pub mod paths;
pub mod plan;
pub mod problem;
pub mod pvc;
pub mod robot;
pub mod simulate;
pub mod solve;

/// Panics inside the boundary guard: lets the tests prove that a Rust panic reaches Python as
/// `pvc.InternalError` (a `pvc.PvcError`), never as pyo3's `PanicException`. Not API.
#[pyfunction]
fn _panic_for_tests(py: Python<'_>) -> PyResult<()> {
    py.detach(|| errors::guarded("testing the panic guard", || -> PyResult<()> { panic!("deliberate test panic") }))
}

#[pymodule]
fn _pvc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(_panic_for_tests, m)?)?;
    paths::register(m)?;
    problem::register(m)?;
    models::register(m)?;
    solve::register(m)?;
    pvc::register(m)?;
    plan::register(m)?;
    follower::register(m)?;
    simulate::register(m)?;
    robot::register(m)?;
    Ok(())
}

//! Plan files (docs/plan-format.md) from Python: `Result.plan_bytes()` / `Result.write_plan(path)`
//! write what `pvc-cli solve --plan` writes (pvc-spec's plan path, byte for byte for a problem
//! file), and `pvc.load_plan(path)` validates a plan with pvc-core's loader and returns its
//! header as a `pvc.Plan`.

use std::path::PathBuf;

use pvc_core::plan::PlanSummary;
use pvc_spec::plan::{read_plan_file, PlanModel};
use pyo3::prelude::*;

use crate::errors::{guarded, input_err, ModelError};
use crate::problem::spec_err;
use crate::solve::SolveResult;

/// The model a result's plan carries: the problem file's (pvc-spec's rule), else the
/// `JointModels` it was solved with.
fn model_of(result: &SolveResult) -> PyResult<PlanModel> {
    if let Some(spec) = &result.spec {
        return spec.plan_model().map_err(spec_err);
    }
    match &result.joint_models {
        Some(m) => Ok(PlanModel::JointModels(m.clone())),
        None => Err(ModelError::new_err(
            "write_plan: a plan carries the joint models the profile was solved with; solve with a \
             pvc.JointModels constraint, or load a problem file (pvc.load_problem)",
        )),
    }
}

/// The plan file's bytes for `result`.
pub fn plan_bytes(result: &SolveResult) -> PyResult<Vec<u8>> {
    let model = model_of(result)?;
    guarded("writing a plan", || {
        pvc_spec::plan::plan_bytes(&result.path, &result.solution, &model)
            .map_err(|e| ModelError::new_err(e.to_string()))
    })
}

/// Writes `result`'s plan to `path` atomically (nothing is left behind on failure).
pub fn write_plan(result: &SolveResult, path: &std::path::Path) -> PyResult<()> {
    let bytes = plan_bytes(result)?;
    pvc_io::write_file(path, &bytes).map_err(|e| input_err(format!("write_plan: {e}")))
}

/// A checked plan file's header (see `_pvc.pyi`).
#[pyclass(frozen, module = "pvc", name = "Plan")]
pub struct Plan {
    summary: PlanSummary,
    bytes: Vec<u8>,
}

impl Plan {
    /// The checked file's bytes.
    pub fn bytes(&self) -> &[u8] {
        &self.bytes
    }
}

#[pymethods]
impl Plan {
    /// Format version.
    #[getter]
    fn version(&self) -> u16 {
        self.summary.version
    }
    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.summary.dof
    }
    /// Cubic segments of the path.
    #[getter]
    fn segments(&self) -> usize {
        self.summary.segments
    }
    /// Profile grid points.
    #[getter]
    fn profile_points(&self) -> usize {
        self.summary.profile_points
    }
    /// `"joint_models"` or `"joint_acceleration"`.
    #[getter]
    fn model(&self) -> &'static str {
        self.summary.model.as_str()
    }
    /// Traversal time `T` of the profile (s).
    #[getter]
    fn traversal_time(&self) -> f64 {
        self.summary.traversal_time
    }
    /// Time-optimal `T*` before smoothing (s).
    #[getter]
    fn time_optimal(&self) -> f64 {
        self.summary.time_optimal
    }
    /// `(s0, sf)`.
    #[getter]
    fn s_range(&self) -> (f64, f64) {
        self.summary.s_range
    }
    /// The file's bytes.
    fn to_bytes(&self) -> Vec<u8> {
        self.bytes.clone()
    }
    fn __len__(&self) -> usize {
        self.summary.bytes
    }
    fn __str__(&self) -> String {
        self.summary.to_string()
    }
    fn __repr__(&self) -> String {
        let s = &self.summary;
        format!(
            "Plan(dof={}, segments={}, profile_points={}, model={:?}, T={} s)",
            s.dof,
            s.segments,
            s.profile_points,
            s.model.as_str(),
            s.traversal_time
        )
    }
}

/// Reads and validates a plan file (every check of pvc-core's loader).
#[pyfunction]
fn load_plan(path: PathBuf) -> PyResult<Plan> {
    let (bytes, summary) = read_plan_file(&path).map_err(|e| input_err(e.to_string()))?;
    Ok(Plan { summary, bytes })
}

/// Registers `Plan`, `load_plan`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Plan>()?;
    m.add_function(wrap_pyfunction!(load_plan, m)?)?;
    Ok(())
}

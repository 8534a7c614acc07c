//! `pvc.simulate(result, ...)` → `pvc.Run`: the closed loop PVC → thesis controller (β-form,
//! eq. 4.6–4.10) → thesis plant (`K/((T s + 1) s)` per joint, exact zero-order hold), composed
//! by pvc-spec (the CLI's loop) and run with the GIL released; and `Run.write_mcap(path)`,
//! which logs the run with pvc-log's recorder, as `pvc-cli simulate --mcap` does.

use std::sync::Arc;

use numpy::{PyArray1, PyArray2};
use pvc_core::closed_loop::{NullSink, Outcome, RunMetrics, Sink, StepRecord, REASONS};
use pvc_core::pvc::Reason;
use pvc_log::{Recorder, RunInfo, RunLog, RunSummary};
use pvc_opt::models::JointModels as RJoint;
use pvc_opt::solution::Solution;
use pvc_spec::check::Checker;
use pvc_spec::simulate::setup;
use pvc_spec::{Dynamics, Inputs, JointPath, Nominal, SimOverrides, SimSetup, Spec};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{input_err, scalar_or_vector_n, to_py1, to_py2, vector_n};
use crate::errors::{guarded, ControllerError};
use crate::models::JointModels;
use crate::pvc::{pvc_spec_from, reason_name};
use crate::solve::SolveResult;

/// simulate(result, *, models=None, gain_factors=None, noise_std=None, seed=None,
///          kp=None, ki=None, kv=None, kinematics="auto", t_max=None, settle_time=None,
///          record=True, **pvc_settings) -> Run
///
/// The closed loop PVC -> thesis controller (eq. 4.6-4.10) -> thesis plant (K/((T s + 1) s)
/// per joint, exact zero-order hold, inputs saturated at the models' bounds) on `result`'s
/// profile, from rest at f(s0), run in Rust (pvc-spec, the loop `pvc-cli simulate` runs) with
/// the GIL released. A result solved from a `pvc.Problem` takes the file's `[simulate]`;
/// every keyword given replaces its key, every one left out takes the file's value, else the
/// Rust default.
///
/// - models: the controller's and plant's pvc.JointModels (default: those solved with).
/// - gain_factors: plant gain errors per joint (thesis Simulation 4: [0.8, 1, 1, 1, 1, 1]).
/// - noise_std: measurement noise (rad, rad/s), seeded by `seed`.
/// - kp, ki, kv: PID gains, scalars or per joint (default the thesis's §4.5).
/// - kinematics: "auto" (IRB140 TCP error for 6 joints), "irb140" or None.
/// - t_max: time limit in s (default 10 T + 1); settle_time: s simulated after the end.
/// - record: keep the per-period arrays (False: metrics only).
/// - **pvc_settings: as for pvc.Pvc (h, alpha, k, sfeps, bounds_policy, integrator, ...).
///
/// Raises pvc.ControllerError or pvc.InputError. Full reference: pvc/_pvc.pyi.
#[pyfunction]
#[pyo3(signature = (result, *, models=None, gain_factors=None, noise_std=None, seed=None,
    kp=None, ki=None, kv=None, kinematics=Some("auto"), t_max=None, settle_time=None, record=true, **settings))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    result: PyRef<'_, SolveResult>,
    models: Option<PyRef<'_, JointModels>>,
    gain_factors: Option<&Bound<'_, PyAny>>,
    noise_std: Option<(f64, f64)>,
    seed: Option<u64>,
    kp: Option<&Bound<'_, PyAny>>,
    ki: Option<&Bound<'_, PyAny>>,
    kv: Option<&Bound<'_, PyAny>>,
    kinematics: Option<&str>,
    t_max: Option<f64>,
    settle_time: Option<f64>,
    record: bool,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<Run> {
    let n = result.solution.dof;
    let mut spec = result.spec.as_ref().map(|s| s.tables.simulate.clone()).unwrap_or_default();
    spec.pvc = pvc_spec_from(settings, spec.pvc.clone(), &[])?;
    let per_joint = |o: Option<&Bound<'_, PyAny>>, name: &str| -> PyResult<Option<Vec<f64>>> {
        o.filter(|o| !o.is_none()).map(|o| scalar_or_vector_n(o, name, n)).transpose()
    };
    let c = &mut spec.controller;
    c.kp = per_joint(kp, "kp")?.or(c.kp.take());
    c.ki = per_joint(ki, "ki")?.or(c.ki.take());
    c.kv = per_joint(kv, "kv")?.or(c.kv.take());
    let p = &mut spec.plant;
    if let Some(g) = gain_factors.filter(|o| !o.is_none()) {
        p.gain_factor = Some(vector_n(g, "gain_factors", n)?);
    }
    if let Some((sq, sqd)) = noise_std {
        (p.noise_position, p.noise_velocity) = (Some(vec![sq]), Some(vec![sqd]));
    }
    p.seed = seed.or(p.seed);
    spec.kinematics = match kinematics {
        Some("auto") => spec.kinematics.take(),
        Some(k) => Some(k.to_string()),
        None => Some("none".into()),
    };
    spec.t_max = t_max.or(spec.t_max);
    spec.settle_time = settle_time.or(spec.settle_time);
    let (dynamics, inputs) = model_of(&result, models, n)?;
    let ck = Checker::arguments();
    let setup = setup(&spec, &SimOverrides::default(), Some(&dynamics), n, &ck).map_err(controller_err)?;
    let (path, sol) = (result.path.clone(), result.solution.clone());
    let rec = py.detach(|| guarded("simulating", || run_loop(&path, &sol, &setup, &inputs, record)))?;
    Run::new(py, rec, setup, inputs, sol, result.spec.clone())
}

/// The controller's and plant's model, and its input limits: `models=`, else the problem
/// file's, else the `JointModels` the result was solved with.
fn model_of(r: &SolveResult, models: Option<PyRef<'_, JointModels>>, n: usize) -> PyResult<(Dynamics, Inputs)> {
    let joint = |m: &RJoint| {
        let d = Dynamics::JointModels { gain: m.k.clone(), time_constant: m.t.clone() };
        (d, Inputs { min: m.u_min.clone(), max: m.u_max.clone(), unit: "rad/s".into() })
    };
    if let Some(m) = models {
        if m.0.k.len() != n {
            return Err(input_err(format!("models: written for {} joints, the path has {n}", m.0.k.len())));
        }
        return Ok(joint(&m.0));
    }
    if let Some(spec) = &r.spec {
        if let (Some(d), Some(i)) = (&spec.lowered.dynamics, spec.inputs()) {
            return Ok((d.clone(), i.clone()));
        }
    }
    r.joint_models.as_ref().map(joint).ok_or_else(|| {
        input_err("simulate: the result was not solved with pvc.JointModels; pass models=pvc.JointModels(...) for the controller and plant")
    })
}

/// The records of a run, and its metrics.
struct Recorded {
    records: Vec<StepRecord>,
    metrics: RunMetrics,
}

fn controller_err(e: impl std::fmt::Display) -> PyErr {
    ControllerError::new_err(e.to_string())
}

fn run_loop(path: &JointPath, sol: &Solution, setup: &SimSetup, inputs: &Inputs, record: bool) -> PyResult<Recorded> {
    let nominal = Nominal::of(sol);
    let mut records = Vec::new();
    let metrics = if record {
        let mut sink = |r: &StepRecord| records.push(*r);
        setup.run(path, inputs, &nominal, &mut sink, &mut |_| {})
    } else {
        setup.run(path, inputs, &nominal, &mut NullSink, &mut |_| {})
    };
    Ok(Recorded { records, metrics: metrics.map_err(controller_err)? })
}

/// A simulated run. Per-period arrays as attributes (t, sigma, sigma_dot, sigma_ddot, gamma,
/// u, lower, upper, v1, v2, joint_error, limits_active, limiting_joint, reason; (steps, n):
/// q_ref, qd_ref, q, qd, q_meas, beta1, beta2, tau; tcp_error_mm (steps, 3) or None), the
/// metrics (outcome, T, time_ratio, ...), and write_mcap(path).
#[pyclass(frozen, module = "pvc")]
pub struct Run {
    records: Vec<StepRecord>,
    metrics: RunMetrics,
    solution: Arc<Solution>,
    setup: SimSetup,
    inputs: Inputs,
    spec: Option<Arc<Spec>>,
    arrays: Py<PyDict>,
}

fn outcome_name(o: Option<Outcome>) -> &'static str {
    o.map_or("running", Outcome::as_str)
}

impl Run {
    fn new(
        py: Python<'_>,
        rec: Recorded,
        setup: SimSetup,
        inputs: Inputs,
        solution: Arc<Solution>,
        spec: Option<Arc<Spec>>,
    ) -> PyResult<Self> {
        let arrays = record_arrays(py, &rec.records)?;
        let (records, metrics) = (rec.records, rec.metrics);
        Ok(Self { records, metrics, solution, setup, inputs, spec, arrays: arrays.unbind() })
    }

    /// Logs the run with pvc-log's recorder, exactly as `pvc-cli simulate --mcap` does.
    fn log(&self, path: &std::path::Path, command: &str) -> Result<std::path::PathBuf, pvc_log::LogError> {
        let info = match &self.spec {
            Some(spec) => spec.run_info(command),
            None => RunInfo {
                command: command.to_string(),
                joints: self.solution.dof,
                input_unit: self.inputs.unit.clone(),
                ..RunInfo::default()
            },
        };
        let mut log = RunLog::create(path, &info)?;
        let nominal = Nominal::of(&self.solution);
        let (lo, hi) = (&self.inputs.min, &self.inputs.max);
        let mut rec = Recorder::new(Some(&mut log), nominal.points(), lo, hi, NullSink);
        rec.started(nominal.traversal_time, nominal.t_star(), &self.setup.pvc);
        for r in &self.records {
            rec.record(r);
        }
        let failure = rec.end(&self.metrics, nominal.t_star(), nominal.sf(), self.setup.time_limit(&nominal));
        let (_, limiting, error) = rec.into_parts();
        if let Some(e) = error {
            return Err(e);
        }
        let t_star = nominal.t_star();
        let summary =
            RunSummary::new(&self.metrics, t_star, nominal.traversal_time, &limiting, failure, &self.inputs.unit);
        log.summary(summary.entries())?;
        log.finish()
    }
}

/// The per-period arrays of a run, as a dict of numpy arrays.
fn record_arrays<'py>(py: Python<'py>, r: &[StepRecord]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = r.first().map_or(0, |x| x.dof);
    let col = |f: &dyn Fn(&StepRecord) -> f64| -> Bound<'py, PyArray1<f64>> { to_py1(py, r.iter().map(f).collect()) };
    let mat = |f: &dyn Fn(&StepRecord) -> &[f64]| -> PyResult<Bound<'py, PyArray2<f64>>> {
        if n == 0 {
            return Ok(numpy::PyArray2::zeros(py, [0, 0], false));
        }
        to_py2(py, r.iter().flat_map(|x| f(x)[..n].iter().copied()).collect(), n)
    };
    d.set_item("t", col(&|x| x.t))?;
    d.set_item("sigma", col(&|x| x.pvc.sigma))?;
    d.set_item("sigma_dot", col(&|x| x.pvc.sigma_dot))?;
    d.set_item("sigma_ddot", col(&|x| x.pvc.sigma_ddot))?;
    d.set_item("gamma", col(&|x| x.pvc.gamma))?;
    d.set_item("u", col(&|x| x.pvc.u))?;
    d.set_item("lower", col(&|x| x.pvc.lower))?;
    d.set_item("upper", col(&|x| x.pvc.upper))?;
    d.set_item("v1", col(&|x| x.pvc.v1))?;
    d.set_item("v2", col(&|x| x.pvc.v2))?;
    d.set_item("joint_error", col(&|x| x.joint_error))?;
    let np = py.import("numpy")?;
    let flags: Vec<bool> = r.iter().map(|x| x.pvc.limits_active).collect();
    d.set_item("limits_active", np.call_method1("array", (flags, "bool"))?)?;
    let limiting: Vec<i64> = r.iter().map(|x| x.pvc.limiting_joint.map_or(-1, |j| j as i64)).collect();
    d.set_item("limiting_joint", np.call_method1("array", (limiting, "int64"))?)?;
    let reasons: Vec<&str> = r.iter().map(|x| reason_name(x.pvc.reason)).collect();
    d.set_item("reason", np.call_method1("array", (reasons,))?)?;
    d.set_item("q_ref", mat(&|x| &x.q_ref)?)?;
    d.set_item("qd_ref", mat(&|x| &x.qd_ref)?)?;
    d.set_item("q", mat(&|x| &x.q)?)?;
    d.set_item("qd", mat(&|x| &x.qd)?)?;
    d.set_item("q_meas", mat(&|x| &x.q_meas)?)?;
    d.set_item("beta1", mat(&|x| &x.beta1)?)?;
    d.set_item("beta2", mat(&|x| &x.beta2)?)?;
    d.set_item("tau", mat(&|x| &x.tau)?)?;
    if r.iter().all(|x| x.tcp_error_mm.is_some()) && !r.is_empty() {
        let tcp: Vec<f64> = r.iter().flat_map(|x| x.tcp_error_mm.unwrap_or([0.0; 3])).collect();
        d.set_item("tcp_error_mm", to_py2(py, tcp, 3)?)?;
    } else {
        d.set_item("tcp_error_mm", py.None())?;
    }
    Ok(d)
}

#[pymethods]
impl Run {
    /// How the run ended: "reached_end", "time_limit" or "stalled".
    #[getter]
    fn outcome(&self) -> &'static str {
        outcome_name(self.metrics.outcome)
    }
    /// Whether the PVC reached `σ = sf`.
    #[getter]
    fn reached_end(&self) -> bool {
        self.metrics.reached_end()
    }
    /// Traversal time `T` (s): when `sf` was reached, else the time simulated.
    #[getter(T)]
    fn t_total(&self) -> f64 {
        self.metrics.traversal_time
    }
    /// `T / T*` with `T*` the time-optimal traversal time (None unless `sf` was reached).
    #[getter]
    fn time_ratio(&self) -> Option<f64> {
        self.metrics.time_ratio
    }
    /// The run's metrics as a dict (see `_pvc.pyi`).
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = &self.metrics;
        let d = PyDict::new(py);
        d.set_item("outcome", outcome_name(m.outcome))?;
        d.set_item("T", m.traversal_time)?;
        d.set_item("T_star", self.solution.time_optimal)?;
        d.set_item("time_ratio", m.time_ratio)?;
        d.set_item("steps", m.steps)?;
        d.set_item("max_joint_error", m.max_joint_error)?;
        d.set_item("max_joint_error_joint", m.max_joint_error_joint)?;
        d.set_item("max_tcp_error_mm", m.max_tcp_error_mm)?;
        d.set_item("max_tcp_error_settling_mm", m.max_tcp_error_settling_mm)?;
        d.set_item("limits_active_share", m.limits_active_share)?;
        d.set_item("final_gamma", m.final_gamma)?;
        d.set_item("final_sigma", m.final_sigma)?;
        let counts = PyDict::new(py);
        for (r, c) in REASONS.iter().zip(m.reason_counts) {
            counts.set_item(reason_name(*r), c)?;
        }
        d.set_item("reason_counts", counts)?;
        Ok(d)
    }
    /// Number of recorded periods.
    fn __len__(&self) -> usize {
        self.records.len()
    }
    /// Per-period arrays by name (`t`, `sigma`, `q`, ...; see `_pvc.pyi`).
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        match self.arrays.bind(py).get_item(name)? {
            Some(v) => Ok(v),
            None => Err(pyo3::exceptions::PyAttributeError::new_err(format!("'Run' has no attribute {name:?}"))),
        }
    }
    /// Names of the per-period arrays.
    fn array_names(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        self.arrays.bind(py).keys().iter().map(|k| k.extract()).collect()
    }
    /// Writes the run to an MCAP file (see `_pvc.pyi`); returns the path written.
    #[pyo3(signature = (path, *, command="python"))]
    fn write_mcap(&self, py: Python<'_>, path: std::path::PathBuf, command: &str) -> PyResult<String> {
        if self.records.is_empty() {
            return Err(input_err("write_mcap: the run was simulated with record=False; nothing to write"));
        }
        let log_err = |e: pvc_log::LogError| crate::errors::LogError::new_err(e.to_string());
        let out = py.detach(|| guarded("writing MCAP", || self.log(&path, command).map_err(log_err)))?;
        Ok(out.display().to_string())
    }
    fn __repr__(&self) -> String {
        format!(
            "Run(outcome={:?}, T={:.4} s, time_ratio={:?}, steps={})",
            self.outcome(),
            self.metrics.traversal_time,
            self.metrics.time_ratio,
            self.metrics.steps
        )
    }
}

/// The reason names in the order of `Run.metrics["reason_counts"]`.
pub fn reason_names() -> Vec<&'static str> {
    REASONS.iter().map(|r: &Reason| reason_name(*r)).collect()
}

/// Registers `simulate`, `Run`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_class::<Run>()?;
    m.add("REASONS", reason_names())?;
    Ok(())
}

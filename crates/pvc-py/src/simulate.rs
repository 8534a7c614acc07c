//! `pvc.simulate(result, ...)` → `pvc.Run`: the closed loop PVC → thesis controller (β-form,
//! eq. 4.6–4.10) → thesis plant (`K/((T s + 1) s)` per joint, exact zero-order hold), run in
//! Rust with the GIL released; and `Run.write_mcap(path)`, which logs the run with `pvc_log`
//! in the same topic layout as `pvc-cli simulate --mcap`.

use std::sync::Arc;

use numpy::{PyArray1, PyArray2};
use pvc_core::closed_loop::{ClosedLoop, HintedPath, LoopSettings, Outcome, RunMetrics, StepRecord, REASONS};
use pvc_core::controller::{PidGains, ThesisController};
use pvc_core::kinematics::Irb140;
use pvc_core::path::PathEval;
use pvc_core::plant::JointPlant;
use pvc_core::pvc::{Pvc, PvcSettings, Reason};
use pvc_opt::models::JointModels as RJoint;
use pvc_opt::solution::Solution;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{input_err, scalar_or_vector_n, to_py1, to_py2, vector_n};
use crate::errors::{guarded, ControllerError};
use crate::models::JointModels;
use crate::paths::PathKind;
use crate::pvc::{reason_name, settings_from};
use crate::solve::SolveResult;

impl HintedPath for PathKind {
    fn eval_hinted(&self, hint: &mut usize, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        match self {
            PathKind::Spline(sp) => *hint = sp.as_ref().eval_from(*hint, s, q, dq, ddq),
            other => other.eval(s, q, dq, ddq),
        }
    }
}

/// Most control periods `simulate` may run (t_max / h), against runs that would not end.
pub const MAX_PERIODS: f64 = 5e7;

/// Everything `simulate` needs besides the PVC settings.
struct Setup {
    models: RJoint,
    gain_factors: Vec<f64>,
    noise: Option<(f64, f64, u64)>,
    pid: Vec<PidGains>,
    irb140: bool,
    loop_settings: LoopSettings,
    record: bool,
}

/// The records of a run, and its metrics.
struct Recorded {
    records: Vec<StepRecord>,
    metrics: RunMetrics,
}

fn controller_err(e: impl std::fmt::Display) -> PyErr {
    ControllerError::new_err(e.to_string())
}

fn run_loop(path: &PathKind, sol: &Solution, pvc: PvcSettings, st: &Setup) -> PyResult<Recorded> {
    let n = path.dof();
    let profile = sol.profile().map_err(|e| input_err(crate::pvc::profile_message(e)))?;
    let (s0, _) = profile.s_range();
    let (mut q0, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    path.eval(s0, &mut q0, &mut dq, &mut ddq);
    let m = &st.models;
    let controller = ThesisController::new(&m.k, &m.t, &st.pid).map_err(controller_err)?;
    let mut plant = JointPlant::new(&m.k, &m.t, &q0)
        .and_then(|p| p.with_gain_factors(&st.gain_factors))
        .and_then(|p| p.with_input_limits(&m.u_min, &m.u_max))
        .map_err(controller_err)?;
    if let Some((sq, sqd, seed)) = st.noise {
        plant = plant.with_noise(&vec![sq; n], &vec![sqd; n], seed).map_err(controller_err)?;
    }
    let pvc = Pvc::new(pvc, profile.s_range()).map_err(controller_err)?;
    let kin = st.irb140.then(Irb140::default);
    let mut cl = ClosedLoop::new(pvc, profile, path, controller, plant, kin, &m.u_min, &m.u_max, st.loop_settings)
        .map_err(controller_err)?;
    let mut records = Vec::new();
    let metrics = if st.record {
        let mut sink = |r: &StepRecord| records.push(*r);
        cl.run(&mut sink)
    } else {
        cl.run(&mut pvc_core::closed_loop::NullSink)
    };
    Ok(Recorded { records, metrics })
}

/// Thesis PID gains (§4.5): `K^P = 20`, `K^I = 1`, `K^V = 0.5` on joints 1–3 and 0.3 after.
fn pid_gains(
    n: usize,
    kp: Option<&Bound<'_, PyAny>>,
    ki: Option<&Bound<'_, PyAny>>,
    kv: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<PidGains>> {
    let read = |o: Option<&Bound<'_, PyAny>>, name: &str, default: &dyn Fn(usize) -> f64| -> PyResult<Vec<f64>> {
        match o {
            Some(o) if !o.is_none() => scalar_or_vector_n(o, name, n),
            _ => Ok((0..n).map(default).collect()),
        }
    };
    let kp = read(kp, "kp", &|_| 20.0)?;
    let ki = read(ki, "ki", &|_| 1.0)?;
    let kv = read(kv, "kv", &|j| if j < 3 { 0.5 } else { 0.3 })?;
    Ok((0..n).map(|j| PidGains { kp: kp[j], ki: ki[j], kv: kv[j] }).collect())
}

/// simulate(result, *, models=None, gain_factors=None, noise_std=(0.0, 0.0), seed=0,
///          kp=None, ki=None, kv=None, kinematics="auto", t_max=None, settle_time=0.0,
///          record=True, **pvc_settings) -> Run
///
/// The closed loop PVC -> thesis controller (eq. 4.6-4.10) -> thesis plant (K/((T s + 1) s)
/// per joint, exact zero-order hold, inputs saturated at the models' bounds) on `result`'s
/// profile, from rest at f(s0), run in Rust with the GIL released.
///
/// - models: the controller's and plant's pvc.JointModels (default: those solved with).
/// - gain_factors: plant gain errors per joint (thesis Simulation 4: [0.8, 1, 1, 1, 1, 1]).
/// - noise_std: measurement noise (rad, rad/s), seeded by `seed`.
/// - kp, ki, kv: PID gains, scalars or per joint (default 20, 1, 0.5 on joints 1-3 / 0.3).
/// - kinematics: "auto" (IRB140 TCP error for 6 joints), "irb140" or None.
/// - t_max: time limit in s (default 10 T + 1); settle_time: s simulated after the end.
/// - record: keep the per-period arrays (False: metrics only).
/// - **pvc_settings: as for pvc.Pvc (h, alpha, k, sfeps, bounds_policy, integrator, ...).
///
/// Raises pvc.ControllerError or pvc.InputError. Full reference: pvc/_pvc.pyi.
#[pyfunction]
#[pyo3(signature = (result, *, models=None, gain_factors=None, noise_std=(0.0, 0.0), seed=0,
    kp=None, ki=None, kv=None, kinematics="auto", t_max=None, settle_time=0.0, record=true, **settings))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    result: PyRef<'_, SolveResult>,
    models: Option<PyRef<'_, JointModels>>,
    gain_factors: Option<&Bound<'_, PyAny>>,
    noise_std: (f64, f64),
    seed: u64,
    kp: Option<&Bound<'_, PyAny>>,
    ki: Option<&Bound<'_, PyAny>>,
    kv: Option<&Bound<'_, PyAny>>,
    kinematics: Option<&str>,
    t_max: Option<f64>,
    settle_time: f64,
    record: bool,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<Run> {
    let pvc = settings_from(settings, &[])?;
    let n = result.solution.dof;
    let models = match models {
        Some(m) => m.0.clone(),
        None => result.joint_models.clone().ok_or_else(|| {
            input_err("simulate: the result was not solved with pvc.JointModels; pass models=pvc.JointModels(...) for the controller and plant")
        })?,
    };
    if models.k.len() != n {
        return Err(input_err(format!("models: written for {} joints, the path has {n}", models.k.len())));
    }
    let gain_factors = match gain_factors {
        Some(g) => vector_n(g, "gain_factors", n)?,
        None => vec![1.0; n],
    };
    let irb140 = match kinematics {
        Some("auto") => n == 6,
        Some("irb140") if n == 6 => true,
        Some("irb140") => return Err(input_err(format!("kinematics='irb140' needs 6 joints, the path has {n}"))),
        None | Some("none") => false,
        Some(o) => return Err(input_err(format!("kinematics: expected 'auto', 'irb140' or None, got {o:?}"))),
    };
    let t_limit = t_max.unwrap_or(10.0 * result.solution.traversal_time + 1.0);
    if t_limit.is_finite() && t_limit / pvc.h > MAX_PERIODS {
        return Err(input_err(format!(
            "t_max = {t_limit} s at h = {} s would allow {:.3e} periods, more than {MAX_PERIODS:e}: lower t_max or raise h",
            pvc.h,
            t_limit / pvc.h
        )));
    }
    let (sq, sqd) = noise_std;
    let t_star = result.solution.time_optimal;
    let setup = Setup {
        models,
        gain_factors,
        noise: (sq != 0.0 || sqd != 0.0).then_some((sq, sqd, seed)),
        pid: pid_gains(n, kp, ki, kv)?,
        irb140,
        loop_settings: LoopSettings { t_max: t_limit, settle_time, t_star: Some(t_star), ..LoopSettings::default() },
        record,
    };
    let (path, sol) = (result.path.clone(), result.solution.clone());
    let rec = py.detach(|| guarded("simulating", || run_loop(&path, &sol, pvc, &setup)))?;
    Run::new(py, rec, &setup, sol, pvc)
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
    u_min: Vec<f64>,
    u_max: Vec<f64>,
    pvc: PvcSettings,
    arrays: Py<PyDict>,
}

fn outcome_name(o: Option<Outcome>) -> &'static str {
    match o {
        Some(Outcome::ReachedEnd) => "reached_end",
        Some(Outcome::TimeLimit) => "time_limit",
        Some(Outcome::Stalled) => "stalled",
        None => "running",
    }
}

impl Run {
    fn new(py: Python<'_>, rec: Recorded, st: &Setup, solution: Arc<Solution>, pvc: PvcSettings) -> PyResult<Self> {
        let arrays = record_arrays(py, &rec.records)?;
        Ok(Self {
            records: rec.records,
            metrics: rec.metrics,
            solution,
            u_min: st.models.u_min.clone(),
            u_max: st.models.u_max.clone(),
            pvc,
            arrays: arrays.unbind(),
        })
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
        let log = crate::log::RunData {
            records: &self.records,
            metrics: &self.metrics,
            solution: &self.solution,
            u_min: &self.u_min,
            u_max: &self.u_max,
            pvc: &self.pvc,
            command,
        };
        let out = py.detach(|| guarded("writing MCAP", || crate::log::write(&path, &log)))?;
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

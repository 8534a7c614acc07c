//! `pvc.Follower`: pvc-core's driver follower ([`pvc_core::follower::Follower`]) on a plan
//! file, one call per control period from Python, and `pvc.Setpoint`, what a call returns.
//!
//! The object owns the decoded plan values and lends them to the Rust follower, which does
//! all the work: the measurement checks and fault stop, the speed override, pause and resume,
//! taking over a moving path. Settings are keyword arguments over the Rust defaults
//! (`FollowerSettings::default()`, `PvcSettings::default()`, pvc-spec's PID gains).

use numpy::PyArray1;
use pvc_core::controller::{Controller, PathPoint, PidGains, ThesisController};
use pvc_core::follower::{Follower, FollowerSettings, ModelController, Setpoint};
use pvc_core::path::PathEval;
use pvc_core::plan::{Plan, PlanModel, PlanView};
use pvc_spec::check::{Checker, MAX_GAIN};
use pvc_spec::simulate::default_pid;
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes, PyDict};

use crate::arrays::{input_err, require_finite, to_py1, vector};
use crate::errors::{guarded, ControllerError};
use crate::plan::Plan as PyPlan;
use crate::pvc::{reason_name, settings_from, PyOutput};
use crate::solve::SolveResult;

/// The follower's controller: the plan model's feed-forward (a driver whose robot servo
/// closes the loop) or the thesis's feed-forward + PID (what `pvc.simulate` runs).
// one per follower, inside the Python object: a box would add an indirection to every step
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum PyController {
    FeedForward(ModelController),
    Pid(ThesisController),
}

impl Controller for PyController {
    fn dof(&self) -> usize {
        match self {
            Self::FeedForward(c) => c.dof(),
            Self::Pid(c) => c.dof(),
        }
    }
    fn beta(&mut self, r: &PathPoint, q: &[f64], qd: &[f64], beta1: &mut [f64], beta2: &mut [f64]) {
        match self {
            Self::FeedForward(c) => c.beta(r, q, qd, beta1, beta2),
            Self::Pid(c) => c.beta(r, q, qd, beta1, beta2),
        }
    }
    fn input(&self, sigma_ddot: f64, beta1: &[f64], beta2: &[f64], tau: &mut [f64]) {
        match self {
            Self::FeedForward(c) => c.input(sigma_ddot, beta1, beta2, tau),
            Self::Pid(c) => c.input(sigma_ddot, beta1, beta2, tau),
        }
    }
    fn update(&mut self, r: &PathPoint, q: &[f64], qd: &[f64], h: f64) {
        match self {
            Self::FeedForward(c) => c.update(r, q, qd, h),
            Self::Pid(c) => c.update(r, q, qd, h),
        }
    }
    fn reset(&mut self) {
        match self {
            Self::FeedForward(c) => c.reset(),
            Self::Pid(c) => c.reset(),
        }
    }
}

/// The plan file's bytes from `bytes`, a `bytearray`, a `pvc.Plan` or a `pvc.Result`.
fn plan_bytes_of(plan: &Bound<'_, PyAny>) -> PyResult<Vec<u8>> {
    if let Ok(b) = plan.cast::<PyBytes>() {
        return Ok(b.as_bytes().to_vec());
    }
    if let Ok(b) = plan.cast::<PyByteArray>() {
        return Ok(b.to_vec());
    }
    if let Ok(p) = plan.cast::<PyPlan>() {
        return Ok(p.get().bytes().to_vec());
    }
    if let Ok(r) = plan.cast::<SolveResult>() {
        return crate::plan::plan_bytes(&r.borrow());
    }
    let kind = plan.get_type().name().map(|n| n.to_string()).unwrap_or_default();
    Err(input_err(format!(
        "plan: expected the bytes of a plan file, a pvc.Plan (pvc.load_plan) or a pvc.Result, got {kind}"
    )))
}

/// The thesis's controller on a joint-models plan, gains per joint over pvc-spec's defaults
/// (checked as `[simulate.controller]` is: each in `[0, 1e9]`).
fn pid_controller(model: &PlanModel<'_>, gains: [(&str, Option<Vec<f64>>); 3]) -> PyResult<ThesisController> {
    let PlanModel::JointModels { k, t, .. } = *model else {
        return Err(ControllerError::new_err(
            "controller \"pid\": the thesis's PID needs a plan of joint models; this plan is joint acceleration",
        ));
    };
    let ck = Checker::arguments();
    let n = k.len();
    let mut per_joint = Vec::with_capacity(3);
    for (j, (name, given)) in gains.into_iter().enumerate() {
        let default = |i: usize| {
            let g = default_pid(i);
            [g.kp, g.ki, g.kv][j]
        };
        let v =
            ck.per_joint(name, given.as_deref(), n, default).map_err(|e| ControllerError::new_err(e.to_string()))?;
        ck.each(name, &v, |x| (0.0..=MAX_GAIN).contains(&x), "in [0, 1e9]")
            .map_err(|e| ControllerError::new_err(e.to_string()))?;
        per_joint.push(v);
    }
    let pid: Vec<PidGains> =
        (0..n).map(|i| PidGains { kp: per_joint[0][i], ki: per_joint[1][i], kv: per_joint[2][i] }).collect();
    ThesisController::new(k, t, &pid).map_err(|e| ControllerError::new_err(e.to_string()))
}

/// One control period's setpoint (see `_pvc.pyi`).
#[pyclass(frozen, module = "pvc", name = "Setpoint")]
pub struct PySetpoint(Setpoint);

#[pymethods]
impl PySetpoint {
    /// `q_ref = f(σ_k)` (rad), shape `(n,)`.
    #[getter]
    fn q_ref<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.0.q_ref[..self.0.dof].to_vec())
    }
    /// `q̇_ref = f'(σ_k) σ̇_k` (rad/s).
    #[getter]
    fn qd_ref<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.0.qd_ref[..self.0.dof].to_vec())
    }
    /// `q̈_ref = f'(σ_k) σ̈_k + f''(σ_k) σ̇_k²` (rad/s²).
    #[getter]
    fn qdd_ref<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.0.qdd_ref[..self.0.dof].to_vec())
    }
    /// The controller's input `τ = β1 σ̈ + β2` in the plan model's unit (rad/s for the thesis's joint
    /// models, a diagonal linear model's own input unit, rad/s² for joint acceleration).
    #[getter]
    fn input<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_py1(py, self.0.input[..self.0.dof].to_vec())
    }
    /// The PVC's output of the period.
    #[getter]
    fn pvc(&self) -> PyOutput {
        PyOutput(self.0.pvc)
    }
    /// The PVC's reason (as `PvcOutput.reason`).
    #[getter]
    fn reason(&self) -> &'static str {
        reason_name(self.0.pvc.reason)
    }
    /// `σ` at the start of the period.
    #[getter]
    fn sigma(&self) -> f64 {
        self.0.pvc.sigma
    }
    /// `σ̇` at the start of the period (1/s).
    #[getter]
    fn sigma_dot(&self) -> f64 {
        self.0.pvc.sigma_dot
    }
    /// `σ̈` over the period (1/s²).
    #[getter]
    fn sigma_ddot(&self) -> f64 {
        self.0.pvc.sigma_ddot
    }
    /// `(σ − s0)/(sf − s0)` at the start of the period, in [0, 1].
    #[getter]
    fn progress(&self) -> f64 {
        self.0.progress
    }
    /// The speed scale at the end of the period.
    #[getter]
    fn speed_scale(&self) -> f64 {
        self.0.speed_scale
    }
    /// What the follower does after this period.
    #[getter]
    fn state(&self) -> &'static str {
        self.0.state.as_str()
    }
    /// Why the measurement was refused (it latched a fault stop), or None.
    #[getter]
    fn issue(&self) -> Option<String> {
        self.0.issue.map(|i| i.to_string())
    }
    fn __repr__(&self) -> String {
        let s = &self.0;
        format!(
            "Setpoint(sigma={}, sigma_dot={}, progress={}, reason={:?}, state={:?})",
            s.pvc.sigma,
            s.pvc.sigma_dot,
            s.progress,
            reason_name(s.pvc.reason),
            s.state.as_str()
        )
    }
}

/// Follower(plan, *, controller="feedforward", kp=None, ki=None, kv=None,
///          max_measurement_age=None, max_position_step=None, max_tracking_error=None,
///          **pvc_settings): a plan followed one control period at a time (see `_pvc.pyi`).
#[pyclass(module = "pvc", name = "Follower")]
pub struct PyFollower {
    // SAFETY: `follower` borrows the heap buffer of `storage`, which is never modified,
    // moved out of or dropped while `self` lives (the box moves only as a pointer), and
    // `follower` is declared first, so it is dropped first.
    follower: Follower<'static, PyController>,
    storage: Box<[f64]>,
    settings: FollowerSettings,
}

impl PyFollower {
    fn build(
        bytes: &[u8],
        settings: FollowerSettings,
        controller: &str,
        gains: [(&str, Option<Vec<f64>>); 3],
    ) -> PyResult<Self> {
        let plan = Plan::parse(bytes).map_err(|e| input_err(format!("plan: {e}")))?;
        let mut storage = vec![0.0; plan.storage_len()].into_boxed_slice();
        let view = plan.decode(&mut storage).map_err(|e| input_err(format!("plan: {e}")))?;
        // SAFETY: see the field comment on `follower`.
        let view: PlanView<'static> = unsafe { std::mem::transmute::<PlanView<'_>, PlanView<'static>>(view) };
        let given = gains.iter().filter(|(_, g)| g.is_some()).map(|(name, _)| *name).collect::<Vec<_>>();
        let controller = match controller {
            "feedforward" if given.is_empty() => PyController::FeedForward(ModelController::new(&view.model)),
            "feedforward" => return Err(input_err(format!("{}: PID gains need controller=\"pid\"", given.join(", ")))),
            "pid" => PyController::Pid(pid_controller(&view.model, gains)?),
            other => return Err(input_err(format!("controller: expected \"feedforward\" or \"pid\", got {other:?}"))),
        };
        let follower = guarded("creating the follower", || {
            Follower::with_controller(view, settings, controller).map_err(|e| ControllerError::new_err(e.to_string()))
        })?;
        Ok(Self { follower, storage, settings })
    }

    fn n(&self) -> usize {
        self.follower.plan().path.dof()
    }
}

/// A per-joint measurement: `n` finite-or-not floats (a NaN is the follower's to refuse).
fn measured(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    let v = vector(obj, name)?;
    if v.len() != n {
        return Err(input_err(format!("{name}: expected {n} values (one per joint q1…q{n}), got {}", v.len())));
    }
    Ok(v)
}

#[pymethods]
impl PyFollower {
    #[new]
    #[pyo3(signature = (plan, *, controller="feedforward", kp=None, ki=None, kv=None,
        max_measurement_age=None, max_position_step=None, max_tracking_error=None, **settings))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        plan: &Bound<'_, PyAny>,
        controller: &str,
        kp: Option<&Bound<'_, PyAny>>,
        ki: Option<&Bound<'_, PyAny>>,
        kv: Option<&Bound<'_, PyAny>>,
        max_measurement_age: Option<f64>,
        max_position_step: Option<f64>,
        max_tracking_error: Option<f64>,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let bytes = plan_bytes_of(plan)?;
        let defaults = FollowerSettings::default();
        let settings = FollowerSettings {
            pvc: settings_from(settings, &[])?,
            max_measurement_age: max_measurement_age.unwrap_or(defaults.max_measurement_age),
            max_position_step: max_position_step.unwrap_or(defaults.max_position_step),
            max_tracking_error: max_tracking_error.unwrap_or(defaults.max_tracking_error),
        };
        let gain = |o: Option<&Bound<'_, PyAny>>, name: &str| -> PyResult<Option<Vec<f64>>> {
            // the plan's joint count is checked by pvc-spec's per-joint rule (1 or n values)
            o.filter(|o| !o.is_none()).map(|o| crate::arrays::vector_or_scalar(o, name).map(|(v, _)| v)).transpose()
        };
        let gains = [("kp", gain(kp, "kp")?), ("ki", gain(ki, "ki")?), ("kv", gain(kv, "kv")?)];
        Self::build(&bytes, settings, controller, gains)
    }

    /// One control period: the measured joint positions `q` (rad) and velocities `qd`
    /// (rad/s), each shape `(n,)`, `age` s old; returns the setpoint of the period.
    #[pyo3(signature = (q, qd, age=0.0))]
    fn step(&mut self, q: &Bound<'_, PyAny>, qd: &Bound<'_, PyAny>, age: f64) -> PyResult<PySetpoint> {
        let n = self.n();
        let (q, qd) = (measured(q, "q", n)?, measured(qd, "qd", n)?);
        let follower = &mut self.follower;
        guarded("stepping the follower", || {
            Ok(PySetpoint(follower.step(&pvc_core::follower::Measurement { q: &q, qd: &qd, age })))
        })
    }

    /// Sets the speed override `κ ∈ [0, 1]`, reached smoothly within the limits; held while
    /// paused. Raises InputError for a NaN or a value outside [0, 1].
    fn set_speed_override(&mut self, kappa: f64) -> PyResult<()> {
        if !(0.0..=1.0).contains(&kappa) {
            return Err(input_err(format!("kappa: the speed override must be in [0, 1], got {}", pvc_io::Num(kappa))));
        }
        self.follower.set_speed_override(kappa);
        Ok(())
    }
    /// Brakes along the path to rest within the limits.
    fn pause(&mut self) {
        self.follower.pause();
    }
    /// Ends a pause or a fault stop: back to the speed override from where the path is.
    fn resume(&mut self) {
        self.follower.resume();
    }
    /// Takes over the path at `σ` (clamped to the path) moving at `σ̇ ≥ 0` (1/s).
    fn start_at(&mut self, sigma: f64, sigma_dot: f64) -> PyResult<()> {
        require_finite(&[sigma], "sigma")?;
        require_finite(&[sigma_dot], "sigma_dot")?;
        if sigma_dot < 0.0 {
            return Err(input_err(format!("sigma_dot: must be >= 0 (1/s), got {}", pvc_io::Num(sigma_dot))));
        }
        self.follower.start_at(sigma, sigma_dot);
        Ok(())
    }

    /// What the follower is doing: "running", "pausing", "paused", "fault_stopping",
    /// "fault_stopped" or "finished".
    #[getter]
    fn state(&self) -> &'static str {
        self.follower.state().as_str()
    }
    /// `σ` now.
    #[getter]
    fn sigma(&self) -> f64 {
        self.follower.pvc().sigma()
    }
    /// `σ̇` now (1/s).
    #[getter]
    fn sigma_dot(&self) -> f64 {
        self.follower.pvc().sigma_dot()
    }
    /// The speed scale in effect now, in [0, 1].
    #[getter]
    fn speed_scale(&self) -> f64 {
        self.follower.pvc().speed_scale()
    }
    /// The speed override `κ` the scale ramps to (0 while paused).
    #[getter]
    fn speed_override(&self) -> f64 {
        self.follower.pvc().speed_override()
    }
    /// Whether a fault stop is latched.
    #[getter]
    fn faulted(&self) -> bool {
        self.follower.pvc().faulted()
    }
    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.n()
    }
    /// `(s0, sf)` of the plan.
    #[getter]
    fn s_range(&self) -> (f64, f64) {
        self.follower.pvc().s_range()
    }
    /// Sample time `h` (s).
    #[getter]
    fn h(&self) -> f64 {
        self.settings.pvc.h
    }
    /// The measurement checks in use: `max_measurement_age` (s), `max_position_step`,
    /// `max_tracking_error` (rad).
    #[getter]
    fn checks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("max_measurement_age", self.settings.max_measurement_age)?;
        d.set_item("max_position_step", self.settings.max_position_step)?;
        d.set_item("max_tracking_error", self.settings.max_tracking_error)?;
        Ok(d)
    }
    /// The plan's profile grid points.
    fn __len__(&self) -> usize {
        self.follower.plan().summary.profile_points
    }
    fn __repr__(&self) -> String {
        let p = self.follower.pvc();
        format!(
            "Follower(dof={}, sigma={}, sigma_dot={}, state={:?}, {} plan values)",
            self.n(),
            p.sigma(),
            p.sigma_dot(),
            self.follower.state().as_str(),
            self.storage.len()
        )
    }
}

/// Registers `Follower`, `Setpoint`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFollower>()?;
    m.add_class::<PySetpoint>()?;
    Ok(())
}

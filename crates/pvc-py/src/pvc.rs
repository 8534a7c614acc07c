//! `pvc.Pvc`: the Path Velocity Controller (thesis ch. 3, eq. 3.14; listings D.5–D.7) driven
//! one control period at a time from Python, and `pvc.PvcOutput`, what a step returns.
//!
//! The object owns copies of the profile tables `s, v1, v2` and lends them to the Rust PVC
//! each step (no per-step validation or allocation). Settings are keyword arguments with the
//! defaults of `pvc_core::pvc::PvcSettings`.

use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pvc_core::profile::{Profile, ProfileError};
use pvc_core::pvc::{BoundsPolicy, Integrator, Interpolation, Pvc, PvcOutput as ROutput, PvcSettings, Reason};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{count, input_err, vector};
use crate::errors::{guarded, ControllerError};
use crate::solve::SolveResult;

pub fn reason_name(r: Reason) -> &'static str {
    r.as_str()
}

fn policy(name: &str) -> PyResult<BoundsPolicy> {
    match name {
        "decelerate" => Ok(BoundsPolicy::Decelerate),
        "pass_through" => Ok(BoundsPolicy::PassThrough),
        "hardest_joint" => Ok(BoundsPolicy::HardestJoint),
        o => Err(input_err(format!(
            "bounds_policy: expected 'decelerate', 'pass_through' or 'hardest_joint', got {o:?}"
        ))),
    }
}

fn integrator(name: &str) -> PyResult<Integrator> {
    match name {
        "exact" => Ok(Integrator::ExactConstantAcceleration),
        "forward_euler" => Ok(Integrator::ForwardEuler),
        o => Err(input_err(format!("integrator: expected 'exact' or 'forward_euler', got {o:?}"))),
    }
}

fn interpolation(name: &str) -> PyResult<Interpolation> {
    match name {
        "squared_speed" => Ok(Interpolation::SquaredSpeed),
        "linear" => Ok(Interpolation::Linear),
        o => Err(input_err(format!("interpolation: expected 'squared_speed' or 'linear', got {o:?}"))),
    }
}

/// Keyword names accepted as PVC settings (`PvcSettings` fields, plus `preset`).
pub const SETTING_NAMES: [&str; 14] = [
    "preset",
    "h",
    "alpha",
    "k",
    "sfeps",
    "beta1_tolerance",
    "bounds_policy",
    "integrator",
    "interpolation",
    "beta_filter_time_constant",
    "stall_steps",
    "stall_speed",
    "accel_limit",
    "terminal_landing",
];

/// `PvcSettings` from keyword arguments, starting from the defaults (or, with
/// `preset="thesis"`, from `PvcSettings::thesis(alpha, k)`); unknown keys are an error.
/// Keys in `skip` are left for the caller (e.g. `simulate`'s own arguments).
pub fn settings_from(kwargs: Option<&Bound<'_, PyDict>>, skip: &[&str]) -> PyResult<PvcSettings> {
    let get = |key: &str| -> Option<Bound<'_, PyAny>> { kwargs.and_then(|d| d.get_item(key).ok().flatten()) };
    if let Some(d) = kwargs {
        for key in d.keys() {
            let key: String = key.extract()?;
            if !SETTING_NAMES.contains(&key.as_str()) && !skip.contains(&key.as_str()) {
                return Err(input_err(format!(
                    "unknown setting {key:?}; PVC settings are: {}",
                    SETTING_NAMES.join(", ")
                )));
            }
        }
    }
    let f = |key: &str| -> PyResult<Option<f64>> {
        get(key).map(|v| v.extract::<f64>().map_err(|_| input_err(format!("{key}: expected a number")))).transpose()
    };
    let preset: String = match get("preset") {
        Some(v) => v.extract().map_err(|_| input_err("preset: expected 'default' or 'thesis'"))?,
        None => "default".into(),
    };
    let (alpha, k) = (f("alpha")?.unwrap_or(0.0), f("k")?.unwrap_or(0.0));
    let mut st = match preset.as_str() {
        "default" => PvcSettings { alpha, k, ..PvcSettings::default() },
        "thesis" => PvcSettings::thesis(alpha, k),
        o => return Err(input_err(format!("preset: expected 'default' or 'thesis', got {o:?}"))),
    };
    if let Some(v) = f("h")? {
        st.h = v;
    }
    if let Some(v) = f("sfeps")? {
        st.sfeps = v;
    }
    if let Some(v) = f("beta1_tolerance")? {
        st.beta1_tolerance = v;
    }
    if let Some(v) = f("stall_speed")? {
        st.stall_speed = v;
    }
    if let Some(v) = f("accel_limit")? {
        st.accel_limit = v;
    }
    let text = |key: &str| -> PyResult<Option<String>> {
        get(key).map(|v| v.extract::<String>().map_err(|_| input_err(format!("{key}: expected a string")))).transpose()
    };
    if let Some(v) = text("bounds_policy")? {
        st.bounds_policy = policy(&v)?;
    }
    if let Some(v) = text("integrator")? {
        st.integrator = integrator(&v)?;
    }
    if let Some(v) = text("interpolation")? {
        st.interpolation = interpolation(&v)?;
    }
    if let Some(v) = get("beta_filter_time_constant") {
        st.beta_filter_time_constant = if v.is_none() { None } else { f("beta_filter_time_constant")? };
    }
    if let Some(v) = get("stall_steps") {
        let n: i64 = v.extract().map_err(|_| input_err("stall_steps: expected an integer"))?;
        st.stall_steps = u32::try_from(count("stall_steps", n, 1)?).map_err(|_| input_err("stall_steps: too large"))?;
    }
    if let Some(v) = get("terminal_landing") {
        st.terminal_landing = v.extract().map_err(|_| input_err("terminal_landing: expected a bool"))?;
    }
    st.validate().map_err(|e| ControllerError::new_err(e.to_string()))?;
    Ok(st)
}

/// The profile tables, owned; [`PyPvc`] lends them to the PVC.
struct Tables {
    s: Vec<f64>,
    v1: Vec<f64>,
    v2: Vec<f64>,
}

/// What one `Pvc.step` returns (see `_pvc.pyi`).
#[pyclass(frozen, module = "pvc", name = "PvcOutput")]
pub struct PyOutput(pub ROutput);

#[pymethods]
impl PyOutput {
    /// `σ` at the start of the period.
    #[getter]
    fn sigma(&self) -> f64 {
        self.0.sigma
    }
    /// `σ̇` at the start of the period (1/s, >= 0).
    #[getter]
    fn sigma_dot(&self) -> f64 {
        self.0.sigma_dot
    }
    /// `σ̈` applied over the period (1/s²): feed it to the controller.
    #[getter]
    fn sigma_ddot(&self) -> f64 {
        self.0.sigma_ddot
    }
    /// `γ` at the start of the period, in [0, 1].
    #[getter]
    fn gamma(&self) -> f64 {
        self.0.gamma
    }
    /// The unsaturated command `u` of eq. 3.14 (1/s²).
    #[getter]
    fn u(&self) -> f64 {
        self.0.u
    }
    /// `σ̈min` (1/s²).
    #[getter]
    fn lower(&self) -> f64 {
        self.0.lower
    }
    /// `σ̈max` (1/s²).
    #[getter]
    fn upper(&self) -> f64 {
        self.0.upper
    }
    /// Listing D.6's LimitsActive.
    #[getter]
    fn limits_active(&self) -> bool {
        self.0.limits_active
    }
    /// The joint (from 0) whose bound set `σ̈`, or None.
    #[getter]
    fn limiting_joint(&self) -> Option<usize> {
        self.0.limiting_joint
    }
    /// Nominal speed `v1(σ)` (1/s).
    #[getter]
    fn v1(&self) -> f64 {
        self.0.v1
    }
    /// Nominal acceleration `v2(σ)` (1/s²).
    #[getter]
    fn v2(&self) -> f64 {
        self.0.v2
    }
    /// Why `σ̈` is what it is: "nominal", "saturated_low", "saturated_high",
    /// "bounds_inverted", "scaling", "stopping", "stopped", "off", "stalled", "invalid_input".
    #[getter]
    fn reason(&self) -> &'static str {
        reason_name(self.0.reason)
    }
    /// Every field as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let o = &self.0;
        for (k, v) in [
            ("sigma", o.sigma),
            ("sigma_dot", o.sigma_dot),
            ("sigma_ddot", o.sigma_ddot),
            ("gamma", o.gamma),
            ("u", o.u),
            ("lower", o.lower),
            ("upper", o.upper),
            ("v1", o.v1),
            ("v2", o.v2),
        ] {
            d.set_item(k, v)?;
        }
        d.set_item("limits_active", o.limits_active)?;
        d.set_item("limiting_joint", o.limiting_joint)?;
        d.set_item("reason", reason_name(o.reason))?;
        Ok(d)
    }
    fn __repr__(&self) -> String {
        let o = &self.0;
        format!(
            "PvcOutput(sigma={}, sigma_dot={}, sigma_ddot={}, gamma={}, reason={:?})",
            o.sigma,
            o.sigma_dot,
            o.sigma_ddot,
            o.gamma,
            reason_name(o.reason)
        )
    }
}

/// Pvc(result, **settings): the Path Velocity Controller (thesis ch. 3). Call
/// step(beta1, beta2, tau_min, tau_max) once per control period with the controller's
/// tau = beta1 * sigma_ddot + beta2 per joint and the input limits; it returns a PvcOutput
/// and advances sigma, sigma_dot, gamma by h. reset() starts over.
///
/// Settings (defaults): preset "default" | "thesis", h = 0.004 s, alpha = 0, k = 0,
/// sfeps = 1e-6, beta1_tolerance = 1e-9, bounds_policy "decelerate" | "pass_through" |
/// "hardest_joint", integrator "exact" | "forward_euler", interpolation "squared_speed" |
/// "linear", beta_filter_time_constant = None (s), stall_steps = 25, stall_speed = 1e-6,
/// accel_limit = 1e6, terminal_landing = True.
#[pyclass(module = "pvc", name = "Pvc")]
pub struct PyPvc {
    pvc: Pvc,
    // SAFETY: `profile` borrows the heap buffers of the vectors in `tables`. Those vectors are
    // never modified, moved out of or dropped while `self` lives (the box only moves as a
    // pointer, the buffers stay put), and `profile` is declared first, so it is dropped first.
    profile: Profile<'static>,
    tables: Box<Tables>,
    dof: Option<usize>,
    h: f64,
}

impl PyPvc {
    fn build(tables: Tables, settings: PvcSettings, dof: Option<usize>) -> PyResult<Self> {
        let tables = Box::new(tables);
        let profile = Profile::new(&tables.s, &tables.v1, &tables.v2).map_err(|e| input_err(profile_message(e)))?;
        // SAFETY: see the field comment on `profile`.
        let profile: Profile<'static> = unsafe { std::mem::transmute::<Profile<'_>, Profile<'static>>(profile) };
        let pvc = guarded("creating the PVC", || {
            Pvc::for_profile(settings, &profile).map_err(|e| ControllerError::new_err(e.to_string()))
        })?;
        Ok(Self { pvc, profile, tables, dof, h: settings.h })
    }
}

/// Why the profile tables were refused, in words.
pub fn profile_message(e: ProfileError) -> String {
    match e {
        ProfileError::TooShort => "profile tables: need at least 2 grid points".into(),
        ProfileError::LengthMismatch => "profile tables: s, v1 and v2 differ in length".into(),
        ProfileError::NonFinite(i) => format!("profile tables: non-finite value at index {i}"),
        ProfileError::NotIncreasing(i) => format!("profile tables: s not strictly increasing at index {i}"),
        ProfileError::NegativeSpeed(i) => format!("profile tables: negative v1 at index {i}"),
    }
}

/// Reads a per-joint argument without copying when it is already a contiguous float64 array.
fn with_slice<R>(obj: &Bound<'_, PyAny>, name: &str, f: impl FnOnce(&[f64]) -> R) -> PyResult<R> {
    if let Ok(arr) = obj.cast::<PyArray1<f64>>() {
        if arr.is_c_contiguous() {
            let ro = arr.readonly();
            return Ok(f(ro.as_slice()?));
        }
    }
    let v = vector(obj, name)?;
    Ok(f(&v))
}

#[pymethods]
impl PyPvc {
    #[new]
    #[pyo3(signature = (result, **settings))]
    fn new(result: PyRef<'_, SolveResult>, settings: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let st = settings_from(settings, &[])?;
        let sol = &result.solution;
        let tables = Tables { s: sol.s.clone(), v1: sol.v1.clone(), v2: sol.v2.clone() };
        Self::build(tables, st, Some(sol.dof))
    }

    /// A PVC on a profile given as tables `s` (strictly increasing), `v1 >= 0` (1/s) and `v2`
    /// (1/s²), all of shape `(N+1,)`; settings as for `Pvc(result, ...)`.
    #[staticmethod]
    #[pyo3(signature = (s, v1, v2, **settings))]
    fn from_profile(
        s: &Bound<'_, PyAny>,
        v1: &Bound<'_, PyAny>,
        v2: &Bound<'_, PyAny>,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let st = settings_from(settings, &[])?;
        let tables = Tables { s: vector(s, "s")?, v1: vector(v1, "v1")?, v2: vector(v2, "v2")? };
        Self::build(tables, st, None)
    }

    /// One control period: from `β1, β2` (the controller's `τ = β1 σ̈ + β2` per joint) and the
    /// input limits `tau_min, tau_max` (each shape `(n,)`), returns the PVC's output and
    /// advances `σ, σ̇, γ` by `h`.
    fn step(
        &mut self,
        beta1: &Bound<'_, PyAny>,
        beta2: &Bound<'_, PyAny>,
        tau_min: &Bound<'_, PyAny>,
        tau_max: &Bound<'_, PyAny>,
    ) -> PyResult<PyOutput> {
        let dof = self.dof;
        let check = |v: &[f64], name: &str| -> PyResult<()> {
            match dof {
                Some(n) if v.len() != n => {
                    Err(input_err(format!("{name}: expected {n} values (one per joint), got {}", v.len())))
                }
                _ => Ok(()),
            }
        };
        let (pvc, profile) = (&mut self.pvc, &self.profile);
        with_slice(beta1, "beta1", |b1| {
            with_slice(beta2, "beta2", |b2| {
                with_slice(tau_min, "tau_min", |lo| {
                    with_slice(tau_max, "tau_max", |hi| {
                        for (v, name) in [(b1, "beta1"), (b2, "beta2"), (lo, "tau_min"), (hi, "tau_max")] {
                            check(v, name)?;
                        }
                        guarded("stepping the PVC", || Ok(PyOutput(pvc.step(profile, b1, b2, lo, hi))))
                    })?
                })?
            })?
        })?
    }

    /// Back to the start: `σ = s0`, `σ̇ = 0`, `γ = 1`, enabled, filter cleared.
    fn reset(&mut self) {
        self.pvc.reset();
    }

    /// Sets the state `(σ, σ̇, γ)` (clamped to the admissible ranges by the PVC).
    fn set_state(&mut self, sigma: f64, sigma_dot: f64, gamma: f64) {
        self.pvc.set_state(sigma, sigma_dot, gamma);
    }

    /// `σ` (unit of s).
    #[getter]
    fn sigma(&self) -> f64 {
        self.pvc.sigma()
    }
    /// `σ̇` (1/s).
    #[getter]
    fn sigma_dot(&self) -> f64 {
        self.pvc.sigma_dot()
    }
    /// `γ`, the profile scaling, in [0, 1].
    #[getter]
    fn gamma(&self) -> f64 {
        self.pvc.gamma()
    }
    /// The on/off switch: off holds every integrator at rest.
    #[getter]
    fn get_enabled(&self) -> bool {
        self.pvc.enabled()
    }
    #[setter]
    fn set_enabled(&mut self, on: bool) {
        self.pvc.set_enabled(on);
    }
    /// Whether the PVC has stopped at `sf`.
    #[getter]
    fn finished(&self) -> bool {
        self.pvc.finished()
    }
    /// Whether the PVC reports a stall (no progress short of `sf`).
    #[getter]
    fn stalled(&self) -> bool {
        self.pvc.stalled()
    }
    /// Sample time `h` (s).
    #[getter]
    fn h(&self) -> f64 {
        self.h
    }
    /// `(s0, sf)` of the profile.
    #[getter]
    fn s_range(&self) -> (f64, f64) {
        self.pvc.s_range()
    }
    /// Number of profile grid points.
    fn __len__(&self) -> usize {
        self.tables.s.len()
    }
    fn __repr__(&self) -> String {
        format!(
            "Pvc(sigma={}, sigma_dot={}, gamma={}, finished={})",
            self.pvc.sigma(),
            self.pvc.sigma_dot(),
            self.pvc.gamma(),
            self.pvc.finished()
        )
    }
}

/// Registers `Pvc`, `PvcOutput`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPvc>()?;
    m.add_class::<PyOutput>()?;
    Ok(())
}

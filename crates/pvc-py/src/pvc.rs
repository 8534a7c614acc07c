//! `pvc.Pvc`: the Path Velocity Controller (thesis ch. 3, eq. 3.14; listings D.5–D.7) driven
//! one control period at a time from Python, and `pvc.PvcOutput`, what a step returns.
//!
//! The object owns copies of the profile tables `s, v1, v2` and lends them to the Rust PVC
//! each step (no per-step validation or allocation). Settings are keyword arguments with the
//! defaults of `pvc_core::pvc::PvcSettings`.

use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pvc_core::profile::{Profile, ProfileError};
use pvc_core::pvc::{Pvc, PvcOutput as ROutput, PvcSettings, Reason};
use pvc_spec::check::Checker;
use pvc_spec::schema::PvcSpec;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{count, input_err, vector};
use crate::errors::{guarded, ControllerError};
use crate::solve::SolveResult;

pub fn reason_name(r: Reason) -> &'static str {
    r.as_str()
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

/// The keys of `[simulate.pvc]` from keyword arguments over `base` (only their Python types
/// are checked here; the values are checked once, by pvc-spec). Unknown keys are an error;
/// keys in `skip` are left for the caller.
pub fn pvc_spec_from(kwargs: Option<&Bound<'_, PyDict>>, base: PvcSpec, skip: &[&str]) -> PyResult<PvcSpec> {
    let mut spec = base;
    let Some(d) = kwargs else { return Ok(spec) };
    for (key, value) in d.iter() {
        let key: String = key.extract()?;
        let number = || value.extract::<f64>().map_err(|_| input_err(format!("{key}: expected a number")));
        let text = || value.extract::<String>().map_err(|_| input_err(format!("{key}: expected a string")));
        match key.as_str() {
            "preset" => spec.preset = Some(text()?),
            "h" => spec.h = Some(number()?),
            "alpha" => spec.alpha = Some(number()?),
            "k" => spec.k = Some(number()?),
            "sfeps" => spec.sfeps = Some(number()?),
            "beta1_tolerance" => spec.beta1_tolerance = Some(number()?),
            "stall_speed" => spec.stall_speed = Some(number()?),
            "accel_limit" => spec.accel_limit = Some(number()?),
            "bounds_policy" => spec.bounds_policy = Some(text()?),
            "integrator" => spec.integrator = Some(text()?),
            "interpolation" => spec.interpolation = Some(text()?),
            "beta_filter_time_constant" => {
                spec.beta_filter_time_constant = if value.is_none() { None } else { Some(number()?) }
            }
            "stall_steps" => {
                let n: i64 = value.extract().map_err(|_| input_err("stall_steps: expected an integer"))?;
                spec.stall_steps =
                    Some(u32::try_from(count("stall_steps", n, 1)?).map_err(|_| input_err("stall_steps: too large"))?);
            }
            "terminal_landing" => {
                spec.terminal_landing =
                    Some(value.extract().map_err(|_| input_err("terminal_landing: expected a bool"))?)
            }
            k if skip.contains(&k) => {}
            _ => {
                return Err(input_err(format!(
                    "unknown setting {key:?}; PVC settings are: {}",
                    SETTING_NAMES.join(", ")
                )))
            }
        }
    }
    Ok(spec)
}

/// `PvcSettings` from keyword arguments over the Rust defaults (or `preset="thesis"`), checked
/// by pvc-spec as a problem file's `[simulate.pvc]` is.
pub fn settings_from(kwargs: Option<&Bound<'_, PyDict>>, skip: &[&str]) -> PyResult<PvcSettings> {
    let spec = pvc_spec_from(kwargs, PvcSpec::default(), skip)?;
    pvc_spec::simulate::pvc_settings(&spec, "", &Checker::arguments())
        .map_err(|e| ControllerError::new_err(e.to_string()))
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

/// Why the profile tables were refused, in words (pvc-spec's message, the CLI's too).
pub fn profile_message(e: ProfileError) -> String {
    pvc_spec::simulate::profile_message(e)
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

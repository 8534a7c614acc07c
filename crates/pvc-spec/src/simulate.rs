//! `[simulate]` lowered into the closed loop's parts — PVC settings, the controller's gains,
//! the plant of the problem's model with its model errors and noise
//! ([`crate::simulate_plants`]), the kinematics for the TCP error — and the run itself
//! ([`SimSetup::run`]), so that the CLI and Python simulate the same loop.
//!
//! Defaults are the Rust library's: `PvcSettings::default()`, pvc-core's
//! `irb140::pid_gains()` (the thesis's §4.5), `Irb140Options::default().seed`.

use pvc_core::closed_loop::{ClosedLoop, LoopSettings, RunMetrics, Sink};
use pvc_core::controller::{PidGains, ThesisController};
use pvc_core::irb140::pid_gains;
use pvc_core::kinematics::Irb140;
use pvc_core::path::PathEval;
use pvc_core::plant::JointPlant;
use pvc_core::profile::{Profile, ProfileError};
use pvc_core::pvc::{BoundsPolicy, Integrator, Interpolation, Pvc, PvcSettings, MAX_DOF};

use pvc_log::NominalPoint;
use pvc_opt::trajectory::TimeLaw;
use pvc_opt::Solution;

use crate::check::{Checker, MAX_GAIN, MAX_PVC_GAIN};
use crate::constraints::{Dynamics, Inputs, Lowered};
use crate::error::SpecError;
use crate::path::JointPath;
use crate::schema::{PvcSpec, SimulateSpec};
use crate::simulate_plants::{drive, run_model, run_robot, JointPlantSetup, LoopParts, PlantSetup};
use pvc_io::limits::{MAX_SAMPLE_TIME, MIN_SAMPLE_TIME};

/// Most control periods a run may take (`t_max / h`), against runs that would never end.
pub const MAX_PERIODS: f64 = pvc_io::limits::MAX_PERIODS as f64;

/// The plant's gain factor where none is given: the exact model.
pub const DEFAULT_GAIN_FACTOR: f64 = 1.0;

/// The default time limit of a run (s): 10 × the nominal traversal time + 1 s.
pub fn default_t_max(nominal_traversal_time: f64) -> f64 {
    10.0 * nominal_traversal_time + 1.0
}

/// The thesis's PID gains (§4.5) for joint `j` (0-based), continued past joint 6 with the
/// gains of the wrist.
pub fn default_pid(j: usize) -> PidGains {
    let g = pid_gains();
    g[j.min(g.len() - 1)]
}

/// Values that replace keys of `[simulate]` (the CLI's flags), applied before validation.
#[derive(Clone, Debug, Default)]
pub struct SimOverrides {
    /// `simulate.pvc.alpha`.
    pub alpha: Option<f64>,
    /// `simulate.pvc.k`.
    pub k: Option<f64>,
    /// `simulate.pvc.h` (s).
    pub h: Option<f64>,
    /// `simulate.pvc.sfeps`.
    pub sfeps: Option<f64>,
    /// `simulate.plant.seed`.
    pub seed: Option<u64>,
    /// `simulate.t_max` (s).
    pub t_max: Option<f64>,
    /// `(joint, factor)`: the plant's gain `K` of joint `joint` (1-based) times `factor`.
    pub gain_factors: Vec<(usize, f64)>,
}

/// Where the tool error of a run comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ToolKinematics {
    /// No tool error.
    None,
    /// The IRB140's forward kinematics (6 joints).
    Irb140(Irb140),
    /// The URDF robot's tool frame.
    Urdf,
}

/// Everything a closed-loop run needs besides the path and the profile.
#[derive(Clone, Debug)]
pub struct SimSetup {
    /// The PVC's settings.
    pub pvc: PvcSettings,
    /// PID gains per joint (the thesis's controller of joint models).
    pub pid: Vec<PidGains>,
    /// Bandwidth `ω` (rad/s) of the computed-torque controllers (the other models).
    pub bandwidth: f64,
    /// The plant.
    pub plant: PlantSetup,
    /// The input bounds the PVC keeps (`τ`, or `q̈` of a kinematic-only problem) and unit.
    pub inputs: Inputs,
    /// Forward kinematics for the tool error.
    pub kinematics: ToolKinematics,
    /// Time limit (s); `None`: [`default_t_max`] of the nominal profile.
    pub t_max: Option<f64>,
    /// Simulated time after the end (s).
    pub settle_time: f64,
}

/// The nominal profile a run follows: tables over the grid and its times (s).
#[derive(Clone, Copy, Debug)]
pub struct Nominal<'a> {
    /// Grid `s_k`.
    pub s: &'a [f64],
    /// `b = ṡ²` at the nodes (1/s²).
    pub b: &'a [f64],
    /// The change of `s̈` across each interval (1/s², [`Solution::delta`]; empty: none).
    pub delta: &'a [f64],
    /// `v1 = ṡ` at the nodes (1/s).
    pub v1: &'a [f64],
    /// `v2 = s̈` at the nodes (1/s²).
    pub v2: &'a [f64],
    /// Inputs at the nodes, row-major `nodes × inputs` (input unit).
    pub tau: &'a [f64],
    /// The inputs mapped from their limits to `[−1, 1]`, as `tau`.
    pub tau_normalized: &'a [f64],
    /// Traversal time of this (possibly smoothed) profile (s).
    pub traversal_time: f64,
    /// Time-optimal `T*` (s), the reference of `T/T*`.
    pub time_optimal: f64,
}

impl<'a> Nominal<'a> {
    /// The profile of a solution.
    pub fn of(sol: &'a Solution) -> Self {
        Self {
            s: &sol.s,
            b: &sol.b,
            delta: &sol.delta,
            v1: &sol.v1,
            v2: &sol.v2,
            tau: &sol.tau,
            tau_normalized: &sol.tau_normalized,
            traversal_time: sol.traversal_time,
            time_optimal: sol.time_optimal,
        }
    }

    /// `T*` of the run's `T/T*`: the time-optimal time (the nominal one when not given).
    pub fn t_star(&self) -> f64 {
        if self.time_optimal > 0.0 {
            self.time_optimal
        } else {
            self.traversal_time
        }
    }

    /// End of the path `sf`.
    pub fn sf(&self) -> f64 {
        self.s.last().copied().unwrap_or(1.0)
    }

    /// The grid points with the nominal time at which the profile reaches them
    /// (`/profile/nominal`); empty when the tables are unusable.
    pub fn points(&self) -> Vec<NominalPoint> {
        let times =
            TimeLaw::with_delta(self.s, self.b, self.delta).map(|l| l.node_times().to_vec()).unwrap_or_default();
        let cols = self.tau.len().checked_div(self.s.len()).unwrap_or(0);
        let row = |v: &[f64], k: usize| v.get(k * cols..(k + 1) * cols).map(<[f64]>::to_vec).unwrap_or_default();
        (0..self.s.len().min(times.len()))
            .map(|k| NominalPoint {
                t: times[k],
                s: self.s[k],
                v1: self.v1[k],
                v2: self.v2[k],
                tau: row(self.tau, k),
                tau_normalized: row(self.tau_normalized, k),
            })
            .collect()
    }
}

/// Why profile tables were refused, in words.
pub fn profile_message(e: ProfileError) -> String {
    match e {
        ProfileError::TooShort => "profile tables: need at least 2 grid points".into(),
        ProfileError::LengthMismatch => "profile tables: s, v1 and v2 differ in length".into(),
        ProfileError::NonFinite(i) => format!("profile tables: non-finite value at index {i}"),
        ProfileError::NotIncreasing(i) => format!("profile tables: s not strictly increasing at index {i}"),
        ProfileError::NegativeSpeed(i) => format!("profile tables: negative v1 at index {i}"),
    }
}

/// Why [`crate::Spec::simulate`] could not run.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// `[simulate]` or the model is not admissible.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// The loop could not be built.
    #[error(transparent)]
    Setup(#[from] SetupError),
}

/// Why a run could not start.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("simulation setup: {0}")]
pub struct SetupError(pub String);

fn apply(spec: &SimulateSpec, o: &SimOverrides) -> SimulateSpec {
    let mut s = spec.clone();
    let pvc = &mut s.pvc;
    pvc.alpha = o.alpha.or(pvc.alpha);
    pvc.k = o.k.or(pvc.k);
    pvc.h = o.h.or(pvc.h);
    pvc.sfeps = o.sfeps.or(pvc.sfeps);
    s.plant.seed = o.seed.or(s.plant.seed);
    s.t_max = o.t_max.or(s.t_max);
    s
}

/// Lowers `[simulate]` (with `overrides`) for a path of `n` joints and the problem's lowered
/// constraints (its dynamics model, input and acceleration limits).
pub fn setup(
    spec: &SimulateSpec,
    overrides: &SimOverrides,
    lowered: &Lowered,
    n: usize,
    ck: &Checker<'_>,
) -> Result<SimSetup, SpecError> {
    let spec = apply(spec, overrides);
    if n > MAX_DOF {
        return Err(ck.error("path", format!("has {n} joints; the PVC simulates at most {MAX_DOF}")));
    }
    let (plant, inputs) = crate::simulate_plants::plant(&spec, overrides, lowered, n, ck)?;
    let bandwidth = crate::simulate_plants::bandwidth(&spec, &plant, ck)?;
    let c = &spec.controller;
    let kp = ck.per_joint("simulate.controller.kp", c.kp.as_deref(), n, |j| default_pid(j).kp)?;
    let ki = ck.per_joint("simulate.controller.ki", c.ki.as_deref(), n, |j| default_pid(j).ki)?;
    let kv = ck.per_joint("simulate.controller.kv", c.kv.as_deref(), n, |j| default_pid(j).kv)?;
    for (key, v) in [("kp", &kp), ("ki", &ki), ("kv", &kv)] {
        ck.each(&format!("simulate.controller.{key}"), v, |x| (0.0..=MAX_GAIN).contains(&x), "in [0, 1e9]")?;
    }
    let pid = (0..n).map(|j| PidGains { kp: kp[j], ki: ki[j], kv: kv[j] }).collect();
    let kinematics = kinematics(&spec, &plant, n, ck)?;
    ck.optional("simulate.t_max", spec.t_max, |x| x > 0.0, "> 0 s")?;
    ck.optional("simulate.settle_time", spec.settle_time, |x| x >= 0.0, "≥ 0 s")?;
    let pvc = pvc_settings(&spec.pvc, "simulate.pvc.", ck)?;
    if let Some(t) = spec.t_max {
        ck.periods("simulate.t_max", t, pvc.h, false)?;
    }
    Ok(SimSetup {
        pvc,
        pid,
        bandwidth,
        plant,
        inputs,
        kinematics,
        t_max: spec.t_max,
        settle_time: spec.settle_time.unwrap_or(LoopSettings::default().settle_time),
    })
}

/// `K`, `T` of the model when it has the joint-model form: joint models, or a diagonal linear
/// model with positive entries (`K = 1/d`, `T = m/d`).
pub fn joint_parameters(d: &Dynamics) -> Option<(Vec<f64>, Vec<f64>)> {
    match d {
        Dynamics::JointModels { gain, time_constant } => Some((gain.clone(), time_constant.clone())),
        Dynamics::Linear { mass, damping } => {
            let n = (mass.len() as f64).sqrt() as usize;
            let diagonal = (0..n * n).all(|i| i % (n + 1) == 0 || (mass[i] == 0.0 && damping[i] == 0.0));
            let diag = |m: &[f64], i: usize| m[i * (n + 1)];
            if !diagonal || (0..n).any(|i| diag(mass, i) <= 0.0 || diag(damping, i) <= 0.0) {
                return None;
            }
            let k = (0..n).map(|i| 1.0 / diag(damping, i)).collect();
            let t = (0..n).map(|i| diag(mass, i) / diag(damping, i)).collect();
            Some((k, t))
        }
        Dynamics::Robot { .. } => None,
    }
}

fn kinematics(
    spec: &SimulateSpec,
    plant: &PlantSetup,
    n: usize,
    ck: &Checker<'_>,
) -> Result<ToolKinematics, SpecError> {
    if let Some(tool) = &spec.tool {
        ck.finite("simulate.tool", tool)?;
    }
    if let PlantSetup::Robot { .. } = plant {
        return match spec.kinematics.as_deref() {
            None | Some("urdf") => match spec.tool {
                None => Ok(ToolKinematics::Urdf),
                Some(_) => {
                    Err(ck.error("simulate.tool", "a URDF robot's tool is its tool frame ([robot] in the problem)"))
                }
            },
            Some("none") => Ok(ToolKinematics::None),
            Some(other) => Err(ck.unknown_name("simulate.kinematics", other, &["urdf", "none"])),
        };
    }
    let irb140 = Irb140 { tool: spec.tool.unwrap_or(Irb140::default().tool) };
    match spec.kinematics.as_deref() {
        None if n == 6 => Ok(ToolKinematics::Irb140(irb140)),
        None | Some("none") => Ok(ToolKinematics::None),
        Some("irb140") if n == 6 => Ok(ToolKinematics::Irb140(irb140)),
        Some("irb140") => Err(ck.error("simulate.kinematics", format!("irb140 needs 6 joints, the path has {n}"))),
        Some("urdf") => Err(ck.error("simulate.kinematics", "urdf needs a URDF robot in the problem")),
        Some(other) => Err(ck.unknown_name("simulate.kinematics", other, &["irb140", "none"])),
    }
}

/// `[simulate.pvc]` over its preset (`PvcSettings::default()` unless `thesis`), checked by
/// `PvcSettings::validate`. Keys are named `prefix` + key (`simulate.pvc.` in a file).
pub fn pvc_settings(spec: &PvcSpec, prefix: &str, ck: &Checker<'_>) -> Result<PvcSettings, SpecError> {
    let key = |k: &str| format!("{prefix}{k}");
    let mut s = match spec.preset.as_deref() {
        None | Some("default") => PvcSettings::default(),
        Some("thesis") => PvcSettings::thesis(0.0, 0.0),
        Some(other) => return Err(ck.unknown_name(&key("preset"), other, &["default", "thesis"])),
    };
    let number = |k: &str, x: Option<f64>, ok: fn(f64) -> bool, what: &str, field: &mut f64| {
        if let Some(x) = x {
            ck.scalar(&key(k), x, ok, what)?;
            *field = x;
        }
        Ok::<(), SpecError>(())
    };
    number("h", spec.h, |x| (MIN_SAMPLE_TIME..=MAX_SAMPLE_TIME).contains(&x), "in [1e-6, 0.1] s", &mut s.h)?;
    number("alpha", spec.alpha, |x| (0.0..=MAX_PVC_GAIN).contains(&x), "in [0, 1e6]", &mut s.alpha)?;
    number("k", spec.k, |x| (0.0..=MAX_PVC_GAIN).contains(&x), "in [0, 1e6]", &mut s.k)?;
    number("sfeps", spec.sfeps, |x| x >= 0.0, "≥ 0", &mut s.sfeps)?;
    number("beta1_tolerance", spec.beta1_tolerance, |x| x >= 0.0, "≥ 0", &mut s.beta1_tolerance)?;
    number("stall_speed", spec.stall_speed, |x| x >= 0.0, "≥ 0 1/s", &mut s.stall_speed)?;
    number("accel_limit", spec.accel_limit, |x| x > 0.0, "> 0 1/s²", &mut s.accel_limit)?;
    if let Some(name) = &spec.bounds_policy {
        s.bounds_policy = ck.name::<BoundsPolicy>(&key("bounds_policy"), name, BoundsPolicy::NAMES)?;
    }
    if let Some(name) = &spec.integrator {
        s.integrator = ck.name::<Integrator>(&key("integrator"), name, Integrator::NAMES)?;
    }
    if let Some(name) = &spec.interpolation {
        s.interpolation = ck.name::<Interpolation>(&key("interpolation"), name, Interpolation::NAMES)?;
    }
    if let Some(t) = spec.beta_filter_time_constant {
        ck.scalar(&key("beta_filter_time_constant"), t, |x| x > 0.0, "> 0 s")?;
        s.beta_filter_time_constant = Some(t);
    }
    if let Some(n) = spec.stall_steps {
        ck.count(&key("stall_steps"), n as usize, 1, u32::MAX as usize)?;
        s.stall_steps = n;
    }
    if let Some(b) = spec.terminal_landing {
        s.terminal_landing = b;
    }
    s.validate().map_err(|e| ck.error(prefix.trim_end_matches('.'), e.to_string()))?;
    Ok(s)
}

impl SimSetup {
    /// The `pvc` metadata of a run log of `spec` with this setup: the inputs' unit is the
    /// plant's (`rad/s²` for the double integrators of a kinematic-only problem).
    pub fn run_info(&self, spec: &crate::Spec, command: &str) -> pvc_log::RunInfo {
        pvc_log::RunInfo { input_unit: self.inputs.unit.clone(), ..spec.run_info(command) }
    }

    /// The time limit of a run on `nominal` (s).
    pub fn time_limit(&self, nominal: &Nominal<'_>) -> f64 {
        self.t_max.unwrap_or_else(|| default_t_max(nominal.traversal_time))
    }

    /// Runs the closed loop PVC → controller → plant of the model (see
    /// [`crate::simulate_plants`]) from rest at `f(s0)`, each period handed to `sink`;
    /// `progress(σ)` after each period, which returns `false` to stop the run there (an
    /// interruption). Returns the run's metrics (of what ran).
    pub fn run<S: Sink>(
        &self,
        path: &JointPath,
        nominal: &Nominal<'_>,
        sink: &mut S,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<RunMetrics, SetupError> {
        let t_max = self.time_limit(nominal);
        if t_max / self.pvc.h > MAX_PERIODS {
            return Err(SetupError(format!("t_max = {t_max} s is more than {MAX_PERIODS:e} periods of h")));
        }
        let profile = Profile::new(nominal.s, nominal.v1, nominal.v2).map_err(|e| SetupError(profile_message(e)))?;
        let settings = LoopSettings {
            t_max,
            settle_time: self.settle_time,
            t_star: Some(nominal.t_star()),
            ..LoopSettings::default()
        };
        let irb140 = match self.kinematics {
            ToolKinematics::Irb140(k) => Some(k),
            _ => None,
        };
        let parts =
            LoopParts { path, profile, pvc: self.pvc, inputs: &self.inputs, bandwidth: self.bandwidth, settings };
        match &self.plant {
            PlantSetup::JointModels(p) => self.run_joint_models(p, path, profile, irb140, settings, sink, progress),
            PlantSetup::Robot { .. } => {
                run_robot(&self.plant, parts, self.kinematics == ToolKinematics::Urdf, sink, progress)
            }
            other => run_model(other, parts, irb140, sink, progress),
        }
    }

    /// The thesis's loop: PVC → thesis controller → joint models.
    #[allow(clippy::too_many_arguments)]
    fn run_joint_models<S: Sink>(
        &self,
        p: &JointPlantSetup,
        path: &JointPath,
        profile: Profile<'_>,
        kinematics: Option<Irb140>,
        settings: LoopSettings,
        sink: &mut S,
        progress: &mut dyn FnMut(f64) -> bool,
    ) -> Result<RunMetrics, SetupError> {
        let err = |e: &dyn std::fmt::Display| SetupError(e.to_string());
        let n = path.dof();
        let (s0, _) = profile.s_range();
        let (mut q0, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        path.eval(s0, &mut q0, &mut dq, &mut ddq);
        let inputs = &self.inputs;
        let controller = ThesisController::new(&p.gain, &p.time_constant, &self.pid).map_err(|e| err(&e))?;
        let mut plant = JointPlant::new(&p.gain, &p.time_constant, &q0)
            .and_then(|pl| pl.with_gain_factors(&p.gain_factor))
            .and_then(|pl| pl.with_input_limits(&inputs.min, &inputs.max))
            .map_err(|e| err(&e))?;
        if let Some((nq, nqd, seed)) = &p.noise {
            plant = plant.with_noise(nq, nqd, *seed).map_err(|e| err(&e))?;
        }
        let pvc = Pvc::new(self.pvc, profile.s_range()).map_err(|e| err(&e))?;
        let cl = ClosedLoop::new(pvc, profile, path, controller, plant, kinematics, &inputs.min, &inputs.max, settings)
            .map_err(|e| err(&e))?;
        Ok(drive(cl, sink, progress))
    }
}

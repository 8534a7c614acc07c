//! The driver-facing object: a plan, a PVC and a controller behind one call per control
//! period — measured state in, setpoint out ([`Follower::step`]).
//!
//! What a cell operator does maps to four calls: [`set_speed_override`](Follower::set_speed_override)
//! (`0 ≤ κ ≤ 1`, reached at [`PvcSettings::override_rate`]), [`pause`](Follower::pause) and
//! [`resume`](Follower::resume) (brake along the path to rest within the bounds, restart from
//! rest), and [`start_at`](Follower::start_at) (take over a path already moving). The path
//! is never left: every setpoint is `f(σ)` with `σ̇, σ̈` the PVC's, so `q̇_ref = f'(σ) σ̇` and
//! `q̈_ref = f'(σ) σ̈ + f''(σ) σ̇²` are consistent with `q_ref` by construction.
//!
//! **Fault stop** (issue 11 §6): a measurement with the wrong length, a NaN or `±∞`, an age
//! beyond [`FollowerSettings::max_measurement_age`] (stale), a position step beyond
//! [`FollowerSettings::max_position_step`] (a jump) or a position farther than
//! [`FollowerSettings::max_tracking_error`] from the reference (e.g. frozen) latches the PVC's fault stop
//! ([`Reason::FaultStop`]): the speed scale ramps to 0, `σ̈ ≤ 0`, and the bounds come from the
//! plan's model alone (feed-forward `β`, no measurement in it), the limits the follower still
//! trusts. The controller's feedback is skipped while measurements are bad; the input
//! reported is the model's feed-forward. Only [`resume`](Follower::resume) restarts.
//!
//! Per period, in this order (the closed loop's, `closed_loop` module docs): path at `σ_k` →
//! check the measurement → controller `β` (or the model's in a fault) → PVC step →
//! input `τ = β1 σ̈ + β2` → controller update. Allocation-free, deterministic, `no_std`.

// Joint-indexed loops over several parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use crate::controller::{Controller, PathPoint};
use crate::path::PathEval;
use crate::plan::{PlanModel, PlanView};
use crate::pvc::{Pvc, PvcError, PvcOutput, PvcSettings, Reason};
use crate::MAX_DOF;

/// Settings of a [`Follower`]: the PVC's and the measurement checks'.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FollowerSettings {
    /// The PVC's settings (sample time `h`, gains, override rate, …).
    pub pvc: PvcSettings,
    /// A measurement older than this (s, finite, `≥ 0`) is stale. Default 0.012 s (three
    /// periods of 4 ms).
    pub max_measurement_age: f64,
    /// A measured joint position that moved by more than this (rad, `> 0`) since the last
    /// good measurement is a jump. Default 0.1 rad (25 rad/s at 4 ms: beyond any arm joint).
    pub max_position_step: f64,
    /// A measured joint position farther than this (rad, `> 0`) from the reference `f(σ)` of
    /// the period is refused: it catches a frozen measurement that still arrives on time.
    /// Default 0.1 rad.
    pub max_tracking_error: f64,
}

impl Default for FollowerSettings {
    fn default() -> Self {
        Self {
            pvc: PvcSettings::default(),
            max_measurement_age: 0.012,
            max_position_step: 0.1,
            max_tracking_error: 0.1,
        }
    }
}

/// One period's measurement: joint positions (rad), velocities (rad/s), and its age (s, the
/// time since the robot sampled it; 0 for a packet of this period).
#[derive(Clone, Copy, Debug)]
pub struct Measurement<'m> {
    /// Joint positions (rad), `n` entries.
    pub q: &'m [f64],
    /// Joint velocities (rad/s), `n` entries.
    pub qd: &'m [f64],
    /// Age (s).
    pub age: f64,
}

/// Why a measurement was refused (it latches a fault stop). Joints from 0 here; print them
/// with [`MeasurementIssue`]'s `Display` as `q1…qn`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MeasurementIssue {
    /// `q` or `qd` does not have `n` entries.
    Length,
    /// A NaN or infinite position or velocity at this joint.
    NonFinite {
        /// Joint, from 0.
        joint: usize,
    },
    /// Older than [`FollowerSettings::max_measurement_age`] (or a NaN or negative age).
    Stale {
        /// The age (s).
        age: f64,
    },
    /// A position step beyond [`FollowerSettings::max_position_step`] at this joint.
    Jump {
        /// Joint, from 0.
        joint: usize,
    },
    /// Farther than [`FollowerSettings::max_tracking_error`] from the reference at this joint
    /// (e.g. a frozen measurement).
    TrackingError {
        /// Joint, from 0.
        joint: usize,
    },
}

impl core::fmt::Display for MeasurementIssue {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::Length => f.write_str("measurement has the wrong number of joints"),
            Self::NonFinite { joint } => write!(f, "measurement of q{} is not finite", joint + 1),
            Self::Stale { age } => write!(f, "measurement is stale ({age:e} s old)"),
            Self::Jump { joint } => write!(f, "measurement of q{} jumped", joint + 1),
            Self::TrackingError { joint } => write!(f, "measurement of q{} is too far from the reference", joint + 1),
        }
    }
}

/// What the follower is doing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FollowerState {
    /// Following the path at the speed override.
    Running,
    /// Paused, braking to rest.
    Pausing,
    /// Paused at rest.
    Paused,
    /// In a fault stop, braking to rest.
    FaultStopping,
    /// In a fault stop, at rest; [`Follower::resume`] restarts.
    FaultStopped,
    /// At the end of the path.
    Finished,
}

impl FollowerState {
    /// A stable snake_case name for logs.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Running => "running",
            Self::Pausing => "pausing",
            Self::Paused => "paused",
            Self::FaultStopping => "fault_stopping",
            Self::FaultStopped => "fault_stopped",
            Self::Finished => "finished",
        }
    }
}

/// One period's output. Joint arrays hold `dof` valid entries.
#[derive(Clone, Copy, Debug)]
pub struct Setpoint {
    /// Number of joints.
    pub dof: usize,
    /// `q_ref = f(σ_k)` (rad).
    pub q_ref: [f64; MAX_DOF],
    /// `q̇_ref = f'(σ_k) σ̇_k` (rad/s).
    pub qd_ref: [f64; MAX_DOF],
    /// `q̈_ref = f'(σ_k) σ̈_k + f''(σ_k) σ̇_k²` (rad/s²).
    pub qdd_ref: [f64; MAX_DOF],
    /// The controller's input `τ = β1 σ̈ + β2` (the plan model's feed-forward with the
    /// default controller or in a fault stop; rad/s for joint models, rad/s² for joint
    /// acceleration).
    pub input: [f64; MAX_DOF],
    /// The PVC's output (σ, σ̇, σ̈, γ, bounds, reason) for this period.
    pub pvc: PvcOutput,
    /// Progress `(σ − s0)/(sf − s0)` at the start of the period, in `[0, 1]`.
    pub progress: f64,
    /// The speed scale `κ` in effect at the end of the period.
    pub speed_scale: f64,
    /// What the follower is doing after this period.
    pub state: FollowerState,
    /// Why the measurement was refused, if it was.
    pub issue: Option<MeasurementIssue>,
}

impl Setpoint {
    /// The PVC's reason for this period.
    pub fn reason(&self) -> Reason {
        self.pvc.reason
    }
}

/// The plan model as a β-form controller without feedback: `β` from the reference alone,
/// the input its feed-forward. Joint models `τ = K⁻¹(T q̈_ref + q̇_ref)`: `β1 = T f'/K`,
/// `β2 = (T f'' σ̇² + f' σ̇)/K`; joint acceleration `τ = q̈_ref`: `β1 = f'`, `β2 = f'' σ̇²`.
#[derive(Clone, Copy, Debug)]
pub struct ModelController {
    n: usize,
    /// `K` (1 for joint acceleration).
    gain: [f64; MAX_DOF],
    /// `T` (1 for joint acceleration; then `1/K` multiplies nothing of `q̇`).
    time_constant: [f64; MAX_DOF],
    /// Whether `q̇_ref` enters the input (joint models).
    velocity_term: bool,
}

impl ModelController {
    /// The controller of a plan's model.
    pub fn new(model: &PlanModel<'_>) -> Self {
        let mut c = Self { n: 0, gain: [1.0; MAX_DOF], time_constant: [1.0; MAX_DOF], velocity_term: false };
        match *model {
            PlanModel::JointModels { k, t, .. } => {
                c.n = k.len().min(MAX_DOF);
                c.gain[..c.n].copy_from_slice(&k[..c.n]);
                c.time_constant[..c.n].copy_from_slice(&t[..c.n]);
                c.velocity_term = true;
            }
            PlanModel::JointAcceleration { qdd_min, .. } => c.n = qdd_min.len().min(MAX_DOF),
        }
        c
    }
}

impl Controller for ModelController {
    fn dof(&self) -> usize {
        self.n
    }

    fn beta(&mut self, r: &PathPoint, _q: &[f64], _qd: &[f64], beta1: &mut [f64], beta2: &mut [f64]) {
        let sd = r.sigma_dot;
        for j in 0..self.n.min(beta1.len()).min(beta2.len()) {
            let (k, t) = (self.gain[j], self.time_constant[j]);
            let velocity = if self.velocity_term { r.df[j] * sd } else { 0.0 };
            beta1[j] = t * r.df[j] / k;
            beta2[j] = (t * r.ddf[j] * sd * sd + velocity) / k;
        }
    }
}

/// Why a [`Follower`] could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FollowerError {
    /// The PVC refused its settings or the plan's range.
    Pvc(PvcError),
    /// The controller's joint count differs from the plan's.
    Dof {
        /// The plan's.
        plan: usize,
        /// The controller's.
        controller: usize,
    },
    /// A measurement check setting out of range.
    Setting {
        /// Field name in [`FollowerSettings`].
        name: &'static str,
        /// The value.
        value: f64,
    },
}

impl core::fmt::Display for FollowerError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::Pvc(e) => write!(f, "follower: {e}"),
            Self::Dof { plan, controller } => {
                write!(f, "follower: the plan has {plan} joints, the controller {controller}")
            }
            Self::Setting { name, value } => write!(f, "follower setting `{name}` = {value}: out of range"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for FollowerError {}

/// A plan being followed. See the module docs.
#[derive(Clone, Debug)]
pub struct Follower<'p, C: Controller = ModelController> {
    view: PlanView<'p>,
    settings: FollowerSettings,
    pvc: Pvc,
    controller: C,
    model: ModelController,
    n: usize,
    tau_min: [f64; MAX_DOF],
    tau_max: [f64; MAX_DOF],
    path_hint: usize,
    last_q: Option<[f64; MAX_DOF]>,
    override_kappa: f64,
    paused: bool,
}

impl<'p> Follower<'p, ModelController> {
    /// A follower that sends the plan model's feed-forward (no feedback of its own: the
    /// robot's servo closes the loop), at rest at the start of the path.
    pub fn new(view: PlanView<'p>, settings: FollowerSettings) -> Result<Self, FollowerError> {
        let controller = ModelController::new(&view.model);
        Self::with_controller(view, settings, controller)
    }
}

impl<'p, C: Controller> Follower<'p, C> {
    /// A follower whose PVC bounds and input come from `controller` (e.g. the thesis's
    /// feed-forward + PID), falling back to the plan's model in a fault stop.
    pub fn with_controller(
        view: PlanView<'p>,
        settings: FollowerSettings,
        controller: C,
    ) -> Result<Self, FollowerError> {
        let n = view.path.dof();
        if controller.dof() != n {
            return Err(FollowerError::Dof { plan: n, controller: controller.dof() });
        }
        let (age, step) = (settings.max_measurement_age, settings.max_position_step);
        if !(age.is_finite() && age >= 0.0) {
            return Err(FollowerError::Setting { name: "max_measurement_age", value: age });
        }
        for (name, value) in [("max_position_step", step), ("max_tracking_error", settings.max_tracking_error)] {
            if value.is_nan() || value <= 0.0 {
                return Err(FollowerError::Setting { name, value });
            }
        }
        let pvc = Pvc::for_profile(settings.pvc, &view.profile).map_err(FollowerError::Pvc)?;
        let (lo, hi) = view.model.input_limits();
        let (mut tau_min, mut tau_max) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        tau_min[..n].copy_from_slice(&lo[..n]);
        tau_max[..n].copy_from_slice(&hi[..n]);
        Ok(Self {
            view,
            settings,
            pvc,
            controller,
            model: ModelController::new(&view.model),
            n,
            tau_min,
            tau_max,
            path_hint: 0,
            last_q: None,
            override_kappa: 1.0,
            paused: false,
        })
    }

    /// The PVC (its state `σ, σ̇, γ, κ`).
    pub fn pvc(&self) -> &Pvc {
        &self.pvc
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The plan being followed.
    pub fn plan(&self) -> &PlanView<'p> {
        &self.view
    }

    /// Sets the speed override `κ ∈ [0, 1]` (clamped, NaN → 0), reached smoothly at
    /// [`PvcSettings::override_rate`]; held while paused.
    pub fn set_speed_override(&mut self, kappa: f64) {
        self.override_kappa = if kappa.is_nan() { 0.0 } else { kappa.clamp(0.0, 1.0) };
        if !self.paused {
            self.pvc.set_speed_override(self.override_kappa);
        }
    }

    /// Brakes along the path to rest (the speed scale ramps to 0 within the bounds).
    pub fn pause(&mut self) {
        self.paused = true;
        self.pvc.set_speed_override(0.0);
    }

    /// Ends a pause or a fault stop: back to the speed override from where the path is. A
    /// measurement that is still bad latches the fault stop again.
    pub fn resume(&mut self) {
        self.paused = false;
        self.last_q = None;
        self.pvc.clear_fault();
        self.pvc.set_speed_override(self.override_kappa);
    }

    /// Takes over the path at `σ` (clamped to the path) moving at `σ̇ ≥ 0` (1/s): the speed
    /// scale starts at `σ̇ / v1(σ)` (at most just below 1, so that a speed above the profile is
    /// braked to it within the bounds) and ramps to the override.
    pub fn start_at(&mut self, sigma: f64, sigma_dot: f64) {
        self.pvc.set_state(sigma, sigma_dot, 1.0);
        let (s, sd) = (self.pvc.sigma(), self.pvc.sigma_dot());
        let mut cursor = crate::profile::ProfileCursor::default();
        let v1 = self.view.profile.lookup(&mut cursor, s).0;
        let scale = if sd == 0.0 {
            0.0
        } else if v1 > sd {
            sd / v1
        } else {
            1.0 - f64::EPSILON
        };
        self.pvc.set_speed_scale(scale);
        self.last_q = None;
    }

    /// One control period: checks `measured`, advances the PVC by `h` and returns the
    /// setpoint for this period (module docs for the order).
    pub fn step(&mut self, measured: &Measurement<'_>) -> Setpoint {
        let n = self.n;
        let mut r = PathPoint::zero(n);
        r.sigma = self.pvc.sigma();
        r.sigma_dot = self.pvc.sigma_dot();
        self.path_hint =
            self.view.path.eval_from(self.path_hint, r.sigma, &mut r.f[..n], &mut r.df[..n], &mut r.ddf[..n]);
        let issue = self.check(measured, &r.f[..n]);
        if issue.is_some() {
            self.pvc.fault_stop();
        }
        let (mut beta1, mut beta2, mut input) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
        let (q, qd) = if issue.is_none() { (measured.q, measured.qd) } else { (&[][..], &[][..]) };
        if issue.is_none() {
            self.controller.beta(&r, q, qd, &mut beta1[..n], &mut beta2[..n]);
        } else {
            self.model.beta(&r, q, qd, &mut beta1[..n], &mut beta2[..n]);
        }
        let (lo, hi) = (&self.tau_min[..n], &self.tau_max[..n]);
        let out = self.pvc.step(&self.view.profile, &beta1[..n], &beta2[..n], lo, hi);
        if issue.is_none() {
            self.controller.input(out.sigma_ddot, &beta1[..n], &beta2[..n], &mut input[..n]);
            self.controller.update(&r, q, qd, self.settings.pvc.h);
        } else {
            self.model.input(out.sigma_ddot, &beta1[..n], &beta2[..n], &mut input[..n]);
        }
        self.setpoint(&r, out, input, issue)
    }

    fn setpoint(
        &self,
        r: &PathPoint,
        out: PvcOutput,
        input: [f64; MAX_DOF],
        issue: Option<MeasurementIssue>,
    ) -> Setpoint {
        let n = self.n;
        let (mut q_ref, mut qd_ref, mut qdd_ref) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
        for j in 0..n {
            q_ref[j] = r.q_ref(j);
            qd_ref[j] = r.qd_ref(j);
            qdd_ref[j] = r.qdd_ref(j, out.sigma_ddot);
        }
        let (s0, sf) = self.pvc.s_range();
        Setpoint {
            dof: n,
            q_ref,
            qd_ref,
            qdd_ref,
            input,
            pvc: out,
            progress: ((out.sigma - s0) / (sf - s0)).clamp(0.0, 1.0),
            speed_scale: self.pvc.speed_scale(),
            state: self.state(),
            issue,
        }
    }

    /// What the follower is doing now.
    pub fn state(&self) -> FollowerState {
        let at_rest = self.pvc.sigma_dot() == 0.0 && self.pvc.speed_scale() == 0.0;
        match (self.pvc.finished(), self.pvc.faulted(), self.paused) {
            (true, _, _) => FollowerState::Finished,
            (_, true, _) if at_rest => FollowerState::FaultStopped,
            (_, true, _) => FollowerState::FaultStopping,
            (_, _, true) if at_rest => FollowerState::Paused,
            (_, _, true) => FollowerState::Pausing,
            _ => FollowerState::Running,
        }
    }

    /// The measurement checks of the module docs against the last good measurement and the
    /// reference `q_ref`; remembers a good measurement's positions.
    fn check(&mut self, m: &Measurement<'_>, q_ref: &[f64]) -> Option<MeasurementIssue> {
        let n = self.n;
        if m.q.len() != n || m.qd.len() != n {
            return Some(MeasurementIssue::Length);
        }
        if let Some(joint) = (0..n).find(|&j| !(m.q[j].is_finite() && m.qd[j].is_finite())) {
            return Some(MeasurementIssue::NonFinite { joint });
        }
        if !(m.age >= 0.0 && m.age <= self.settings.max_measurement_age) {
            return Some(MeasurementIssue::Stale { age: m.age });
        }
        if let Some(last) = self.last_q.as_ref() {
            let step = self.settings.max_position_step;
            if let Some(joint) = (0..n).find(|&j| libm::fabs(m.q[j] - last[j]) > step) {
                return Some(MeasurementIssue::Jump { joint });
            }
        }
        let far = self.settings.max_tracking_error;
        if let Some(joint) = (0..n).find(|&j| libm::fabs(m.q[j] - q_ref[j]) > far) {
            return Some(MeasurementIssue::TrackingError { joint });
        }
        let mut last = [0.0; MAX_DOF];
        last[..n].copy_from_slice(m.q);
        self.last_q = Some(last);
        None
    }
}

//! The deterministic fixed-step closed loop `PVC → controller → plant` (thesis fig. 3.3).
//!
//! One period `k` (time `t_k = k h`), in this order:
//!
//! 1. the plant is measured: `q_k, q̇_k` (with its noise, if any);
//! 2. the path is evaluated at the PVC's `σ_k`: `f, f', f''` ([`PathPoint`]);
//! 3. the controller writes `β1, β2` from `(σ_k, σ̇_k, q_k, q̇_k)`;
//! 4. the PVC bounds and saturates `σ̈_k` and advances `σ, σ̇, γ` by `h`;
//! 5. the controller turns `σ̈_k` into the input `τ_k = β1 σ̈_k + β2`;
//! 6. the plant applies `τ_k` (zero-order hold, its own saturation) over `[t_k, t_k + h]`;
//! 7. the controller updates its integrators with the period's error;
//! 8. the step's [`StepRecord`] goes to the caller's [`Sink`].
//!
//! The loop runs until the PVC has stopped at `σ = sf` (then optionally for a settling time
//! with the reference held at `f(sf)`), a time limit, or a reported stall. It allocates nothing and reads no
//! clock: the same inputs give the same bits. [`RunMetrics`] summarises a run.
//!
//! Not here: files, plots, logs — a [`Sink`] in `pvc-cli`/`pvc-log` writes those.

// Joint-indexed loops over several parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use crate::controller::{Controller, PathPoint};
use crate::kinematics::ForwardKinematics;
use crate::path::{CubicSplineRef, PathEval};
use crate::plant::Plant;
use crate::profile::Profile;
use crate::pvc::{Pvc, PvcOutput, Reason, MAX_DOF};

/// A path the loop can evaluate at a moving `σ` with a remembered hint (a segment index).
///
/// [`CubicSplineRef`] uses its amortised O(1) `eval_from`; any other [`PathEval`] gets the
/// plain lookup with `impl HintedPath for MyPath {}`.
pub trait HintedPath: PathEval {
    /// Like [`PathEval::eval`], reading and updating `hint`.
    fn eval_hinted(&self, hint: &mut usize, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let _ = hint;
        self.eval(s, q, dq, ddq);
    }
}

impl HintedPath for CubicSplineRef<'_> {
    fn eval_hinted(&self, hint: &mut usize, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        *hint = self.eval_from(*hint, s, q, dq, ddq);
    }
}

/// Everything that happened in one control period (see the module docs for the timing):
/// states and reference at `t`, the PVC's output for the period, the input applied over
/// `[t, t + h]`. Joint arrays hold [`dof`](Self::dof) valid entries.
#[derive(Clone, Copy, Debug)]
pub struct StepRecord {
    /// Period index `k`, from 0.
    pub k: u64,
    /// Time `t_k = k h` (s).
    pub t: f64,
    /// `σ_k` (the reference below is `f(σ_k)`).
    pub sigma: f64,
    /// `σ̇_k` (1/s).
    pub sigma_dot: f64,
    /// The PVC's output of this period (its `σ̈`, `γ`, `u`, bounds, `limits_active`, reason).
    pub pvc: PvcOutput,
    /// Number of joints.
    pub dof: usize,
    /// `q_ref = f(σ_k)` (rad).
    pub q_ref: [f64; MAX_DOF],
    /// `q̇_ref = f'(σ_k) σ̇_k` (rad/s).
    pub qd_ref: [f64; MAX_DOF],
    /// True joint angles at `t_k` (rad).
    pub q: [f64; MAX_DOF],
    /// True joint velocities at `t_k` (rad/s).
    pub qd: [f64; MAX_DOF],
    /// Measured joint angles the controller used (rad).
    pub q_meas: [f64; MAX_DOF],
    /// `β1` (input unit · s²).
    pub beta1: [f64; MAX_DOF],
    /// `β2` (input unit).
    pub beta2: [f64; MAX_DOF],
    /// The controller's input `τ_k = β1 σ̈_k + β2` (before the plant's saturation).
    pub tau: [f64; MAX_DOF],
    /// `max_j |q_ref,j − q_j|` (rad).
    pub joint_error: f64,
    /// TCP position error `p(q) − p(q_ref)` (mm, base frame), when kinematics are given.
    pub tcp_error_mm: Option<[f64; 3]>,
    /// True once the PVC has stopped at `sf` (the settling phase, if any).
    pub settling: bool,
}

/// Receives each period's record; implement it to log, plot or check a run.
pub trait Sink {
    /// Called once per period, in order.
    fn record(&mut self, record: &StepRecord);
}

/// A sink that drops every record (metrics only).
#[derive(Clone, Copy, Debug, Default)]
pub struct NullSink;

impl Sink for NullSink {
    fn record(&mut self, _record: &StepRecord) {}
}

impl<F: FnMut(&StepRecord)> Sink for F {
    fn record(&mut self, record: &StepRecord) {
        self(record)
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The PVC stopped at `σ = sf` (and the settling time, if any, has passed).
    ReachedEnd,
    /// The time limit came first: the robot was too slow.
    TimeLimit,
    /// The PVC reported [`Reason::Stalled`] short of `sf` (at rest, the command not
    /// accelerating) and [`LoopSettings::stop_on_stall`] is set: in a deterministic
    /// simulation nothing would change any more.
    Stalled,
}

/// Settings of a run that are not the PVC's, controller's or plant's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopSettings {
    /// Give up at this time (s). Default 60 s.
    pub t_max: f64,
    /// Keep simulating this long (s) after the PVC stopped at `sf`, with the reference held at
    /// `f(sf)`, to see the end-of-path behaviour. Default 0.
    pub settle_time: f64,
    /// The optimal traversal time `T*` (s) for [`RunMetrics::time_ratio`], if known.
    pub t_star: Option<f64>,
    /// End the run as soon as the PVC reports a stall ([`Outcome::Stalled`]). Default true.
    pub stop_on_stall: bool,
}

impl Default for LoopSettings {
    fn default() -> Self {
        Self { t_max: 60.0, settle_time: 0.0, t_star: None, stop_on_stall: true }
    }
}

/// Why a [`ClosedLoop`] could not be set up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoopError {
    /// Controller, plant, path and limits disagree on the number of joints (or it is 0 or
    /// more than [`MAX_DOF`]): what was expected and what was found.
    Dimension { expected: usize, got: usize },
    /// An input limit pair is NaN or has `min > max`, at this joint.
    InputLimits { joint: usize },
    /// A loop setting is not finite and non-negative (`t_max > 0`), or `T*` is not > 0.
    Settings,
}

impl core::fmt::Display for LoopError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::Dimension { expected, got } => {
                write!(f, "closed loop: expected {expected} joints (1..={MAX_DOF}) everywhere, got {got}")
            }
            Self::InputLimits { joint } => write!(f, "closed loop: input limits of joint {joint} need min <= max"),
            Self::Settings => write!(f, "closed loop: t_max must be > 0 s, settle_time >= 0 s, T* > 0 s"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for LoopError {}

/// Number of [`Reason`] variants (length of [`RunMetrics::reason_counts`]).
pub const REASON_COUNT: usize = 12;

/// Every [`Reason`], in the order of [`reason_index`].
pub const REASONS: [Reason; REASON_COUNT] = [
    Reason::Nominal,
    Reason::SaturatedLow,
    Reason::SaturatedHigh,
    Reason::BoundsInverted,
    Reason::Scaling,
    Reason::Stopping,
    Reason::Stopped,
    Reason::Off,
    Reason::Stalled,
    Reason::InvalidInput,
    Reason::FaultStop,
    Reason::Paused,
];

/// Index of `reason` in [`REASONS`] and [`RunMetrics::reason_counts`].
pub fn reason_index(reason: Reason) -> usize {
    match reason {
        Reason::Nominal => 0,
        Reason::SaturatedLow => 1,
        Reason::SaturatedHigh => 2,
        Reason::BoundsInverted => 3,
        Reason::Scaling => 4,
        Reason::Stopping => 5,
        Reason::Stopped => 6,
        Reason::Off => 7,
        Reason::Stalled => 8,
        Reason::InvalidInput => 9,
        Reason::FaultStop => 10,
        Reason::Paused => 11,
    }
}

/// Placeholder output before the PVC has run in a period.
fn idle_output() -> PvcOutput {
    PvcOutput {
        sigma: 0.0,
        sigma_dot: 0.0,
        sigma_ddot: 0.0,
        gamma: 1.0,
        u: 0.0,
        lower: 0.0,
        upper: 0.0,
        limits_active: false,
        limiting_joint: None,
        v1: 0.0,
        v2: 0.0,
        reason: Reason::Off,
    }
}

/// Summary of a run, accumulated step by step without allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunMetrics {
    /// How the run ended (`None` while it is still running).
    pub outcome: Option<Outcome>,
    /// Traversal time `T` (s): when the PVC reached `sf`, else the time simulated so far.
    pub traversal_time: f64,
    /// `T / T*` when `T*` was given and `sf` reached.
    pub time_ratio: Option<f64>,
    /// Periods simulated (settling included).
    pub steps: u64,
    /// Largest `|q_ref − q|` over joints and periods (rad), and the joint (from 0).
    pub max_joint_error: f64,
    /// The joint of [`max_joint_error`](Self::max_joint_error), 0-based (`q1` is 0).
    pub max_joint_error_joint: usize,
    /// Largest TCP error norm (mm) while moving (`None` without kinematics).
    pub max_tcp_error_mm: Option<f64>,
    /// Largest TCP error norm (mm) during the settling phase.
    pub max_tcp_error_settling_mm: Option<f64>,
    /// Share of the periods before `sf` with `limits_active` (0..1).
    pub limits_active_share: f64,
    /// `γ` at the end.
    pub final_gamma: f64,
    /// `σ` at the end.
    pub final_sigma: f64,
    /// How many periods ended with each [`Reason`], indexed by [`reason_index`].
    pub reason_counts: [u64; REASON_COUNT],
}

impl RunMetrics {
    fn new() -> Self {
        Self {
            outcome: None,
            traversal_time: 0.0,
            time_ratio: None,
            steps: 0,
            max_joint_error: 0.0,
            max_joint_error_joint: 0,
            max_tcp_error_mm: None,
            max_tcp_error_settling_mm: None,
            limits_active_share: 0.0,
            final_gamma: 1.0,
            final_sigma: 0.0,
            reason_counts: [0; REASON_COUNT],
        }
    }

    /// Whether the run reached `σ = sf`.
    pub fn reached_end(&self) -> bool {
        self.outcome == Some(Outcome::ReachedEnd)
    }

    /// How many periods ended with `reason`.
    pub fn count(&self, reason: Reason) -> u64 {
        self.reason_counts[reason_index(reason)]
    }
}

/// The PVC, a controller, a plant and optional kinematics, composed (see the module docs).
pub struct ClosedLoop<'a, P, C, G, K> {
    pvc: Pvc,
    h: f64,
    profile: Profile<'a>,
    path: &'a P,
    path_hint: usize,
    controller: C,
    plant: G,
    kinematics: Option<K>,
    n: usize,
    tau_min: [f64; MAX_DOF],
    tau_max: [f64; MAX_DOF],
    settings: LoopSettings,
    k: u64,
    /// Time the PVC stopped at `sf`, once it has.
    t_end: Option<f64>,
    limits_active_steps: u64,
    moving_steps: u64,
    metrics: RunMetrics,
}

fn check_settings(s: &LoopSettings) -> Result<(), LoopError> {
    let t_star_ok = match s.t_star {
        Some(t) => t.is_finite() && t > 0.0,
        None => true,
    };
    if !(s.t_max.is_finite() && s.t_max > 0.0 && s.settle_time.is_finite() && s.settle_time >= 0.0 && t_star_ok) {
        return Err(LoopError::Settings);
    }
    Ok(())
}

impl<'a, P, C, G, K> ClosedLoop<'a, P, C, G, K>
where
    P: HintedPath,
    C: Controller,
    G: Plant,
    K: ForwardKinematics,
{
    /// Composes a loop. `pvc` is used as given (its settings fix `h`); `tau_min`, `tau_max`
    /// are the input limits the PVC keeps `τ` within (eq. 3.3). Every part must have the same
    /// number of joints.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        pvc: Pvc,
        profile: Profile<'a>,
        path: &'a P,
        controller: C,
        plant: G,
        kinematics: Option<K>,
        tau_min: &[f64],
        tau_max: &[f64],
        settings: LoopSettings,
    ) -> Result<Self, LoopError> {
        let n = path.dof();
        for got in [controller.dof(), plant.dof(), tau_min.len(), tau_max.len()] {
            if got != n || n == 0 || n > MAX_DOF {
                return Err(LoopError::Dimension { expected: n, got });
            }
        }
        if let Some(kin) = kinematics.as_ref() {
            if kin.dof() != n {
                return Err(LoopError::Dimension { expected: n, got: kin.dof() });
            }
        }
        check_settings(&settings)?;
        let (mut lo, mut hi) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
        for j in 0..n {
            if tau_min[j].is_nan() || tau_max[j].is_nan() || tau_min[j] > tau_max[j] {
                return Err(LoopError::InputLimits { joint: j });
            }
            lo[j] = tau_min[j];
            hi[j] = tau_max[j];
        }
        let h = pvc.settings().h;
        let mut metrics = RunMetrics::new();
        metrics.final_sigma = pvc.sigma();
        metrics.final_gamma = pvc.gamma();
        Ok(Self {
            pvc,
            h,
            profile,
            path,
            path_hint: 0,
            controller,
            plant,
            kinematics,
            n,
            tau_min: lo,
            tau_max: hi,
            settings,
            k: 0,
            t_end: None,
            limits_active_steps: 0,
            moving_steps: 0,
            metrics,
        })
    }

    /// The PVC (its state `σ, σ̇, γ`).
    pub fn pvc(&self) -> &Pvc {
        &self.pvc
    }

    /// The plant.
    pub fn plant(&self) -> &G {
        &self.plant
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The metrics so far.
    pub fn metrics(&self) -> &RunMetrics {
        &self.metrics
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.k as f64 * self.h
    }

    /// Whether the run has ended (see [`Outcome`]).
    pub fn done(&self) -> bool {
        self.metrics.outcome.is_some()
    }

    /// Runs period after period until the run ends, handing every record to `sink`.
    pub fn run<S: Sink>(&mut self, sink: &mut S) -> RunMetrics {
        while !self.done() {
            self.step(sink);
        }
        self.metrics
    }

    /// One control period (module docs, steps 1–8). Does nothing once [`done`](Self::done).
    pub fn step<S: Sink>(&mut self, sink: &mut S) {
        if self.done() {
            return;
        }
        let n = self.n;
        let t = self.time();
        let settling = self.t_end.is_some();
        let mut rec = self.blank_record(t, settling);
        // 1. measure
        let mut qd_meas = [0.0; MAX_DOF];
        self.plant.measure(&mut rec.q_meas[..n], &mut qd_meas[..n]);
        self.plant.state(&mut rec.q[..n], &mut rec.qd[..n]);
        // 2. reference at σ_k
        let r = self.path_point();
        // 3. β1, β2
        self.controller.beta(&r, &rec.q_meas[..n], &qd_meas[..n], &mut rec.beta1[..n], &mut rec.beta2[..n]);
        // 4. PVC step: σ̈_k, state advanced by h
        rec.pvc =
            self.pvc.step(&self.profile, &rec.beta1[..n], &rec.beta2[..n], &self.tau_min[..n], &self.tau_max[..n]);
        // 5.–7. input, plant, integrators
        self.controller.input(rec.pvc.sigma_ddot, &rec.beta1[..n], &rec.beta2[..n], &mut rec.tau[..n]);
        self.plant.step(&rec.tau[..n], self.h);
        self.controller.update(&r, &rec.q_meas[..n], &qd_meas[..n], self.h);
        // 8. errors, metrics, sink
        self.fill_errors(&mut rec, &r);
        self.k += 1;
        self.account(&rec);
        sink.record(&rec);
    }

    fn blank_record(&self, t: f64, settling: bool) -> StepRecord {
        let z = [0.0; MAX_DOF];
        StepRecord {
            k: self.k,
            t,
            sigma: self.pvc.sigma(),
            sigma_dot: self.pvc.sigma_dot(),
            pvc: idle_output(),
            dof: self.n,
            q_ref: z,
            qd_ref: z,
            q: z,
            qd: z,
            q_meas: z,
            beta1: z,
            beta2: z,
            tau: z,
            joint_error: 0.0,
            tcp_error_mm: None,
            settling,
        }
    }

    fn path_point(&mut self) -> PathPoint {
        let mut r = PathPoint::zero(self.n);
        r.sigma = self.pvc.sigma();
        r.sigma_dot = self.pvc.sigma_dot();
        let n = self.n;
        self.path.eval_hinted(&mut self.path_hint, r.sigma, &mut r.f[..n], &mut r.df[..n], &mut r.ddf[..n]);
        r
    }

    fn fill_errors(&self, rec: &mut StepRecord, r: &PathPoint) {
        let n = self.n;
        let mut worst = 0.0f64;
        for j in 0..n {
            rec.q_ref[j] = r.q_ref(j);
            rec.qd_ref[j] = r.qd_ref(j);
            let e = libm::fabs(rec.q_ref[j] - rec.q[j]);
            worst = worst.max(e);
        }
        rec.joint_error = worst;
        if let Some(kin) = self.kinematics.as_ref() {
            let (p, p_ref) = (kin.tcp_position(&rec.q[..n]), kin.tcp_position(&rec.q_ref[..n]));
            rec.tcp_error_mm = Some([1e3 * (p[0] - p_ref[0]), 1e3 * (p[1] - p_ref[1]), 1e3 * (p[2] - p_ref[2])]);
        }
    }

    fn account(&mut self, rec: &StepRecord) {
        let m = &mut self.metrics;
        m.steps = self.k;
        m.reason_counts[reason_index(rec.pvc.reason)] += 1;
        m.final_sigma = self.pvc.sigma();
        m.final_gamma = self.pvc.gamma();
        for j in 0..self.n {
            let e = libm::fabs(rec.q_ref[j] - rec.q[j]);
            if e > m.max_joint_error {
                m.max_joint_error = e;
                m.max_joint_error_joint = j;
            }
        }
        if let Some(e) = rec.tcp_error_mm {
            let norm = libm::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
            let slot = if rec.settling { &mut m.max_tcp_error_settling_mm } else { &mut m.max_tcp_error_mm };
            *slot = Some(slot.map_or(norm, |x: f64| x.max(norm)));
        }
        let now = self.k as f64 * self.h;
        if self.t_end.is_none() {
            self.moving_steps += 1;
            self.limits_active_steps += u64::from(rec.pvc.limits_active);
            m.limits_active_share = self.limits_active_steps as f64 / self.moving_steps as f64;
            m.traversal_time = now;
            if self.pvc.finished() {
                self.t_end = Some(now);
                m.time_ratio = self.settings.t_star.map(|ts| now / ts);
            }
        }
        if self.t_end.is_none() && self.settings.stop_on_stall && self.pvc.stalled() {
            m.outcome = Some(Outcome::Stalled);
            return;
        }
        match self.t_end {
            Some(te) if now >= te + self.settings.settle_time - 0.5 * self.h => m.outcome = Some(Outcome::ReachedEnd),
            _ if now >= self.settings.t_max - 0.5 * self.h => m.outcome = Some(Outcome::TimeLimit),
            _ => {}
        }
    }
}

//! Joint controllers written in the PVC's β-form `τ = β1(σ) σ̈ + β2(σ, σ̇, q, q̇)` (eq. 3.2).
//!
//! [`Controller`] is the boundary between the PVC and whatever computes the robot's input: it
//! reads the path reference at `σ` ([`PathPoint`]) and the measurements, writes `β1, β2` for
//! the PVC's acceleration bounds (eq. 3.4–3.5), turns the PVC's `σ̈` into the input
//! `τ = β1 σ̈ + β2`, and updates its own state (integrators) once per period after the input
//! has been applied. A user's computed-torque controller for a rigid-body model implements
//! the same trait.
//!
//! [`ThesisController`] is the thesis's controller (§4.4, eq. 4.6–4.10): feed-forward through
//! the inverse joint model plus a PID per joint. Its β-form, derived cleanly, is in
//! [`ThesisController`]'s docs and in `docs/simulations.md`. (The thesis's eq. 4.8 puts the
//! `K^V` term inside the integral; its eq. 4.10 puts the `K^P` term inside the integral and
//! multiplies `K^V` by `f(σ) σ̇` where `f'(σ) σ̇` is meant.)

// Joint-indexed loops over several parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use crate::pvc::MAX_DOF;

/// The path reference at the PVC's current state: `σ`, `σ̇` and `f(σ), f'(σ), f''(σ)`.
///
/// From the chain rule (eq. 2.13): `q_ref = f(σ)`, `q̇_ref = f'(σ) σ̇`,
/// `q̈_ref = f'(σ) σ̈ + f''(σ) σ̇²`. Only the first `dof` entries of the arrays are used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    /// Path parameter `σ` (dimensionless).
    pub sigma: f64,
    /// Path speed `σ̇` (1/s).
    pub sigma_dot: f64,
    /// Number of joints.
    pub dof: usize,
    /// `f(σ)` (rad).
    pub f: [f64; MAX_DOF],
    /// `f'(σ)` (rad).
    pub df: [f64; MAX_DOF],
    /// `f''(σ)` (rad).
    pub ddf: [f64; MAX_DOF],
}

impl PathPoint {
    /// A point with `dof` joints, everything zero.
    pub const fn zero(dof: usize) -> Self {
        Self { sigma: 0.0, sigma_dot: 0.0, dof, f: [0.0; MAX_DOF], df: [0.0; MAX_DOF], ddf: [0.0; MAX_DOF] }
    }

    /// `q_ref,j = f_j(σ)` (rad).
    pub fn q_ref(&self, j: usize) -> f64 {
        self.f[j]
    }

    /// `q̇_ref,j = f'_j(σ) σ̇` (rad/s).
    pub fn qd_ref(&self, j: usize) -> f64 {
        self.df[j] * self.sigma_dot
    }

    /// `q̈_ref,j = f'_j(σ) σ̈ + f''_j(σ) σ̇²` (rad/s²) for a given `σ̈`.
    pub fn qdd_ref(&self, j: usize, sigma_ddot: f64) -> f64 {
        self.df[j] * sigma_ddot + self.ddf[j] * self.sigma_dot * self.sigma_dot
    }
}

/// A controller in β-form. The closed loop calls, once per period and in this order:
/// [`beta`](Self::beta) → (PVC step gives `σ̈`) → [`input`](Self::input) → (input applied) →
/// [`update`](Self::update).
///
/// A computed-torque controller for joints `m q̈ = τ` (a rigid-body model would use `M(q)`
/// and add `C(q, q̇) q̇ + g(q)` to `β2`): `τ = m (q̈_ref + K_p e + K_d ė)` gives
/// `β1 = m f'`, `β2 = m (f'' σ̇² + K_p e + K_d ė)`.
///
/// ```
/// use pvc_core::controller::{Controller, PathPoint};
///
/// struct ComputedTorque { m: [f64; 2], kp: f64, kd: f64 }
///
/// impl Controller for ComputedTorque {
///     fn dof(&self) -> usize { 2 }
///     fn beta(&mut self, r: &PathPoint, q: &[f64], qd: &[f64], beta1: &mut [f64], beta2: &mut [f64]) {
///         for j in 0..2 {
///             let (e, ed) = (r.q_ref(j) - q[j], r.qd_ref(j) - qd[j]);
///             beta1[j] = self.m[j] * r.df[j];
///             beta2[j] = self.m[j] * (r.ddf[j] * r.sigma_dot * r.sigma_dot + self.kp * e + self.kd * ed);
///         }
///     }
/// }
///
/// let mut c = ComputedTorque { m: [2.0, 0.5], kp: 100.0, kd: 20.0 };
/// let mut r = PathPoint::zero(2);
/// r.df[..2].copy_from_slice(&[1.0, -1.0]);
/// r.sigma_dot = 0.5;
/// let (mut b1, mut b2, mut tau) = ([0.0; 2], [0.0; 2], [0.0; 2]);
/// c.beta(&r, &[0.0; 2], &[0.0; 2], &mut b1, &mut b2);
/// c.input(3.0, &b1, &b2, &mut tau); // τ = β1 σ̈ + β2
/// assert_eq!(tau, [2.0 * (3.0 + 20.0 * 0.5), 0.5 * (-3.0 + 20.0 * -0.5)]);
/// ```
pub trait Controller {
    /// Number of joints `n` (≤ [`MAX_DOF`]).
    fn dof(&self) -> usize;

    /// Writes `β1, β2` (first `n` entries) such that the input is `τ = β1 σ̈ + β2` (eq. 3.2)
    /// for the reference `r` and the measurements `q` (rad), `qd` (rad/s).
    fn beta(&mut self, r: &PathPoint, q: &[f64], qd: &[f64], beta1: &mut [f64], beta2: &mut [f64]);

    /// The input `τ = β1 σ̈ + β2` for the PVC's `σ̈` (first `n` entries of `tau`).
    fn input(&self, sigma_ddot: f64, beta1: &[f64], beta2: &[f64], tau: &mut [f64]) {
        let n = self.dof().min(beta1.len()).min(beta2.len()).min(tau.len());
        for j in 0..n {
            tau[j] = beta1[j] * sigma_ddot + beta2[j];
        }
    }

    /// Advances the controller's own state by one period `h` (s), after the input computed
    /// from `r`, `q`, `qd` has been applied. Stateless controllers do nothing.
    fn update(&mut self, r: &PathPoint, q: &[f64], qd: &[f64], h: f64) {
        let _ = (r, q, qd, h);
    }

    /// Returns the controller's state to its initial value (integrators to zero).
    fn reset(&mut self) {}
}

/// Why a [`ThesisController`] could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControllerError {
    /// No joint, more than [`MAX_DOF`], or argument slices of different lengths.
    Dimension { expected: usize, got: usize },
    /// A model gain `K_i` not finite and non-zero, or `T_i` not finite and ≥ 0, at this joint.
    Model { joint: usize },
    /// A PID gain not finite, at this joint.
    Gain { joint: usize },
}

impl core::fmt::Display for ControllerError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::Dimension { expected, got } => {
                write!(f, "controller: expected {expected} joints (1..={MAX_DOF}), got {got}")
            }
            Self::Model { joint } => {
                write!(f, "controller: joint {joint} needs a finite non-zero K and a finite T >= 0 s")
            }
            Self::Gain { joint } => write!(f, "controller: PID gains of joint {joint} must be finite"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ControllerError {}

/// PID gains of one joint: `v = K^P e + K^I ∫e dt + K^V ė` with `e = q_ref − q`.
///
/// Reading of the thesis: eq. 4.7 writes `1/K^I ∫e`, eq. 4.10 writes `K^I ∫e`. We take
/// `K^I` as the **multiplier** of the integral (eq. 4.10, the usual parallel form). With the
/// thesis's `K^I = 1` the two readings coincide, so its simulations are reproduced either way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidGains {
    /// Proportional gain `K^P` (input unit per rad).
    pub kp: f64,
    /// Integral gain `K^I` (input unit per rad·s).
    pub ki: f64,
    /// Derivative (velocity) gain `K^V` (input unit per rad/s).
    pub kv: f64,
}

/// The thesis's controller (eq. 4.6–4.10) for the joint models `T q̈ + q̇ = K u`:
///
/// ```text
/// τ = K⁻¹ (T q̈_ref + q̇_ref) + K^P e + K^I z + K^V ė,    e = q_ref − q,  ė = q̇_ref − q̇,
/// z = ∫ e dt   (forward Euler, updated once per period after the input is applied)
/// ```
///
/// With `q_ref = f(σ)`, `q̇_ref = f' σ̇`, `q̈_ref = f' σ̈ + f'' σ̇²` this is `τ = β1 σ̈ + β2` with
/// (per joint, `K`, `T` diagonal)
///
/// ```text
/// β1 = K⁻¹ T f'(σ)
/// β2 = K⁻¹ (T f''(σ) σ̇² + f'(σ) σ̇) + K^P (f(σ) − q) + K^I z + K^V (f'(σ) σ̇ − q̇)
/// ```
///
/// `K`, `T` are the controller's model (table 4.2), not necessarily the plant's.
#[derive(Clone, Debug)]
pub struct ThesisController {
    n: usize,
    model_gain: [f64; MAX_DOF],
    model_time_constant: [f64; MAX_DOF],
    pid: [PidGains; MAX_DOF],
    /// `z = ∫ (q_ref − q) dt` (rad·s).
    integral: [f64; MAX_DOF],
}

impl ThesisController {
    /// A controller for models `K_i` (rad/s per input unit), `T_i` (s) with PID gains `pid`.
    pub fn new(model_gain: &[f64], model_time_constant: &[f64], pid: &[PidGains]) -> Result<Self, ControllerError> {
        let n = model_gain.len();
        for got in [n, model_time_constant.len(), pid.len()] {
            if got != n || n == 0 || n > MAX_DOF {
                return Err(ControllerError::Dimension { expected: n, got });
            }
        }
        let zero = PidGains { kp: 0.0, ki: 0.0, kv: 0.0 };
        let mut c = Self {
            n,
            model_gain: [1.0; MAX_DOF],
            model_time_constant: [0.0; MAX_DOF],
            pid: [zero; MAX_DOF],
            integral: [0.0; MAX_DOF],
        };
        for j in 0..n {
            let (k, t, g) = (model_gain[j], model_time_constant[j], pid[j]);
            if !(k.is_finite() && k != 0.0 && t.is_finite() && t >= 0.0) {
                return Err(ControllerError::Model { joint: j });
            }
            if !(g.kp.is_finite() && g.ki.is_finite() && g.kv.is_finite()) {
                return Err(ControllerError::Gain { joint: j });
            }
            c.model_gain[j] = k;
            c.model_time_constant[j] = t;
            c.pid[j] = g;
        }
        Ok(c)
    }

    /// The integrator states `z_i = ∫ e_i dt` (rad·s).
    pub fn integral(&self) -> &[f64] {
        &self.integral[..self.n]
    }

    /// The controller's output computed directly from eq. 4.6 + 4.7 (not through `β1, β2`)
    /// for a given `σ̈`: the reference the β-form is tested against.
    pub fn direct_input(&self, r: &PathPoint, sigma_ddot: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        for j in 0..self.n.min(q.len()).min(qd.len()).min(tau.len()) {
            let (k, t, g) = (self.model_gain[j], self.model_time_constant[j], self.pid[j]);
            let feed_forward = (t * r.qdd_ref(j, sigma_ddot) + r.qd_ref(j)) / k; // eq. 4.6
            let e = r.q_ref(j) - q[j];
            let pid = g.kp * e + g.ki * self.integral[j] + g.kv * (r.qd_ref(j) - qd[j]); // eq. 4.7
            tau[j] = feed_forward + pid;
        }
    }
}

impl Controller for ThesisController {
    fn dof(&self) -> usize {
        self.n
    }

    fn beta(&mut self, r: &PathPoint, q: &[f64], qd: &[f64], beta1: &mut [f64], beta2: &mut [f64]) {
        let sd = r.sigma_dot;
        let n = self.n.min(q.len()).min(qd.len()).min(beta1.len()).min(beta2.len());
        for j in 0..n {
            let (k, t, g) = (self.model_gain[j], self.model_time_constant[j], self.pid[j]);
            beta1[j] = t * r.df[j] / k;
            let feed_forward = (t * r.ddf[j] * sd * sd + r.df[j] * sd) / k;
            let feedback = g.kp * (r.f[j] - q[j]) + g.ki * self.integral[j] + g.kv * (r.df[j] * sd - qd[j]);
            beta2[j] = feed_forward + feedback;
        }
    }

    fn update(&mut self, r: &PathPoint, q: &[f64], _qd: &[f64], h: f64) {
        for j in 0..self.n.min(q.len()) {
            let dz = h * (r.f[j] - q[j]);
            // A non-finite measurement or period must not poison the integrator for good.
            if dz.is_finite() {
                self.integral[j] += dz;
            }
        }
    }

    fn reset(&mut self) {
        self.integral = [0.0; MAX_DOF];
    }
}

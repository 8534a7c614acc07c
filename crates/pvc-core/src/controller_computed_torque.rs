//! Computed-torque tracking for constant linear dynamics `M q̈ + D q̇ = τ` (full `M`, `D`),
//! in the PVC's β-form, and its special case `M = I`, `D = 0`: PD + feed-forward for joints
//! that are double integrators `q̈ = u` (a problem with joint acceleration limits only).
//!
//! ```text
//! τ = M (q̈_ref + K_V ė + K_P e) + D q̇,     e = q_ref − q,  ė = q̇_ref − q̇
//! β1 = M f'(σ)
//! β2 = M (f''(σ) σ̇² + K_V (f'(σ) σ̇ − q̇) + K_P (f(σ) − q)) + D q̇
//! ```
//!
//! With the true `M`, `D` the error obeys `ë + K_V ė + K_P e = 0` (per joint). `M`, `D` are
//! the controller's model; the plant may differ (model error). Rigid-body robots
//! (`M(q)`, `C(q, q̇) q̇`, `g(q)`) use `pvc_opt::sim_models::ComputedTorque` instead.

// Row-major matrix loops read like the equations.
#![allow(clippy::needless_range_loop)]

use crate::controller::{Controller, ControllerError, PathPoint};
use crate::pvc::MAX_DOF;

/// Default closed-loop bandwidth `ω` (rad/s) of [`TrackingGains::critically_damped`]: fast
/// against a path's motion, slow against a 4 ms period (`ω h = 0.08`).
pub const DEFAULT_BANDWIDTH: f64 = 20.0;

/// Per-joint feedback gains of a computed-torque loop: `K_P` (1/s²) and `K_V` (1/s), acting
/// on the error in acceleration units (they are multiplied by `M`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingGains {
    n: usize,
    kp: [f64; MAX_DOF],
    kv: [f64; MAX_DOF],
}

impl TrackingGains {
    /// Gains `kp` (1/s²), `kv` (1/s) per joint: finite, same length `1..=MAX_DOF`.
    pub fn new(kp: &[f64], kv: &[f64]) -> Result<Self, ControllerError> {
        let n = kp.len();
        if n == 0 || n > MAX_DOF || kv.len() != n {
            return Err(ControllerError::Dimension { expected: n, got: kv.len() });
        }
        let mut g = Self { n, kp: [0.0; MAX_DOF], kv: [0.0; MAX_DOF] };
        for j in 0..n {
            if !(kp[j].is_finite() && kv[j].is_finite()) {
                return Err(ControllerError::Gain { joint: j });
            }
            g.kp[j] = kp[j];
            g.kv[j] = kv[j];
        }
        Ok(g)
    }

    /// `K_P = ω²`, `K_V = 2ω` on `n` joints: the error decays as `(1 + ω t) e^{−ω t}`
    /// without overshoot. `ω` in rad/s, finite and > 0 (e.g. [`DEFAULT_BANDWIDTH`]).
    pub fn critically_damped(n: usize, omega: f64) -> Result<Self, ControllerError> {
        if n == 0 || n > MAX_DOF {
            return Err(ControllerError::Dimension { expected: n, got: n });
        }
        if !(omega.is_finite() && omega > 0.0) {
            return Err(ControllerError::Gain { joint: 0 });
        }
        Self::new(&[omega * omega; MAX_DOF][..n], &[2.0 * omega; MAX_DOF][..n])
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// The feedback `K_V (q̇_ref − q̇) + K_P (q_ref − q)` of joint `j` (rad/s²) for its
    /// measured `q` (rad), `qd` (rad/s).
    pub fn feedback(&self, r: &PathPoint, j: usize, q: f64, qd: f64) -> f64 {
        self.kv[j] * (r.qd_ref(j) - qd) + self.kp[j] * (r.q_ref(j) - q)
    }

    /// The desired acceleration without its `f' σ̈` part, `f'' σ̇² +` [`feedback`](Self::feedback)
    /// (rad/s²): what the model turns into `β2`.
    pub fn reference_acceleration(&self, r: &PathPoint, j: usize, q: f64, qd: f64) -> f64 {
        r.ddf[j] * r.sigma_dot * r.sigma_dot + self.feedback(r, j, q, qd)
    }
}

/// The computed-torque controller of the module docs for constant `M`, `D`.
#[derive(Clone, Debug)]
pub struct LinearComputedTorque {
    n: usize,
    /// `M`, n × n row-major (kg·m² or the input unit · s²/rad).
    mass: [f64; MAX_DOF * MAX_DOF],
    /// `D`, n × n row-major (input unit · s/rad).
    damping: [f64; MAX_DOF * MAX_DOF],
    gains: TrackingGains,
}

impl LinearComputedTorque {
    /// For the model `M` (`n × n`, row-major), `D` (`n × n`, row-major, may be all zero) with
    /// feedback `gains` on `n` joints.
    pub fn new(mass: &[f64], damping: &[f64], gains: TrackingGains) -> Result<Self, ControllerError> {
        let n = gains.dof();
        for got in [mass.len(), damping.len()] {
            if got != n * n {
                return Err(ControllerError::Dimension { expected: n * n, got });
            }
        }
        let mut c = Self { n, mass: [0.0; MAX_DOF * MAX_DOF], damping: [0.0; MAX_DOF * MAX_DOF], gains };
        for i in 0..n * n {
            if !(mass[i].is_finite() && damping[i].is_finite()) {
                return Err(ControllerError::Model { joint: i / n });
            }
            c.mass[i] = mass[i];
            c.damping[i] = damping[i];
        }
        Ok(c)
    }

    /// PD + feed-forward for double-integrator joints `q̈ = u` (`M = I`, `D = 0`):
    /// `u = q̈_ref + K_V ė + K_P e`, `β1 = f'`, `β2 = f'' σ̇² + K_V ė + K_P e` (rad/s²).
    pub fn double_integrator(gains: TrackingGains) -> Self {
        let n = gains.dof();
        let mut mass = [0.0; MAX_DOF * MAX_DOF];
        for j in 0..n {
            mass[j * n + j] = 1.0;
        }
        Self { n, mass, damping: [0.0; MAX_DOF * MAX_DOF], gains }
    }

    /// The controller's output computed directly from `τ = M (q̈_ref + K_V ė + K_P e) + D q̇`
    /// (not through `β1, β2`) for a given `σ̈`: the reference the β-form is tested against.
    pub fn direct_input(&self, r: &PathPoint, sigma_ddot: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        let n = self.n;
        if q.len() < n || qd.len() < n {
            return;
        }
        let mut acc = [0.0; MAX_DOF];
        for j in 0..n {
            acc[j] = r.qdd_ref(j, sigma_ddot) + self.gains.feedback(r, j, q[j], qd[j]);
        }
        for i in 0..n.min(tau.len()) {
            tau[i] = (0..n).map(|k| self.mass[i * n + k] * acc[k] + self.damping[i * n + k] * qd[k]).sum();
        }
    }
}

impl Controller for LinearComputedTorque {
    fn dof(&self) -> usize {
        self.n
    }

    fn beta(&mut self, r: &PathPoint, q: &[f64], qd: &[f64], beta1: &mut [f64], beta2: &mut [f64]) {
        let n = self.n;
        if q.len() < n || qd.len() < n || beta1.len() < n || beta2.len() < n {
            return;
        }
        let mut acc = [0.0; MAX_DOF];
        for j in 0..n {
            acc[j] = self.gains.reference_acceleration(r, j, q[j], qd[j]);
        }
        for i in 0..n {
            let row = i * n..(i + 1) * n;
            let (m, d) = (&self.mass[row.clone()], &self.damping[row]);
            beta1[i] = (0..n).map(|k| m[k] * r.df[k]).sum();
            beta2[i] = (0..n).map(|k| m[k] * acc[k] + d[k] * qd[k]).sum();
        }
    }
}

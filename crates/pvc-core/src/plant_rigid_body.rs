//! The plant of a rigid-body robot: any forward dynamics `q̈ = FD(q, q̇, τ)`
//! (`M(q)⁻¹(τ − C(q, q̇) q̇ − D q̇ − g(q))`, or the articulated-body algorithm), integrated
//! with the classical fixed-step Runge–Kutta scheme (RK4) at a sub-step `h / substeps` of the
//! control period, the input held over the period (zero-order hold).
//!
//! RK4's error per period is `O((h/substeps)⁵)`; `pvc-opt`'s `tests/sim_models_rigid_body.rs`
//! measures it on a planar two-link arm against an independent integration at a 100 times
//! finer step (2.8e-10 rad after 2 s at the default 1 ms sub-step). Model errors (payload, friction, link
//! masses) belong to the forward-dynamics model handed in: give the plant the "real" robot
//! and the controller the planner's. The input is saturated at the torque limits;
//! measurements may carry seeded Gaussian noise.

// Joint-indexed loops over several parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use crate::plant::{check_len, Plant, PlantError};
use crate::plant_noise::MeasurementNoise;
use crate::plant_saturation::Saturation;
use crate::pvc::MAX_DOF;

/// Default RK4 sub-steps per control period (1 ms at the IRB140's 4 ms).
pub const DEFAULT_SUBSTEPS: u32 = 4;

/// Largest number of sub-steps per period (keeps one period's work bounded).
pub const MAX_SUBSTEPS: u32 = 10_000;

/// Forward dynamics of a robot: joint accelerations from state and input torques.
pub trait ForwardDynamics {
    /// Number of joints `n` (≤ [`MAX_DOF`]).
    fn dof(&self) -> usize;
    /// Writes `q̈` (rad/s², first `n` entries) for joint angles `q` (rad), velocities `qd`
    /// (rad/s) and input torques `tau` (N·m): `M(q) q̈ + C(q, q̇) q̇ + D q̇ + g(q) = τ`.
    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]);
}

/// A robot given by its forward dynamics, stepped with RK4 (see the module docs).
#[derive(Clone, Debug)]
pub struct RigidBodyPlant<F> {
    model: F,
    n: usize,
    substeps: u32,
    q: [f64; MAX_DOF],
    qd: [f64; MAX_DOF],
    saturation: Saturation,
    noise: Option<MeasurementNoise>,
}

type State = ([f64; MAX_DOF], [f64; MAX_DOF]);

impl<F: ForwardDynamics> RigidBodyPlant<F> {
    /// The robot `model` starting at `q0` (rad), `qd0` (rad/s), [`DEFAULT_SUBSTEPS`] RK4
    /// sub-steps per period, no saturation, no noise.
    pub fn new(model: F, q0: &[f64], qd0: &[f64]) -> Result<Self, PlantError> {
        let n = model.dof();
        check_len(n, q0.len())?;
        check_len(n, qd0.len())?;
        let mut p = Self {
            model,
            n,
            substeps: DEFAULT_SUBSTEPS,
            q: [0.0; MAX_DOF],
            qd: [0.0; MAX_DOF],
            saturation: Saturation::NONE,
            noise: None,
        };
        for j in 0..n {
            if !(q0[j].is_finite() && qd0[j].is_finite()) {
                return Err(PlantError::Value { joint: j });
            }
            p.q[j] = q0[j];
            p.qd[j] = qd0[j];
        }
        Ok(p)
    }

    /// RK4 sub-steps per control period, `1..=MAX_SUBSTEPS`.
    pub fn with_substeps(mut self, substeps: u32) -> Result<Self, PlantError> {
        if substeps == 0 || substeps > MAX_SUBSTEPS {
            return Err(PlantError::Period);
        }
        self.substeps = substeps;
        Ok(self)
    }

    /// Saturates the input torque of joint `j` to `[min[j], max[j]]` (N·m).
    pub fn with_input_limits(mut self, min: &[f64], max: &[f64]) -> Result<Self, PlantError> {
        self.saturation = Saturation::new(self.n, min, max)?;
        Ok(self)
    }

    /// Adds Gaussian measurement noise, standard deviations `std_q` (rad), `std_qd` (rad/s).
    pub fn with_noise(mut self, std_q: &[f64], std_qd: &[f64], seed: u64) -> Result<Self, PlantError> {
        check_len(self.n, std_q.len())?;
        self.noise = Some(MeasurementNoise::new(std_q, std_qd, seed)?);
        Ok(self)
    }

    /// The forward-dynamics model (the "real" robot).
    pub fn model(&self) -> &F {
        &self.model
    }

    /// RK4 sub-steps per period.
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// `(q̇, q̈)` at a state under `tau`.
    fn derivative(&self, q: &[f64; MAX_DOF], qd: &[f64; MAX_DOF], tau: &[f64; MAX_DOF]) -> State {
        let n = self.n;
        let mut qdd = [0.0; MAX_DOF];
        self.model.forward_dynamics(&q[..n], &qd[..n], &tau[..n], &mut qdd[..n]);
        (*qd, qdd)
    }

    /// One RK4 step of length `dt` from `(q, qd)`.
    fn rk4(&self, (q, qd): State, tau: &[f64; MAX_DOF], dt: f64) -> State {
        let n = self.n;
        let shifted = |(dq, dqd): &State, c: f64| {
            let (mut a, mut b) = (q, qd);
            for j in 0..n {
                a[j] += c * dq[j];
                b[j] += c * dqd[j];
            }
            (a, b)
        };
        let k1 = self.derivative(&q, &qd, tau);
        let s2 = shifted(&k1, 0.5 * dt);
        let k2 = self.derivative(&s2.0, &s2.1, tau);
        let s3 = shifted(&k2, 0.5 * dt);
        let k3 = self.derivative(&s3.0, &s3.1, tau);
        let s4 = shifted(&k3, dt);
        let k4 = self.derivative(&s4.0, &s4.1, tau);
        let (mut q1, mut qd1) = (q, qd);
        for j in 0..n {
            q1[j] += dt / 6.0 * (k1.0[j] + 2.0 * k2.0[j] + 2.0 * k3.0[j] + k4.0[j]);
            qd1[j] += dt / 6.0 * (k1.1[j] + 2.0 * k2.1[j] + 2.0 * k3.1[j] + k4.1[j]);
        }
        (q1, qd1)
    }
}

impl<F: ForwardDynamics> Plant for RigidBodyPlant<F> {
    fn dof(&self) -> usize {
        self.n
    }

    fn measure(&mut self, q: &mut [f64], qd: &mut [f64]) {
        self.state(q, qd);
        let n = self.n.min(q.len()).min(qd.len());
        if let Some(noise) = self.noise.as_mut() {
            noise.apply(&mut q[..n], &mut qd[..n]);
        }
    }

    fn state(&self, q: &mut [f64], qd: &mut [f64]) {
        let n = self.n.min(q.len()).min(qd.len());
        q[..n].copy_from_slice(&self.q[..n]);
        qd[..n].copy_from_slice(&self.qd[..n]);
    }

    fn step(&mut self, input: &[f64], h: f64) {
        if !(h.is_finite() && h > 0.0) {
            return;
        }
        let mut tau = [0.0; MAX_DOF];
        for j in 0..self.n {
            tau[j] = self.saturation.apply(j, input.get(j).copied().unwrap_or(0.0));
        }
        let dt = h / f64::from(self.substeps);
        let mut x = (self.q, self.qd);
        for _ in 0..self.substeps {
            x = self.rk4(x, &tau, dt);
        }
        // a model that returns non-finite accelerations must not corrupt the state
        let n = self.n;
        if x.0[..n].iter().chain(&x.1[..n]).all(|v| v.is_finite()) {
            (self.q, self.qd) = x;
        }
    }
}

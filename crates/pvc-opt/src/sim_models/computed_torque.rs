//! Computed-torque control of a rigid-body robot in the PVC's β-form:
//!
//! ```text
//! τ = M̂(q) (q̈_ref + K_V ė + K_P e) + Ĉ(q, q̇) q̇ + D̂ q̇ + ĝ(q)
//! β1 = M̂(q) f'(σ)
//! β2 = M̂(q) (f''(σ) σ̇² + K_V ė + K_P e) + Ĉ(q, q̇) q̇ + D̂ q̇ + ĝ(q)
//! ```
//!
//! hats: the controller's model (a [`RigidBodyDynamics`], by default the planner's), evaluated
//! at the measured `q`, `q̇`. Allocation-free per period (fixed buffers up to `MAX_DOF`).

use pvc_core::controller::{Controller, PathPoint};
use pvc_core::controller_computed_torque::TrackingGains;
use pvc_core::pvc::MAX_DOF;

use super::SimModelError;
use crate::models::RigidBodyDynamics;

/// The computed-torque controller of the module docs.
#[derive(Clone, Debug)]
pub struct ComputedTorque<R> {
    model: R,
    gains: TrackingGains,
    n: usize,
    mass: [f64; MAX_DOF * MAX_DOF],
}

impl<R: RigidBodyDynamics> ComputedTorque<R> {
    /// For the controller's `model` with feedback `gains` (same number of joints).
    pub fn new(model: R, gains: TrackingGains) -> Result<Self, SimModelError> {
        let n = model.dof();
        if n != gains.dof() {
            return Err(SimModelError::Controller(pvc_core::controller::ControllerError::Dimension {
                expected: n,
                got: gains.dof(),
            }));
        }
        Ok(Self { model, gains, n, mass: [0.0; MAX_DOF * MAX_DOF] })
    }

    /// The controller's model.
    pub fn model(&self) -> &R {
        &self.model
    }

    /// The bias torque `Ĉ(q, q̇) q̇ + D̂ q̇ + ĝ(q)` (N·m).
    fn bias(&self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        let n = self.n;
        let (mut cor, mut grav, mut fric) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
        self.model.coriolis_times_velocity(q, qd, &mut cor[..n]);
        self.model.gravity(q, &mut grav[..n]);
        self.model.viscous_friction(&mut fric[..n]);
        for i in 0..n {
            out[i] = cor[i] + fric[i] * qd[i] + grav[i];
        }
    }

    /// The input computed directly from the control law (not through `β1, β2`) for a given
    /// `σ̈`: the reference the β-form is tested against.
    pub fn direct_input(&self, r: &PathPoint, sigma_ddot: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        let n = self.n;
        if q.len() < n || qd.len() < n || tau.len() < n {
            return;
        }
        let mut mass = [0.0; MAX_DOF * MAX_DOF];
        self.model.mass_matrix(q, &mut mass[..n * n]);
        let mut acc = [0.0; MAX_DOF];
        for j in 0..n {
            acc[j] = r.qdd_ref(j, sigma_ddot) + self.gains.feedback(r, j, q[j], qd[j]);
        }
        self.bias(q, qd, tau);
        for i in 0..n {
            tau[i] += (0..n).map(|k| mass[i * n + k] * acc[k]).sum::<f64>();
        }
    }
}

impl<R: RigidBodyDynamics> Controller for ComputedTorque<R> {
    fn dof(&self) -> usize {
        self.n
    }

    fn beta(&mut self, r: &PathPoint, q: &[f64], qd: &[f64], beta1: &mut [f64], beta2: &mut [f64]) {
        let n = self.n;
        if q.len() < n || qd.len() < n || beta1.len() < n || beta2.len() < n {
            return;
        }
        self.model.mass_matrix(&q[..n], &mut self.mass[..n * n]);
        let mut acc = [0.0; MAX_DOF];
        for j in 0..n {
            acc[j] = self.gains.reference_acceleration(r, j, q[j], qd[j]);
        }
        self.bias(&q[..n], &qd[..n], beta2);
        for i in 0..n {
            let m = &self.mass[i * n..(i + 1) * n];
            beta1[i] = (0..n).map(|k| m[k] * r.df[k]).sum();
            beta2[i] += (0..n).map(|k| m[k] * acc[k]).sum::<f64>();
        }
    }
}

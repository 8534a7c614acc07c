//! Joint friction added to any forward-dynamics model: the robot's motors lose
//! `τ_f = D q̇ + F_c sign(q̇)` (viscous and Coulomb, per joint) before the dynamics see the
//! torque, `q̈ = FD(q, q̇, τ − τ_f)`. A model error for simulation: the plant's robot has
//! friction its controller does not know about.
//!
//! `sign(0) = 0` (no stiction model): at rest, Coulomb friction does not hold the joint.

use crate::plant::{check_len, PlantError};
use crate::plant_rigid_body::ForwardDynamics;
use crate::pvc::MAX_DOF;

/// `model` with extra viscous (N·m·s/rad) and Coulomb (N·m) friction per joint.
#[derive(Clone, Debug)]
pub struct WithFriction<F> {
    model: F,
    viscous: [f64; MAX_DOF],
    coulomb: [f64; MAX_DOF],
}

impl<F: ForwardDynamics> WithFriction<F> {
    /// Adds `viscous` and `coulomb` friction (finite, `≥ 0`, one per joint) to `model`.
    pub fn new(model: F, viscous: &[f64], coulomb: &[f64]) -> Result<Self, PlantError> {
        let n = model.dof();
        check_len(n, viscous.len())?;
        check_len(n, coulomb.len())?;
        let mut w = Self { model, viscous: [0.0; MAX_DOF], coulomb: [0.0; MAX_DOF] };
        for j in 0..n {
            let ok = |x: f64| x.is_finite() && x >= 0.0;
            if !(ok(viscous[j]) && ok(coulomb[j])) {
                return Err(PlantError::Value { joint: j });
            }
            w.viscous[j] = viscous[j];
            w.coulomb[j] = coulomb[j];
        }
        Ok(w)
    }

    /// The friction torque `D q̇ + F_c sign(q̇)` of joint `j` (N·m) at velocity `qd` (rad/s).
    pub fn torque(&self, j: usize, qd: f64) -> f64 {
        let sign = if qd > 0.0 {
            1.0
        } else if qd < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.viscous[j] * qd + self.coulomb[j] * sign
    }
}

impl<F: ForwardDynamics> ForwardDynamics for WithFriction<F> {
    fn dof(&self) -> usize {
        self.model.dof()
    }

    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        let n = self.model.dof().min(qd.len()).min(tau.len());
        let mut net = [0.0; MAX_DOF];
        for j in 0..n {
            net[j] = tau[j] - self.torque(j, qd[j]);
        }
        self.model.forward_dynamics(q, qd, &net[..n], qdd);
    }
}

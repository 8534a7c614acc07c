//! Forward dynamics `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q) − D q̇ − F_c sign(q̇))`, for a rigid-body
//! plant that simulates the robot, and the mass matrix it needs: `M`'s columns are RNEA at
//! zero speed and gravity with unit accelerations (n RNEA calls; n ≤ a few dozen here), solved
//! by an in-place Cholesky factorisation in the workspace (no allocation).

use std::mem::take;

use super::model::{RobotModel, Workspace};

/// `M(q)` is not positive definite at this configuration (a massless tail of the chain).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("the mass matrix is singular at this configuration (joint q{joint} moves no inertia)")]
pub struct SingularMass {
    /// 1-based joint index where the factorisation broke down.
    pub joint: usize,
}

impl RobotModel {
    /// Writes `M(q)` (n×n, row-major, kg·m² or kg) into `out`, `q` set on `ws`.
    pub fn mass_matrix(&self, ws: &mut Workspace, out: &mut [f64]) {
        let n = self.dof();
        let (mut unit, mut col, zero) = (take(&mut ws.unit), take(&mut ws.col), take(&mut ws.zero));
        for k in 0..n {
            unit.iter_mut().enumerate().for_each(|(i, x)| *x = if i == k { 1.0 } else { 0.0 });
            self.rnea(ws, &zero, &unit, false, &mut col);
            for i in 0..n {
                out[i * n + k] = col[i];
            }
        }
        (ws.unit, ws.col, ws.zero) = (unit, col, zero);
    }

    /// Writes the joint accelerations `q̈` (rad/s²) for torques `tau` at speeds `qd`, `q` set
    /// on `ws`: `M q̈ = τ − (C q̇ + g) − D q̇ − F_c sign(q̇)`, with the URDF's damping and
    /// friction.
    pub fn forward_dynamics(
        &self,
        ws: &mut Workspace,
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), SingularMass> {
        let mut mass = take(&mut ws.mass);
        self.mass_matrix(ws, &mut mass);
        let zero = take(&mut ws.zero);
        self.rnea(ws, qd, &zero, true, qdd);
        ws.zero = zero;
        for (i, j) in self.joints.iter().enumerate() {
            qdd[i] = tau[i] - qdd[i] - j.limits.damping * qd[i] - j.limits.friction * sign(qd[i]);
        }
        let result = cholesky_solve(&mut mass, self.dof(), qdd);
        ws.mass = mass;
        result
    }
}

/// `sign(x)` with `sign(0) = 0` (Coulomb friction at rest is not modelled).
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Solves `A x = b` in place (`A` n×n symmetric positive definite, row-major, overwritten by
/// its Cholesky factor; `b` overwritten by `x`).
fn cholesky_solve(a: &mut [f64], n: usize, b: &mut [f64]) -> Result<(), SingularMass> {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d.is_nan() || d <= 0.0 {
            return Err(SingularMass { joint: j + 1 });
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let s: f64 = (0..i).map(|k| a[i * n + k] * b[k]).sum();
        b[i] = (b[i] - s) / a[i * n + i];
    }
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|k| a[k * n + i] * b[k]).sum();
        b[i] = (b[i] - s) / a[i * n + i];
    }
    Ok(())
}

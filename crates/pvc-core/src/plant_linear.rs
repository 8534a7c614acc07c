//! The plant of a linear dynamics model `M q̈ + D q̇ = τ` (full, non-diagonal `M`, `D`),
//! discretised exactly under a zero-order hold: with the state `x = (q, q̇)` (rad, rad/s),
//!
//! ```text
//! ẋ = A x + B τ,   A = [0  I; 0  −M⁻¹D],   B = [0; M⁻¹]
//! x_{k+1} = Φ x_k + Γ τ_k,   Φ = e^{A h},   Γ = ∫₀ʰ e^{A t} dt B
//! ```
//!
//! `Φ` and `Γ` are computed offline by the caller (a matrix exponential needs more linear
//! algebra than this crate carries: `pvc_opt::sim_models::linear_plant` computes them with
//! nalgebra) and handed over as row-major tables. The step itself is two small matrix-vector
//! products, allocation-free. The input is saturated at the torque limits; measurements may
//! carry seeded Gaussian noise.

// Row-major matrix loops read like the equations.
#![allow(clippy::needless_range_loop)]

use crate::plant::{check_len, Plant, PlantError};
use crate::plant_noise::MeasurementNoise;
use crate::plant_saturation::Saturation;
use crate::pvc::MAX_DOF;

const MAX_STATE: usize = 2 * MAX_DOF;

/// A discrete linear plant `x_{k+1} = Φ x_k + Γ τ_k` on `x = (q, q̇)`, valid for one period
/// `h` (see the module docs).
#[derive(Clone, Debug)]
pub struct LinearPlant {
    n: usize,
    h: f64,
    /// `Φ`, 2n × 2n row-major (stride `2n`).
    phi: [f64; MAX_STATE * MAX_STATE],
    /// `Γ`, 2n × n row-major (stride `n`).
    gamma: [f64; MAX_STATE * MAX_DOF],
    x: [f64; MAX_STATE],
    saturation: Saturation,
    noise: Option<MeasurementNoise>,
    refused_steps: u64,
}

impl LinearPlant {
    /// From the exact discretisation `Φ` (`2n × 2n`, row-major) and `Γ` (`2n × n`,
    /// row-major) for the period `h` (s), starting at `q0` (rad), `qd0` (rad/s).
    pub fn new(phi: &[f64], gamma: &[f64], h: f64, q0: &[f64], qd0: &[f64]) -> Result<Self, PlantError> {
        let n = q0.len();
        check_len(n, n)?;
        check_len(n, qd0.len())?;
        if phi.len() != 4 * n * n {
            return Err(PlantError::Dimension { expected: 4 * n * n, got: phi.len() });
        }
        if gamma.len() != 2 * n * n {
            return Err(PlantError::Dimension { expected: 2 * n * n, got: gamma.len() });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(PlantError::Period);
        }
        let mut p = Self {
            n,
            h,
            phi: [0.0; MAX_STATE * MAX_STATE],
            gamma: [0.0; MAX_STATE * MAX_DOF],
            x: [0.0; MAX_STATE],
            saturation: Saturation::NONE,
            noise: None,
            refused_steps: 0,
        };
        copy_finite(phi, 2 * n, &mut p.phi)?;
        copy_finite(gamma, n, &mut p.gamma)?;
        for j in 0..n {
            if !(q0[j].is_finite() && qd0[j].is_finite()) {
                return Err(PlantError::Value { joint: j });
            }
            p.x[j] = q0[j];
            p.x[n + j] = qd0[j];
        }
        Ok(p)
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

    /// The period `h` (s) that `Φ`, `Γ` were computed for.
    pub fn period(&self) -> f64 {
        self.h
    }

    /// Steps refused because they asked for another period than [`period`](Self::period)
    /// (the state is then left unchanged: `Φ`, `Γ` hold for one `h` only).
    pub fn refused_steps(&self) -> u64 {
        self.refused_steps
    }
}

/// Copies a row-major table of `cols` columns, refusing a non-finite entry.
fn copy_finite(src: &[f64], cols: usize, dst: &mut [f64]) -> Result<(), PlantError> {
    for (i, &v) in src.iter().enumerate() {
        if !v.is_finite() {
            return Err(PlantError::Matrix { row: i / cols, col: i % cols });
        }
        dst[i] = v;
    }
    Ok(())
}

impl Plant for LinearPlant {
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
        q[..n].copy_from_slice(&self.x[..n]);
        qd[..n].copy_from_slice(&self.x[self.n..self.n + n]);
    }

    fn step(&mut self, input: &[f64], h: f64) {
        if h.to_bits() != self.h.to_bits() {
            self.refused_steps += 1;
            return;
        }
        let (n, m) = (self.n, 2 * self.n);
        let mut tau = [0.0; MAX_DOF];
        for j in 0..n {
            tau[j] = self.saturation.apply(j, input.get(j).copied().unwrap_or(0.0));
        }
        let mut next = [0.0; MAX_STATE];
        for i in 0..m {
            let free: f64 = (0..m).map(|k| self.phi[i * m + k] * self.x[k]).sum();
            let forced: f64 = (0..n).map(|j| self.gamma[i * n + j] * tau[j]).sum();
            next[i] = free + forced;
        }
        // an infinite limit with an infinite input could not stay finite: keep the state
        if next[..m].iter().all(|v| v.is_finite()) {
            self.x[..m].copy_from_slice(&next[..m]);
        }
    }
}

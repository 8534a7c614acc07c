//! The plant of a problem with joint limits only: each joint a double integrator `q̈ = g u`,
//! input `u` the commanded joint acceleration (rad/s²), discretised exactly under a
//! zero-order hold. `g = 1` is the nominal joint; `g ≠ 1` is a model error (a joint 20 %
//! heavier than planned reaches only `g = 1/1.2` of the commanded acceleration).
//!
//! The input is saturated at the acceleration limits (the same limits the PVC keeps `u`
//! within), and measurements may carry seeded Gaussian noise.

// Joint-indexed loops over several parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use crate::plant::{check_len, Plant, PlantError};
use crate::plant_noise::MeasurementNoise;
use crate::plant_saturation::Saturation;
use crate::pvc::MAX_DOF;

/// Joints `q̈_j = g_j u_j`, exactly discretised: with `u` held over `[0, h]`,
///
/// ```text
/// q(h) = q0 + q̇0 h + g u h²/2,    q̇(h) = q̇0 + g u h
/// ```
///
/// ```
/// use pvc_core::plant::Plant;
/// use pvc_core::plant_double_integrator::DoubleIntegratorPlant;
///
/// let mut p = DoubleIntegratorPlant::new(&[0.0], &[0.0]).unwrap();
/// p.step(&[2.0], 0.5); // q = 2·0.5²/2, q̇ = 2·0.5
/// let (mut q, mut qd) = ([0.0], [0.0]);
/// p.state(&mut q, &mut qd);
/// assert_eq!((q[0], qd[0]), (0.25, 1.0));
/// ```
#[derive(Clone, Debug)]
pub struct DoubleIntegratorPlant {
    n: usize,
    gain: [f64; MAX_DOF],
    saturation: Saturation,
    q: [f64; MAX_DOF],
    qd: [f64; MAX_DOF],
    noise: Option<MeasurementNoise>,
}

impl DoubleIntegratorPlant {
    /// Joints starting at `q0` (rad) with velocities `qd0` (rad/s), nominal (`g = 1`), no
    /// saturation, no noise until set with the `with_*` methods.
    pub fn new(q0: &[f64], qd0: &[f64]) -> Result<Self, PlantError> {
        let n = q0.len();
        check_len(n, n)?;
        check_len(n, qd0.len())?;
        let mut p = Self {
            n,
            gain: [1.0; MAX_DOF],
            saturation: Saturation::NONE,
            q: [0.0; MAX_DOF],
            qd: [0.0; MAX_DOF],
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

    /// Model error: joint `j` accelerates by `factor[j] · u_j` (finite, non-zero).
    pub fn with_gain_factors(mut self, factor: &[f64]) -> Result<Self, PlantError> {
        check_len(self.n, factor.len())?;
        for j in 0..self.n {
            if !factor[j].is_finite() || factor[j] == 0.0 {
                return Err(PlantError::Gain { joint: j });
            }
            self.gain[j] = factor[j];
        }
        Ok(self)
    }

    /// Saturates the commanded acceleration of joint `j` to `[min[j], max[j]]` (rad/s²).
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
}

impl Plant for DoubleIntegratorPlant {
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
        for j in 0..self.n.min(input.len()) {
            let acc = self.gain[j] * self.saturation.apply(j, input[j]);
            let (q, qd) = (self.q[j] + h * self.qd[j] + 0.5 * h * h * acc, self.qd[j] + h * acc);
            // an infinite limit with an infinite input could not stay finite: keep the joint
            if q.is_finite() && qd.is_finite() {
                self.q[j] = q;
                self.qd[j] = qd;
            }
        }
    }
}

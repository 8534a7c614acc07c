//! Seeded Gaussian measurement noise, shared by every plant: per-joint standard deviations
//! on the measured angles (rad) and velocities (rad/s), drawn from a deterministic [`Rng`]
//! (same seed → same bits). Not here: process noise or disturbances.

use crate::plant::PlantError;
use crate::pvc::MAX_DOF;
use crate::rng::Rng;

/// Gaussian measurement noise with standard deviations per joint, from a seeded [`Rng`].
#[derive(Clone, Debug)]
pub struct MeasurementNoise {
    n: usize,
    std_q: [f64; MAX_DOF],
    std_qd: [f64; MAX_DOF],
    rng: Rng,
}

impl MeasurementNoise {
    /// Noise with standard deviations `std_q` (rad) and `std_qd` (rad/s), one per joint
    /// (finite, `≥ 0`, same length `1..=MAX_DOF`), drawn from a generator seeded with `seed`.
    pub fn new(std_q: &[f64], std_qd: &[f64], seed: u64) -> Result<Self, PlantError> {
        let n = std_q.len();
        if n == 0 || n > MAX_DOF || std_qd.len() != n {
            return Err(PlantError::Dimension { expected: n, got: std_qd.len() });
        }
        let mut noise = Self { n, std_q: [0.0; MAX_DOF], std_qd: [0.0; MAX_DOF], rng: Rng::seed(seed) };
        let ok = |x: f64| x.is_finite() && x >= 0.0;
        for j in 0..n {
            if !(ok(std_q[j]) && ok(std_qd[j])) {
                return Err(PlantError::Value { joint: j });
            }
            noise.std_q[j] = std_q[j];
            noise.std_qd[j] = std_qd[j];
        }
        Ok(noise)
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Adds one draw per joint to the first entries of `q` (rad) and `qd` (rad/s).
    pub fn apply(&mut self, q: &mut [f64], qd: &mut [f64]) {
        let n = self.n.min(q.len()).min(qd.len());
        for j in 0..n {
            q[j] += self.std_q[j] * self.rng.normal();
            qd[j] += self.std_qd[j] * self.rng.normal();
        }
    }
}

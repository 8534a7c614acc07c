//! Actuator saturation shared by every plant: the input actually applied for a commanded one,
//! clamped per joint to `[min, max]` (±∞ allowed: no limit on that side), NaN applied as 0.

use crate::plant::PlantError;
use crate::pvc::MAX_DOF;

/// Per-joint input limits of an actuator (in the plant's input unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Saturation {
    min: [f64; MAX_DOF],
    max: [f64; MAX_DOF],
}

impl Saturation {
    /// No limit on any joint.
    pub const NONE: Self = Self { min: [f64::NEG_INFINITY; MAX_DOF], max: [f64::INFINITY; MAX_DOF] };

    /// Limits `min[j] ≤ u_j ≤ max[j]` for `n` joints (both slices of length `n`, no NaN,
    /// `min ≤ max`).
    pub fn new(n: usize, min: &[f64], max: &[f64]) -> Result<Self, PlantError> {
        crate::plant::check_len(n, min.len())?;
        crate::plant::check_len(n, max.len())?;
        let mut s = Self::NONE;
        for j in 0..n {
            if min[j].is_nan() || max[j].is_nan() || min[j] > max[j] {
                return Err(PlantError::InputLimits { joint: j });
            }
            s.min[j] = min[j];
            s.max[j] = max[j];
        }
        Ok(s)
    }

    /// The input applied at joint `j` for a commanded `u`: clamped to the limits, NaN → 0.
    pub fn apply(&self, j: usize, u: f64) -> f64 {
        if u.is_nan() || j >= MAX_DOF {
            return 0.0;
        }
        u.max(self.min[j]).min(self.max[j])
    }
}

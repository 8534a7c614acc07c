//! Plants: what the closed loop simulates in place of a robot.
//!
//! [`Plant`] is the boundary: it steps `(q, q̇)` under an input held for one period and
//! reports (possibly noisy) measurements. [`JointPlant`] is the thesis's model (eq. 4.5,
//! table 4.2): each joint `G_i(s) = K_i / ((T_i s + 1) s)` from the input `u_i` (a velocity
//! reference, rad/s) to the joint angle `q_i` (rad), i.e. `T_i q̈_i + q̇_i = K_i u_i`,
//! discretised **exactly** under a zero-order hold (closed-form `e^{−h/T}` terms, not an
//! integration scheme), with per-joint model-error factors on `K_i` (thesis Simulation 4),
//! actuator saturation of the input and seeded Gaussian measurement noise.
//!
//! The other plants live in their own files: [`DoubleIntegratorPlant`](crate::plant_double_integrator)
//! (joint limits only), [`LinearPlant`](crate::plant_linear) (`M q̈ + D q̇ = τ`),
//! [`RigidBodyPlant`](crate::plant_rigid_body) (any forward dynamics, RK4; unmodelled friction
//! with [`plant_friction`](crate::plant_friction)); shared parts in
//! [`plant_noise`](crate::plant_noise) and [`plant_saturation`](crate::plant_saturation).

// Joint-indexed loops over several parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use crate::plant_noise::MeasurementNoise;
use crate::plant_saturation::Saturation;
use crate::pvc::MAX_DOF;

/// A simulated process stepped at the control period.
pub trait Plant {
    /// Number of joints `n` (≤ [`MAX_DOF`]).
    fn dof(&self) -> usize;
    /// Writes the measured positions (rad) and velocities (rad/s) into the first `n` entries.
    /// Measurement noise, if any, is drawn here, once per call.
    fn measure(&mut self, q: &mut [f64], qd: &mut [f64]);
    /// Writes the true (noise-free) state.
    fn state(&self, q: &mut [f64], qd: &mut [f64]);
    /// Applies `input` (first `n` entries), held constant for `h` seconds, and advances the
    /// state by `h`. Non-finite inputs must not corrupt the state.
    fn step(&mut self, input: &[f64], h: f64);
}

/// Why a [`JointPlant`] could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlantError {
    /// No joint, more than [`MAX_DOF`], or two argument slices of different lengths.
    Dimension { expected: usize, got: usize },
    /// A gain `K_i` not finite and non-zero, at this joint.
    Gain { joint: usize },
    /// A time constant `T_i` not finite and positive, at this joint.
    TimeConstant { joint: usize },
    /// An input limit pair not finite with `min ≤ max` (±∞ allowed), at this joint.
    InputLimits { joint: usize },
    /// A non-finite initial state or a negative/non-finite noise level, at this joint.
    Value { joint: usize },
    /// A non-finite entry of a discretisation matrix (`Φ` or `Γ` of a linear plant), row and
    /// column from 0.
    Matrix { row: usize, col: usize },
    /// A period `h` or sub-step not finite and > 0 s, or a sub-step count of 0.
    Period,
}

impl core::fmt::Display for PlantError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::Dimension { expected, got } => {
                write!(f, "plant: expected {expected} joints (1..={MAX_DOF}), got {got}")
            }
            Self::Gain { joint } => write!(f, "plant: gain K of joint {joint} must be finite and non-zero"),
            Self::TimeConstant { joint } => {
                write!(f, "plant: time constant T of joint {joint} must be finite and > 0 s")
            }
            Self::InputLimits { joint } => write!(f, "plant: input limits of joint {joint} need min <= max"),
            Self::Value { joint } => write!(f, "plant: non-finite state or invalid noise level at joint {joint}"),
            Self::Matrix { row, col } => write!(f, "plant: discretisation matrix entry ({row}, {col}) is not finite"),
            Self::Period => write!(f, "plant: the period and sub-steps must be finite and > 0 s"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for PlantError {}

/// The thesis's joint models `K_i / ((T_i s + 1) s)` (eq. 4.5), exactly discretised.
///
/// State per joint: angle `q` (rad) and velocity `w = q̇` (rad/s). With the input `u` held
/// over `[0, h]` and `E = e^{−h/T}`:
///
/// ```text
/// w(h) = K u + (w0 − K u) E
/// q(h) = q0 + K u h + (w0 − K u) T (1 − E)
/// ```
///
/// the exact solution of `T ẇ + w = K u`, `q̇ = w`. The input is first saturated to
/// `[input_min, input_max]` (the actuator limits; a NaN input is applied as 0).
#[derive(Clone, Debug)]
pub struct JointPlant {
    n: usize,
    gain: [f64; MAX_DOF],
    time_constant: [f64; MAX_DOF],
    saturation: Saturation,
    q: [f64; MAX_DOF],
    qd: [f64; MAX_DOF],
    noise: Option<MeasurementNoise>,
    /// `h` the coefficients below were computed for (NaN: none yet).
    cached_h: f64,
    decay: [f64; MAX_DOF],
    one_minus_decay: [f64; MAX_DOF],
}

pub(crate) fn check_len(expected: usize, got: usize) -> Result<(), PlantError> {
    if got != expected || got == 0 || got > MAX_DOF {
        return Err(PlantError::Dimension { expected, got });
    }
    Ok(())
}

impl JointPlant {
    /// Joints with gains `K_i` (rad/s per input unit) and time constants `T_i` (s), at rest
    /// at `q0` (rad). No saturation and no noise until set with the `with_*` methods.
    pub fn new(gain: &[f64], time_constant: &[f64], q0: &[f64]) -> Result<Self, PlantError> {
        let n = gain.len();
        check_len(n, n)?;
        check_len(n, time_constant.len())?;
        check_len(n, q0.len())?;
        let mut p = Self {
            n,
            gain: [0.0; MAX_DOF],
            time_constant: [1.0; MAX_DOF],
            saturation: Saturation::NONE,
            q: [0.0; MAX_DOF],
            qd: [0.0; MAX_DOF],
            noise: None,
            cached_h: f64::NAN,
            decay: [0.0; MAX_DOF],
            one_minus_decay: [0.0; MAX_DOF],
        };
        for j in 0..n {
            if !gain[j].is_finite() || gain[j] == 0.0 {
                return Err(PlantError::Gain { joint: j });
            }
            if !(time_constant[j].is_finite() && time_constant[j] > 0.0) {
                return Err(PlantError::TimeConstant { joint: j });
            }
            if !q0[j].is_finite() {
                return Err(PlantError::Value { joint: j });
            }
            p.gain[j] = gain[j];
            p.time_constant[j] = time_constant[j];
            p.q[j] = q0[j];
        }
        Ok(p)
    }

    /// Multiplies each gain `K_i` by `factor[i]` (model error: the thesis's Simulation 4
    /// uses 0.8 on joint 1, so the real joint needs a larger input than the model says).
    pub fn with_gain_factors(mut self, factor: &[f64]) -> Result<Self, PlantError> {
        check_len(self.n, factor.len())?;
        for j in 0..self.n {
            let k = self.gain[j] * factor[j];
            if !k.is_finite() || k == 0.0 {
                return Err(PlantError::Gain { joint: j });
            }
            self.gain[j] = k;
        }
        Ok(self)
    }

    /// Saturates the input of joint `i` to `[min[i], max[i]]` (actuator limits).
    pub fn with_input_limits(mut self, min: &[f64], max: &[f64]) -> Result<Self, PlantError> {
        self.saturation = Saturation::new(self.n, min, max)?;
        Ok(self)
    }

    /// Adds Gaussian measurement noise with standard deviations `std_q` (rad) and `std_qd`
    /// (rad/s) per joint, drawn from a generator seeded with `seed`.
    pub fn with_noise(mut self, std_q: &[f64], std_qd: &[f64], seed: u64) -> Result<Self, PlantError> {
        check_len(self.n, std_q.len())?;
        self.noise = Some(MeasurementNoise::new(std_q, std_qd, seed)?);
        Ok(self)
    }

    /// The effective gains `K_i` (model-error factors applied).
    pub fn gains(&self) -> &[f64] {
        &self.gain[..self.n]
    }

    /// The input actually applied for a commanded `u` at joint `j`: saturated, NaN → 0.
    pub fn saturate(&self, j: usize, u: f64) -> f64 {
        self.saturation.apply(j, u)
    }

    fn update_coefficients(&mut self, h: f64) {
        if h.to_bits() == self.cached_h.to_bits() {
            return;
        }
        for j in 0..self.n {
            let x = -h / self.time_constant[j];
            self.decay[j] = libm::exp(x);
            self.one_minus_decay[j] = -libm::expm1(x);
        }
        self.cached_h = h;
    }
}

impl Plant for JointPlant {
    fn dof(&self) -> usize {
        self.n
    }

    fn measure(&mut self, q: &mut [f64], qd: &mut [f64]) {
        let n = self.n.min(q.len()).min(qd.len());
        q[..n].copy_from_slice(&self.q[..n]);
        qd[..n].copy_from_slice(&self.qd[..n]);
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
        self.update_coefficients(h);
        for j in 0..self.n.min(input.len()) {
            let ku = self.gain[j] * self.saturate(j, input[j]);
            let dw = self.qd[j] - ku;
            let (q, w) =
                (self.q[j] + ku * h + dw * self.time_constant[j] * self.one_minus_decay[j], ku + dw * self.decay[j]);
            // Saturated inputs keep the state finite; an infinite limit with an infinite
            // input could not, so such a step leaves the joint unchanged.
            if q.is_finite() && w.is_finite() {
                self.q[j] = q;
                self.qd[j] = w;
            }
        }
    }
}

//! The thesis's IRB140 setup in one place (§4.1, §4.3, §4.5, table 4.2): joint models, input
//! limits, controller gains, and [`standard_loop`], which composes the thesis controller, the
//! thesis plant, the IRB140 kinematics and a PVC into a ready [`ClosedLoop`].
//!
//! Units: the input `u_i` is the joint's velocity reference (rad/s, the thesis's models have
//! `T q̈ + q̇ = K u`), so `K` is dimensionless and the limits are in rad/s.

// Joint-indexed loops over several parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use crate::closed_loop::{ClosedLoop, HintedPath, LoopError, LoopSettings};
use crate::controller::{PidGains, ThesisController};
use crate::kinematics::Irb140;
use crate::plant::JointPlant;
use crate::profile::Profile;
use crate::pvc::{Pvc, PvcSettings};

/// Joint model gains `K_i` (table 4.2).
pub const GAIN: [f64; 6] = [1.031, 1.077, 1.061, 1.051, 1.062, 1.062];

/// Joint model time constants `T_i` (s) (table 4.2, `T × 10²` = 1.907 … 1.745).
pub const TIME_CONSTANT: [f64; 6] = [0.01907, 0.02043, 0.01913, 0.01716, 0.01791, 0.01745];

/// ABB's maximum joint speeds of the IRB140 (rad/s), the thesis's reference for the limits
/// (200, 200, 260, 360, 360, 450 °/s, as the thesis rounds them in listing D.3).
#[allow(clippy::approx_constant)]
pub const MAX_JOINT_SPEED: [f64; 6] = [3.49, 3.49, 4.53, 6.28, 6.28, 7.85];

/// The thesis limits the inputs to 5 % of [`MAX_JOINT_SPEED`] (§4.3, listing D.3).
pub const INPUT_LIMIT_FRACTION: f64 = 0.05;

/// `τmax_i = 0.05 · q̇max_i` (rad/s); `τmin = −τmax`.
pub fn input_limit() -> [f64; 6] {
    MAX_JOINT_SPEED.map(|v| v * INPUT_LIMIT_FRACTION)
}

/// The PID gains of §4.5: `K^P = 20`, `K^I = 1`, `K^V = 0.5` (joints 1–3), 0.3 (joints 4–6).
pub fn pid_gains() -> [PidGains; 6] {
    let g = |kv| PidGains { kp: 20.0, ki: 1.0, kv };
    [g(0.5), g(0.5), g(0.5), g(0.3), g(0.3), g(0.3)]
}

/// What varies between the thesis's simulations besides the PVC settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Irb140Options {
    /// Joint model gains `K_i` of the controller and (before `gain_factors`) the plant.
    /// Default [`GAIN`] (table 4.2); set them to the optimiser's model for a run without
    /// model error.
    pub gain: [f64; 6],
    /// Joint model time constants `T_i` (s) of the controller and the plant. Default
    /// [`TIME_CONSTANT`].
    pub time_constant: [f64; 6],
    /// Factors on the plant's gains `K_i` (model error; Simulation 4: `[0.8, 1, 1, 1, 1, 1]`).
    pub gain_factors: [f64; 6],
    /// Measurement noise standard deviations: positions (rad) and velocities (rad/s).
    pub noise_std: (f64, f64),
    /// Seed of the measurement noise.
    pub seed: u64,
    /// Compute the TCP error with the IRB140 kinematics each period (two forward kinematics:
    /// more than half of a period's CPU time, see `benches/README.md`). Default true.
    pub tcp_error: bool,
    /// Time limit, settling time and `T*` of the run.
    pub loop_settings: LoopSettings,
}

impl Default for Irb140Options {
    fn default() -> Self {
        Self {
            gain: GAIN,
            time_constant: TIME_CONSTANT,
            gain_factors: [1.0; 6],
            noise_std: (0.0, 0.0),
            seed: 0,
            tcp_error: true,
            loop_settings: LoopSettings::default(),
        }
    }
}

/// Why [`standard_loop`] could not build its parts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SetupError {
    /// The controller rejected its parameters (not with the thesis's constants).
    Controller(crate::controller::ControllerError),
    /// The plant rejected a gain factor or noise level.
    Plant(crate::plant::PlantError),
    /// The PVC rejected its settings or the profile's range.
    Pvc(crate::pvc::PvcError),
    /// The loop rejected the composition.
    Loop(LoopError),
    /// The path does not have six joints.
    Dof(usize),
}

impl core::fmt::Display for SetupError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Controller(e) => write!(f, "IRB140 setup: {e}"),
            Self::Plant(e) => write!(f, "IRB140 setup: {e}"),
            Self::Pvc(e) => write!(f, "IRB140 setup: {e}"),
            Self::Loop(e) => write!(f, "IRB140 setup: {e}"),
            Self::Dof(n) => write!(f, "IRB140 setup: the path has {n} joints, the IRB140 six"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for SetupError {}

/// The standard loop: thesis controller (models `gain`, `time_constant`, §4.5 gains) → PVC with `pvc`
/// settings → thesis plant (models × `gain_factors`, saturated at the input limits, noise),
/// starting at rest at `f(s0)`, with IRB140 kinematics for the TCP error.
pub fn standard_loop<'a, P: HintedPath>(
    path: &'a P,
    profile: Profile<'a>,
    pvc: PvcSettings,
    options: &Irb140Options,
) -> Result<ClosedLoop<'a, P, ThesisController, JointPlant, Irb140>, SetupError> {
    if path.dof() != 6 {
        return Err(SetupError::Dof(path.dof()));
    }
    let (s0, _) = profile.s_range();
    let (mut q0, mut dq, mut ddq) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    path.eval(s0, &mut q0, &mut dq, &mut ddq);
    let hi = input_limit();
    let lo = hi.map(|x| -x);
    let controller =
        ThesisController::new(&options.gain, &options.time_constant, &pid_gains()).map_err(SetupError::Controller)?;
    let (sq, sqd) = options.noise_std;
    let plant = JointPlant::new(&options.gain, &options.time_constant, &q0)
        .and_then(|p| p.with_gain_factors(&options.gain_factors))
        .and_then(|p| p.with_input_limits(&lo, &hi))
        .and_then(|p| if sq > 0.0 || sqd > 0.0 { p.with_noise(&[sq; 6], &[sqd; 6], options.seed) } else { Ok(p) })
        .map_err(SetupError::Plant)?;
    let pvc = Pvc::new(pvc, profile.s_range()).map_err(SetupError::Pvc)?;
    let kinematics = if options.tcp_error { Some(Irb140::default()) } else { None };
    ClosedLoop::new(pvc, profile, path, controller, plant, kinematics, &lo, &hi, options.loop_settings)
        .map_err(SetupError::Loop)
}

//! Ready closed loops `PVC → controller → plant` for each model, starting at rest at
//! `f(s0)`: what a face (CLI, Python) calls to simulate a solved problem.
//!
//! Each takes the path and profile (borrowed, as `ClosedLoop` does), the PVC settings (their
//! `h` is the plant's period), the model the planner used (the controller's) and the model
//! of the simulated robot (the plant's; model errors live there), and [`SimOptions`].

use nalgebra::DMatrix;
use pvc_core::closed_loop::{ClosedLoop, HintedPath, LoopSettings};
use pvc_core::controller_computed_torque::{LinearComputedTorque, TrackingGains, DEFAULT_BANDWIDTH};
use pvc_core::kinematics::ForwardKinematics;
use pvc_core::plant_double_integrator::DoubleIntegratorPlant;
use pvc_core::plant_linear::LinearPlant;
use pvc_core::plant_rigid_body::{ForwardDynamics, RigidBodyPlant, DEFAULT_SUBSTEPS};
use pvc_core::profile::Profile;
use pvc_core::pvc::{Pvc, PvcSettings};

use super::{linear_controller, linear_plant, ComputedTorque, SimModelError};
use crate::models::{AccelerationLimits, RigidBodyDynamics};

/// Seeded Gaussian measurement noise: standard deviations per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseSpec {
    /// On the measured angles (rad).
    pub std_q: Vec<f64>,
    /// On the measured velocities (rad/s).
    pub std_qd: Vec<f64>,
    /// Seed of the generator.
    pub seed: u64,
}

/// What a simulation needs besides the models.
#[derive(Clone, Debug, PartialEq)]
pub struct SimOptions {
    /// Bandwidth `ω` (rad/s) of the critically damped feedback `K_P = ω²`, `K_V = 2ω`.
    /// Default [`DEFAULT_BANDWIDTH`].
    pub bandwidth: f64,
    /// Measurement noise; default none.
    pub noise: Option<NoiseSpec>,
    /// RK4 sub-steps per period of the rigid-body plant. Default [`DEFAULT_SUBSTEPS`].
    pub substeps: u32,
    /// Time limit, settling time, `T*`.
    pub loop_settings: LoopSettings,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            bandwidth: DEFAULT_BANDWIDTH,
            noise: None,
            substeps: DEFAULT_SUBSTEPS,
            loop_settings: LoopSettings::default(),
        }
    }
}

/// The loop of [`joint_limits_loop`].
pub type JointLimitsLoop<'a, P, K> = ClosedLoop<'a, P, LinearComputedTorque, DoubleIntegratorPlant, K>;
/// The loop of [`linear_loop`].
pub type LinearLoop<'a, P, K> = ClosedLoop<'a, P, LinearComputedTorque, LinearPlant, K>;
/// The loop of [`rigid_body_loop`].
pub type RigidBodyLoop<'a, P, R, F, K> = ClosedLoop<'a, P, ComputedTorque<R>, RigidBodyPlant<F>, K>;

/// `f(s0)`, the start of the path at rest.
fn start<P: HintedPath>(path: &P, profile: &Profile<'_>) -> Vec<f64> {
    let n = path.dof();
    let (mut q0, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    path.eval(profile.s_range().0, &mut q0, &mut dq, &mut ddq);
    q0
}

fn noise_of(options: &SimOptions) -> Option<(&[f64], &[f64], u64)> {
    options.noise.as_ref().map(|n| (n.std_q.as_slice(), n.std_qd.as_slice(), n.seed))
}

#[allow(clippy::too_many_arguments)]
fn compose<'a, P, C, G, K>(
    path: &'a P,
    profile: Profile<'a>,
    pvc: PvcSettings,
    controller: C,
    plant: G,
    kinematics: Option<K>,
    tau: (&[f64], &[f64]),
    options: &SimOptions,
) -> Result<ClosedLoop<'a, P, C, G, K>, SimModelError>
where
    P: HintedPath,
    C: pvc_core::controller::Controller,
    G: pvc_core::plant::Plant,
    K: ForwardKinematics,
{
    let pvc = Pvc::new(pvc, profile.s_range()).map_err(SimModelError::Pvc)?;
    ClosedLoop::new(pvc, profile, path, controller, plant, kinematics, tau.0, tau.1, options.loop_settings)
        .map_err(SimModelError::Loop)
}

/// Joint limits only: each joint a double integrator `q̈ = g u` (`gain_factors` `g`, 1 =
/// nominal, `1/1.2` = 20 % heavier than planned) saturated at the acceleration limits, PD +
/// feed-forward control, the acceleration limits as the PVC's input bounds.
pub fn joint_limits_loop<'a, P: HintedPath, K: ForwardKinematics>(
    path: &'a P,
    profile: Profile<'a>,
    pvc: PvcSettings,
    limits: &AccelerationLimits,
    gain_factors: &[f64],
    kinematics: Option<K>,
    options: &SimOptions,
) -> Result<JointLimitsLoop<'a, P, K>, SimModelError> {
    let q0 = start(path, &profile);
    let gains = TrackingGains::critically_damped(q0.len(), options.bandwidth)?;
    let mut plant = DoubleIntegratorPlant::new(&q0, &vec![0.0; q0.len()])?
        .with_gain_factors(gain_factors)?
        .with_input_limits(&limits.qdd_min, &limits.qdd_max)?;
    if let Some((q, qd, seed)) = noise_of(options) {
        plant = plant.with_noise(q, qd, seed)?;
    }
    let controller = LinearComputedTorque::double_integrator(gains);
    compose(path, profile, pvc, controller, plant, kinematics, (&limits.qdd_min, &limits.qdd_max), options)
}

/// Linear dynamics `M q̈ + D q̇ = τ`: the plant `(plant_m, plant_d)` discretised exactly,
/// computed torque with the planner's `(m, d)`, `τ` within `[tau_min, tau_max]` (N·m).
#[allow(clippy::too_many_arguments)]
pub fn linear_loop<'a, P: HintedPath, K: ForwardKinematics>(
    path: &'a P,
    profile: Profile<'a>,
    pvc: PvcSettings,
    (m, d): (&DMatrix<f64>, &DMatrix<f64>),
    (plant_m, plant_d): (&DMatrix<f64>, &DMatrix<f64>),
    (tau_min, tau_max): (&[f64], &[f64]),
    kinematics: Option<K>,
    options: &SimOptions,
) -> Result<LinearLoop<'a, P, K>, SimModelError> {
    let q0 = start(path, &profile);
    let gains = TrackingGains::critically_damped(q0.len(), options.bandwidth)?;
    let mut plant = linear_plant(plant_m, plant_d, pvc.h, &q0, tau_min, tau_max)?;
    if let Some((q, qd, seed)) = noise_of(options) {
        plant = plant.with_noise(q, qd, seed)?;
    }
    let controller = linear_controller(m, d, gains)?;
    compose(path, profile, pvc, controller, plant, kinematics, (tau_min, tau_max), options)
}

/// A rigid-body robot: the plant integrates `robot`'s forward dynamics with RK4
/// ([`SimOptions::substeps`] per period), computed torque with the planner's `model`, `τ`
/// within `[tau_min, tau_max]` (N·m).
#[allow(clippy::too_many_arguments)]
pub fn rigid_body_loop<'a, P, R, F, K>(
    path: &'a P,
    profile: Profile<'a>,
    pvc: PvcSettings,
    model: R,
    robot: F,
    (tau_min, tau_max): (&[f64], &[f64]),
    kinematics: Option<K>,
    options: &SimOptions,
) -> Result<RigidBodyLoop<'a, P, R, F, K>, SimModelError>
where
    P: HintedPath,
    R: RigidBodyDynamics,
    F: ForwardDynamics,
    K: ForwardKinematics,
{
    let q0 = start(path, &profile);
    let gains = TrackingGains::critically_damped(q0.len(), options.bandwidth)?;
    let mut plant = RigidBodyPlant::new(robot, &q0, &vec![0.0; q0.len()])?
        .with_substeps(options.substeps)?
        .with_input_limits(tau_min, tau_max)?;
    if let Some((q, qd, seed)) = noise_of(options) {
        plant = plant.with_noise(q, qd, seed)?;
    }
    let controller = ComputedTorque::new(model, gains)?;
    compose(path, profile, pvc, controller, plant, kinematics, (tau_min, tau_max), options)
}

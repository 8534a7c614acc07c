//! Which plant and controller simulate a problem's model, from `[simulate.plant]` and
//! `[simulate.controller]`, and the closed loop of each (see docs/problem-format.md,
//! "Simulate"):
//!
//! | model | plant | controller | PVC input bounds |
//! |---|---|---|---|
//! | joint limits only | double integrator `q̈ = g u` (exact) | PD + feed-forward | the acceleration limits |
//! | `joint_models`, or `linear` with diagonal `M`, `D` | `K/((T s + 1) s)` (exact ZOH) | the thesis's PID + feed-forward | the input limits |
//! | `linear` with coupled `M`, `D` | `M q̈ + D q̇ = τ` (exact ZOH) | computed torque | the input limits |
//! | URDF robot | rigid body, RK4 sub-steps | computed torque | the torque limits |
//!
//! Model errors and noise live in the plant; the controller uses the planner's model.

use std::sync::Arc;

use nalgebra::DMatrix;
use pvc_core::closed_loop::{ClosedLoop, HintedPath, LoopSettings, RunMetrics, Sink};
use pvc_core::controller::Controller;
use pvc_core::controller_computed_torque::{TrackingGains, DEFAULT_BANDWIDTH};
use pvc_core::kinematics::ForwardKinematics;
use pvc_core::plant::Plant;
use pvc_core::plant_rigid_body::{RigidBodyPlant, DEFAULT_SUBSTEPS, MAX_SUBSTEPS};
use pvc_core::profile::Profile;
use pvc_core::pvc::{Pvc, PvcSettings};
use pvc_opt::models::AccelerationLimits;
use pvc_opt::robot::RobotModel;
use pvc_opt::sim_models::{joint_limits_loop, linear_loop, NoiseSpec, SimOptions};

use crate::check::{gain_factor_ok, Checker, GAIN_FACTOR_RULE};
use crate::constraints::{Dynamics, Inputs, Lowered};
use crate::error::SpecError;
use crate::schema::SimulateSpec;
use crate::simulate::{joint_parameters, SetupError, SimOverrides, DEFAULT_GAIN_FACTOR};
use crate::simulate_robot::{RobotController, RobotErrors, RobotPlantModel, RobotTool};

/// Measurement noise: standard deviations of positions (rad) and velocities (rad/s), seed.
pub type Noise = Option<(Vec<f64>, Vec<f64>, u64)>;

/// The thesis's joint models `K_i/((T_i s + 1) s)` with model errors and noise.
#[derive(Clone, Debug, PartialEq)]
pub struct JointPlantSetup {
    /// Model gains `K_i` (the controller's; the plant's are times `gain_factor`).
    pub gain: Vec<f64>,
    /// Time constants `T_i` (s), > 0.
    pub time_constant: Vec<f64>,
    /// Factors on the plant's gains (dimensionless).
    pub gain_factor: Vec<f64>,
    /// Measurement noise.
    pub noise: Noise,
}

/// The simulated robot of each model.
#[derive(Clone, Debug)]
pub enum PlantSetup {
    /// The thesis's joint models (and a diagonal linear model, `K = 1/d`, `T = m/d`).
    JointModels(JointPlantSetup),
    /// Joint limits only: double integrators `q̈ = g u`, `u` within the acceleration limits.
    DoubleIntegrator {
        /// Factors `g` on the plant's accelerations (dimensionless, 1 = exact).
        gain_factor: Vec<f64>,
        /// Measurement noise.
        noise: Noise,
    },
    /// `M q̈ + D q̇ = τ` with full matrices (row-major `n × n`), discretised exactly.
    Linear {
        /// The planner's (and controller's) `M`.
        mass: Vec<f64>,
        /// The planner's `D`.
        damping: Vec<f64>,
        /// Factor on the plant's `M`.
        mass_factor: f64,
        /// Measurement noise.
        noise: Noise,
    },
    /// A URDF robot: rigid-body dynamics integrated by RK4.
    Robot {
        /// The planner's (and controller's) model.
        model: Arc<RobotModel>,
        /// How the simulated robot differs from it.
        errors: RobotErrors,
        /// RK4 sub-steps per control period.
        substeps: u32,
        /// Measurement noise.
        noise: Noise,
    },
}

impl PlantSetup {
    /// The model's name in messages.
    pub fn name(&self) -> &'static str {
        match self {
            PlantSetup::JointModels(_) => "joint models",
            PlantSetup::DoubleIntegrator { .. } => "double integrator (joint limits only)",
            PlantSetup::Linear { .. } => "linear M, D",
            PlantSetup::Robot { .. } => "URDF rigid body",
        }
    }
}

/// The plant of the problem's model, and the input bounds the PVC keeps.
pub(crate) fn plant(
    spec: &SimulateSpec,
    o: &SimOverrides,
    lowered: &Lowered,
    n: usize,
    ck: &Checker<'_>,
) -> Result<(PlantSetup, Inputs), SpecError> {
    let p = &spec.plant;
    let noise = noise(spec, n, ck)?;
    let is_robot = matches!(lowered.dynamics, Some(Dynamics::Robot { .. }));
    refuse_unless(is_robot, "simulate.plant.payload_mass", p.payload_mass.is_some(), "a URDF robot", ck)?;
    refuse_unless(is_robot, "simulate.plant.friction_factor", p.friction_factor.is_some(), "a URDF robot", ck)?;
    refuse_unless(is_robot, "simulate.plant.substeps", p.substeps.is_some(), "a URDF robot", ck)?;
    let inputs = || lowered.inputs.clone().ok_or_else(|| ck.error("constraint", "the model has no input limits"));
    let joint_like = lowered.dynamics.as_ref().and_then(joint_parameters);
    match (&lowered.dynamics, joint_like) {
        (Some(_), Some((gain, time_constant))) => {
            refuse_unless(false, "simulate.plant.mass_factor", p.mass_factor.is_some(), "a linear or URDF model", ck)?;
            let gain_factor = gain_factors(spec, o, n, ck)?;
            Ok((PlantSetup::JointModels(JointPlantSetup { gain, time_constant, gain_factor, noise }), inputs()?))
        }
        (Some(Dynamics::JointModels { time_constant, .. }), None) => {
            let j = time_constant.iter().position(|&t| t <= 0.0).unwrap_or(0);
            Err(ck.error("constraint", format!("q{}: the plant needs a time constant T > 0 s", j + 1)))
        }
        (Some(Dynamics::Linear { mass, damping }), None) => {
            refuse_gain_factor(spec, o, "a linear model (use simulate.plant.mass_factor)", ck)?;
            let mass_factor = mass_factor(spec, ck)?;
            let (mass, damping) = (mass.clone(), damping.clone());
            Ok((PlantSetup::Linear { mass, damping, mass_factor, noise }, inputs()?))
        }
        (Some(Dynamics::Robot { model }), None) => {
            refuse_gain_factor(spec, o, "a URDF robot (use simulate.plant.mass_factor or payload_mass)", ck)?;
            if model.dof() != n {
                let m = format!("the URDF robot has {} joints, the path {n}", model.dof());
                return Err(ck.error("constraint", m));
            }
            let errors = robot_errors(spec, ck)?;
            let substeps = p.substeps.unwrap_or(DEFAULT_SUBSTEPS);
            ck.count("simulate.plant.substeps", substeps as usize, 1, MAX_SUBSTEPS as usize)?;
            Ok((PlantSetup::Robot { model: model.clone(), errors, substeps, noise }, inputs()?))
        }
        (None, _) => {
            refuse_unless(false, "simulate.plant.mass_factor", p.mass_factor.is_some(), "a linear or URDF model", ck)?;
            let Some((lo, hi)) = lowered.accelerations.clone() else {
                let m = "a kinematic-only problem has no plant without joint acceleration limits: simulate needs an \
                         acceleration_limits constraint (the double integrators' input bounds), or a dynamics model";
                return Err(ck.error("constraint", m));
            };
            let gain_factor = gain_factors(spec, o, n, ck)?;
            let inputs = Inputs { min: lo, max: hi, unit: "rad/s²".into() };
            Ok((PlantSetup::DoubleIntegrator { gain_factor, noise }, inputs))
        }
    }
}

/// Refuses `key` when `given` and the model is not `applies` (it applies only to `what`).
fn refuse_unless(applies: bool, key: &str, given: bool, what: &str, ck: &Checker<'_>) -> Result<(), SpecError> {
    if given && !applies {
        return Err(ck.error(key, format!("applies only to {what}; the problem's model has no such parameter")));
    }
    Ok(())
}

fn refuse_gain_factor(spec: &SimulateSpec, o: &SimOverrides, model: &str, ck: &Checker<'_>) -> Result<(), SpecError> {
    if spec.plant.gain_factor.is_some() || !o.gain_factors.is_empty() {
        let m = format!("scales the gains of joint models and double integrators; it does not apply to {model}");
        return Err(ck.error("simulate.plant.gain_factor", m));
    }
    Ok(())
}

fn gain_factors(spec: &SimulateSpec, o: &SimOverrides, n: usize, ck: &Checker<'_>) -> Result<Vec<f64>, SpecError> {
    let key = "simulate.plant.gain_factor";
    let mut gain_factor = ck.per_joint(key, spec.plant.gain_factor.as_deref(), n, |_| DEFAULT_GAIN_FACTOR)?;
    for &(j, f) in &o.gain_factors {
        if j == 0 || j > n {
            return Err(ck.error(key, format!("q{j} does not exist; the path has q1…q{n}")));
        }
        gain_factor[j - 1] = f;
    }
    ck.each(key, &gain_factor, gain_factor_ok, GAIN_FACTOR_RULE)?;
    Ok(gain_factor)
}

fn mass_factor(spec: &SimulateSpec, ck: &Checker<'_>) -> Result<f64, SpecError> {
    ck.optional("simulate.plant.mass_factor", spec.plant.mass_factor, gain_factor_ok, GAIN_FACTOR_RULE)?;
    Ok(spec.plant.mass_factor.unwrap_or(RobotErrors::default().mass_factor))
}

fn robot_errors(spec: &SimulateSpec, ck: &Checker<'_>) -> Result<RobotErrors, SpecError> {
    let p = &spec.plant;
    ck.optional("simulate.plant.payload_mass", p.payload_mass, |x| x >= 0.0, "≥ 0 kg")?;
    ck.optional("simulate.plant.friction_factor", p.friction_factor, |x| x >= 0.0, "≥ 0")?;
    let d = RobotErrors::default();
    Ok(RobotErrors {
        mass_factor: mass_factor(spec, ck)?,
        payload_mass: p.payload_mass.unwrap_or(d.payload_mass),
        friction_factor: p.friction_factor.unwrap_or(d.friction_factor),
    })
}

fn noise(spec: &SimulateSpec, n: usize, ck: &Checker<'_>) -> Result<Noise, SpecError> {
    let p = &spec.plant;
    let nq = ck.per_joint("simulate.plant.noise_position", p.noise_position.as_deref(), n, |_| 0.0)?;
    let nqd = ck.per_joint("simulate.plant.noise_velocity", p.noise_velocity.as_deref(), n, |_| 0.0)?;
    for (key, v) in [("simulate.plant.noise_position", &nq), ("simulate.plant.noise_velocity", &nqd)] {
        if let Some(j) = v.iter().position(|&x| x < 0.0) {
            return Err(ck.error(key, format!("q{}: a standard deviation must be ≥ 0", j + 1)));
        }
    }
    let seed = p.seed.unwrap_or(pvc_core::irb140::Irb140Options::default().seed);
    Ok(nq.iter().chain(&nqd).any(|&x| x > 0.0).then_some((nq, nqd, seed)))
}

/// The computed-torque controllers' bandwidth (rad/s), refused for the thesis's controller.
pub(crate) fn bandwidth(spec: &SimulateSpec, plant: &PlantSetup, ck: &Checker<'_>) -> Result<f64, SpecError> {
    let c = &spec.controller;
    let key = "simulate.controller.bandwidth";
    if let PlantSetup::JointModels(_) = plant {
        refuse_unless(false, key, c.bandwidth.is_some(), "computed-torque controllers (not joint models)", ck)?;
        return Ok(DEFAULT_BANDWIDTH);
    }
    for (k, given) in [("kp", &c.kp), ("ki", &c.ki), ("kv", &c.kv)] {
        let what = "the thesis's PID controller of joint models (use simulate.controller.bandwidth)";
        refuse_unless(false, &format!("simulate.controller.{k}"), given.is_some(), what, ck)?;
    }
    ck.optional(key, c.bandwidth, |x| x > 0.0, "> 0 rad/s")?;
    Ok(c.bandwidth.unwrap_or(DEFAULT_BANDWIDTH))
}

/// What the non-thesis loops share.
pub(crate) struct LoopParts<'a, 'p, P> {
    pub path: &'p P,
    pub profile: Profile<'p>,
    pub pvc: PvcSettings,
    pub inputs: &'a Inputs,
    pub bandwidth: f64,
    pub settings: LoopSettings,
}

fn options(bandwidth: f64, noise: &Noise, settings: LoopSettings, substeps: u32) -> SimOptions {
    let noise = noise.as_ref().map(|(q, qd, seed)| NoiseSpec { std_q: q.clone(), std_qd: qd.clone(), seed: *seed });
    SimOptions { bandwidth, noise, substeps, loop_settings: settings }
}

fn err(e: impl std::fmt::Display) -> SetupError {
    SetupError(e.to_string())
}

/// Runs `cl` to its end, `progress(σ)` after each period; stops early when it returns `false`.
pub(crate) fn drive<P, C, G, K, S>(
    mut cl: ClosedLoop<'_, P, C, G, K>,
    sink: &mut S,
    progress: &mut dyn FnMut(f64) -> bool,
) -> RunMetrics
where
    P: HintedPath,
    C: Controller,
    G: Plant,
    K: ForwardKinematics,
    S: Sink,
{
    while !cl.done() {
        cl.step(sink);
        if !progress(cl.pvc().sigma()) {
            break;
        }
    }
    *cl.metrics()
}

/// The double-integrator, linear and URDF loops (the thesis's is [`crate::SimSetup::run`]'s).
pub(crate) fn run_model<P: HintedPath, K: ForwardKinematics, S: Sink>(
    plant: &PlantSetup,
    parts: LoopParts<'_, '_, P>,
    kinematics: Option<K>,
    sink: &mut S,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<RunMetrics, SetupError> {
    let LoopParts { path, profile, pvc, inputs, bandwidth, settings } = parts;
    let tau = (inputs.min.as_slice(), inputs.max.as_slice());
    match plant {
        PlantSetup::JointModels(_) => Err(SetupError("the joint models run in SimSetup::run".into())),
        PlantSetup::DoubleIntegrator { gain_factor, noise } => {
            let limits = AccelerationLimits { qdd_min: inputs.min.clone(), qdd_max: inputs.max.clone() };
            let o = options(bandwidth, noise, settings, DEFAULT_SUBSTEPS);
            let cl = joint_limits_loop(path, profile, pvc, &limits, gain_factor, kinematics, &o).map_err(err)?;
            Ok(drive(cl, sink, progress))
        }
        PlantSetup::Linear { mass, damping, mass_factor, noise } => {
            let n = inputs.min.len();
            let m = DMatrix::from_row_slice(n, n, mass);
            let d = DMatrix::from_row_slice(n, n, damping);
            let real_m = &m * *mass_factor;
            let o = options(bandwidth, noise, settings, DEFAULT_SUBSTEPS);
            let cl = linear_loop(path, profile, pvc, (&m, &d), (&real_m, &d), tau, kinematics, &o).map_err(err)?;
            Ok(drive(cl, sink, progress))
        }
        PlantSetup::Robot { .. } => Err(SetupError("a URDF robot runs in run_robot".into())),
    }
}

/// The URDF robot's loop; the tool error from the URDF's tool frame unless `tool_error` is off.
pub(crate) fn run_robot<P: HintedPath, S: Sink>(
    plant: &PlantSetup,
    parts: LoopParts<'_, '_, P>,
    tool_error: bool,
    sink: &mut S,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<RunMetrics, SetupError> {
    let PlantSetup::Robot { model, errors, substeps, noise } = plant else {
        return Err(SetupError("not a URDF robot".into()));
    };
    let LoopParts { path, profile, pvc, inputs, bandwidth, settings } = parts;
    let n = model.dof();
    let (mut q0, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    path.eval(profile.s_range().0, &mut q0, &mut dq, &mut ddq);
    let mut robot = RigidBodyPlant::new(RobotPlantModel::new(errors.apply(model)), &q0, &vec![0.0; n])
        .and_then(|p| p.with_substeps(*substeps))
        .and_then(|p| p.with_input_limits(&inputs.min, &inputs.max))
        .map_err(err)?;
    if let Some((q, qd, seed)) = noise {
        robot = robot.with_noise(q, qd, *seed).map_err(err)?;
    }
    let gains = TrackingGains::critically_damped(n, bandwidth).map_err(err)?;
    let controller = RobotController::new((**model).clone(), gains);
    let tool = tool_error.then(|| RobotTool::new((**model).clone()));
    let pvc = Pvc::new(pvc, profile.s_range()).map_err(err)?;
    let cl = ClosedLoop::new(pvc, profile, path, controller, robot, tool, &inputs.min, &inputs.max, settings)
        .map_err(err)?;
    Ok(drive(cl, sink, progress))
}

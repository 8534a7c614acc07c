//! Every default of the problem format, by its dotted key, read from the Rust `Default`s it
//! comes from (pvc-opt's `SolveSettings`, `SmoothingSettings`, `RefinementSettings`;
//! pvc-core's `PvcSettings`, the thesis's PID gains): what docs/problem-format.md documents
//! and Python reports (`pvc.defaults()`), checked against each other by the tests.

use pvc_core::pvc::PvcSettings;
use pvc_opt::{RefinementSettings, SmoothingSettings, SolveSettings};

use crate::simulate::default_pid;

/// A default value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A number.
    Number(f64),
    /// A name (`auto`, `decelerate`, …).
    Name(&'static str),
    /// A switch.
    Bool(bool),
    /// No value (the feature is off).
    None,
}

/// `(dotted key, default)` for every key with a default.
pub fn defaults() -> Vec<(&'static str, Value)> {
    use Value::{Bool, Name, Number};
    let s = SolveSettings::default();
    let r = RefinementSettings::default();
    let m = SmoothingSettings::default();
    let p = PvcSettings::default();
    let robot = crate::simulate_robot::RobotErrors::default();
    let pid = default_pid(0);
    vec![
        ("grid.intervals", Number(s.intervals as f64)),
        ("grid.backend", Name(s.backend.as_str())),
        ("grid.discretisation", Name(s.discretisation.as_str())),
        ("grid.dense_factor", Number(s.dense_factor as f64)),
        ("grid.refinement.target", Number(r.target)),
        ("grid.refinement.max_rounds", Number(r.max_rounds as f64)),
        ("grid.refinement.max_intervals", Number(r.max_intervals as f64)),
        ("grid.error_estimate", Bool(s.error_estimate)),
        ("solver.scp_tolerance", Number(s.scp_tolerance)),
        ("solver.scp_max_iterations", Number(s.scp_max_iterations as f64)),
        ("solver.max_clarabel_iterations", Number(s.max_clarabel_iterations as f64)),
        ("solver.solver_tolerance", Number(s.solver_tolerance)),
        ("solver.accept_almost_solved", Bool(s.accept_almost_solved)),
        ("solver.feasibility_tolerance", Number(s.feasibility_tolerance)),
        ("smoothing.time_slack", Number(m.epsilon)),
        ("smoothing.weight_acceleration", Number(m.weight_acceleration)),
        ("smoothing.weight_input", Number(m.weight_input)),
        ("smoothing.max_iterations", Number(m.max_iterations as f64)),
        ("simulate.pvc.h", Number(p.h)),
        ("simulate.pvc.alpha", Number(p.alpha)),
        ("simulate.pvc.k", Number(p.k)),
        ("simulate.pvc.sfeps", Number(p.sfeps)),
        ("simulate.pvc.beta1_tolerance", Number(p.beta1_tolerance)),
        ("simulate.pvc.bounds_policy", Name(p.bounds_policy.as_str())),
        ("simulate.pvc.integrator", Name(p.integrator.as_str())),
        ("simulate.pvc.interpolation", Name(p.interpolation.as_str())),
        ("simulate.pvc.beta_filter_time_constant", p.beta_filter_time_constant.map_or(Value::None, Number)),
        ("simulate.pvc.stall_steps", Number(p.stall_steps as f64)),
        ("simulate.pvc.stall_speed", Number(p.stall_speed)),
        ("simulate.pvc.accel_limit", Number(p.accel_limit)),
        ("simulate.pvc.terminal_landing", Bool(p.terminal_landing)),
        ("simulate.controller.kp", Number(pid.kp)),
        ("simulate.controller.ki", Number(pid.ki)),
        ("simulate.controller.kv", Number(pid.kv)),
        ("simulate.controller.kv (q4 and after)", Number(default_pid(3).kv)),
        ("simulate.controller.bandwidth", Number(pvc_core::controller_computed_torque::DEFAULT_BANDWIDTH)),
        ("simulate.plant.gain_factor", Number(crate::simulate::DEFAULT_GAIN_FACTOR)),
        ("simulate.plant.mass_factor", Number(robot.mass_factor)),
        ("simulate.plant.payload_mass", Number(robot.payload_mass)),
        ("simulate.plant.friction_factor", Number(robot.friction_factor)),
        ("simulate.plant.substeps", Number(pvc_core::plant_rigid_body::DEFAULT_SUBSTEPS as f64)),
        ("simulate.plant.seed", Number(pvc_core::irb140::Irb140Options::default().seed as f64)),
        ("simulate.settle_time", Number(pvc_core::closed_loop::LoopSettings::default().settle_time)),
    ]
}

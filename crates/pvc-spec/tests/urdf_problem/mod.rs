//! A URDF problem on the bundled IRB140 (`examples/robots/irb140.urdf`, tool `tool0`) carrying a
//! payload, built as a [`Spec`] in Rust: the problem file gives the path and joint speeds, and
//! the robot (torque limits [`TAU_MAX`], `Dynamics::Robot`) is attached here, as
//! the `[robot]` table of the problem format will. Shared by `tests/simulate_urdf.rs` and
//! `examples/simulate_urdf.rs`.

use std::path::Path;
use std::sync::Arc;

use pvc_opt::robot::{RobotModel, ToolFrame, TorqueLimits};
use pvc_spec::simulate_robot::RobotErrors;
use pvc_spec::{Dynamics, Inputs, Spec};

/// The payload the planner assumes at the tool (kg).
pub const PAYLOAD: f64 = 5.0;

/// Torque limits (N·m), below the URDF's efforts so that the motion is torque-limited (the
/// gravity torques along the path peak at 103 N·m on q2 and 46 N·m on q3).
pub const TAU_MAX: [f64; 6] = [8.0, 120.0, 55.0, 2.0, 2.0, 1.0];

/// The path (rad) and joint speed limits (rad/s, the IRB140's), 150 grid intervals.
pub const PROBLEM: &str = r#"
name = "IRB140 URDF, 5 kg payload"

[path]
kind = "waypoints"
points = [
    [-0.4, 0.4, 0.3, 0.0, 0.87, 0.0],
    [0.2, 0.1, 0.6, 0.5, 0.5, 0.8],
    [0.9, 0.5, 0.1, 0.2, 1.0, 1.6],
]

[[constraint]]
kind = "velocity_limits"
max = [6.98, 6.98, 9.06, 12.56, 12.56, 15.7]

[grid]
intervals = 150
"#;

fn repo() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The IRB140 with [`PAYLOAD`] at its tool frame: the planner's (and controller's) model.
pub fn irb140() -> Arc<RobotModel> {
    let urdf = repo().join("examples/robots/irb140.urdf");
    let bare = RobotModel::from_urdf_file(urdf, &ToolFrame::link("tool0")).expect("bundled URDF");
    Arc::new(RobotErrors { payload_mass: PAYLOAD, ..RobotErrors::default() }.apply(&bare))
}

/// [`PROBLEM`] with `simulate` (a `[simulate…]` TOML text) and the robot attached.
pub fn spec(simulate: &str) -> Spec {
    let text = format!("{PROBLEM}\n{simulate}\n");
    let mut spec = Spec::parse(&text, &repo().join("urdf_problem.toml")).expect("problem");
    let model = irb140();
    let torque = TorqueLimits::new(model.clone(), TAU_MAX.to_vec()).expect("torque limits");
    let max = torque.tau_max().to_vec();
    spec.problem = spec.problem.clone().with(torque);
    spec.lowered.inputs = Some(Inputs { min: max.iter().map(|x| -x).collect(), max, unit: "N·m".into() });
    spec.lowered.dynamics = Some(Dynamics::Robot { model });
    spec
}

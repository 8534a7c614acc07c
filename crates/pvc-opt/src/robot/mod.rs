//! Any robot from its URDF: a rigid-body model of the serial chain from the root link to a
//! chosen tool frame, and the rows it gives the planner.
//!
//! - [`RobotModel`] (`model.rs`), loaded by [`RobotModel::from_urdf_file`] /
//!   [`RobotModel::from_urdf_str`] (`urdf.rs`, parsing by `urdf-rs`): revolute, continuous
//!   and prismatic joints on the chain; fixed joints merged; joints off the chain held at 0
//!   and merged ([`RobotModel::locked_joints`] lists them).
//! - Inverse dynamics by RNEA (`rnea.rs`), tool kinematics: pose, Jacobian, `J̇ q̇`
//!   (`kinematics.rs`), mass matrix and forward dynamics (`dynamics.rs`), all evaluated in a
//!   [`Workspace`] allocated once (`spatial.rs` holds the spatial algebra); inverse
//!   kinematics for Cartesian waypoints (`ik.rs`); the link frames for a 3D viewer
//!   (`frames.rs`).
//! - Rows: torque limits from inverse dynamics with the URDF's friction ([`TorqueLimits`],
//!   `torque.rs`), tool speed and acceleration limits ([`ToolSpeedLimit`],
//!   [`ToolAccelerationLimit`], `tool.rs`), joint velocity limits and ranges read from
//!   `<limit>` (`limits.rs`).
//!
//! Units: SI and radians; gravity `(0, 0, −9.81)` m/s² in the root frame.
//!
//! A welding-like task (`examples/weld_urdf.rs` prints its answer):
//!
//! ```no_run
//! use std::sync::Arc;
//! use pvc_opt::robot::{urdf_velocity_limits, RobotModel, ToolFrame, ToolSpeedLimit, TorqueLimits};
//! use pvc_opt::{solve, Problem, SolveSettings};
//!
//! let model = Arc::new(RobotModel::from_urdf_file("examples/robots/irb140.urdf", &ToolFrame::link("tool0"))?);
//! let q0 = [-0.4, 0.4, 0.3, 0.0, 0.87, 0.0];
//! let mut ws = model.workspace();
//! model.set_configuration(&mut ws, &q0);
//! let p = model.tool_position(&ws);
//! let seam = model.tool_line_path(&q0, [p.x, p.y + 0.4, p.z], 41)?; // 0.4 m along +y by IK
//! let problem = Problem::new(Arc::new(seam))
//!     .with(TorqueLimits::from_urdf(model.clone())?) // <limit effort>, <dynamics> friction
//!     .with(urdf_velocity_limits(&model)?) // <limit velocity>
//!     .with(ToolSpeedLimit::new(model.clone(), 0.1)?); // 0.1 m/s at the tool
//! let sol = solve(&problem, &SolveSettings::default())?;
//! println!("T = {} s", sol.traversal_time);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod dynamics;
mod error;
mod frames;
mod ik;
mod kinematics;
mod limits;
mod model;
mod rnea;
mod shared;
mod spatial;
mod tool;
mod torque;
mod urdf;

pub use dynamics::{sign, SingularMass};
pub use error::RobotError;
pub use frames::{LinkFrame, TOOL_FRAME};
pub use ik::{IkError, IK_MAX_ITERATIONS, MAX_LINE_WAYPOINTS};
pub use limits::{urdf_velocity_limits, JointRanges};
pub use model::{ChainJoint, JointLimits, JointMotion, RobotModel, Workspace, STANDARD_GRAVITY};
pub use spatial::{Force, Inertia, Motion, Placement};
pub use tool::{ToolAccelerationLimit, ToolSpeedLimit, NORM_POLYTOPE_SCALE};
pub use torque::TorqueLimits;
pub use urdf::{ToolFrame, MAX_CHAIN_JOINTS, MAX_URDF_BYTES};

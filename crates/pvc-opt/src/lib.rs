//! `pvc-opt`: the offline half of pvc — the time-optimal speed profile along a fixed path.
//!
//! Pipeline (DESIGN.md): path `f, f', f''` → grid `s_k` → constraint rows (models, limits)
//! → backend (Clarabel SOCP, reachability sweep) → `(s, b, a)` → checks → profile /
//! trajectory. Units are SI and radians throughout.
//!
//! The thesis's 2-axis example (eq. 2.8–2.11) in a few lines:
//!
//! ```no_run
//! use std::sync::Arc;
//! use pvc_opt::models::LinearDynamics;
//! use pvc_opt::path::Line;
//! use pvc_opt::{solve, Problem, SolveSettings};
//!
//! let line = Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap();
//! let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).unwrap();
//! let problem = Problem::new(Arc::new(line)).with(model); // rest to rest by default
//! let sol = solve(&problem, &SolveSettings::default()).unwrap();
//! println!("T = {} s, dense violation {:e}", sol.traversal_time, sol.check.dense_max);
//! let profile = sol.profile().unwrap(); // v1(s), v2(s) tables for the PVC
//! # let _ = profile;
//! ```
//!
//! Modules: [`models`] (dynamics and limits → rows), [`problem`] (path + constraints +
//! boundary speeds), [`solve`](mod@solve) (settings, backends, SCP, smoothing), [`solution`] (result and
//! its check), [`error`]; the SOCP itself is built in the private `socp` module, the convex
//! restrictions of SCP in `scp`, the smoothing objective in `smooth`, the checks in `check`;
//! `parallel` shares a grid's intervals out over the cores (the same answer on any number).

mod check;
pub mod chord;
pub mod error;
pub mod grid;
pub mod interval_time;
mod model_error;
pub mod models;
pub mod names;
mod parallel;
pub mod path;
pub mod path_grid;
pub mod plan_writer;
pub mod problem;
pub mod reach;
pub mod robot;
pub mod rows;
mod scp;
pub mod second_order;
pub mod sim_models;
mod smooth;
mod socp;
pub mod solution;
pub mod solve;
pub mod trajectory;

pub use error::{ModelError, SolveError};
pub use grid::{RefinementOutcome, RefinementReport, RefinementSettings};
pub use problem::Problem;
pub use solution::{BackendUsed, ConstraintCheck, Optimality, Solution, SolveStatus, SolverIterations};
pub use solve::{solve, solve_on_grid, Backend, Discretisation, SmoothingSettings, SolveSettings};

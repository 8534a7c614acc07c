//! `pvc-opt`: the offline half of pvc — the time-optimal speed profile along a fixed path.
//!
//! Pipeline (DESIGN.md): path `f, f', f''` → grid `s_k` → constraint rows (models, limits)
//! → backend (Clarabel SOCP, reachability sweep) → `(s, b, a)` → checks → profile /
//! trajectory. Units are SI and radians throughout.
//!
//! ```no_run
//! use std::sync::Arc;
//! use pvc_opt::{models::LinearDynamics, problem::Problem, solve::{solve, SolveSettings}};
//! # fn line() -> Arc<dyn pvc_core::path::PathEval + Send + Sync> { unimplemented!() }
//! let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).unwrap();
//! let problem = Problem::new(line()).with(model);
//! let sol = solve(&problem, &SolveSettings::default()).unwrap();
//! println!("T = {} s, dense violation {:e}", sol.traversal_time, sol.check.dense_max);
//! ```

mod check;
pub mod error;
pub mod models;
pub mod path;
pub mod problem;
pub mod reach;
pub mod rows;
mod scp;
mod smooth;
mod socp;
pub mod solution;
pub mod solve;
pub mod trajectory;

pub use error::{ModelError, SolveError};
pub use problem::Problem;
pub use solution::{BackendUsed, ConstraintCheck, Solution, SolveStatus, SolverIterations};
pub use solve::{solve, Backend, SmoothingSettings, SolveSettings};

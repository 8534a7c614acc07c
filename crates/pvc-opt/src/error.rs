//! Typed errors of the models and of the solver: what was wrong and where (joint, `s`, grid
//! index). Bad input is reported here, never by a panic.

pub use crate::model_error::ModelError;
use crate::rows::RowLabel;
use crate::solution::SolveStatus;

/// Why [`crate::solve::solve`] returned no solution.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// A constraint written for another number of joints than the path has.
    #[error("{constraint} is written for {found} joints but the path has {expected}")]
    DimensionMismatch { constraint: String, expected: usize, found: usize },
    /// A model or limit handed to the problem is inconsistent.
    #[error("{constraint}: {source}")]
    Model { constraint: String, source: ModelError },
    /// A setting out of its range (N < 1, a non-finite tolerance, …).
    #[error("invalid setting {name}: {reason}")]
    InvalidSettings { name: &'static str, reason: String },
    /// A boundary speed that is negative or not finite.
    #[error("boundary speed {name} = {value} 1/s must be finite and ≥ 0")]
    BoundarySpeed { name: &'static str, value: f64 },
    /// The path evaluated to a non-finite `f, f'` or `f''`, or the path range is not finite.
    #[error("path is not finite at s = {s}")]
    PathNonFinite { s: f64 },
    /// A row with a non-finite coefficient or bound, or with `lo ≥ hi`.
    #[error("bad row at s = {s} (grid index {index}), {label}: {reason}")]
    BadRow { s: f64, index: usize, label: RowLabel, reason: String },
    /// No speed profile satisfies the constraints: where, which row, why.
    #[error("infeasible at s = {s} (grid index {index}), {}: {reason}", label.map_or("the constraints".into(), |l| l.to_string()))]
    Infeasible { s: f64, index: usize, label: Option<RowLabel>, reason: String },
    /// Nothing limits the speed near this point: the minimum time is not attained.
    #[error("unbounded: nothing limits the speed at s = {s} (grid index {index})")]
    Unbounded { s: f64, index: usize },
    /// Clarabel stopped without a usable solution (iterations, numerics, infeasibility).
    #[error("Clarabel stopped with status {status:?} ({stage}, SCP iteration {scp_iteration}){hint}")]
    Solver { status: SolveStatus, stage: &'static str, scp_iteration: usize, hint: String },
    /// Clarabel refused the problem data (should not happen: a bug in pvc-opt).
    #[error("Clarabel rejected the problem data: {0}")]
    SolverSetup(String),
    /// The solver ended but the exact constraints do not hold at a collocation point.
    #[error("solution violates {label} at s = {s} (grid index {index}) by {violation:e} of the bound")]
    Violated { s: f64, index: usize, label: RowLabel, violation: f64 },
    /// The chosen backend cannot solve this problem.
    #[error("backend unavailable: {0}")]
    BackendUnavailable(String),
    /// The reachability backend, chosen explicitly, failed (its error says where and why).
    #[error("reachability backend: {0}")]
    Reach(crate::reach::ReachError),
}

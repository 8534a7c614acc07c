//! Reachability backend (TOPP-RA style): exact O(N·dof) minimum time for problems without
//! velocity-linear terms. See issue 6; the solver's backend selection calls [`solve`].

use crate::rows::GridRows;

/// Result of the reachability sweep: `b_k` at every node and `a_k` on every interval.
#[derive(Clone, Debug)]
pub struct ReachSolution {
    pub b: Vec<f64>,
    pub a: Vec<f64>,
}

/// Why the sweep failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReachError {
    #[error("reachability backend not available yet")]
    Unavailable,
}

/// Minimum-time `b` on the grid of `rows` with `b_0 = b0`, `b_N = bn` (the discretisation of
/// [`crate::rows`]).
pub fn solve(rows: &GridRows, b0: f64, bn: f64) -> Result<ReachSolution, ReachError> {
    let _ = (rows, b0, bn);
    Err(ReachError::Unavailable)
}

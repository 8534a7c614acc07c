//! The time-optimal profile on one grid in the settings' discretisation: the rows, the
//! located pre-checks and the backend ([`time_optimal`]). For the second order with
//! velocity-linear rows, sequential convex programming over linearised polygons
//! ([`crate::second_order`], [`Linearisation`]): the first reference is the first-order
//! optimum on the same grid, each answer the next reference, until `T` changes by at most
//! `scp_tolerance` (relative).

use super::precheck::precheck;
use super::time_optimal::time_optimal;
use super::validate::validate_rows;
use super::{profile_time, second_order_delta, Discretisation, SolveSettings};
use crate::error::SolveError;
use crate::problem::Problem;
use crate::rows::GridRows;
use crate::second_order::{self, Linearisation};
use crate::solution::{BackendUsed, Optimality, SolveStatus, SolverIterations};

/// A time-optimal profile and the rows it was solved on (for the second order with
/// velocity-linear rows: linearised at the last reference).
pub(super) struct OnGrid {
    pub rows: GridRows,
    pub b: Vec<f64>,
    pub status: SolveStatus,
    pub backend: BackendUsed,
    pub optimality: Optimality,
}

/// The time-optimal profile on the grid `s` (validated), with the boundary values `b0`, `bn`
/// (1/s²); `rows`: the rows of `s` from [`rows_of`], where the caller built them already.
pub(super) fn time_optimal_on(
    problem: &Problem,
    s: &[f64],
    b0: f64,
    bn: f64,
    st: &SolveSettings,
    rows: Option<RowsOf>,
    it: &mut SolverIterations,
) -> Result<OnGrid, SolveError> {
    let run = Run { problem, b0, bn, st };
    match rows.unwrap_or_else(|| rows_of(problem, s, st)) {
        RowsOf::Fixed(rows) => run.solve(rows, it),
        RowsOf::Scp { nodes } => run.second_order_scp(s, &nodes, it),
    }
}

/// The rows of a grid in the settings' discretisation, as [`time_optimal_on`] starts from.
pub(super) enum RowsOf {
    /// The rows every backend takes as they are.
    Fixed(GridRows),
    /// The second order with velocity-linear rows, whose polygons depend on a reference
    /// profile (SCP): the rows at the nodes alone.
    Scp { nodes: GridRows },
}

/// The rows of the grid `s` in the settings' discretisation ([`RowsOf`]).
pub(super) fn rows_of(problem: &Problem, s: &[f64], st: &SolveSettings) -> RowsOf {
    if st.discretisation == Discretisation::FirstOrder {
        return RowsOf::Fixed(problem.grid_rows(s));
    }
    let (path, cs) = (problem.path(), problem.constraint_refs());
    let nodes = GridRows::at_nodes(path, &cs, s);
    if nodes.has_sqrt_terms() {
        return RowsOf::Scp { nodes };
    }
    RowsOf::Fixed(second_order::with_polytopes(nodes, path, &cs, None))
}

/// What every solve on one grid shares.
struct Run<'a> {
    problem: &'a Problem,
    b0: f64,
    bn: f64,
    st: &'a SolveSettings,
}

impl Run<'_> {
    /// The rows checked (validation, located pre-checks), then the backend.
    fn solve(&self, rows: GridRows, it: &mut SolverIterations) -> Result<OnGrid, SolveError> {
        let (b0, bn) = (self.b0, self.bn);
        validate_rows(&rows, self.problem.path().dof())?;
        precheck(&rows, b0, bn)?;
        if rows.intervals() == 1 && b0 + bn == 0.0 {
            let reason = "rest to rest needs at least 2 intervals".into();
            return Err(SolveError::InvalidSettings { name: "intervals", reason });
        }
        let (b, status, backend, optimality) = time_optimal(&rows, b0, bn, self.st, it)?;
        Ok(OnGrid { rows, b, status, backend, optimality })
    }

    /// SCP over the second order's polytopes linearised at the last answer (module docs);
    /// `nodes` the rows at the nodes of `s`.
    fn second_order_scp(&self, s: &[f64], nodes: &GridRows, it: &mut SolverIterations) -> Result<OnGrid, SolveError> {
        let (path, cs) = (self.problem.path(), self.problem.constraint_refs());
        // the first reference: the first-order optimum (the sweep solves it exactly)
        let first = self.solve(self.problem.grid_rows(s), it)?;
        let (mut b, mut delta) = (first.b, Vec::new());
        let mut t_prev = f64::INFINITY;
        let mut last = None;
        it.scp_converged = false;
        for i in 1..=self.st.scp_max_iterations {
            let lin = Linearisation { b: &b, delta: &delta };
            let rows = second_order::with_polytopes(nodes.clone(), path, &cs, Some(&lin));
            let mut inner = SolverIterations::default();
            let next = self.solve(rows, &mut inner)?;
            it.clarabel_total += inner.clarabel_total;
            it.reach_fallback |= inner.reach_fallback;
            it.scp = i;
            delta = second_order_delta(&next.rows, &next.b);
            b = next.b.clone();
            let t = profile_time(s, &b, &delta);
            let done = (t_prev - t).abs() <= self.st.scp_tolerance * t;
            t_prev = t;
            last = Some(next);
            if done {
                it.scp_converged = true;
                break;
            }
        }
        let reason = "must be ≥ 1".into();
        let last = last.ok_or(SolveError::InvalidSettings { name: "scp_max_iterations", reason })?;
        // each iterate is the optimum of its linearisation; the sequence stops at a stationary point
        let optimality = Optimality { certified: false, time_lower_bound: None, gap_bound: None };
        Ok(OnGrid { backend: BackendUsed::Scp, optimality, ..last })
    }
}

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

/// The time-optimal profile on the grid `s` (validated), from rest values `b0`, `bn`.
pub(super) fn time_optimal_on(
    problem: &Problem,
    s: &[f64],
    b0: f64,
    bn: f64,
    st: &SolveSettings,
    it: &mut SolverIterations,
) -> Result<OnGrid, SolveError> {
    let dof = problem.path().dof();
    let direct = |rows: GridRows, it: &mut SolverIterations| -> Result<OnGrid, SolveError> {
        validate_rows(&rows, dof)?;
        precheck(&rows, b0, bn)?;
        if rows.intervals() == 1 && b0 + bn == 0.0 {
            let reason = "rest to rest needs at least 2 intervals".into();
            return Err(SolveError::InvalidSettings { name: "intervals", reason });
        }
        let (b, status, backend, optimality) = time_optimal(&rows, b0, bn, st, it)?;
        Ok(OnGrid { rows, b, status, backend, optimality })
    };
    if st.discretisation == Discretisation::FirstOrder {
        return direct(problem.grid_rows(s), it);
    }
    let (path, cs) = (problem.path(), problem.constraint_refs());
    let nodes = GridRows::at_nodes(path, &cs, s);
    if !nodes.has_sqrt_terms() {
        return direct(second_order::with_polytopes(nodes, path, &cs, None), it);
    }
    // the first reference: the first-order optimum (the sweep solves it exactly)
    let first = direct(problem.grid_rows(s), it)?;
    let (mut b, mut delta) = (first.b, Vec::new());
    let mut t_prev = f64::INFINITY;
    let mut last = None;
    it.scp_converged = false;
    for i in 1..=st.scp_max_iterations {
        let lin = Linearisation { b: &b, delta: &delta };
        let rows = second_order::with_polytopes(nodes.clone(), path, &cs, Some(&lin));
        let mut inner = SolverIterations::default();
        let next = direct(rows, &mut inner)?;
        it.clarabel_total += inner.clarabel_total;
        it.reach_fallback |= inner.reach_fallback;
        it.scp = i;
        delta = second_order_delta(&next.rows, &next.b);
        b = next.b.clone();
        let t = profile_time(s, &b, &delta);
        let done = (t_prev - t).abs() <= st.scp_tolerance * t;
        t_prev = t;
        last = Some(next);
        if done {
            it.scp_converged = true;
            break;
        }
    }
    let last =
        last.ok_or(SolveError::InvalidSettings { name: "scp_max_iterations", reason: "must be ≥ 1".into() })?;
    // each iterate is the optimum of its linearisation; the sequence stops at a stationary point
    let optimality = Optimality { certified: false, time_lower_bound: None, gap_bound: None };
    Ok(OnGrid { backend: BackendUsed::Scp, optimality, ..last })
}

//! `solve`: from a [`Problem`] to a checked [`Solution`].
//!
//! Steps: validate the settings, the models and the path; rows on the grid built from the
//! path ([`crate::path_grid`]; or the user's, [`solve_on_grid`]; with the second order and
//! velocity-linear rows first graded in time near rest, [`grid::split_by_time`];
//! [`crate::rows`] and [`crate::second_order`] say which rows each discretisation has);
//! located pre-checks
//! (constant rows out of bounds, boundary speeds above the velocity limits, no admissible `a`
//! at a fixed end); the backend; the optional smoothing stage; the check of the exact rows at
//! the collocation points and on a `dense_factor`× denser grid; then, while the dense check
//! exceeds `refinement.target`, the violated intervals are split and all of it repeated on
//! the finer, non-uniform grid ([`crate::grid`]; the solution's `refinement` says what was
//! done and whether the target was met); last, `T`'s discretisation error is estimated from
//! the nested grid with every other node removed (`error_estimate.rs`,
//! [`Solution::t_error_estimate`]). Files: `settings.rs`, `rules.rs` (every setting's range,
//! shared with the problem format and Python), `validate.rs` (settings, problem, grid, rows),
//! `precheck.rs` (located infeasibilities), `time_optimal.rs` (backend choice, the SCP loop),
//! `on_grid.rs` (the rows of the discretisation and the backend; the second order's SCP),
//! `smoothing.rs`, `assemble.rs` (the checked [`Solution`]); `socp.rs` (the conic program),
//! `scp.rs` (convex restrictions), `smooth.rs` (second-stage objective), `check.rs`.
//!
//! ## The SOCP (Verscheure et al. 2009), lean
//!
//! Unknowns `b_1 … b_{N−1}` (`a_k = (b_{k+1} − b_k)/(2Δs_k)` eliminated, `b_0`, `b_N` fixed
//! by the boundary speeds), `c_k ≤ √b_k` (SOC `(b+1, 2c, b−1)`), `e_k ≥ 1/(c_k + c_{k+1})`
//! (SOC `(e+w, e−w, 2)`, `w = c_k + c_{k+1}`); minimise `Σ 2Δs_k e_k`, which equals
//! `T = Σ 2Δs_k/(√b_k + √b_{k+1})` at the optimum. Every row becomes, per interval, a
//! half-plane in `(b_k, b_{k+1})`. A forward and a backward sweep over these polygons give
//! an upper bound `U_k` of every `b_k` (imposed where it supports a polygon), exactly the
//! redundant half-planes are dropped (kept iff they support an edge of the polygon), and
//! `b_k` is scaled by `U_k` to O(1). The constraint matrix is assembled directly in CSC form
//! (banded: each row touches one interval).
//!
//! ## Velocity-linear terms (`d ≠ 0`): sequential convex programming
//!
//! The side of a row where `d·√b` enters concavely is restricted by the tangent of `√b` at
//! the last iterate (an upper bound of `√b`, so every iterate satisfies the exact rows); the
//! convex side is kept exact through `c ≤ √b`. The first point is, per node, the speed at
//! which the `d` term alone reaches its bound (the cruise speed of the thesis's models);
//! iterations stop when `T` changes by at most `scp_tolerance` (relative). `T` decreases
//! monotonically.
//!
//! ## Smoothing (thesis §4.3)
//!
//! `T ≤ (1+ε)·T*` and a quadratic objective of squared differences of `a` and of the
//! normalised inputs (see [`Solution::roughness`]), still with the SCP restrictions.

mod assemble;
mod error_estimate;
mod on_grid;
mod precheck;
pub mod rules;
mod settings;
mod smoothing;
mod time_optimal;
mod validate;

use std::time::Instant;

use crate::error::SolveError;
use crate::grid::{self, RefinementOutcome, RefinementReport, RefinementRound};
use crate::interval_time::QuadraticInterval;
use crate::problem::Problem;
use crate::rows::GridRows;
use crate::solution::{Solution, SolveStatus, SolverIterations};

use assemble::finish;
use on_grid::{time_optimal_on, OnGrid, RowsOf};
use smoothing::smoothing;
use validate::{path_finite_at, validate_grid, validate_problem, validate_settings};

pub use settings::{Backend, Discretisation, SmoothingSettings, SolveSettings, AUTO_GAP};

/// Solves the problem on the grid built from the path ([`crate::path_grid`]: every knot a
/// node, at least `settings.intervals` intervals, more where the limits need them), refined
/// where the dense check finds the limits broken between nodes (`settings.refinement`, on by
/// default; see [`crate::grid`]); the result is checked (see [`Solution::check`]), never
/// assumed. A refinement target not met is the status [`SolveStatus::RefinementTargetMissed`].
pub fn solve(problem: &Problem, settings: &SolveSettings) -> Result<Solution, SolveError> {
    let start = Instant::now();
    validate_settings(settings)?;
    validate_problem(problem)?;
    let s = grid(problem, settings)?;
    solve_refined(problem, s, settings, start)
}

/// Solves the problem on the grid `s` (strictly increasing, finite, at least 2 points, inside
/// the path's range; it need not be uniform nor span the whole range), then refines it like
/// [`solve`]. `settings.intervals` is ignored.
pub fn solve_on_grid(problem: &Problem, s: &[f64], settings: &SolveSettings) -> Result<Solution, SolveError> {
    let start = Instant::now();
    validate_settings(&SolveSettings { intervals: s.len().saturating_sub(1).max(1), ..*settings })?;
    validate_problem(problem)?;
    validate_grid(problem, s)?;
    solve_refined(problem, s.to_vec(), settings, start)
}

/// The solve on `s`, the refinement loop of [`crate::grid`], then the estimate of `T`'s
/// discretisation error on the final grid.
fn solve_refined(
    problem: &Problem,
    s: Vec<f64>,
    settings: &SolveSettings,
    start: Instant,
) -> Result<Solution, SolveError> {
    // this thread counts as busy from here on: solves at once share the cores (crate::parallel)
    let _busy = crate::parallel::occupy();
    let s = time_graded(problem, s, settings)?;
    if !settings.error_estimate {
        return refined(problem, s, None, settings, start);
    }
    let (b0, bn) = validate_problem(problem)?;
    // the estimate's coarse solve needs only the final grid, which refinement mostly leaves
    // as it is: where the sweep may solve, it runs on a core of its own beside the fine solve,
    // started once the first order's rows, whose chunks take every core, are built (the
    // second order's polytopes are built on one core: beside them)
    let (sol, early) = std::thread::scope(|scope| {
        let chunked = settings.discretisation == Discretisation::FirstOrder;
        let rows = (settings.tries_sweep() && chunked).then(|| on_grid::rows_of(problem, &s, settings));
        let early = settings
            .tries_sweep()
            .then(|| error_estimate::Coarse::start(scope, problem, &s, b0, bn, settings))
            .flatten();
        let sol = refined(problem, s.clone(), rows, settings, start);
        (sol, early.and_then(|h| h.join().ok().flatten()))
    });
    let mut sol = sol?;
    sol.t_error_estimate = error_estimate::t_error_estimate(problem, &sol, b0, bn, settings, early);
    sol.solve_time = start.elapsed();
    Ok(sol)
}

/// With refinement on, the second order and velocity-linear rows: `s` with the intervals that
/// the first-order optimum traverses slowly split into pieces of equal time
/// ([`grid::split_by_time`], where the speed grows like `√s` from rest); else `s`.
fn time_graded(problem: &Problem, s: Vec<f64>, settings: &SolveSettings) -> Result<Vec<f64>, SolveError> {
    let Some(rf) = settings.refinement else { return Ok(s) };
    if settings.discretisation != Discretisation::SecondOrder {
        return Ok(s);
    }
    let (path, cs) = (problem.path(), problem.constraint_refs());
    if !GridRows::at_nodes(path, &cs, &s).has_sqrt_terms() {
        return Ok(s);
    }
    let (b0, bn) = validate_problem(problem)?;
    let first = SolveSettings { discretisation: Discretisation::FirstOrder, ..*settings };
    let mut it = SolverIterations::default();
    let OnGrid { b, .. } = time_optimal_on(problem, &s, b0, bn, &first, None, &mut it)?;
    Ok(grid::split_by_time(&s, &b, rf.max_intervals).unwrap_or(s))
}

/// The solve on `s` (its rows `rows`, where already built), then the refinement loop of
/// [`crate::grid`].
fn refined(
    problem: &Problem,
    s: Vec<f64>,
    rows: Option<RowsOf>,
    settings: &SolveSettings,
    start: Instant,
) -> Result<Solution, SolveError> {
    let (mut sol, mut violations) = solve_fixed(problem, &s, rows, settings, start)?;
    let Some(rf) = settings.refinement else { return Ok(sol) };
    let round = |sol: &Solution| RefinementRound {
        intervals: sol.intervals(),
        dense_max: sol.check.dense_max,
        traversal_time: sol.traversal_time,
        worst_s: sol.check.worst.map(|w| w.0),
    };
    let mut report = RefinementReport {
        target: rf.target,
        rounds: 0,
        history: vec![round(&sol)],
        outcome: RefinementOutcome::TargetMet,
    };
    report.outcome = loop {
        if sol.check.dense_max <= rf.target {
            break RefinementOutcome::TargetMet;
        }
        if settings.dense_factor < 2 {
            break RefinementOutcome::NoDenseCheck;
        }
        if report.rounds >= rf.max_rounds {
            break RefinementOutcome::MaxRounds;
        }
        // the solve's dense check per interval: what grid::interval_violations would recompute
        let Some(finer) = grid::refine(&sol.s, &violations, rf.target, rf.max_intervals) else {
            break RefinementOutcome::MaxIntervals;
        };
        match solve_fixed(problem, &finer, None, settings, start) {
            Ok(next) => (sol, violations) = next,
            Err(e) => break RefinementOutcome::SolveFailed { error: e.to_string() },
        }
        report.rounds += 1;
        report.history.push(round(&sol));
    };
    let missed = matches!(
        report.outcome,
        RefinementOutcome::MaxRounds | RefinementOutcome::MaxIntervals | RefinementOutcome::SolveFailed { .. }
    );
    if missed {
        sol.status = SolveStatus::RefinementTargetMissed;
    }
    sol.refinement = Some(report);
    sol.solve_time = start.elapsed();
    Ok(sol)
}

/// One solve on the grid `s` (validated): rows (`rows`, where already built:
/// [`on_grid::rows_of`]), pre-checks, backend, smoothing, check; with the dense check's
/// violation per interval.
fn solve_fixed(
    problem: &Problem,
    s: &[f64],
    rows: Option<RowsOf>,
    settings: &SolveSettings,
    start: Instant,
) -> Result<(Solution, Vec<f64>), SolveError> {
    let (b0, bn) = validate_problem(problem)?;
    if settings.discretisation == Discretisation::SecondOrder && settings.smoothing.is_some() {
        return Err(SolveError::InvalidSettings {
            name: "discretisation",
            reason: "second_order has no smoothing stage".into(),
        });
    }
    let mut it = SolverIterations { scp_converged: true, ..Default::default() };
    let OnGrid { rows, mut b, status, backend, optimality } =
        time_optimal_on(problem, s, b0, bn, settings, rows, &mut it)?;
    let time_optimal = profile_time(s, &b, &second_order_delta(&rows, &b));
    let mut status = status;
    if let Some(sm) = settings.smoothing {
        let (bs, st) = smoothing(&rows, &b, time_optimal, &sm, settings, &mut it)?;
        b = bs;
        if st != SolveStatus::Solved {
            status = st;
        }
    }
    let (mut sol, violations) = finish(problem, &rows, b, status, backend, it, time_optimal, settings, start)?;
    sol.optimality = optimality;
    Ok((sol, violations))
}

/// `δ_k` of every interval of the second-order profile `b` on `rows`
/// ([`crate::second_order::Polytopes::delta`]); empty for the first-order scheme.
pub(crate) fn second_order_delta(rows: &GridRows, b: &[f64]) -> Vec<f64> {
    rows.second_order.as_ref().map_or(Vec::new(), |p| {
        (0..rows.intervals()).map(|k| p.delta(k, rows.s[k + 1] - rows.s[k], b[k], b[k + 1])).collect()
    })
}

/// The grid built from the path ([`crate::path_grid`]), the path finite at every node.
fn grid(p: &Problem, st: &SolveSettings) -> Result<Vec<f64>, SolveError> {
    let (s0, sf) = p.path().s_range();
    if !(s0.is_finite() && sf.is_finite() && s0 < sf) {
        return Err(SolveError::PathNonFinite { s: if s0.is_finite() { sf } else { s0 } });
    }
    let s = crate::path_grid::from_path(
        p,
        st.intervals,
        st.refinement.map(|r| r.target),
        st.refinement.map_or(st.intervals, |r| r.max_intervals),
    );
    path_finite_at(p, &s)?;
    Ok(s)
}

/// The exact time of the profile `(s, b, delta)` (s): [`traversal_time`] where `delta` is
/// empty (constant `s̈` per interval), else the sum of the intervals' exact times with `s̈`
/// linear ([`QuadraticInterval`]; `∞` where one cannot be traversed).
pub fn profile_time(s: &[f64], b: &[f64], delta: &[f64]) -> f64 {
    if delta.is_empty() {
        return traversal_time(s, b);
    }
    (0..delta.len())
        .map(|k| {
            QuadraticInterval::new(s[k + 1] - s[k], b[k].max(0.0), b[k + 1].max(0.0), delta[k])
                .map_or(f64::INFINITY, |q| q.duration())
        })
        .sum()
}

/// `T = Σ 2Δs_k / (√b_k + √b_{k+1})`, s.
pub fn traversal_time(s: &[f64], b: &[f64]) -> f64 {
    s.windows(2)
        .zip(b.windows(2))
        .map(|(w, bb)| 2.0 * (w[1] - w[0]) / (bb[0].max(0.0).sqrt() + bb[1].max(0.0).sqrt()))
        .sum()
}

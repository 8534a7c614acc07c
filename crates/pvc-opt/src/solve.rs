//! `solve`: from a [`Problem`] to a checked [`Solution`].
//!
//! Steps: validate the settings, the models and the path; rows on the grid built from the
//! path ([`crate::path_grid`]; or the user's, [`solve_on_grid`]); [`crate::rows`] says which discretisation); located pre-checks
//! (constant rows out of bounds, boundary speeds above the velocity limits, no admissible `a`
//! at a fixed end); the backend; the optional smoothing stage; the check of the exact rows at
//! the collocation points and on a `dense_factor`× denser grid; then, while the dense check
//! exceeds `refinement.target`, the violated intervals are split and all of it repeated on
//! the finer, non-uniform grid ([`crate::grid`]; the solution's `refinement` says what was
//! done and whether the target was met). Files: `socp.rs` (the conic program),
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

use std::time::Instant;

use crate::check;
use crate::error::SolveError;
use crate::grid::{self, RefinementOutcome, RefinementReport, RefinementRound, RefinementSettings};
use crate::problem::Problem;
use crate::reach;
use crate::rows::{GridRows, RowLabel};
use crate::scp;
use crate::smooth;
use crate::socp::{self, ClarabelOptions, Intervals, PrepareError, Stage};
use crate::solution::{BackendUsed, Optimality, Solution, SolveStatus, SolverIterations};

/// Which backend solves the time-optimal stage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Backend {
    /// The reachability sweep when no row has a `d` term, smoothing is off and the sweep
    /// succeeds with a proven gap of at most [`AUTO_GAP`]·T; the SOCP otherwise (the
    /// discrete optimum either way). An infeasibility the sweep locates is returned as
    /// [`SolveError::Infeasible`] with its node, `s` and row.
    #[default]
    Auto,
    /// The Clarabel SOCP (with SCP where `d ≠ 0`).
    Socp,
    /// The reachability sweep only (an error where it does not apply; its infeasibility as
    /// [`SolveError::Infeasible`]). Its result may lie above the optimum by the gap bound
    /// the sweep proves.
    Reachability,
}

/// Settings of the smoothing stage (thesis §4.3).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SmoothingSettings {
    /// Allowed relative increase of the traversal time: `T ≤ (1+ε)·T*`. Default 0.02 (the
    /// thesis's 2 %).
    pub epsilon: f64,
    /// Weight of the squared differences of `a`, relative to their time-optimal value.
    /// Default 1.
    pub weight_acceleration: f64,
    /// Weight of the squared differences of the normalised inputs, relative to their
    /// time-optimal value. Default 1.
    pub weight_input: f64,
    /// Convex solves at most in this stage where `d ≠ 0` (each re-linearised at the last
    /// iterate; every one is feasible and within the time budget, later ones only let the
    /// tangent points follow the smoother profile). Default 2.
    pub max_iterations: usize,
}

impl Default for SmoothingSettings {
    fn default() -> Self {
        Self { epsilon: 0.02, weight_acceleration: 1.0, weight_input: 1.0, max_iterations: 2 }
    }
}

/// Settings of [`solve`]; every default is documented with its unit.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolveSettings {
    /// The *minimum* number of grid intervals `N`, ≥ 1. [`solve`] builds its grid from the
    /// path ([`crate::path_grid`]): every knot is a node, each segment gets its share of
    /// `intervals` by length (at least one), and is split further where the limits need it
    /// to hold `refinement.target` between the nodes; refinement then adds intervals where
    /// the dense check still needs them. Ignored by [`solve_on_grid`]. Default 1000.
    pub intervals: usize,
    /// Backend of the time-optimal stage. Default [`Backend::Auto`].
    pub backend: Backend,
    /// SCP stops when the traversal time changes by at most this fraction between two
    /// iterates (dimensionless). Default 1e-5. Every iterate is feasible and `T` decreases
    /// monotonically; convergence is fast near the optimum (on the IRB140 example the
    /// changes run 2e-4, 1.5e-6, 1e-10), so the remaining gap is far below the tolerance.
    pub scp_tolerance: f64,
    /// SCP iterations at most; if reached, the (feasible) last iterate is returned with
    /// `iterations.scp_converged = false`. Default 30.
    pub scp_max_iterations: usize,
    /// Sub-intervals per interval of the dense check, ≥ 1 (1: no dense check). Default 10.
    pub dense_factor: usize,
    /// Second stage; `None` (default) returns the time-optimal profile.
    pub smoothing: Option<SmoothingSettings>,
    /// Clarabel's interior-point iteration limit per convex solve. Default 200.
    pub max_clarabel_iterations: u32,
    /// Clarabel's gap and feasibility tolerances. Default 1e-8.
    pub solver_tolerance: f64,
    /// Accept Clarabel's `AlmostSolved` when the check proves the constraints hold; the
    /// solution's status then says `AlmostSolved`. Default true.
    pub accept_almost_solved: bool,
    /// Largest relative violation of the exact rows at a collocation point for a solution
    /// to be returned (else `SolveError::Violated`). Default 1e-6.
    pub feasibility_tolerance: f64,
    /// Grid refinement driven by the dense check ([`crate::grid`]); `None` solves on the
    /// given grid only. Default on: target 1e-3 of the bound, 6 rounds, 200 000 intervals.
    /// [`solve`] also uses its target to build the first grid ([`crate::path_grid`]).
    pub refinement: Option<RefinementSettings>,
}

impl Default for SolveSettings {
    fn default() -> Self {
        Self {
            intervals: 1000,
            backend: Backend::Auto,
            scp_tolerance: 1e-5,
            scp_max_iterations: 30,
            dense_factor: 10,
            smoothing: None,
            max_clarabel_iterations: 200,
            solver_tolerance: 1e-8,
            accept_almost_solved: true,
            feasibility_tolerance: 1e-6,
            refinement: Some(RefinementSettings::default()),
        }
    }
}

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

/// The solve on `s`, then the refinement loop of [`crate::grid`].
fn solve_refined(
    problem: &Problem,
    s: Vec<f64>,
    settings: &SolveSettings,
    start: Instant,
) -> Result<Solution, SolveError> {
    let mut sol = solve_fixed(problem, &s, settings, start)?;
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
        let v = grid::interval_violations(problem, &sol.s, &sol.b, &sol.a, settings.dense_factor);
        let Some(finer) = grid::refine(&sol.s, &v, rf.target, rf.max_intervals) else {
            break RefinementOutcome::MaxIntervals;
        };
        match solve_fixed(problem, &finer, settings, start) {
            Ok(next) => sol = next,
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

/// One solve on the grid `s` (validated): rows, pre-checks, backend, smoothing, check.
fn solve_fixed(problem: &Problem, s: &[f64], settings: &SolveSettings, start: Instant) -> Result<Solution, SolveError> {
    let (b0, bn) = validate_problem(problem)?;
    let rows = problem.grid_rows(s);
    validate_rows(&rows)?;
    precheck(&rows, b0, bn)?;
    let n = rows.intervals();
    if n == 1 && b0 + bn == 0.0 {
        return Err(SolveError::InvalidSettings {
            name: "intervals",
            reason: "rest to rest needs at least 2 intervals".into(),
        });
    }
    let mut it = SolverIterations { scp_converged: true, ..Default::default() };
    let (mut b, status, backend, optimality) = time_optimal(&rows, b0, bn, settings, &mut it)?;
    let time_optimal = traversal_time(s, &b);
    let mut status = status;
    if let Some(sm) = settings.smoothing {
        let (bs, st) = smoothing(&rows, &b, time_optimal, &sm, settings, &mut it)?;
        b = bs;
        if st != SolveStatus::Solved {
            status = st;
        }
    }
    let mut sol = finish(problem, &rows, b, status, backend, it, time_optimal, settings, start)?;
    sol.optimality = optimality;
    Ok(sol)
}

fn validate_settings(st: &SolveSettings) -> Result<(), SolveError> {
    let bad = |name: &'static str, reason: &str| Err(SolveError::InvalidSettings { name, reason: reason.into() });
    if st.intervals < 1 {
        return bad("intervals", "must be ≥ 1");
    }
    if st.intervals > (u32::MAX as usize) / 64 {
        return bad("intervals", "too large");
    }
    if st.dense_factor < 1 {
        return bad("dense_factor", "must be ≥ 1");
    }
    for (name, v) in [
        ("scp_tolerance", st.scp_tolerance),
        ("solver_tolerance", st.solver_tolerance),
        ("feasibility_tolerance", st.feasibility_tolerance),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return bad(name, "must be finite and > 0");
        }
    }
    if st.scp_max_iterations < 1 || st.max_clarabel_iterations < 1 {
        return bad("scp_max_iterations / max_clarabel_iterations", "must be ≥ 1");
    }
    if let Some(rf) = st.refinement {
        if !(rf.target.is_finite() && rf.target > 0.0) {
            return bad("refinement.target", "must be finite and > 0");
        }
        if rf.max_intervals > (u32::MAX as usize) / 64 {
            return bad("refinement.max_intervals", "too large");
        }
    }
    if let Some(sm) = st.smoothing {
        if !(sm.epsilon.is_finite() && sm.epsilon > 0.0) {
            return bad("smoothing.epsilon", "must be finite and > 0");
        }
        let w_ok = |w: f64| w.is_finite() && w >= 0.0;
        if !w_ok(sm.weight_acceleration) || !w_ok(sm.weight_input) || sm.weight_acceleration + sm.weight_input == 0.0 {
            return bad("smoothing weights", "must be finite, ≥ 0 and not both 0");
        }
        if sm.max_iterations < 1 {
            return bad("smoothing.max_iterations", "must be ≥ 1");
        }
    }
    Ok(())
}

/// Model errors, dimensions, boundary speeds; returns `(b_0, b_N)`.
fn validate_problem(p: &Problem) -> Result<(f64, f64), SolveError> {
    if let Some((name, e)) = p.model_error() {
        return Err(SolveError::Model { constraint: name.clone(), source: e.clone() });
    }
    let dof = p.path().dof();
    for c in p.constraints() {
        if let Some(found) = c.dof() {
            if found != dof {
                return Err(SolveError::DimensionMismatch { constraint: c.name().to_string(), expected: dof, found });
            }
        }
    }
    let (sd0, sdn) = p.boundary();
    for (name, v) in [("sd_start", sd0), ("sd_end", sdn)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(SolveError::BoundarySpeed { name, value: v });
        }
    }
    Ok((sd0 * sd0, sdn * sdn))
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

/// A user's grid: at least 2 points, finite, strictly increasing, inside the path's range,
/// the path finite at every node.
fn validate_grid(p: &Problem, s: &[f64]) -> Result<(), SolveError> {
    let bad = |reason: String| Err(SolveError::InvalidSettings { name: "grid", reason });
    if s.len() < 2 {
        return bad(format!("needs at least 2 points, got {}", s.len()));
    }
    let (s0, sf) = p.path().s_range();
    for (k, &sk) in s.iter().enumerate() {
        if !sk.is_finite() || sk < s0 || sk > sf {
            return bad(format!("point {k} (s = {sk}) is not finite or outside the path's range [{s0}, {sf}]"));
        }
        if k > 0 && sk <= s[k - 1] {
            return bad(format!("point {k} (s = {sk}) is not above point {} (s = {})", k - 1, s[k - 1]));
        }
    }
    path_finite_at(p, s)
}

fn path_finite_at(p: &Problem, s: &[f64]) -> Result<(), SolveError> {
    let dof = p.path().dof();
    let (mut q, mut dq, mut ddq) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
    for &sk in s {
        p.path().eval(sk, &mut q, &mut dq, &mut ddq);
        if q.iter().chain(&dq).chain(&ddq).any(|v| !v.is_finite()) {
            return Err(SolveError::PathNonFinite { s: sk });
        }
    }
    Ok(())
}

fn validate_rows(rows: &GridRows) -> Result<(), SolveError> {
    for (k, &sk) in rows.s.iter().enumerate() {
        for r in rows.node(k) {
            let bad = |reason: String| Err(SolveError::BadRow { s: sk, index: k, label: r.label, reason });
            if ![r.m, r.c, r.d, r.g].iter().all(|v| v.is_finite()) {
                return bad(format!("non-finite coefficient (m {}, c {}, d {}, g {})", r.m, r.c, r.d, r.g));
            }
            if r.lo.is_nan() || r.hi.is_nan() || r.lo == f64::INFINITY || r.hi == f64::NEG_INFINITY {
                return bad(format!("bad bounds [{}, {}]", r.lo, r.hi));
            }
            if r.lo >= r.hi {
                return bad(format!("lower bound {} is not below upper bound {}", r.lo, r.hi));
            }
        }
    }
    if let Some(k) = rows.b_cap.iter().position(|c| c.is_nan()) {
        return Err(SolveError::Infeasible {
            s: rows.s[k],
            index: k,
            label: None,
            reason: "velocity cap is NaN".into(),
        });
    }
    Ok(())
}

/// Located infeasibilities found without a solver.
fn precheck(rows: &GridRows, b0: f64, bn: f64) -> Result<(), SolveError> {
    let n = rows.intervals();
    for (k, &sk) in rows.s.iter().enumerate() {
        for r in rows.node(k) {
            if r.m == 0.0 && r.c == 0.0 && r.d == 0.0 && !(r.lo <= r.g && r.g <= r.hi) {
                let reason = format!("the row does not depend on the motion and its value {} lies outside [{}, {}] (e.g. gravity beyond the torque bound)", r.g, r.lo, r.hi);
                return Err(SolveError::Infeasible { s: sk, index: k, label: Some(r.label), reason });
            }
            if r.m == 0.0 && r.d == 0.0 && r.c != 0.0 {
                let (lo, hi) = b_range(r.c, r.g, r.lo, r.hi);
                if hi < 0.0 || lo > hi {
                    return Err(SolveError::Infeasible {
                        s: sk,
                        index: k,
                        label: Some(r.label),
                        reason: "no speed satisfies this limit".into(),
                    });
                }
            }
        }
        if rows.b_cap.get(k.min(n.saturating_sub(1))).is_some_and(|&c| c < 0.0) {
            return Err(SolveError::Infeasible {
                s: sk,
                index: k,
                label: None,
                reason: "the velocity limits admit no speed".into(),
            });
        }
    }
    for (k, bk, name) in [(0, b0, "start"), (n, bn, "end")] {
        end_node_check(rows, k, bk, name)?;
    }
    Ok(())
}

/// `b`-interval of `lo ≤ c b + g ≤ hi` (`c ≠ 0`).
fn b_range(c: f64, g: f64, lo: f64, hi: f64) -> (f64, f64) {
    let (x, y) = ((lo - g) / c, (hi - g) / c);
    if c > 0.0 {
        (x, y)
    } else {
        (y, x)
    }
}

/// At a fixed end `b` is given: the boundary speed must respect the `b`-only rows of the
/// node and of the adjacent interval, and some `a` must satisfy every row.
fn end_node_check(rows: &GridRows, k: usize, bk: f64, name: &str) -> Result<(), SolveError> {
    let sk = rows.s[k];
    let interval = if k == 0 { 0 } else { k - 1 };
    let infeasible =
        |label: Option<RowLabel>, reason: String| Err(SolveError::Infeasible { s: sk, index: k, label, reason });
    let (mut alo, mut ahi) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut lo_row, mut hi_row) = (None, None);
    for r in rows.node(k) {
        let v = r.c * bk + r.d * bk.sqrt() + r.g;
        if r.m == 0.0 {
            let slack = 1e-12 * v.abs().max(1.0);
            if v < r.lo - slack || v > r.hi + slack {
                let what = if r.is_b_only() {
                    "the boundary speed breaks this limit"
                } else {
                    "no acceleration satisfies this row at the boundary speed"
                };
                return infeasible(
                    Some(r.label),
                    format!("{what} at the {name} (value {v}, bounds [{}, {}])", r.lo, r.hi),
                );
            }
            continue;
        }
        let (x, y) = ((r.lo - v) / r.m, (r.hi - v) / r.m);
        let (l, h) = if r.m > 0.0 { (x, y) } else { (y, x) };
        if l > alo {
            alo = l;
            lo_row = Some(r.label);
        }
        if h < ahi {
            ahi = h;
            hi_row = Some(r.label);
        }
    }
    if alo > ahi + 1e-12 * alo.abs().max(ahi.abs()) {
        return infeasible(lo_row.or(hi_row), format!("no path acceleration satisfies every row at the {name} speed (rows {lo_row:?} and {hi_row:?} conflict)"));
    }
    let cap = rows.b_cap[interval];
    if bk > cap * (1.0 + 1e-12) {
        let label = rows.node(k).iter().find(|r| r.is_b_only() && crate::rows::b_upper(r) < bk).map(|r| r.label);
        return infeasible(
            label,
            format!(
                "the {name} speed ṡ = {} 1/s is above the velocity limit ({} 1/s) next to s = {sk}",
                bk.sqrt(),
                cap.sqrt()
            ),
        );
    }
    Ok(())
}

/// `T = Σ 2Δs_k / (√b_k + √b_{k+1})`, s.
pub fn traversal_time(s: &[f64], b: &[f64]) -> f64 {
    s.windows(2)
        .zip(b.windows(2))
        .map(|(w, bb)| 2.0 * (w[1] - w[0]) / (bb[0].max(0.0).sqrt() + bb[1].max(0.0).sqrt()))
        .sum()
}

fn options(st: &SolveSettings) -> ClarabelOptions {
    ClarabelOptions { max_iter: st.max_clarabel_iterations, tolerance: st.solver_tolerance }
}

fn node_caps(rows: &GridRows) -> Vec<f64> {
    let n = rows.intervals();
    (0..=n)
        .map(|k| {
            let l = if k > 0 { rows.b_cap[k - 1] } else { f64::INFINITY };
            let r = if k < n { rows.b_cap[k] } else { f64::INFINITY };
            l.min(r)
        })
        .collect()
}

fn located(rows: &GridRows, e: PrepareError, iteration: usize, has_d: bool) -> SolveError {
    let note = if has_d { format!(" (convex restriction of SCP iteration {iteration})") } else { String::new() };
    match e {
        PrepareError::Empty { interval, src } => {
            let (label, index, side) = match src {
                Some(src) => {
                    let (off, ri, upper) = socp::decode_src(src);
                    (Some(rows.node(interval + off)[ri].label), interval + off, if upper { "upper" } else { "lower" })
                }
                None => (None, interval, "velocity"),
            };
            let reason = format!(
                "no speed on interval {interval} (s ∈ [{}, {}]) reachable from the start and able to reach the end satisfies the {side} bound{note}",
                rows.s[interval],
                rows.s[interval + 1]
            );
            SolveError::Infeasible { s: rows.s[index], index, label, reason }
        }
        PrepareError::Unbounded { node } => SolveError::Unbounded { s: rows.s[node], index: node },
    }
}

/// What every convex solve of a run shares.
struct Run<'a> {
    rows: &'a GridRows,
    b0: f64,
    bn: f64,
    st: &'a SolveSettings,
}

/// One convex solve of a stage at the linearisation point `lin`.
fn convex(
    run: &Run<'_>,
    lin: &[f64],
    stage: &Stage,
    iteration: usize,
    iv: &mut Intervals,
    name: &'static str,
) -> Result<(Vec<f64>, SolveStatus, u32), SolveError> {
    let Run { rows, b0, bn, st } = *run;
    let ds: Vec<f64> = rows.s.windows(2).map(|w| w[1] - w[0]).collect();
    scp::lower(rows, lin, b0, bn, iv);
    let prep =
        socp::prepare(iv, &rows.b_cap, b0, bn).map_err(|e| located(rows, e, iteration, rows.has_sqrt_terms()))?;
    let res = socp::solve(&prep, &ds, stage, options(st)).map_err(SolveError::SolverSetup)?;
    let ok = res.status == SolveStatus::Solved || (res.status == SolveStatus::AlmostSolved && st.accept_almost_solved);
    if !ok {
        let hint = match res.status {
            SolveStatus::PrimalInfeasible | SolveStatus::AlmostPrimalInfeasible => {
                ": the constraints admit no speed profile; the located pre-checks found nothing, so the conflict couples several grid points (try the reachability backend or a finer grid to locate it)".to_string()
            }
            SolveStatus::DualInfeasible | SolveStatus::AlmostDualInfeasible => ": nothing bounds the speed".to_string(),
            _ => String::new(),
        };
        return Err(SolveError::Solver { status: res.status, stage: name, scp_iteration: iteration, hint });
    }
    Ok((res.b, res.status, res.iterations))
}

/// The time-optimal stage: reachability, one SOCP, or SCP.
fn time_optimal(
    rows: &GridRows,
    b0: f64,
    bn: f64,
    st: &SolveSettings,
    it: &mut SolverIterations,
) -> Result<(Vec<f64>, SolveStatus, BackendUsed, Optimality), SolveError> {
    let has_d = rows.has_sqrt_terms();
    let try_reach = match st.backend {
        Backend::Reachability => true,
        Backend::Auto => !has_d && st.smoothing.is_none(),
        Backend::Socp => false,
    };
    if try_reach {
        match reach::solve(rows, b0, bn) {
            // Auto returns the discrete optimum: a sweep that may lie above it (non-monotone
            // stages, issue 6) by more than AUTO_GAP·T is finished by the SOCP
            Ok(r) if st.backend == Backend::Auto && r.optimality_gap_bound.is_some_and(|g| g > AUTO_GAP * r.time) => {}
            Ok(r) => {
                let gap = r.optimality_gap_bound.unwrap_or(0.0);
                let status =
                    if gap > AUTO_GAP * r.time { SolveStatus::OptimalityNotProven } else { SolveStatus::Solved };
                let optimality = Optimality {
                    certified: r.optimality_gap_bound.is_none(),
                    time_lower_bound: Some(r.time_lower_bound),
                    gap_bound: Some(gap),
                };
                return Ok((r.b, status, BackendUsed::Reachability, optimality));
            }
            Err(e @ reach::ReachError::Infeasible { .. }) => return Err(reach_infeasible(e)),
            Err(e) if st.backend == Backend::Reachability => return Err(SolveError::Reach(e)),
            Err(_) => {}
        }
    }
    let run = Run { rows, b0, bn, st };
    let mut lin = scp::first_point(rows, &node_caps(rows));
    let mut iv = Intervals::default();
    let mut t_prev = f64::INFINITY;
    let mut last = None;
    it.scp_converged = false;
    for i in 1..=st.scp_max_iterations {
        let (b, status, k) = if i == 1 && has_d {
            first_restriction(&run, &mut lin, &mut iv)?
        } else {
            convex(&run, &lin, &Stage::default(), i, &mut iv, "time-optimal")?
        };
        it.scp = i;
        it.clarabel_total += k;
        let t = traversal_time(&rows.s, &b);
        let done = !has_d || (t_prev - t).abs() <= st.scp_tolerance * t;
        t_prev = t;
        lin = scp::next_point(&b, &lin);
        last = Some((b, status));
        if done {
            it.scp_converged = true;
            break;
        }
    }
    let (b, status) =
        last.ok_or(SolveError::InvalidSettings { name: "scp_max_iterations", reason: "must be ≥ 1".into() })?;
    // a single SOCP is solved to Clarabel's duality gap; SCP stops at a stationary point
    let optimality = Optimality { certified: !has_d, time_lower_bound: None, gap_bound: None };
    Ok((b, status, if has_d { BackendUsed::Scp } else { BackendUsed::Socp }, optimality))
}

/// Relative optimality gap bound of the reachability sweep above which [`Backend::Auto`]
/// solves the SOCP instead (dimensionless).
pub const AUTO_GAP: f64 = 1e-6;

/// The sweep's located infeasibility as the solver's: node, `s`, the first row among the
/// conflicting constraints (joint and kind), and all of them in the reason.
fn reach_infeasible(e: reach::ReachError) -> SolveError {
    match e {
        reach::ReachError::Infeasible { index, s, causes } => {
            let label = causes.iter().find_map(|c| match c {
                reach::Binding::Row { label, .. } => Some(*label),
                _ => None,
            });
            let list: Vec<String> = causes.iter().map(|c| c.to_string()).collect();
            let reason = format!("no admissible speed (reachability sweep); conflicting: {}", list.join("; "));
            SolveError::Infeasible { s, index, label, reason }
        }
        other => SolveError::Reach(other),
    }
}

/// The first convex restriction of SCP. The tangent at the first point adds `d·√b̄/2` to a
/// row at rest; where that leaves no room (the restriction is infeasible though the exact
/// problem may not be), the point is lowered 100× and the solve retried, up to 3 times.
fn first_restriction(
    run: &Run<'_>,
    lin: &mut [f64],
    iv: &mut Intervals,
) -> Result<(Vec<f64>, SolveStatus, u32), SolveError> {
    let mut attempt = 0;
    loop {
        match convex(run, lin, &Stage::default(), 1, iv, "time-optimal") {
            Err(e) if attempt < 3 && is_infeasibility(&e) => {
                lin.iter_mut().for_each(|x| *x *= 1e-2);
                attempt += 1;
            }
            other => return other,
        }
    }
}

fn is_infeasibility(e: &SolveError) -> bool {
    match e {
        SolveError::Infeasible { .. } => true,
        SolveError::Solver { status, .. } => {
            matches!(status, SolveStatus::PrimalInfeasible | SolveStatus::AlmostPrimalInfeasible)
        }
        _ => false,
    }
}

/// The smoothing stage from the time-optimal `b_opt` with `T ≤ (1+ε)·T*`.
fn smoothing(
    rows: &GridRows,
    b_opt: &[f64],
    t_opt: f64,
    sm: &SmoothingSettings,
    st: &SolveSettings,
    it: &mut SolverIterations,
) -> Result<(Vec<f64>, SolveStatus), SolveError> {
    let n = rows.intervals();
    let (b0, bn) = (b_opt[0], b_opt[n]);
    let has_d = rows.has_sqrt_terms();
    let run = Run { rows, b0, bn, st };
    let mut lin = scp::next_point(b_opt, &vec![1.0; n + 1]);
    let mut iv = Intervals::default();
    let mut best = b_opt.to_vec();
    let mut obj_prev = f64::INFINITY;
    let mut worst = SolveStatus::Solved;
    for i in 1..=sm.max_iterations {
        let quad = smooth::objective(rows, &lin, b_opt, sm.weight_acceleration, sm.weight_input);
        let stage = Stage { t_max: Some((1.0 + sm.epsilon) * t_opt), quadratic: Some(quad.clone()) };
        let (b, status, k) = convex(&run, &lin, &stage, i, &mut iv, "smoothing-stage")?;
        worst = if status == SolveStatus::Solved { worst } else { status };
        it.smoothing = i;
        it.clarabel_total += k;
        let obj = quad_value(&quad, &b);
        best = b;
        if !has_d || (obj_prev - obj).abs() <= st.scp_tolerance.max(1e-6) * obj.abs().max(1e-300) {
            break;
        }
        obj_prev = obj;
        lin = scp::next_point(&best, &lin);
    }
    Ok((best, worst))
}

fn quad_value(q: &socp::Quadratic, b: &[f64]) -> f64 {
    q.terms
        .iter()
        .map(|&(first, l, l0, w)| {
            let v: f64 = l.iter().enumerate().map(|(o, &c)| b.get(first + o).map_or(0.0, |bk| c * bk)).sum();
            w * (v + l0).powi(2)
        })
        .sum()
}

#[allow(clippy::too_many_arguments)]
fn finish(
    problem: &Problem,
    rows: &GridRows,
    b: Vec<f64>,
    status: SolveStatus,
    backend: BackendUsed,
    iterations: SolverIterations,
    time_optimal: f64,
    st: &SolveSettings,
    start: Instant,
) -> Result<Solution, SolveError> {
    let s = rows.s.clone();
    let n = s.len() - 1;
    let a: Vec<f64> = (0..n).map(|k| (b[k + 1] - b[k]) / (2.0 * (s[k + 1] - s[k]))).collect();
    let v2: Vec<f64> = (0..=n)
        .map(|k| match k {
            0 => a[0],
            x if x == n => a[n - 1],
            _ => 0.5 * (a[k - 1] + a[k]),
        })
        .collect();
    let (chk, (col, node, label)) = check::check(problem, rows, &b, &a, st.dense_factor);
    if col > st.feasibility_tolerance {
        let label = label.unwrap_or(RowLabel { kind: crate::rows::RowKind::Other, joint: 0 });
        return Err(SolveError::Violated { s: s[node], index: node, label, violation: col });
    }
    let inputs = smooth::input_rows(rows);
    let nj = inputs.len();
    let mut tau = Vec::with_capacity((n + 1) * nj);
    let mut tau_normalized = Vec::with_capacity((n + 1) * nj);
    for k in 0..=n {
        for &(ri, mid, half) in &inputs {
            let v = rows.node(k)[ri].value(v2[k], b[k]);
            tau.push(v);
            tau_normalized.push((v - mid) / half);
        }
    }
    let tau_joints = inputs.iter().map(|&(ri, _, _)| rows.node(0)[ri].label.joint).collect();
    let binding = check::binding(rows, &b, &a, 1e-6);
    let v1 = b.iter().map(|x| x.max(0.0).sqrt()).collect();
    Ok(Solution {
        traversal_time: traversal_time(&s, &b),
        s,
        b,
        v1,
        a,
        v2,
        tau_joints,
        tau,
        tau_normalized,
        dof: problem.path().dof(),
        status,
        optimality: Optimality { certified: false, time_lower_bound: None, gap_bound: None },
        backend,
        iterations,
        solve_time: start.elapsed(),
        check: chk,
        binding,
        time_optimal,
        refinement: None,
    })
}

//! The time-optimal stage: the backend choice (reachability sweep, one SOCP, or SCP), the
//! SCP loop, and the convex solves shared with smoothing.

use super::{traversal_time, Backend, SolveSettings};
use crate::error::SolveError;
use crate::reach;
use crate::rows::GridRows;
use crate::scp;
use crate::socp::{self, ClarabelOptions, Intervals, PrepareError, Stage};
use crate::solution::{BackendUsed, Optimality, SolveStatus, SolverIterations};

pub(super) fn options(st: &SolveSettings) -> ClarabelOptions {
    ClarabelOptions { max_iter: st.max_clarabel_iterations, tolerance: st.solver_tolerance }
}

pub(super) fn located(rows: &GridRows, e: PrepareError, iteration: usize, has_d: bool) -> SolveError {
    let note = if has_d { format!(" (convex restriction of SCP iteration {iteration})") } else { String::new() };
    match e {
        PrepareError::Empty { interval, src } => {
            let (label, index, side) = match src {
                Some(src) => match &rows.second_order {
                    Some(p) => {
                        let q = p.planes(interval)[src as usize].src;
                        (Some(q.label), q.node, if q.upper { "upper" } else { "lower" })
                    }
                    None => {
                        let (off, ri, upper) = socp::decode_src(src);
                        (
                            Some(rows.node(interval + off)[ri].label),
                            interval + off,
                            if upper { "upper" } else { "lower" },
                        )
                    }
                },
                // the box: the b-only limits, named by the chord cut that caps a node if one does
                None => {
                    let cap = rows.chord_caps[interval].or(rows.chord_caps[interval + 1]);
                    (cap.map(|c| rows.chords(c.interval)[c.cut].label), interval, "velocity")
                }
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
pub(super) struct Run<'a> {
    pub(super) rows: &'a GridRows,
    pub(super) b0: f64,
    pub(super) bn: f64,
    pub(super) st: &'a SolveSettings,
}

/// One convex solve of a stage at the linearisation point `lin`.
pub(super) fn convex(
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
        socp::prepare(iv, &rows.caps(), b0, bn).map_err(|e| located(rows, e, iteration, rows.has_sqrt_terms()))?;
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
pub(super) fn time_optimal(
    rows: &GridRows,
    b0: f64,
    bn: f64,
    st: &SolveSettings,
    it: &mut SolverIterations,
) -> Result<(Vec<f64>, SolveStatus, BackendUsed, Optimality), SolveError> {
    let has_d = rows.has_sqrt_terms();
    // a step of the second order's SCP needs the sweep no nearer its optimum than SCP's tolerance
    let accepted = st.accepted_gap(has_d || rows.second_order.as_ref().is_some_and(|p| p.linearised));
    if st.tries_sweep() {
        match reach::solve(rows, b0, bn) {
            // Auto returns the discrete optimum: a sweep that may lie above it (non-monotone
            // stages, issue 6) by more than the accepted gap is finished by the SOCP (SCP)
            Ok(r) if st.backend == Backend::Auto && r.optimality_gap_bound.is_some_and(|g| g > accepted * r.time) => {
                it.reach_fallback = true;
            }
            Ok(r) => {
                let gap = r.optimality_gap_bound.unwrap_or(0.0);
                let status =
                    if gap > accepted * r.time { SolveStatus::OptimalityNotProven } else { SolveStatus::Solved };
                let optimality = Optimality {
                    certified: r.optimality_gap_bound.is_none(),
                    time_lower_bound: Some(r.time_lower_bound),
                    gap_bound: Some(gap),
                };
                return Ok((r.b, status, BackendUsed::Reachability, optimality));
            }
            // with velocity-linear rows Auto leaves every failure to SCP, as before the sweep took them
            Err(e @ reach::ReachError::Infeasible { .. }) if !(has_d && st.backend == Backend::Auto) => {
                return Err(reach_infeasible(e))
            }
            Err(e) if st.backend == Backend::Reachability => return Err(SolveError::Reach(e)),
            Err(_) => it.reach_fallback = has_d,
        }
    }
    let run = Run { rows, b0, bn, st };
    let mut lin = scp::first_point(rows, &rows.caps());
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

/// The sweep's located infeasibility as the solver's: node, `s`, the first row among the
/// conflicting constraints (joint and kind), and all of them in the reason.
pub(super) fn reach_infeasible(e: reach::ReachError) -> SolveError {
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
pub(super) fn first_restriction(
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

pub(super) fn is_infeasibility(e: &SolveError) -> bool {
    match e {
        SolveError::Infeasible { .. } => true,
        SolveError::Solver { status, .. } => {
            matches!(status, SolveStatus::PrimalInfeasible | SolveStatus::AlmostPrimalInfeasible)
        }
        _ => false,
    }
}

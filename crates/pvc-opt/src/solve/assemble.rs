//! The checked [`Solution`]: `a`, `v2`, the inputs, the collocation and dense checks (and
//! the dense check per interval, for the refinement).

use std::time::Instant;

use super::{profile_time, SolveSettings};
use crate::check;
use crate::error::SolveError;
use crate::problem::Problem;
use crate::rows::{GridRows, RowLabel};
use crate::smooth;
use crate::solution::{BackendUsed, Optimality, Solution, SolveStatus, SolverIterations};

#[allow(clippy::too_many_arguments)]
pub(super) fn finish(
    problem: &Problem,
    rows: &GridRows,
    b: Vec<f64>,
    status: SolveStatus,
    backend: BackendUsed,
    iterations: SolverIterations,
    time_optimal: f64,
    st: &SolveSettings,
    start: Instant,
) -> Result<(Solution, Vec<f64>), SolveError> {
    let s = rows.s.clone();
    let n = s.len() - 1;
    let a: Vec<f64> = (0..n).map(|k| (b[k + 1] - b[k]) / (2.0 * (s[k + 1] - s[k]))).collect();
    let delta = super::second_order_delta(rows, &b);
    let v2 = crate::solution::node_accelerations(&a, &delta);
    let (chk, (col, node, label), per_interval) = check::check(problem, rows, &b, &a, &delta, st.dense_factor);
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
    let binding = check::binding(rows, &b, &a, &delta, 1e-6);
    let v1 = b.iter().map(|x| x.max(0.0).sqrt()).collect();
    let sol = Solution {
        traversal_time: profile_time(&s, &b, &delta),
        s,
        b,
        v1,
        a,
        delta,
        discretisation: st.discretisation,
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
        t_error_estimate: None,
    };
    Ok((sol, per_interval))
}

//! The conic program of a stage and the Clarabel runs (module docs of [`super`]).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SupportedConeT};

use super::csc::{quadratic_csc, Entries};
use super::polish::{is_feasible, polish, tightened_upper, T_BUDGET_MARGIN, UPPER_POLISH_MAX};
use super::{ClarabelOptions, ConvexResult, Prepared, Stage};
use crate::solution::SolveStatus;

/// Builds and solves the stage's conic program on the prepared data (module docs).
pub(crate) fn solve(prep: &Prepared, ds: &[f64], stage: &Stage, opt: ClarabelOptions) -> Result<ConvexResult, String> {
    let n = ds.len();
    let u = &prep.upper;
    let (b0, bn) = (u[0], u[n]);
    let top = (stage.quadratic.is_none() && stage.t_max.is_none()).then(|| tightened_upper(prep)).flatten();
    if let Some(mut b) = top.filter(|b| is_feasible(prep, b)) {
        // `T` decreases in every `b_k` and every feasible `b` is `≤ b`: `b` is the optimum,
        // up to rounding, which the polish removes at a cost `(1 − λ)/2` in `T`
        if polish(prep, ds, None, &mut b).is_some_and(|l| 1.0 - l <= UPPER_POLISH_MAX) {
            return Ok(ConvexResult { b, status: SolveStatus::Solved, iterations: 0 });
        }
    }
    // per-node scale σ_k = U_k (b_k = σ_k β_k, β ∈ [0, 1]), floored for nodes forced to rest
    let umax = u.iter().copied().fold(0.0, f64::max);
    let sigma: Vec<f64> =
        (0..=n).map(|k| if k == 0 || k == n { u[k] } else { u[k].max(1e-12 * umax).max(f64::MIN_POSITIVE) }).collect();
    let root: Vec<f64> = sigma.iter().map(|s| s.sqrt()).collect();
    let nv = 3 * n - 2;
    let beta = |k: usize| k - 1;
    let gam = |k: usize| n - 1 + k - 1;
    let eta = |k: usize| 2 * (n - 1) + k;
    let free = |k: usize| k > 0 && k < n;
    let rho: Vec<f64> = (0..n).map(|k| root[k] + root[k + 1]).collect();
    let tn: f64 = (0..n).map(|k| 2.0 * ds[k] / rho[k]).sum();
    let mut e = Entries { rows: 0, trip: Vec::with_capacity(8 * prep.kept.ineqs.len() + 12 * n), rhs: Vec::new() };
    let mut cols: Vec<(usize, f64)> = Vec::with_capacity(4);
    // kept inequalities, each scaled to unit largest coefficient
    for k in 0..n {
        for q in prep.kept.interval(k) {
            cols.clear();
            let mut h = q.h;
            for (node, cb, cg) in [(k, q.cx, q.gx), (k + 1, q.cy, q.gy)] {
                if free(node) {
                    cols.push((beta(node), cb * sigma[node]));
                    cols.push((gam(node), cg * root[node]));
                } else {
                    h -= cb * sigma[node] + cg * root[node];
                }
            }
            let scale = cols.iter().fold(0.0f64, |m, c| m.max(c.1.abs()));
            if scale == 0.0 {
                continue; // constant row: checked by prepare's clipping
            }
            cols.iter_mut().for_each(|c| c.1 /= scale);
            e.push_row(&cols, h / scale);
        }
    }
    for k in (1..n).filter(|&k| prep.box_needed[k]) {
        e.push_row(&[(beta(k), 1.0)], u[k] / sigma[k]);
    }
    if let Some(t_max) = stage.t_max {
        // the budget imposed with a relative margin of `T_BUDGET_MARGIN`, room for `polish`
        let row: Vec<(usize, f64)> = (0..n).map(|k| (eta(k), 2.0 * ds[k] / rho[k] / tn)).collect();
        e.push_row(&row, t_max * (1.0 - T_BUDGET_MARGIN) / tn);
    }
    let nonneg = e.rows;
    for k in 1..n {
        e.push_row(&[(beta(k), -1.0)], 1.0);
        e.push_row(&[(gam(k), -2.0)], 0.0);
        e.push_row(&[(beta(k), -1.0)], -1.0);
    }
    for (k, &rho_k) in rho.iter().enumerate() {
        let mut w: Vec<(usize, f64)> = Vec::with_capacity(3);
        let mut w0 = 0.0;
        for node in [k, k + 1] {
            if free(node) {
                w.push((gam(node), root[node] / rho_k));
            } else {
                w0 += root[node] / rho_k;
            }
        }
        let mut r1 = vec![(eta(k), -1.0)];
        r1.extend(w.iter().map(|&(c, v)| (c, -v)));
        e.push_row(&r1, w0);
        let mut r2 = vec![(eta(k), -1.0)];
        r2.extend(w.iter().copied());
        e.push_row(&r2, -w0);
        e.push_row(&[], 2.0);
    }
    let a = e.csc(nv);
    let mut cones = vec![SupportedConeT::NonnegativeConeT(nonneg)];
    for _ in 0..2 * n - 1 {
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    let mut qv = vec![0.0; nv];
    let p = match &stage.quadratic {
        None => {
            for k in 0..n {
                qv[eta(k)] = 2.0 * ds[k] / rho[k] / tn;
            }
            CscMatrix::zeros((nv, nv))
        }
        Some(quad) => quadratic_csc(quad, n, &sigma, &mut qv),
    };
    let to_b = |x: &[f64]| {
        let mut b = vec![0.0; n + 1];
        b[0] = b0;
        b[n] = bn;
        for k in 1..n {
            b[k] = (x[beta(k)] * sigma[k]).max(0.0);
        }
        b
    };
    let mut spent = 0;
    if stage.quadratic.is_none() {
        // the time objective scaled to O(1) per interval (sum ≈ N), so that the optimum's
        // duals are O(1) like Clarabel's starting point: fewer opening iterations; kept only
        // when the answer needs (almost) no polish, else solved again normalised to 1
        let scaled: Vec<f64> = qv.iter().map(|v| v * n as f64).collect();
        let (sol, it) = clarabel_run(&p, &scaled, &a, &e.rhs, &cones, opt)?;
        spent = it;
        if SolveStatus::from(sol.status) == SolveStatus::Solved {
            let mut b = to_b(&sol.x);
            let lambda = polish(prep, ds, stage.t_max, &mut b);
            if lambda.is_some_and(|l| 1.0 - l <= SCALED_POLISH_MAX) {
                return Ok(ConvexResult { b, status: sol.status.into(), iterations: it });
            }
        }
    }
    let (sol, it) = clarabel_run(&p, &qv, &a, &e.rhs, &cones, opt)?;
    let mut b = to_b(&sol.x);
    polish(prep, ds, stage.t_max, &mut b);
    Ok(ConvexResult { b, status: sol.status.into(), iterations: spent + it })
}

/// Largest `1 − λ` of [`polish`] with which the answer of the N-scaled objective is kept:
/// `T` rises by `(1 − λ)/2`, at most 1.5e-7 relative (measured on the limits fixture:
/// `1 − λ` = 1e-7 at N = 10³, 1.9e-7 at N = 10⁴; the degenerate thesis 2-axis example
/// without damping: 3.4e-6, so it is solved again normalised).
pub(super) const SCALED_POLISH_MAX: f64 = 3e-7;

/// Clarabel first without iterative refinement of the KKT solves (~35 % of the time per
/// iteration on this well-scaled problem, and the same iterates); where that does not end
/// `Solved`, again with Clarabel's default refinement. Returns the solution and the
/// iterations of both.
pub(super) fn clarabel_run(
    p: &CscMatrix<f64>,
    q: &[f64],
    a: &CscMatrix<f64>,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    opt: ClarabelOptions,
) -> Result<(clarabel::solver::DefaultSolution<f64>, u32), String> {
    let mut solver = clarabel_solve(p, q, a, b, cones, opt, false)?;
    let mut it = solver.solution.iterations;
    if SolveStatus::from(solver.solution.status) != SolveStatus::Solved {
        solver = clarabel_solve(p, q, a, b, cones, opt, true)?;
        it += solver.solution.iterations;
    }
    Ok((solver.solution, it))
}

/// One Clarabel solve with the stage's tolerances; `refine`: iterative refinement of the
/// KKT solves (Clarabel's default) or none.
pub(super) fn clarabel_solve(
    p: &CscMatrix<f64>,
    q: &[f64],
    a: &CscMatrix<f64>,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    opt: ClarabelOptions,
    refine: bool,
) -> Result<DefaultSolver<f64>, String> {
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(opt.max_iter)
        .tol_gap_abs(opt.tolerance)
        .tol_gap_rel(opt.tolerance)
        .tol_feas(opt.tolerance)
        .iterative_refinement_enable(refine)
        .build()
        .map_err(|e| e.to_string())?;
    let mut solver = DefaultSolver::new(p, q, a, b, cones, settings).map_err(|e| e.to_string())?;
    solver.solve();
    Ok(solver)
}

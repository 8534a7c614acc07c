//! The check after every solve: the exact nonlinear rows at every collocation point and on a
//! grid `dense_factor`× denser, as violations relative to the bound. Never assumed.

use crate::problem::Problem;
use crate::rows::{GridRows, Row, RowLabel, RowSampler};
use crate::solution::ConstraintCheck;

/// `s̈` at the two ends of interval `k`: `a_k ∓ δ_k/2` (`delta` empty: `a_k` at both).
fn end_accels(a: &[f64], delta: &[f64], k: usize) -> [f64; 2] {
    let half = delta.get(k).map_or(0.0, |d| 0.5 * d);
    [a[k] - half, a[k] + half]
}

/// `(a, b)` at the fraction `t` of interval `k` of length `ds` (module docs of
/// [`crate::second_order`]; `delta` empty: constant `a`, linear `b`).
pub(crate) fn state_at(b: &[f64], a: &[f64], delta: &[f64], k: usize, ds: f64, t: f64) -> (f64, f64) {
    let d = delta.get(k).copied().unwrap_or(0.0);
    (a[k] + (t - 0.5) * d, b[k] + t * (b[k + 1] - b[k]) + ds * (t * t - t) * d)
}

/// Largest violation at the collocation points: node `k` with `(a_k, b_k)` and node `k+1`
/// with `(a_k, b_{k+1})` for every interval `k` (with the second-order discretisation the
/// ends' own `a_k ∓ δ_k/2`). Returns `(violation, node, row label)`.
pub(crate) fn collocation(rows: &GridRows, b: &[f64], a: &[f64], delta: &[f64]) -> (f64, usize, Option<RowLabel>) {
    let mut worst = (0.0, 0, None);
    for k in 0..a.len() {
        for (node, ak) in [k, k + 1].into_iter().zip(end_accels(a, delta, k)) {
            for r in rows.node(node) {
                let v = r.relative_violation(ak, b[node]);
                if v > worst.0 {
                    worst = (v, node, Some(r.label));
                }
            }
        }
    }
    worst
}

/// The largest of [`dense_by_interval`]'s violations, with where and which row.
fn worst_of(per_interval: &[(f64, Option<(f64, RowLabel)>)]) -> (f64, Option<(f64, RowLabel)>) {
    per_interval.iter().fold((0.0, None), |w, &v| if v.0 > w.0 { v } else { w })
}

/// The dense check per interval: on `factor` sub-intervals (the interior points; the nodes
/// are the collocation check's), `b` linear in `s`, `a = a_k` (with the second-order
/// discretisation `a` linear, `b` quadratic: [`state_at`]), rows from the path at each `s`,
/// the worst relative violation inside interval `k`, with where and which row (`None` when
/// nothing is violated). Grid refinement splits on these. The intervals are checked in chunks
/// on the cores ([`crate::parallel`]).
pub(crate) fn dense_by_interval(
    problem: &Problem,
    s: &[f64],
    b: &[f64],
    a: &[f64],
    delta: &[f64],
    factor: usize,
) -> Vec<(f64, Option<(f64, RowLabel)>)> {
    let constraints = problem.constraint_refs();
    crate::parallel::concat(a.len(), |intervals| {
        let mut sampler = RowSampler::new(problem.path(), &constraints);
        let mut out: Vec<Row> = Vec::new();
        intervals.map(|k| dense_on_interval(&mut sampler, &mut out, (s, b, a, delta), k, factor)).collect()
    })
}

/// [`dense_by_interval`] of interval `k` of the profile `(s, b, a, delta)`; `out` is scratch.
fn dense_on_interval(
    sampler: &mut RowSampler<'_>,
    out: &mut Vec<Row>,
    (s, b, a, delta): (&[f64], &[f64], &[f64], &[f64]),
    k: usize,
    factor: usize,
) -> (f64, Option<(f64, RowLabel)>) {
    let mut worst = (0.0, None);
    let ds = s[k + 1] - s[k];
    for i in 1..factor {
        let t = i as f64 / factor as f64;
        let sk = s[k] + t * ds;
        let (ak, bk) = state_at(b, a, delta, k, ds, t);
        out.clear();
        sampler.rows_at(sk, out);
        for r in out.iter() {
            // a path or model turning non-finite between nodes counts as violated
            let v = r.relative_violation(ak, bk);
            let v = if v.is_nan() { f64::INFINITY } else { v };
            if v > worst.0 {
                worst = (v, Some((sk, r.label)));
            }
        }
    }
    worst
}

/// Both checks as reported in a solution, the collocation check's worst point, and the dense
/// check's violation per interval (empty for `factor < 2`; what grid refinement splits on,
/// [`crate::grid::interval_violations`]).
pub(crate) fn check(
    problem: &Problem,
    rows: &GridRows,
    b: &[f64],
    a: &[f64],
    delta: &[f64],
    factor: usize,
) -> (ConstraintCheck, (f64, usize, Option<RowLabel>), Vec<f64>) {
    let col = collocation(rows, b, a, delta);
    let per_interval = if factor >= 2 { dense_by_interval(problem, &rows.s, b, a, delta, factor) } else { Vec::new() };
    let (dense_max, worst) = worst_of(&per_interval);
    let worst = match (worst, col.2) {
        (Some(w), _) if dense_max >= col.0 => Some(w),
        (_, Some(l)) if col.0 > 0.0 => Some((rows.s[col.1], l)),
        (w, _) => w,
    };
    let chk = ConstraintCheck { collocation_max: col.0, dense_max: dense_max.max(col.0), worst, dense_factor: factor };
    (chk, col, per_interval.into_iter().map(|(v, _)| v).collect())
}

/// Per node, the row nearest its bound within `tol` relative, over the collocation points of
/// the node (with the `s̈` of each adjacent interval at the node).
pub(crate) fn binding(rows: &GridRows, b: &[f64], a: &[f64], delta: &[f64], tol: f64) -> Vec<Option<RowLabel>> {
    let n = a.len();
    (0..b.len())
        .map(|k| {
            let mut best: Option<(f64, RowLabel)> = None;
            let before = k.checked_sub(1).map(|i| end_accels(a, delta, i)[1]);
            let after = (k < n).then(|| end_accels(a, delta, k)[0]);
            for ak in [before, after].into_iter().flatten() {
                for r in rows.node(k) {
                    let v = r.value(ak, b[k]);
                    for bound in [r.lo, r.hi] {
                        if bound.is_finite() {
                            let rel = (v - bound).abs() / bound.abs().max(1e-300);
                            if rel <= tol && !matches!(best, Some((r0, _)) if r0 <= rel) {
                                best = Some((rel, r.label));
                            }
                        }
                    }
                }
            }
            best.map(|x| x.1)
        })
        .collect()
}

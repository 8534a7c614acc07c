//! Tightened upper bounds (the optimum of bang-bang profiles) and the polishing of an
//! interior-point answer onto the kept inequalities (module docs of [`super`]).

use super::Prepared;

/// Largest `1 − λ` of [`polish`] with which the bound of [`tightened_upper`] is returned as
/// the optimum (`T` within 1e-9 relative of the bound's).
pub(super) const UPPER_POLISH_MAX: f64 = 2e-9;

/// `U` tightened by one forward and one backward pass over the linear kept inequalities
/// that bound `b_{k+1}` from above given an upper bound of `b_k` (`cy > 0`, `cx ≤ 0`, e.g.
/// `b_{k+1} − b_k ≤ 2Δs·a_max`) and vice versa: still an upper bound of every feasible `b`,
/// without the clipping tolerance of [`prepare`] (`1e-12` of a box that may be `1e9` wide).
/// `None` where a bound turns negative (then the solver reports the problem).
pub(super) fn tightened_upper(prep: &Prepared) -> Option<Vec<f64>> {
    let mut b = prep.upper.clone();
    let n = b.len() - 1;
    for k in 0..n - 1 {
        for q in prep.kept.interval(k).iter().filter(|q| q.is_linear() && q.cy > 0.0 && q.cx <= 0.0) {
            b[k + 1] = b[k + 1].min((q.h - q.cx * b[k]) / q.cy);
        }
    }
    for k in (1..n).rev() {
        for q in prep.kept.interval(k).iter().filter(|q| q.is_linear() && q.cx > 0.0 && q.cy <= 0.0) {
            b[k] = b[k].min((q.h - q.cy * b[k + 1]) / q.cx);
        }
    }
    b.iter().all(|&x| x >= 0.0).then_some(b)
}

/// Whether `b` satisfies every kept inequality up to rounding (`1e-12` of the row's largest
/// term; [`polish`] then makes it exact). For `b` an upper bound of every feasible `b`
/// ([`tightened_upper`]) it is then the minimum-time optimum: the bang-bang profile of
/// problems with only `b`- and `a`-rows active, where the interior-point method is slow and
/// inexact (every box and row active, degenerate duals).
pub(super) fn is_feasible(prep: &Prepared, b: &[f64]) -> bool {
    (0..b.len() - 1).all(|k| {
        let (x, y) = (b[k], b[k + 1]);
        prep.kept.interval(k).iter().all(|q| {
            let (rx, ry) = (x.sqrt(), y.sqrt());
            let r = q.cx * x + q.cy * y + q.gx * rx + q.gy * ry;
            let mag = (q.cx * x).abs() + (q.cy * y).abs() + (q.gx * rx).abs() + (q.gy * ry).abs() + q.h.abs();
            r - q.h <= 1e-12 * mag
        })
    })
}

/// Relative margin by which a stage's time budget `T ≤ t_max` is tightened, so that
/// [`polish`] may raise `T` (by `(1 − λ)/2`, ~1e-7 at N = 10⁴) without breaking it.
pub(super) const T_BUDGET_MARGIN: f64 = 1e-6;

/// Makes the interior-point answer satisfy every kept inequality and box exactly (up to
/// rounding) where that is possible by scaling the free `b_k` down by one factor `λ ≤ 1`.
///
/// Why: Clarabel's residuals are small in the scaled rows (unit largest coefficient), but an
/// acceleration row's coefficients are `~1/(2Δs)` and its right-hand side `O(1)`, so after
/// scaling the bound is `~2Δs` and an absolute residual `ε` breaks the row by `ε·N/2` of
/// its bound: 2e-7 at N = 10⁴ — a cap that grows with `N`, not a solver error.
///
/// Why scaling works: with `a` linear and homogeneous in `b`, each inequality's left side
/// `r(b) = cx·b_k + cy·b_{k+1} + gx·√b_k + gy·√b_{k+1}` (`gx, gy ≤ 0`, the convex sides)
/// satisfies `r(λb) ≤ λ·r(b)` for `λ ∈ [0, 1]`, so `λ = min h/r(b)` over the broken
/// inequalities makes all of them hold whenever each broken one has `h > 0` (it holds with
/// margin at rest: acceleration and velocity limits, torques with gravity inside the
/// bounds). The cost is a relative increase of `T` by `≈ (1 − λ)/2` (1e-7 at N = 10⁴).
/// Where some broken inequality has `h ≤ 0`, nothing is changed and the check of the exact
/// rows (`solve.rs`) decides. The end values `b_0`, `b_N` are constants and stay.
///
/// With a time budget `t_max` (smoothing), `T` grows by the factor `1/√λ`: the budget is
/// imposed with a relative margin [`T_BUDGET_MARGIN`], and the polish is skipped where it
/// would break the budget itself.
///
/// Returns the factor `λ` applied (1: nothing was broken), or `None` where scaling could
/// not apply (a broken row with `h ≤ 0`, or the budget) and `b` is unchanged.
pub(super) fn polish(prep: &Prepared, ds: &[f64], t_max: Option<f64>, b: &mut [f64]) -> Option<f64> {
    let n = b.len() - 1;
    let mut lambda = 1.0f64;
    for k in 0..n {
        for q in prep.kept.interval(k) {
            let (x, y) = (if k == 0 { 0.0 } else { b[k] }, if k + 1 == n { 0.0 } else { b[k + 1] });
            let r = q.cx * x + q.cy * y + q.gx * x.sqrt() + q.gy * y.sqrt();
            if r > q.h {
                if q.h <= 0.0 {
                    return None;
                }
                lambda = lambda.min(q.h / r);
            }
        }
    }
    for k in (1..n).filter(|&k| prep.box_needed[k]) {
        if b[k] > prep.upper[k] {
            lambda = lambda.min(prep.upper[k] / b[k]);
        }
    }
    if lambda < 1.0 {
        // one ulp more, so that rounding of the products cannot leave a row broken
        let lambda = lambda * (1.0 - 4.0 * f64::EPSILON);
        if let Some(t_max) = t_max {
            let t: f64 = (0..n).map(|k| 2.0 * ds[k] / (b[k].sqrt() + b[k + 1].sqrt())).sum();
            if t / lambda.sqrt() > t_max {
                return None;
            }
        }
        b[1..n].iter_mut().for_each(|x| *x *= lambda);
    }
    Some(lambda)
}

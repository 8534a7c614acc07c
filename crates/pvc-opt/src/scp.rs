//! Lowering grid rows to the inequalities of one convex stage, and the convex restriction
//! of velocity-linear terms for sequential convex programming (Debrouwere et al. 2013).
//!
//! Row `lo ≤ m·a + c·b + d·√b + g ≤ hi` of a node used by interval `k`, with
//! `a = (b_{k+1} − b_k)/(2Δs_k)`, gives one inequality per finite side. For a side
//! `σ·(m a + c b + d√b) ≤ σ·(bound − g)` (`σ = +1` upper, `−1` lower):
//! - `σd > 0`: `√b` enters concavely (non-convex). Replaced by its tangent at `b̄`:
//!   `√b ≤ √b̄/2 + b/(2√b̄)` (an upper bound for every `b ≥ 0`), so the restriction implies
//!   the exact row: every iterate is feasible;
//! - `σd < 0`: convex; kept exact through the cone variable `c ≤ √b`
//!   (`σd·√b ≤ σd·c`);
//! - at the end nodes `b` is a constant and the row is exact.
//!
//! The tangent slope `1/(2√b̄)` blows up as `b̄ → 0`: `b̄` is floored (any `b̄ > 0` gives a
//! valid restriction; a floored one is only more conservative there).

use crate::rows::GridRows;
use crate::second_order::Polytopes;
use crate::socp::{Ineq, Intervals};

/// Writes the inequalities of every interval. `lin[k]` is the linearisation point `b̄_k`
/// (ignored where no row has a concave side); `b0`, `bn` the fixed end values.
pub(crate) fn lower(rows: &GridRows, lin: &[f64], b0: f64, bn: f64, out: &mut Intervals) {
    let n = rows.intervals();
    out.ineqs.clear();
    out.offsets.clear();
    out.offsets.push(0);
    if let Some(p) = &rows.second_order {
        return lower_planes(p, n, b0, bn, out);
    }
    for k in 0..n {
        let ds = rows.s[k + 1] - rows.s[k];
        for side_node in 0..2usize {
            let node = k + side_node;
            let fixed = match node {
                0 => Some(b0),
                x if x == n => Some(bn),
                _ => None,
            };
            for (ri, r) in rows.node(node).iter().enumerate() {
                for (upper, sgn, bound) in [(true, 1.0, r.hi), (false, -1.0, r.lo)] {
                    if !bound.is_finite() {
                        continue;
                    }
                    let ma = sgn * r.m / (2.0 * ds);
                    let mut cb = [-ma, ma];
                    cb[side_node] += sgn * r.c;
                    let mut cg = [0.0, 0.0];
                    let mut h = sgn * (bound - r.g);
                    let sd = sgn * r.d;
                    match fixed {
                        Some(bf) => h -= sd * bf.sqrt(),
                        None if sd > 0.0 => {
                            let bl = lin[node];
                            let rt = bl.sqrt();
                            cb[side_node] += sd / (2.0 * rt);
                            h -= sd * rt / 2.0;
                        }
                        None if sd < 0.0 => cg[side_node] = sd,
                        None => {}
                    }
                    if k == 0 {
                        h -= cb[0] * b0;
                        cb[0] = 0.0;
                    }
                    if k + 1 == n {
                        h -= cb[1] * bn;
                        cb[1] = 0.0;
                    }
                    let src = ((side_node as u32) << 31) | ((ri as u32) << 1) | u32::from(!upper);
                    out.ineqs.push(Ineq { cx: cb[0], cy: cb[1], gx: cg[0], gy: cg[1], h, src });
                }
            }
        }
        out.offsets.push(out.ineqs.len());
    }
}

/// The second-order polygons' half-planes as inequalities (`src` = the plane's index in its
/// interval), `b_0`, `b_N` moved to the right-hand side.
fn lower_planes(p: &Polytopes, n: usize, b0: f64, bn: f64, out: &mut Intervals) {
    for k in 0..n {
        for (i, q) in p.planes(k).iter().enumerate() {
            let (mut cx, mut cy, mut h) = (q.ax, q.ay, q.r);
            if k == 0 {
                h -= cx * b0;
                cx = 0.0;
            }
            if k + 1 == n {
                h -= cy * bn;
                cy = 0.0;
            }
            out.ineqs.push(Ineq { cx, cy, gx: 0.0, gy: 0.0, h, src: i as u32 });
        }
        out.offsets.push(out.ineqs.len());
    }
}

/// First linearisation point: per node the speed at which the velocity-linear term alone
/// reaches its bound on the concave side, `((bound − g)/d)²` (for the thesis's models, the
/// cruise speed `(K u_max / f')²`), capped by `cap`; where no row has a concave side, `cap`
/// or 1. At that speed the tangent is exact; below it the restriction is conservative and
/// the following iterations move the point to the iterate.
pub(crate) fn first_point(rows: &GridRows, cap_node: &[f64]) -> Vec<f64> {
    let n = rows.intervals();
    (0..=n)
        .map(|k| {
            let mut best = f64::INFINITY;
            for r in rows.node(k) {
                for (sgn, bound) in [(1.0, r.hi), (-1.0, r.lo)] {
                    let sd = sgn * r.d;
                    let room = sgn * (bound - r.g);
                    if sd > 0.0 && bound.is_finite() && room > 0.0 {
                        best = best.min((room / sd).powi(2));
                    }
                }
            }
            let v = best.min(cap_node[k]);
            if v.is_finite() && v > 0.0 {
                v
            } else {
                1.0
            }
        })
        .collect()
}

/// Next linearisation point from the iterate `b`: `max(b_k, floor)` with the floor a
/// fraction of the largest `b` (keeps the slope finite near rest).
pub(crate) fn next_point(b: &[f64], fallback: &[f64]) -> Vec<f64> {
    let bmax = b.iter().copied().fold(0.0, f64::max);
    let floor = 1e-8 * bmax;
    b.iter()
        .zip(fallback)
        .map(|(&bk, &f)| {
            if bk > floor {
                bk
            } else if floor > 0.0 {
                floor
            } else {
                f
            }
        })
        .collect()
}

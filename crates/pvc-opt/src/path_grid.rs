//! The grid a solve starts from, built from the path (as toppra's `propose_gridpoints` and
//! Drake's `CalcGridPoints` do): every knot of the path is a node, and each segment is divided
//! by what the limits need there.
//!
//! 1. **Knots** ([`PathEval::breakpoints`](pvc_core::path::PathEval::breakpoints)): a cubic
//!    spline's `f'''` jumps at its knots, and an interval that straddles one has rows whose
//!    slope jumps inside it, which the rows at its two ends cannot describe.
//! 2. **At least `intervals`**: the user's `intervals` is a *minimum*. Each segment between
//!    knots gets its share of `intervals` by length (at least one interval), so a path with
//!    more knots than `intervals` gets one interval per segment.
//! 3. **What the limits need**: on each interval, the rows at its midpoint are compared with
//!    the mean of the rows at its ends. Inside an interval `a` is constant and `b` linear, so
//!    a row violates its bound between the nodes by about
//!    `|δm|·A + |δc|·b + |Δc|·A·h/2 + |δd|·√b + |δg|` (relative to the bound), where `δ·` is
//!    the midpoint's deviation of a coefficient from the mean of its ends, `Δc` its change
//!    over the interval, and `A` the largest `|a|` admissible at the ends at speed `b`; the
//!    estimate is the worst over `b ∈ {0, B/2, B}`, `B` the largest admissible `b` at the
//!    ends (the maximum-velocity curve). This bounds the violation of the worst profile, not
//!    of the optimum (whose rows are rarely all at their bounds at those speeds), so it is
//!    divided by [`ESTIMATE_RATIO`], its typical ratio to the measured violation. The
//!    deviation shrinks like `h²` on a smooth segment, so that value is handed to
//!    [`crate::grid::refine`] as if it were a measured violation: the interval is split into
//!    about `√(estimate / (ESTIMATE_RATIO·MARK·target))` pieces, graded. Refinement after the
//!    solve splits the intervals where the estimate was tight and the dense check fails.

use crate::grid;
use crate::problem::Problem;
use crate::rows::{b_upper, Row, RowSampler};

/// The estimate (step 3) divided by this before the split: the typical ratio of the estimate
/// to the measured dense violation of the solution on the resulting grid. Measured per
/// interval (`benches/examples/grid_calibration.rs`): median 11–13 on seeded random walks of
/// 8 to 1 000 waypoints (velocity and acceleration limits; smallest 1.4), 29 on the recorded
/// IRB140 path with the thesis's joint models, 430 with smoothing (its slack keeps rows off
/// their bounds). Undivided, the IRB140 example started from 4 197 intervals (dense 1e-5 for
/// a target of 1e-3) where 1 193 meet it; the intervals where the estimate is tight are
/// left to refinement ([`crate::grid`]), which splits only those.
pub const ESTIMATE_RATIO: f64 = 16.0;

/// Bisection steps for the largest admissible `b` of a node (relative precision 2⁻³⁰).
const SPEED_BISECTIONS: usize = 30;

/// The initial grid of a solve on `problem` (module docs): every knot, at least
/// `min_intervals` intervals by length, then split where the estimated violation between the
/// nodes exceeds `target` (relative, `None`: not split), at most `max_intervals` intervals
/// from the split (the knots are always kept).
pub fn from_path(problem: &Problem, min_intervals: usize, target: Option<f64>, max_intervals: usize) -> Vec<f64> {
    let base = by_length(&knots(problem), min_intervals);
    let Some(target) = target else { return base };
    let estimate: Vec<f64> = estimated_violations(problem, &base).into_iter().map(|v| v / ESTIMATE_RATIO).collect();
    grid::refine(&base, &estimate, target, max_intervals.max(base.len() - 1)).unwrap_or(base)
}

/// `s0`, the path's breakpoints strictly inside its range, `sf`.
fn knots(problem: &Problem) -> Vec<f64> {
    let path = problem.path();
    let (s0, sf) = path.s_range();
    let mut out = vec![s0];
    for &k in path.breakpoints() {
        if k.is_finite() && k > *out.last().unwrap_or(&s0) && k < sf {
            out.push(k);
        }
    }
    out.push(sf);
    out
}

/// Every segment of `knots` split into equal pieces, their count proportional to the
/// segment's length (at least 1), at least `min_intervals` in all.
fn by_length(knots: &[f64], min_intervals: usize) -> Vec<f64> {
    let total = knots[knots.len() - 1] - knots[0];
    let share = |w: &[f64]| min_intervals as f64 * (w[1] - w[0]) / total;
    let mut pieces: Vec<usize> = knots.windows(2).map(|w| (share(w).floor() as usize).max(1)).collect();
    let mut missing = min_intervals.saturating_sub(pieces.iter().sum());
    if missing > 0 {
        // largest remainders first
        let mut order: Vec<usize> = (0..pieces.len()).collect();
        let rem = |i: usize| share(&knots[i..i + 2]) - pieces[i] as f64;
        order.sort_by(|&x, &y| rem(y).total_cmp(&rem(x)));
        for &i in order.iter().cycle() {
            if missing == 0 {
                break;
            }
            pieces[i] += 1;
            missing -= 1;
        }
    }
    let mut s = Vec::with_capacity(pieces.iter().sum::<usize>() + 1);
    for (w, &p) in knots.windows(2).zip(&pieces) {
        s.extend((0..p).map(|i| w[0] + (w[1] - w[0]) * i as f64 / p as f64));
    }
    s.push(knots[knots.len() - 1]);
    s
}

/// Per interval of `s`, the a-priori estimate of the relative violation of the rows between
/// its nodes (module docs, step 3; before the division by [`ESTIMATE_RATIO`]).
pub fn estimated_violations(problem: &Problem, s: &[f64]) -> Vec<f64> {
    let constraints = problem.constraint_refs();
    let mut sampler = RowSampler::new(problem.path(), &constraints);
    let mut at = |x: f64| {
        let mut rows = Vec::new();
        sampler.rows_at(x, &mut rows);
        rows
    };
    let mut left = at(s[0]);
    let mut left_speed = max_speed(&left);
    let mut out = Vec::with_capacity(s.len() - 1);
    for w in s.windows(2) {
        let (mid, right) = (at(0.5 * (w[0] + w[1])), at(w[1]));
        let right_speed = max_speed(&right);
        let b_top = left_speed.max(right_speed);
        let h = w[1] - w[0];
        // a is large at low speed and small near the maximum-velocity curve: the estimate
        // takes the worst of three speeds, each with the |a| admissible there
        let worst = [0.0, 0.5 * b_top, b_top]
            .into_iter()
            .map(|b| {
                let a = max_accel(&left, b).max(max_accel(&right, b));
                left.iter().zip(&mid).zip(&right).map(|((l, m), r)| deviation(l, m, r, a, b, h)).fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        out.push(if worst.is_nan() { f64::INFINITY } else { worst });
        (left, left_speed) = (right, right_speed);
    }
    out
}

/// Estimated relative violation of one row between its two ends `l`, `r` given its
/// midpoint `m`, with `|a| ≤ a_max`, `b ≤ b_max`, interval length `h`.
fn deviation(l: &Row, m: &Row, r: &Row, a_max: f64, b_max: f64, h: f64) -> f64 {
    let dev = |f: fn(&Row) -> f64| (f(m) - 0.5 * (f(l) + f(r))).abs();
    let v = dev(|x| x.m) * a_max
        + dev(|x| x.c) * b_max
        + (r.c - l.c).abs() * a_max * h * 0.5
        + dev(|x| x.d) * b_max.sqrt()
        + dev(|x| x.g);
    let bound =
        [m.lo, m.hi].into_iter().filter(|x| x.is_finite() && *x != 0.0).map(f64::abs).fold(f64::INFINITY, f64::min);
    v / if bound.is_finite() { bound } else { 1.0 }
}

/// The largest admissible `b` of a node: the maximum-velocity curve, the largest `b` for
/// which some `a` satisfies every row.
fn max_speed(rows: &[Row]) -> f64 {
    let cap = rows.iter().filter(|r| r.is_b_only()).fold(f64::INFINITY, |c, r| c.min(b_upper(r)));
    let feasible = |b: f64| {
        let (lo, hi) = a_range(rows, b);
        lo <= hi
    };
    let mut hi = if cap.is_finite() { cap.max(0.0) } else { 1.0 };
    if !cap.is_finite() {
        while feasible(hi) && hi < 1e30 {
            hi *= 4.0;
        }
    }
    if feasible(hi) {
        return hi;
    }
    let mut lo = 0.0;
    for _ in 0..SPEED_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if feasible(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The largest admissible `|a|` of a node at speed `b` (0 where none is admissible or
/// nothing bounds it).
fn max_accel(rows: &[Row], b: f64) -> f64 {
    let (lo, hi) = a_range(rows, b);
    if lo > hi {
        return 0.0;
    }
    [lo, hi].into_iter().filter(|x| x.is_finite()).map(f64::abs).fold(0.0, f64::max)
}

/// The interval of `a` satisfying every row at `b` (empty: `lo > hi`).
fn a_range(rows: &[Row], b: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for r in rows {
        let v = r.c * b + r.d * b.max(0.0).sqrt() + r.g;
        if r.m == 0.0 {
            if v < r.lo || v > r.hi {
                return (f64::INFINITY, f64::NEG_INFINITY);
            }
            continue;
        }
        let (x, y) = ((r.lo - v) / r.m, (r.hi - v) / r.m);
        let (l, h) = if r.m > 0.0 { (x, y) } else { (y, x) };
        lo = lo.max(l);
        hi = hi.min(h);
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn by_length_keeps_every_knot_and_gives_at_least_the_minimum() {
        let knots = [0.0, 0.1, 0.2, 1.0];
        let s = by_length(&knots, 10);
        assert_eq!(s.len() - 1, 10, "{s:?}");
        for k in knots {
            assert!(s.contains(&k));
        }
        // 0.8 of the length → 8 intervals, the short segments 1 each
        assert!((s[3] - 0.3).abs() < 1e-15, "{s:?}");
        // more segments than intervals: one interval per segment
        assert_eq!(by_length(&knots, 1).len(), 4);
    }

    #[test]
    fn the_speed_scale_is_the_maximum_velocity_curve_of_acceleration_limits() {
        // |f' a + f'' b| ≤ 5 with f' = 1, f'' = 10: a ∈ [−5 − 10b, 5 − 10b], nonempty for every b
        // once alone; with a second joint f' = 1, f'' = −10 the two ranges meet only for b ≤ 0.5
        let label = crate::rows::RowLabel { kind: crate::rows::RowKind::Acceleration, joint: 0 };
        let row = |c: f64| Row { m: 1.0, c, d: 0.0, g: 0.0, lo: -5.0, hi: 5.0, label };
        let rows = [row(10.0), row(-10.0)];
        let b = max_speed(&rows);
        assert!((b - 0.5).abs() < 1e-8, "{b}");
        assert_eq!((max_accel(&rows, 0.0), max_accel(&rows, 0.5)), (5.0, 0.0));
    }
}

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

/// Bisection steps for the largest admissible `b` of a node (relative precision 2⁻³⁰), where a
/// row has a `√b` term (without, [`max_speed`] is in closed form).
const SPEED_BISECTIONS: usize = 30;

/// Relative width by which the range of `a` may be empty and still count as the one point
/// it is on the maximum-velocity curve ([`max_accel`] at the closed-form [`max_speed`]).
const DEGENERATE: f64 = 1e-9;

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
/// its nodes (module docs, step 3; before the division by [`ESTIMATE_RATIO`]), in chunks of
/// intervals on the cores ([`crate::parallel`]).
pub fn estimated_violations(problem: &Problem, s: &[f64]) -> Vec<f64> {
    let constraints = problem.constraint_refs();
    crate::parallel::concat(s.len() - 1, |intervals| {
        let mut sampler = RowSampler::new(problem.path(), &constraints);
        estimated_on(&mut sampler, &s[intervals.start..=intervals.end])
    })
}

/// [`estimated_violations`] of the intervals of `s`, evaluated by `sampler`.
fn estimated_on(sampler: &mut RowSampler<'_>, s: &[f64]) -> Vec<f64> {
    let (mut left, mut mid, mut right) = (Vec::new(), Vec::new(), Vec::new());
    let (mut lines, mut devs) = (Vec::new(), Vec::new());
    sampler.rows_at(s[0], &mut left);
    let mut left_speed = max_speed(&left, &mut lines);
    let mut out = Vec::with_capacity(s.len() - 1);
    for w in s.windows(2) {
        mid.clear();
        right.clear();
        sampler.rows_at(0.5 * (w[0] + w[1]), &mut mid);
        sampler.rows_at(w[1], &mut right);
        let right_speed = max_speed(&right, &mut lines);
        let b_top = left_speed.max(right_speed);
        devs.clear();
        devs.extend(left.iter().zip(&mid).zip(&right).map(|((l, m), r)| Deviation::new(l, m, r, w[1] - w[0])));
        // a is large at low speed and small near the maximum-velocity curve: the estimate
        // takes the worst of three speeds, each with the |a| admissible there
        let worst = [0.0, 0.5 * b_top, b_top]
            .into_iter()
            .map(|b| {
                let a = max_accel(&left, b).max(max_accel(&right, b));
                let sqrt_b = b.sqrt();
                devs.iter().map(|d| d.at(a, b, sqrt_b)).fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        out.push(if worst.is_nan() { f64::INFINITY } else { worst });
        std::mem::swap(&mut left, &mut right);
        left_speed = right_speed;
    }
    out
}

/// The estimated relative violation of one row between the two ends `l`, `r` of an interval
/// of length `h` given its midpoint `m` (module docs, step 3): the parts that do not depend
/// on the speed, computed once per interval for the three speeds.
struct Deviation {
    /// The midpoint's deviations from the mean of the ends of `m`, `c`, `d`, `g`.
    m: f64,
    c: f64,
    d: f64,
    g: f64,
    /// `|Δc|` over the interval.
    slope: f64,
    h: f64,
    /// The smallest nonzero finite bound at the midpoint (1 if none).
    bound: f64,
}

impl Deviation {
    fn new(l: &Row, m: &Row, r: &Row, h: f64) -> Self {
        let dev = |f: fn(&Row) -> f64| (f(m) - 0.5 * (f(l) + f(r))).abs();
        let bound =
            [m.lo, m.hi].into_iter().filter(|x| x.is_finite() && *x != 0.0).map(f64::abs).fold(f64::INFINITY, f64::min);
        Self {
            m: dev(|x| x.m),
            c: dev(|x| x.c),
            d: dev(|x| x.d),
            g: dev(|x| x.g),
            slope: (r.c - l.c).abs(),
            h,
            bound: if bound.is_finite() { bound } else { 1.0 },
        }
    }

    /// With `|a| ≤ a_max`, `b ≤ b_max` (`sqrt_b = √b_max`).
    fn at(&self, a_max: f64, b_max: f64, sqrt_b: f64) -> f64 {
        let v = self.m * a_max + self.c * b_max + self.slope * a_max * self.h * 0.5 + self.d * sqrt_b + self.g;
        v / self.bound
    }
}

/// The largest admissible `b` of a node: the maximum-velocity curve, the largest `b` for
/// which some `a` satisfies every row. In closed form where no row has a `√b` term
/// ([`max_speed_linear`]), else by bisection.
/// `lines` is scratch.
fn max_speed(rows: &[Row], lines: &mut Vec<ALines>) -> f64 {
    max_speed_linear(rows, lines).unwrap_or_else(|| max_speed_bisection(rows))
}

/// [`max_speed`] where every row is linear in `(a, b)` (`d = 0`): each row bounds `a` by lines
/// `α + β·b`, so some `a` exists iff every lower line lies below every upper line, a set of
/// half-lines in `b`; with the rows that bound `b` alone they cut out an interval of `b ≥ 0`,
/// whose upper end is the answer (0 where it is empty). `None` where a row has a `√b` term or a
/// non-finite coefficient, or nothing bounds `b` from above: the bisection handles those.
fn max_speed_linear(rows: &[Row], lines: &mut Vec<ALines>) -> Option<f64> {
    if rows.iter().any(|r| r.d != 0.0 || !(r.m.is_finite() && r.c.is_finite() && r.g.is_finite())) {
        return None;
    }
    let (mut b_lo, mut b_hi) = (0.0_f64, f64::INFINITY);
    let mut empty = false;
    // p + q·b ≤ 0
    let mut half_line = |p: f64, q: f64| {
        if q > 0.0 {
            b_hi = b_hi.min(-p / q);
        } else if q < 0.0 {
            b_lo = b_lo.max(-p / q);
        } else if p > 0.0 || p.is_nan() {
            empty = true;
        }
    };
    lines.clear();
    for r in rows {
        if r.m != 0.0 {
            lines.push(ALines::new(r));
            continue;
        }
        if r.hi.is_finite() {
            half_line(r.g - r.hi, r.c);
        }
        if r.lo.is_finite() {
            half_line(r.lo - r.g, -r.c);
        }
    }
    for lower in lines.iter().filter(|l| l.lower.is_finite()) {
        for upper in lines.iter().filter(|l| l.upper.is_finite()) {
            half_line(lower.lower - upper.upper, lower.slope - upper.slope);
        }
    }
    if empty || b_lo > b_hi {
        return Some(0.0);
    }
    b_hi.is_finite().then_some(b_hi)
}

/// The bounds a row with `m ≠ 0` and no `√b` term puts on `a`: `lower + slope·b ≤ a ≤ upper +
/// slope·b` (`∓∞` where the row is one-sided).
struct ALines {
    lower: f64,
    upper: f64,
    slope: f64,
}

impl ALines {
    fn new(r: &Row) -> Self {
        // m·a + c·b + g ∈ [lo, hi]: a ∈ [(lo − g), (hi − g)]/m − (c/m)·b, the ends swapped for m < 0
        let (x, y) = ((r.lo - r.g) / r.m, (r.hi - r.g) / r.m);
        let (lower, upper) = if r.m > 0.0 { (x, y) } else { (y, x) };
        Self { lower, upper, slope: -r.c / r.m }
    }
}

/// [`max_speed`] by bisection on the feasibility of `a` (rows with `√b` terms).
fn max_speed_bisection(rows: &[Row]) -> f64 {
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
    // on the maximum-velocity curve the range is one point, which rounding may turn empty
    if lo > hi && lo - hi > DEGENERATE * lo.abs().max(hi.abs()) {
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
        let b = max_speed(&rows, &mut Vec::new());
        assert!((b - 0.5).abs() < 1e-8, "{b}");
        assert_eq!((max_accel(&rows, 0.0), max_accel(&rows, 0.5)), (5.0, 0.0));
    }

    #[test]
    fn the_closed_form_speed_is_the_bisection_limit() {
        // random nodes of velocity and acceleration rows (some one-sided, some with an offset
        // g, some forbidding every b): the closed form is the bisection's limit, to its 2⁻³⁰
        let label = crate::rows::RowLabel { kind: crate::rows::RowKind::Other, joint: 0 };
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut checked = 0;
        let mut uniform = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..2000 {
            let rows: Vec<Row> = (0..1 + case % 7)
                .map(|j| {
                    let (m, c, g) = (2.0 * uniform() - 1.0, 20.0 * uniform() - 10.0, 0.2 * uniform() - 0.1);
                    let lim = 1.0 + 9.0 * uniform();
                    let lo = if j % 3 == 2 { f64::NEG_INFINITY } else { -lim };
                    match j % 4 {
                        0 => Row { m: 0.0, c: c.abs(), d: 0.0, g: 0.0, lo: f64::NEG_INFINITY, hi: lim, label },
                        _ => Row { m, c, d: 0.0, g, lo, hi: lim, label },
                    }
                })
                .collect();
            let (exact, bisected) = (max_speed_linear(&rows, &mut Vec::new()), max_speed_bisection(&rows));
            let Some(exact) = exact else { continue };
            let feasible = |b: f64| a_range(&rows, b).0 <= a_range(&rows, b).1;
            if feasible(0.0) {
                // the feasible b form one interval from 0: the bisection ends at most 2⁻²⁹ of
                // its start (the b-only cap, or up to 4× the answer) below its upper end (the cap
                // itself may fail by rounding: the bisection then ends 2⁻³⁰ below it)
                let cap = rows.iter().filter(|r| r.is_b_only()).fold(f64::INFINITY, |c, r| c.min(b_upper(r)));
                let start = if cap.is_finite() { cap } else { (4.0 * exact).max(1.0) };
                let gap = exact - bisected;
                assert!(
                    (-1e-12 * exact..=start / (1u64 << 29) as f64).contains(&gap),
                    "case {case}: {exact} {bisected}"
                );
                assert!(feasible(exact * (1.0 - 1e-12)) && !feasible(exact * (1.0 + 1e-6) + 1e-300), "case {case}");
                checked += 1;
            }
        }
        assert!(checked > 1000, "{checked}");
    }
}

//! Grids for [`crate::solve()`]: the uniform grid, and refinement driven by the dense check
//! (the first grid of a solve is built from the path, [`crate::path_grid`]).
//!
//! The discretisation of [`crate::rows`] holds every row exactly at both ends of every
//! interval, with `b` linear in `s` and `a` constant inside it; between the nodes the rows
//! are re-evaluated from the path, whose `f'`, `f''` vary. Where the path bends sharply
//! (large, fast-changing `f''`, e.g. where an operator stopped and turned during lead-through)
//! a grid that is fine elsewhere breaks the limits between the nodes by tens of percent.
//! Refinement splits exactly the intervals whose dense-check violation exceeds a target and
//! solves again on the finer grid, until the target holds or a cap is hit; a target not met
//! is the solution's status [`crate::SolveStatus::RefinementTargetMissed`].
//!
//! How many pieces: between two nodes where a row holds, its violation behaves like
//! `h²·|row''|/8` where the row is smooth in `s` (inside a spline segment: the grid keeps
//! every knot), so an interval violated by `v` is split into `⌈√(v/(MARK·target))⌉` equal
//! pieces (at least 2, at most [`MAX_PIECES`]; [`MARK`] = 0.5 also splits intervals just
//! below the target), its neighbours graded to pieces at most [`GRADING`] times longer; the
//! next round catches what the estimate missed (the optimum moves when the grid changes, and
//! across a knot of a user's grid the violation shrinks only like `h`).

use crate::problem::Problem;

/// The grid `s` with every interval that the profile `b` (first order: `s̈` constant per
/// interval) traverses in more than the mean interval time `T/N` split into
/// `⌈Δt_k N/T⌉` pieces of equal time, at most [`MAX_PIECES`]; `None` where none is.
///
/// Why: with velocity-linear rows (`d·√b`) the speed near rest grows like `√s` (`s̈` depends on
/// `ṡ`), so `b` is not smooth in `s` there and a grid uniform in `s` leaves the second-order
/// discretisation first-order accurate in `T` (thesis 2-axis, N = 1000: 1.1e-3 s). The profile
/// is smooth in time: pieces of equal time grade the grid like `ṡ` near rest (an interval
/// from rest is split at `(j/m)²`) and restore `Δs²` (7.7e-6 s). At most doubles the count.
pub fn split_by_time(s: &[f64], b: &[f64], max_intervals: usize) -> Option<Vec<f64>> {
    let n = s.len() - 1;
    let dt: Vec<f64> =
        (0..n).map(|k| 2.0 * (s[k + 1] - s[k]) / (b[k].max(0.0).sqrt() + b[k + 1].max(0.0).sqrt())).collect();
    let mean = dt.iter().sum::<f64>() / n as f64;
    if !(mean.is_finite() && mean > 0.0) {
        return None;
    }
    // an interval of exactly the mean time stays whole (its ratio may round above 1)
    let pieces: Vec<usize> = dt.iter().map(|&t| ((t / mean - 1e-9).ceil() as usize).clamp(1, MAX_PIECES)).collect();
    let total: usize = pieces.iter().sum();
    if total == n || total > max_intervals {
        return None;
    }
    let mut out = Vec::with_capacity(total + 1);
    out.push(s[0]);
    for k in 0..n {
        let ds = s[k + 1] - s[k];
        let (v0, a) = (b[k].max(0.0).sqrt(), (b[k + 1] - b[k]) / (2.0 * ds));
        for j in 1..pieces[k] {
            let t = dt[k] * j as f64 / pieces[k] as f64;
            out.push((s[k] + v0 * t + 0.5 * a * t * t).clamp(s[k], s[k + 1]));
        }
        out.push(s[k + 1]);
    }
    out.dedup();
    Some(out)
}

/// Largest number of pieces one interval is split into in one round.
pub const MAX_PIECES: usize = 64;

/// Intervals violated by more than `MARK·target` are split, aiming at `MARK·target`: the
/// optimum moves when the grid changes, and intervals just below the target would often
/// exceed it on the next grid.
pub const MARK: f64 = 0.5;

/// Settings of the grid refinement after a solve (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RefinementSettings {
    /// Largest admissible dense-check violation, relative to the bound (dimensionless).
    /// Default 1e-3 (0.1 % of the bound).
    pub target: f64,
    /// Re-solves at most (each on a refined grid). Default 6.
    pub max_rounds: usize,
    /// Intervals at most on a refined grid (and on the grid [`crate::solve()`] builds from the
    /// path, beyond its knots); the worst intervals are split first. Default 200 000 (a
    /// 1000-waypoint random walk at 2 rad/s, 5 rad/s² needs about 63 000 for 1e-3).
    pub max_intervals: usize,
}

impl Default for RefinementSettings {
    fn default() -> Self {
        Self { target: 1e-3, max_rounds: 6, max_intervals: 200_000 }
    }
}

/// Why refinement stopped.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RefinementOutcome {
    /// The dense-check violation is at most the target.
    TargetMet,
    /// `max_rounds` re-solves done and the target still not met.
    MaxRounds,
    /// No interval could be split without exceeding `max_intervals`.
    MaxIntervals,
    /// `dense_factor = 1`: there are no points between the nodes to check, nothing to refine.
    NoDenseCheck,
    /// A re-solve on a refined grid failed; the solution is the last one that succeeded.
    SolveFailed {
        /// The error of the failed re-solve.
        error: String,
    },
}

/// One solve of the refinement sequence.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RefinementRound {
    /// Intervals of the grid of this solve.
    pub intervals: usize,
    /// Its dense-check violation (relative to the bound).
    pub dense_max: f64,
    /// Its traversal time (s).
    pub traversal_time: f64,
    /// Where its largest dense violation is (`s`), if any.
    pub worst_s: Option<f64>,
}

/// What refinement did: reported in every [`crate::Solution`] solved with refinement on.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RefinementReport {
    /// The target it aimed at (relative violation).
    pub target: f64,
    /// Re-solves on refined grids (0: the first grid met the target).
    pub rounds: usize,
    /// Every solve in order, the first on the initial grid; the last is the solution's.
    pub history: Vec<RefinementRound>,
    /// Why it stopped.
    pub outcome: RefinementOutcome,
}

impl RefinementReport {
    /// True when the solution's dense-check violation is at most the target.
    pub fn target_met(&self) -> bool {
        self.outcome == RefinementOutcome::TargetMet
    }
}

/// Uniform grid of `n` intervals on `[s0, sf]`, the last node exactly `sf`.
pub fn uniform(s0: f64, sf: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|k| if k == n { sf } else { s0 + (sf - s0) * k as f64 / n as f64 }).collect()
}

/// Per interval, the largest relative violation of the exact rows at the `factor − 1`
/// interior points of the dense check (`b` linear in `s`, `a = a_k`), NaN counted as `+∞`:
/// the per-interval form of the solution's `check.dense_max`.
pub fn interval_violations(problem: &Problem, s: &[f64], b: &[f64], a: &[f64], factor: usize) -> Vec<f64> {
    crate::check::dense_by_interval(problem, s, b, a, &[], factor).into_iter().map(|(v, _)| v).collect()
}

/// Pieces for an interval violated by `v` (relative) against `target`: `⌈√(v/(MARK·target))⌉`
/// (the violation of smooth rows shrinks like `h²`), at least 2; 1 when `v ≤ MARK·target`.
fn pieces(v: f64, target: f64) -> usize {
    if v <= MARK * target {
        return 1;
    }
    let est = (v / (MARK * target)).sqrt().ceil();
    if est.is_finite() {
        (est as usize).clamp(2, MAX_PIECES)
    } else {
        MAX_PIECES
    }
}

/// The grid `s` with every interval whose violation exceeds [`MARK`]·`target` split into equal
/// pieces (see the module docs), at most `max_intervals` intervals in all: the worst
/// intervals are split first, and one that no longer fits is left as it is. Returns `None`
/// when no interval is split.
pub fn refine(s: &[f64], violation: &[f64], target: f64, max_intervals: usize) -> Option<Vec<f64>> {
    let mut split = vec![1usize; violation.len()];
    let mut order: Vec<usize> = (0..violation.len()).filter(|&k| violation[k] > MARK * target).collect();
    order.sort_by(|&x, &y| violation[y].total_cmp(&violation[x]));
    let mut total = violation.len();
    for k in order {
        let p = pieces(violation[k], target);
        if total + p - 1 <= max_intervals {
            split[k] = p;
            total += p - 1;
        }
    }
    if total == violation.len() {
        return None;
    }
    let mut graded = split.clone();
    grade(s, &mut graded);
    if graded.iter().sum::<usize>() <= max_intervals {
        split = graded;
    }
    let mut out = Vec::with_capacity(total + 1);
    for (k, &p) in split.iter().enumerate() {
        let (x, y) = (s[k], s[k + 1]);
        out.extend((0..p).map(|i| x + (y - x) * i as f64 / p as f64));
    }
    out.push(s[s.len() - 1]);
    Some(out)
}

/// Raises the piece counts until the pieces of neighbouring intervals differ in length by at
/// most [`GRADING`]: a strongly split interval also splits its neighbours, whose violation
/// grows when the optimum moves on the finer grid (measured on the IRB140 lead-through path:
/// without it the largest violation moved to the neighbouring interval round after round).
fn grade(s: &[f64], split: &mut [usize]) {
    let h = |k: usize, split: &[usize]| (s[k + 1] - s[k]) / split[k] as f64;
    let fit = |k: usize, h_next: f64, split: &mut [usize]| {
        let need = ((s[k + 1] - s[k]) / (GRADING * h_next)).ceil();
        if need.is_finite() && need as usize > split[k] {
            split[k] = (need as usize).min(MAX_PIECES * MAX_PIECES);
        }
    };
    for k in 1..split.len() {
        let hp = h(k - 1, split);
        fit(k, hp, split);
    }
    for k in (0..split.len().saturating_sub(1)).rev() {
        let hn = h(k + 1, split);
        fit(k, hn, split);
    }
}

/// Largest length ratio of the pieces of neighbouring intervals after [`refine`] (where
/// the interval cap allows).
pub const GRADING: f64 = 4.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slow_intervals_are_split_into_pieces_of_equal_time() {
        // from rest at s̈ = 1/2 (b = s) over [0, 0.04], then at b = 0.04 (ṡ = 0.2) to 1:
        // 0.4 s, then 0.2 s per interval, mean 0.24 s: the first interval in ⌈0.4/0.24⌉ = 2
        // pieces of 0.2 s (s = t²/4: at 0.01, the (j/m)² of a start from rest)
        let s = [0.0, 0.04, 0.08, 0.12, 0.16];
        let b = [0.0, 0.04, 0.04, 0.04, 0.04];
        let r = split_by_time(&s, &b, 100).unwrap();
        assert_eq!(r.len(), s.len() + 1);
        assert!((r[1] - 0.01).abs() < 1e-15, "{r:?}");
        assert_eq!(&r[2..], &s[1..]);
        // no interval slower than the mean: nothing to split; a cap below the count: refused
        assert_eq!(split_by_time(&s[1..], &b[1..], 100), None);
        assert_eq!(split_by_time(&s, &b, 4), None);
    }

    #[test]
    fn refine_splits_only_violated_intervals_and_keeps_the_nodes() {
        let s = [0.0, 0.25, 0.5, 1.0];
        // 8e-3 against 0.5·1e-3: √16 = 4 pieces of 0.0625; the others (≤ 0.5e-3) are not
        // violated but graded to pieces at most 4× longer: ⌈0.25/0.25⌉ = 1 and ⌈0.5/0.25⌉ = 2
        let r = refine(&s, &[0.0, 8e-3, 0.5e-3], 1e-3, 100).unwrap();
        assert_eq!(r.len(), 1 + 4 + 2 + 1);
        for x in s {
            assert!(r.contains(&x));
        }
        assert!(r.windows(2).all(|w| w[0] < w[1]));
        assert!((r[2] - 0.3125).abs() < 1e-15 && (r[6] - 0.75).abs() < 1e-15, "{r:?}");
        assert_eq!(refine(&s, &[0.0, 0.5e-3, 0.0], 1e-3, 100), None);
    }

    #[test]
    fn grading_splits_the_neighbours_of_a_strongly_split_interval() {
        let s = [0.0, 1.0, 2.0, 3.0];
        // the middle interval into ⌈√1088.8⌉ = 33 pieces (h = 1/33): its neighbours into ⌈33/4⌉ = 9
        let r = refine(&s, &[0.0, 0.5444, 0.0], 1e-3, 1000).unwrap();
        assert_eq!(r.len(), 9 + 33 + 9 + 1);
        let h: Vec<f64> = r.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(h.windows(2).all(|w| w[0] / w[1] <= GRADING + 1e-12 && w[1] / w[0] <= GRADING + 1e-12));
    }

    #[test]
    fn refine_respects_the_interval_cap_worst_first() {
        let s = [0.0, 0.5, 1.0];
        // 4.5e-3 wants √9 = 3 pieces (+2), 1e-3 wants ⌈√2⌉ = 2 (+1): a cap of 4 admits only
        // the worse one
        let r = refine(&s, &[1e-3, 4.5e-3], 1e-3, 4).unwrap();
        assert_eq!(r.len(), 5);
        assert!(r[1] == 0.5, "the first interval is kept: {r:?}");
        assert_eq!(refine(&s, &[1e-3, 4.5e-3], 1e-3, 2), None);
    }
}

//! The admissible range of every setting of [`SolveSettings`](super::SolveSettings), once:
//! `validate_settings` (solve/validate.rs) checks them, pvc-spec checks a problem file's keys
//! by them (adding the file, line and its `grid.`/`solver.` key) and Python's `pvc.solve`
//! its keywords, so the verdict and the words of the range are the same on every face.
//!
//! Counts have a smallest value and a limit; the faces may impose a tighter limit that bounds
//! what they allocate ([`Count::capped`], e.g. pvc-io's `MAX_INTERVALS`).

/// One end of the range of a real setting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum End {
    /// The value itself excluded.
    Open(f64),
    /// The value itself included.
    Closed(f64),
    /// No bound on this side (but finite).
    Unbounded,
}

impl End {
    /// `(open, value)`, `None` if unbounded.
    fn split(self) -> Option<(bool, f64)> {
        match self {
            End::Open(v) => Some((true, v)),
            End::Closed(v) => Some((false, v)),
            End::Unbounded => None,
        }
    }
}

/// The rule of a real setting: finite and between `lo` and `hi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Real {
    /// The setting's name, as [`SolveError::InvalidSettings`](crate::SolveError::InvalidSettings)
    /// and Python's keywords say it (`solver_tolerance`, `smoothing.epsilon`).
    pub name: &'static str,
    /// Lower end.
    pub lo: End,
    /// Upper end.
    pub hi: End,
    /// Why the range ends where it does, appended to the range in words (may be empty).
    pub note: &'static str,
}

impl Real {
    /// Whether `x` is admissible.
    pub fn admits(&self, x: f64) -> bool {
        let above = match self.lo {
            End::Open(a) => x > a,
            End::Closed(a) => x >= a,
            End::Unbounded => true,
        };
        let below = match self.hi {
            End::Open(b) => x < b,
            End::Closed(b) => x <= b,
            End::Unbounded => true,
        };
        x.is_finite() && above && below
    }

    /// The range in words, after "must be": `in (0, 1)`, `> 0`, `in (0, 1] (at most T = 2·T*)`.
    pub fn range(&self) -> String {
        let words = match (self.lo.split(), self.hi.split()) {
            (None, None) => "finite".to_string(),
            (Some((open, a)), None) => format!("{} {a}", if open { ">" } else { "≥" }),
            (None, Some((open, b))) => format!("{} {b}", if open { "<" } else { "≤" }),
            (Some((lo_open, a)), Some((hi_open, b))) => {
                format!("in {}{a}, {b}{}", if lo_open { '(' } else { '[' }, if hi_open { ')' } else { ']' })
            }
        };
        if self.note.is_empty() {
            words
        } else {
            format!("{words} ({})", self.note)
        }
    }
}

/// The rule of a count: `min ..= max`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Count {
    /// The setting's name (see [`Real::name`]).
    pub name: &'static str,
    /// Smallest admissible value.
    pub min: usize,
    /// Largest admissible value (a limit: the message names it as such).
    pub max: usize,
}

impl Count {
    /// Why `n` is refused (`is 0; must be at least 1`, `is 20001; the limit is 20000`), or `None`.
    pub fn refusal(&self, n: i128) -> Option<String> {
        count_refusal(n, self.min, self.max)
    }

    /// The rule with its limit lowered to `limit` (a face's bound on what it allocates).
    pub fn capped(self, limit: usize) -> Count {
        Count { max: self.max.min(limit), ..self }
    }
}

/// Why the count `n` is outside `min ..= max` (`max` a limit), or `None`: the one wording of
/// a count's range.
pub fn count_refusal(n: i128, min: usize, max: usize) -> Option<String> {
    if n < min as i128 {
        Some(format!("is {n}; must be at least {min}"))
    } else if n > max as i128 {
        Some(format!("is {n}; the limit is {max}"))
    } else {
        None
    }
}

/// Largest grid the library accepts: its internal indices are 32-bit (the sweep's half-plane
/// slots), with room for the rows of every interval. The faces allow far fewer (pvc-io's
/// `MAX_INTERVALS`, measured).
pub const MAX_INDEXED_INTERVALS: usize = (u32::MAX as usize) / 64;

/// Largest `dense_factor`: the check evaluates every row `N × dense_factor` times.
pub const MAX_DENSE_FACTOR: usize = 10_000;

/// `intervals`: the minimum number of grid intervals.
pub const INTERVALS: Count = Count { name: "intervals", min: 1, max: MAX_INDEXED_INTERVALS };

/// `dense_factor`: sub-intervals of the dense check (1: none).
pub const DENSE_FACTOR: Count = Count { name: "dense_factor", min: 1, max: MAX_DENSE_FACTOR };

/// `scp_tolerance`: a relative accuracy in `T`; 1 or more would accept any profile
/// ([`SolveSettings::accepted_gap`](super::SolveSettings::accepted_gap)).
pub const SCP_TOLERANCE: Real = Real { name: "scp_tolerance", lo: End::Open(0.0), hi: End::Open(1.0), note: "" };

/// `scp_max_iterations`.
pub const SCP_MAX_ITERATIONS: Count = Count { name: "scp_max_iterations", min: 1, max: 10_000 };

/// `max_clarabel_iterations`.
pub const MAX_CLARABEL_ITERATIONS: Count = Count { name: "max_clarabel_iterations", min: 1, max: 100_000 };

/// `solver_tolerance`: Clarabel's relative gap and feasibility tolerances.
pub const SOLVER_TOLERANCE: Real = Real { name: "solver_tolerance", lo: End::Open(0.0), hi: End::Open(1.0), note: "" };

/// `feasibility_tolerance`: the largest relative violation of a returned solution.
pub const FEASIBILITY_TOLERANCE: Real =
    Real { name: "feasibility_tolerance", lo: End::Open(0.0), hi: End::Unbounded, note: "" };

/// `refinement.target`: the largest dense-check violation, relative to the bound.
pub const REFINEMENT_TARGET: Real =
    Real { name: "refinement.target", lo: End::Open(0.0), hi: End::Unbounded, note: "" };

/// `refinement.max_rounds`.
pub const REFINEMENT_MAX_ROUNDS: Count = Count { name: "refinement.max_rounds", min: 0, max: 100 };

/// `refinement.max_intervals`.
pub const REFINEMENT_MAX_INTERVALS: Count =
    Count { name: "refinement.max_intervals", min: 1, max: MAX_INDEXED_INTERVALS };

/// `smoothing.epsilon` (a file's `smoothing.time_slack`): `T ≤ (1 + ε)·T*`; more than doubling
/// the time is not smoothing a minimum-time profile.
pub const SMOOTHING_EPSILON: Real =
    Real { name: "smoothing.epsilon", lo: End::Open(0.0), hi: End::Closed(1.0), note: "at most T = 2·T*" };

/// `smoothing.weight_acceleration`.
pub const SMOOTHING_WEIGHT_ACCELERATION: Real =
    Real { name: "smoothing.weight_acceleration", lo: End::Closed(0.0), hi: End::Unbounded, note: "" };

/// `smoothing.weight_input`.
pub const SMOOTHING_WEIGHT_INPUT: Real =
    Real { name: "smoothing.weight_input", lo: End::Closed(0.0), hi: End::Unbounded, note: "" };

/// Why the two smoothing weights are refused together (both 0: nothing to minimise).
pub const SMOOTHING_WEIGHTS_BOTH_ZERO: &str = "weight_acceleration and weight_input are both 0; one must be > 0";

/// `smoothing.max_iterations`.
pub const SMOOTHING_MAX_ITERATIONS: Count = Count { name: "smoothing.max_iterations", min: 1, max: 1000 };

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_range_in_words_is_the_range_checked() {
        assert_eq!(SCP_TOLERANCE.range(), "in (0, 1)");
        assert_eq!(FEASIBILITY_TOLERANCE.range(), "> 0");
        assert_eq!(SMOOTHING_WEIGHT_INPUT.range(), "≥ 0");
        assert_eq!(SMOOTHING_EPSILON.range(), "in (0, 1] (at most T = 2·T*)");
        for (x, ok) in [(0.0, false), (1e-300, true), (1.0, true), (1.0 + 1e-15, false), (f64::NAN, false)] {
            assert_eq!(SMOOTHING_EPSILON.admits(x), ok, "{x}");
        }
        assert!(!SCP_TOLERANCE.admits(1.0) && !FEASIBILITY_TOLERANCE.admits(f64::INFINITY));
        assert!(SMOOTHING_WEIGHT_INPUT.admits(0.0) && !SMOOTHING_WEIGHT_INPUT.admits(-1e-300));
    }

    #[test]
    fn a_count_names_its_minimum_or_its_limit() {
        assert_eq!(SCP_MAX_ITERATIONS.refusal(0).as_deref(), Some("is 0; must be at least 1"));
        assert_eq!(SCP_MAX_ITERATIONS.refusal(-5).as_deref(), Some("is -5; must be at least 1"));
        assert_eq!(SCP_MAX_ITERATIONS.refusal(10_001).as_deref(), Some("is 10001; the limit is 10000"));
        assert_eq!(SCP_MAX_ITERATIONS.refusal(10_000), None);
        assert_eq!(REFINEMENT_MAX_ROUNDS.refusal(0), None);
        assert_eq!(INTERVALS.capped(20_000).refusal(20_001).as_deref(), Some("is 20001; the limit is 20000"));
    }
}

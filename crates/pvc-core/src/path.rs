//! Geometric paths `q = f(s)` and their evaluation.
//!
//! [`PathEval`] is the one interface through which every part of pvc reads a path: the
//! optimiser samples it on a grid, the PVC evaluates it at `σ` each control period, and a
//! user plugs in their own path (closed form, callbacks) by implementing it.
//! [`CubicSplineRef`] evaluates a piecewise cubic from borrowed coefficients, so the online
//! side never owns or allocates path data; `pvc-opt` fits the coefficients.

/// A joint-space path `q = f(s)`, `s ∈ [s0, sf]`, with its first two derivatives in `s`.
pub trait PathEval {
    /// Number of joints `n`.
    fn dof(&self) -> usize;
    /// The parameter interval `(s0, sf)`, `s0 < sf`.
    fn s_range(&self) -> (f64, f64);
    /// Writes `f(s)`, `f'(s)`, `f''(s)` (each of length [`dof`](Self::dof)). Outside
    /// `[s0, sf]` implementations clamp `s` to the interval.
    fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]);
    /// The parameters in `[s0, sf]`, increasing, where the path's derivatives may jump (the
    /// knots of a spline, ends included): the optimiser puts a grid node on each. Empty (the
    /// default) for a path smooth on the whole range.
    fn breakpoints(&self) -> &[f64] {
        &[]
    }
}

/// Breakpoints up to which [`CubicSplineRef::segment`] counts instead of bisecting.
const SMALL_SPLINE: usize = 32;

/// A piecewise cubic over breakpoints `s_0 < … < s_m`, borrowed from the caller.
///
/// `coeffs` holds, for segment `i` and joint `j`, the four coefficients `[c0, c1, c2, c3]` of
/// `c0 + c1 t + c2 t² + c3 t³` with `t = s − breaks[i]`, at `coeffs[(i * dof + j) * 4 ..]`.
#[derive(Clone, Copy, Debug)]
pub struct CubicSplineRef<'a> {
    breaks: &'a [f64],
    coeffs: &'a [f64],
    dof: usize,
}

/// Why a [`CubicSplineRef`] could not be built from the given slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SplineLayoutError {
    /// Fewer than two breakpoints, or no joint.
    TooSmall,
    /// `coeffs.len() != (breaks.len() - 1) * dof * 4`.
    CoefficientCount,
    /// Breakpoints not finite and strictly increasing (index of the first bad one).
    Breaks(usize),
}

impl<'a> CubicSplineRef<'a> {
    /// Borrows breakpoints and coefficients (layout in the type's docs), checking the layout.
    pub fn new(breaks: &'a [f64], coeffs: &'a [f64], dof: usize) -> Result<Self, SplineLayoutError> {
        if breaks.len() < 2 || dof == 0 {
            return Err(SplineLayoutError::TooSmall);
        }
        if coeffs.len() != (breaks.len() - 1) * dof * 4 {
            return Err(SplineLayoutError::CoefficientCount);
        }
        for i in 0..breaks.len() {
            let bad = !breaks[i].is_finite() || (i > 0 && breaks[i] <= breaks[i - 1]);
            if bad {
                return Err(SplineLayoutError::Breaks(i));
            }
        }
        Ok(Self { breaks, coeffs, dof })
    }

    /// Borrows a layout that its owner checked with [`new`](Self::new) when it took the slices
    /// (e.g. on its own construction) and has not changed since: O(1), where `new` checks every
    /// breakpoint, which per evaluation costs as much as the evaluation on a path of a few
    /// hundred knots. A layout that does not hold gives wrong values or a panic when
    /// evaluated, never undefined behaviour (checked in debug builds).
    pub fn new_prechecked(breaks: &'a [f64], coeffs: &'a [f64], dof: usize) -> Self {
        debug_assert!(Self::new(breaks, coeffs, dof).is_ok(), "CubicSplineRef::new_prechecked: invalid layout");
        Self { breaks, coeffs, dof }
    }

    /// The breakpoints.
    pub fn breaks(&self) -> &'a [f64] {
        self.breaks
    }

    /// The coefficients (layout in the type's docs).
    pub fn coeffs(&self) -> &'a [f64] {
        self.coeffs
    }

    /// Index of the segment containing `s` (clamped), by binary search: O(log m).
    pub fn segment(&self, s: f64) -> usize {
        let last = self.breaks.len() - 2;
        // the number of breaks <= s (they are sorted); NaN compares false and lands in segment
        // 0. On a few breaks a branch-free count beats the binary search's mispredictions.
        let above = if self.breaks.len() <= SMALL_SPLINE {
            self.breaks.iter().map(|&b| usize::from(b <= s)).sum()
        } else {
            self.breaks.partition_point(|&b| b <= s)
        };
        above.saturating_sub(1).min(last)
    }

    /// Like [`PathEval::eval`] but starting the segment search at `hint` and moving forward
    /// or back from there: amortised O(1) when `s` moves monotonically. Returns the segment
    /// used, to pass as the next hint.
    pub fn eval_from(&self, hint: usize, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) -> usize {
        let (s0, sf) = (self.breaks[0], self.breaks[self.breaks.len() - 1]);
        let s = if s.is_nan() { s0 } else { s.clamp(s0, sf) };
        let last = self.breaks.len() - 2;
        let mut i = hint.min(last);
        while i < last && s >= self.breaks[i + 1] {
            i += 1;
        }
        while i > 0 && s < self.breaks[i] {
            i -= 1;
        }
        self.eval_segment(i, s, q, dq, ddq);
        i
    }

    fn eval_segment(&self, i: usize, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let t = s - self.breaks[i];
        // the segment's coefficients, 4 per joint; zip stops at the shortest output
        let segment = &self.coeffs[i * self.dof * 4..(i + 1) * self.dof * 4];
        for (((c, q), dq), ddq) in segment.chunks_exact(4).zip(q).zip(dq).zip(ddq) {
            let [c0, c1, c2, c3] = [c[0], c[1], c[2], c[3]];
            *q = c0 + t * (c1 + t * (c2 + t * c3));
            *dq = c1 + t * (2.0 * c2 + t * 3.0 * c3);
            *ddq = 2.0 * c2 + 6.0 * c3 * t;
        }
    }
}

impl PathEval for CubicSplineRef<'_> {
    fn dof(&self) -> usize {
        self.dof
    }

    fn s_range(&self) -> (f64, f64) {
        (self.breaks[0], self.breaks[self.breaks.len() - 1])
    }

    fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let hint = self.segment(s);
        self.eval_from(hint, s, q, dq, ddq);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_segment_is_the_last_break_at_or_below_s_by_count_and_by_bisection() {
        // small splines count the breaks, large ones bisect: both the segment with
        // breaks[i] <= s < breaks[i + 1], clamped, NaN in segment 0
        let mut all = [0.0; 100];
        for (i, b) in all.iter_mut().enumerate() {
            *b = (i * i + i) as f64 / 7.0;
        }
        let coeffs = [0.0; 99 * 4];
        for m in [2usize, 9, SMALL_SPLINE, SMALL_SPLINE + 1, 100] {
            let breaks = &all[..m];
            let sp = CubicSplineRef::new(breaks, &coeffs[..(m - 1) * 4], 1).unwrap();
            let expect = |s: f64| (0..=m - 2).rev().find(|&i| breaks[i] <= s).unwrap_or(0);
            let sf = breaks[m - 1];
            for s in [-1.0, sf, sf + 1.0, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(sp.segment(s), expect(s), "m = {m}, s = {s}");
            }
            assert_eq!(sp.segment(f64::NAN), 0);
            for &b in breaks {
                for s in [b, b - 1e-9, b + 1e-9] {
                    assert_eq!(sp.segment(s), expect(s), "m = {m}, s = {s}");
                }
            }
        }
    }

    #[test]
    fn cubic_and_derivatives_match_the_polynomial() {
        // one joint, two segments: q = s³ written in local coordinates of each segment
        let breaks = [0.0, 0.5, 1.0];
        let coeffs = [0.0, 0.0, 0.0, 1.0, 0.125, 0.75, 1.5, 1.0];
        let sp = CubicSplineRef::new(&breaks, &coeffs, 1).unwrap();
        for &s in &[0.0, 0.3, 0.5, 0.77, 1.0] {
            let (mut q, mut dq, mut ddq) = ([0.0], [0.0], [0.0]);
            sp.eval(s, &mut q, &mut dq, &mut ddq);
            assert!((q[0] - s * s * s).abs() < 1e-14);
            assert!((dq[0] - 3.0 * s * s).abs() < 1e-14);
            assert!((ddq[0] - 6.0 * s).abs() < 1e-14);
        }
    }

    #[test]
    fn hinted_evaluation_agrees_with_binary_search_from_any_hint() {
        // two joints, three segments of different lengths, arbitrary coefficients
        let breaks = [0.0, 0.2, 0.7, 1.0];
        let coeffs: [f64; 24] = core::array::from_fn(|k| ((k * 37 % 11) as f64 - 5.0) * 0.1);
        let sp = CubicSplineRef::new(&breaks, &coeffs, 2).unwrap();
        for k in 0..=40 {
            let s = -0.1 + 1.2 * k as f64 / 40.0;
            let (mut q, mut dq, mut ddq) = ([0.0; 2], [0.0; 2], [0.0; 2]);
            sp.eval(s, &mut q, &mut dq, &mut ddq);
            for hint in [0, 1, 2, 99] {
                let (mut q2, mut dq2, mut ddq2) = ([0.0; 2], [0.0; 2], [0.0; 2]);
                let seg = sp.eval_from(hint, s, &mut q2, &mut dq2, &mut ddq2);
                assert_eq!(seg, sp.segment(s.clamp(0.0, 1.0)), "s={s} hint={hint}");
                assert_eq!((q, dq, ddq), (q2, dq2, ddq2), "s={s} hint={hint}");
            }
        }
    }

    #[test]
    fn out_of_range_and_nan_parameters_clamp_to_the_ends() {
        let breaks = [0.0, 0.5, 1.0];
        let coeffs = [0.0, 0.0, 0.0, 1.0, 0.125, 0.75, 1.5, 1.0];
        let sp = CubicSplineRef::new(&breaks, &coeffs, 1).unwrap();
        let at = |s: f64| {
            let (mut q, mut dq, mut ddq) = ([0.0], [0.0], [0.0]);
            sp.eval(s, &mut q, &mut dq, &mut ddq);
            (q[0], dq[0], ddq[0])
        };
        assert_eq!(at(-3.0), at(0.0));
        assert_eq!(at(f64::NAN), at(0.0));
        assert_eq!(at(f64::INFINITY), at(1.0));
        assert_eq!(at(1.0), (1.0, 3.0, 6.0));
    }

    #[test]
    fn layout_errors_are_reported() {
        assert_eq!(CubicSplineRef::new(&[0.0], &[], 1).unwrap_err(), SplineLayoutError::TooSmall);
        assert_eq!(CubicSplineRef::new(&[0.0, 1.0], &[0.0; 3], 1).unwrap_err(), SplineLayoutError::CoefficientCount);
        assert_eq!(CubicSplineRef::new(&[0.0, 0.0], &[0.0; 4], 1).unwrap_err(), SplineLayoutError::Breaks(1));
    }
}

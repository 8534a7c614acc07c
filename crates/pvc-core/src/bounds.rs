//! Bounds on the path acceleration `σ̈` from a controller written as `τ = β1 σ̈ + β2`
//! (thesis eq. 3.3–3.5, listing D.5).
//!
//! Pure functions, no state: the [`Pvc`](crate::pvc::Pvc) calls [`acceleration_bounds`] once
//! per control period; tests and users may call it directly. What the PVC does when the bounds
//! come out inverted (`σ̈min > σ̈max`) is its business ([`BoundsPolicy`](crate::pvc::BoundsPolicy)),
//! not this module's.
//!
//! Units: `τ`, `β2` and the limits in the controller's input unit (N·m, or rad/s for the
//! thesis's velocity-input joints), `β1` in that unit times s², `σ̈` in 1/s².
//!
//! Infinite bounds are kept as `±∞` here (the thesis's C code used `±1e6`); the PVC turns them
//! into finite numbers before anything leaves it.

/// Why [`acceleration_bounds`] could not use its inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoundsIssue {
    /// `beta1`, `beta2`, `tau_min` and `tau_max` differ in length.
    LengthMismatch,
    /// A NaN or infinite `β1` or `β2`, a NaN limit, `τmin = +∞` or `τmax = −∞` at this joint
    /// (index from 0). Infinite limits on the open side (`τmin = −∞`, `τmax = +∞`) mean "no
    /// limit" and are allowed.
    NonFinite {
        /// Joint index, from 0.
        joint: usize,
    },
}

/// Bounds on `σ̈` (1/s²) such that every joint's input stays within its limits (eq. 3.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelBounds {
    /// `σ̈min = max_i σ̈min_i`; `−∞` when no joint bounds `σ̈` from below.
    pub lower: f64,
    /// `σ̈max = min_i σ̈max_i`; `+∞` when no joint bounds `σ̈` from above.
    pub upper: f64,
    /// The joint (from 0) that sets [`lower`](Self::lower), `None` when it is `−∞`.
    pub lower_joint: Option<usize>,
    /// The joint (from 0) that sets [`upper`](Self::upper), `None` when it is `+∞`.
    pub upper_joint: Option<usize>,
    /// `Some` when the inputs were unusable; the bounds are then `(−∞, +∞)` and meaningless.
    pub issue: Option<BoundsIssue>,
}

impl AccelBounds {
    /// No bound at all: `(−∞, +∞)`.
    pub const UNBOUNDED: Self =
        Self { lower: f64::NEG_INFINITY, upper: f64::INFINITY, lower_joint: None, upper_joint: None, issue: None };

    /// `σ̈min > σ̈max`: no `σ̈` satisfies every joint's limits (thesis §4.7).
    pub fn inverted(&self) -> bool {
        self.lower > self.upper
    }
}

/// One joint's bounds `(σ̈min_i, σ̈max_i)` (eq. 3.4, listing D.5).
///
/// With `|β1| ≤ tol` the joint does not constrain `σ̈`: `(−∞, +∞)` (eq. 3.4's `β1 = 0` case,
/// with the tolerance of D.5). Its input is then `β2` whatever `σ̈` is, possibly outside its
/// limits — the thesis ignores that case and so does this function.
#[inline]
pub fn joint_bounds(beta1: f64, beta2: f64, tau_min: f64, tau_max: f64, tol: f64) -> (f64, f64) {
    if beta1 > tol {
        ((tau_min - beta2) / beta1, (tau_max - beta2) / beta1)
    } else if beta1 < -tol {
        ((tau_max - beta2) / beta1, (tau_min - beta2) / beta1)
    } else {
        (f64::NEG_INFINITY, f64::INFINITY)
    }
}

/// Whether one joint's inputs are usable (see [`BoundsIssue::NonFinite`]).
#[inline]
fn joint_inputs_ok(beta1: f64, beta2: f64, tau_min: f64, tau_max: f64) -> bool {
    // NaN fails every comparison
    beta1.is_finite() && beta2.is_finite() && tau_min < f64::INFINITY && tau_max > f64::NEG_INFINITY
}

/// `σ̈min, σ̈max` over all joints (eq. 3.4–3.5) and the joints that set them.
///
/// `tol` (≥ 0, unit of `β1`) is D.5's tolerance on `|β1|`. Ties go to the lower joint index.
/// Unusable inputs (length mismatch, NaN, `±∞` in `β1`, `β2`, NaN limits) give
/// `issue = Some(..)` and unbounded limits; the function itself never panics.
pub fn acceleration_bounds(beta1: &[f64], beta2: &[f64], tau_min: &[f64], tau_max: &[f64], tol: f64) -> AccelBounds {
    let n = beta1.len();
    if beta2.len() != n || tau_min.len() != n || tau_max.len() != n {
        return AccelBounds { issue: Some(BoundsIssue::LengthMismatch), ..AccelBounds::UNBOUNDED };
    }
    let (mut lower, mut upper) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut lower_joint, mut upper_joint) = (usize::MAX, usize::MAX);
    let joints = beta1.iter().zip(beta2).zip(tau_min).zip(tau_max);
    for (i, (((&b1, &b2), &lo_tau), &hi_tau)) in joints.enumerate() {
        if !joint_inputs_ok(b1, b2, lo_tau, hi_tau) {
            return AccelBounds { issue: Some(BoundsIssue::NonFinite { joint: i }), ..AccelBounds::UNBOUNDED };
        }
        let (lo, hi) = joint_bounds(b1, b2, lo_tau, hi_tau, tol);
        if lo > lower {
            lower = lo;
            lower_joint = i;
        }
        if hi < upper {
            upper = hi;
            upper_joint = i;
        }
    }
    let some = |j: usize| if j == usize::MAX { None } else { Some(j) };
    AccelBounds { lower, upper, lower_joint: some(lower_joint), upper_joint: some(upper_joint), issue: None }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_bounds_follow_eq_3_4_for_both_signs_of_beta1() {
        // β1 = 2, β2 = 1, τ ∈ [−3, 5]: σ̈ ∈ [(−3−1)/2, (5−1)/2] = [−2, 2]
        assert_eq!(joint_bounds(2.0, 1.0, -3.0, 5.0, 0.0), (-2.0, 2.0));
        // β1 = −2: σ̈ ∈ [(5−1)/−2, (−3−1)/−2] = [−2, 2]
        assert_eq!(joint_bounds(-2.0, 1.0, -3.0, 5.0, 0.0), (-2.0, 2.0));
        // β1 = −4, β2 = −1, τ ∈ [−1, 3]: [(3+1)/−4, (−1+1)/−4] = [−1, −0]
        assert_eq!(joint_bounds(-4.0, -1.0, -1.0, 3.0, 0.0), (-1.0, 0.0));
    }

    #[test]
    fn beta1_within_tolerance_leaves_the_joint_unconstrained() {
        assert_eq!(joint_bounds(0.0, 10.0, -1.0, 1.0, 0.0), (f64::NEG_INFINITY, f64::INFINITY));
        assert_eq!(joint_bounds(1e-7, 0.0, -1.0, 1.0, 1e-6), (f64::NEG_INFINITY, f64::INFINITY));
        assert_eq!(joint_bounds(-1e-6, 0.0, -1.0, 1.0, 1e-6), (f64::NEG_INFINITY, f64::INFINITY));
        // just outside the tolerance it constrains: (1 − 0)/2e-6 = 5e5
        assert_eq!(joint_bounds(2e-6, 0.0, -1.0, 1.0, 1e-6), (-5e5, 5e5));
    }

    #[test]
    fn overall_bounds_take_the_tightest_joint_each_side() {
        // joint 0: [−2, 2]; joint 1: β1 = 1, β2 = 0.5, τ ∈ [−1, 1] → [−1.5, 0.5];
        // joint 2: β1 = −0.5, β2 = 0, τ ∈ [−1, 2] → [−4, 2]; joint 3: β1 = 0 → unbounded
        let b = acceleration_bounds(
            &[2.0, 1.0, -0.5, 0.0],
            &[1.0, 0.5, 0.0, 9.0],
            &[-3.0, -1.0, -1.0, -1.0],
            &[5.0, 1.0, 2.0, 1.0],
            1e-9,
        );
        assert_eq!((b.lower, b.upper), (-1.5, 0.5));
        assert_eq!((b.lower_joint, b.upper_joint), (Some(1), Some(1)));
        assert!(!b.inverted());
        assert_eq!(b.issue, None);
    }

    #[test]
    fn bounds_invert_when_beta2_exceeds_a_limit_with_small_beta1() {
        // thesis §4.7: β2 > τmax with small β1 of the same sign gives a very negative σ̈max
        // joint 0: β1 = 0.01, β2 = 1.5, τ ∈ [−1, 1] → [(−1−1.5)/0.01, (1−1.5)/0.01] = [−250, −50]
        let b = acceleration_bounds(&[0.01], &[1.5], &[-1.0], &[1.0], 1e-6);
        assert!((b.lower + 250.0).abs() < 1e-12 && (b.upper + 50.0).abs() < 1e-12);
        assert!(!b.inverted());
        // with joint 1 (β1 = 1, β2 = 0, τ ∈ [−2, 2] → [−2, 2]): lower −2 > upper −50
        let b = acceleration_bounds(&[0.01, 1.0], &[1.5, 0.0], &[-1.0, -2.0], &[1.0, 2.0], 1e-6);
        assert_eq!(b.lower, -2.0);
        assert_eq!((b.lower_joint, b.upper_joint), (Some(1), Some(0)));
        assert!(b.inverted());
    }

    #[test]
    fn no_joint_means_no_bound() {
        assert_eq!(acceleration_bounds(&[], &[], &[], &[], 0.0), AccelBounds::UNBOUNDED);
    }

    #[test]
    fn infinite_open_side_limits_mean_no_limit() {
        let b = acceleration_bounds(&[1.0], &[0.0], &[f64::NEG_INFINITY], &[3.0], 0.0);
        assert_eq!((b.lower, b.upper, b.lower_joint, b.upper_joint), (f64::NEG_INFINITY, 3.0, None, Some(0)));
        assert_eq!(b.issue, None);
    }

    #[test]
    fn unusable_inputs_are_reported_with_the_joint() {
        let nan = f64::NAN;
        let b = acceleration_bounds(&[1.0, nan], &[0.0, 0.0], &[-1.0; 2], &[1.0; 2], 0.0);
        assert_eq!(b.issue, Some(BoundsIssue::NonFinite { joint: 1 }));
        let b = acceleration_bounds(&[1.0], &[f64::INFINITY], &[-1.0], &[1.0], 0.0);
        assert_eq!(b.issue, Some(BoundsIssue::NonFinite { joint: 0 }));
        let b = acceleration_bounds(&[1.0], &[0.0], &[f64::INFINITY], &[1.0], 0.0);
        assert_eq!(b.issue, Some(BoundsIssue::NonFinite { joint: 0 }));
        let b = acceleration_bounds(&[1.0], &[0.0], &[-1.0], &[nan], 0.0);
        assert_eq!(b.issue, Some(BoundsIssue::NonFinite { joint: 0 }));
        let b = acceleration_bounds(&[1.0, 1.0], &[0.0], &[-1.0], &[1.0], 0.0);
        assert_eq!(b.issue, Some(BoundsIssue::LengthMismatch));
    }
}

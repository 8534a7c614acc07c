//! Time along one interval of a speed profile whose `s̈` is linear in `s`: the interval's
//! duration, the time to a point inside it, and the inverse (where the path is at a time).
//!
//! On an interval `s_k … s_{k+1}` (`Δs = s_{k+1} − s_k`, `σ = (s − s_k)/Δs ∈ [0, 1]`) with
//! `δ` the change of `s̈` across it (1/s²):
//!
//! ```text
//! b(σ) = (1 − σ) b_k + σ b_{k+1} − Δs δ σ (1 − σ),      s̈(σ) = a_k + (σ − ½) δ,
//! a_k  = (b_{k+1} − b_k) / (2 Δs)                         (so db/ds = 2 s̈)
//! ```
//!
//! The time is `Δs ∫₀¹ dσ / √b(σ)`. The textbook antiderivatives (a logarithm for `δ > 0`,
//! an arcsine for `δ < 0`) lose every digit as `δ → 0`; with `r = √b` at the two ends and
//! `w = √(Δs |δ|)` both rationalise to
//!
//! ```text
//! Δt = 2 Δs / (r_k + r_{k+1}) · F(x),   x = w / (r_k + r_{k+1}),
//! F(x) = atanh(x) / x  (δ > 0),         F(x) = atan(x) / x  (δ < 0),
//! ```
//!
//! which has no cancellation anywhere: `F(0) = 1` is today's `2 Δs / (√b_k + √b_{k+1})`
//! exactly, and below `x = 10⁻³` a three-term series replaces the quotient (truncation
//! `x⁶/7 < 2·10⁻¹⁹`). The part `[0, σ]` of an interval is again such an interval (length
//! `σ Δs`, ends `b_k`, `b(σ)`, `w → σ w`), which gives the time to a point. A rest end
//! (`b = 0`) is an integrable `1/√` singularity and needs no special case. For `δ > 0` the
//! profile stays positive between the nodes exactly when `x < 1`; for `δ < 0` always, and
//! even `b_k = b_{k+1} = 0` is traversed, in `π Δs / w`.
//!
//! Pure arithmetic on one interval; [`crate::trajectory::TimeLaw`] strings them together.

/// Below this `x = w / (r_k + r_{k+1})` the series of `atanh(x)/x`, `atan(x)/x` is used.
const SERIES_BELOW: f64 = 1e-3;

/// Newton steps (safeguarded by bisection) at most when inverting the time.
const MAX_ITERATIONS: usize = 200;

/// Relative size of a Newton step in `σ` under which the inverse has converged (the next
/// step, quadratically smaller, is below round-off).
const STEP_TOLERANCE: f64 = 1e-14;

/// Why an interval of a profile cannot be traversed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntervalError {
    /// `Δs` not finite and > 0, a `b` not finite and ≥ 0, or `δ` (or `Δs δ`) not finite.
    Invalid,
    /// `b = 0` at both ends and `δ ≥ 0` (or `Δs δ` below the smallest `f64`): the path
    /// never moves.
    Stall,
    /// `δ > 0` bends `b` down to `b_min ≤ 0` at `σ` (inside, or at a rest end whose `s̈`
    /// does not carry the path away): the time is infinite.
    ZeroSpeed {
        /// Fraction `σ ∈ [0, 1]` of the interval where `b` is smallest.
        sigma: f64,
        /// That smallest `b` (≤ 0 up to round-off).
        b_min: f64,
    },
}

/// One interval of a profile with `s̈` linear in `s` (see the module comment), ready to be
/// timed. Built by [`QuadraticInterval::new`], which checks it can be traversed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticInterval {
    /// `Δs`.
    ds: f64,
    /// `b` at the two ends (1/s²).
    b0: f64,
    b1: f64,
    /// `√b` at the two ends (1/s).
    r0: f64,
    r1: f64,
    /// `δ` (1/s²).
    delta: f64,
    /// `Δs δ`, the `σ²` coefficient of `b(σ)`.
    c2: f64,
    /// `√(Δs |δ|)` (1/s).
    w: f64,
    /// `Δt` (s).
    duration: f64,
}

impl QuadraticInterval {
    /// The interval of length `ds` with `b = ṡ²` equal to `b0`, `b1` (≥ 0) at its ends and
    /// `s̈` changing by `delta` (1/s²) across it.
    pub fn new(ds: f64, b0: f64, b1: f64, delta: f64) -> Result<Self, IntervalError> {
        let c2 = ds * delta;
        let valid = ds > 0.0 && ds.is_finite() && b0 >= 0.0 && b1 >= 0.0 && b0.is_finite() && b1.is_finite();
        if !(valid && c2.is_finite()) {
            return Err(IntervalError::Invalid);
        }
        let (r0, r1, w) = (b0.sqrt(), b1.sqrt(), c2.abs().sqrt());
        let mut q = Self { ds, b0, b1, r0, r1, delta, c2, w, duration: 0.0 };
        if r0 + r1 == 0.0 && !(delta < 0.0 && w > 0.0) {
            return Err(IntervalError::Stall);
        }
        if delta > 0.0 && w >= r0 + r1 {
            // convex: the smallest b is at σ* = ½ − (b1 − b0) / (2 Δs δ)
            let sigma = (0.5 - (b1 - b0) / (2.0 * c2)).clamp(0.0, 1.0);
            return Err(IntervalError::ZeroSpeed { sigma, b_min: q.b_at(sigma) });
        }
        q.duration = span_time(ds, r0, r1, w, delta > 0.0);
        Ok(q)
    }

    /// `Δs` of the interval.
    pub fn length(&self) -> f64 {
        self.ds
    }

    /// `δ`, the change of `s̈` across the interval (1/s²).
    pub fn delta(&self) -> f64 {
        self.delta
    }

    /// Time to traverse the interval, `Δs ∫₀¹ dσ / √b(σ)` (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// `b = ṡ²` at fraction `σ` of the interval (1/s²), written so that it is accurate near a
    /// rest end (a factor `σ` or `1 − σ` on the terms that vanish there).
    pub fn b_at(&self, sigma: f64) -> f64 {
        (1.0 - sigma) * self.b0 + sigma * (self.b1 - self.c2 * (1.0 - sigma))
    }

    /// `ṡ = √b` at fraction `σ` (1/s); a round-off negative `b` next to a rest end reads as 0.
    pub fn speed_at(&self, sigma: f64) -> f64 {
        self.b_at(sigma).max(0.0).sqrt()
    }

    /// `s̈ = a_k + (σ − ½) δ` at fraction `σ` (1/s²).
    pub fn acceleration_at(&self, sigma: f64) -> f64 {
        (self.b1 - self.b0) / (2.0 * self.ds) + (sigma - 0.5) * self.delta
    }

    /// Time from the start of the interval to fraction `σ` (clamped to `[0, 1]`) in s;
    /// increasing in `σ`, [`duration`](Self::duration) at `σ = 1`.
    pub fn time_to(&self, sigma: f64) -> f64 {
        if sigma.is_nan() || sigma <= 0.0 {
            return 0.0;
        }
        if sigma >= 1.0 {
            return self.duration;
        }
        span_time(sigma * self.ds, self.r0, self.speed_at(sigma), sigma * self.w, self.delta > 0.0)
    }

    /// The fraction `σ ∈ [0, 1]` of the interval reached at time `tau` after its start
    /// (clamped to `[0, Δt]`): the inverse of [`time_to`](Self::time_to), to round-off.
    ///
    /// Newton on the increasing `time_to(σ) − tau` (slope `Δs / √b(σ)`), bracketed and
    /// falling back to bisection, started from the closed-form solution of `s̈ = a(s)`.
    pub fn fraction_at(&self, tau: f64) -> f64 {
        if tau.is_nan() || tau <= 0.0 {
            return 0.0;
        }
        if tau >= self.duration {
            return 1.0;
        }
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        let guess = self.forward_fraction(tau);
        let mut sigma = if guess > 0.0 && guess < 1.0 { guess } else { 0.5 };
        for _ in 0..MAX_ITERATIONS {
            let f = self.time_to(sigma) - tau;
            let step = f * self.speed_at(sigma) / self.ds;
            // converged when the next step would be quadratically smaller, below round-off
            // (a zero step with f ≠ 0 is a rest end's zero slope: bisect instead)
            if f == 0.0 || (step != 0.0 && step.abs() <= STEP_TOLERANCE * sigma) {
                return (sigma - step).clamp(0.0, 1.0);
            }
            if f > 0.0 {
                hi = sigma;
            } else {
                lo = sigma;
            }
            let newton = sigma - step;
            sigma = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
            if hi - lo <= f64::EPSILON * hi {
                break;
            }
        }
        sigma
    }

    /// `σ` at time `tau` from the explicit solution of `s̈ = a₀ + β (s − s_k)` (`β = δ/Δs`)
    /// from the start: `s − s_k = √b_k τ S(y) + ½ a₀ τ² S(y/2)²`, `y = √|β| τ`, with
    /// `S = sinh(y)/y` (`δ > 0`) or `sin(y)/y`. Exact in exact arithmetic but prone to
    /// cancellation when the path decelerates, so only the inverse's starting point.
    fn forward_fraction(&self, tau: f64) -> f64 {
        let a0 = self.acceleration_at(0.0);
        let y = (self.delta.abs() / self.ds).sqrt() * tau;
        let convex = self.delta > 0.0;
        let (s1, s2) = (sinc(y, convex), sinc(0.5 * y, convex));
        (self.r0 * tau * s1 + 0.5 * a0 * tau * tau * s2 * s2) / self.ds
    }
}

/// Time over the part `[0, σ]` of an interval, of length `len = σ Δs`, end speeds `ra`, `rb`
/// and `w = σ √(Δs |δ|)`: `2 len / (ra + rb) · F(w / (ra + rb))` (module comment).
fn span_time(len: f64, ra: f64, rb: f64, w: f64, convex: bool) -> f64 {
    let sum = ra + rb;
    let x = w / sum;
    if x < SERIES_BELOW {
        // atanh(x)/x = 1 + x²/3 + x⁴/5 + …, atan(x)/x = 1 − x²/3 + x⁴/5 − …; exactly 1 at x = 0
        let sign = if convex { 1.0 } else { -1.0 };
        let x2 = x * x;
        return 2.0 * len / sum * (1.0 + sign * x2 * (1.0 / 3.0 + sign * x2 / 5.0));
    }
    // written without dividing by `sum`, which is 0 for δ < 0 with rest at both ends
    let angle = if convex { x.atanh() } else { x.atan() };
    2.0 * len * angle / w
}

/// `sinh(y)/y` (`convex`) or `sin(y)/y`, 1 at `y = 0`.
fn sinc(y: f64, convex: bool) -> f64 {
    if y.abs() < 1e-4 {
        let sign = if convex { 1.0 } else { -1.0 };
        return 1.0 + sign * y * y / 6.0;
    }
    if convex {
        y.sinh() / y
    } else {
        y.sin() / y
    }
}

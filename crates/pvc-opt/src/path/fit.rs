//! Fitting a dense recording (a lead-through log) with a least-squares cubic spline whose
//! knots are added where the fit is worst — the thesis's §4.2 trade-off between fit and spline
//! size, made explicit: the user gives a tolerance ([`FitOptions`]), the [`FitReport`] says
//! what it cost (knots) and what it achieved (largest and RMS deviation, noise estimate).
//! The entry point is [`CubicSpline::fit_recording`].
//!
//! ## 1. The parameter of each sample
//!
//! Each sample gets `s_k ∈ [0, 1]` by cumulative chord length in joint space, made robust to
//! sensor noise and pauses. Plain chord length `Σ |q_{k+1} − q_k|` sums the noise: with
//! σ ≈ 1e-4 rad on 6 joints each 4 ms step gains ~3.5e-4 rad of spurious length, comparable to
//! the true step of a slow hand-guided motion, and a one-second pause adds as much length as
//! a real move of ~0.09 rad where the path does not move at all. Smoothing the samples first
//! (a moving average) cures the noise but lags at abrupt stops, so that `q(s)` gets a
//! near-kink there that no reasonable spline follows (tried: the fit then stalls at the
//! pauses). Instead:
//!
//! 1. **Noise level** per joint from the samples themselves: for white noise on a smooth
//!    motion sampled finely, second differences `q_{k+1} − 2q_k + q_{k−1}` are noise of
//!    variance `6σ²`, so `σ_j = 1.4826 · median|Δ²q_j| / √6` (the median ignores the few large
//!    second differences of fast changes; exact zeros, from held or repeated samples, are
//!    left out). Reported as [`FitReport::noise_std`].
//! 2. **Anchors**: walking the recording, a sample becomes the next anchor once it lies more
//!    than `r = noise_deadband · √(Σ σ_j²)` from the last anchor ([`FitOptions::noise_deadband`],
//!    default 4); the last sample closes the walk. In a pause no sample leaves that ball (for
//!    6 joints the distance between two noisy copies of one point exceeds `r` with
//!    probability ~1e-8), so a pause adds no length; during motion anchors come every few
//!    samples and the noise inflates each chord by only ~6 % (`√(r² + 2σ²)/r`). An anchor's
//!    `s` is the cumulative chord between anchors.
//! 3. **Between anchors** `a` and `b` a sample gets `s_a` plus its projection on the chord
//!    `q_b − q_a`, clamped to it: the samples of a pause land where the robot stood, whatever
//!    the pause's duration.
//! 4. **Monotone**: projections jitter with the noise, so the sequence is replaced by its
//!    least-squares non-decreasing fit (isotonic regression, pool adjacent violators); the
//!    samples of a pause then share (nearly) one `s`. Finally `s` is normalised to `[0, 1]`.
//!
//! Ties and zero-length steps (repeated samples) are harmless: least squares does not need
//! distinct abscissae, and the knot rule below counts *distinct* parameters, so they cannot
//! make the system singular. A sample's parameter carries the along-path part of its noise,
//! so `f(s_k) − q_k` contains it; the curve itself lies closer to the true path than the
//! samples do (tested against a known curve in `tests/paths.rs`).
//!
//! ## 2. The fit for given knots
//!
//! For the current breakpoints, the least-squares C2 cubic spline: B-spline basis with the
//! ends of the knot vector repeated four times, observation matrix triangularised row by row
//! with Givens rotations into an upper band of width 4 (Dierckx, *Curve and Surface Fitting
//! with Splines*, 1993, §4.1, as in FITPACK) — a QR factorisation, so the normal equations'
//! squared condition number never appears; O(samples) time, O(knots) memory, one
//! factorisation for all joints. It is converted to the piecewise-polynomial layout of
//! [`CubicSpline`], and deviations are measured on the converted spline (what the user gets).
//!
//! ## 3. Where knots are added
//!
//! Stop when the largest deviation over all samples and joints is within
//! [`FitOptions::tolerance`]. Otherwise bisect every knot span whose own deviation exceeds it
//! — at its midpoint, or at its median sample when the midpoint would leave a half with fewer
//! than [`FitOptions::min_samples_per_segment`] distinct parameters — and refit.
//!
//! The loop ends: each round adds at least one knot, a span is never split below
//! `min_samples_per_segment` distinct samples, nor the spline beyond
//! [`FitOptions::max_knots`]. A tolerance below what the data allow — below ~4× the noise's
//! standard deviation, since the largest of thousands of noise samples is about that, and a
//! least-squares fit averages noise rather than chasing it — ends with
//! [`PathError::ToleranceNotMet`] carrying the best (smallest) largest deviation reached, or,
//! with [`FitOptions::best_effort`], with that best fit and
//! [`FitReport::tolerance_met`]` = false`.

use super::bspline::{least_squares, span_from};
use super::param::{noise_std, recording_parameters};
use super::{check_rows, CubicSpline, PathError};

/// Options of [`CubicSpline::fit_recording`].
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// Largest allowed deviation `|f(s_k) − q_k|` of any joint at any sample (rad).
    /// Default 1e-3 rad (≈ 0.06°, ~0.5 mm at the IRB140's 0.5 m reach per joint).
    pub tolerance: f64,
    /// Equal knot spans of the first fit (≥ 1). Default 4.
    pub initial_segments: usize,
    /// Cap on breakpoints (both ends included, ≥ 2). Default 1000.
    pub max_knots: usize,
    /// Fewest distinct sample parameters a knot span may hold (≥ 4, which keeps the
    /// least-squares problem well posed). Default 8.
    pub min_samples_per_segment: usize,
    /// Radius of the chord-length deadband in units of the estimated noise deviation
    /// `√(Σ σ_j²)` (finite, ≥ 0; 0 = plain chord length through every sample). Default 4.
    pub noise_deadband: f64,
    /// When the tolerance cannot be met: `false` (default) returns
    /// [`PathError::ToleranceNotMet`]; `true` returns the best fit found, with
    /// [`FitReport::tolerance_met`] `false`.
    pub best_effort: bool,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-3,
            initial_segments: 4,
            max_knots: 1000,
            min_samples_per_segment: 8,
            noise_deadband: 4.0,
            best_effort: false,
        }
    }
}

impl FitOptions {
    /// Default options with the given tolerance (rad).
    pub fn with_tolerance(tolerance: f64) -> Self {
        Self { tolerance, ..Self::default() }
    }

    fn check(&self) -> Result<(), PathError> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(PathError::BadTolerance { tolerance: self.tolerance });
        }
        let bad = |name, reason| Err(PathError::BadOption { name, reason });
        if self.initial_segments == 0 {
            return bad("initial_segments", "must be at least 1");
        }
        if self.max_knots < 2 {
            return bad("max_knots", "must be at least 2 (one segment)");
        }
        if self.min_samples_per_segment < 4 {
            return bad("min_samples_per_segment", "must be at least 4 (a cubic has 4 coefficients)");
        }
        if !(self.noise_deadband.is_finite() && self.noise_deadband >= 0.0) {
            return bad("noise_deadband", "must be finite and at least 0 (0 = plain chord length)");
        }
        Ok(())
    }
}

/// What a fit achieved. Deviations are `|f(s_k) − q_k|` of the returned spline, in rad.
#[derive(Clone, Debug, PartialEq)]
pub struct FitReport {
    /// Largest deviation over all samples and joints (rad).
    pub max_deviation: f64,
    /// Root mean square of the deviations over all samples and joints (rad): close to the
    /// noise level once the fit follows the motion.
    pub rms_deviation: f64,
    /// Sample (0-based row) with the largest deviation.
    pub worst_sample: usize,
    /// Joint (0-based) with the largest deviation.
    pub worst_joint: usize,
    /// Breakpoints of the spline, both ends included (segments + 1).
    pub knots: usize,
    /// Samples in the recording.
    pub samples: usize,
    /// Fits solved (refinement rounds).
    pub iterations: usize,
    /// Whether `max_deviation ≤ tolerance` (false only with [`FitOptions::best_effort`]).
    pub tolerance_met: bool,
    /// The parameter `s_k ∈ [0, 1]` given to each sample (non-decreasing).
    pub sample_s: Vec<f64>,
    /// Estimated standard deviation of the sensor noise of each joint (rad), from second
    /// differences of the samples: a tolerance below ~4× the largest can rarely be met.
    pub noise_std: Vec<f64>,
}

impl CubicSpline {
    /// Least-squares C2 cubic spline through a dense recording (`samples` row-major
    /// `n × dof`, rad), with knots added until every sample is within `options.tolerance`
    /// (the [`fit`](crate::path::fit) module gives the algorithm and the parametrisation).
    ///
    /// Errors: [`PathError::ZeroDof`], [`PathError::RaggedData`],
    /// [`PathError::TooFewWaypoints`] (fewer than 4 samples, or fewer than 4 distinct
    /// parameters), [`PathError::NonFinite`], [`PathError::NoMotion`],
    /// [`PathError::BadTolerance`], [`PathError::BadOption`], [`PathError::ToleranceNotMet`].
    pub fn fit_recording(samples: &[f64], dof: usize, options: &FitOptions) -> Result<(Self, FitReport), PathError> {
        options.check()?;
        let n = check_rows(samples, dof, 4)?;
        let noise = noise_std(samples, dof);
        let radius = options.noise_deadband * noise.iter().map(|x| x * x).sum::<f64>().sqrt();
        let s = recording_parameters(samples, dof, radius)?;
        let distinct = count_distinct(&s);
        if distinct < 4 {
            return Err(PathError::TooFewWaypoints { got: distinct, need: 4 });
        }
        let mut breaks = initial_breaks(&s, options);
        let mut best: Option<(CubicSpline, Deviations)> = None;
        let mut iterations = 0;
        loop {
            iterations += 1;
            let spline = least_squares(samples, &s, dof, &breaks)?;
            let dev = deviations(&spline, samples, &s);
            let refined = if dev.max <= options.tolerance { None } else { refine(&breaks, &s, &dev.per_span, options) };
            let better = match &best {
                Some((_, b)) => dev.max < b.max,
                None => true,
            };
            if better {
                best = Some((spline, dev));
            }
            match refined {
                Some(next) => breaks = next,
                None => return finish(best, (s, noise), n, iterations, options),
            }
        }
    }
}

fn finish(
    best: Option<(CubicSpline, Deviations)>,
    (sample_s, noise_std): (Vec<f64>, Vec<f64>),
    samples: usize,
    iterations: usize,
    options: &FitOptions,
) -> Result<(CubicSpline, FitReport), PathError> {
    let Some((spline, dev)) = best else {
        return Err(PathError::SingularFit { index: 0 });
    };
    let tolerance_met = dev.max <= options.tolerance;
    let knots = spline.breaks().len();
    if !tolerance_met && !options.best_effort {
        return Err(PathError::ToleranceNotMet {
            achieved: dev.max,
            tolerance: options.tolerance,
            knots,
            worst_sample: dev.worst_sample,
            worst_joint: dev.worst_joint,
        });
    }
    let report = FitReport {
        max_deviation: dev.max,
        rms_deviation: dev.rms,
        worst_sample: dev.worst_sample,
        worst_joint: dev.worst_joint,
        knots,
        samples,
        iterations,
        tolerance_met,
        sample_s,
        noise_std,
    };
    Ok((spline, report))
}

fn count_distinct(s: &[f64]) -> usize {
    1 + s.windows(2).filter(|w| w[1] > w[0]).count()
}

/// Distinct parameters in `[a, b)` (or `[a, b]` when `closed`), `s` sorted.
fn distinct_in(s: &[f64], a: f64, b: f64, closed: bool) -> usize {
    let lo = s.partition_point(|&x| x < a);
    let hi = if closed { s.partition_point(|&x| x <= b) } else { s.partition_point(|&x| x < b) };
    if hi > lo {
        count_distinct(&s[lo..hi])
    } else {
        0
    }
}

/// `initial_segments` equal spans, dropping any interior break that would leave a span with
/// too few distinct samples.
fn initial_breaks(s: &[f64], options: &FitOptions) -> Vec<f64> {
    let want = options.initial_segments.min(options.max_knots - 1);
    let need = options.min_samples_per_segment;
    let mut breaks = vec![0.0];
    for i in 1..want {
        let b = i as f64 / want as f64;
        let last = breaks[breaks.len() - 1];
        if distinct_in(s, last, b, false) >= need && distinct_in(s, b, 1.0, true) >= need {
            breaks.push(b);
        }
    }
    breaks.push(1.0);
    breaks
}

/// The breakpoints after bisecting every span whose deviation exceeds the tolerance (worst
/// first, while under the knot cap); `None` when no span can be split.
fn refine(breaks: &[f64], s: &[f64], per_span: &[f64], options: &FitOptions) -> Option<Vec<f64>> {
    let spans = breaks.len() - 1;
    if per_span.len() != spans {
        return None;
    }
    let mut order: Vec<usize> = (0..spans).filter(|&i| per_span[i] > options.tolerance).collect();
    order.sort_by(|&a, &b| per_span[b].total_cmp(&per_span[a]));
    let room = options.max_knots.saturating_sub(breaks.len());
    let mut cuts: Vec<f64> = order.into_iter().filter_map(|i| split_point(breaks, s, i, options)).take(room).collect();
    if cuts.is_empty() {
        return None;
    }
    cuts.extend_from_slice(breaks);
    cuts.sort_by(f64::total_cmp);
    Some(cuts)
}

/// Where to split span `i`: its midpoint, else its median distinct sample, provided both
/// halves keep `min_samples_per_segment` distinct parameters.
fn split_point(breaks: &[f64], s: &[f64], i: usize, options: &FitOptions) -> Option<f64> {
    let (a, b) = (breaks[i], breaks[i + 1]);
    let closed = i + 2 == breaks.len();
    let need = options.min_samples_per_segment;
    let ok = |c: f64| c > a && c < b && distinct_in(s, a, c, false) >= need && distinct_in(s, c, b, closed) >= need;
    let mid = 0.5 * (a + b);
    if ok(mid) {
        return Some(mid);
    }
    let lo = s.partition_point(|&x| x < a);
    let hi = if closed { s.len() } else { s.partition_point(|&x| x < b) };
    let median = s.get(lo + (hi - lo) / 2).copied()?;
    ok(median).then_some(median)
}

/// Deviations of a fit from the samples: overall and per knot span.
struct Deviations {
    max: f64,
    rms: f64,
    worst_sample: usize,
    worst_joint: usize,
    per_span: Vec<f64>,
}

fn deviations(spline: &CubicSpline, samples: &[f64], s: &[f64]) -> Deviations {
    let dof = spline.dof();
    let view = spline.as_ref();
    let breaks = spline.breaks();
    let mut dev =
        Deviations { max: 0.0, rms: 0.0, worst_sample: 0, worst_joint: 0, per_span: vec![0.0; breaks.len() - 1] };
    let (mut q, mut dq, mut ddq) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
    let (mut hint, mut span, mut sum_sq) = (0, 0, 0.0);
    for (k, &sk) in s.iter().enumerate() {
        hint = view.eval_from(hint, sk, &mut q, &mut dq, &mut ddq);
        span = span_from(breaks, span, sk);
        for j in 0..dof {
            let e = (q[j] - samples[k * dof + j]).abs();
            // a NaN (overflowed coefficients) must never pass for a small deviation
            let e = if e.is_nan() { f64::INFINITY } else { e };
            sum_sq += e * e;
            dev.per_span[span] = dev.per_span[span].max(e);
            if e > dev.max {
                (dev.max, dev.worst_sample, dev.worst_joint) = (e, k, j);
            }
        }
    }
    dev.rms = (sum_sq / (s.len() * dof) as f64).sqrt();
    dev
}

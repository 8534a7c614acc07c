//! Time-domain trajectories from a solved speed profile: `t, s, ṡ, s̈, q, q̇, q̈, τ` at a
//! fixed sample time `dt`.
//!
//! Exact within the discretisation of [`crate::rows`]: on interval `k` the profile has
//! `b = ṡ²` linear in `s` and `s̈ = a_k` constant, so in time
//!
//! ```text
//! ṡ(t) = √b_k + a_k (t − t_k),   s(t) = s_k + √b_k (t − t_k) + a_k (t − t_k)² / 2,
//! t_{k+1} − t_k = 2 Δs_k / (√b_k + √b_{k+1})          (DESIGN.md, the time objective)
//! ```
//!
//! with `a_k = (b_{k+1} − b_k) / (2 Δs_k)`. Sampling forward in time needs no root of the
//! quadratic, so `a_k ≈ 0` (constant speed) and `b = 0` at rest ends need no special case;
//! only an interval with `b = 0` at both ends (never traversed) is an error.
//!
//! A second-order profile ([`TimeLaw::with_delta`]) lets `s̈` vary linearly across interval
//! `k`, by `δ_k` (jumps allowed at the nodes): `s̈ = a_k + (σ − ½) δ_k` and
//! `b = (1 − σ) b_k + σ b_{k+1} − Δs_k δ_k σ (1 − σ)` at `σ = (s − s_k)/Δs_k`. Its interval
//! times are exact closed forms and `s(t)` their inverse ([`crate::interval_time`]);
//! intervals with `δ_k = 0` keep the formulas above bit for bit. The joint-space
//! values follow by the chain rule (thesis eq. 2.13): `q = f(s)`, `q̇ = f'(s) ṡ`,
//! `q̈ = f'(s) s̈ + f''(s) ṡ²`; the inputs `τ` are the values of the constraints' rows of kind
//! [`RowKind::Input`] at `(s, a = s̈, b = ṡ²)`.
//!
//! ```
//! use std::sync::Arc;
//! use pvc_opt::{models::LinearDynamics, path::Line, problem::Problem, solve::{solve, SolveSettings}};
//! // the thesis's example (eq. 2.8–2.11): two joints along a line, |τ| ≤ 1, rest to rest
//! let line = Line::new(&[0.0, 0.0], &[4.0, 1.0])?;
//! let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2])?;
//! let problem = Problem::new(Arc::new(line)).with(model);
//! let sol = solve(&problem, &SolveSettings { intervals: 50, ..SolveSettings::default() })?;
//! let traj = sol.trajectory(&problem, 0.004)?; // a sample every 4 ms
//! let last = traj.len() - 1;
//! assert!((traj.t[last] - sol.traversal_time).abs() < 1e-9);
//! assert_eq!(traj.q_at(last), Some(&[4.0, 1.0][..]));
//! assert_eq!(traj.inputs, 2); // τ1, τ2 of the model at every sample
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! This file only converts; it does not check limits (that is the job of `crate::check`) and
//! does no I/O.
//!
//! Units: `t` in s, `s` dimensionless, `ṡ` in 1/s, `s̈` in 1/s², `q` in rad, `q̇` in rad/s,
//! `q̈` in rad/s², `τ` in the units of the model's input (N·m, or the thesis's velocity
//! reference in rad/s).

use crate::interval_time::{IntervalError, QuadraticInterval};
use crate::problem::Problem;
use crate::rows::{Constraint, PathPoint, Row, RowKind};
use crate::solution::Solution;
use pvc_core::path::PathEval;

/// Largest number of samples a trajectory may hold (guards against `dt` far too small for
/// `T`; 10⁷ samples of a 6-axis trajectory take about 1.8 GB).
pub const MAX_SAMPLES: usize = 10_000_000;

/// Relative tolerance under which a negative `b_k` from a solver counts as round-off and is
/// read as 0 (relative to `max(1, max_k b_k)`).
pub const NEGATIVE_B_TOLERANCE: f64 = 1e-9;

/// Why a trajectory could not be sampled. Indices are 0-based.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// The sample time is not a finite positive number of seconds.
    #[error("sample time dt = {dt} s is not finite and > 0")]
    InvalidSampleTime {
        /// The given `dt` in s.
        dt: f64,
    },
    /// `T / dt` samples would exceed [`MAX_SAMPLES`].
    #[error("dt = {dt:e} s over T = {traversal_time} s needs {samples:e} samples, more than the limit {max}")]
    TooManySamples {
        /// The given `dt` in s.
        dt: f64,
        /// The profile's traversal time in s.
        traversal_time: f64,
        /// Samples needed (saturating).
        samples: f64,
        /// [`MAX_SAMPLES`].
        max: usize,
    },
    /// Fewer than two grid points.
    #[error("a profile needs at least 2 grid points, got {got}")]
    TooShort {
        /// Grid points given.
        got: usize,
    },
    /// The grid and the `b` table differ in length.
    #[error("grid has {grid} points but b has {b}")]
    LengthMismatch {
        /// Length of `s`.
        grid: usize,
        /// Length of `b`.
        b: usize,
    },
    /// A NaN or infinity in `s` or `b`.
    #[error("non-finite {what} at grid index {index}")]
    NonFinite {
        /// `"s"` or `"b"`.
        what: &'static str,
        /// Grid index.
        index: usize,
    },
    /// The grid is not strictly increasing.
    #[error("grid not strictly increasing at index {index} (s = {s})")]
    NotIncreasing {
        /// First index with `s[index] <= s[index - 1]`.
        index: usize,
        /// `s[index]`.
        s: f64,
    },
    /// `b = ṡ²` clearly negative (beyond round-off).
    #[error("negative b = {b} (ṡ²) at grid index {index}, s = {s}")]
    NegativeSpeed {
        /// Grid index.
        index: usize,
        /// `s` there.
        s: f64,
        /// The negative `b`.
        b: f64,
    },
    /// `b = 0` at both ends of an interval: the path would stop there forever.
    #[error("interval {interval} (s = {s0} … {s1}) has zero speed at both ends: it is never traversed")]
    Stall {
        /// Interval index `k` (between nodes `k` and `k + 1`).
        interval: usize,
        /// `s_k`.
        s0: f64,
        /// `s_{k+1}`.
        s1: f64,
    },
    /// `δ` (the change of `s̈` across each interval) has neither one entry per interval nor none.
    #[error("δ (the change of s̈ across each interval) has {delta} entries but the grid has {intervals} intervals")]
    DeltaLength {
        /// Intervals of the grid (`s.len() − 1`).
        intervals: usize,
        /// Entries of `δ`.
        delta: usize,
    },
    /// `δ_k` is not finite, or so large that `Δs_k δ_k` overflows.
    #[error("the change of s̈ across interval {interval} (s = {s0} … {s1}) is δ = {delta} 1/s², not a finite number")]
    InvalidDelta {
        /// Interval index `k`.
        interval: usize,
        /// `s_k`.
        s0: f64,
        /// `s_{k+1}`.
        s1: f64,
        /// The given `δ_k` in 1/s².
        delta: f64,
    },
    /// `δ_k > 0` bends `b = ṡ²` below zero between the nodes (beyond round-off).
    #[error(
        "on interval {interval} (s = {s0} … {s1}) b = ṡ² falls to {b} at s = {s}, between the nodes: \
         the change of s̈ across it, δ = {delta} 1/s², is too large"
    )]
    NegativeSpeedBetweenNodes {
        /// Interval index `k`.
        interval: usize,
        /// `s_k`.
        s0: f64,
        /// `s_{k+1}`.
        s1: f64,
        /// `s` where `b` is smallest.
        s: f64,
        /// That `b` (< 0).
        b: f64,
        /// `δ_k` in 1/s².
        delta: f64,
    },
    /// `δ_k > 0` brings the speed to zero at `s` with no acceleration to carry the path past
    /// it (inside the interval, or at a rest end where `s̈` points back): infinite time.
    #[error(
        "on interval {interval} (s = {s0} … {s1}) the speed falls to zero at s = {s} and s̈ does not \
         carry the path past it: the interval is never traversed"
    )]
    StallWithin {
        /// Interval index `k`.
        interval: usize,
        /// `s_k`.
        s0: f64,
        /// `s_{k+1}`.
        s1: f64,
        /// `s` where the speed vanishes.
        s: f64,
    },
    /// The path's number of joints does not match what the trajectory was asked for.
    #[error("path has {path} joints but the profile was solved for {expected}")]
    DofMismatch {
        /// `dof` of the path.
        path: usize,
        /// `dof` expected.
        expected: usize,
    },
}

/// The time law `s(t)` of a profile `(s_k, b_k)`, and optionally `δ_k`: node times and
/// per-interval acceleration.
///
/// Built once by [`TimeLaw::new`] (`s̈` constant on each interval) or
/// [`TimeLaw::with_delta`] (`s̈` linear in `s` on each interval); [`TimeLaw::at`] evaluates
/// `(s, ṡ, s̈)` at any time, amortised O(1) when times increase.
#[derive(Clone, Debug)]
pub struct TimeLaw {
    s: Vec<f64>,
    /// `√b_k` (1/s), with round-off negatives read as 0.
    sd: Vec<f64>,
    /// `a_k = (b_{k+1} − b_k) / (2 Δs_k)` (1/s²), the mean `s̈` of each interval.
    a: Vec<f64>,
    /// `δ_k` (1/s²), the change of `s̈` across each interval (zeros from [`TimeLaw::new`]).
    delta: Vec<f64>,
    /// The timed interval where `δ_k ≠ 0` (`None` where the constant-`s̈` formulas apply);
    /// empty when every `δ_k = 0`.
    curved: Vec<Option<QuadraticInterval>>,
    /// `t_k` (s), `t_0 = 0`.
    t: Vec<f64>,
}

/// State along the path at one instant: `s`, `ṡ` (1/s), `s̈` (1/s²) and the interval used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathState {
    /// Path parameter.
    pub s: f64,
    /// Path speed `ṡ` in 1/s.
    pub sd: f64,
    /// Path acceleration `s̈` in 1/s²: the interval's `a_k`, plus `(σ − ½) δ_k` at
    /// `σ = (s − s_k)/Δs_k` on a law with `δ`.
    pub sdd: f64,
    /// Interval `k` the instant lies in.
    pub interval: usize,
}

impl TimeLaw {
    /// Builds the time law of grid `s` (strictly increasing) and `b_k = ṡ²` at its nodes,
    /// with `s̈ = a_k` constant on each interval.
    pub fn new(s: &[f64], b: &[f64]) -> Result<Self, TrajectoryError> {
        Self::with_delta(s, b, &[])
    }

    /// Like [`TimeLaw::new`] with `s̈` changing linearly across interval `k` by `delta[k]`
    /// (1/s², one per interval; empty means all 0): `s̈ = a_k + (σ − ½) δ_k` and
    /// `b = (1 − σ) b_k + σ b_{k+1} − Δs_k δ_k σ (1 − σ)` at `σ = (s − s_k)/Δs_k`.
    ///
    /// Errors, besides those of [`TimeLaw::new`]: `delta` of another length, a non-finite
    /// `δ_k`, and a `δ_k > 0` that bends `b` to zero or below between the nodes. With
    /// `δ_k < 0` an interval at rest at both ends is traversed (in `π √(Δs_k / |δ_k|)`).
    pub fn with_delta(s: &[f64], b: &[f64], delta: &[f64]) -> Result<Self, TrajectoryError> {
        validate_profile(s, b)?;
        validate_delta(s, delta)?;
        let (b, tol) = clean_speeds(s, b)?;
        let sd: Vec<f64> = b.iter().map(|x| x.sqrt()).collect();
        let n = s.len() - 1;
        let (mut a, mut t) = (Vec::with_capacity(n), Vec::with_capacity(n + 1));
        let mut curved = Vec::with_capacity(if delta.is_empty() { 0 } else { n });
        t.push(0.0);
        for k in 0..n {
            let ds = s[k + 1] - s[k];
            a.push((b[k + 1] - b[k]) / (2.0 * ds));
            let dk = delta.get(k).copied().unwrap_or(0.0);
            let q = if dk == 0.0 {
                None
            } else {
                Some(QuadraticInterval::new(ds, b[k], b[k + 1], dk).map_err(|e| interval_error(e, s, k, dk, tol))?)
            };
            let dt = match q {
                Some(q) => q.duration(),
                None if sd[k] + sd[k + 1] > 0.0 => 2.0 * ds / (sd[k] + sd[k + 1]),
                None => return Err(TrajectoryError::Stall { interval: k, s0: s[k], s1: s[k + 1] }),
            };
            if !delta.is_empty() {
                curved.push(q);
            }
            t.push(t[k] + dt);
        }
        let delta = if delta.is_empty() { vec![0.0; n] } else { delta.to_vec() };
        Ok(Self { s: s.to_vec(), sd, a, delta, curved, t })
    }

    /// Node times `t_k` in s (`t_0 = 0`, last = traversal time `T`).
    pub fn node_times(&self) -> &[f64] {
        &self.t
    }

    /// Traversal time `T = Σ Δt_k` in s, each interval's time exact for its profile
    /// (`2Δs_k / (√b_k + √b_{k+1})` where `δ_k = 0`).
    pub fn traversal_time(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// Path acceleration `a_k` (1/s²) on each interval, consistent with `b`: the constant
    /// `s̈`, or its mean on a law with `δ`.
    pub fn interval_accelerations(&self) -> &[f64] {
        &self.a
    }

    /// `δ_k` (1/s²), the change of `s̈` across each interval (all 0 for [`TimeLaw::new`]).
    pub fn deltas(&self) -> &[f64] {
        &self.delta
    }

    /// `s̈` at the start and at the end of interval `k`, `(a_k − δ_k/2, a_k + δ_k/2)` in
    /// 1/s²; `None` past the last interval.
    pub fn end_accelerations(&self, k: usize) -> Option<(f64, f64)> {
        let (a, d) = (*self.a.get(k)?, self.delta[k]);
        Some((a - 0.5 * d, a + 0.5 * d))
    }

    /// `(s, ṡ, s̈)` at time `t` (clamped to `[0, T]`), starting the interval search at
    /// `hint` (pass the previous result's `interval`). An instant on a node belongs to the
    /// interval that starts there (the last node to the last interval).
    pub fn at(&self, t: f64, hint: usize) -> PathState {
        let last = self.a.len() - 1;
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, self.traversal_time()) };
        let mut k = hint.min(last);
        while k < last && t >= self.t[k + 1] {
            k += 1;
        }
        while k > 0 && t < self.t[k] {
            k -= 1;
        }
        let curved = self.curved.get(k).copied().flatten();
        let a = self.a[k];
        if t >= self.t[k + 1] {
            // only at t = T: the end node exactly, free of round-off in the quadratic
            let sdd = curved.map_or(a, |q| q.acceleration_at(1.0));
            return PathState { s: self.s[k + 1], sd: self.sd[k + 1], sdd, interval: k };
        }
        let tau = (t - self.t[k]).max(0.0);
        if let Some(q) = curved {
            let sigma = q.fraction_at(tau);
            let s = (self.s[k] + sigma * q.length()).clamp(self.s[k], self.s[k + 1]);
            return PathState { s, sd: q.speed_at(sigma), sdd: q.acceleration_at(sigma), interval: k };
        }
        let sd = (self.sd[k] + a * tau).max(0.0);
        let s = (self.s[k] + self.sd[k] * tau + 0.5 * a * tau * tau).clamp(self.s[k], self.s[k + 1]);
        PathState { s, sd, sdd: a, interval: k }
    }
}

/// `δ` has one finite entry per interval of `s`, or none.
fn validate_delta(s: &[f64], delta: &[f64]) -> Result<(), TrajectoryError> {
    let n = s.len() - 1;
    if !delta.is_empty() && delta.len() != n {
        return Err(TrajectoryError::DeltaLength { intervals: n, delta: delta.len() });
    }
    match delta.iter().position(|d| !d.is_finite()) {
        Some(k) => Err(TrajectoryError::InvalidDelta { interval: k, s0: s[k], s1: s[k + 1], delta: delta[k] }),
        None => Ok(()),
    }
}

/// `b` with round-off negatives read as 0 (clearly negative ones are errors), and the
/// tolerance used (also for `b` between the nodes).
fn clean_speeds(s: &[f64], b: &[f64]) -> Result<(Vec<f64>, f64), TrajectoryError> {
    let b_max = b.iter().fold(1.0_f64, |m, &x| m.max(x));
    let tol = NEGATIVE_B_TOLERANCE * b_max;
    let mut clean = Vec::with_capacity(b.len());
    for (index, &bk) in b.iter().enumerate() {
        if bk < -tol {
            return Err(TrajectoryError::NegativeSpeed { index, s: s[index], b: bk });
        }
        clean.push(bk.max(0.0));
    }
    Ok((clean, tol))
}

/// The error of interval `k` (with `δ_k = delta`) in the profile's terms; a `b` below zero
/// by no more than `tol` counts as touching zero.
fn interval_error(e: IntervalError, s: &[f64], k: usize, delta: f64, tol: f64) -> TrajectoryError {
    let (s0, s1) = (s[k], s[k + 1]);
    match e {
        IntervalError::Invalid => TrajectoryError::InvalidDelta { interval: k, s0, s1, delta },
        IntervalError::Stall => TrajectoryError::Stall { interval: k, s0, s1 },
        IntervalError::ZeroSpeed { sigma, b_min } => {
            let at = s0 + sigma * (s1 - s0);
            if b_min < -tol {
                TrajectoryError::NegativeSpeedBetweenNodes { interval: k, s0, s1, s: at, b: b_min, delta }
            } else {
                TrajectoryError::StallWithin { interval: k, s0, s1, s: at }
            }
        }
    }
}

fn validate_profile(s: &[f64], b: &[f64]) -> Result<(), TrajectoryError> {
    if s.len() < 2 {
        return Err(TrajectoryError::TooShort { got: s.len() });
    }
    if b.len() != s.len() {
        return Err(TrajectoryError::LengthMismatch { grid: s.len(), b: b.len() });
    }
    for index in 0..s.len() {
        if !s[index].is_finite() {
            return Err(TrajectoryError::NonFinite { what: "s", index });
        }
        if !b[index].is_finite() {
            return Err(TrajectoryError::NonFinite { what: "b", index });
        }
        if index > 0 && s[index] <= s[index - 1] {
            return Err(TrajectoryError::NotIncreasing { index, s: s[index] });
        }
    }
    Ok(())
}

/// A trajectory sampled in time. Matrices are row-major: sample `i`, joint `j` at
/// `q[i * dof + j]`; inputs at `tau[i * inputs + j]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Sample times in s: `0, dt, 2dt, …` and a last sample at exactly `T` (unless `T` is a
    /// multiple of `dt`, where the uniform grid already ends on it).
    pub t: Vec<f64>,
    /// Path parameter at each sample.
    pub s: Vec<f64>,
    /// Path speed `ṡ` in 1/s.
    pub sd: Vec<f64>,
    /// Path acceleration `s̈` in 1/s².
    pub sdd: Vec<f64>,
    /// Joint positions `q = f(s)` in rad, `len × dof`.
    pub q: Vec<f64>,
    /// Joint velocities `q̇ = f'(s) ṡ` in rad/s, `len × dof`.
    pub qd: Vec<f64>,
    /// Joint accelerations `q̈ = f'(s) s̈ + f''(s) ṡ²` in rad/s², `len × dof`.
    pub qdd: Vec<f64>,
    /// Values of the [`RowKind::Input`] rows (in the model's input units), `len × inputs`;
    /// empty when no constraint has input rows.
    pub tau: Vec<f64>,
    /// Joint of each input column (`inputs` entries).
    pub input_joints: Vec<usize>,
    /// Number of joints.
    pub dof: usize,
    /// Number of input columns in [`tau`](Self::tau).
    pub inputs: usize,
    /// Traversal time `T` of the profile in s (equal to the last `t`).
    pub traversal_time: f64,
}

impl Trajectory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there is no sample (never for a trajectory built by this module).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// `q` of sample `i` (rad), `None` past the end.
    pub fn q_at(&self, i: usize) -> Option<&[f64]> {
        self.q.get(i * self.dof..(i + 1) * self.dof)
    }

    /// `q̇` of sample `i` (rad/s), `None` past the end.
    pub fn qd_at(&self, i: usize) -> Option<&[f64]> {
        self.qd.get(i * self.dof..(i + 1) * self.dof)
    }

    /// `q̈` of sample `i` (rad/s²), `None` past the end.
    pub fn qdd_at(&self, i: usize) -> Option<&[f64]> {
        self.qdd.get(i * self.dof..(i + 1) * self.dof)
    }

    /// Inputs of sample `i`, `None` past the end.
    pub fn tau_at(&self, i: usize) -> Option<&[f64]> {
        self.tau.get(i * self.inputs..(i + 1) * self.inputs)
    }
}

/// Sample times `0, dt, 2dt, …` up to `T`, plus `T` itself when the uniform grid misses it.
pub fn sample_times(traversal_time: f64, dt: f64) -> Result<Vec<f64>, TrajectoryError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(TrajectoryError::InvalidSampleTime { dt });
    }
    let steps = (traversal_time / dt).floor();
    let samples = steps + 2.0;
    if samples.is_nan() || samples > MAX_SAMPLES as f64 {
        return Err(TrajectoryError::TooManySamples { dt, traversal_time, samples, max: MAX_SAMPLES });
    }
    let steps = steps as usize;
    let mut t: Vec<f64> = (0..=steps).map(|i| i as f64 * dt).filter(|&ti| ti <= traversal_time).collect();
    // a last uniform sample within round-off of T is moved onto T; otherwise T is appended
    let last = t.len() - 1;
    if traversal_time - t[last] <= 1e-9 * dt {
        t[last] = traversal_time;
    } else {
        t.push(traversal_time);
    }
    Ok(t)
}

/// Samples the trajectory of profile `(s, b)` along `path` every `dt` seconds, with the
/// inputs `τ` taken from the [`RowKind::Input`] rows of `constraints`.
pub fn sample_profile(
    path: &dyn PathEval,
    constraints: &[&dyn Constraint],
    s: &[f64],
    b: &[f64],
    dt: f64,
) -> Result<Trajectory, TrajectoryError> {
    let law = TimeLaw::new(s, b)?;
    sample_law(path, constraints, &law, dt)
}

/// Like [`sample_profile`] for a [`TimeLaw`] already built.
pub fn sample_law(
    path: &dyn PathEval,
    constraints: &[&dyn Constraint],
    law: &TimeLaw,
    dt: f64,
) -> Result<Trajectory, TrajectoryError> {
    let t = sample_times(law.traversal_time(), dt)?;
    let dof = path.dof();
    let len = t.len();
    let mut out = Trajectory {
        s: Vec::with_capacity(len),
        sd: Vec::with_capacity(len),
        sdd: Vec::with_capacity(len),
        q: vec![0.0; len * dof],
        qd: vec![0.0; len * dof],
        qdd: vec![0.0; len * dof],
        tau: Vec::new(),
        input_joints: Vec::new(),
        dof,
        inputs: 0,
        traversal_time: law.traversal_time(),
        t: Vec::new(),
    };
    let (mut dq, mut ddq) = (vec![0.0; dof], vec![0.0; dof]);
    let mut rows: Vec<Row> = Vec::new();
    let mut hint = 0;
    for (i, &ti) in t.iter().enumerate() {
        let st = law.at(ti, hint);
        hint = st.interval;
        let q = &mut out.q[i * dof..(i + 1) * dof];
        path.eval(st.s, q, &mut dq, &mut ddq);
        for j in 0..dof {
            out.qd[i * dof + j] = dq[j] * st.sd;
            out.qdd[i * dof + j] = dq[j] * st.sdd + ddq[j] * st.sd * st.sd;
        }
        rows.clear();
        let point = PathPoint { s: st.s, q, dq: &dq, ddq: &ddq };
        for c in constraints {
            c.rows(&point, &mut rows);
        }
        push_inputs(&mut out, &rows, st, (i == 0).then_some(len));
        out.s.push(st.s);
        out.sd.push(st.sd);
        out.sdd.push(st.sdd);
    }
    out.t = t;
    Ok(out)
}

/// Appends the values of the input rows at `(a = s̈, b = ṡ²)`; the first sample fixes the
/// column layout (`first` carries the number of samples, to reserve).
fn push_inputs(out: &mut Trajectory, rows: &[Row], st: PathState, first: Option<usize>) {
    let inputs = rows.iter().filter(|r| r.label.kind == RowKind::Input);
    if let Some(len) = first {
        out.input_joints = inputs.clone().map(|r| r.label.joint).collect();
        out.inputs = out.input_joints.len();
        out.tau.reserve(out.inputs * len);
    }
    let b = st.sd * st.sd;
    out.tau.extend(inputs.take(out.inputs).map(|r| r.value(st.sdd, b)));
}

/// Samples the trajectory of `solution` along the path of `problem` every `dt` seconds; the
/// inputs `τ` come from the [`RowKind::Input`] rows of the problem's constraints (the same
/// rows the solver bounded). Uses `solution.s`, `solution.b` and `solution.delta` (its `a`
/// is derived from `b` in the same way).
pub fn sample(solution: &Solution, problem: &Problem, dt: f64) -> Result<Trajectory, TrajectoryError> {
    let path = problem.path();
    if path.dof() != solution.dof {
        return Err(TrajectoryError::DofMismatch { path: path.dof(), expected: solution.dof });
    }
    let constraints: Vec<&dyn Constraint> = problem.constraints().iter().map(|c| &**c).collect();
    let law = TimeLaw::with_delta(&solution.s, &solution.b, &solution.delta)?;
    sample_law(path, &constraints, &law, dt)
}

impl Solution {
    /// The time-domain trajectory sampled every `dt` seconds: see [`sample`].
    pub fn trajectory(&self, problem: &Problem, dt: f64) -> Result<Trajectory, TrajectoryError> {
        sample(self, problem, dt)
    }
}

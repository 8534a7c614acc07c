//! What a solve returns: the speed profile on the grid, inputs, time, status, iterations,
//! and the proof that the constraints hold ([`ConstraintCheck`]).

use std::time::Duration;

use pvc_core::profile::{Profile, ProfileError};

use crate::rows::RowLabel;

/// How a solve ended: every status of Clarabel's `clarabel::solver::SolverStatus`, so a caller
/// can never mistake a failure for a result, and pvc's own two that qualify a returned profile.
///
/// A [`Solution`] carries `Solved`, `AlmostSolved` (accepted by the settings and proven
/// feasible by the check), [`RefinementTargetMissed`](Self::RefinementTargetMissed) or
/// [`OptimalityNotProven`](Self::OptimalityNotProven); the Clarabel failures arrive in
/// `SolveError::Solver`. Only [`is_success`](Self::is_success) statuses mean "use this
/// profile as it is".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolveStatus {
    /// The solver has not run.
    Unsolved,
    /// Solved to the requested accuracy.
    Solved,
    /// Primal infeasible (certificate found).
    PrimalInfeasible,
    /// Dual infeasible: the problem is unbounded.
    DualInfeasible,
    /// Solved to reduced accuracy.
    AlmostSolved,
    /// Primal infeasible at reduced accuracy.
    AlmostPrimalInfeasible,
    /// Dual infeasible at reduced accuracy.
    AlmostDualInfeasible,
    /// Iteration limit reached.
    MaxIterations,
    /// Time limit reached.
    MaxTime,
    /// Numerical error.
    NumericalError,
    /// Stopped for lack of progress.
    InsufficientProgress,
    /// Stopped by a user callback.
    CallbackTerminated,
    /// Error level: grid refinement stopped (rounds, interval cap or a failed re-solve)
    /// with the dense-check violation above its target, so the limits are broken between the
    /// nodes by up to `check.dense_max` of the bound. The profile holds at the nodes only.
    RefinementTargetMissed,
    /// Error level: the reachability backend, chosen explicitly, returned a feasible profile
    /// whose proven optimality gap exceeds
    /// [`SolveSettings::accepted_gap`](crate::SolveSettings::accepted_gap)·T (see
    /// [`Solution::optimality`]); the SOCP backend finds the optimum.
    OptimalityNotProven,
}

impl SolveStatus {
    /// True for `Solved` and `AlmostSolved`: the profile is what was asked for. False for
    /// every failure and for the two qualified results.
    pub fn is_success(self) -> bool {
        matches!(self, Self::Solved | Self::AlmostSolved)
    }
}

impl From<clarabel::solver::SolverStatus> for SolveStatus {
    fn from(s: clarabel::solver::SolverStatus) -> Self {
        use clarabel::solver::SolverStatus as C;
        match s {
            C::Unsolved => Self::Unsolved,
            C::Solved => Self::Solved,
            C::PrimalInfeasible => Self::PrimalInfeasible,
            C::DualInfeasible => Self::DualInfeasible,
            C::AlmostSolved => Self::AlmostSolved,
            C::AlmostPrimalInfeasible => Self::AlmostPrimalInfeasible,
            C::AlmostDualInfeasible => Self::AlmostDualInfeasible,
            C::MaxIterations => Self::MaxIterations,
            C::MaxTime => Self::MaxTime,
            C::NumericalError => Self::NumericalError,
            C::InsufficientProgress => Self::InsufficientProgress,
            C::CallbackTerminated => Self::CallbackTerminated,
        }
    }
}

/// Which backend produced the solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BackendUsed {
    /// One Clarabel SOCP (no velocity-linear terms).
    Socp,
    /// Sequential convex programming: a sequence of Clarabel SOCPs (`d ≠ 0`).
    Scp,
    /// The reachability sweep ([`crate::reach`]).
    Reachability,
}

/// What is proven about the optimality of a solution in its own discrete problem.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Optimality {
    /// True when the profile is the optimum of the discrete problem: the interior-point
    /// method's duality gap (Clarabel), or the reachability sweep's certificate (every node on
    /// its envelope, within [`crate::reach::CERT_TOL`]).
    pub certified: bool,
    /// A lower bound of the optimal traversal time (s): the sweep's envelope `T(u)`, or `T`
    /// itself for a conic solve; `None` where no bound is known (SCP, smoothing).
    pub time_lower_bound: Option<f64>,
    /// `traversal_time − time_lower_bound` (s, ≥ 0) where a bound is known: the profile is at
    /// most this much slower than the optimum. 0 when certified.
    pub gap_bound: Option<f64>,
}

/// Iteration counts of a solve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SolverIterations {
    /// Convex problems solved in the time-optimal stage (1 without `d` terms).
    pub scp: usize,
    /// True when the SCP stopped on its tolerance (always true for a single SOCP).
    pub scp_converged: bool,
    /// Convex problems solved in the smoothing stage (0 without smoothing).
    pub smoothing: usize,
    /// Interior-point iterations summed over every Clarabel solve.
    pub clarabel_total: u32,
    /// True when [`Backend::Auto`](crate::Backend::Auto) tried the reachability sweep on
    /// velocity-linear rows and handed the problem to SCP: the sweep could not prove its
    /// profile within [`SolveSettings::accepted_gap`](crate::SolveSettings::accepted_gap) of
    /// the optimum (non-monotone stages: a damped joint near its cruise speed, coarse grids)
    /// or could not continue. Serialised only when true.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub reach_fallback: bool,
}

/// The largest violation of the exact nonlinear rows, relative to the bound (see
/// [`crate::rows::Row::relative_violation`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ConstraintCheck {
    /// At the collocation points: both end nodes of every interval with its `a`.
    pub collocation_max: f64,
    /// On a grid `dense_factor`× denser: `b` linear in `s` within an interval, `a` constant,
    /// rows re-evaluated from the path at every dense `s`.
    pub dense_max: f64,
    /// Where the largest dense violation is: `(s, row)`; `None` when nothing is violated.
    pub worst: Option<(f64, RowLabel)>,
    /// Dense points per interval (`dense_factor`).
    pub dense_factor: usize,
}

/// A solved speed profile on the grid `s_0 < … < s_N`.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Solution {
    /// Grid, N+1 points.
    pub s: Vec<f64>,
    /// `b = ṡ²` at the nodes (1/s²), N+1 values, ≥ 0.
    pub b: Vec<f64>,
    /// `v1 = ṡ = √b` at the nodes (1/s), N+1 values.
    pub v1: Vec<f64>,
    /// `a = s̈` per interval (1/s²), N values: `a_k = (b_{k+1} − b_k) / (2 Δs_k)`.
    pub a: Vec<f64>,
    /// With [`Discretisation::SecondOrder`](crate::solve::Discretisation): the change of `s̈`
    /// across each interval (1/s², N values), `s̈ = a_k + (t − ½)·δ_k` at the fraction `t` of
    /// interval `k` and `b` quadratic (crate::second_order). Empty: `s̈ = a_k` constant.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub delta: Vec<f64>,
    /// The discretisation solved (`SolveSettings::discretisation`).
    #[serde(default)]
    pub discretisation: crate::solve::Discretisation,
    /// `v2 = s̈` as a node table for the PVC (1/s², N+1 values): the mean of the two adjacent
    /// intervals' `s̈` at interior nodes, the end interval's at `s_0` and `s_N`.
    pub v2: Vec<f64>,
    /// Names of the `Input` rows' columns (their joints), in column order of `tau`.
    pub tau_joints: Vec<usize>,
    /// Values of the `Input` rows (torque, or the thesis's velocity reference) at the nodes,
    /// evaluated with `(v2_k, b_k)`: (N+1) × `tau_joints.len()`, row-major. Empty without
    /// `Input` rows.
    pub tau: Vec<f64>,
    /// `tau` mapped affinely from `[lo, hi]` to `[−1, 1]` (±1: on a bound).
    pub tau_normalized: Vec<f64>,
    /// Number of joints of the path.
    pub dof: usize,
    /// Traversal time `T = Σ 2Δs_k / (√b_k + √b_{k+1})` in s.
    pub traversal_time: f64,
    /// How the solve ended ([`SolveStatus`]): `Solved`, an accepted `AlmostSolved` (Clarabel's
    /// status of the last convex solve), or an error-level qualification
    /// (`RefinementTargetMissed`, `OptimalityNotProven`); test [`SolveStatus::is_success`].
    pub status: SolveStatus,
    /// The optimality certificate of the time-optimal stage and its gap bound.
    pub optimality: Optimality,
    /// Which backend solved it.
    pub backend: BackendUsed,
    /// Iteration counts.
    pub iterations: SolverIterations,
    /// Wall time of the whole solve (rows, convex solves, checks).
    pub solve_time: Duration,
    /// Largest violations of the exact constraints (collocation and dense).
    pub check: ConstraintCheck,
    /// Per node, the row closest to its bound within 1e-6 relative at the node's collocation
    /// points (with the `a` of either adjacent interval); `None`: nothing binds there.
    pub binding: Vec<Option<RowLabel>>,
    /// Time-optimal traversal time `T*` before smoothing, s (equal to `traversal_time`
    /// without smoothing).
    pub time_optimal: f64,
    /// What grid refinement did (rounds, intervals and dense violation of every solve, why it
    /// stopped); `None` when refinement was off. `s` is then non-uniform where it refined.
    #[serde(default)]
    pub refinement: Option<crate::grid::RefinementReport>,
    /// Estimated discretisation error of the time-optimal `T*`, `T*_N − T*_∞` (s; positive:
    /// the continuous optimum is faster), from the nested grid with every other node removed
    /// (Richardson for the first-order scheme; see `solve/error_estimate.rs`). `None` when
    /// off (`SolveSettings::error_estimate`), when the grid has no coarser nested grid, or
    /// when the coarse problem fails.
    #[serde(default)]
    pub t_error_estimate: Option<f64>,
}

impl Solution {
    /// The `pvc-core` profile: tables `v1(s)`, `v2(s)` on `s`, borrowed from this solution.
    /// Fails only if the public tables were edited into an invalid state.
    pub fn profile(&self) -> Result<Profile<'_>, ProfileError> {
        Profile::new(&self.s, &self.v1, &self.v2)
    }

    /// Number of intervals `N`.
    pub fn intervals(&self) -> usize {
        self.a.len()
    }

    /// Roughness of the profile (the smoothing stage's objective before weighting):
    /// `(Σ_k (a_{k+1} − a_k)², Σ_k Σ_j (τ̂_j(k+1) − τ̂_j(k))²)` with `τ̂` the normalised inputs
    /// at the nodes.
    pub fn roughness(&self) -> (f64, f64) {
        let ra = self.a.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum();
        let nj = self.tau_joints.len();
        let mut rt = 0.0;
        if nj > 0 {
            for k in 0..self.s.len() - 1 {
                for j in 0..nj {
                    rt += (self.tau_normalized[(k + 1) * nj + j] - self.tau_normalized[k * nj + j]).powi(2);
                }
            }
        }
        (ra, rt)
    }
}

/// `s̈` at the nodes for the PVC's table: the end interval's at `s_0` and `s_N`, the mean of
/// the two adjacent intervals' at an interior node (each interval's value at that node:
/// `a_k ∓ δ_k/2` with the second-order discretisation, `delta` empty: `a_k`).
pub fn node_accelerations(a: &[f64], delta: &[f64]) -> Vec<f64> {
    let n = a.len();
    let half = |k: usize| delta.get(k).map_or(0.0, |d| 0.5 * d);
    let (start, end) = (|k: usize| a[k] - half(k), |k: usize| a[k] + half(k));
    (0..=n)
        .map(|k| match k {
            0 => start(0),
            x if x == n => end(n - 1),
            _ => 0.5 * (end(k - 1) + start(k)),
        })
        .collect()
}

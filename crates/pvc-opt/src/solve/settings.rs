//! The settings of [`super::solve`]: backend, smoothing, grid, tolerances, refinement.

use crate::grid::RefinementSettings;

/// Which backend solves the time-optimal stage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Backend {
    /// The reachability sweep when smoothing is off and the sweep succeeds with a proven gap
    /// of at most [`SolveSettings::accepted_gap`]·T; the SOCP (SCP where a row has a `d`
    /// term) otherwise, with `iterations.reach_fallback` set where the sweep was tried on `d`
    /// terms. An infeasibility the sweep locates without `d` terms is returned as
    /// [`SolveError::Infeasible`](crate::SolveError::Infeasible) with its node, `s` and row.
    #[default]
    Auto,
    /// The Clarabel SOCP (with SCP where `d ≠ 0`).
    Socp,
    /// The reachability sweep only (an error where it does not apply; its infeasibility as
    /// [`SolveError::Infeasible`](crate::SolveError::Infeasible)). Its result may lie above the optimum by the gap bound
    /// the sweep proves.
    Reachability,
}

/// How the path acceleration `s̈` is discretised on each grid interval.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Discretisation {
    /// `s̈` constant on each interval, every row held at both of its ends ([`crate::rows`]):
    /// `T` is first order in the grid size.
    #[default]
    FirstOrder,
    /// `s̈` linear across each interval ([`crate::second_order`]): `T` is second order in the
    /// grid size (on the 6-axis fixture at N = 1000, within 2e-5 of the continuous optimum
    /// where the first-order scheme is 1e-3 above it; benches/README.md). Rows with a
    /// velocity-linear term (`d·√b`: damped and identified models) go through SCP over
    /// linearised polygons, on a grid graded in time near rest when refinement is on (the
    /// thesis's damped 2-axis example at N = 1000: 7.7e-6 s from its exact optimum, first
    /// order 8.0e-3 s). Smoothing is not supported with it.
    SecondOrder,
}

/// Settings of the smoothing stage (thesis §4.3).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SmoothingSettings {
    /// Allowed relative increase of the traversal time: `T ≤ (1+ε)·T*`, in (0, 1]. Default
    /// 0.02 (the thesis's 2 %).
    pub epsilon: f64,
    /// Weight of the squared differences of `a`, relative to their time-optimal value.
    /// Default 1.
    pub weight_acceleration: f64,
    /// Weight of the squared differences of the normalised inputs, relative to their
    /// time-optimal value. Default 1.
    pub weight_input: f64,
    /// Convex solves at most in this stage where `d ≠ 0` (each re-linearised at the last
    /// iterate; every one is feasible and within the time budget, later ones only let the
    /// tangent points follow the smoother profile). Default 2.
    pub max_iterations: usize,
}

impl Default for SmoothingSettings {
    fn default() -> Self {
        Self { epsilon: 0.02, weight_acceleration: 1.0, weight_input: 1.0, max_iterations: 2 }
    }
}

/// Settings of [`solve`](super::solve); every default is documented with its unit.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolveSettings {
    /// The *minimum* number of grid intervals `N`, ≥ 1. [`solve`](super::solve) builds its grid from the
    /// path ([`crate::path_grid`]): every knot is a node, each segment gets its share of
    /// `intervals` by length (at least one), and is split further where the limits need it
    /// to hold `refinement.target` between the nodes; refinement then adds intervals where
    /// the dense check still needs them. Ignored by [`solve_on_grid`](super::solve_on_grid). Default 1000.
    pub intervals: usize,
    /// Backend of the time-optimal stage. Default [`Backend::Auto`].
    pub backend: Backend,
    /// The relative accuracy in `T` asked of a solve with velocity-linear rows (dimensionless):
    /// SCP stops when the traversal time changes by at most this fraction between two
    /// iterates, and [`Backend::Auto`] keeps the sweep's answer where it proves it within
    /// this fraction of the optimum ([`SolveSettings::accepted_gap`]). Default 1e-5. In the
    /// first order every iterate is feasible and `T` decreases monotonically (in the second
    /// order only the fixed point holds the rows' convex sides); convergence is fast near the
    /// optimum (on the IRB140 example the changes run 2e-4, 1.5e-6, 1e-10), so the remaining
    /// change is far below the tolerance (its distance to the optimum is not bounded).
    pub scp_tolerance: f64,
    /// SCP iterations at most, 1 … 10 000 ([`rules::SCP_MAX_ITERATIONS`](super::rules::SCP_MAX_ITERATIONS)); if reached, the
    /// (feasible) last iterate is returned with `iterations.scp_converged = false`. Default 30.
    pub scp_max_iterations: usize,
    /// Sub-intervals per interval of the dense check, 1 … 10 000 (1: no dense check;
    /// [`rules::DENSE_FACTOR`](super::rules::DENSE_FACTOR)). Default 10.
    pub dense_factor: usize,
    /// Second stage; `None` (default) returns the time-optimal profile.
    pub smoothing: Option<SmoothingSettings>,
    /// Clarabel's interior-point iteration limit per convex solve, 1 … 100 000. Default 200.
    pub max_clarabel_iterations: u32,
    /// Clarabel's gap and feasibility tolerances, in (0, 1). Default 1e-8.
    pub solver_tolerance: f64,
    /// Accept Clarabel's `AlmostSolved` when the check proves the constraints hold; the
    /// solution's status then says `AlmostSolved`. Default true.
    pub accept_almost_solved: bool,
    /// Largest relative violation of the exact rows at a collocation point for a solution
    /// to be returned (else `SolveError::Violated`). Default 1e-6.
    pub feasibility_tolerance: f64,
    /// Grid refinement driven by the dense check ([`crate::grid`]); `None` solves on the
    /// given grid only. Default on: target 1e-3 of the bound, 6 rounds, 200 000 intervals.
    /// [`solve`](super::solve) also uses its target to build the first grid ([`crate::path_grid`]).
    pub refinement: Option<RefinementSettings>,
    /// Estimate `T`'s discretisation error ([`Solution::t_error_estimate`](crate::Solution::t_error_estimate)):
    /// the time-optimal stage solved once more on the final grid with every other node
    /// removed (the knots kept), Richardson for a first-order scheme. It adds about 26 % to
    /// a solve by the sweep and 40–60 % by the SOCP/SCP (benches/README.md). Default true.
    #[serde(default = "yes")]
    pub error_estimate: bool,
    /// How `s̈` is discretised on an interval. Default [`Discretisation::FirstOrder`].
    #[serde(default)]
    pub discretisation: Discretisation,
}

fn yes() -> bool {
    true
}

impl Default for SolveSettings {
    fn default() -> Self {
        Self {
            intervals: 1000,
            backend: Backend::Auto,
            scp_tolerance: 1e-5,
            scp_max_iterations: 30,
            dense_factor: 10,
            smoothing: None,
            max_clarabel_iterations: 200,
            solver_tolerance: 1e-8,
            accept_almost_solved: true,
            feasibility_tolerance: 1e-6,
            refinement: Some(RefinementSettings::default()),
            error_estimate: true,
            discretisation: Discretisation::FirstOrder,
        }
    }
}

/// Relative optimality gap bound of the reachability sweep above which [`Backend::Auto`]
/// solves the SOCP instead, for rows without velocity-linear terms (dimensionless): the SOCP
/// then finds the exact optimum. With velocity-linear rows see [`SolveSettings::accepted_gap`].
pub const AUTO_GAP: f64 = 1e-6;

impl SolveSettings {
    /// True when the time-optimal stage tries the reachability sweep first: `Reachability`,
    /// or `Auto` without smoothing.
    pub fn tries_sweep(&self) -> bool {
        match self.backend {
            Backend::Reachability => true,
            Backend::Auto => self.smoothing.is_none(),
            Backend::Socp => false,
        }
    }

    /// The largest proven optimality gap, relative to `T`, with which the reachability sweep's
    /// answer is accepted as solved: by [`Backend::Auto`] (above it the SOCP or SCP solves the
    /// problem) and as the status `Solved` of [`Backend::Reachability`] (above it
    /// `OptimalityNotProven`). [`AUTO_GAP`] for rows without velocity-linear terms, where
    /// the SOCP is exact; with them (`velocity_linear`) [`scp_tolerance`](Self::scp_tolerance),
    /// at least [`AUTO_GAP`]: the alternative, SCP, ends at a stationary point of the
    /// non-convex problem with no bound on its distance to the optimum, after `T` changed by
    /// less than that fraction, so a sweep proven within it is the better-founded answer (and
    /// on the IRB140 models at N = 1000 is 30× faster, benches/README.md).
    pub fn accepted_gap(&self, velocity_linear: bool) -> f64 {
        if velocity_linear {
            self.scp_tolerance.max(AUTO_GAP)
        } else {
            AUTO_GAP
        }
    }
}

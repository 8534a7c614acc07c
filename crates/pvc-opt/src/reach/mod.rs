//! Reachability backend (TOPP-RA, Pham & Pham, IEEE T-RO 2018): the minimum-time `b = ṡ²`
//! of the discretisation in [`crate::rows`], in O(N·rows) time and memory. Rows with
//! velocity-linear terms (`d·√b`, damped and identified models) make the stages non-convex;
//! `sqrt_sweep` runs the same passes on them with exact 1-D steps and relaxations that keep
//! the certificate below (its module docs say how).
//!
//! What it solves: grid `s_0 < … < s_N`, `b_k ≥ 0`, `a_k = (b_{k+1} − b_k)/(2Δs_k)`, interval
//! `k` imposing the rows of both end nodes with its own `a_k`, and `b_k ≤` the node's chord
//! cap (the `b`-only limits between the nodes, [`GridRows::cap`]),
//! `b_0 = b0`, `b_N = bn`; minimise `T = Σ 2Δs_k/(√b_k + √b_{k+1})` (s). Exactly the
//! problem of the SOCP backend, which is the general solver (velocity-linear terms, smoothing);
//! the solver's automatic backend choice calls [`solve`] when this one applies.
//!
//! How:
//! 1. Backward pass: the controllable set `K_k = [lo_k, hi_k]` of node `k` — the `b_k` from
//!    which `b_N = bn` can be reached — from `K_{k+1}` by two 2-D LPs (min and max of `b_k`
//!    over the stage's polygon in `(b_k, b_{k+1})`, Seidel's algorithm, `lp2`). An empty set
//!    is reported with the node, `s` and the constraints that emptied it.
//! 2. Forward pass: from `b_0 = b0`, greedily the largest `b_{k+1} ∈ K_{k+1}` reachable from
//!    `b_k` (a 1-D bound computation). Every choice stays in the controllable sets, so the
//!    pass never gets stuck.
//! 3. Certificate: along the forward pass, an envelope `u_k ≥ b*_k` valid for *every*
//!    feasible profile `b*` (`u_0 = b0`, `u_{k+1}` = max of `b_{k+1}` over the stage with
//!    `b_k ∈ K_k ∩ [0, u_k]`, one more LP). `T` decreases in every `b_k`, so
//!    `T(u) ≤ T* ≤ T(b)`. Where the stages are monotone in TOPP-RA's sense the greedy profile
//!    *is* the envelope and the result is proven optimal; where a joint reverses within an
//!    interval (`f'_i ≈ 0`, coarse grids) it may fall below it: the result then reports how
//!    many nodes do and the bound `T(b) − T(u)` on the distance to the optimum.
//! 4. Check: every row at both ends of every interval, the chord caps and `b ≥ 0`, re-evaluated on
//!    the answer with [`Row::relative_violation`](crate::rows::Row::relative_violation).
//!
//! Rounding is handled explicitly, not by a safety margin (toppra scales every step by
//! 0.9999): the LPs accept a constraint violated by at most [`lp2::REL_TOL`] (1e-12) of the
//! magnitude of its terms, and the answer is accepted only if no row is violated by more than
//! [`FEAS_TOL`] (1e-9 relative); otherwise [`ReachError::Numerical`] says where.

mod lp2;
mod sqrt_stage;
mod sqrt_sweep;
mod stage;
mod sweep;

use crate::rows::{GridRows, RowLabel};
use std::fmt;

pub use lp2::REL_TOL;
pub use stage::BIG;

/// Largest relative row violation (as [`Row::relative_violation`](crate::rows::Row::relative_violation))
/// an answer may have; above it [`solve`] returns [`ReachError::Numerical`].
pub const FEAS_TOL: f64 = 1e-9;

/// Relative distance below the envelope from which a node counts as not proven optimal.
pub const CERT_TOL: f64 = 1e-9;

/// Result of the reachability sweep.
#[derive(Clone, Debug)]
pub struct ReachSolution {
    /// `b_k = ṡ²` at every node (1/s² for a dimensionless `s`), length N + 1.
    pub b: Vec<f64>,
    /// `a_k = s̈` on every interval (1/s²), length N.
    pub a: Vec<f64>,
    /// Traversal time `T = Σ 2Δs_k/(√b_k + √b_{k+1})` (s).
    pub time: f64,
    /// `T(u)` of the envelope `u`: no feasible profile is faster (s).
    pub time_lower_bound: f64,
    /// `None` when every node reaches the envelope (the profile is the exact optimum of the
    /// discrete problem, up to [`CERT_TOL`]); otherwise `Some(time − time_lower_bound)` (s):
    /// the profile is feasible and at most this much slower than the optimum.
    pub optimality_gap_bound: Option<f64>,
    /// Nodes where the greedy profile lies below the envelope by more than [`CERT_TOL`]
    /// (non-monotone stages, typically where a joint reverses on a coarse grid).
    pub nodes_below_envelope: usize,
    /// Envelope `u_k ≥ b*_k` for every feasible `b*`, length N + 1.
    pub envelope: Vec<f64>,
    /// Controllable sets `[lo_k, hi_k]`: the `b_k` from which `b_N = bn` is reachable.
    pub controllable: Vec<[f64; 2]>,
    /// Largest relative row violation of the answer at the collocation points (≤ [`FEAS_TOL`]).
    pub max_violation: f64,
}

/// Which side of a row's bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// `lo ≤ …`
    Lower,
    /// `… ≤ hi`
    Upper,
}

/// A constraint taking part in an infeasibility.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Binding {
    /// A row's bound at a node.
    Row { node: usize, s: f64, label: RowLabel, bound: Bound },
    /// `b ≥ 0` at a node.
    NonNegative { node: usize },
    /// The chord cap a cut of an interval puts on a node: the `b`-only limit of row `label`
    /// at `s` between the interval's nodes (the joint whose velocity limit binds there).
    Chord { interval: usize, s: f64, label: RowLabel },
    /// The controllable set of a node: everything downstream of it up to `b_N = bn`.
    Downstream { node: usize },
    /// The set reachable at a node from `b_0 = b0`: everything upstream of it.
    Upstream { node: usize },
    /// Nothing bounds `b` ([`BIG`] was hit).
    Unbounded,
}

impl fmt::Display for Binding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Binding::Row { node, s, label, bound } => {
                let side = if *bound == Bound::Upper { "upper" } else { "lower" };
                write!(f, "{side} bound of {label} at node {node} (s = {s})")
            }
            Binding::NonNegative { node } => write!(f, "b >= 0 at node {node}"),
            Binding::Chord { interval, s, label } => {
                write!(
                    f,
                    "{label} limit at s = {s} inside interval {interval} (between nodes {interval} and {})",
                    interval + 1
                )
            }
            Binding::Downstream { node } => write!(f, "controllable set of node {node} (the path after it)"),
            Binding::Upstream { node } => write!(f, "set reachable at node {node} from the start"),
            Binding::Unbounded => write!(f, "nothing bounds b"),
        }
    }
}

fn list(causes: &[Binding]) -> String {
    causes.iter().map(|c| c.to_string()).collect::<Vec<_>>().join("; ")
}

/// Why the sweep failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReachError {
    /// Fewer than two grid points.
    #[error("the grid needs at least 2 points, got {0}")]
    GridTooShort(usize),
    /// `s` not finite and strictly increasing.
    #[error("grid point {index} (s = {s}) is not finite or not above the previous one")]
    BadGrid { index: usize, s: f64 },
    /// `rows.rows` or `rows.chord_caps` of the wrong length.
    #[error("grid rows are inconsistent: {what} has {got} entries, expected {expected}")]
    Shape { what: &'static str, got: usize, expected: usize },
    /// A row with a velocity-linear term but no acceleration term (`m = 0`, `d ≠ 0`): use
    /// the SOCP backend.
    #[error(
        "row {label} at node {index} (s = {s}) has d = {d} and m = 0; the reachability backend needs m ≠ 0 where d ≠ 0 (use the SOCP)"
    )]
    SqrtTerm { index: usize, s: f64, label: RowLabel, d: f64 },
    /// A row with a non-finite coefficient or `lo > hi`.
    #[error("row {label} at node {index} (s = {s}) has a non-finite coefficient or lo > hi")]
    BadRow { index: usize, s: f64, label: RowLabel },
    /// `b0` or `bn` negative or not finite.
    #[error("boundary value {which} = {value} must be finite and >= 0")]
    BadBoundary { which: &'static str, value: f64 },
    /// No profile satisfies the constraints. `causes` (at most three constraints, Helly's
    /// theorem in 2-D) already conflict; `index` is where: the first node from the start
    /// whose own rows admit no `b`; else the node where the backward pass's controllable set
    /// (what can still reach `b_N = bn`) empties, at the first node its causes involve; else,
    /// for a start speed that cannot be kept, the node where the set reachable from `b0`
    /// empties, at the last node its causes involve.
    #[error("infeasible at node {index} (s = {s}): no admissible b; conflicting: {}", list(.causes))]
    Infeasible { index: usize, s: f64, causes: Vec<Binding> },
    /// `b0` is outside the controllable set of node 0, but no single node is infeasible (the
    /// start and end speeds are incompatible over the whole path).
    #[error("start b0 = {b0} is outside the controllable set [{lo}, {hi}] of node 0")]
    StartNotControllable { b0: f64, lo: f64, hi: f64 },
    /// Nothing limits `b` on some interval (no `b`-only row and no row with an `a` term).
    #[error("unbounded: nothing limits b near node {index} (s = {s})")]
    Unbounded { index: usize, s: f64 },
    /// The fastest profile still stands still on interval `index` (`b = 0` at both its
    /// nodes, e.g. rest to rest over a single interval, or a zero speed limit): `T` is infinite.
    #[error("no motion: b = 0 at both ends of interval {index} (s = {s}), the traversal time is infinite")]
    NoMotion { index: usize, s: f64 },
    /// Velocity-linear rows only: the forward pass found no admissible `b` at node `index`
    /// inside the controllable set, whose hull the sweep computes on a relaxation of the
    /// non-convex stages (a joint reversing within an interval, coarse grids). Nothing is
    /// proven infeasible; the SOCP (SCP) backend solves such problems.
    #[error(
        "the reachability sweep cannot continue at node {index} (s = {s}): velocity-linear rows make the stage non-convex there (use the SOCP)"
    )]
    NotControllable { index: usize, s: f64 },
    /// Rounding beyond [`FEAS_TOL`]: the answer breaks a row by `violation` (relative).
    #[error("numerical trouble at node {index} (s = {s}): a row is violated by {violation:e} (relative)")]
    Numerical { index: usize, s: f64, violation: f64 },
}

/// Minimum-time `b` on the grid of `rows` with `b_0 = b0`, `b_N = bn` (the discretisation of
/// [`crate::rows`]); `b0`, `bn` in 1/s² (`ṡ²`). Rows with a velocity-linear term go through
/// the passes of `sqrt_sweep` (module docs); a `d ≠ 0` needs `m ≠ 0` in the same row.
pub fn solve(rows: &GridRows, b0: f64, bn: f64) -> Result<ReachSolution, ReachError> {
    if rows.has_sqrt_terms() {
        sqrt_sweep::run(rows, b0, bn)
    } else {
        sweep::run(rows, b0, bn)
    }
}

//! The one representation between models and backends.
//!
//! Every model and every limit lowers to rows `lo ≤ m·a + c·b + d·√b + g ≤ hi` at a path
//! point (`a = s̈`, `b = ṡ²`). Models and limits only produce rows ([`Constraint`]); backends
//! only consume rows ([`GridRows`]); checks re-evaluate rows from the path at any `s`.
//! Adding a constraint touches one file and every backend gets it for free.
//!
//! ## The discretisation every backend solves
//!
//! Grid `s_0 < … < s_N`, `b_k ≥ 0` at nodes, `a_k` constant on interval `k`, so
//! `b_{k+1} = b_k + 2 a_k Δs_k`. Each interval `k` imposes the rows of **both** of its end
//! nodes with its own `a_k`: node `k` with `(a_k, b_k)` and node `k+1` with `(a_k, b_{k+1})`
//! (so a node in the interior is constrained with `a_{k-1}` and `a_k`). Midpoint-only
//! collocation breaks the limits between nodes by several percent near rest; this keeps the
//! violation on a 10× denser grid below 1e-3 of the bound at N ≥ 1000.
//! Rows that involve only `b` (`m = d = 0`: velocity limits, the tool speed) are also sampled
//! at [`CHORD_SAMPLES`] points per interval and held between the nodes by chord cuts
//! ([`crate::chord`]): `b` is linear in `s` on an interval, so "`b ≤ bmax(s)` at the samples"
//! is a few half-planes `x·b_k + y·b_{k+1} ≤ rhs` ([`GridRows::chords`]). Both backends hold
//! them through caps on the nodes ([`GridRows::cap`], [`chord::interval_caps`]: from the
//! interval's smallest sample towards the node limits as far as the cuts allow, so every `b`
//! below the caps satisfies the cuts), which keep the sweep's stages monotone.

use pvc_core::path::PathEval;

use crate::chord::{self, ChordCap, ChordCut, Sample};
use crate::model_error::ModelError;
use crate::second_order::Polytopes;

/// What a row limits, for error messages and reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RowKind {
    /// Actuator input (torque, or the thesis's velocity reference `u`).
    Input,
    /// Joint velocity `q̇`.
    Velocity,
    /// Joint acceleration `q̈`.
    Acceleration,
    /// Joint position `q` (the URDF's joint ranges, `<limit lower upper>`).
    Position,
    /// Anything a user adds for a joint.
    Other,
    /// The tool point's linear speed (one row, no joint).
    ToolSpeed,
    /// The tool point's linear acceleration along one direction (no joint; `joint` numbers
    /// the direction: x, y, z per axis, 13 for the norm polytope).
    ToolAcceleration,
    /// A user's row that belongs to no joint (e.g. `b ≤ bmax(s)`); `joint` numbers it among
    /// its constraint's rows.
    User,
}

impl RowKind {
    /// True when a row of this kind belongs to a joint (`RowLabel::joint` is a joint index);
    /// false for the tool's rows and a user's rows without a joint.
    pub fn has_joint(self) -> bool {
        !matches!(self, Self::ToolSpeed | Self::ToolAcceleration | Self::User)
    }
}

/// Which row: its kind and the joint it belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct RowLabel {
    pub kind: RowKind,
    /// Joint index, 0-based; for a kind without a joint ([`RowKind::has_joint`]) the row's
    /// index among its constraint's rows.
    pub joint: usize,
}

impl RowLabel {
    /// The joint (0-based), `None` for a kind without one.
    pub fn joint(&self) -> Option<usize> {
        self.kind.has_joint().then_some(self.joint)
    }
}

/// `q2 input`: the joint 1-based, as every message names joints; without a joint
/// `tool speed`, `tool acceleration 2`, `user row 1` (rows numbered 1-based).
impl std::fmt::Display for RowLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.kind {
            RowKind::ToolSpeed => f.write_str("tool speed"),
            RowKind::ToolAcceleration => write!(f, "tool acceleration {}", self.joint + 1),
            RowKind::User => write!(f, "user row {}", self.joint + 1),
            _ => write!(f, "q{} {}", self.joint + 1, self.kind),
        }
    }
}

/// One row `lo ≤ m·a + c·b + d·√b + g ≤ hi` at one path point. `lo` may be `-∞`, `hi` `+∞`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    pub m: f64,
    pub c: f64,
    pub d: f64,
    pub g: f64,
    pub lo: f64,
    pub hi: f64,
    pub label: RowLabel,
}

impl Row {
    /// The row's value `m·a + c·b + d·√b + g` (`b` clamped at 0 under the root).
    pub fn value(&self, a: f64, b: f64) -> f64 {
        self.m * a + self.c * b + self.d * b.max(0.0).sqrt() + self.g
    }

    /// How far `value` lies outside `[lo, hi]`, as a fraction of the bound's magnitude
    /// (absolute where the bound is 0): 0 when inside.
    pub fn relative_violation(&self, a: f64, b: f64) -> f64 {
        let v = self.value(a, b);
        let scale = |bound: f64| if bound == 0.0 { 1.0 } else { bound.abs() };
        if v > self.hi {
            (v - self.hi) / scale(self.hi)
        } else if v < self.lo {
            (self.lo - v) / scale(self.lo)
        } else {
            0.0
        }
    }

    /// True when the row limits `b` alone (`m = d = 0`), as a velocity limit does.
    pub fn is_b_only(&self) -> bool {
        self.m == 0.0 && self.d == 0.0
    }
}

/// A path point handed to constraints: `s`, `f(s)`, `f'(s)`, `f''(s)`.
#[derive(Clone, Copy, Debug)]
pub struct PathPoint<'a> {
    pub s: f64,
    pub q: &'a [f64],
    pub dq: &'a [f64],
    pub ddq: &'a [f64],
}

/// A source of rows: a dynamics model, a limit, or a user's own constraint.
pub trait Constraint: Send + Sync {
    /// Number of rows this constraint writes at every path point.
    fn num_rows(&self) -> usize;
    /// Writes exactly [`num_rows`](Self::num_rows) rows for the path point into `out`.
    fn rows(&self, point: &PathPoint<'_>, out: &mut Vec<Row>);
    /// Writes the rows that can limit `b` alone (`m = d = 0`) at a point between nodes, for the
    /// chord cuts; the caller keeps only those with `m = d = 0`. Default: all rows (right for
    /// any constraint). Constraints whose rows always involve `a` (or `√b`) override it with
    /// nothing, those made of `b`-only rows with their rows: sampling between the nodes then
    /// evaluates only what can bound `b` there (a torque model costs an RNEA per point).
    fn b_only_rows(&self, point: &PathPoint<'_>, out: &mut Vec<Row>) {
        self.rows(point, out);
    }
    /// Number of joints the constraint is written for, if it has one: the solver checks it
    /// against the path's before it evaluates any row (a mismatch is an error, not a panic).
    fn dof(&self) -> Option<usize> {
        None
    }
    /// Short name for error messages ("joint models", "velocity limits", …).
    fn name(&self) -> &str {
        "constraint"
    }
    /// Checks the constraint's own numbers; called when it is added to a
    /// [`Problem`](crate::Problem), reported by the solver as `SolveError::Model`. Default: valid.
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }
}

/// Evaluates the path and every constraint at single points, reusing its buffers.
pub(crate) struct RowSampler<'a> {
    path: &'a dyn PathEval,
    constraints: &'a [&'a dyn Constraint],
    q: Vec<f64>,
    dq: Vec<f64>,
    ddq: Vec<f64>,
}

impl<'a> RowSampler<'a> {
    pub(crate) fn new(path: &'a dyn PathEval, constraints: &'a [&'a dyn Constraint]) -> Self {
        let n = path.dof();
        Self { path, constraints, q: vec![0.0; n], dq: vec![0.0; n], ddq: vec![0.0; n] }
    }

    /// Appends the rows of every constraint at `s` to `out`.
    pub(crate) fn rows_at(&mut self, s: f64, out: &mut Vec<Row>) {
        self.path.eval(s, &mut self.q, &mut self.dq, &mut self.ddq);
        let point = PathPoint { s, q: &self.q, dq: &self.dq, ddq: &self.ddq };
        for c in self.constraints {
            c.rows(&point, out);
        }
    }

    /// Appends the [`Constraint::b_only_rows`] of every constraint at `s` to `out`.
    pub(crate) fn b_only_rows_at(&mut self, s: f64, out: &mut Vec<Row>) {
        self.path.eval(s, &mut self.q, &mut self.dq, &mut self.ddq);
        let point = PathPoint { s, q: &self.q, dq: &self.dq, ddq: &self.ddq };
        for c in self.constraints {
            c.b_only_rows(&point, out);
        }
    }

    /// Calls `f(t, bmax, row)` at the interior chord samples `t = i/(CHORD_SAMPLES − 1)` of the
    /// interval `[s0, s0 + ds]`: the smallest limit of the `b`-only rows there ([`bmax_of`]),
    /// for the chord cuts and the second order's velocity cuts.
    pub(crate) fn chord_samples(
        &mut self,
        s0: f64,
        ds: f64,
        scratch: &mut Vec<Row>,
        mut f: impl FnMut(f64, f64, Option<RowLabel>),
    ) {
        for i in 1..CHORD_SAMPLES - 1 {
            let t = i as f64 / (CHORD_SAMPLES - 1) as f64;
            scratch.clear();
            self.b_only_rows_at(s0 + t * ds, scratch);
            let (bmax, label) = bmax_of(scratch);
            f(t, bmax, label);
        }
    }
}

/// Rows of all constraints on a grid: what a backend consumes.
#[derive(Clone, Debug)]
pub struct GridRows {
    /// Grid `s_0 < … < s_N`.
    pub s: Vec<f64>,
    /// Rows per node (the same count at every node).
    pub rows_per_node: usize,
    /// Row `j` of node `k` is `rows[k * rows_per_node + j]`.
    pub rows: Vec<Row>,
    /// The chord cuts of every interval, flat: interval `k` owns
    /// `chord_cuts[chord_offsets[k]..chord_offsets[k + 1]]` ([`GridRows::chords`]).
    pub chord_cuts: Vec<ChordCut>,
    /// Offsets into `chord_cuts`, length N + 1.
    pub chord_offsets: Vec<usize>,
    /// Per node (length N + 1): the tightest cap the chord cuts of its two intervals put on
    /// it ([`chord::interval_caps`]), `None` where the node's own rows already hold them.
    pub chord_caps: Vec<Option<ChordCap>>,
    /// The second-order discretisation's polytopes and polygons per interval
    /// ([`crate::second_order`]); `None` for the first-order scheme above. Where present, the
    /// backends take an interval's polygon in place of its node rows with an `a` term, and
    /// there are no chord cuts.
    pub second_order: Option<Polytopes>,
}

/// Points per interval (both ends included) at which `b`-only rows are sampled for the chord
/// cuts.
pub const CHORD_SAMPLES: usize = 11;

impl GridRows {
    /// Number of intervals `N`.
    pub fn intervals(&self) -> usize {
        self.s.len() - 1
    }

    /// The rows of node `k`.
    pub fn node(&self, k: usize) -> &[Row] {
        &self.rows[k * self.rows_per_node..(k + 1) * self.rows_per_node]
    }

    /// True when the backends meet a velocity-linear term (`d ≠ 0`): the SOCP then needs SCP
    /// and the reachability sweep its `√b` stages. Never with the second-order polytopes,
    /// whose `d` terms are linearised ([`crate::second_order`]).
    pub fn has_sqrt_terms(&self) -> bool {
        self.second_order.is_none() && self.rows.iter().any(|r| r.d != 0.0)
    }

    /// The chord cuts `x·b_k + y·b_{k+1} ≤ rhs` of interval `k` (see [`crate::chord`]).
    pub fn chords(&self, k: usize) -> &[ChordCut] {
        &self.chord_cuts[self.chord_offsets[k]..self.chord_offsets[k + 1]]
    }

    /// The largest `b` the `b`-only limits admit at node `k`: its own rows and the chord caps
    /// of its intervals (`+∞` if nothing bounds it). What both backends impose on `b_k`.
    pub fn cap(&self, k: usize) -> f64 {
        let own = bmax_of(self.node(k)).0;
        self.chord_caps[k].map_or(own, |c| own.min(c.b))
    }

    /// [`cap`](Self::cap) of every node, length N + 1.
    pub fn caps(&self) -> Vec<f64> {
        (0..self.s.len()).map(|k| self.cap(k)).collect()
    }

    /// Evaluates every constraint on the grid `s` of `path`, and the `b`-only rows at the
    /// interior samples of every interval for its chord cuts (in chunks of intervals on the
    /// cores, [`crate::parallel`]).
    pub fn build(path: &(dyn PathEval + Sync), constraints: &[&dyn Constraint], s: &[f64]) -> Self {
        let Self { rows_per_node, rows, .. } = Self::at_nodes(path, constraints, s);
        // the interval's end samples are its nodes: take them from the rows just built
        let node_limits: Vec<_> =
            (0..s.len()).map(|k| bmax_of(&rows[k * rows_per_node..(k + 1) * rows_per_node])).collect();
        let parts = crate::parallel::chunks(s.len() - 1, |intervals| {
            ChordPart::sample(&mut RowSampler::new(path, constraints), s, &node_limits, intervals)
        });
        let mut chord_cuts = Vec::new();
        let mut chord_offsets = Vec::with_capacity(s.len());
        chord_offsets.push(0);
        let mut chord_caps = vec![None; s.len()];
        let mut k = 0;
        for part in parts {
            let base = chord_cuts.len();
            chord_cuts.extend(part.cuts);
            for (end, ([x, y], cut)) in part.ends.into_iter().zip(part.caps) {
                chord_offsets.push(base + end);
                chord_caps[k] = chord::tighter(chord_caps[k], x, k, cut);
                chord_caps[k + 1] = chord::tighter(chord_caps[k + 1], y, k, cut);
                k += 1;
            }
        }
        Self { s: s.to_vec(), rows_per_node, rows, chord_cuts, chord_offsets, chord_caps, second_order: None }
    }

    /// The rows at the nodes of `s` alone: no chord cuts, no caps, no polytopes.
    pub(crate) fn at_nodes(path: &dyn PathEval, constraints: &[&dyn Constraint], s: &[f64]) -> Self {
        let rows_per_node: usize = constraints.iter().map(|c| c.num_rows()).sum();
        let mut rows = Vec::with_capacity(rows_per_node * s.len());
        let mut sampler = RowSampler::new(path, constraints);
        for &sk in s {
            sampler.rows_at(sk, &mut rows);
        }
        let n = s.len();
        Self {
            s: s.to_vec(),
            rows_per_node,
            rows,
            chord_cuts: Vec::new(),
            chord_offsets: vec![0; n],
            chord_caps: vec![None; n],
            second_order: None,
        }
    }
}

/// The chord cuts of a run of intervals and the caps each puts on its two nodes
/// ([`chord::interval_caps`]), for [`GridRows::build`] to put together.
struct ChordPart {
    /// The cuts of the intervals, in order.
    cuts: Vec<ChordCut>,
    /// Per interval, the end of its cuts in `cuts`.
    ends: Vec<usize>,
    /// Per interval, the caps of its two nodes and the cut that sets them.
    caps: Vec<([f64; 2], Option<usize>)>,
}

impl ChordPart {
    /// The cuts of the intervals `intervals` of `s`, whose nodes' own limits are `node_limits`
    /// ([`bmax_of`] of every node), sampled by `sampler`.
    fn sample(
        sampler: &mut RowSampler<'_>,
        s: &[f64],
        node_limits: &[(f64, Option<RowLabel>)],
        intervals: std::ops::Range<usize>,
    ) -> Self {
        let mut part = Self { cuts: Vec::new(), ends: Vec::with_capacity(intervals.len()), caps: Vec::new() };
        let (mut scratch, mut hull) = (Vec::new(), Vec::new());
        let mut samples = Vec::with_capacity(CHORD_SAMPLES);
        for k in intervals {
            let (left, right) = (node_limits[k], node_limits[k + 1]);
            samples.clear();
            samples.push(Sample { t: 0.0, bmax: left.0, label: left.1 });
            sampler.chord_samples(s[k], s[k + 1] - s[k], &mut scratch, |t, bmax, label| {
                samples.push(Sample { t, bmax, label })
            });
            samples.push(Sample { t: 1.0, bmax: right.0, label: right.1 });
            let first = part.cuts.len();
            chord::cuts(&samples, s[k], s[k + 1] - s[k], &mut hull, &mut part.cuts);
            part.ends.push(part.cuts.len());
            part.caps.push(chord::interval_caps(&part.cuts[first..], left.0, right.0));
        }
        part
    }
}

/// The smallest [`b_upper`] of the `b`-only rows and its row (`+∞`, `None` if none bounds
/// `b`; NaN if one is NaN).
fn bmax_of(rows: &[Row]) -> (f64, Option<RowLabel>) {
    let mut best = (f64::INFINITY, None);
    for r in rows.iter().filter(|r| r.is_b_only()) {
        let u = b_upper(r);
        if u.is_nan() {
            return (f64::NAN, Some(r.label));
        }
        if u < best.0 {
            best = (u, Some(r.label));
        }
    }
    best
}

/// The largest `b` a `b`-only row admits (`lo ≤ c·b + g ≤ hi`), `+∞` if unbounded above.
pub fn b_upper(r: &Row) -> f64 {
    if r.c > 0.0 {
        (r.hi - r.g) / r.c
    } else if r.c < 0.0 {
        (r.lo - r.g) / r.c
    } else {
        f64::INFINITY
    }
}

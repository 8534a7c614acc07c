//! One stage of the sweep: interval `k` of [`GridRows`] as a 2-D feasible set in
//! `(x, y) = (b_k, b_{k+1})`, with `a_k = (y − x)·h`, `h = 1/(2Δs_k)`.
//!
//! Rows with an `a` term become half-planes (node `k`'s row `m·a + c·b_k + g` reads
//! `(c − m h)·x + m h·y + g`; node `k+1`'s reads `−m h·x + (m h + c)·y + g`), each finite
//! bound one half-plane. Rows in `b` alone and the node's chord cap ([`GridRows::cap`]: the
//! `b`-only limits between the nodes) are folded once per node into an interval
//! ([`NodeBox`]), which together with `b ≥ 0` and the neighbours' sets forms the stage's box. Slots number the half-planes so that the same joint's row has
//! the same slot at every stage (warm starts) and errors can name the row.

use super::lp2::{self, Box2, HalfPlane, Lp, NONE};
use super::{Binding, Bound, ReachError};
use crate::rows::{GridRows, Row};

/// Largest `b` the sweep works with where nothing bounds it (1/s²); a result reaching it is
/// reported as unbounded.
pub const BIG: f64 = 1e30;

/// Where a bound of a stage's box came from (compact; [`Src::binding`] expands it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Src {
    /// Row `row` of node `node`, its upper (`hi`) or lower (`lo`) bound.
    Row {
        node: usize,
        row: usize,
        upper: bool,
    },
    NonNegative {
        node: usize,
    },
    /// The chord cap of a node, set by cut `cut` of interval `interval`.
    Chord {
        interval: usize,
        cut: usize,
    },
    Downstream {
        node: usize,
    },
    Upstream {
        node: usize,
    },
    /// Plane `plane` of interval `interval`'s second-order polygon
    /// ([`crate::second_order::Polytopes::planes`]).
    Plane {
        interval: usize,
        plane: usize,
    },
    /// The working bound [`BIG`] (nothing limits `b`).
    Big,
}

impl Src {
    /// The node this source belongs to, if any (a chord cut: its interval's first node).
    pub fn node(self) -> Option<usize> {
        match self {
            Src::Row { node, .. } | Src::NonNegative { node } | Src::Downstream { node } | Src::Upstream { node } => {
                Some(node)
            }
            Src::Chord { interval, .. } => Some(interval),
            Src::Plane { .. } => None,
            Src::Big => None,
        }
    }

    /// The public description of this source.
    pub fn binding(self, rows: &GridRows) -> Binding {
        match self {
            Src::Row { node, row, upper } => Binding::Row {
                node,
                s: rows.s[node],
                label: rows.node(node)[row].label,
                bound: if upper { Bound::Upper } else { Bound::Lower },
            },
            Src::NonNegative { node } => Binding::NonNegative { node },
            Src::Chord { interval, cut } => {
                let c = &rows.chords(interval)[cut];
                Binding::Chord { interval, s: c.s, label: c.label }
            }
            Src::Downstream { node } => Binding::Downstream { node },
            Src::Upstream { node } => Binding::Upstream { node },
            Src::Plane { interval, plane } => match &rows.second_order {
                Some(p) => {
                    let src = p.planes(interval)[plane].src;
                    let bound = if src.upper { Bound::Upper } else { Bound::Lower };
                    Binding::Row { node: src.node, s: src.s, label: src.label, bound }
                }
                None => Binding::Unbounded,
            },
            Src::Big => Binding::Unbounded,
        }
    }
}

/// A bound value and where it came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Side {
    pub v: f64,
    pub src: Src,
}

impl Side {
    /// The tighter of two upper bounds.
    #[inline]
    pub fn min(self, v: f64, src: Src) -> Self {
        if v < self.v {
            Side { v, src }
        } else {
            self
        }
    }

    /// The tighter of two lower bounds.
    #[inline]
    pub fn max(self, v: f64, src: Src) -> Self {
        if v > self.v {
            Side { v, src }
        } else {
            self
        }
    }
}

/// The interval of `b` admitted at a node by its `b`-only rows, its chord cap and `b ≥ 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeBox {
    pub lo: Side,
    pub hi: Side,
}

/// Checks the rows of node `k` (finite coefficients, `d = 0` where `m = 0`, `lo ≤ hi`) and folds its
/// `b`-only ones, its chord cap and `b ≥ 0` into one interval; an empty interval is an
/// infeasibility.
pub fn node_box(rows: &GridRows, k: usize) -> Result<NodeBox, ReachError> {
    let mut lo = Side { v: 0.0, src: Src::NonNegative { node: k } };
    let mut hi = Side { v: BIG, src: Src::Big };
    for (j, r) in rows.node(k).iter().enumerate() {
        check_row(rows, k, r)?;
        if r.m != 0.0 {
            continue;
        }
        let (up, dn) = (Src::Row { node: k, row: j, upper: true }, Src::Row { node: k, row: j, upper: false });
        if r.c > 0.0 {
            hi = hi.min((r.hi - r.g) / r.c, up);
            lo = lo.max((r.lo - r.g) / r.c, dn);
        } else if r.c < 0.0 {
            hi = hi.min((r.lo - r.g) / r.c, dn);
            lo = lo.max((r.hi - r.g) / r.c, up);
        } else if r.g > r.hi {
            (lo, hi) = (Side { v: 1.0, src: up }, Side { v: 0.0, src: up });
        } else if r.g < r.lo {
            (lo, hi) = (Side { v: 1.0, src: dn }, Side { v: 0.0, src: dn });
        }
    }
    if let Some(c) = rows.chord_caps[k] {
        hi = hi.min(c.b, Src::Chord { interval: c.interval, cut: c.cut });
    }
    if lo.v - hi.v > super::lp2::REL_TOL * (lo.v.abs() + hi.v.abs()) {
        let causes = vec![lo.src.binding(rows), hi.src.binding(rows)];
        return Err(ReachError::Infeasible { index: k, s: rows.s[k], causes });
    }
    Ok(NodeBox { lo, hi })
}

/// The error of the first node (from the start) whose rows are bad or admit no `b`, given
/// that node `last` has one: the sweep meets nodes from the end, a user reads from the start.
pub fn first_node_error(rows: &GridRows, last: usize, err: ReachError) -> ReachError {
    (0..last).find_map(|k| node_box(rows, k).err()).unwrap_or(err)
}

fn check_row(rows: &GridRows, k: usize, r: &Row) -> Result<(), ReachError> {
    let s = rows.s[k];
    if r.d != 0.0 && r.m == 0.0 {
        return Err(ReachError::SqrtTerm { index: k, s, label: r.label, d: r.d });
    }
    let finite = r.m.is_finite() && r.c.is_finite() && r.g.is_finite() && !r.lo.is_nan() && !r.hi.is_nan();
    if !finite || r.lo > r.hi || r.lo == f64::INFINITY || r.hi == f64::NEG_INFINITY {
        return Err(ReachError::BadRow { index: k, s, label: r.label });
    }
    Ok(())
}

/// Where slot `slot` of interval `k` came from.
pub fn slot_src(rows: &GridRows, k: usize, slot: u32) -> Src {
    if rows.second_order.is_some() {
        return Src::Plane { interval: k, plane: slot as usize };
    }
    let r2 = 2 * rows.rows_per_node;
    let (role, rest) = (slot as usize / r2, slot as usize % r2);
    Src::Row { node: k + role, row: rest / 2, upper: rest % 2 == 0 }
}

/// Scratch for one stage, allocated once per solve.
pub struct Stage {
    /// Half-planes of the current stage.
    pub hps: Vec<HalfPlane>,
    /// Position in `hps` of each slot (`NONE` when the slot has no half-plane).
    pos_of_slot: Vec<u32>,
    /// Visiting order for the LP: the identity, but for the hint while an LP runs.
    order: Vec<u16>,
}

/// One finite side of a row with an `a` term at a node of interval `k`, in the stage's
/// `(x, y) = (b_k, b_{k+1})` with `a_k = (y − x)/(2Δs_k)`: `ax·x + ay·y + e·√z ≤ r`, `z = y`
/// for node `k+1`'s rows (`on_y`), `z = x` for node `k`'s. `slot` numbers it:
/// `2·(role·per_node + j)` for row `j`'s upper side (role 0 for node `k`, 1 for `k+1`), `+1`
/// for its lower side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowSide {
    pub ax: f64,
    pub ay: f64,
    pub e: f64,
    pub r: f64,
    pub on_y: bool,
    pub slot: u32,
}

/// Calls `f` with every finite side of the rows with an `a` term at both nodes of interval
/// `k` (with the second-order discretisation: every half-plane of the interval's polygon,
/// slot = its index): the one place the stage's coefficients are derived, for both sweeps.
pub fn for_each_side(rows: &GridRows, k: usize, mut f: impl FnMut(RowSide)) {
    if let Some(p) = &rows.second_order {
        for (i, q) in p.planes(k).iter().enumerate() {
            f(RowSide { ax: q.ax, ay: q.ay, e: 0.0, r: q.r, on_y: false, slot: i as u32 });
        }
        return;
    }
    let h = 0.5 / (rows.s[k + 1] - rows.s[k]);
    let r2 = 2 * rows.rows_per_node;
    for (role, node) in [(0usize, k), (1, k + 1)] {
        for (j, r) in rows.node(node).iter().enumerate() {
            if r.m == 0.0 {
                continue;
            }
            let mh = r.m * h;
            let (ax, ay) = if role == 0 { (r.c - mh, mh) } else { (-mh, mh + r.c) };
            let (slot, on_y) = ((role * r2 + 2 * j) as u32, role == 1);
            if r.hi.is_finite() {
                f(RowSide { ax, ay, e: r.d, r: r.hi - r.g, on_y, slot });
            }
            if r.lo.is_finite() {
                f(RowSide { ax: -ax, ay: -ay, e: -r.d, r: r.g - r.lo, on_y, slot: slot + 1 });
            }
        }
    }
}

impl Stage {
    /// Scratch for the stages of `rows`: `4·rows_per_node` slots, or the most half-planes of a
    /// second-order polygon.
    pub fn new(rows: &GridRows) -> Self {
        let n = Self::slots(rows);
        Self { hps: Vec::with_capacity(n), pos_of_slot: vec![NONE; n], order: Vec::with_capacity(n) }
    }

    /// Slots a stage of `rows` may use.
    pub fn slots(rows: &GridRows) -> usize {
        (4 * rows.rows_per_node).max(rows.second_order.as_ref().map_or(0, |p| p.max_planes()))
    }

    /// Builds the half-planes of interval `k` (rows with an `a` term at both end nodes; the
    /// linear sweep's rows have no `√b` term, so `e = 0`).
    pub fn build(&mut self, rows: &GridRows, k: usize) {
        self.hps.clear();
        self.order.clear();
        self.pos_of_slot.fill(NONE);
        for_each_side(rows, k, |sd| self.push(HalfPlane { ax: sd.ax, ay: sd.ay, r: sd.r, slot: sd.slot }));
    }

    #[inline]
    fn push(&mut self, hp: HalfPlane) {
        let pos = self.hps.len();
        self.pos_of_slot[hp.slot as usize] = pos as u32;
        self.order.push(pos as u16);
        self.hps.push(hp);
    }

    /// [`lp2::maximize`] over this stage's half-planes and `bx`, visiting the half-planes of
    /// the hinted slots first (the previous stage's active pair: usually still optimal, so the
    /// rest costs one dot product each). [`order`](Self::order) is the identity between calls;
    /// the hint is two swaps, undone afterwards.
    pub fn maximize(&mut self, c: [f64; 2], hint: [u32; 2], bx: &Box2) -> Lp {
        let mut swaps = [(0usize, 0usize); 2];
        let mut front = 0;
        for &slot in &hint {
            let pos = match self.pos_of_slot.get(slot as usize) {
                Some(&p) if p != NONE => p as usize,
                _ => continue,
            };
            let at = self.order.iter().position(|&o| o as usize == pos).unwrap_or(front);
            if at >= front {
                self.order.swap(front, at);
                swaps[front] = (front, at);
                front += 1;
            }
        }
        let out = lp2::maximize(c, &self.hps, &self.order, bx);
        for &(i, j) in swaps[..front].iter().rev() {
            self.order.swap(i, j);
        }
        out
    }
}

//! The passes of the reachability backend (module docs of [`super`]): backward controllable
//! sets, greedy forward pass with its optimality envelope, and the final check.

use super::lp2::{Box2, Lp, BOX_X_HI, BOX_X_LO, BOX_Y_HI, BOX_Y_LO, NONE, REL_TOL};
use super::stage::{first_node_error, node_box, slot_src, NodeBox, Side, Src, Stage, BIG};
use super::{Binding, ReachError, ReachSolution, CERT_TOL, FEAS_TOL};
use crate::rows::GridRows;

/// The box of a stage: `[x_lo, x_hi]` and `[y_lo, y_hi]` with their sources.
#[derive(Clone, Copy, Debug)]
pub(super) struct StageBox {
    pub(super) x: [Side; 2],
    pub(super) y: [Side; 2],
}

impl StageBox {
    /// Node `k`'s and node `k+1`'s `b`-only intervals (with their chord caps).
    pub(super) fn of(boxes: &[NodeBox], k: usize) -> Self {
        Self { x: [boxes[k].lo, boxes[k].hi], y: [boxes[k + 1].lo, boxes[k + 1].hi] }
    }

    /// Restricts `x` (axis 0) or `y` (axis 1) to `[lo, hi]`.
    pub(super) fn restrict(&mut self, axis: usize, lo: f64, hi: f64, src: Src) {
        let s = if axis == 0 { &mut self.x } else { &mut self.y };
        s[0] = s[0].max(lo, src);
        s[1] = s[1].min(hi, src);
    }

    /// The axis (0 = `x`, 1 = `y`) and sources of an empty side, if one is empty beyond
    /// rounding; collapses a side that is empty only by rounding onto its upper end.
    pub(super) fn empty_side(&mut self) -> Option<(usize, [Src; 2])> {
        for (axis, s) in [&mut self.x, &mut self.y].into_iter().enumerate() {
            if s[0].v > s[1].v {
                if s[0].v - s[1].v > REL_TOL * (s[0].v.abs() + s[1].v.abs()) {
                    return Some((axis, [s[0].src, s[1].src]));
                }
                s[0].v = s[1].v;
            }
        }
        None
    }

    pub(super) fn lp_box(&self) -> Box2 {
        Box2 { lo: [self.x[0].v, self.y[0].v], hi: [self.x[1].v, self.y[1].v] }
    }

    /// The source of a slot id of [`lp2`] (box side or half-plane).
    fn src(&self, rows: &GridRows, k: usize, slot: u32) -> Option<Src> {
        match slot {
            BOX_X_LO => Some(self.x[0].src),
            BOX_X_HI => Some(self.x[1].src),
            BOX_Y_LO => Some(self.y[0].src),
            BOX_Y_HI => Some(self.y[1].src),
            NONE => None,
            s => Some(slot_src(rows, k, s)),
        }
    }
}

/// Runs the three passes and the check.
pub fn run(rows: &GridRows, b0: f64, bn: f64) -> Result<ReachSolution, ReachError> {
    validate(rows, b0, bn)?;
    let mut stage = Stage::new(rows);
    let (controllable, partner, boxes) = backward(rows, bn, &mut stage)?;
    let [lo, hi] = controllable[0];
    let slack = 4.0 * REL_TOL * hi.abs().max(lo.abs());
    if b0 < lo - slack || b0 > hi + slack {
        return Err(locate_start(rows, &boxes, b0, &mut stage).unwrap_or(ReachError::StartNotControllable {
            b0,
            lo,
            hi,
        }));
    }
    let (b, envelope, (max_violation, worst)) = forward(rows, &boxes, (&controllable, &partner), b0, bn, &mut stage);
    finish(rows, b, envelope, controllable, (max_violation, worst))
}

/// The checks and figures of an answer: unbounded or violated rows are errors, else the
/// traversal times of profile and envelope and the certificate.
pub(super) fn finish(
    rows: &GridRows,
    b: Vec<f64>,
    envelope: Vec<f64>,
    controllable: Vec<[f64; 2]>,
    (max_violation, worst): (f64, usize),
) -> Result<ReachSolution, ReachError> {
    let n = rows.intervals();
    if let Some(k) = b.iter().position(|&v| v >= 0.5 * BIG) {
        return Err(ReachError::Unbounded { index: k, s: rows.s[k] });
    }
    if max_violation > FEAS_TOL {
        return Err(ReachError::Numerical { index: worst, s: rows.s[worst], violation: max_violation });
    }
    let a = (0..n).map(|k| (b[k + 1] - b[k]) * 0.5 / (rows.s[k + 1] - rows.s[k])).collect();
    if let Some(k) = (0..n).find(|&k| b[k] <= 0.0 && b[k + 1] <= 0.0) {
        return Err(ReachError::NoMotion { index: k, s: rows.s[k] });
    }
    let time = traversal_time(&rows.s, &b);
    let time_lower_bound = traversal_time(&rows.s, &envelope);
    let below = b.iter().zip(&envelope).filter(|(b, u)| **b < **u * (1.0 - CERT_TOL)).count();
    let optimality_gap_bound = (below > 0).then(|| (time - time_lower_bound).max(0.0));
    Ok(ReachSolution {
        b,
        a,
        time,
        time_lower_bound,
        optimality_gap_bound,
        nodes_below_envelope: below,
        envelope,
        controllable,
        max_violation,
    })
}

pub(super) fn validate(rows: &GridRows, b0: f64, bn: f64) -> Result<(), ReachError> {
    let np = rows.s.len();
    if np < 2 {
        return Err(ReachError::GridTooShort(np));
    }
    for (i, &s) in rows.s.iter().enumerate() {
        if !s.is_finite() || (i > 0 && s <= rows.s[i - 1]) {
            return Err(ReachError::BadGrid { index: i, s });
        }
    }
    let expected = np * rows.rows_per_node;
    if rows.rows.len() != expected {
        return Err(ReachError::Shape { what: "rows", got: rows.rows.len(), expected });
    }
    if rows.chord_caps.len() != np {
        return Err(ReachError::Shape { what: "chord_caps", got: rows.chord_caps.len(), expected: np });
    }
    if Stage::slots(rows) > u16::MAX as usize {
        return Err(ReachError::Shape {
            what: "half-planes per stage",
            got: Stage::slots(rows),
            expected: u16::MAX as usize,
        });
    }
    if let Some(k) = rows.chord_caps.iter().position(|c| c.is_some_and(|c| c.b.is_nan())) {
        return Err(ReachError::BadGrid { index: k, s: rows.s[k] });
    }
    for (which, value) in [("b0", b0), ("bn", bn)] {
        if !value.is_finite() || value < 0.0 {
            return Err(ReachError::BadBoundary { which, value });
        }
    }
    Ok(())
}

pub(super) fn infeasible(rows: &GridRows, index: usize, srcs: impl IntoIterator<Item = Src>) -> ReachError {
    let mut causes: Vec<Binding> = Vec::new();
    for b in srcs.into_iter().map(|s| s.binding(rows)) {
        if !causes.contains(&b) {
            causes.push(b);
        }
    }
    ReachError::Infeasible { index, s: rows.s[index], causes }
}

/// The controllable set of node `k` is empty: located at the first node the conflicting
/// constraints involve (node `k`, or `k+1` when node `k+1`'s own rows conflict with what the
/// rest of the path admits).
pub(super) fn lp_error(rows: &GridRows, k: usize, sb: &StageBox, slots: [u32; 3]) -> ReachError {
    let srcs: Vec<Src> = slots.iter().filter_map(|&s| sb.src(rows, k, s)).collect();
    let at = srcs.iter().filter_map(|s| s.node()).min().unwrap_or(k);
    infeasible(rows, at, srcs)
}

/// Controllable sets `K_k`, from `K_N = {bn}` backwards (two LPs per stage); for each
/// `k < N` the `b_{k+1}` of the vertex where `b_k = hi_k` (the partner of the upper end); the
/// `b`-only interval of every node (computed here, as the pass meets the node).
type Sets = (Vec<[f64; 2]>, Vec<f64>, Vec<NodeBox>);
fn backward(rows: &GridRows, bn: f64, stage: &mut Stage) -> Result<Sets, ReachError> {
    let n = rows.intervals();
    let mut ctrl = vec![[0.0; 2]; n + 1];
    let mut partner = vec![bn; n];
    ctrl[n] = [bn, bn];
    let last = node_box(rows, n).map_err(|e| first_node_error(rows, n, e))?;
    let mut boxes = vec![last; n + 1];
    let (mut hint_max, mut hint_min) = ([NONE; 2], [NONE; 2]);
    for k in (0..n).rev() {
        boxes[k] = node_box(rows, k).map_err(|e| first_node_error(rows, k, e))?;
        let mut sb = StageBox::of(&boxes, k);
        sb.restrict(1, ctrl[k + 1][0], ctrl[k + 1][1], Src::Downstream { node: k + 1 });
        if let Some((axis, srcs)) = sb.empty_side() {
            return Err(infeasible(rows, k + axis, srcs));
        }
        stage.build(rows, k);
        let bx = sb.lp_box();
        let extreme = |c: [f64; 2], hint: &mut [u32; 2], stage: &mut Stage| match stage.maximize(c, *hint, &bx) {
            Lp::Optimal { p, active } => {
                *hint = active;
                Ok(p)
            }
            Lp::Infeasible { slots } => Err(lp_error(rows, k, &sb, slots)),
        };
        let top = extreme([1.0, 0.0], &mut hint_max, stage)?;
        let hi = top[0].min(bx.hi[0]);
        partner[k] = top[1].min(bx.hi[1]).max(bx.lo[1]); // not clamp: it panics if rounding crossed the box
        let lo = extreme([-1.0, 0.0], &mut hint_min, stage)?[0].max(bx.lo[0]);
        ctrl[k] = if lo <= hi { [lo, hi] } else { [hi, hi] };
    }
    Ok((ctrl, partner, boxes))
}

/// Greedy profile and envelope, forwards from `b_0 = b0`, and the largest relative violation
/// of any row, chord cap or `b ≥ 0` with its node (each stage checked while its rows are at hand).
type Forward = (Vec<f64>, Vec<f64>, (f64, usize));
fn forward(
    rows: &GridRows,
    boxes: &[NodeBox],
    sets: (&[[f64; 2]], &[f64]),
    b0: f64,
    bn: f64,
    stage: &mut Stage,
) -> Forward {
    let (ctrl, partner) = sets;
    let n = rows.intervals();
    let (mut b, mut env) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    (b[0], env[0]) = (b0, b0);
    let mut hint = [NONE; 2];
    let mut worst = (0.0, 0);
    for k in 0..n {
        let mut sb = StageBox::of(boxes, k);
        stage.build(rows, k);
        let [klo, khi] = ctrl[k + 1];
        let top = (b[k] >= ctrl[k][1] * (1.0 - CERT_TOL)).then_some(partner[k]);
        let (y, monotone) = if k + 1 == n { (bn, false) } else { greedy_step(stage, &sb, b[k], [klo, khi], top) };
        b[k + 1] = y;
        stage_violation(rows, k, b[k], y, &mut worst);
        // envelope: the largest b_{k+1} over all b_k in K_k below the envelope. Where the stage
        // is monotone (no upper bound on b_{k+1} falls as b_k grows) and b_k is on the
        // envelope, that is the greedy step itself: no LP needed.
        if monotone && b[k] >= env[k] {
            env[k + 1] = y;
            continue;
        }
        sb.restrict(0, ctrl[k][0], ctrl[k][1].min(env[k]), Src::Downstream { node: k });
        sb.restrict(1, klo, khi, Src::Downstream { node: k + 1 });
        let upper = if sb.empty_side().is_some() {
            khi
        } else {
            match stage.maximize([0.0, 1.0], hint, &sb.lp_box()) {
                Lp::Optimal { p, active } => {
                    hint = active;
                    p[1]
                }
                Lp::Infeasible { .. } => khi, // rounding: K's upper end bounds every profile
            }
        };
        env[k + 1] = upper.max(y);
    }
    (b, env, worst)
}

/// The largest `b_{k+1}` in `K_{k+1} = [klo, khi]` reachable from `b_k = x` in the stage.
///
/// Where the stage's bounds at `x` and `K_{k+1}` miss each other (rounding: `x` is at the upper
/// end of `K_k`, where the stage's polygon may be a single point, and a nearly vertical row —
/// `m h + c ≈ 0` at a joint reversal — turns an ulp in `x` into a large step in `y`), the
/// backward pass's vertex for that upper end (`top`) is used: it lies in `K_{k+1}` and
/// satisfies the stage's rows to rounding. Elsewhere the stage's rows win and the final check
/// measures what is left.
///
/// Also returns whether the stage is monotone here: no half-plane bounds `b_{k+1}` from above
/// by a function that falls as `b_k` grows, and the step was not such a rounding case.
fn greedy_step(stage: &Stage, sb: &StageBox, x: f64, [klo, khi]: [f64; 2], top: Option<f64>) -> (f64, bool) {
    let (mut ylo, mut yhi) = (sb.y[0].v, sb.y[1].v);
    let mut monotone = true;
    for hp in &stage.hps {
        if hp.ay > 0.0 {
            yhi = yhi.min((hp.r - hp.ax * x) / hp.ay);
            monotone &= hp.ax <= 0.0;
        } else if hp.ay < 0.0 {
            ylo = ylo.max((hp.r - hp.ax * x) / hp.ay);
        }
    }
    let (lo, hi) = (ylo.max(klo), yhi.min(khi));
    if lo <= hi {
        (hi, monotone)
    } else if let Some(y) = top {
        (y, false)
    } else if ylo <= yhi {
        (khi.clamp(ylo, yhi), false)
    } else {
        (0.5 * (ylo + yhi), false)
    }
}

/// Locates an infeasibility from the start: the first node whose set reachable from `b0`
/// is empty (two LPs per stage, no controllable sets). `None` if every node is reachable.
fn locate_start(rows: &GridRows, boxes: &[NodeBox], b0: f64, stage: &mut Stage) -> Option<ReachError> {
    let mut reach = [b0, b0];
    for k in 0..rows.intervals() {
        let mut sb = StageBox::of(boxes, k);
        sb.restrict(0, reach[0], reach[1], Src::Upstream { node: k });
        if let Some((axis, srcs)) = sb.empty_side() {
            return Some(infeasible(rows, k + axis, srcs));
        }
        stage.build(rows, k);
        for (i, c) in [[0.0, 1.0], [0.0, -1.0]].into_iter().enumerate() {
            match stage.maximize(c, [NONE; 2], &sb.lp_box()) {
                Lp::Optimal { p, .. } => reach[1 - i] = p[1],
                Lp::Infeasible { slots } => {
                    // located at the last node the conflicting constraints involve (often
                    // node k itself: rows that no acceleration satisfies at the reached speed)
                    let srcs: Vec<Src> = slots.iter().filter_map(|&s| sb.src(rows, k, s)).collect();
                    let at = srcs.iter().filter_map(|s| s.node()).max().unwrap_or(k + 1);
                    return Some(infeasible(rows, at, srcs));
                }
            }
        }
    }
    None
}

/// `T = Σ 2Δs_k/(√b_k + √b_{k+1})`.
pub(super) fn traversal_time(s: &[f64], b: &[f64]) -> f64 {
    (0..s.len() - 1).map(|k| 2.0 * (s[k + 1] - s[k]) / (b[k].max(0.0).sqrt() + b[k + 1].max(0.0).sqrt())).sum()
}

/// Raises `worst` (value, node) to the largest relative violation of interval `k` with
/// `b_k = x`, `b_{k+1} = y`: every row at both ends, the chord caps, `b ≥ 0` (NaN counts as ∞).
/// With the second-order discretisation the half-planes of the interval's polygon take the
/// place of the rows with an `a` term: what the sweep solved (the rows themselves, with
/// `δ_k`, which is a second difference of `b` and carries its rounding times `1/Δs²`, are
/// the collocation check's, against `SolveSettings::feasibility_tolerance`).
pub(super) fn stage_violation(rows: &GridRows, k: usize, x: f64, y: f64, worst: &mut (f64, usize)) {
    let a = (y - x) * 0.5 / (rows.s[k + 1] - rows.s[k]);
    if let Some(p) = &rows.second_order {
        for q in p.planes(k) {
            let v = (q.ax * x + q.ay * y - q.r) / (q.ax.abs() * x.abs() + q.ay.abs() * y.abs() + q.r.abs()).max(1e-300);
            let v = if v.is_nan() { f64::INFINITY } else { v };
            if v > worst.0 {
                *worst = (v, q.src.node);
            }
        }
    }
    let with_a = rows.second_order.is_none();
    for (node, bk) in [(k, x), (k + 1, y)] {
        let mut v = rows
            .node(node)
            .iter()
            .filter(|r| with_a || r.m == 0.0)
            .fold(0.0f64, |v, r| v.max(r.relative_violation(a, bk)));
        if let Some(cap) = rows.chord_caps[node].map(|c| c.b).filter(|&c| bk > c) {
            v = v.max((bk - cap) / if cap == 0.0 { 1.0 } else { cap.abs() });
        }
        if bk < 0.0 || bk.is_nan() {
            v = v.max(if bk.is_nan() { f64::INFINITY } else { -bk });
        }
        if v > worst.0 {
            *worst = (v, node);
        }
    }
}

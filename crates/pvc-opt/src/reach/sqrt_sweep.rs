//! The passes of the sweep for rows with velocity-linear terms (`d ≠ 0`): those of
//! [`super::sweep`] on the stages of [`super::sqrt_stage`].
//!
//! Why the certificate stays honest though the stages are not convex: the controllable sets
//! are hulls computed on relaxations (they contain every exactly controllable `b_k`), and the
//! envelope `u_{k+1}` bounds every `b_{k+1}` reachable from `b_k ∈ K_k ∩ [0, u_k]` from
//! above, so `T(u) ≤ T*` holds for every feasible profile; the greedy profile is checked
//! row by row like the linear sweep's, so `T* ≤ T(b)`. Where the relaxations are not tight
//! (a joint reversing within an interval, coarse grids) the profile falls below the envelope
//! (the gap bound says by how much) or the forward pass meets a `b_k` in a hull that is not
//! controllable ([`ReachError::NotControllable`]): the solver then takes the SOCP.

use super::lp2::{Lp, REL_TOL};
use super::sqrt_stage::{SqrtStage, MAX_CUT_ROUNDS};
use super::stage::{first_node_error, node_box, NodeBox, Src};
use super::sweep::{finish, infeasible, lp_error, stage_violation, validate, StageBox};
use super::{ReachError, ReachSolution, CERT_TOL};
use crate::rows::GridRows;

/// Runs the passes and the check.
pub fn run(rows: &GridRows, b0: f64, bn: f64) -> Result<ReachSolution, ReachError> {
    validate(rows, b0, bn)?;
    let mut stage = SqrtStage::new(rows.rows_per_node);
    let (controllable, partner, boxes) = backward(rows, bn, &mut stage)?;
    let [lo, hi] = controllable[0];
    let slack = 4.0 * REL_TOL * hi.abs().max(lo.abs());
    if b0 < lo - slack || b0 > hi + slack {
        return Err(ReachError::StartNotControllable { b0, lo, hi });
    }
    let (b, envelope, worst) = forward(rows, &boxes, (&controllable, &partner), b0, bn, &mut stage)?;
    finish(rows, b, envelope, controllable, worst)
}

/// Controllable hulls from `K_N = {bn}` backwards (two relaxed maximisations per stage),
/// the `b_{k+1}` of the maximiser of `b_k`, and every node's `b`-only interval.
type Sets = (Vec<[f64; 2]>, Vec<f64>, Vec<NodeBox>);
fn backward(rows: &GridRows, bn: f64, stage: &mut SqrtStage) -> Result<Sets, ReachError> {
    let n = rows.intervals();
    let mut ctrl = vec![[bn, bn]; n + 1];
    let mut partner = vec![bn; n];
    let last = node_box(rows, n).map_err(|e| first_node_error(rows, n, e))?;
    let mut boxes = vec![last; n + 1];
    let (mut hint_max, mut hint_min) = ([f64::INFINITY; 2], [0.0; 2]);
    for k in (0..n).rev() {
        boxes[k] = node_box(rows, k).map_err(|e| first_node_error(rows, k, e))?;
        let mut sb = StageBox::of(&boxes, k);
        sb.restrict(1, ctrl[k + 1][0], ctrl[k + 1][1], Src::Downstream { node: k + 1 });
        if let Some((axis, srcs)) = sb.empty_side() {
            return Err(infeasible(rows, k + axis, srcs));
        }
        stage.build(rows, k);
        let bx = sb.lp_box();
        // b_{k+1} at stage k is near b_{k+1} at stage k+1: the previous optimum's x is the hint
        let mut extreme = |up, hint: &mut [f64; 2], rounds| match stage.maximize_x(up, *hint, &bx, rounds) {
            Lp::Optimal { p, .. } => {
                *hint = [p[0], p[0]];
                Ok(p)
            }
            Lp::Infeasible { slots } => Err(lp_error(rows, k, &sb, slots)),
        };
        let top = extreme(true, &mut hint_max, MAX_CUT_ROUNDS)?;
        let hi = top[0].min(bx.hi[0]);
        partner[k] = top[1].min(bx.hi[1]).max(bx.lo[1]);
        // the lower end only needs to contain the exact one (one relaxation, no cuts)
        let lo = extreme(false, &mut hint_min, 1)?[0].max(bx.lo[0]);
        ctrl[k] = if lo <= hi { [lo, hi] } else { [hi, hi] };
    }
    Ok((ctrl, partner, boxes))
}

/// Greedy profile, envelope and the largest relative violation with its node, forwards
/// from `b_0 = b0`.
type Forward = (Vec<f64>, Vec<f64>, (f64, usize));
fn forward(
    rows: &GridRows,
    boxes: &[NodeBox],
    (ctrl, partner): (&[[f64; 2]], &[f64]),
    b0: f64,
    bn: f64,
    stage: &mut SqrtStage,
) -> Result<Forward, ReachError> {
    let n = rows.intervals();
    let (mut b, mut env) = (vec![bn; n + 1], vec![bn; n + 1]);
    (b[0], env[0]) = (b0, b0);
    let mut worst = (0.0, 0);
    for k in 0..n {
        let sb = StageBox::of(boxes, k);
        stage.build(rows, k);
        let [klo, khi] = ctrl[k + 1];
        let (ylo, yhi) = (sb.y[0].v.max(klo), sb.y[1].v.min(khi));
        if k + 1 < n {
            let at_top = b[k] >= ctrl[k][1] * (1.0 - CERT_TOL);
            b[k + 1] = match stage.greedy(b[k], ylo, yhi) {
                Some(y) => y,
                // rounding at the top of K_k: the backward pass's maximiser (checked below)
                None if at_top => partner[k],
                None => return Err(ReachError::NotControllable { index: k + 1, s: rows.s[k + 1] }),
            };
            let (xl, xu) = (sb.x[0].v.max(ctrl[k][0]), sb.x[1].v.min(ctrl[k][1]).min(env[k]));
            env[k + 1] = stage.envelope(xl.min(xu), xu, yhi, b[k + 1]);
        }
        stage_violation(rows, k, b[k], b[k + 1], &mut worst);
    }
    Ok((b, env, worst))
}

//! The lean SOCP of one convex stage, built directly as sparse CSC for Clarabel.
//!
//! Per interval `k` the constraints are inequalities in the interval's own unknowns
//! ([`Ineq`]): `cx·b_k + cy·b_{k+1} + gx·c_k + gy·c_{k+1} ≤ h`, where `c_k ≤ √b_k` is the
//! cone variable (`a_k = (b_{k+1} − b_k)/(2Δs_k)` is eliminated; `b_0`, `b_N` are constants).
//! Inequalities without `c` are half-planes of the interval's 2-D `(b_k, b_{k+1})` space.
//!
//! [`prepare`] computes, by a forward and a backward sweep over these polygons, an upper
//! bound `U_k` on every `b_k` (valid for the problem being solved, so it is imposed as a
//! box), and drops exactly the redundant inequalities: a half-plane is kept iff it supports
//! an edge of positive length of the interval's polygon (box ∩ half-planes); an inequality
//! with `c` is kept unless it holds with margin at every vertex of that polygon with
//! `c = √b` (its left side is convex in `b`, so its maximum over the polygon is at a
//! vertex). In the end intervals (`b_0` or `b_N` fixed) the polygon is a segment, and an
//! inequality is kept iff it holds with equality at one of its ends. `b_k` is scaled by
//! `σ_k = U_k` to O(1).
//!
//! [`build`] writes the conic program (Verscheure et al. 2009):
//! minimise `Σ 2Δs_k e_k` subject to the kept inequalities, `b_k ≤ U_k`,
//! `c_k² ≤ b_k` (SOC `(b+1, 2c, b−1)`) and `e_k (c_k + c_{k+1}) ≥ 1` (SOC `(e+w, e−w, 2)`),
//! so that `T = Σ 2Δs_k / (√b_k + √b_{k+1})` at the optimum. Where the upper bounds
//! themselves (tightened, [`tightened_upper`]) satisfy every kept row, they are the optimum
//! and no conic program is solved (bang-bang profiles). Otherwise the time objective is first
//! scaled by `N` (each interval's term O(1), like Clarabel's starting duals: 17 instead of
//! 22–30 iterations on the limits fixture); where that answer needs a [`polish`] factor
//! further than [`SCALED_POLISH_MAX`] from 1 (degenerate problems, e.g. every box and
//! acceleration row active, where it ends with rows broken by ~3e-6), the stage is solved
//! again with the objective normalised to a sum of 1. Clarabel runs without iterative
//! refinement first (again with it if that does not end `Solved`), and [`polish`] then
//! scales the free `b` onto the kept inequalities, which the interior-point residual breaks
//! by `~residual·N/2` of their bound (figures: `benches/README.md`, solver section).
//!
//! Files: `prune.rs` (polygon clipping, upper bounds, pruning: [`prepare`]), `csc.rs`
//! (sparse assembly), `drive.rs` (the conic program and Clarabel: [`solve`]), `polish.rs`
//! (tightened bounds, polishing onto the kept rows).

mod csc;
mod drive;
mod polish;
mod prune;

use crate::solution::SolveStatus;

pub(crate) use drive::solve;
pub(crate) use prune::{prepare, Clipper};

/// `cx·b_k + cy·b_{k+1} + gx·c_k + gy·c_{k+1} ≤ h` on interval `k` (unscaled `b`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Ineq {
    pub cx: f64,
    pub cy: f64,
    pub gx: f64,
    pub gy: f64,
    pub h: f64,
    /// Where it came from: `(node_offset << 31) | (row << 1) | side`, node_offset 0 = left.
    pub src: u32,
}

impl Ineq {
    fn is_linear(&self) -> bool {
        self.gx == 0.0 && self.gy == 0.0
    }
}

/// Decodes [`Ineq::src`]: (node offset 0/1 within the interval, row index, upper side?).
pub(crate) fn decode_src(src: u32) -> (usize, usize, bool) {
    ((src >> 31) as usize, ((src & 0x7fff_ffff) >> 1) as usize, src & 1 == 0)
}

/// Inequalities of every interval, flat: interval `k` owns `ineqs[offsets[k]..offsets[k+1]]`.
#[derive(Clone, Debug, Default)]
pub(crate) struct Intervals {
    pub ineqs: Vec<Ineq>,
    pub offsets: Vec<usize>,
}

impl Intervals {
    pub fn interval(&self, k: usize) -> &[Ineq] {
        &self.ineqs[self.offsets[k]..self.offsets[k + 1]]
    }
}

/// Why [`prepare`] found no problem to solve.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum PrepareError {
    /// Interval `k` admits no `(b_k, b_{k+1})`; `src` is the inequality that emptied it
    /// (`None`: the box from the neighbours alone).
    Empty { interval: usize, src: Option<u32> },
    /// Nothing bounds `b` at this node.
    Unbounded { node: usize },
}

/// The pruned, bounded problem: what [`build`] needs.
#[derive(Clone, Debug)]
pub(crate) struct Prepared {
    /// Upper bounds `U_k` (N+1; `U_0 = b_0`, `U_N = b_N`).
    pub upper: Vec<f64>,
    /// Per node: whether `b_k ≤ U_k` supports a polygon (else it is implied and not imposed).
    pub box_needed: Vec<bool>,
    /// Kept inequalities per interval.
    pub kept: Intervals,
}

/// Quadratic objective of the smoothing stage in unscaled `b`: `Σ_r w_r (l_r·b + l0_r)²`,
/// each `l_r` touching a few consecutive nodes (`nodes[r]..`).
#[derive(Clone, Debug, Default)]
pub(crate) struct Quadratic {
    /// (first node, coefficients on nodes first.., constant, weight)
    pub terms: Vec<(usize, [f64; 4], f64, f64)>,
}

/// Extra data of a stage: a time budget and a quadratic objective (smoothing), or neither.
#[derive(Clone, Debug, Default)]
pub(crate) struct Stage {
    /// `T ≤ t_max` (s), smoothing only.
    pub t_max: Option<f64>,
    /// Objective replacing the time (smoothing only).
    pub quadratic: Option<Quadratic>,
}

/// Result of one convex solve.
#[derive(Clone, Debug)]
pub(crate) struct ConvexResult {
    pub b: Vec<f64>,
    pub status: SolveStatus,
    pub iterations: u32,
}

/// Clarabel settings of a convex solve.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ClarabelOptions {
    pub max_iter: u32,
    pub tolerance: f64,
}

#[cfg(test)]
mod tests {
    use super::polish::polish;
    use super::prune::{area, Clipper};
    use super::*;

    fn lin(cx: f64, cy: f64, h: f64, src: u32) -> Ineq {
        Ineq { cx, cy, gx: 0.0, gy: 0.0, h, src }
    }

    #[test]
    fn redundant_half_planes_are_dropped_and_supporting_ones_kept() {
        // box [0,1]², x + y ≤ 1 (supports an edge), x + y ≤ 3 (redundant), y ≤ 2 (outside box)
        let ineqs = [lin(1.0, 1.0, 1.0, 0), lin(1.0, 1.0, 3.0, 2), lin(0.0, 1.0, 2.0, 4)];
        let mut cl = Clipper::default();
        cl.run(&ineqs, [0.0, 1.0], [0.0, 1.0]).unwrap();
        let mut out = vec![];
        cl.keep(&ineqs, &mut out, false);
        assert_eq!(out, vec![ineqs[0]]);
        assert!((area(&cl.poly) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn empty_polygon_names_the_emptying_inequality() {
        let ineqs = [lin(1.0, 0.0, 0.5, 0), lin(-1.0, 0.0, -0.7, 6)];
        let mut cl = Clipper::default();
        assert_eq!(cl.run(&ineqs, [0.0, 1.0], [0.0, 1.0]), Err(Some(6)));
    }

    #[test]
    fn pruning_is_exact_the_optimum_is_that_of_the_full_problem() {
        use crate::models::{AccelerationLimits, JointModels, VelocityLimits};
        use crate::rows::Constraint;
        // a curved 2-joint path, acceleration + velocity limits and the thesis's joint models
        let path = crate::path::FnPath::new(
            2,
            (0.0, 1.0),
            |s, q| q.copy_from_slice(&[s.sin(), (2.0 * s).cos()]),
            |s, q| q.copy_from_slice(&[s.cos(), -2.0 * (2.0 * s).sin()]),
            |s, q| q.copy_from_slice(&[-s.sin(), -4.0 * (2.0 * s).cos()]),
        )
        .unwrap();
        let acc = AccelerationLimits::symmetric(vec![2.0, 3.0]).unwrap();
        let vel = VelocityLimits::new(vec![0.8, 1.5]).unwrap();
        let joints = JointModels::new(vec![1.0, 1.1], vec![0.05, 0.04], vec![-2.0; 2], vec![2.0; 2]).unwrap();
        let n = 60;
        let s: Vec<f64> = (0..=n).map(|k| k as f64 / n as f64).collect();
        let cs: [&dyn Constraint; 3] = [&acc, &vel, &joints];
        let rows = crate::rows::GridRows::build(&path, &cs, &s);
        let lin = vec![0.3; n + 1];
        let mut iv = Intervals::default();
        crate::scp::lower(&rows, &lin, 0.0, 0.0, &mut iv);
        let prep = prepare(&iv, &rows.caps(), 0.0, 0.0).unwrap();
        assert!(prep.kept.ineqs.len() < iv.ineqs.len() / 2, "{} of {}", prep.kept.ineqs.len(), iv.ineqs.len());
        let full = Prepared { upper: prep.upper.clone(), box_needed: vec![true; n + 1], kept: iv.clone() };
        let ds = vec![1.0 / n as f64; n];
        let opt = ClarabelOptions { max_iter: 200, tolerance: 1e-10 };
        let (a, b) =
            (solve(&prep, &ds, &Stage::default(), opt).unwrap(), solve(&full, &ds, &Stage::default(), opt).unwrap());
        let t = |b: &[f64]| crate::solve::traversal_time(&s, b);
        assert!((t(&a.b) - t(&b.b)).abs() < 1e-8 * t(&b.b), "pruned {} vs full {}", t(&a.b), t(&b.b));
        // and the pruned solution satisfies every inequality of the full set
        for k in 0..n {
            for q in iv.interval(k) {
                let v = q.cx * a.b[k] + q.cy * a.b[k + 1] + q.gx * a.b[k].sqrt() + q.gy * a.b[k + 1].sqrt() - q.h;
                assert!(v <= 1e-7 * (q.h.abs() + 1.0), "interval {k}: {q:?} broken by {v}");
            }
        }
    }

    #[test]
    fn end_interval_keeps_only_the_rows_that_bound_its_segment() {
        // b_0 = 0 fixed: the polygon is the segment x = 0, y ∈ [0, 1]; y ≤ 0.5 cuts it, the
        // others hold with margin on all of it (a velocity row far from its limit, as at rest)
        let ineqs = [lin(0.0, 1.0, 0.5, 0), lin(0.0, 1.0, 10.0, 2), lin(0.0, 3.9e-5, 20.5, 4), lin(0.0, -1.0, 0.0, 6)];
        let mut cl = Clipper::default();
        cl.run(&ineqs, [0.0, 0.0], [0.0, 1.0]).unwrap();
        let mut out = vec![];
        assert_eq!(cl.keep(&ineqs, &mut out, true), (true, true));
        // y ≥ 0 holds with equality at the lower end: kept, as the box's lower side would be
        assert_eq!(out, vec![ineqs[0], ineqs[3]]);
    }

    /// Two intervals, free node 1 between fixed ends at rest, `b_1 ≤ 0.5` from both sides.
    fn one_free_node(h_left: f64) -> Prepared {
        let kept = Intervals { ineqs: vec![lin(0.0, 1.0, h_left, 0), lin(2.0, 0.0, 1.0, 1)], offsets: vec![0, 1, 2] };
        Prepared { upper: vec![0.0, 0.6, 0.0], box_needed: vec![false, true, false], kept }
    }

    #[test]
    fn polish_scales_a_slightly_infeasible_answer_onto_the_rows() {
        let ds = [0.5, 0.5];
        let mut b = vec![0.0, 0.5 * (1.0 + 3e-7), 0.0];
        polish(&one_free_node(0.5), &ds, None, &mut b);
        assert!(b[1] <= 0.5 && b[1] >= 0.5 * (1.0 - 1e-14), "{}", b[1]);
        assert_eq!((b[0], b[2]), (0.0, 0.0));
        // a feasible answer is left alone
        let mut c = vec![0.0, 0.4, 0.0];
        polish(&one_free_node(0.5), &ds, None, &mut c);
        assert_eq!(c[1], 0.4);
    }

    #[test]
    fn polish_leaves_the_answer_when_scaling_cannot_help_or_breaks_the_budget() {
        let ds = [0.5, 0.5];
        // a broken row with h ≤ 0 does not hold at rest: scaling cannot repair it
        let mut b = vec![0.0, 1e-9, 0.0];
        polish(&one_free_node(0.0), &ds, None, &mut b);
        assert_eq!(b[1], 1e-9);
        // T = 2·(2·0.5/√b_1) exactly at the budget: scaling b down would exceed it
        let b1: f64 = 0.5 * (1.0 + 3e-7);
        let t = 2.0 * (2.0 * 0.5 / b1.sqrt());
        let mut c = vec![0.0, b1, 0.0];
        polish(&one_free_node(0.5), &ds, Some(t), &mut c);
        assert_eq!(c[1], b1);
    }

    #[test]
    fn bang_bang_bounds_are_returned_as_the_optimum_without_iterations() {
        // |a| ≤ 2 and b ≤ 0.9 on s ∈ [0, 1], at rest at both ends: the optimum is the
        // closed form b(s) = min(2·2·s, 2·2·(1 − s), 0.9), which the sweep bounds reach
        let (n, amax) = (40, 2.0);
        let ds = vec![1.0 / n as f64; n];
        let mut iv = Intervals { ineqs: vec![], offsets: vec![0] };
        for dsk in &ds {
            let h = 2.0 * dsk * amax;
            iv.ineqs.extend_from_slice(&[lin(-1.0, 1.0, h, 0), lin(1.0, -1.0, h, 2)]);
            iv.offsets.push(iv.ineqs.len());
        }
        let prep = prepare(&iv, &vec![0.9; n + 1], 0.0, 0.0).unwrap();
        let opt = ClarabelOptions { max_iter: 200, tolerance: 1e-8 };
        let res = solve(&prep, &ds, &Stage::default(), opt).unwrap();
        assert_eq!((res.iterations, res.status), (0, SolveStatus::Solved));
        for (k, b) in res.b.iter().enumerate() {
            let s = k as f64 / n as f64;
            let closed = (2.0 * amax * s).min(2.0 * amax * (1.0 - s)).min(0.9);
            assert!((b - closed).abs() < 1e-12, "node {k}: {b} vs {closed}");
        }
    }

    #[test]
    fn convex_inequality_kept_only_when_it_can_bind() {
        // x − √x ≤ h on box [0, 1]²: max of x − √x over the box is 0 (at x = 0 and x = 1)
        let tight = Ineq { cx: 1.0, cy: 0.0, gx: -1.0, gy: 0.0, h: 0.0, src: 0 };
        let loose = Ineq { h: 0.5, ..tight };
        let mut cl = Clipper::default();
        cl.run(&[tight, loose], [0.0, 1.0], [0.0, 1.0]).unwrap();
        let mut out = vec![];
        cl.keep(&[tight, loose], &mut out, false);
        assert_eq!(out, vec![tight]);
    }
}

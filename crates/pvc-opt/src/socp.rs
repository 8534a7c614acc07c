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

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SupportedConeT};

use crate::solution::SolveStatus;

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

type Vertex = ([f64; 2], u32);
const BOX: u32 = u32::MAX - 4;

/// Sutherland–Hodgman clip of a convex polygon by `a x + b y ≤ h`; every vertex carries the
/// label of the edge leaving it, the new edge along the clip line gets `label`.
fn clip(poly: &[Vertex], out: &mut Vec<Vertex>, a: f64, b: f64, h: f64, tol: f64, label: u32) {
    out.clear();
    let n = poly.len();
    for i in 0..n {
        let (p, lp) = poly[i];
        let (q, _) = poly[(i + 1) % n];
        let fp = a * p[0] + b * p[1] - h;
        let fq = a * q[0] + b * q[1] - h;
        let (pin, qin) = (fp <= tol, fq <= tol);
        let cut = |fp: f64, fq: f64| {
            let t = if fp == fq { 0.0 } else { (fp / (fp - fq)).clamp(0.0, 1.0) };
            [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]
        };
        if pin {
            out.push((p, lp));
            if !qin {
                out.push((cut(fp, fq), label));
            }
        } else if qin {
            out.push((cut(fp, fq), lp));
        }
    }
}

fn area(poly: &[Vertex]) -> f64 {
    let n = poly.len();
    let mut a = 0.0;
    for i in 0..n {
        let (p, q) = (poly[i].0, poly[(i + 1) % n].0);
        a += p[0] * q[1] - q[0] * p[1];
    }
    0.5 * a.abs()
}

struct Clipper {
    poly: Vec<Vertex>,
    tmp: Vec<Vertex>,
}

impl Clipper {
    /// Clips the box `[x0, x1] × [y0, y1]` by the linear inequalities of `ineqs`; `Err(src)`
    /// when the polygon becomes empty.
    fn run(&mut self, ineqs: &[Ineq], x: [f64; 2], y: [f64; 2]) -> Result<(), Option<u32>> {
        if x[0] > x[1] || y[0] > y[1] {
            return Err(None);
        }
        self.poly.clear();
        self.poly.extend_from_slice(&[
            ([x[0], y[0]], BOX),
            ([x[1], y[0]], BOX + 1),
            ([x[1], y[1]], BOX + 2),
            ([x[0], y[1]], BOX + 3),
        ]);
        let (sx, sy) = (x[1].abs().max(x[0].abs()), y[1].abs().max(y[0].abs()));
        for (i, q) in ineqs.iter().enumerate() {
            if !q.is_linear() {
                continue;
            }
            let tol = 1e-12 * (q.cx.abs() * sx + q.cy.abs() * sy + q.h.abs());
            clip(&self.poly, &mut self.tmp, q.cx, q.cy, q.h, tol, i as u32);
            std::mem::swap(&mut self.poly, &mut self.tmp);
            if self.poly.is_empty() {
                return Err(Some(q.src));
            }
        }
        Ok(())
    }

    fn max(&self, axis: usize) -> f64 {
        self.poly.iter().map(|v| v.0[axis]).fold(f64::NEG_INFINITY, f64::max)
    }

    /// Writes the inequalities that must stay (see the module docs); returns whether the
    /// box's upper edges `x ≤ x1`, `y ≤ y1` support the polygon (then they must be imposed).
    /// `segment`: one coordinate is fixed (an end interval, `b_0` or `b_N` given), so the
    /// polygon is a segment (or a point) and [`Self::keep_on_segment`] applies.
    fn keep(&self, ineqs: &[Ineq], out: &mut Vec<Ineq>, segment: bool) -> (bool, bool) {
        let (sx, sy) = (self.max(0).abs(), self.max(1).abs());
        let scale = (sx + sy).max(f64::MIN_POSITIVE);
        if segment {
            return self.keep_on_segment(ineqs, out);
        }
        let degenerate = self.poly.len() < 3 || area(&self.poly) <= 1e-14 * sx.max(1e-300) * sy.max(1e-300);
        if degenerate {
            out.extend_from_slice(ineqs);
            return (true, true);
        }
        let n = self.poly.len();
        let mut needed = vec![false; ineqs.len()];
        let mut edges = (false, false);
        for i in 0..n {
            let (p, l) = self.poly[i];
            let q = self.poly[(i + 1) % n].0;
            let len = (q[0] - p[0]).abs() + (q[1] - p[1]).abs();
            if len > 1e-10 * scale {
                match l {
                    l if (l as usize) < ineqs.len() => needed[l as usize] = true,
                    l if l == BOX + 1 => edges.0 = true,
                    l if l == BOX + 2 => edges.1 = true,
                    _ => {}
                }
            }
        }
        for (i, q) in ineqs.iter().enumerate() {
            if !q.is_linear() {
                needed[i] = self.poly.iter().any(|v| {
                    let [x, y] = v.0;
                    let val = q.cx * x + q.cy * y + q.gx * x.max(0.0).sqrt() + q.gy * y.max(0.0).sqrt() - q.h;
                    let tol = 1e-9
                        * (q.cx.abs() * sx + q.cy.abs() * sy + (q.gx.abs() + q.gy.abs()) * scale.sqrt() + q.h.abs());
                    val > -tol
                });
            }
            if needed[i] {
                out.push(*q);
            }
        }
        edges
    }

    /// Pruning where one coordinate is fixed: the polygon is a segment on a line `x = b_0`
    /// (or `y = b_N`), the convex hull of its end vertices, and it is cut out by the rows
    /// that hold with equality at an end. A row that holds with margin at both ends holds on
    /// the whole segment and is dropped (the velocity rows at the end intervals, whose
    /// right-hand sides would otherwise be 1e7 times their coefficients after scaling, and
    /// spoil the solver's starting point).
    fn keep_on_segment(&self, ineqs: &[Ineq], out: &mut Vec<Ineq>) -> (bool, bool) {
        let (sx, sy) = (self.max(0).abs(), self.max(1).abs());
        let scale = (sx + sy).max(f64::MIN_POSITIVE);
        for q in ineqs {
            let binds = self.poly.iter().any(|v| {
                let [x, y] = v.0;
                let val = q.cx * x + q.cy * y + q.gx * x.max(0.0).sqrt() + q.gy * y.max(0.0).sqrt() - q.h;
                let tol =
                    1e-9 * (q.cx.abs() * sx + q.cy.abs() * sy + (q.gx.abs() + q.gy.abs()) * scale.sqrt() + q.h.abs());
                val > -tol
            });
            if binds {
                out.push(*q);
            }
        }
        (true, true) // the box of the free coordinate may cut the segment: keep it
    }
}

/// Bounds, prunes and checks the intervals (module docs). `cap[k]` bounds both `b_k` and
/// `b_{k+1}` (the `b`-only rows' `b_cap`); `big` replaces an infinite bound while clipping.
pub(crate) fn prepare(iv: &Intervals, cap: &[f64], b0: f64, bn: f64) -> Result<Prepared, PrepareError> {
    let n = cap.len();
    let finite_max = cap.iter().copied().filter(|c| c.is_finite()).fold(b0.max(bn).max(1.0), f64::max);
    let big = 1e9 * finite_max;
    let mut cl = Clipper { poly: Vec::with_capacity(16), tmp: Vec::with_capacity(16) };
    // forward: upper bound of the b reachable from b_0
    let mut fwd = vec![0.0; n + 1];
    fwd[0] = b0;
    for k in 0..n {
        let c = cap[k].min(big);
        let x = if k == 0 { [b0, b0] } else { [0.0, fwd[k].min(c)] };
        let y = if k + 1 == n { [bn, bn] } else { [0.0, c] };
        cl.run(iv.interval(k), x, y).map_err(|src| PrepareError::Empty { interval: k, src })?;
        fwd[k + 1] = cl.max(1);
    }
    // backward: upper bound of the b that can still reach b_N; the last polygon is final
    let mut upper = vec![0.0; n + 1];
    upper[n] = bn;
    let mut kept = Intervals { ineqs: Vec::with_capacity(iv.ineqs.len() / 3), offsets: vec![0; n + 1] };
    let mut pieces: Vec<Vec<Ineq>> = vec![Vec::new(); n];
    let mut box_needed = vec![false; n + 1];
    for k in (0..n).rev() {
        let c = cap[k].min(big);
        let x = if k == 0 { [b0, b0] } else { [0.0, fwd[k].min(c)] };
        let y = if k + 1 == n { [bn, bn] } else { [0.0, upper[k + 1].min(c)] };
        cl.run(iv.interval(k), x, y).map_err(|src| PrepareError::Empty { interval: k, src })?;
        upper[k] = if k == 0 { b0 } else { cl.max(0) };
        if k > 0 && upper[k] >= 0.5 * big {
            return Err(PrepareError::Unbounded { node: k });
        }
        let (x_edge, y_edge) = cl.keep(iv.interval(k), &mut pieces[k], k == 0 || k + 1 == n);
        box_needed[k] |= x_edge;
        box_needed[k + 1] |= y_edge;
    }
    for (k, p) in pieces.into_iter().enumerate() {
        kept.ineqs.extend_from_slice(&p);
        kept.offsets[k + 1] = kept.ineqs.len();
    }
    Ok(Prepared { upper, box_needed, kept })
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

struct Entries {
    rows: usize,
    trip: Vec<(usize, usize, f64)>,
    rhs: Vec<f64>,
}

impl Entries {
    fn push_row(&mut self, cols: &[(usize, f64)], rhs: f64) {
        for &(c, v) in cols {
            if v != 0.0 {
                self.trip.push((self.rows, c, v));
            }
        }
        self.rhs.push(rhs);
        self.rows += 1;
    }

    /// Column-compressed from entries pushed in row order (counting sort: O(nnz), and the
    /// row indices of every column come out ascending).
    fn csc(&self, ncols: usize) -> CscMatrix<f64> {
        let mut colptr = vec![0usize; ncols + 1];
        for &(_, c, _) in &self.trip {
            colptr[c + 1] += 1;
        }
        for c in 0..ncols {
            colptr[c + 1] += colptr[c];
        }
        let mut next = colptr.clone();
        let mut rowval = vec![0usize; self.trip.len()];
        let mut nzval = vec![0.0; self.trip.len()];
        for &(r, c, v) in &self.trip {
            rowval[next[c]] = r;
            nzval[next[c]] = v;
            next[c] += 1;
        }
        CscMatrix::new(self.rows, ncols, colptr, rowval, nzval)
    }
}

/// Clarabel settings of a convex solve.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ClarabelOptions {
    pub max_iter: u32,
    pub tolerance: f64,
}

/// Builds and solves the stage's conic program on the prepared data (module docs).
pub(crate) fn solve(prep: &Prepared, ds: &[f64], stage: &Stage, opt: ClarabelOptions) -> Result<ConvexResult, String> {
    let n = ds.len();
    let u = &prep.upper;
    let (b0, bn) = (u[0], u[n]);
    let top = (stage.quadratic.is_none() && stage.t_max.is_none()).then(|| tightened_upper(prep)).flatten();
    if let Some(mut b) = top.filter(|b| is_feasible(prep, b)) {
        // `T` decreases in every `b_k` and every feasible `b` is `≤ b`: `b` is the optimum,
        // up to rounding, which the polish removes at a cost `(1 − λ)/2` in `T`
        if polish(prep, ds, None, &mut b).is_some_and(|l| 1.0 - l <= UPPER_POLISH_MAX) {
            return Ok(ConvexResult { b, status: SolveStatus::Solved, iterations: 0 });
        }
    }
    // per-node scale σ_k = U_k (b_k = σ_k β_k, β ∈ [0, 1]), floored for nodes forced to rest
    let umax = u.iter().copied().fold(0.0, f64::max);
    let sigma: Vec<f64> =
        (0..=n).map(|k| if k == 0 || k == n { u[k] } else { u[k].max(1e-12 * umax).max(f64::MIN_POSITIVE) }).collect();
    let root: Vec<f64> = sigma.iter().map(|s| s.sqrt()).collect();
    let nv = 3 * n - 2;
    let beta = |k: usize| k - 1;
    let gam = |k: usize| n - 1 + k - 1;
    let eta = |k: usize| 2 * (n - 1) + k;
    let free = |k: usize| k > 0 && k < n;
    let rho: Vec<f64> = (0..n).map(|k| root[k] + root[k + 1]).collect();
    let tn: f64 = (0..n).map(|k| 2.0 * ds[k] / rho[k]).sum();
    let mut e = Entries { rows: 0, trip: Vec::with_capacity(8 * prep.kept.ineqs.len() + 12 * n), rhs: Vec::new() };
    let mut cols: Vec<(usize, f64)> = Vec::with_capacity(4);
    // kept inequalities, each scaled to unit largest coefficient
    for k in 0..n {
        for q in prep.kept.interval(k) {
            cols.clear();
            let mut h = q.h;
            for (node, cb, cg) in [(k, q.cx, q.gx), (k + 1, q.cy, q.gy)] {
                if free(node) {
                    cols.push((beta(node), cb * sigma[node]));
                    cols.push((gam(node), cg * root[node]));
                } else {
                    h -= cb * sigma[node] + cg * root[node];
                }
            }
            let scale = cols.iter().fold(0.0f64, |m, c| m.max(c.1.abs()));
            if scale == 0.0 {
                continue; // constant row: checked by prepare's clipping
            }
            cols.iter_mut().for_each(|c| c.1 /= scale);
            e.push_row(&cols, h / scale);
        }
    }
    for k in (1..n).filter(|&k| prep.box_needed[k]) {
        e.push_row(&[(beta(k), 1.0)], u[k] / sigma[k]);
    }
    if let Some(t_max) = stage.t_max {
        // the budget imposed with a relative margin of `T_BUDGET_MARGIN`, room for `polish`
        let row: Vec<(usize, f64)> = (0..n).map(|k| (eta(k), 2.0 * ds[k] / rho[k] / tn)).collect();
        e.push_row(&row, t_max * (1.0 - T_BUDGET_MARGIN) / tn);
    }
    let nonneg = e.rows;
    for k in 1..n {
        e.push_row(&[(beta(k), -1.0)], 1.0);
        e.push_row(&[(gam(k), -2.0)], 0.0);
        e.push_row(&[(beta(k), -1.0)], -1.0);
    }
    for (k, &rho_k) in rho.iter().enumerate() {
        let mut w: Vec<(usize, f64)> = Vec::with_capacity(3);
        let mut w0 = 0.0;
        for node in [k, k + 1] {
            if free(node) {
                w.push((gam(node), root[node] / rho_k));
            } else {
                w0 += root[node] / rho_k;
            }
        }
        let mut r1 = vec![(eta(k), -1.0)];
        r1.extend(w.iter().map(|&(c, v)| (c, -v)));
        e.push_row(&r1, w0);
        let mut r2 = vec![(eta(k), -1.0)];
        r2.extend(w.iter().copied());
        e.push_row(&r2, -w0);
        e.push_row(&[], 2.0);
    }
    let a = e.csc(nv);
    let mut cones = vec![SupportedConeT::NonnegativeConeT(nonneg)];
    for _ in 0..2 * n - 1 {
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    let mut qv = vec![0.0; nv];
    let p = match &stage.quadratic {
        None => {
            for k in 0..n {
                qv[eta(k)] = 2.0 * ds[k] / rho[k] / tn;
            }
            CscMatrix::zeros((nv, nv))
        }
        Some(quad) => quadratic_csc(quad, n, &sigma, &mut qv),
    };
    let to_b = |x: &[f64]| {
        let mut b = vec![0.0; n + 1];
        b[0] = b0;
        b[n] = bn;
        for k in 1..n {
            b[k] = (x[beta(k)] * sigma[k]).max(0.0);
        }
        b
    };
    let mut spent = 0;
    if stage.quadratic.is_none() {
        // the time objective scaled to O(1) per interval (sum ≈ N), so that the optimum's
        // duals are O(1) like Clarabel's starting point: fewer opening iterations; kept only
        // when the answer needs (almost) no polish, else solved again normalised to 1
        let scaled: Vec<f64> = qv.iter().map(|v| v * n as f64).collect();
        let (sol, it) = clarabel_run(&p, &scaled, &a, &e.rhs, &cones, opt)?;
        spent = it;
        if SolveStatus::from(sol.status) == SolveStatus::Solved {
            let mut b = to_b(&sol.x);
            let lambda = polish(prep, ds, stage.t_max, &mut b);
            if lambda.is_some_and(|l| 1.0 - l <= SCALED_POLISH_MAX) {
                return Ok(ConvexResult { b, status: sol.status.into(), iterations: it });
            }
        }
    }
    let (sol, it) = clarabel_run(&p, &qv, &a, &e.rhs, &cones, opt)?;
    let mut b = to_b(&sol.x);
    polish(prep, ds, stage.t_max, &mut b);
    Ok(ConvexResult { b, status: sol.status.into(), iterations: spent + it })
}

/// Largest `1 − λ` of [`polish`] with which the answer of the N-scaled objective is kept:
/// `T` rises by `(1 − λ)/2`, at most 1.5e-7 relative (measured on the limits fixture:
/// `1 − λ` = 1e-7 at N = 10³, 1.9e-7 at N = 10⁴; the degenerate thesis 2-axis example
/// without damping: 3.4e-6, so it is solved again normalised).
const SCALED_POLISH_MAX: f64 = 3e-7;

/// Clarabel first without iterative refinement of the KKT solves (~35 % of the time per
/// iteration on this well-scaled problem, and the same iterates); where that does not end
/// `Solved`, again with Clarabel's default refinement. Returns the solution and the
/// iterations of both.
fn clarabel_run(
    p: &CscMatrix<f64>,
    q: &[f64],
    a: &CscMatrix<f64>,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    opt: ClarabelOptions,
) -> Result<(clarabel::solver::DefaultSolution<f64>, u32), String> {
    let mut solver = clarabel_solve(p, q, a, b, cones, opt, false)?;
    let mut it = solver.solution.iterations;
    if SolveStatus::from(solver.solution.status) != SolveStatus::Solved {
        solver = clarabel_solve(p, q, a, b, cones, opt, true)?;
        it += solver.solution.iterations;
    }
    Ok((solver.solution, it))
}

/// Largest `1 − λ` of [`polish`] with which the bound of [`tightened_upper`] is returned as
/// the optimum (`T` within 1e-9 relative of the bound's).
const UPPER_POLISH_MAX: f64 = 2e-9;

/// `U` tightened by one forward and one backward pass over the linear kept inequalities
/// that bound `b_{k+1}` from above given an upper bound of `b_k` (`cy > 0`, `cx ≤ 0`, e.g.
/// `b_{k+1} − b_k ≤ 2Δs·a_max`) and vice versa: still an upper bound of every feasible `b`,
/// without the clipping tolerance of [`prepare`] (`1e-12` of a box that may be `1e9` wide).
/// `None` where a bound turns negative (then the solver reports the problem).
fn tightened_upper(prep: &Prepared) -> Option<Vec<f64>> {
    let mut b = prep.upper.clone();
    let n = b.len() - 1;
    for k in 0..n - 1 {
        for q in prep.kept.interval(k).iter().filter(|q| q.is_linear() && q.cy > 0.0 && q.cx <= 0.0) {
            b[k + 1] = b[k + 1].min((q.h - q.cx * b[k]) / q.cy);
        }
    }
    for k in (1..n).rev() {
        for q in prep.kept.interval(k).iter().filter(|q| q.is_linear() && q.cx > 0.0 && q.cy <= 0.0) {
            b[k] = b[k].min((q.h - q.cy * b[k + 1]) / q.cx);
        }
    }
    b.iter().all(|&x| x >= 0.0).then_some(b)
}

/// Whether `b` satisfies every kept inequality up to rounding (`1e-12` of the row's largest
/// term; [`polish`] then makes it exact). For `b` an upper bound of every feasible `b`
/// ([`tightened_upper`]) it is then the minimum-time optimum: the bang-bang profile of
/// problems with only `b`- and `a`-rows active, where the interior-point method is slow and
/// inexact (every box and row active, degenerate duals).
fn is_feasible(prep: &Prepared, b: &[f64]) -> bool {
    (0..b.len() - 1).all(|k| {
        let (x, y) = (b[k], b[k + 1]);
        prep.kept.interval(k).iter().all(|q| {
            let (rx, ry) = (x.sqrt(), y.sqrt());
            let r = q.cx * x + q.cy * y + q.gx * rx + q.gy * ry;
            let mag = (q.cx * x).abs() + (q.cy * y).abs() + (q.gx * rx).abs() + (q.gy * ry).abs() + q.h.abs();
            r - q.h <= 1e-12 * mag
        })
    })
}

/// Relative margin by which a stage's time budget `T ≤ t_max` is tightened, so that
/// [`polish`] may raise `T` (by `(1 − λ)/2`, ~1e-7 at N = 10⁴) without breaking it.
const T_BUDGET_MARGIN: f64 = 1e-6;

/// Makes the interior-point answer satisfy every kept inequality and box exactly (up to
/// rounding) where that is possible by scaling the free `b_k` down by one factor `λ ≤ 1`.
///
/// Why: Clarabel's residuals are small in the scaled rows (unit largest coefficient), but an
/// acceleration row's coefficients are `~1/(2Δs)` and its right-hand side `O(1)`, so after
/// scaling the bound is `~2Δs` and an absolute residual `ε` breaks the row by `ε·N/2` of
/// its bound: 2e-7 at N = 10⁴ — a cap that grows with `N`, not a solver error.
///
/// Why scaling works: with `a` linear and homogeneous in `b`, each inequality's left side
/// `r(b) = cx·b_k + cy·b_{k+1} + gx·√b_k + gy·√b_{k+1}` (`gx, gy ≤ 0`, the convex sides)
/// satisfies `r(λb) ≤ λ·r(b)` for `λ ∈ [0, 1]`, so `λ = min h/r(b)` over the broken
/// inequalities makes all of them hold whenever each broken one has `h > 0` (it holds with
/// margin at rest: acceleration and velocity limits, torques with gravity inside the
/// bounds). The cost is a relative increase of `T` by `≈ (1 − λ)/2` (1e-7 at N = 10⁴).
/// Where some broken inequality has `h ≤ 0`, nothing is changed and the check of the exact
/// rows (`solve.rs`) decides. The end values `b_0`, `b_N` are constants and stay.
///
/// With a time budget `t_max` (smoothing), `T` grows by the factor `1/√λ`: the budget is
/// imposed with a relative margin [`T_BUDGET_MARGIN`], and the polish is skipped where it
/// would break the budget itself.
///
/// Returns the factor `λ` applied (1: nothing was broken), or `None` where scaling could
/// not apply (a broken row with `h ≤ 0`, or the budget) and `b` is unchanged.
fn polish(prep: &Prepared, ds: &[f64], t_max: Option<f64>, b: &mut [f64]) -> Option<f64> {
    let n = b.len() - 1;
    let mut lambda = 1.0f64;
    for k in 0..n {
        for q in prep.kept.interval(k) {
            let (x, y) = (if k == 0 { 0.0 } else { b[k] }, if k + 1 == n { 0.0 } else { b[k + 1] });
            let r = q.cx * x + q.cy * y + q.gx * x.sqrt() + q.gy * y.sqrt();
            if r > q.h {
                if q.h <= 0.0 {
                    return None;
                }
                lambda = lambda.min(q.h / r);
            }
        }
    }
    for k in (1..n).filter(|&k| prep.box_needed[k]) {
        if b[k] > prep.upper[k] {
            lambda = lambda.min(prep.upper[k] / b[k]);
        }
    }
    if lambda < 1.0 {
        // one ulp more, so that rounding of the products cannot leave a row broken
        let lambda = lambda * (1.0 - 4.0 * f64::EPSILON);
        if let Some(t_max) = t_max {
            let t: f64 = (0..n).map(|k| 2.0 * ds[k] / (b[k].sqrt() + b[k + 1].sqrt())).sum();
            if t / lambda.sqrt() > t_max {
                return None;
            }
        }
        b[1..n].iter_mut().for_each(|x| *x *= lambda);
    }
    Some(lambda)
}

/// One Clarabel solve with the stage's tolerances; `refine`: iterative refinement of the
/// KKT solves (Clarabel's default) or none.
fn clarabel_solve(
    p: &CscMatrix<f64>,
    q: &[f64],
    a: &CscMatrix<f64>,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    opt: ClarabelOptions,
    refine: bool,
) -> Result<DefaultSolver<f64>, String> {
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(opt.max_iter)
        .tol_gap_abs(opt.tolerance)
        .tol_gap_rel(opt.tolerance)
        .tol_feas(opt.tolerance)
        .iterative_refinement_enable(refine)
        .build()
        .map_err(|e| e.to_string())?;
    let mut solver = DefaultSolver::new(p, q, a, b, cones, settings).map_err(|e| e.to_string())?;
    solver.solve();
    Ok(solver)
}

/// `P` (upper triangle, CSC) and `q` of `Σ w (l·b + l0)²` in the scaled variables `β`:
/// `½ βᵀPβ + qᵀβ` with `P = 2 Σ w l̂ l̂ᵀ`, `q = 2 Σ w l0 l̂` (`l̂` = `l` times `σ`, end nodes
/// folded into `l0`).
fn quadratic_csc(quad: &Quadratic, n: usize, sigma: &[f64], q: &mut [f64]) -> CscMatrix<f64> {
    const BAND: usize = 4;
    let nb = n - 1;
    let mut band = vec![[0.0f64; BAND]; nb]; // band[i][o] = P[i][i+o]
    let mut idx: Vec<(usize, f64)> = Vec::with_capacity(4);
    for &(first, l, l0, w) in &quad.terms {
        idx.clear();
        let mut c0 = l0;
        for (o, &v) in l.iter().enumerate() {
            let node = first + o;
            if v == 0.0 || node > n {
                continue;
            }
            if node == 0 || node == n {
                c0 += v * sigma[node];
            } else {
                idx.push((node - 1, v * sigma[node]));
            }
        }
        for &(i, vi) in &idx {
            q[i] += 2.0 * w * c0 * vi;
            for &(j, vj) in &idx {
                if j >= i && j - i < BAND {
                    band[i][j - i] += 2.0 * w * vi * vj;
                }
            }
        }
    }
    // column j holds rows j-3..=j
    let mut colptr = vec![0usize; 3 * n - 1];
    let (mut rowval, mut nzval) = (Vec::with_capacity(nb * BAND), Vec::with_capacity(nb * BAND));
    for j in 0..nb {
        for i in j.saturating_sub(BAND - 1)..=j {
            let v = band[i][j - i];
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr[j + 1] = rowval.len();
    }
    for j in nb..(3 * n - 2) {
        colptr[j + 1] = rowval.len();
    }
    CscMatrix::new(3 * n - 2, 3 * n - 2, colptr, rowval, nzval)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lin(cx: f64, cy: f64, h: f64, src: u32) -> Ineq {
        Ineq { cx, cy, gx: 0.0, gy: 0.0, h, src }
    }

    #[test]
    fn redundant_half_planes_are_dropped_and_supporting_ones_kept() {
        // box [0,1]², x + y ≤ 1 (supports an edge), x + y ≤ 3 (redundant), y ≤ 2 (outside box)
        let ineqs = [lin(1.0, 1.0, 1.0, 0), lin(1.0, 1.0, 3.0, 2), lin(0.0, 1.0, 2.0, 4)];
        let mut cl = Clipper { poly: vec![], tmp: vec![] };
        cl.run(&ineqs, [0.0, 1.0], [0.0, 1.0]).unwrap();
        let mut out = vec![];
        cl.keep(&ineqs, &mut out, false);
        assert_eq!(out, vec![ineqs[0]]);
        assert!((area(&cl.poly) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn empty_polygon_names_the_emptying_inequality() {
        let ineqs = [lin(1.0, 0.0, 0.5, 0), lin(-1.0, 0.0, -0.7, 6)];
        let mut cl = Clipper { poly: vec![], tmp: vec![] };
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
        let prep = prepare(&iv, &rows.b_cap, 0.0, 0.0).unwrap();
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
        let mut cl = Clipper { poly: vec![], tmp: vec![] };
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
        let prep = prepare(&iv, &vec![0.9; n], 0.0, 0.0).unwrap();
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
        let mut cl = Clipper { poly: vec![], tmp: vec![] };
        cl.run(&[tight, loose], [0.0, 1.0], [0.0, 1.0]).unwrap();
        let mut out = vec![];
        cl.keep(&[tight, loose], &mut out, false);
        assert_eq!(out, vec![tight]);
    }
}

//! Polygon clipping, the upper bounds `U_k` and the pruning of redundant inequalities
//! (module docs of [`super`]).

use super::{Ineq, Intervals, PrepareError, Prepared};

pub(super) type Vertex = ([f64; 2], u32);
pub(super) const BOX: u32 = u32::MAX - 4;

/// Sutherland–Hodgman clip of a convex polygon by `a x + b y ≤ h`; every vertex carries the
/// label of the edge leaving it, the new edge along the clip line gets `label`.
pub(super) fn clip(poly: &[Vertex], out: &mut Vec<Vertex>, a: f64, b: f64, h: f64, tol: f64, label: u32) {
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

pub(super) fn area(poly: &[Vertex]) -> f64 {
    let n = poly.len();
    let mut a = 0.0;
    for i in 0..n {
        let (p, q) = (poly[i].0, poly[(i + 1) % n].0);
        a += p[0] * q[1] - q[0] * p[1];
    }
    0.5 * a.abs()
}

#[derive(Default)]
pub(crate) struct Clipper {
    pub(super) poly: Vec<Vertex>,
    pub(super) tmp: Vec<Vertex>,
    /// `max |x|`, `max |y|` of the box: the scale of the clipping tolerance.
    scale: [f64; 2],
}

impl Clipper {
    /// Clips the box `[x0, x1] × [y0, y1]` by the linear inequalities of `ineqs`; `Err(src)`
    /// when the polygon becomes empty.
    pub(crate) fn run(&mut self, ineqs: &[Ineq], x: [f64; 2], y: [f64; 2]) -> Result<(), Option<u32>> {
        if x[0] > x[1] || y[0] > y[1] {
            return Err(None);
        }
        self.scale = [x[1].abs().max(x[0].abs()), y[1].abs().max(y[0].abs())];
        self.poly.clear();
        self.poly.extend_from_slice(&[
            ([x[0], y[0]], BOX),
            ([x[1], y[0]], BOX + 1),
            ([x[1], y[1]], BOX + 2),
            ([x[0], y[1]], BOX + 3),
        ]);
        for (i, q) in ineqs.iter().enumerate() {
            if !self.add(q, i) {
                return Err(Some(q.src));
            }
        }
        Ok(())
    }

    /// Clips the polygon by the linear inequality `q` (edge label `i`); false when it becomes
    /// empty. An inequality with `√b` terms is skipped.
    pub(crate) fn add(&mut self, q: &Ineq, i: usize) -> bool {
        if !q.is_linear() {
            return true;
        }
        let [sx, sy] = self.scale;
        let tol = 1e-12 * (q.cx.abs() * sx + q.cy.abs() * sy + q.h.abs());
        clip(&self.poly, &mut self.tmp, q.cx, q.cy, q.h, tol, i as u32);
        std::mem::swap(&mut self.poly, &mut self.tmp);
        !self.poly.is_empty()
    }

    /// The polygon's vertices.
    pub(crate) fn vertices(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.poly.iter().map(|v| v.0)
    }

    pub(crate) fn max(&self, axis: usize) -> f64 {
        self.poly.iter().map(|v| v.0[axis]).fold(f64::NEG_INFINITY, f64::max)
    }

    /// Writes the inequalities that must stay (see the module docs); returns whether the
    /// box's upper edges `x ≤ x1`, `y ≤ y1` support the polygon (then they must be imposed).
    /// `segment`: one coordinate is fixed (an end interval, `b_0` or `b_N` given), so the
    /// polygon is a segment (or a point) and [`Self::keep_on_segment`] applies.
    pub(crate) fn keep(&self, ineqs: &[Ineq], out: &mut Vec<Ineq>, segment: bool) -> (bool, bool) {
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
    pub(super) fn keep_on_segment(&self, ineqs: &[Ineq], out: &mut Vec<Ineq>) -> (bool, bool) {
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

/// Bounds, prunes and checks the intervals (module docs). `cap[k]` bounds `b_k` (the
/// `b`-only limits with the chord caps, [`GridRows::caps`](crate::rows::GridRows::caps),
/// length N + 1);
/// `big` replaces an infinite bound while clipping.
pub(crate) fn prepare(iv: &Intervals, cap: &[f64], b0: f64, bn: f64) -> Result<Prepared, PrepareError> {
    let n = cap.len() - 1;
    let finite_max = cap.iter().copied().filter(|c| c.is_finite()).fold(b0.max(bn).max(1.0), f64::max);
    let big = 1e9 * finite_max;
    let mut cl = Clipper { poly: Vec::with_capacity(16), tmp: Vec::with_capacity(16), ..Default::default() };
    // forward: upper bound of the b reachable from b_0
    let mut fwd = vec![0.0; n + 1];
    fwd[0] = b0;
    for k in 0..n {
        let (cx, cy) = (cap[k].min(big), cap[k + 1].min(big));
        let x = if k == 0 { [b0, b0] } else { [0.0, fwd[k].min(cx)] };
        let y = if k + 1 == n { [bn, bn] } else { [0.0, cy] };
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
        let (cx, cy) = (cap[k].min(big), cap[k + 1].min(big));
        let x = if k == 0 { [b0, b0] } else { [0.0, fwd[k].min(cx)] };
        let y = if k + 1 == n { [bn, bn] } else { [0.0, upper[k + 1].min(cy)] };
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

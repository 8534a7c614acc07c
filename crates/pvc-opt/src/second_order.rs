//! The second-order discretisation ([`Discretisation::SecondOrder`](crate::solve::Discretisation)):
//! `s̈` linear across each interval, so `T` converges like `Δs²` instead of `Δs`.
//!
//! With constant `s̈ = a_k` on an interval, a row that must hold at both ends keeps `a_k`
//! below the smaller of its two limits, and `T` is first order in the grid size. Here, with
//! `t = (s − s_k)/Δs_k ∈ [0, 1]` and `δ_k` the change of `s̈` across interval `k` (a jump is
//! allowed at the nodes),
//!
//! ```text
//! a(t) = a_k + (t − ½) δ_k,   a_k = (b_{k+1} − b_k)/(2Δs_k),
//! b(t) = (1 − t) b_k + t b_{k+1} + Δs_k (t² − t) δ_k      (db/ds = 2a)
//! ```
//!
//! Every row with an `a` term is imposed at `t = 0, ½, 1` with the interval's own `a(t)`,
//! `b(t)`, tightened by `μ·|δ_k|`: the row's second derivative in `t` is `2(m' + c Δs) δ_k`
//! plus terms of order `Δs²` (those the first-order scheme leaves to the dense check too), so
//! between samples `½` apart it leaves its chord by at most `μ|δ|`, `μ = (|m'| + Δs max|c|)/16`
//! (`m'` the change of `m` per unit `t`, from the samples). The `b`-only rows (velocity limits,
//! the tool speed) are held at [`CHORD_SAMPLES`] points of the quadratic `b`, as exact as the
//! sampling. That is a polytope in `(b_k, b_{k+1}, δ_k)` per interval ([`Cut`]s).
//!
//! The time is taken as `Σ 2Δs_k/(√b_k + √b_{k+1})` for the solve (exact for linear `b`, and
//! second-order accurate for the quadratic), so `δ_k` enters only the constraints: the stage's
//! feasible set in `(b_k, b_{k+1})` is the polytope's projection, a convex polygon. It is
//! computed by eliminating `δ_k` (Fourier–Motzkin: every upper bound on `δ_k` against every
//! lower one) and keeping the half-planes that support an edge ([`Plane`]s). Both backends
//! take these polygons in place of the node rows' half-planes, unchanged otherwise, so the
//! sweep's certificate and the located errors carry over. After the solve, `δ_k` is the
//! admissible value nearest 0 ([`Polytopes::delta`]).
//!
//! Rows with a velocity-linear term (`d·√b`) are not supported here: `√b(t)` is not linear
//! in `δ_k`.
//!
//! Units: `b` in 1/s², `a` and `δ` in 1/s², `s` dimensionless.

use pvc_core::path::PathEval;

use crate::rows::{bmax_of, Constraint, GridRows, Row, RowLabel, RowSampler, CHORD_SAMPLES};
use crate::socp::{Clipper, Ineq};

/// Where a cut or plane came from: the row `label`'s `upper` or lower side at `s`, `node`
/// the grid node nearest the sample (what error messages name).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneSrc {
    pub node: usize,
    pub s: f64,
    pub label: RowLabel,
    pub upper: bool,
}

/// `x·b_k + y·b_{k+1} + d·δ_k ≤ h`: one side of one row at one sample of an interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cut {
    pub x: f64,
    pub y: f64,
    pub d: f64,
    pub h: f64,
    pub src: PlaneSrc,
}

/// `ax·b_k + ay·b_{k+1} ≤ r`: one edge of an interval's feasible polygon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub ax: f64,
    pub ay: f64,
    pub r: f64,
    pub src: PlaneSrc,
}

/// The polytopes of every interval and their projections, flat: interval `k` owns
/// `cuts[cut_offsets[k]..cut_offsets[k + 1]]` and likewise for the planes.
#[derive(Clone, Debug, Default)]
pub struct Polytopes {
    /// `Δs_k` of every interval.
    pub ds: Vec<f64>,
    pub cuts: Vec<Cut>,
    pub cut_offsets: Vec<usize>,
    pub planes: Vec<Plane>,
    pub plane_offsets: Vec<usize>,
}

/// Where nothing bounds `b` at a node, the polygon is pruned inside `b ≤ PRUNE_BOX` (1/s²;
/// `ṡ ≤ 10⁶` 1/s): a half-plane that only matters beyond it is dropped.
pub const PRUNE_BOX: f64 = 1e12;

/// The samples (fractions of an interval) at which rows with an `a` term are imposed.
pub const SAMPLES: [f64; 3] = [0.0, 0.5, 1.0];

impl Polytopes {
    /// The cuts of interval `k`.
    pub fn cuts(&self, k: usize) -> &[Cut] {
        &self.cuts[self.cut_offsets[k]..self.cut_offsets[k + 1]]
    }

    /// The feasible polygon's half-planes of interval `k`.
    pub fn planes(&self, k: usize) -> &[Plane] {
        &self.planes[self.plane_offsets[k]..self.plane_offsets[k + 1]]
    }

    /// Most planes any interval has.
    pub fn max_planes(&self) -> usize {
        self.plane_offsets.windows(2).map(|w| w[1] - w[0]).max().unwrap_or(0)
    }

    /// `δ_k` for `(b_k, b_{k+1}) = (x, y)`: the admissible value nearest 0 (the midpoint of
    /// the bounds where rounding leaves them crossed), below the largest with which `b` stays
    /// positive between the nodes, `Δs δ < (√x + √y)²` ([`crate::interval_time`]).
    pub fn delta(&self, k: usize, x: f64, y: f64) -> f64 {
        let (lo, hi) = delta_range(self.cuts(k), x, y);
        let ds = self.ds[k];
        let hi = hi.min((1.0 - 1e-9) * (x.max(0.0).sqrt() + y.max(0.0).sqrt()).powi(2) / ds);
        if lo <= hi {
            0.0_f64.clamp(lo, hi)
        } else {
            0.5 * (lo + hi)
        }
    }
}

/// The bounds `[lo, hi]` the cuts put on `δ` at `(x, y)`.
fn delta_range(cuts: &[Cut], x: f64, y: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for c in cuts.iter().filter(|c| c.d != 0.0) {
        let v = (c.h - c.x * x - c.y * y) / c.d;
        if c.d > 0.0 {
            hi = hi.min(v);
        } else {
            lo = lo.max(v);
        }
    }
    (lo, hi)
}

/// The rows of every constraint on the grid `s`, with the second-order polytopes of every
/// interval (module docs) in place of the chord cuts.
pub fn grid_rows(path: &dyn PathEval, constraints: &[&dyn Constraint], s: &[f64]) -> GridRows {
    let mut rows = GridRows::at_nodes(path, constraints, s);
    let mut sampler = RowSampler::new(path, constraints);
    let mut poly = Polytopes { cut_offsets: vec![0], plane_offsets: vec![0], ..Default::default() };
    let (mut mid, mut scratch, mut ineqs, mut kept) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut bounds, mut checked) = (Vec::new(), Vec::new());
    let mut clipper = Clipper::default();
    for k in 0..rows.intervals() {
        mid.clear();
        let (s0, ds) = (s[k], s[k + 1] - s[k]);
        sampler.rows_at(s0 + 0.5 * ds, &mut mid);
        let first = poly.cuts.len();
        let samples = [rows.node(k), &mid[..], rows.node(k + 1)];
        accel_cuts(&samples, k, s0, ds, &mut poly.cuts);
        velocity_cuts(&mut sampler, k, s0, ds, &mut scratch, &mut poly.cuts);
        poly.cut_offsets.push(poly.cuts.len());
        let box_ = [rows.cap(k), rows.cap(k + 1)].map(|c| if c.is_finite() { c } else { PRUNE_BOX });
        project(
            &poly.cuts[first..],
            box_,
            ds,
            (&mut ineqs, &mut kept, &mut bounds, &mut checked, &mut clipper),
            &mut poly.planes,
        );
        poly.plane_offsets.push(poly.planes.len());
        poly.ds.push(ds);
    }
    rows.second_order = Some(poly);
    rows
}

/// The cuts of the rows with an `a` term at the three samples of interval `k`, each finite
/// side twice (`±μ` for the margin `μ|δ|`).
fn accel_cuts(samples: &[&[Row]; 3], k: usize, s0: f64, ds: f64, out: &mut Vec<Cut>) {
    for (j, r0) in samples[0].iter().enumerate() {
        let rs = [r0, &samples[1][j], &samples[2][j]];
        if rs.iter().all(|r| r.m == 0.0) {
            continue;
        }
        let m_slope = 2.0 * (rs[1].m - rs[0].m).abs().max((rs[2].m - rs[1].m).abs());
        let c_max = rs.iter().map(|r| r.c.abs()).fold(0.0, f64::max);
        let mu = (m_slope + ds * c_max) / 16.0;
        for (i, (&t, r)) in SAMPLES.iter().zip(rs).enumerate() {
            let node = k + usize::from(i == 2);
            // m·a(t) + c·b(t) in (b_k, b_{k+1}, δ)
            let h = 0.5 / ds;
            let coef = [-r.m * h + r.c * (1.0 - t), r.m * h + r.c * t, r.m * (t - 0.5) + r.c * ds * (t * t - t)];
            let src = |upper| PlaneSrc { node, s: s0 + t * ds, label: r.label, upper };
            for (sgn, bound, upper) in [(1.0, r.hi, true), (-1.0, r.lo, false)] {
                if !bound.is_finite() {
                    continue;
                }
                let h = sgn * (bound - r.g);
                for margin in [mu, -mu] {
                    let d = sgn * coef[2] + margin;
                    out.push(Cut { x: sgn * coef[0], y: sgn * coef[1], d, h, src: src(upper) });
                }
            }
        }
    }
}

/// `b(t) ≤ bmax(t)` at the interior chord samples of interval `k`.
fn velocity_cuts(sampler: &mut RowSampler<'_>, k: usize, s0: f64, ds: f64, scratch: &mut Vec<Row>, out: &mut Vec<Cut>) {
    for i in 1..CHORD_SAMPLES - 1 {
        let t = i as f64 / (CHORD_SAMPLES - 1) as f64;
        scratch.clear();
        sampler.b_only_rows_at(s0 + t * ds, scratch);
        let (bmax, label) = bmax_of(scratch);
        let Some(label) = label else { continue };
        let node = k + usize::from(t > 0.5);
        let src = PlaneSrc { node, s: s0 + t * ds, label, upper: true };
        out.push(Cut { x: 1.0 - t, y: t, d: ds * (t * t - t), h: bmax, src });
    }
}

/// The half-planes of the projection of `cuts` onto `(b_k, b_{k+1})` that support an edge
/// of the polygon within `box_`. The planes without `δ` clip the box; then, while a vertex
/// of the polygon admits no `δ` (its tightest lower bound on `δ` above its tightest upper
/// one), the plane that this pair of cuts implies (Fourier–Motzkin) clips it off. When every
/// vertex admits a `δ`, so does the polygon (the projection is convex): it is exact, with a
/// handful of the `|P|·|N|` pairs.
fn project(
    cuts: &[Cut],
    box_: [f64; 2],
    ds: f64,
    (ineqs, kept, bounds, checked, clipper): Scratch<'_>,
    out: &mut Vec<Plane>,
) {
    ineqs.clear();
    kept.clear();
    // a δ coefficient below this (relative) is rounding: the cut is a plane as it stands
    let negligible = |c: &Cut| c.d.abs() <= 1e-12 * ds * (c.x.abs() + c.y.abs());
    let plane = |cx, cy, h, cut: usize| Ineq { cx, cy, gx: 0.0, gy: 0.0, h, src: cut as u32 };
    ineqs.extend(cuts.iter().enumerate().filter(|(_, c)| negligible(c)).map(|(i, c)| plane(c.x, c.y, c.h, i)));
    bounds.clear();
    for (i, c) in cuts.iter().enumerate().filter(|(_, c)| !negligible(c)) {
        bounds.push(DeltaBound { x: c.x / c.d, y: c.y / c.d, h: c.h / c.d, upper: c.d > 0.0, cut: i });
    }
    let mut feasible = clipper.run(ineqs, [0.0, box_[0]], [0.0, box_[1]]).is_ok();
    // vertices known to admit a δ: a vertex a clip keeps is copied bit for bit
    checked.clear();
    for _ in 0..MAX_PAIRS {
        if !feasible {
            break;
        }
        let Some(v) = clipper.vertices().find(|v| !checked.contains(v)) else { break };
        let Some((p, n)) = excluding_pair(bounds, v, ds) else {
            checked.push(v);
            continue;
        };
        let (p, n) = (&bounds[p], &bounds[n]);
        // h_n − x_n x − y_n y ≤ δ ≤ h_p − x_p x − y_p y
        ineqs.push(plane(p.x - n.x, p.y - n.y, p.h - n.h, p.cut));
        feasible = clipper.add(&ineqs[ineqs.len() - 1], ineqs.len() - 1);
        // its plane cuts it off by less than the clip's tolerance: it stays, as admitted
        if clipper.vertices().any(|w| w == v) {
            checked.push(v);
        }
    }
    if feasible {
        clipper.keep(ineqs, kept, false);
    } else {
        // empty: every plane found, so that the backend locates the conflict
        kept.extend_from_slice(ineqs);
    }
    out.extend(kept.iter().map(|q| Plane { ax: q.cx, ay: q.cy, r: q.h, src: cuts[q.src as usize].src }));
}

/// Buffers of [`project`], reused across intervals.
type Scratch<'a> =
    (&'a mut Vec<Ineq>, &'a mut Vec<Ineq>, &'a mut Vec<DeltaBound>, &'a mut Vec<[f64; 2]>, &'a mut Clipper);

/// Most pair planes one interval's projection adds (far above the 2–10 a polygon needs).
const MAX_PAIRS: usize = 256;

/// A cut solved for `δ`: `δ ≤ h − x·b_k − y·b_{k+1}` (`upper`) or `≥` it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DeltaBound {
    x: f64,
    y: f64,
    h: f64,
    upper: bool,
    cut: usize,
}

/// The pair `(upper bound, lower bound)` (indices into `bounds`) that leaves the vertex
/// `[x, y]` no `δ`, if any: its tightest upper bound below its tightest lower one.
fn excluding_pair(bounds: &[DeltaBound], [x, y]: [f64; 2], ds: f64) -> Option<(usize, usize)> {
    let (mut lo, mut hi) = ((f64::NEG_INFINITY, 0), (f64::INFINITY, 0));
    for (i, c) in bounds.iter().enumerate() {
        let v = c.h - c.x * x - c.y * y;
        if c.upper {
            if v < hi.0 {
                hi = (v, i);
            }
        } else if v > lo.0 {
            lo = (v, i);
        }
    }
    // relative to the bounds and to the scale of s̈ at this vertex, (x + y)/Δs
    let gap = (lo.0 - hi.0) / (1e-300 + lo.0.abs() + hi.0.abs() + (x.abs() + y.abs()) / ds);
    (gap > PAIR_TOL).then_some((hi.1, lo.1))
}

/// Relative crossing of a vertex's bounds on `δ` below which it counts as admitting one
/// (rounding of the clipped vertices).
const PAIR_TOL: f64 = 1e-12;

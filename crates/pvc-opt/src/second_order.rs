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
//! the tool speed) are held at [`CHORD_SAMPLES`](crate::rows::CHORD_SAMPLES) points of the quadratic `b`, as exact as the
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
//! A velocity-linear term `d·√b(t)` (damped and identified models) is not linear in
//! `(b_k, b_{k+1}, δ_k)`. It is replaced at each sample by its tangent at a reference profile
//! `b̄(t)` ([`Linearisation`]): `√b ≤ √b̄/2 + b/(2√b̄)`, exact at `b = b̄`, which turns the
//! row into one with `c + d/(2√b̄)` for `c` and `g + d√b̄/2` for `g`. The solve iterates,
//! each answer the next reference (`solve/on_grid.rs`); at its fixed point the rows
//! hold exactly at the samples. On the side where `d·√b` enters concavely the tangent is an
//! upper bound, so every iterate keeps that side; on the convex side it is not, and only the
//! fixed point (and the checks of the answer) holds it. At the fixed ends `b` is known and
//! `√b` is used as it is.
//!
//! Units: `b` in 1/s², `a` and `δ` in 1/s², `s` dimensionless.

use pvc_core::path::PathEval;

use crate::rows::{Constraint, GridRows, Row, RowLabel, RowSampler};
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
    /// Every interval's cuts as `[x, y, d, h]` (what `δ` is recovered from; the rows they
    /// came from are the planes' business).
    pub cuts: Vec<[f64; 4]>,
    pub cut_offsets: Vec<usize>,
    pub planes: Vec<Plane>,
    pub plane_offsets: Vec<usize>,
    /// Some row has a velocity-linear term, linearised ([`Linearisation`]): the polygons are
    /// one step of SCP.
    pub linearised: bool,
}

/// Where nothing bounds `b` at a node, the polygon is pruned inside `b ≤ PRUNE_BOX` (1/s²;
/// `ṡ ≤ 10⁶` 1/s): a half-plane that only matters beyond it is dropped.
pub const PRUNE_BOX: f64 = 1e12;

/// The samples (fractions of an interval) at which rows with an `a` term are imposed.
pub const SAMPLES: [f64; 3] = [0.0, 0.5, 1.0];

impl Polytopes {
    /// The cuts of interval `k`.
    pub fn cuts(&self, k: usize) -> &[[f64; 4]] {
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

    /// `δ_k` for `(b_k, b_{k+1}) = (x, y)`: the admissible value nearest 0, below the largest
    /// with which `b` stays positive between the nodes, `Δs δ < (√x + √y)²`
    /// ([`crate::interval_time`]). Where rounding leaves no admissible value (the bounds
    /// crossed: `δ` is a second difference of `b`, so `(x, y)` a rounding outside the polygon
    /// moves them by that times `1/Δs²`), the value that breaks the cuts least, relative to
    /// each cut's own size.
    /// `ds` is the interval's length `Δs_k`.
    pub fn delta(&self, k: usize, ds: f64, x: f64, y: f64) -> f64 {
        let cuts = self.cuts(k);
        let ((lo, il), (hi, ih)) = delta_range(cuts, x, y);
        let positive = (1.0 - 1e-9) * (x.max(0.0).sqrt() + y.max(0.0).sqrt()).powi(2) / ds;
        if lo <= hi.min(positive) {
            0.0_f64.clamp(lo, hi.min(positive))
        } else if hi <= positive {
            least_broken(cuts[il], cuts[ih], x, y).clamp(hi, lo)
        } else {
            lo.min(positive)
        }
    }
}

/// Where the lower bound of cut `n` lies above the upper bound of cut `p` at `(x, y)`: the `δ`
/// between them at which both are broken by the same amount relative to their own size (the
/// other cuts hold with room there: the crossing is a rounding).
fn least_broken(n: [f64; 4], p: [f64; 4], x: f64, y: f64) -> f64 {
    // cut c is broken by (cx x + cy y + d δ − h)/scale, increasing in δ for p, decreasing for n
    let line = |[cx, cy, d, h]: [f64; 4]| {
        let scale = (cx * x).abs() + (cy * y).abs() + h.abs() + f64::MIN_POSITIVE;
        (d / scale, (cx * x + cy * y - h) / scale)
    };
    let ((sp, op), (sn, on)) = (line(p), line(n));
    (on - op) / (sp - sn)
}

/// The bounds `[lo, hi]` the cuts put on `δ` at `(x, y)`, each with the cut that sets it.
fn delta_range(cuts: &[[f64; 4]], x: f64, y: f64) -> ((f64, usize), (f64, usize)) {
    let (mut lo, mut hi) = ((f64::NEG_INFINITY, 0), (f64::INFINITY, 0));
    for (i, &[cx, cy, d, h]) in cuts.iter().enumerate().filter(|(_, c)| c[2] != 0.0) {
        let v = (h - cx * x - cy * y) / d;
        if d > 0.0 {
            if v < hi.0 {
                hi = (v, i);
            }
        } else if v > lo.0 {
            lo = (v, i);
        }
    }
    (lo, hi)
}

/// The reference profile at which the velocity-linear terms are linearised (module docs):
/// `b` at the nodes (1/s², `b_0` and `b_N` the fixed boundary values) and, per interval,
/// `δ` (1/s²; empty: 0, the first-order profile's linear `b`).
#[derive(Clone, Copy, Debug)]
pub struct Linearisation<'a> {
    pub b: &'a [f64],
    pub delta: &'a [f64],
}

impl Linearisation<'_> {
    /// The tangent of `√b` at sample `t` of interval `k` (length `ds`) as `(slope, offset)`:
    /// `√b(t) ≈ slope·b(t) + offset`. At the fixed end nodes, `(0, √b)`. The point is floored
    /// at `1e-8` of the largest `b` (the slope `1/(2√b̄)` is infinite at rest).
    fn tangent(&self, k: usize, t: f64, ds: f64, floor: f64) -> (f64, f64) {
        let n = self.b.len() - 1;
        let node = match t {
            0.0 => Some(k),
            1.0 => Some(k + 1),
            _ => None,
        };
        if let Some(j) = node.filter(|&j| j == 0 || j == n) {
            return (0.0, self.b[j].max(0.0).sqrt());
        }
        let delta = self.delta.get(k).copied().unwrap_or(0.0);
        let bt = (1.0 - t) * self.b[k] + t * self.b[k + 1] + ds * (t * t - t) * delta;
        let root = bt.max(floor).sqrt();
        (0.5 / root, 0.5 * root)
    }

    fn floor(&self) -> f64 {
        let top = self.b.iter().copied().fold(0.0, f64::max);
        if top > 0.0 {
            1e-8 * top
        } else {
            1e-8
        }
    }
}

/// The rows of every constraint on the grid `s`, with the second-order polytopes of every
/// interval (module docs) in place of the chord cuts; the velocity-linear terms linearised
/// at `lin` (ignored where no row has one; where one has and `lin` is `None`, at `b̄ = 1`).
pub fn grid_rows(
    path: &dyn PathEval,
    constraints: &[&dyn Constraint],
    s: &[f64],
    lin: Option<&Linearisation<'_>>,
) -> GridRows {
    with_polytopes(GridRows::at_nodes(path, constraints, s), path, constraints, lin)
}

/// [`grid_rows`] from the rows at the nodes (`GridRows::at_nodes`).
pub(crate) fn with_polytopes(
    mut rows: GridRows,
    path: &dyn PathEval,
    constraints: &[&dyn Constraint],
    lin: Option<&Linearisation<'_>>,
) -> GridRows {
    let s = rows.s.clone();
    let ones = vec![1.0; s.len()];
    let lin = lin.copied().unwrap_or(Linearisation { b: &ones, delta: &[] });
    let floor = lin.floor();
    let mut sampler = RowSampler::new(path, constraints);
    let linearised = rows.rows.iter().any(|r| r.d != 0.0);
    let mut poly = Polytopes { cut_offsets: vec![0], plane_offsets: vec![0], linearised, ..Default::default() };
    let (mut mid, mut scratch, mut cuts) = (Vec::new(), Vec::new(), Vec::new());
    let mut projector = Projector::default();
    for k in 0..rows.intervals() {
        mid.clear();
        let (s0, ds) = (s[k], s[k + 1] - s[k]);
        sampler.rows_at(s0 + 0.5 * ds, &mut mid);
        let samples = [rows.node(k), &mid[..], rows.node(k + 1)];
        cuts.clear();
        let tangents = SAMPLES.map(|t| lin.tangent(k, t, ds, floor));
        accel_cuts(&samples, &tangents, k, s0, ds, &mut cuts);
        velocity_cuts(&mut sampler, k, s0, ds, &mut scratch, &mut cuts);
        if k == 0 {
            // every interval has about as many cuts as the first: one allocation, not a
            // doubling series of copies (81 cuts per interval on the 6-axis fixture)
            poly.cuts.reserve(cuts.len() * rows.intervals());
        }
        poly.cuts.extend(cuts.iter().map(|c| [c.x, c.y, c.d, c.h]));
        poly.cut_offsets.push(poly.cuts.len());
        let box_ = [rows.cap(k), rows.cap(k + 1)].map(|c| if c.is_finite() { c } else { PRUNE_BOX });
        projector.run(&cuts, box_, ds, &mut poly.planes);
        poly.plane_offsets.push(poly.planes.len());
    }
    rows.second_order = Some(poly);
    rows
}

/// The cuts of the rows with an `a` or a `√b` term at the three samples of interval `k`,
/// each finite side twice (`±μ` for the margin `μ|δ|`); `d·√b` by its tangent at each
/// sample (`(slope, offset)`, [`Linearisation`]).
fn accel_cuts(samples: &[&[Row]; 3], tangents: &[(f64, f64); 3], k: usize, s0: f64, ds: f64, out: &mut Vec<Cut>) {
    for (j, r0) in samples[0].iter().enumerate() {
        let raw = [r0, &samples[1][j], &samples[2][j]];
        if raw.iter().all(|r| r.is_b_only()) {
            continue;
        }
        let rs: [Row; 3] = std::array::from_fn(|i| linearised(raw[i], tangents[i]));
        let m_slope = 2.0 * (rs[1].m - rs[0].m).abs().max((rs[2].m - rs[1].m).abs());
        let c_max = rs.iter().map(|r| r.c.abs()).fold(0.0, f64::max);
        let mu = (m_slope + ds * c_max) / 16.0;
        for (i, (&t, r)) in SAMPLES.iter().zip(&rs).enumerate() {
            let node = k + usize::from(i == 2);
            // m·a(t) + c·b(t) in (b_k, b_{k+1}, δ)
            let half = 0.5 / ds;
            let coef = [-r.m * half + r.c * (1.0 - t), r.m * half + r.c * t, r.m * (t - 0.5) + r.c * ds * (t * t - t)];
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

/// The row `r` with `d·√b` replaced by its tangent `d·(slope·b + offset)`.
fn linearised(r: &Row, (slope, offset): (f64, f64)) -> Row {
    Row { c: r.c + r.d * slope, g: r.g + r.d * offset, d: 0.0, ..*r }
}

/// `b(t) ≤ bmax(t)` at the interior chord samples of interval `k`.
fn velocity_cuts(sampler: &mut RowSampler<'_>, k: usize, s0: f64, ds: f64, scratch: &mut Vec<Row>, out: &mut Vec<Cut>) {
    sampler.chord_samples(s0, ds, scratch, |t, bmax, label| {
        if let Some(label) = label {
            let src = PlaneSrc { node: k + usize::from(t > 0.5), s: s0 + t * ds, label, upper: true };
            out.push(Cut { x: 1.0 - t, y: t, d: ds * (t * t - t), h: bmax, src });
        }
    });
}

/// The projection of an interval's cuts onto `(b_k, b_{k+1})`, with its buffers reused
/// across intervals.
#[derive(Default)]
struct Projector {
    /// The planes found: the cuts without `δ`, then one per pair of cuts.
    ineqs: Vec<Ineq>,
    /// Per entry of `ineqs` (its `src`): the cut that names it and, for a pair's plane, the
    /// pair's cut indices (upper bound, lower bound).
    origin: Vec<(usize, Option<(usize, usize)>)>,
    kept: Vec<Ineq>,
    /// The cuts solved for `δ`, `[x, y, h]`: `δ ≤ h − x·b_k − y·b_{k+1}` (upper) or `≥`
    /// (lower), with their cut indices.
    upper: Vec<[f64; 3]>,
    lower: Vec<[f64; 3]>,
    upper_cut: Vec<usize>,
    lower_cut: Vec<usize>,
    /// The pairs whose planes the last interval kept: tried first (neighbouring intervals
    /// have the same cuts in the same order, and mostly the same active pairs).
    warm: Vec<(usize, usize)>,
    /// How many of `ineqs` are cuts without `δ` (the pair planes follow).
    plain: usize,
    /// Vertices known to admit a `δ` (a vertex a clip keeps is copied bit for bit).
    checked: Vec<[f64; 2]>,
    clipper: Clipper,
}

impl Projector {
    /// Appends to `out` the half-planes of the projection of `cuts` that support an edge of
    /// the polygon within `box_`. The planes without `δ` clip the box; then, while a vertex
    /// of the polygon admits no `δ` (its tightest lower bound on `δ` above its tightest upper
    /// one), the plane that this pair of cuts implies (Fourier–Motzkin) clips it off. When
    /// every vertex admits a `δ`, so does the polygon (the projection is convex): it is
    /// exact, with a handful of the `|P|·|N|` pairs.
    /// The clip's tolerance is `1e-12` of the box: where the polygon lies far inside it (less
    /// than [`FAR_INSIDE`] of it on an axis; where nothing bounds `b` the box is [`PRUNE_BOX`])
    /// it is projected again inside twice its own extent (a superset of the projection: a plane
    /// the tolerance let pass only enlarges it).
    fn run(&mut self, cuts: &[Cut], box_: [f64; 2], ds: f64, out: &mut Vec<Plane>) {
        self.split(cuts, ds);
        let warm = std::mem::take(&mut self.warm);
        let mut box_ = box_;
        let mut feasible = self.project(cuts, box_, ds, &warm);
        for _ in 0..BOX_ROUNDS {
            let extent = [0, 1].map(|i| (2.0 * self.clipper.max(i)).clamp(1e-12 * box_[i], box_[i]));
            if !feasible || extent.iter().zip(&box_).all(|(e, b)| *e > b * FAR_INSIDE) {
                break;
            }
            box_ = extent;
            feasible = self.project(cuts, box_, ds, &warm);
        }
        self.kept.clear();
        if feasible {
            self.clipper.keep(&self.ineqs, &mut self.kept, false);
        } else {
            // empty: every plane found, so that the backend locates the conflict
            self.kept.extend_from_slice(&self.ineqs);
        }
        self.warm = warm;
        self.warm.clear();
        for q in &self.kept {
            let (cut, pair) = self.origin[q.src as usize];
            self.warm.extend(pair);
            out.push(Plane { ax: q.cx, ay: q.cy, r: q.h, src: cuts[cut].src });
        }
    }

    /// Clips `box_` by the cuts without `δ`, then by pair planes (the `warm` pairs first)
    /// until every vertex admits a `δ` ([`Self::run`]); false when the polygon is empty.
    fn project(&mut self, cuts: &[Cut], box_: [f64; 2], ds: f64, warm: &[(usize, usize)]) -> bool {
        self.ineqs.truncate(self.plain);
        self.origin.truncate(self.plain);
        let mut feasible = self.clipper.run(&self.ineqs, [0.0, box_[0]], [0.0, box_[1]]).is_ok();
        for &(p, n) in warm {
            let fits = |i: usize, up: bool| cuts.get(i).is_some_and(|c| (c.d > 0.0) == up && self.is_bound(c, ds));
            if feasible && fits(p, true) && fits(n, false) {
                let [p3, n3] = [p, n].map(|i| [cuts[i].x / cuts[i].d, cuts[i].y / cuts[i].d, cuts[i].h / cuts[i].d]);
                feasible = self.add_pair(p3, n3, (p, n));
            }
        }
        self.checked.clear();
        for _ in 0..MAX_PAIRS {
            if !feasible {
                break;
            }
            let Some(v) = self.clipper.vertices().find(|v| !self.checked.contains(v)) else { break };
            let Some((p, n)) = self.excluding_pair(v, ds) else {
                self.checked.push(v);
                continue;
            };
            feasible = self.add_pair(self.upper[p], self.lower[n], (self.upper_cut[p], self.lower_cut[n]));
            // its plane cuts it off by less than the clip's tolerance: it stays, as admitted
            if self.clipper.vertices().any(|w| w == v) {
                self.checked.push(v);
            }
        }
        feasible
    }

    /// A `δ` coefficient above rounding (relative): the cut bounds `δ`.
    fn is_bound(&self, c: &Cut, ds: f64) -> bool {
        c.d.abs() > 1e-12 * ds * (c.x.abs() + c.y.abs())
    }

    /// The cuts without `δ` as planes, the others solved for `δ`.
    fn split(&mut self, cuts: &[Cut], ds: f64) {
        self.ineqs.clear();
        self.origin.clear();
        self.upper.clear();
        self.lower.clear();
        self.upper_cut.clear();
        self.lower_cut.clear();
        for (i, c) in cuts.iter().enumerate() {
            if !self.is_bound(c, ds) {
                self.push(c.x, c.y, c.h, (i, None));
            } else if c.d > 0.0 {
                self.upper.push([c.x / c.d, c.y / c.d, c.h / c.d]);
                self.upper_cut.push(i);
            } else {
                self.lower.push([c.x / c.d, c.y / c.d, c.h / c.d]);
                self.lower_cut.push(i);
            }
        }
        self.plain = self.ineqs.len();
    }

    fn push(&mut self, cx: f64, cy: f64, h: f64, origin: (usize, Option<(usize, usize)>)) {
        self.ineqs.push(Ineq { cx, cy, gx: 0.0, gy: 0.0, h, src: self.origin.len() as u32 });
        self.origin.push(origin);
    }

    /// Clips by the plane of the pair `h_n − x_n x − y_n y ≤ δ ≤ h_p − x_p x − y_p y`
    /// (named by the upper bound's cut); false when the polygon becomes empty.
    fn add_pair(&mut self, p: [f64; 3], n: [f64; 3], cuts: (usize, usize)) -> bool {
        self.push(p[0] - n[0], p[1] - n[1], p[2] - n[2], (cuts.0, Some(cuts)));
        let i = self.ineqs.len() - 1;
        self.clipper.add(&self.ineqs[i], i)
    }

    /// The pair `(upper bound, lower bound)` (indices into `upper`, `lower`) that leaves the
    /// vertex `[x, y]` no `δ`, if any: its tightest upper bound below its tightest lower one.
    fn excluding_pair(&self, [x, y]: [f64; 2], ds: f64) -> Option<(usize, usize)> {
        let value = |c: &[f64; 3]| c[2] - c[0] * x - c[1] * y;
        let (mut hi, mut ih) = (f64::INFINITY, 0);
        for (i, c) in self.upper.iter().enumerate() {
            let v = value(c);
            if v < hi {
                (hi, ih) = (v, i);
            }
        }
        let (mut lo, mut il) = (f64::NEG_INFINITY, 0);
        for (i, c) in self.lower.iter().enumerate() {
            let v = value(c);
            if v > lo {
                (lo, il) = (v, i);
            }
        }
        // relative to the bounds and to the scale of s̈ at this vertex, (x + y)/Δs
        let gap = (lo - hi) / (1e-300 + lo.abs() + hi.abs() + (x.abs() + y.abs()) / ds);
        (gap > PAIR_TOL).then_some((ih, il))
    }
}

/// A polygon smaller than this fraction of its box on an axis is projected again inside twice
/// its own extent ([`Projector::run`]). The clip's tolerance is `1e-12` of the box, and `δ` is
/// a second difference of `b` (an error in `b` times `1/Δs²`): at `1e-3` instead, the graded
/// grid's shortest intervals near rest (thesis 2-axis, N = 10 000) broke the rows at the nodes
/// by 1.8e-5.
const FAR_INSIDE: f64 = 1.0 / 16.0;

/// Most re-projections of an interval inside its polygon's extent ([`Projector::run`]).
const BOX_ROUNDS: usize = 4;

/// Most pair planes one interval's projection adds (far above the 2–10 a polygon needs).
const MAX_PAIRS: usize = 256;

/// Relative crossing of a vertex's bounds on `δ` below which it counts as admitting one
/// (rounding of the clipped vertices).
const PAIR_TOL: f64 = 1e-12;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::{AccelerationLimits, VelocityLimits};
    use crate::path::FnPath;

    /// Inside `[0, cx] × [0, cy]` of every interval of `rows`: a point lies in the polygon
    /// exactly when some `δ` satisfies all its cuts (brute force over a grid of points).
    fn assert_projection(rows: &GridRows, caps: impl Fn(usize) -> (f64, f64)) {
        let poly = rows.second_order.as_ref().unwrap();
        let (mut inside, mut outside) = (0, 0);
        for k in 0..rows.intervals() {
            let (cx, cy) = caps(k);
            for i in 0..=30 {
                for j in 0..=30 {
                    let (x, y) = (cx * i as f64 / 30.0, cy * j as f64 / 30.0);
                    let ((lo, _), (hi, _)) = delta_range(poly.cuts(k), x, y);
                    let scale = 1.0 + lo.abs().min(1e12) + hi.abs().min(1e12);
                    let admits = lo <= hi + 1e-9 * scale;
                    let in_polygon = poly
                        .planes(k)
                        .iter()
                        .all(|q| q.ax * x + q.ay * y <= q.r + 1e-9 * (q.ax.abs() * x + q.ay.abs() * y + q.r.abs()));
                    // points on the boundary may go either way by rounding
                    let clear = lo < hi - 1e-6 * scale || lo > hi + 1e-6 * scale;
                    if clear {
                        assert_eq!(in_polygon, admits, "interval {k} at ({x}, {y}): δ in [{lo}, {hi}]");
                    }
                    if admits {
                        inside += 1
                    } else {
                        outside += 1
                    }
                }
            }
        }
        assert!(inside > 1000 && outside > 1000, "{inside} inside, {outside} outside");
    }

    /// Velocity-linear rows linearised at a reference, and nothing that bounds `b`: the box
    /// is [`PRUNE_BOX`], 10¹² times the polygon, and the projection must still be exact
    /// (the clip's tolerance scales with the box: projected again inside the extent).
    #[test]
    fn without_speed_limits_the_polygon_of_linearised_rows_is_the_projection() {
        let path = crate::path::Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap();
        let model =
            crate::models::LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).unwrap();
        let cs: [&dyn Constraint; 1] = [&model];
        let s: Vec<f64> = (0..=20).map(|k| k as f64 / 20.0).collect();
        let b: Vec<f64> = s.iter().map(|&x: &f64| 0.25 * (4.0 * x * (1.0 - x)).sqrt()).collect();
        let rows = grid_rows(&path, &cs, &s, Some(&Linearisation { b: &b, delta: &[] }));
        assert!(rows.cap(5).is_infinite());
        assert_projection(&rows, |_| (0.3, 0.3));
    }

    /// Every point of each interval's box lies in its polygon exactly when some `δ`
    /// satisfies all its cuts (brute force over a grid of points, against the projection).
    #[test]
    fn the_polygon_is_the_projection_of_the_polytope() {
        let path = FnPath::new(
            2,
            (0.0, 1.0),
            |s, q| q.copy_from_slice(&[(2.0 * s).sin(), s * s]),
            |s, q| q.copy_from_slice(&[2.0 * (2.0 * s).cos(), 2.0 * s]),
            |s, q| q.copy_from_slice(&[-4.0 * (2.0 * s).sin(), 2.0]),
        )
        .unwrap();
        let (vel, acc) =
            (VelocityLimits::new(vec![1.0, 1.5]).unwrap(), AccelerationLimits::symmetric(vec![3.0, 4.0]).unwrap());
        let cs: [&dyn Constraint; 2] = [&vel, &acc];
        let s: Vec<f64> = (0..=40).map(|k| k as f64 / 40.0).collect();
        let rows = grid_rows(&path, &cs, &s, None);
        assert_projection(&rows, |k| (rows.cap(k), rows.cap(k + 1)));
    }
}

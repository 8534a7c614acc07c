//! One stage of the sweep when rows have a velocity-linear term `d·√b`: interval `k` in
//! `(x, y) = (b_k, b_{k+1})`, `a_k = (y − x)·h`, `h = 1/(2Δs_k)`.
//!
//! Each finite side of a row with an `a` term is a curve `ax·x + ay·y + e·√z ≤ r`, `z = x`
//! for node `k`'s rows and `z = y` for node `k+1`'s (the coefficients of [`super::stage`],
//! plus `e = ±d`). For fixed `z` the curve is a half-plane; in `√z` it is a quadratic. The
//! stage set is not convex where `e > 0` (`√z` concave on the side it bounds), so every
//! question the sweep asks is answered either exactly in one dimension or by a relaxation
//! that contains the stage set — never by a local method that could overshoot:
//!
//! - [`SqrtStage::maximize_x`]: the largest or smallest `x` over a linear relaxation (the
//!   2-D LPs of [`lp2`]): each convex side (`e < 0`) by tangents of `√z` (upper bounds of
//!   `√z`, added at the LP's optimum until it satisfies the curve: Kelley's cutting planes,
//!   which converge like Newton's method here), each non-convex side (`e > 0`) by the chord
//!   of `√z` over the box (a lower bound of `√z`; the box shrinks to each round's optimum). Its value bounds the stage's true maximum
//!   from above; infeasible means the stage is empty. The controllable sets are therefore
//!   hulls that contain the exact ones.
//! - [`SqrtStage::greedy`]: the exact largest `y` for a fixed `x` (node `k`'s curves are then
//!   half-lines in `y`, node `k+1`'s quadratics in `√y`: closed-form roots, descending from
//!   the top until every curve holds).
//! - [`SqrtStage::envelope`]: an upper bound of every `y` reachable from `x ∈ [xl, xu]`,
//!   the maximum over `x` of the least upper bound the curves give (closed form on pieces
//!   where every curve is monotone, up to one crossing found by regula falsi). It is the
//!   greedy step itself where the curve that stops the greedy step grows with `x` (the
//!   monotone case of TOPP-RA); a damped joint at its cruise speed can reach a little more
//!   from a slightly lower `x`, and the bound says how much.

use super::lp2::{self, Box2, HalfPlane, Lp, REL_TOL};
use super::stage::RowSide;

/// One side of a row, `ax·x + ay·y + e·√z ≤ r` (`z = y` when `on_y`, else `x`): the stage's
/// [`RowSide`], with the questions this sweep asks of it.
pub type Curve = RowSide;

impl Curve {
    /// How far `(x, y)` lies outside, beyond a rounding slack of [`REL_TOL`] times the
    /// magnitude of the terms (≤ 0 when inside).
    #[inline]
    pub fn excess(&self, x: f64, y: f64) -> f64 {
        let z = if self.on_y { y } else { x };
        let (tx, ty, tz) = (self.ax * x, self.ay * y, self.e * z.max(0.0).sqrt());
        tx + ty + tz - self.r - REL_TOL * (tx.abs() + ty.abs() + tz.abs() + self.r.abs())
    }

    /// The half-plane from `√z ≈ s0 + t·z` (a tangent or a chord).
    fn linearised(&self, s0: f64, t: f64) -> HalfPlane {
        let (mut ax, mut ay) = (self.ax, self.ay);
        if self.on_y {
            ay += self.e * t;
        } else {
            ax += self.e * t;
        }
        HalfPlane { ax, ay, r: self.r - self.e * s0, slot: self.slot }
    }

    /// Relaxation by the tangent of `√z` at `zt`: `√z ≤ √zt/2 + z/(2√zt)` (`e < 0`). The
    /// slope of `√z` is infinite at rest, so no tangent is exact there: the point is floored
    /// where the tangent's excess at `z = 0`, `|e|·√zt/2`, is [`REST_SLACK`]·`|r|` (steeper
    /// lines would defeat the LPs' rounding tests).
    fn tangent(&self, zt: f64) -> HalfPlane {
        let rt = zt.max(self.tangent_floor()).max(TINY).sqrt();
        self.linearised(0.5 * rt, 0.5 / rt)
    }

    /// The smallest tangent point of [`tangent`](Self::tangent).
    fn tangent_floor(&self) -> f64 {
        (2.0 * REST_SLACK * self.r.abs() / self.e.abs()).powi(2)
    }

    /// Relaxation by the chord of `√z` over `[zl, zh]`: `√z ≥ √zl + (z − zl)/(√zl + √zh)`
    /// there (`e > 0`).
    fn chord(&self, zl: f64, zh: f64) -> HalfPlane {
        let (rl, rh) = (zl.max(0.0).sqrt(), zh.max(0.0).sqrt());
        if rl + rh == 0.0 {
            return self.linearised(0.0, 0.0);
        }
        let t = 1.0 / (rl + rh);
        self.linearised(rl - t * zl, t)
    }
}

/// Rounds of [`SqrtStage::maximize_x`] that may shrink the chords (each shrink gains a
/// constant factor; the bound is valid after any number of them).
const CHORD_ROUNDS: usize = 3;

/// Relative excess of a tangent at rest (see [`Curve::tangent`]).
const REST_SLACK: f64 = 1e-9;

/// Smallest tangent point of `√z` (1/s²): keeps the tangent's slope finite at rest.
const TINY: f64 = 1e-30;

/// Kelley rounds at most per [`SqrtStage::maximize`]; each adds tangents at the LP's optimum.
pub const MAX_CUT_ROUNDS: usize = 60;

/// Scratch of one stage with velocity-linear rows.
pub struct SqrtStage {
    /// The row sides with an `a` term of the current stage.
    pub curves: Vec<Curve>,
    hps: Vec<HalfPlane>,
    /// Where each tangent in `hps` touches `√z` (NaN for the other half-planes).
    cut_at: Vec<f64>,
    order: Vec<u16>,
}

impl SqrtStage {
    /// Scratch for grids with `per_node` rows per node.
    pub fn new(per_node: usize) -> Self {
        Self { curves: Vec::with_capacity(4 * per_node), hps: Vec::new(), cut_at: Vec::new(), order: Vec::new() }
    }

    /// The curves of interval `k`: rows with an `a` term at both end nodes (the others are
    /// in the node's box); slots as in [`super::stage::Stage::build`].
    pub fn build(&mut self, rows: &crate::rows::GridRows, k: usize) {
        self.curves.clear();
        super::stage::for_each_side(rows, k, |side| self.curves.push(side));
    }

    /// Maximises `x` (`up_x`) or `−x` over `bx` and the linear relaxation of the curves,
    /// the convex sides' tangents first taken at `hint` (a nearby optimum), in at most
    /// `rounds` LPs. [`Lp::Optimal`]'s value bounds the stage's maximum from above (after the
    /// last round its point is within rounding of every convex side); [`Lp::Infeasible`]
    /// proves the stage empty.
    ///
    /// Maximising `x`, each round's optimum also bounds every stage point's `x`, so the box
    /// shrinks to it and the chords of the non-convex sides in `x` are taken anew on the
    /// smaller range: they tighten towards the curve at the optimum.
    pub fn maximize_x(&mut self, up_x: bool, hint: [f64; 2], bx: &Box2, rounds: usize) -> Lp {
        let c = if up_x { [1.0, 0.0] } else { [-1.0, 0.0] };
        let mut bx = *bx;
        self.hps.clear();
        self.cut_at.clear();
        for cv in &self.curves {
            let i = usize::from(cv.on_y);
            let (zl, zh) = (bx.lo[i], bx.hi[i]);
            let (hp, at) = if zh <= zl {
                (cv.linearised(zl.max(0.0).sqrt(), 0.0), f64::NAN) // z is fixed: exact
            } else if cv.e > 0.0 {
                (cv.chord(zl, zh), f64::NAN)
            } else if cv.e < 0.0 {
                let z = hint[i].min(zh).max(zl).max(cv.tangent_floor());
                (cv.tangent(z), z)
            } else {
                (cv.linearised(0.0, 0.0), f64::NAN)
            };
            self.hps.push(hp);
            self.cut_at.push(at);
        }
        let n = self.curves.len();
        let mut out = Lp::Infeasible { slots: [lp2::NONE; 3] };
        for round in 0..rounds.max(1) {
            self.order.clear();
            self.order.extend((0..self.hps.len() as u16).rev()); // the newest cuts first
            out = lp2::maximize(c, &self.hps, &self.order, &bx);
            let Lp::Optimal { p, .. } = out else { return out };
            let mut changed = false;
            for (j, cv) in self.curves.iter().enumerate() {
                if cv.excess(p[0], p[1]) <= 0.0 {
                    continue;
                }
                let z = if cv.on_y { p[1] } else { p[0] };
                if cv.e < 0.0 {
                    let z = z.max(cv.tangent_floor());
                    if !self.cut_at[n..].iter().zip(&self.hps[n..]).any(|(&a, h)| a == z && h.slot == cv.slot) {
                        self.hps.push(cv.tangent(z));
                        self.cut_at.push(z);
                        changed = true;
                    }
                } else if cv.e > 0.0 && up_x && !cv.on_y && p[0] < bx.hi[0] && round < CHORD_ROUNDS {
                    bx.hi[0] = p[0].max(bx.lo[0]);
                    self.hps[j] = cv.chord(bx.lo[0], bx.hi[0]);
                    changed = true;
                }
            }
            if !changed || self.hps.len() >= u16::MAX as usize {
                break;
            }
        }
        out
    }

    /// The largest `y ∈ [lo, hi]` with `(x, y)` on the right side of every curve (exact up
    /// to the rounding slack of [`Curve::excess`]), or `None` if there is none.
    pub fn greedy(&self, x: f64, lo: f64, hi: f64) -> Option<f64> {
        let rx = x.max(0.0).sqrt();
        // node k's curves are half-lines in y
        let (mut ylo, mut y) = (lo, hi);
        for cv in self.curves.iter().filter(|cv| !cv.on_y) {
            let w = cv.r - cv.ax * x - cv.e * rx;
            if cv.ay > 0.0 {
                y = y.min(w / cv.ay);
            } else if cv.ay < 0.0 {
                ylo = ylo.max(w / cv.ay);
            } else if cv.excess(x, 0.0) > 0.0 {
                return None;
            }
        }
        // node k+1's: descend from the top to the next root of the first curve broken
        for _ in 0..4 * self.curves.len() + 4 {
            if y < ylo - REL_TOL * (y.abs() + ylo.abs()) {
                return None;
            }
            let Some(cv) = self.curves.iter().find(|cv| cv.on_y && cv.excess(x, y) > 0.0) else {
                return Some(y.max(ylo));
            };
            let v = below_root(cv.ay, cv.e, cv.r - cv.ax * x, y.max(0.0).sqrt())?;
            y = y.min(v * v);
        }
        None
    }

    /// An upper bound of every `y` of the stage with `x ∈ [xl, xu]` and `y ≤ yhi`, at least
    /// `y` (a `y` known reachable): the maximum over `x` of `F(x)`, the least upper bound on
    /// `y` that the curves give at `x` (lower bounds dropped: a relaxation).
    ///
    /// Exact in closed form up to one crossing per piece: `[xl, xu]` is split at the vertices
    /// of node `k`'s parabolas (in `√x`) so that every curve is monotone on a piece; there
    /// `F = min(G_D, G_I)` with `G_D` the least of the falling curves and `G_I` of the rising
    /// ones, and for any `x_c` in the piece `max(G_D(x_c), G_I(x_c))` bounds `F` on it
    /// (left of `x_c` by `G_I`, right of it by `G_D`). `x_c` is their crossing, found by
    /// regula falsi; the bound holds wherever it stops. A damped joint can accelerate harder
    /// from a lower speed, so the maximum is often at such a crossing, not at `xu`.
    pub fn envelope(&self, xl: f64, xu: f64, yhi: f64, y: f64) -> f64 {
        let (ul, uu) = (xl.max(0.0).sqrt(), xu.max(xl).max(0.0).sqrt());
        let mut cuts = [0.0; 64];
        let mut nc = 0;
        cuts[nc] = ul;
        nc += 1;
        for cv in self.curves.iter().filter(|cv| !cv.on_y && cv.ay > 0.0 && cv.ax != 0.0) {
            let v = -cv.e / (2.0 * cv.ax);
            if v > ul && v < uu && nc + 1 < cuts.len() {
                cuts[nc] = v;
                nc += 1;
            }
        }
        cuts[nc] = uu;
        nc += 1;
        cuts[..nc].sort_unstable_by(f64::total_cmp);
        let mut bound = f64::NEG_INFINITY;
        for w in cuts[..nc].windows(2) {
            bound = bound.max(self.piece_bound(w[0], w[1], yhi));
        }
        bound.min(yhi).max(y)
    }

    /// The bound of [`envelope`](Self::envelope) on one piece `√x ∈ [u1, u2]` on which every
    /// curve is monotone.
    fn piece_bound(&self, u1: f64, u2: f64, yhi: f64) -> f64 {
        let um = 0.5 * (u1 + u2);
        let g = |u: f64| self.falling_rising(u, um, yhi);
        let ((d1, i1), (d2, i2)) = (g(u1), g(u2));
        if i2 <= d2 {
            return i2; // the rising curves are the lower ones on the whole piece
        }
        if d1 <= i1 {
            return d1; // the falling ones are
        }
        // regula falsi (Illinois) on G_D − G_I: positive at u1, negative at u2
        let (mut a, mut fa, mut b, mut fb) = (u1, d1 - i1, u2, d2 - i2);
        let mut best = d1.min(i2); // max(G_D, G_I) at either end
        let mut side = 0;
        for _ in 0..40 {
            let c = (a * fb - b * fa) / (fb - fa);
            let c = if c > a && c < b { c } else { 0.5 * (a + b) };
            let (dc, ic) = g(c);
            best = best.min(dc.max(ic));
            let fc = dc - ic;
            if fc.abs() <= REL_TOL * dc.abs().max(ic.abs()) || b - a <= 1e-15 * u2 {
                break;
            }
            if fc > 0.0 {
                (a, fa) = (c, fc);
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            } else {
                (b, fb) = (c, fc);
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            }
        }
        best
    }

    /// `(G_D, G_I)` at `√x = u`: the least upper bound on `y` of the curves falling, and of
    /// those rising (and `yhi`), with `x` on a piece containing `um` where none turns.
    fn falling_rising(&self, u: f64, um: f64, yhi: f64) -> (f64, f64) {
        let (mut d, mut i) = (f64::INFINITY, yhi);
        let x = u * u;
        for cv in &self.curves {
            let (value, rising) = if cv.on_y {
                let w = cv.r - cv.ax * x;
                match upper_root(cv.ay, cv.e, w) {
                    Some(v) => (v, cv.ax <= 0.0),
                    None => continue,
                }
            } else if cv.ay > 0.0 {
                ((cv.r - cv.ax * x - cv.e * u) / cv.ay, 2.0 * cv.ax * um + cv.e <= 0.0)
            } else {
                continue;
            };
            if rising {
                i = i.min(value);
            } else {
                d = d.min(value);
            }
        }
        (d, i)
    }
}

/// The largest `y = v²` with `a·v² + e·v ≤ w`, `v ≥ 0` (−∞ if there is none), as an upper
/// bound that rises with `w`; `None` where the side bounds `y` from below only.
fn upper_root(a: f64, e: f64, w: f64) -> Option<f64> {
    if a > 0.0 {
        Some(match roots(a, e, w) {
            Some((_, v2)) if v2 >= 0.0 => v2 * v2,
            _ => f64::NEG_INFINITY,
        })
    } else if a == 0.0 && e > 0.0 {
        Some(if w >= 0.0 { (w / e).powi(2) } else { f64::NEG_INFINITY })
    } else {
        None
    }
}

/// The roots `v1 ≤ v2` of `a·v² + e·v − w = 0` (`a ≠ 0`), `None` if there are none; the
/// formula that does not cancel.
fn roots(a: f64, e: f64, w: f64) -> Option<(f64, f64)> {
    let disc = e * e + 4.0 * a * w;
    if disc < 0.0 {
        return None;
    }
    let q = -0.5 * (e + e.signum() * disc.sqrt());
    let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, -w / q) };
    Some((r1.min(r2), r1.max(r2)))
}

/// The largest `v' ≤ v`, `v' ≥ 0`, with `a·v'² + e·v' ≤ w`, given that `v` breaks it.
fn below_root(a: f64, e: f64, w: f64, v: f64) -> Option<f64> {
    let admitted = |u: f64| u >= 0.0 && u <= v;
    if a == 0.0 {
        // e·v ≤ w: only e > 0 admits smaller v
        return (e > 0.0).then(|| w / e).filter(|&u| admitted(u));
    }
    let (v1, v2) = roots(a, e, w)?;
    // a > 0: admitted on [v1, v2], so v > v2; a < 0: outside (v1, v2), so v lies inside
    let u = if a > 0.0 { v2 } else { v1 };
    admitted(u).then_some(u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_are_accurate_on_both_sides() {
        for (a, e, w) in [(1.0, -3.0, -2.0), (2.0, 1e8, 1.0), (-1.0, 3.0, -2.0), (1e-9, 1.0, 1.0)] {
            let (v1, v2) = roots(a, e, w).unwrap();
            for v in [v1, v2] {
                let f = a * v * v + e * v - w;
                assert!(f.abs() <= 1e-12 * (a * v * v).abs().max((e * v).abs()).max(w.abs()), "{a} {e} {w}: {v}");
            }
        }
        assert!(roots(1.0, 0.0, -1.0).is_none());
    }

    #[test]
    fn descent_stops_at_the_largest_admitted_root() {
        // v² − 3v + 2 ≤ 0 on [1, 2]
        assert_eq!(below_root(1.0, -3.0, -2.0, 3.0), Some(2.0));
        assert_eq!(below_root(1.0, -3.0, -2.0, 0.5), None);
        // −v² + 3v − 2 ≤ 0 outside (1, 2)
        assert_eq!(below_root(-1.0, 3.0, 2.0, 1.5), Some(1.0));
        assert_eq!(below_root(0.0, 2.0, 1.0, 1.0), Some(0.5));
        assert_eq!(below_root(0.0, -2.0, -1.0, 0.1), None);
    }

    #[test]
    fn tangent_bounds_the_root_above_and_chord_below() {
        let cv = Curve { ax: 0.0, ay: 0.0, e: 1.0, r: 0.0, on_y: false, slot: 0 };
        let (t, ch) = (cv.tangent(4.0), cv.chord(1.0, 9.0));
        for z in [1.0f64, 2.0, 4.0, 6.0, 9.0] {
            let (lt, lc) = (t.ax * z - (t.r - cv.r), ch.ax * z - (ch.r - cv.r));
            assert!(lt >= z.sqrt() - 1e-15 && lc <= z.sqrt() + 1e-15, "z = {z}: tangent {lt}, chord {lc}");
        }
    }
}

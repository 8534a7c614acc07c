//! Chord cuts: the `b`-only limits (velocity limits, tool speed) between the nodes of an
//! interval, and the node caps that hold them.
//!
//! On interval `k`, `b` is linear in `s`: `b(s_k + t Δs_k) = (1 − t) b_k + t b_{k+1}`. So
//! "`b ≤ bmax(s)` at the sample points `t_i`" is the set of half-planes
//! `(1 − t_i) b_k + t_i b_{k+1} ≤ bmax_i` ([`ChordCut`]). A line lies below the points
//! `(t_i, bmax_i)` iff it lies below their lower convex hull, iff it lies below the hull's
//! vertices: only those are kept ([`cuts`], usually 0–3), and not the ends `t = 0, 1`, which
//! are the nodes' own rows.
//!
//! The backends do not take the cuts as half-planes: both coefficients are positive, so a cut
//! lowers the largest `b_{k+1}` as `b_k` grows, and the reachability sweep's greedy forward
//! pass is then no longer optimal (on a convex `bmax` it alternates between the node limit
//! and a deficit of `bmax'' Δs²/2`, twice the optimum's average, and its certificate fails on
//! every interval where the limit binds). Instead each interval's cuts become caps on its two
//! nodes ([`interval_caps`]). Every `b` below the caps satisfies the cuts (their coefficients
//! are non-negative), both backends keep boxes on `b` (the sweep stays monotone and
//! certified), and the caps lie below the node limits by `O(bmax'' Δs²)` — against
//! `O(bmax' Δs)` for the smallest `bmax` over the interval, the cap before. The chord may
//! touch `bmax` at a sample but never crosses it there; between samples it may cross by the
//! sampling error `O((Δs/10)² bmax'')`, which the dense check measures.

use crate::rows::RowLabel;

/// `x·b_k + y·b_{k+1} ≤ rhs` on one interval: the chord of `b` below the `b`-only limit
/// `rhs = bmax(s)` at the sample `s = s_k + y·Δs_k` (`x = 1 − y`), set by the row `label`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChordCut {
    /// Weight of `b_k`, `1 − t`.
    pub x: f64,
    /// Weight of `b_{k+1}`, `t`.
    pub y: f64,
    /// The largest admissible `b` at the sample (1/s² for a dimensionless `s`).
    pub rhs: f64,
    /// Path parameter of the sample.
    pub s: f64,
    /// The row whose limit is `rhs` (the joint whose velocity limit binds there).
    pub label: RowLabel,
}

impl ChordCut {
    /// `b` at the sample when the interval's ends are `b_k = bk`, `b_{k+1} = bk1`.
    pub fn value(&self, bk: f64, bk1: f64) -> f64 {
        self.x * bk + self.y * bk1
    }

    /// How far the chord lies above `rhs`, as a fraction of `rhs` (absolute where it is 0).
    pub fn relative_violation(&self, bk: f64, bk1: f64) -> f64 {
        let v = self.value(bk, bk1) - self.rhs;
        if v > 0.0 {
            v / if self.rhs == 0.0 { 1.0 } else { self.rhs.abs() }
        } else if v.is_nan() {
            f64::INFINITY
        } else {
            0.0
        }
    }
}

/// One sample of an interval: `t ∈ [0, 1]`, the smallest admissible `b` of the `b`-only rows
/// there (`+∞` when none bounds `b`, NaN when the path or a row is not finite) and its row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub bmax: f64,
    pub label: Option<RowLabel>,
}

/// Appends to `out` the cuts of one interval starting at `s0` of length `ds` from its samples
/// (increasing `t`, first `t = 0`, last `t = 1`): the interior vertices of the lower convex
/// hull of the finite samples, plus every NaN sample (as a NaN cut, so that validation names
/// it). `hull` is scratch.
pub fn cuts(samples: &[Sample], s0: f64, ds: f64, hull: &mut Vec<usize>, out: &mut Vec<ChordCut>) {
    hull.clear();
    for (i, p) in samples.iter().enumerate() {
        if !p.bmax.is_finite() {
            continue;
        }
        // pop the last vertex while it does not lie strictly below the segment to p
        while let [.., o, a] = hull[..] {
            let (o, a) = (&samples[o], &samples[a]);
            let cross = (a.t - o.t) * (p.bmax - o.bmax) - (a.bmax - o.bmax) * (p.t - o.t);
            if cross > 0.0 {
                break;
            }
            hull.pop();
        }
        hull.push(i);
    }
    let cut = |p: &Sample| ChordCut {
        x: 1.0 - p.t,
        y: p.t,
        rhs: p.bmax,
        s: s0 + p.t * ds,
        label: p.label.unwrap_or(RowLabel { kind: crate::rows::RowKind::Velocity, joint: 0 }),
    };
    let end = samples.len().saturating_sub(1);
    out.extend(hull.iter().filter(|&&i| i != 0 && i != end).map(|&i| cut(&samples[i])));
    out.extend(samples.iter().filter(|p| p.bmax.is_nan()).map(cut));
}

/// Caps `[b_k, b_{k+1}]` for one interval with node limits `xn`, `yn` (`+∞` where nothing
/// bounds `b`): every `b` componentwise below them satisfies `cuts`. Returns the caps and the
/// index of the cut that sets them (`None` when the node limits already satisfy every cut).
///
/// From the flat chord at the smallest sample `L` (the smallest `rhs` or node limit: the
/// interval's former cap), the caps move towards the node limits, `(L, L) + μ (xn − L, yn − L)`,
/// as far as the cuts allow. They are never below `L`; on a convex `bmax` the end at the
/// smaller limit stays there and the other lies below its limit by `≈ bmax'' Δs²/2`. With an
/// infinite node limit both caps are `L` capped by the node limits.
pub fn interval_caps(cuts: &[ChordCut], xn: f64, yn: f64) -> ([f64; 2], Option<usize>) {
    if let Some(i) = cuts.iter().position(|c| c.rhs.is_nan()) {
        return ([f64::NAN; 2], Some(i));
    }
    if cuts.is_empty() {
        return ([xn, yn], None);
    }
    let argmin = |f: &dyn Fn(&ChordCut) -> f64| {
        let pick = |m: (f64, Option<usize>), (i, v): (usize, f64)| if v < m.0 { (v, Some(i)) } else { m };
        cuts.iter().map(f).enumerate().fold((f64::INFINITY, None), pick)
    };
    let (low, at_low) = argmin(&|c| c.rhs);
    let level = low.min(xn).min(yn);
    if !(xn.is_finite() && yn.is_finite()) {
        return ([xn.min(level), yn.min(level)], at_low);
    }
    let dir = [xn - level, yn - level];
    // μ of cut c: c·((L, L) + μ·dir) = rhs
    let (mu, at) = argmin(&|c| {
        let rise = c.value(dir[0], dir[1]);
        if rise > 0.0 {
            (c.rhs - level) / rise
        } else {
            f64::INFINITY
        }
    });
    if at.is_none() || mu >= 1.0 {
        return ([xn, yn], None);
    }
    let mu = mu.max(0.0);
    ([level + mu * dir[0], level + mu * dir[1]], at)
}

/// A node's cap from the chord cuts of an adjacent interval: `b_k ≤ b`, set by cut `cut` of
/// interval `interval` ([`interval_caps`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChordCap {
    pub b: f64,
    pub interval: usize,
    pub cut: usize,
}

/// The tighter of a node's cap and interval `interval`'s cap `b` from cut `cut`.
pub fn tighter(cap: Option<ChordCap>, b: f64, interval: usize, cut: Option<usize>) -> Option<ChordCap> {
    match (cap, cut) {
        (Some(c), _) if b >= c.b => Some(c),
        (_, Some(cut)) => Some(ChordCap { b, interval, cut }),
        (c, None) => c,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rows::RowKind;

    const M: usize = 11;

    /// `bmax(t) = (v / f'(t))²` for one joint with `f'(t) = t − t0` crossing zero at `t0`
    /// (`+∞` there: `f' = 0` does not bound `b`).
    fn samples(t0: f64, v: f64) -> Vec<Sample> {
        (0..M)
            .map(|i| {
                let t = i as f64 / (M - 1) as f64;
                let fp: f64 = t - t0;
                let bmax = if fp == 0.0 { f64::INFINITY } else { (v / fp).powi(2) };
                Sample { t, bmax, label: Some(RowLabel { kind: RowKind::Velocity, joint: 2 }) }
            })
            .collect()
    }

    fn cuts_of(s: &[Sample]) -> Vec<ChordCut> {
        let mut out = Vec::new();
        cuts(s, 2.0, 0.5, &mut Vec::new(), &mut out);
        out
    }

    /// The largest `b_{k+1}` the cuts and the end node's own limit allow with `b_k = x`.
    fn largest_y(cuts: &[ChordCut], x: f64, y_node: f64) -> f64 {
        cuts.iter().fold(y_node, |y, c| y.min((c.rhs - c.x * x) / c.y))
    }

    #[test]
    fn chord_touches_but_does_not_cross_a_limit_whose_joint_reverses() {
        // f' = t − 0.85: bmax = 0.01/(t − 0.85)² is convex on [0, 0.85) with a pole at 0.85,
        // so the samples below the end-to-end chord are hull vertices and bind
        let s = samples(0.85, 0.1);
        let cuts = cuts_of(&s);
        assert!(!cuts.is_empty() && cuts.len() < M - 2, "{} cuts", cuts.len());
        assert!(cuts.iter().all(|c| c.label.joint == 2 && (c.s - (2.0 + 0.5 * c.y)).abs() < 1e-15));
        let (x_node, y_node) = (s[0].bmax, s[M - 1].bmax);
        for j in 0..=50 {
            let x = x_node * j as f64 / 50.0;
            let y = largest_y(&cuts, x, y_node);
            // not crossing: the chord lies below every sample (closed form at each t_i)
            let chord = |t: f64| (1.0 - t) * x + t * y;
            let worst = s.iter().map(|p| chord(p.t) - p.bmax).fold(f64::NEG_INFINITY, f64::max);
            assert!(worst <= 1e-12 * y_node, "x = {x}: chord above a sample by {worst}");
            // touching: the chord meets a sample (or the end node's limit) exactly
            assert!(worst >= -1e-12 * y_node, "x = {x}: chord below every sample by {}", -worst);
        }
    }

    #[test]
    fn caps_of_a_parabola_follow_the_chord_through_the_first_sample() {
        // bmax(t) = 2 + 3t + 4t² (t = 0..1), smallest at t = 0: the caps keep b_k = 2 and
        // raise b_{k+1} until the chord meets a sample; (3 + 4t)/7 is smallest at t = 0.1, so
        // the chord runs through (0, 2) and (0.1, 2.34): b_{k+1} = 5.4 (closed form), below
        // every sample
        let s: Vec<Sample> = (0..M)
            .map(|i| {
                let t = i as f64 / (M - 1) as f64;
                Sample {
                    t,
                    bmax: 2.0 + 3.0 * t + 4.0 * t * t,
                    label: Some(RowLabel { kind: RowKind::Velocity, joint: 1 }),
                }
            })
            .collect();
        let cuts = cuts_of(&s);
        assert_eq!(cuts.len(), M - 2, "a strictly convex bmax: every interior sample is a hull vertex");
        let ([x, y], at) = interval_caps(&cuts, 2.0, 9.0);
        assert!((x - 2.0).abs() < 1e-14 && (y - 5.4).abs() < 1e-14, "caps {x}, {y}");
        assert_eq!(cuts[at.unwrap()].y, 0.1);
        let worst = s.iter().map(|p| (1.0 - p.t) * x + p.t * y - p.bmax).fold(f64::NEG_INFINITY, f64::max);
        assert!(worst.abs() < 1e-14, "{worst}");
    }

    #[test]
    fn caps_hold_every_cut_below_them_and_never_fall_below_the_smallest_sample() {
        for (t0, v) in [(0.85, 0.1), (0.33, 1.0), (-0.2, 0.5), (1.1, 2.0), (0.5, 1.0)] {
            let s = samples(t0, v);
            let cuts = cuts_of(&s);
            let ([x, y], at) = interval_caps(&cuts, s[0].bmax, s[M - 1].bmax);
            let low = s.iter().map(|p| p.bmax).fold(f64::INFINITY, f64::min);
            assert!(x >= low && y >= low && x <= s[0].bmax && y <= s[M - 1].bmax, "t0 = {t0}: {x}, {y}");
            // the chord between the caps is below every sample and touches one (or the caps
            // are the node limits themselves)
            let worst = s.iter().map(|p| (1.0 - p.t) * x + p.t * y - p.bmax).fold(f64::NEG_INFINITY, f64::max);
            assert!(worst <= 1e-12 * s[0].bmax.max(s[M - 1].bmax), "t0 = {t0}: crosses by {worst}");
            if at.is_some() {
                assert!(worst >= -1e-12 * s[0].bmax.max(s[M - 1].bmax), "t0 = {t0}: does not touch ({worst})");
            } else {
                assert_eq!((x, y), (s[0].bmax, s[M - 1].bmax));
            }
        }
        // a dip in the middle below both node limits: the flat chord at the dip
        let steep = [
            Sample { t: 0.0, bmax: 1.0, label: None },
            Sample { t: 0.5, bmax: 0.2, label: None },
            Sample { t: 1.0, bmax: 10.0, label: None },
        ];
        let ([x, y], _) = interval_caps(&cuts_of(&steep), 1.0, 10.0);
        assert_eq!((x, y), (0.2, 0.2));
    }

    #[test]
    fn cuts_are_exactly_the_sample_half_planes() {
        // every point satisfying the cuts and the node limits satisfies all 11 sample
        // half-planes, and every point breaking a sample half-plane breaks a cut or a node limit
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for t0 in [0.05, 0.33, 0.5, 0.85, 1.3, -0.4] {
            let s = samples(t0, 1.0);
            let cuts = cuts_of(&s);
            let (xn, yn) = (s[0].bmax, s[M - 1].bmax);
            let scale = s.iter().map(|p| p.bmax).filter(|b| b.is_finite()).fold(0.0, f64::max);
            for _ in 0..2000 {
                let (x, y) = (rnd() * xn.min(scale), rnd() * yn.min(scale));
                let by_samples = s.iter().all(|p| (1.0 - p.t) * x + p.t * y <= p.bmax * (1.0 + 1e-12));
                let by_cuts = x <= xn && y <= yn && cuts.iter().all(|c| c.value(x, y) <= c.rhs * (1.0 + 1e-12));
                assert_eq!(by_samples, by_cuts, "t0 = {t0}, (x, y) = ({x}, {y})");
            }
        }
    }

    #[test]
    fn concave_limit_needs_no_cut_and_nan_is_kept() {
        // bmax concave in t: every sample lies above the end-to-end chord
        let concave: Vec<Sample> = (0..M)
            .map(|i| {
                let t = i as f64 / (M - 1) as f64;
                Sample { t, bmax: 1.0 + t * (1.0 - t), label: None }
            })
            .collect();
        assert!(cuts_of(&concave).is_empty());
        let mut with_nan = concave.clone();
        with_nan[4].bmax = f64::NAN;
        let cuts = cuts_of(&with_nan);
        assert_eq!(cuts.len(), 1);
        assert!(cuts[0].rhs.is_nan() && (cuts[0].y - 0.4).abs() < 1e-15);
    }
}

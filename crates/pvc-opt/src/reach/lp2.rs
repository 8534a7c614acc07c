//! Two-variable linear programs by Seidel's incremental algorithm, for the stages of the
//! reachability sweep.
//!
//! A stage's feasible set in `(x, y) = (b_k, b_{k+1})` is a box (the nodes' `b`-only bounds,
//! `b ≥ 0` and the neighbour's controllable set) cut by half-planes `ax·x + ay·y ≤ r` (the
//! rows with an `a` term and the chord cuts). [`maximize`] returns a vertex maximising
//! `c·(x, y)` over it, or a certificate of infeasibility: at most three constraints (the
//! new half-plane and the two that bound its line from either side) whose intersection is
//! already empty. The constraints are visited in the caller's order — put the previous
//! stage's active pair first and almost every other constraint is a single dot product
//! (the LP is then O(n) in practice; Seidel's worst case O(n²) is for adversarial orders).
//! Nothing here allocates.
//!
//! Rounding: a constraint counts as satisfied when it is violated by at most [`REL_TOL`]
//! times the magnitude of its terms, so that a vertex computed as the intersection of two
//! lines is not rejected by one of those lines for an ulp; the sweep verifies every row
//! of the final answer against the rows themselves (not these half-planes).

/// Relative slack of every feasibility decision in the 2-D LPs.
pub const REL_TOL: f64 = 1e-12;

/// Slot ids of the box sides (the four largest `u32`s below [`NONE`]).
pub const BOX_X_LO: u32 = u32::MAX - 4;
/// Upper `x` side of the box.
pub const BOX_X_HI: u32 = u32::MAX - 3;
/// Lower `y` side of the box.
pub const BOX_Y_LO: u32 = u32::MAX - 2;
/// Upper `y` side of the box.
pub const BOX_Y_HI: u32 = u32::MAX - 1;
/// No constraint.
pub const NONE: u32 = u32::MAX;

/// The half-plane `ax·x + ay·y ≤ r`; `slot` names where it came from (for the caller).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    pub ax: f64,
    pub ay: f64,
    pub r: f64,
    pub slot: u32,
}

impl HalfPlane {
    /// How far `(x, y)` lies outside, beyond the rounding slack (≤ 0 when inside).
    #[inline]
    fn excess(&self, x: f64, y: f64) -> f64 {
        let (tx, ty) = (self.ax * x, self.ay * y);
        tx + ty - self.r - REL_TOL * (tx.abs() + ty.abs() + self.r.abs())
    }
}

/// The box `lo[i] ≤ p[i] ≤ hi[i]` (index 0 = `x`, 1 = `y`), finite and non-empty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Box2 {
    pub lo: [f64; 2],
    pub hi: [f64; 2],
}

/// Outcome of [`maximize`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lp {
    /// An optimal vertex and the slots of the two constraints that define it.
    Optimal { p: [f64; 2], active: [u32; 2] },
    /// No point satisfies all constraints; these (up to three, rest [`NONE`]) already conflict.
    Infeasible { slots: [u32; 3] },
}

/// Maximises `c·p` over `bx` and the half-planes `hps[order[i]]`, visited in `order`.
pub fn maximize(c: [f64; 2], hps: &[HalfPlane], order: &[u16], bx: &Box2) -> Lp {
    let pick =
        |i: usize| if c[i] >= 0.0 { (bx.hi[i], [BOX_X_HI, BOX_Y_HI][i]) } else { (bx.lo[i], [BOX_X_LO, BOX_Y_LO][i]) };
    let ((x, sx), (y, sy)) = (pick(0), pick(1));
    let mut p = [x, y];
    let mut active = [sx, sy];
    for i in 0..order.len() {
        let h = &hps[order[i] as usize];
        // fast path: strictly inside without the slack (most constraints, most stages)
        if h.ax * p[0] + h.ay * p[1] <= h.r || h.excess(p[0], p[1]) <= 0.0 {
            continue;
        }
        match on_line(c, h, hps, &order[..i], bx) {
            Ok((q, other)) => {
                p = q;
                active = [h.slot, other];
            }
            Err(slots) => return Lp::Infeasible { slots },
        }
    }
    Lp::Optimal { p, active }
}

/// The 1-D LP on the line of `h`: maximise `c·p` over the box and the earlier half-planes.
/// Returns the point and the slot bounding it on the line, or the conflicting slots.
fn on_line(
    c: [f64; 2],
    h: &HalfPlane,
    hps: &[HalfPlane],
    prior: &[u16],
    bx: &Box2,
) -> Result<([f64; 2], u32), [u32; 3]> {
    let n2 = h.ax * h.ax + h.ay * h.ay;
    if n2 == 0.0 {
        return Err([h.slot, NONE, NONE]); // 0 ≤ r with r < 0
    }
    let p0 = [h.ax * h.r / n2, h.ay * h.r / n2];
    let d = [-h.ay, h.ax];
    let (mut tlo, mut thi, mut slo, mut shi) = (f64::NEG_INFINITY, f64::INFINITY, NONE, NONE);
    for i in 0..2 {
        let (slot_lo, slot_hi) = if i == 0 { (BOX_X_LO, BOX_X_HI) } else { (BOX_Y_LO, BOX_Y_HI) };
        if d[i] == 0.0 {
            let slack = REL_TOL * (p0[i].abs() + bx.lo[i].abs().max(bx.hi[i].abs()));
            if p0[i] < bx.lo[i] - slack {
                return Err([h.slot, slot_lo, NONE]);
            }
            if p0[i] > bx.hi[i] + slack {
                return Err([h.slot, slot_hi, NONE]);
            }
            continue;
        }
        let (t1, t2) = ((bx.lo[i] - p0[i]) / d[i], (bx.hi[i] - p0[i]) / d[i]);
        let ((ta, sa), (tb, sb)) =
            if d[i] > 0.0 { ((t1, slot_lo), (t2, slot_hi)) } else { ((t2, slot_hi), (t1, slot_lo)) };
        if ta > tlo {
            (tlo, slo) = (ta, sa);
        }
        if tb < thi {
            (thi, shi) = (tb, sb);
        }
    }
    let dn = d[0].abs() + d[1].abs();
    for &j in prior {
        let g = &hps[j as usize];
        let sd = g.ax * d[0] + g.ay * d[1];
        let (u, v) = (g.ax * p0[0], g.ay * p0[1]);
        let rem = g.r - u - v;
        if sd.abs() <= 1e-14 * (g.ax.abs() + g.ay.abs()) * dn {
            // parallel to h: either always satisfied on the line or never
            if rem < -REL_TOL * (u.abs() + v.abs() + g.r.abs()) {
                return Err([h.slot, g.slot, NONE]);
            }
            continue;
        }
        let t = rem / sd;
        if sd > 0.0 {
            if t < thi {
                (thi, shi) = (t, g.slot);
            }
        } else if t > tlo {
            (tlo, slo) = (t, g.slot);
        }
    }
    if tlo > thi {
        // empty unless the gap is rounding: compare in units of the point's magnitude
        let scale = (p0[0].abs() + p0[1].abs()) / dn + tlo.abs().max(thi.abs());
        if tlo - thi > REL_TOL * 4.0 * scale {
            return Err([h.slot, slo, shi]);
        }
        let t = 0.5 * (tlo + thi);
        return Ok(([p0[0] + t * d[0], p0[1] + t * d[1]], shi));
    }
    let cd = c[0] * d[0] + c[1] * d[1];
    let (t, s) = if cd >= 0.0 { (thi, shi) } else { (tlo, slo) };
    Ok(([p0[0] + t * d[0], p0[1] + t * d[1]], s))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hp(ax: f64, ay: f64, r: f64, slot: u32) -> HalfPlane {
        HalfPlane { ax, ay, r, slot }
    }

    const UNIT: Box2 = Box2 { lo: [0.0, 0.0], hi: [10.0, 10.0] };

    #[test]
    fn vertex_of_two_lines_is_found_in_any_order() {
        // x + y ≤ 4, x − y ≤ 1: max x at (2.5, 1.5)
        let hps = [hp(1.0, 1.0, 4.0, 0), hp(1.0, -1.0, 1.0, 1)];
        for order in [[0u16, 1], [1, 0]] {
            match maximize([1.0, 0.0], &hps, &order, &UNIT) {
                Lp::Optimal { p, .. } => {
                    assert!((p[0] - 2.5).abs() < 1e-14 && (p[1] - 1.5).abs() < 1e-14, "{p:?}");
                }
                other => panic!("{other:?}"),
            }
        }
    }

    #[test]
    fn infeasibility_names_a_conflicting_subset() {
        // x + y ≤ 1 and x + y ≥ 3 (as −x − y ≤ −3)
        let hps = [hp(1.0, 1.0, 1.0, 7), hp(-1.0, -1.0, -3.0, 9)];
        match maximize([0.0, 1.0], &hps, &[0, 1], &UNIT) {
            Lp::Infeasible { slots } => {
                assert!(slots.contains(&7) && slots.contains(&9), "{slots:?}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn box_limits_the_optimum_when_no_line_binds() {
        let hps = [hp(1.0, 1.0, 100.0, 0)];
        assert_eq!(
            maximize([-1.0, 1.0], &hps, &[0], &UNIT),
            Lp::Optimal { p: [0.0, 10.0], active: [BOX_X_LO, BOX_Y_HI] }
        );
    }

    #[test]
    fn minimum_matches_dense_enumeration_on_random_polygons() {
        // compare with the best of all pairwise line/box intersections that are feasible
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..300 {
            let n = 6;
            let hps: Vec<HalfPlane> = (0..n).map(|i| hp(rnd(), rnd(), 3.0 + 4.0 * rnd(), i as u32)).collect();
            let c = [rnd(), rnd()];
            let order: Vec<u16> = (0..n as u16).collect();
            let mut lines: Vec<(f64, f64, f64)> = hps.iter().map(|h| (h.ax, h.ay, h.r)).collect();
            lines.extend([(1.0, 0.0, 0.0), (1.0, 0.0, 10.0), (0.0, 1.0, 0.0), (0.0, 1.0, 10.0)]);
            let inside = |x: f64, y: f64| {
                (-1e-9..=10.0 + 1e-9).contains(&x)
                    && (-1e-9..=10.0 + 1e-9).contains(&y)
                    && hps.iter().all(|h| h.ax * x + h.ay * y <= h.r + 1e-9)
            };
            let mut best = f64::NEG_INFINITY;
            for (i, l1) in lines.iter().enumerate() {
                for l2 in &lines[i + 1..] {
                    let det = l1.0 * l2.1 - l1.1 * l2.0;
                    if det.abs() < 1e-12 {
                        continue;
                    }
                    let x = (l1.2 * l2.1 - l1.1 * l2.2) / det;
                    let y = (l1.0 * l2.2 - l1.2 * l2.0) / det;
                    if inside(x, y) {
                        best = best.max(c[0] * x + c[1] * y);
                    }
                }
            }
            match maximize(c, &hps, &order, &UNIT) {
                Lp::Optimal { p, .. } => {
                    assert!(inside(p[0], p[1]), "{p:?}");
                    assert!((c[0] * p[0] + c[1] * p[1] - best).abs() < 1e-9, "{} vs {best}", c[0] * p[0] + c[1] * p[1]);
                }
                Lp::Infeasible { .. } => assert_eq!(best, f64::NEG_INFINITY),
            }
        }
    }
}

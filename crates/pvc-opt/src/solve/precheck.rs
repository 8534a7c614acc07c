//! Located infeasibilities found without a solver: constant rows out of bounds, speed limits
//! that admit no speed, boundary speeds above the limits or with no admissible `a`.

use crate::error::SolveError;
use crate::rows::{GridRows, RowLabel};

/// Located infeasibilities found without a solver.
pub(super) fn precheck(rows: &GridRows, b0: f64, bn: f64) -> Result<(), SolveError> {
    let n = rows.intervals();
    for (k, &sk) in rows.s.iter().enumerate() {
        for r in rows.node(k) {
            if r.m == 0.0 && r.c == 0.0 && r.d == 0.0 && !(r.lo <= r.g && r.g <= r.hi) {
                let reason = format!("the row does not depend on the motion and its value {} lies outside [{}, {}] (e.g. gravity beyond the torque bound)", r.g, r.lo, r.hi);
                return Err(SolveError::Infeasible { s: sk, index: k, label: Some(r.label), reason });
            }
            if r.m == 0.0 && r.d == 0.0 && r.c != 0.0 {
                let (lo, hi) = b_range(r.c, r.g, r.lo, r.hi);
                if hi < 0.0 || lo > hi {
                    return Err(SolveError::Infeasible {
                        s: sk,
                        index: k,
                        label: Some(r.label),
                        reason: "no speed satisfies this limit".into(),
                    });
                }
            }
        }
    }
    for (k, cap) in rows.chord_caps.iter().enumerate() {
        if let Some(c) = cap.filter(|c| c.b < 0.0) {
            let cut = &rows.chords(c.interval)[c.cut];
            return Err(SolveError::Infeasible {
                s: cut.s,
                index: k,
                label: Some(cut.label),
                reason: format!("no speed satisfies this limit at s = {} (between the nodes)", cut.s),
            });
        }
    }
    for (k, bk, name) in [(0, b0, "start"), (n, bn, "end")] {
        end_node_check(rows, k, bk, name)?;
    }
    Ok(())
}

/// `b`-interval of `lo ≤ c b + g ≤ hi` (`c ≠ 0`).
fn b_range(c: f64, g: f64, lo: f64, hi: f64) -> (f64, f64) {
    let (x, y) = ((lo - g) / c, (hi - g) / c);
    if c > 0.0 {
        (x, y)
    } else {
        (y, x)
    }
}

/// At a fixed end `b` is given: the boundary speed must respect the `b`-only rows of the
/// node and of the adjacent interval, and some `a` must satisfy every row.
fn end_node_check(rows: &GridRows, k: usize, bk: f64, name: &str) -> Result<(), SolveError> {
    let sk = rows.s[k];
    let infeasible =
        |label: Option<RowLabel>, reason: String| Err(SolveError::Infeasible { s: sk, index: k, label, reason });
    let (mut alo, mut ahi) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut lo_row, mut hi_row) = (None, None);
    for r in rows.node(k) {
        let v = r.c * bk + r.d * bk.sqrt() + r.g;
        if r.m == 0.0 {
            let slack = 1e-12 * v.abs().max(1.0);
            if v < r.lo - slack || v > r.hi + slack {
                let what = if r.is_b_only() {
                    "the boundary speed breaks this limit"
                } else {
                    "no acceleration satisfies this row at the boundary speed"
                };
                return infeasible(
                    Some(r.label),
                    format!("{what} at the {name} (value {v}, bounds [{}, {}])", r.lo, r.hi),
                );
            }
            continue;
        }
        let (x, y) = ((r.lo - v) / r.m, (r.hi - v) / r.m);
        let (l, h) = if r.m > 0.0 { (x, y) } else { (y, x) };
        if l > alo {
            alo = l;
            lo_row = Some(r.label);
        }
        if h < ahi {
            ahi = h;
            hi_row = Some(r.label);
        }
    }
    if alo > ahi + 1e-12 * alo.abs().max(ahi.abs()) {
        let row = |r: Option<RowLabel>| r.map_or_else(|| "none".to_string(), |l| l.to_string());
        return infeasible(
            lo_row.or(hi_row),
            format!(
                "no path acceleration satisfies every row at the {name} speed (rows {} and {} conflict)",
                row(lo_row),
                row(hi_row)
            ),
        );
    }
    if let Some(c) = rows.chord_caps[k].filter(|c| bk > c.b * (1.0 + 1e-12)) {
        let cut = &rows.chords(c.interval)[c.cut];
        return infeasible(
            Some(cut.label),
            format!(
                "the {name} speed ṡ = {} 1/s is above the velocity limit ({} 1/s, held between the nodes up to s = {}) next to s = {sk}",
                bk.sqrt(),
                c.b.max(0.0).sqrt(),
                cut.s
            ),
        );
    }
    Ok(())
}

//! The smoothing stage (thesis §4.3): with `T ≤ (1+ε)·T*`, minimise
//! `w_a · R_a / R_a* + w_τ · R_τ / R_τ*`, where `R_a = Σ_k (a_{k+1} − a_k)²` and
//! `R_τ = Σ_k Σ_j (τ̂_j(k+1) − τ̂_j(k))²` (`τ̂` the `Input` rows at the nodes, evaluated with
//! the node table `v2`, mapped from `[lo, hi]` to `[−1, 1]`), and `R*` the time-optimal
//! solution's values (so the weights are relative, whatever the units). The thesis's
//! integrand `der(sdd)² + Σ der(tau_i)²` is the same measure on its grid. `√b` inside `τ`
//! is replaced by its tangent at the time-optimal solution, so the objective is quadratic.

use std::collections::BTreeMap;

use crate::rows::{GridRows, RowKind};
use crate::socp::Quadratic;

/// Indices (within a node) of the `Input` rows, and their affine maps to `[−1, 1]`:
/// `(row index, mid, half)`, `τ̂ = (τ − mid)/half`.
pub(crate) fn input_rows(rows: &GridRows) -> Vec<(usize, f64, f64)> {
    if rows.s.is_empty() {
        return Vec::new();
    }
    rows.node(0)
        .iter()
        .enumerate()
        .filter(|(_, r)| r.label.kind == RowKind::Input)
        .map(|(i, r)| {
            if r.lo.is_finite() && r.hi.is_finite() {
                (i, 0.5 * (r.hi + r.lo), 0.5 * (r.hi - r.lo))
            } else {
                (i, 0.0, 1.0)
            }
        })
        .collect()
}

/// `v2` at node `k` as a linear form in `b` (node → coefficient).
fn v2_form(s: &[f64], k: usize) -> Vec<(usize, f64)> {
    let n = s.len() - 1;
    let a_form = |i: usize| {
        let ds2 = 2.0 * (s[i + 1] - s[i]);
        [(i, -1.0 / ds2), (i + 1, 1.0 / ds2)]
    };
    if k == 0 {
        a_form(0).to_vec()
    } else if k == n {
        a_form(n - 1).to_vec()
    } else {
        let (l, r) = (a_form(k - 1), a_form(k));
        l.iter().chain(r.iter()).map(|&(i, v)| (i, 0.5 * v)).collect()
    }
}

/// `τ̂_j(k)` as a linear form plus constant.
fn tau_form(rows: &GridRows, lin: &[f64], k: usize, ri: usize, mid: f64, half: f64) -> (BTreeMap<usize, f64>, f64) {
    let r = rows.node(k)[ri];
    let n = rows.intervals();
    let mut form = BTreeMap::new();
    for (i, v) in v2_form(&rows.s, k) {
        *form.entry(i).or_insert(0.0) += r.m * v / half;
    }
    *form.entry(k).or_insert(0.0) += r.c / half;
    let mut c0 = (r.g - mid) / half;
    if r.d != 0.0 {
        let rt = lin[k].max(0.0).sqrt();
        if k == 0 || k == n || rt == 0.0 {
            c0 += r.d * rt / half;
        } else {
            c0 += r.d * rt / 2.0 / half;
            *form.entry(k).or_insert(0.0) += r.d / (2.0 * rt) / half;
        }
    }
    (form, c0)
}

fn push(q: &mut Quadratic, form: &BTreeMap<usize, f64>, c0: f64, w: f64) {
    let first = form.keys().next().copied().unwrap_or(0);
    let mut l = [0.0; 4];
    for (&i, &v) in form {
        if i - first < 4 {
            l[i - first] += v;
        }
    }
    q.terms.push((first, l, c0, w));
}

/// The stage's objective terms with weights `w_a / R_a*`, `w_τ / R_τ*` (`R*` from the
/// time-optimal `b`; a zero `R*` counts as 1). `lin` is the tangent point for `√b` in `τ`.
pub(crate) fn objective(rows: &GridRows, lin: &[f64], b_opt: &[f64], w_a: f64, w_tau: f64) -> Quadratic {
    let n = rows.intervals();
    let inputs = input_rows(rows);
    let mut q = Quadratic::default();
    let mut acc = Quadratic::default();
    for k in 0..n.saturating_sub(1) {
        let mut form = BTreeMap::new();
        let (d0, d1) = (2.0 * (rows.s[k + 1] - rows.s[k]), 2.0 * (rows.s[k + 2] - rows.s[k + 1]));
        form.insert(k, 1.0 / d0);
        form.insert(k + 1, -1.0 / d0 - 1.0 / d1);
        form.insert(k + 2, 1.0 / d1);
        push(&mut acc, &form, 0.0, 1.0);
    }
    let mut tau = Quadratic::default();
    for &(ri, mid, half) in &inputs {
        for k in 0..n {
            let (f1, c1) = tau_form(rows, lin, k + 1, ri, mid, half);
            let (f0, c0) = tau_form(rows, lin, k, ri, mid, half);
            let mut form = f1;
            for (i, v) in f0 {
                *form.entry(i).or_insert(0.0) -= v;
            }
            push(&mut tau, &form, c1 - c0, 1.0);
        }
    }
    let value = |quad: &Quadratic| -> f64 {
        quad.terms
            .iter()
            .map(|&(first, l, l0, _)| {
                let v: f64 =
                    l.iter().enumerate().map(|(o, &c)| if first + o <= n { c * b_opt[first + o] } else { 0.0 }).sum();
                (v + l0).powi(2)
            })
            .sum()
    };
    let norm = |v: f64| if v > 0.0 { v } else { 1.0 };
    let (wa, wt) = (w_a / norm(value(&acc)), w_tau / norm(value(&tau)));
    q.terms.extend(acc.terms.into_iter().map(|(f, l, c, _)| (f, l, c, wa)));
    q.terms.extend(tau.terms.into_iter().map(|(f, l, c, _)| (f, l, c, wt)));
    q
}

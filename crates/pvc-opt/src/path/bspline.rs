//! Least-squares cubic B-spline on given breakpoints, and its conversion to the piecewise
//! polynomial layout of [`CubicSpline`] — the numerical core of [`super::fit`].
//!
//! Knot vector: the breakpoints `0 = b_0 < … < b_S = 1` with the ends repeated four times,
//! `t = [0, 0, 0, b_0, …, b_S, 1, 1, 1]`, so there are `S + 3` cubic B-splines and the spline
//! is C2 at every interior breakpoint. The observation matrix has four nonzeros per sample
//! (the B-splines alive on its span); it is triangularised row by row with Givens rotations
//! into a band of width 4 (Dierckx, *Curve and Surface Fitting with Splines*, 1993, §4.1 —
//! the scheme of FITPACK's `fpcurf`). That is a QR factorisation: no normal equations, whose
//! condition number would be squared. Cost O(samples · 16 + S), memory O(S) besides the
//! samples; all joints share one factorisation (only the right-hand sides differ).

use super::{CubicSpline, PathError};

/// Cubic B-spline basis values at `x` on knot span `k` (`t[k] ≤ x < t[k+1]`, or `x = t[k+1]`
/// on the last span), degree `p ≤ 3`: `out[r]` is `N_{k-p+r, p}(x)`, `r = 0 … p`
/// (de Boor's recurrence, as in Piegl & Tiller, *The NURBS Book*, A2.2).
fn basis(t: &[f64], k: usize, p: usize, x: f64, out: &mut [f64; 4]) {
    let (mut left, mut right) = ([0.0; 4], [0.0; 4]);
    out[0] = 1.0;
    for j in 1..=p {
        left[j] = x - t[k + 1 - j];
        right[j] = t[k + j] - x;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = out[r] / (right[r + 1] + left[j - r]);
            out[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        out[j] = saved;
    }
}

/// The clamped knot vector of the breakpoints.
fn knot_vector(breaks: &[f64]) -> Vec<f64> {
    let (first, last) = (breaks[0], breaks[breaks.len() - 1]);
    let mut t = vec![first; 3];
    t.extend_from_slice(breaks);
    t.extend_from_slice(&[last; 3]);
    t
}

/// Upper-triangular band `R` (row `r`: entries at columns `r … r+3`) and `Qᵀ y` of the
/// least-squares problem, built by Givens rotations.
struct BandQr {
    r: Vec<[f64; 4]>,
    z: Vec<f64>,
    dof: usize,
}

impl BandQr {
    fn new(nb: usize, dof: usize) -> Self {
        Self { r: vec![[0.0; 4]; nb], z: vec![0.0; nb * dof], dof }
    }

    /// Rotates one observation row (basis values `a` at columns `first … first+3`, targets
    /// `y`) into the triangle. Rows must arrive in non-decreasing `first`, so that the rows
    /// of `R` below `first` hold nothing beyond column `first + 3` (no fill-in).
    fn add_row(&mut self, first: usize, mut a: [f64; 4], y: &mut [f64]) {
        let dof = self.dof;
        for c in 0..4 {
            if a[c] == 0.0 {
                continue;
            }
            let col = first + c;
            let row = &mut self.r[col];
            let rho = row[0].hypot(a[c]);
            let (cos, sin) = (row[0] / rho, a[c] / rho);
            row[0] = rho;
            for l in 1..4 - c {
                let (x, w) = (row[l], a[c + l]);
                row[l] = cos * x + sin * w;
                a[c + l] = cos * w - sin * x;
            }
            let z = &mut self.z[col * dof..(col + 1) * dof];
            for (zj, yj) in z.iter_mut().zip(y.iter_mut()) {
                let (x, w) = (*zj, *yj);
                *zj = cos * x + sin * w;
                *yj = cos * w - sin * x;
            }
        }
    }

    /// Back substitution: B-spline coefficients, `nb × dof` row-major.
    fn solve(&self) -> Result<Vec<f64>, PathError> {
        let (nb, dof) = (self.r.len(), self.dof);
        let scale = self.r.iter().map(|row| row[0]).fold(0.0, f64::max);
        let mut c = vec![0.0; nb * dof];
        for i in (0..nb).rev() {
            let pivot = self.r[i][0];
            if pivot.is_nan() || pivot <= 1e-12 * scale {
                return Err(PathError::SingularFit { index: i });
            }
            for j in 0..dof {
                let mut acc = self.z[i * dof + j];
                for l in 1..4.min(nb - i) {
                    acc -= self.r[i][l] * c[(i + l) * dof + j];
                }
                c[i * dof + j] = acc / pivot;
            }
        }
        Ok(c)
    }
}

/// Index of the span `[breaks[i], breaks[i+1])` holding `s`, moving forward from `hint`
/// (samples come in non-decreasing `s`); `s = 1` belongs to the last span.
pub(crate) fn span_from(breaks: &[f64], hint: usize, s: f64) -> usize {
    let last = breaks.len() - 2;
    let mut i = hint.min(last);
    while i < last && s >= breaks[i + 1] {
        i += 1;
    }
    i
}

/// The least-squares cubic spline with breakpoints `breaks` through the samples
/// (`samples` row-major `n × dof`, parameters `s` non-decreasing in `[breaks[0], breaks[S]]`),
/// returned as a [`CubicSpline`]. Every span must hold enough distinct parameters for the
/// problem to be well posed (the caller's job; checked numerically here).
pub(crate) fn least_squares(samples: &[f64], s: &[f64], dof: usize, breaks: &[f64]) -> Result<CubicSpline, PathError> {
    let t = knot_vector(breaks);
    let nb = breaks.len() + 2;
    let mut qr = BandQr::new(nb, dof);
    let (mut span, mut a, mut y) = (0, [0.0; 4], vec![0.0; dof]);
    for (k, &sk) in s.iter().enumerate() {
        span = span_from(breaks, span, sk);
        basis(&t, span + 3, 3, sk, &mut a);
        y.copy_from_slice(&samples[k * dof..(k + 1) * dof]);
        qr.add_row(span, a, &mut y);
    }
    let coef = qr.solve()?;
    let spline = to_piecewise(&t, breaks, &coef, dof);
    // finite samples can still overflow (values near f64::MAX): never hand such a spline on
    if let Some(k) = spline.coeffs().iter().position(|c| !c.is_finite()) {
        return Err(PathError::NonFinite { row: k / (4 * dof), joint: (k / 4) % dof });
    }
    Ok(spline)
}

/// Converts B-spline coefficients (`nb × dof`) to the piecewise-polynomial layout: on each
/// span, `f`, `f'`, `f''`, `f'''` at its left end from the derivative splines, whose
/// coefficients are `p (c_{r+1} − c_r) / (t_{r+p+1} − t_{r+1})` (de Boor, *A Practical Guide
/// to Splines*, ch. X).
fn to_piecewise(t: &[f64], breaks: &[f64], coef: &[f64], dof: usize) -> CubicSpline {
    let d1 = derivative(t, coef, dof, 3);
    let d2 = derivative(&t[1..t.len() - 1], &d1, dof, 2);
    let d3 = derivative(&t[2..t.len() - 2], &d2, dof, 1);
    let spans = breaks.len() - 1;
    let mut coeffs = vec![0.0; spans * dof * 4];
    let (mut b3, mut b2, mut b1) = ([0.0; 4], [0.0; 4], [0.0; 4]);
    for i in 0..spans {
        let (k, x) = (i + 3, breaks[i]);
        basis(t, k, 3, x, &mut b3);
        basis(&t[1..], k - 1, 2, x, &mut b2);
        basis(&t[2..], k - 2, 1, x, &mut b1);
        for j in 0..dof {
            let at = |c: &[f64], first: usize, b: &[f64]| -> f64 {
                b.iter().enumerate().map(|(r, br)| br * c[(first + r) * dof + j]).sum()
            };
            let out = &mut coeffs[(i * dof + j) * 4..(i * dof + j) * 4 + 4];
            out[0] = at(coef, i, &b3);
            out[1] = at(&d1, i, &b2[..3]);
            out[2] = 0.5 * at(&d2, i, &b1[..2]);
            out[3] = d3[i * dof + j] / 6.0;
        }
    }
    CubicSpline::from_checked(breaks.to_vec(), coeffs, dof)
}

/// Coefficients of the derivative of a degree-`p` spline with knots `t` and coefficients `c`.
fn derivative(t: &[f64], c: &[f64], dof: usize, p: usize) -> Vec<f64> {
    let n = c.len() / dof;
    let mut d = vec![0.0; (n - 1) * dof];
    for r in 0..n - 1 {
        let w = p as f64 / (t[r + p + 1] - t[r + 1]);
        for j in 0..dof {
            d[r * dof + j] = w * (c[(r + 1) * dof + j] - c[r * dof + j]);
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use pvc_core::path::PathEval;

    #[test]
    fn basis_is_a_partition_of_unity() {
        let t = knot_vector(&[0.0, 0.2, 0.5, 1.0]);
        let mut b = [0.0; 4];
        for &(k, x) in &[(3, 0.0), (3, 0.1), (4, 0.3), (5, 0.99), (5, 1.0)] {
            basis(&t, k, 3, x, &mut b);
            assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-15, "x = {x}: {b:?}");
            assert!(b.iter().all(|&v| v >= 0.0));
        }
    }

    #[test]
    fn least_squares_reproduces_a_cubic_exactly() {
        // a cubic lies in every cubic spline space: the fit must return it to rounding
        let p = |s: f64| 0.3 - 1.2 * s + 2.0 * s * s - 0.7 * s * s * s;
        let s: Vec<f64> = (0..50).map(|k| k as f64 / 49.0).collect();
        let y: Vec<f64> = s.iter().map(|&x| p(x)).collect();
        let sp = least_squares(&y, &s, 1, &[0.0, 0.3, 0.45, 1.0]).unwrap();
        let (mut q, mut dq, mut ddq) = ([0.0], [0.0], [0.0]);
        for &x in &[0.0, 0.2, 0.3, 0.44, 0.8, 1.0] {
            sp.eval(x, &mut q, &mut dq, &mut ddq);
            assert!((q[0] - p(x)).abs() < 1e-13, "f({x})");
            assert!((dq[0] - (-1.2 + 4.0 * x - 2.1 * x * x)).abs() < 1e-12, "f'({x})");
            assert!((ddq[0] - (4.0 - 4.2 * x)).abs() < 1e-11, "f''({x})");
        }
    }
}

//! The tridiagonal solve behind the interpolating spline (Thomas algorithm, O(m)).
//!
//! No pivoting: every system built in [`super::spline`] is strictly diagonally dominant by
//! rows (checked in the comments there), for which elimination without pivoting is stable
//! and never meets a zero pivot.

/// Solves `A x = rhs` in place for the tridiagonal `A` with sub-diagonal `sub` (`sub[0]`
/// unused), diagonal `diag` and super-diagonal `sup` (`sup[n-1]` unused). `work` is scratch
/// of the same length. All slices have length `n`.
pub(crate) fn solve_in_place(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &mut [f64], work: &mut [f64]) {
    let n = rhs.len();
    if n == 0 {
        return;
    }
    // forward sweep: work[i] = modified super-diagonal, rhs[i] = modified right-hand side
    let mut pivot = diag[0];
    work[0] = sup[0] / pivot;
    rhs[0] /= pivot;
    for i in 1..n {
        pivot = diag[i] - sub[i] * work[i - 1];
        work[i] = if i + 1 < n { sup[i] / pivot } else { 0.0 };
        rhs[i] = (rhs[i] - sub[i] * rhs[i - 1]) / pivot;
    }
    for i in (0..n - 1).rev() {
        rhs[i] -= work[i] * rhs[i + 1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_diagonally_dominant_system_to_rounding() {
        let sub = [0.0, 1.0, -2.0, 0.5];
        let diag = [4.0, 5.0, 6.0, 3.0];
        let sup = [1.0, 2.0, 1.5, 0.0];
        let x = [1.0, -2.0, 3.0, 0.25];
        let mut rhs: Vec<f64> = (0..4)
            .map(|i| {
                let left = if i > 0 { sub[i] * x[i - 1] } else { 0.0 };
                let right = if i < 3 { sup[i] * x[i + 1] } else { 0.0 };
                left + diag[i] * x[i] + right
            })
            .collect();
        let mut work = [0.0; 4];
        solve_in_place(&sub, &diag, &sup, &mut rhs, &mut work);
        for i in 0..4 {
            assert!((rhs[i] - x[i]).abs() < 1e-14, "x[{i}] = {} vs {}", rhs[i], x[i]);
        }
    }
}

//! Sparse assembly for Clarabel: rows pushed in order, compressed by column; the quadratic
//! objective of the smoothing stage.

use clarabel::algebra::CscMatrix;

use super::Quadratic;

pub(super) struct Entries {
    pub(super) rows: usize,
    pub(super) trip: Vec<(usize, usize, f64)>,
    pub(super) rhs: Vec<f64>,
}

impl Entries {
    pub(super) fn push_row(&mut self, cols: &[(usize, f64)], rhs: f64) {
        for &(c, v) in cols {
            if v != 0.0 {
                self.trip.push((self.rows, c, v));
            }
        }
        self.rhs.push(rhs);
        self.rows += 1;
    }

    /// Column-compressed from entries pushed in row order (counting sort: O(nnz), and the
    /// row indices of every column come out ascending).
    pub(super) fn csc(&self, ncols: usize) -> CscMatrix<f64> {
        let mut colptr = vec![0usize; ncols + 1];
        for &(_, c, _) in &self.trip {
            colptr[c + 1] += 1;
        }
        for c in 0..ncols {
            colptr[c + 1] += colptr[c];
        }
        let mut next = colptr.clone();
        let mut rowval = vec![0usize; self.trip.len()];
        let mut nzval = vec![0.0; self.trip.len()];
        for &(r, c, v) in &self.trip {
            rowval[next[c]] = r;
            nzval[next[c]] = v;
            next[c] += 1;
        }
        CscMatrix::new(self.rows, ncols, colptr, rowval, nzval)
    }
}

/// `P` (upper triangle, CSC) and `q` of `Σ w (l·b + l0)²` in the scaled variables `β`:
/// `½ βᵀPβ + qᵀβ` with `P = 2 Σ w l̂ l̂ᵀ`, `q = 2 Σ w l0 l̂` (`l̂` = `l` times `σ`, end nodes
/// folded into `l0`).
pub(super) fn quadratic_csc(quad: &Quadratic, n: usize, sigma: &[f64], q: &mut [f64]) -> CscMatrix<f64> {
    const BAND: usize = 4;
    let nb = n - 1;
    let mut band = vec![[0.0f64; BAND]; nb]; // band[i][o] = P[i][i+o]
    let mut idx: Vec<(usize, f64)> = Vec::with_capacity(4);
    for &(first, l, l0, w) in &quad.terms {
        idx.clear();
        let mut c0 = l0;
        for (o, &v) in l.iter().enumerate() {
            let node = first + o;
            if v == 0.0 || node > n {
                continue;
            }
            if node == 0 || node == n {
                c0 += v * sigma[node];
            } else {
                idx.push((node - 1, v * sigma[node]));
            }
        }
        for &(i, vi) in &idx {
            q[i] += 2.0 * w * c0 * vi;
            for &(j, vj) in &idx {
                if j >= i && j - i < BAND {
                    band[i][j - i] += 2.0 * w * vi * vj;
                }
            }
        }
    }
    // column j holds rows j-3..=j
    let mut colptr = vec![0usize; 3 * n - 1];
    let (mut rowval, mut nzval) = (Vec::with_capacity(nb * BAND), Vec::with_capacity(nb * BAND));
    for j in 0..nb {
        for i in j.saturating_sub(BAND - 1)..=j {
            let v = band[i][j - i];
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr[j + 1] = rowval.len();
    }
    for j in nb..(3 * n - 2) {
        colptr[j + 1] = rowval.len();
    }
    CscMatrix::new(3 * n - 2, 3 * n - 2, colptr, rowval, nzval)
}

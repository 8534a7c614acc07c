//! A user's own constraint rows `lo ≤ m·s̈ + c·ṡ² + d·ṡ + g ≤ hi`, given per joint on a grid
//! `s` and interpolated linearly in `s` between its points (held constant outside): from a
//! CSV file (`kind = "user_rows"`) or from arrays (Python's `pvc.GridConstraint`), one type.
//!
//! Units are the state's: `s̈` and `ṡ²` in 1/s², `ṡ` in 1/s; `g`, `lo`, `hi` in the row's
//! own unit, `m`, `c` in that unit per 1/s², `d` per 1/s.

use std::path::Path;

use pvc_opt::rows::{Constraint, PathPoint, Row, RowKind, RowLabel};

use crate::error::{read_text, SpecError};

/// Most grid points of a user-rows table (memory: 6 coefficients per point and joint).
pub const MAX_POINTS: usize = 1_000_000;

/// The coefficient names of one joint, in the order of the CSV columns.
pub const COEFFICIENTS: [&str; 6] = ["m", "c", "d", "g", "lo", "hi"];

/// Why a user-rows table was refused (joints 1-based, grid points 1-based).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum UserRowsError {
    /// Fewer than two grid points, or more than [`MAX_POINTS`].
    #[error("{0} grid points; need between 2 and {MAX_POINTS}")]
    Points(usize),
    /// `s` not strictly increasing, or not finite.
    #[error("s is not strictly increasing and finite at grid point {point} (s = {s})")]
    Grid {
        /// Grid point, 1-based.
        point: usize,
        /// Its `s`.
        s: f64,
    },
    /// A table whose size is not `points × joints`.
    #[error("{what} has {found} values, expected {expected} (grid points × joints)")]
    Shape {
        /// Which coefficient.
        what: &'static str,
        /// Values expected.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// A NaN or infinite coefficient.
    #[error("{what} of q{joint} is {value} at s = {s}, not a finite number")]
    NonFinite {
        /// Which coefficient.
        what: &'static str,
        /// Joint, 1-based.
        joint: usize,
        /// Where.
        s: f64,
        /// The value.
        value: f64,
    },
    /// `lo ≥ hi` (or NaN) somewhere.
    #[error("q{joint} at s = {s}: lower bound {lo} is not below upper bound {hi}")]
    Bounds {
        /// Joint, 1-based.
        joint: usize,
        /// Where.
        s: f64,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
}

/// Rows given on a grid; see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct UserRows {
    s: Vec<f64>,
    n: usize,
    /// Per grid point, per joint: `[m, c, d, g, lo, hi]`.
    coeffs: Vec<[f64; 6]>,
    kind: RowKind,
}

impl UserRows {
    /// From the grid `s` and the tables `m, c, d, g, lo, hi`, each `s.len() × n` row-major.
    /// `lo` may be `−∞` and `hi` `+∞`; everything else finite.
    pub fn new(s: Vec<f64>, n: usize, tables: [&[f64]; 6], kind: RowKind) -> Result<Self, UserRowsError> {
        let points = s.len();
        if !(2..=MAX_POINTS).contains(&points) {
            return Err(UserRowsError::Points(points));
        }
        if let Some(k) = (0..points).find(|&k| !s[k].is_finite() || (k > 0 && s[k] <= s[k - 1])) {
            return Err(UserRowsError::Grid { point: k + 1, s: s[k] });
        }
        for (t, what) in tables.iter().zip(COEFFICIENTS) {
            if t.len() != points * n || n == 0 {
                return Err(UserRowsError::Shape { what, expected: points * n, found: t.len() });
            }
        }
        let mut coeffs = Vec::with_capacity(points * n);
        for i in 0..points * n {
            let c: [f64; 6] = std::array::from_fn(|k| tables[k][i]);
            let (joint, at) = (i % n + 1, s[i / n]);
            if let Some(k) = (0..4).find(|&k| !c[k].is_finite()) {
                return Err(UserRowsError::NonFinite { what: COEFFICIENTS[k], joint, s: at, value: c[k] });
            }
            let (lo, hi) = (c[4], c[5]);
            if lo.is_nan() || hi.is_nan() || lo >= hi || lo == f64::INFINITY || hi == f64::NEG_INFINITY {
                return Err(UserRowsError::Bounds { joint, s: at, lo, hi });
            }
            coeffs.push(c);
        }
        Ok(Self { s, n, coeffs, kind })
    }

    /// The grid the coefficients are given on.
    pub fn grid(&self) -> &[f64] {
        &self.s
    }

    /// Joints.
    pub fn joints(&self) -> usize {
        self.n
    }

    fn at(&self, s: f64) -> (usize, f64) {
        let last = self.s.len() - 1;
        let s = if s.is_nan() { self.s[0] } else { s.clamp(self.s[0], self.s[last]) };
        let i = self.s.partition_point(|&x| x <= s).saturating_sub(1).min(last - 1);
        (i, (s - self.s[i]) / (self.s[i + 1] - self.s[i]))
    }
}

impl Constraint for UserRows {
    fn num_rows(&self) -> usize {
        self.n
    }

    fn rows(&self, point: &PathPoint<'_>, out: &mut Vec<Row>) {
        let (i, t) = self.at(point.s);
        for j in 0..self.n {
            let (p, q) = (&self.coeffs[i * self.n + j], &self.coeffs[(i + 1) * self.n + j]);
            let l = |k: usize| p[k] + t * (q[k] - p[k]);
            // an infinite bound at one end: take the tighter (finite) one, never inf - inf
            let lo = if p[4].is_finite() && q[4].is_finite() { l(4) } else { p[4].max(q[4]) };
            let hi = if p[5].is_finite() && q[5].is_finite() { l(5) } else { p[5].min(q[5]) };
            out.push(Row { m: l(0), c: l(1), d: l(2), g: l(3), lo, hi, label: RowLabel { kind: self.kind, joint: j } });
        }
    }

    fn dof(&self) -> Option<usize> {
        Some(self.n)
    }

    fn name(&self) -> &str {
        "user rows"
    }
}

/// The CSV header of a table for `n` joints: `s`, then `m_q1…m_qn`, `c_q1…`, …, `hi_q1…`.
pub fn csv_header(n: usize) -> Vec<String> {
    let mut names = vec!["s".to_string()];
    for c in COEFFICIENTS {
        names.extend((1..=n).map(|j| format!("{c}_q{j}")));
    }
    names
}

/// Reads a user-rows CSV (header [`csv_header`]; `lo`, `hi` may be `-inf`, `inf`).
pub fn read_csv(file: &Path, kind: RowKind) -> Result<UserRows, SpecError> {
    let csv_err = |message: String| SpecError::Csv { file: file.to_path_buf(), message };
    let text = read_text(file, "user rows CSV")?;
    let header = |columns: usize| {
        if columns < 7 || !(columns - 1).is_multiple_of(6) {
            return Err(format!("{columns} columns; expected s and 6 per joint (m, c, d, g, lo, hi)"));
        }
        Ok(csv_header((columns - 1) / 6))
    };
    let table = crate::csv_table::parse(&text, header, false).map_err(csv_err)?;
    let (cols, n) = (table.columns, (table.columns - 1) / 6);
    let rows = table.rows();
    let col = |c: usize| -> Vec<f64> { (0..rows).map(|r| table.data[r * cols + c]).collect() };
    let s = col(0);
    // coefficient k of joint j is column 1 + k n + j; the tables are points × joints
    let per_joint = |k: usize| -> Vec<f64> {
        (0..rows).flat_map(|r| (0..n).map(move |j| r * cols + 1 + k * n + j)).map(|i| table.data[i]).collect()
    };
    let t: Vec<Vec<f64>> = (0..6).map(per_joint).collect();
    UserRows::new(s, n, [&t[0], &t[1], &t[2], &t[3], &t[4], &t[5]], kind).map_err(|e| csv_err(e.to_string()))
}

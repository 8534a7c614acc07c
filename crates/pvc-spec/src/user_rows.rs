//! A user's own constraint rows `lo ≤ m·s̈ + c·ṡ² + d·ṡ + g ≤ hi`, given on a grid `s` and
//! interpolated linearly in `s` between its points (held constant outside): from a CSV file
//! (`kind = "user_rows"`) or from arrays (Python's `pvc.GridConstraint`), one type.
//!
//! By default the table has one row per joint (row `j` is joint `j`'s, kind as given); with
//! [`UserRows::with_joints`] any number of rows, each on one joint or on none (a row on no
//! joint is labelled [`RowKind::User`], `user row k`: e.g. a single `ṡ² ≤ bmax(s)`).
//!
//! The dense check between the grid points (and refinement) evaluates these rows by the same
//! interpolation: it proves the interpolated rows, not the user's model they were sampled from.
//!
//! Units are the state's: `s̈` and `ṡ²` in 1/s², `ṡ` in 1/s; `g`, `lo`, `hi` in the row's
//! own unit, `m`, `c` in that unit per 1/s², `d` per 1/s.

use std::path::Path;

use pvc_opt::rows::{Constraint, PathPoint, Row, RowKind, RowLabel};

use crate::error::{read_csv_text, SpecError};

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
    #[error("{what} of {row} is {value} at s = {s}, not a finite number")]
    NonFinite {
        /// Which coefficient.
        what: &'static str,
        /// The row: its joint (`q2`) or, on no joint, its number (`row 3`).
        row: String,
        /// Where.
        s: f64,
        /// The value.
        value: f64,
    },
    /// `lo ≥ hi` (or NaN) somewhere.
    #[error("{row} at s = {s}: lower bound {lo} is not below upper bound {hi}")]
    Bounds {
        /// The row: its joint (`q2`) or, on no joint, its number (`row 3`).
        row: String,
        /// Where.
        s: f64,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
    /// A kind that belongs to no joint ([`RowKind::has_joint`]): pvc's own (the tool's), or
    /// `user`, which [`UserRows::with_joints`] gives the rows on no joint.
    #[error("row kind `{0}` is not for a user's rows on a joint (input, velocity, acceleration or other; rows on no joint are `user`)")]
    Kind(RowKind),
    /// A joint list whose length is not the number of rows.
    #[error("{found} joints given for {expected} rows (one per row, or none for a row on no joint)")]
    Joints {
        /// Rows of the table.
        expected: usize,
        /// Joints given.
        found: usize,
    },
}

/// Rows given on a grid; see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct UserRows {
    s: Vec<f64>,
    n: usize,
    /// Per grid point, per row: `[m, c, d, g, lo, hi]`.
    coeffs: Vec<[f64; 6]>,
    /// Per row, its label.
    labels: Vec<RowLabel>,
    /// One row per joint, in joint order (the default layout): the path must have `n` joints.
    per_joint: bool,
}

/// `q2` for a row on joint index 1, `row 3` for the third row on no joint.
fn row_name(label: &RowLabel, row: usize) -> String {
    match label.joint() {
        Some(j) => format!("q{}", j + 1),
        None => format!("row {}", row + 1),
    }
}

impl UserRows {
    /// From the grid `s` and the tables `m, c, d, g, lo, hi`, each `s.len() × n` row-major,
    /// one row per joint (row `j` on joint `j`, of `kind`). `lo` may be `−∞` and `hi` `+∞`;
    /// everything else finite.
    pub fn new(s: Vec<f64>, n: usize, tables: [&[f64]; 6], kind: RowKind) -> Result<Self, UserRowsError> {
        if !kind.has_joint() {
            return Err(UserRowsError::Kind(kind));
        }
        let labels: Vec<RowLabel> = (0..n).map(|joint| RowLabel { kind, joint }).collect();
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
            let (row, at) = (|| row_name(&labels[i % n], i % n), s[i / n]);
            if let Some(k) = (0..4).find(|&k| !c[k].is_finite()) {
                return Err(UserRowsError::NonFinite { what: COEFFICIENTS[k], row: row(), s: at, value: c[k] });
            }
            let (lo, hi) = (c[4], c[5]);
            if lo.is_nan() || hi.is_nan() || lo >= hi || lo == f64::INFINITY || hi == f64::NEG_INFINITY {
                return Err(UserRowsError::Bounds { row: row(), s: at, lo, hi });
            }
            coeffs.push(c);
        }
        Ok(Self { s, n, coeffs, labels, per_joint: true })
    }

    /// The same rows, each on the joint `joints[k]` (0-based) or, for `None`, on no joint
    /// (labelled [`RowKind::User`], `user row k+1`); any number of rows on a path of any
    /// number of joints (a joint beyond the path's is refused by the solve).
    pub fn with_joints(mut self, joints: &[Option<usize>]) -> Result<Self, UserRowsError> {
        if joints.len() != self.n {
            return Err(UserRowsError::Joints { expected: self.n, found: joints.len() });
        }
        let kind = self.labels.first().map_or(RowKind::Other, |l| l.kind);
        self.labels = joints
            .iter()
            .enumerate()
            .map(|(k, j)| match j {
                Some(joint) => RowLabel { kind, joint: *joint },
                None => RowLabel { kind: RowKind::User, joint: k },
            })
            .collect();
        self.per_joint = false;
        Ok(self)
    }

    /// The grid the coefficients are given on.
    pub fn grid(&self) -> &[f64] {
        &self.s
    }

    /// Rows per grid point (the joints, in the default layout).
    pub fn rows_per_point(&self) -> usize {
        self.n
    }

    /// The joints the path must have: `Some(n)` in the default layout (one row per joint),
    /// `None` for rows placed by [`with_joints`](Self::with_joints).
    pub fn joints(&self) -> Option<usize> {
        self.per_joint.then_some(self.n)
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
            out.push(Row { m: l(0), c: l(1), d: l(2), g: l(3), lo, hi, label: self.labels[j] });
        }
    }

    fn dof(&self) -> Option<usize> {
        self.joints()
    }

    fn name(&self) -> &str {
        "user rows"
    }
}

/// The CSV header of a table for `n` joints: `s`, then `m_q1…m_qn`, `c_q1…`, …, `hi_q1…`;
/// `numbered` (rows placed by a `joints` list): `m_1…m_n`, … by row.
pub fn csv_header(n: usize, numbered: bool) -> Vec<String> {
    let mut names = vec!["s".to_string()];
    for c in COEFFICIENTS {
        names.extend((1..=n).map(|j| if numbered { format!("{c}_{j}") } else { format!("{c}_q{j}") }));
    }
    names
}

/// Reads a user-rows CSV (header [`csv_header`]; `lo`, `hi` may be `-inf`, `inf`): one row
/// per joint, or with `joints` one row per entry, on that joint (0-based) or on none.
pub fn read_csv(file: &Path, kind: RowKind, joints: Option<&[Option<usize>]>) -> Result<UserRows, SpecError> {
    let csv_err = |message: String| SpecError::Csv { file: file.to_path_buf(), message };
    let text = read_csv_text(file, "user rows CSV")?;
    let header = |columns: usize| {
        let per = if joints.is_some() { "row" } else { "joint" };
        if columns < 7 || !(columns - 1).is_multiple_of(6) {
            return Err(format!("{columns} columns; expected s and 6 per {per} (m, c, d, g, lo, hi)"));
        }
        if let Some(j) = joints.filter(|j| j.len() != (columns - 1) / 6) {
            return Err(format!("{columns} columns: {} rows, but `joints` lists {}", (columns - 1) / 6, j.len()));
        }
        Ok(csv_header((columns - 1) / 6, joints.is_some()))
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
    let rows = UserRows::new(s, n, [&t[0], &t[1], &t[2], &t[3], &t[4], &t[5]], kind);
    let rows = match joints {
        Some(j) => rows.and_then(|r| r.with_joints(j)),
        None => rows,
    };
    rows.map_err(|e| csv_err(e.to_string()))
}

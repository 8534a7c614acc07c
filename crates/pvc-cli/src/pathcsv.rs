//! Reading joint-space paths from CSV: a header `q1,…,qn`, then one row of joint positions
//! (rad) per sample. Lines starting with `#` are comments. Every error names the file's line.

use std::path::Path;

use crate::error::CliError;

/// Samples read from a CSV path file: row-major positions (rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    /// Number of joints (columns).
    pub dof: usize,
    /// `rows × dof` positions, row-major (rad).
    pub data: Vec<f64>,
}

#[cfg(test)]
impl Samples {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.data.len() / self.dof.max(1)
    }
}

/// Reads `file` (see the module docs).
pub fn read(file: &Path) -> Result<Samples, CliError> {
    let text = crate::error::read_text(file, "path CSV")?;
    parse(&text).map_err(|message| CliError::Csv { file: file.to_path_buf(), message })
}

/// Parses CSV text; the error message names the line.
pub fn parse(text: &str) -> Result<Samples, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| format!("cannot read the header: {e}"))?.clone();
    let dof = header.len();
    for (j, name) in header.iter().enumerate() {
        if name != format!("q{}", j + 1) {
            return Err(format!("line 1: header column {} is `{name}`, expected `q{}` (header q1,…,qn)", j + 1, j + 1));
        }
    }
    if dof == 0 {
        return Err("line 1: empty header, expected q1,…,qn".into());
    }
    let mut data = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| format!("{e}"))?;
        let line = record.position().map_or(0, |p| p.line());
        if record.len() != dof {
            return Err(format!("line {line}: {} fields, expected {dof} (q1..q{dof})", record.len()));
        }
        for (j, field) in record.iter().enumerate() {
            let x: f64 =
                field.parse().map_err(|_| format!("line {line}, column q{}: `{field}` is not a number", j + 1))?;
            if !x.is_finite() {
                return Err(format!("line {line}, column q{}: `{field}` is not a finite number", j + 1));
            }
            data.push(x);
        }
    }
    if data.is_empty() {
        return Err("no data rows after the header".into());
    }
    Ok(Samples { dof, data })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_rows_in_order() {
        let s = parse("q1,q2\n0.0,1.0\n# comment\n0.5, 1.5\n").unwrap();
        assert_eq!(s.dof, 2);
        assert_eq!(s.data, vec![0.0, 1.0, 0.5, 1.5]);
        assert_eq!(s.rows(), 2);
    }

    #[test]
    fn a_bad_row_is_reported_with_its_line() {
        let e = parse("q1,q2\n0,1\n0,abc\n").unwrap_err();
        assert!(e.starts_with("line 3, column q2"), "{e}");
        let e = parse("q1,q2\n0,1\n0,1\n0\n").unwrap_err();
        assert!(e.starts_with("line 4:"), "{e}");
        let e = parse("q1,q2\n0,nan\n").unwrap_err();
        assert!(e.contains("line 2") && e.contains("finite"), "{e}");
    }

    #[test]
    fn a_wrong_header_is_refused() {
        let e = parse("a,b\n0,1\n").unwrap_err();
        assert!(e.contains("expected `q1`"), "{e}");
    }
}

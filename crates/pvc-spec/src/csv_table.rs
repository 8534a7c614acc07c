//! A numeric CSV table with a fixed header (`q1,…,qn` for a recording; `s,m_q1,…` for user
//! rows): every field a finite number, every error naming the line and the column.

/// A parsed table: `rows × columns` values, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Columns of the header.
    pub columns: usize,
    /// The values, row-major.
    pub data: Vec<f64>,
}

impl Table {
    /// Number of data rows.
    pub fn rows(&self) -> usize {
        self.data.len() / self.columns.max(1)
    }
}

/// Parses `text` whose header must be `header_for(columns)` for the number of columns it has
/// (`header_for` refuses a count that cannot be); with `finite_only`, `inf` and `nan` are
/// refused too (else the caller checks them). The message of an error names the line.
pub fn parse(
    text: &str,
    header_for: impl Fn(usize) -> Result<Vec<String>, String>,
    finite_only: bool,
) -> Result<Table, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| format!("cannot read the header: {e}"))?.clone();
    let columns = header.len();
    if header.iter().all(str::is_empty) {
        return Err("line 1: empty header".into());
    }
    let names = header_for(columns).map_err(|e| format!("line 1: {e}"))?;
    for (j, name) in header.iter().enumerate() {
        if name != names[j] {
            return Err(format!("line 1: header column {} is `{name}`, expected `{}`", j + 1, names[j]));
        }
    }
    let mut data = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| format!("{e}"))?;
        let line = record.position().map_or(0, |p| p.line());
        if record.len() != columns {
            return Err(format!("line {line}: {} fields, expected {columns}", record.len()));
        }
        for (j, field) in record.iter().enumerate() {
            let x: f64 =
                field.parse().map_err(|_| format!("line {line}, column {}: `{field}` is not a number", names[j]))?;
            if finite_only && !x.is_finite() {
                return Err(format!("line {line}, column {}: `{field}` is not a finite number", names[j]));
            }
            data.push(x);
        }
    }
    if data.is_empty() {
        return Err("no data rows after the header".into());
    }
    Ok(Table { columns, data })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: usize) -> Result<Vec<String>, String> {
        Ok((1..=n).map(|j| format!("q{j}")).collect())
    }

    #[test]
    fn reads_rows_in_order() {
        let t = parse("q1,q2\n0.0,1.0\n# comment\n0.5, 1.5\n", q, true).unwrap();
        assert_eq!((t.columns, t.rows()), (2, 2));
        assert_eq!(t.data, vec![0.0, 1.0, 0.5, 1.5]);
    }

    #[test]
    fn a_bad_row_is_reported_with_its_line() {
        let e = parse("q1,q2\n0,1\n0,abc\n", q, true).unwrap_err();
        assert!(e.starts_with("line 3, column q2"), "{e}");
        let e = parse("q1,q2\n0,1\n0,1\n0\n", q, true).unwrap_err();
        assert!(e.starts_with("line 4:"), "{e}");
        let e = parse("q1,q2\n0,nan\n", q, true).unwrap_err();
        assert!(e.contains("line 2") && e.contains("finite"), "{e}");
    }

    #[test]
    fn a_wrong_header_is_refused() {
        let e = parse("a,b\n0,1\n", q, true).unwrap_err();
        assert!(e.contains("expected `q1`"), "{e}");
    }
}

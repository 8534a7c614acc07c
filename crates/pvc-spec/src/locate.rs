//! Where a key is in the problem text: a map from dotted keys to byte offsets, built from the
//! TOML parser's spans, and the toml crate's own errors turned into located [`SpecError`]s
//! (with a "did you mean" for a misspelt key or kind).
//!
//! Keys are named as a user reads them: `simulate.pvc.alpha`; the tables of an array of
//! tables are counted from 1 as they appear in the file: `constraint[2].max`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use toml::de::{DeTable, DeValue};

use crate::error::SpecError;

/// Positions of the keys of one problem text.
#[derive(Clone, Debug)]
pub struct Locator {
    file: PathBuf,
    text: String,
    offsets: HashMap<String, usize>,
}

impl Locator {
    /// Indexes `text` (the problem file `file`); a syntax error is returned located.
    pub fn new(file: &Path, text: &str) -> Result<Self, SpecError> {
        let mut loc = Locator { file: file.to_path_buf(), text: text.to_string(), offsets: HashMap::new() };
        let root = DeTable::parse(text).map_err(|e| loc.toml_error(&e))?;
        loc.walk("", root.get_ref());
        Ok(loc)
    }

    fn walk(&mut self, prefix: &str, table: &DeTable<'_>) {
        for (key, value) in table {
            let name = join(prefix, key.get_ref());
            self.offsets.insert(name.clone(), key.span().start);
            self.walk_value(&name, value.get_ref());
        }
    }

    fn walk_value(&mut self, name: &str, value: &DeValue<'_>) {
        match value {
            DeValue::Table(t) => self.walk(name, t),
            DeValue::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    let element = format!("{name}[{}]", i + 1);
                    self.offsets.entry(element.clone()).or_insert(item.span().start);
                    self.walk_value(&element, item.get_ref());
                }
            }
            _ => {}
        }
    }

    /// The problem file.
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// `(line, column)` (1-based) of `key`, else of its nearest parent that is in the file,
    /// else `(1, 1)`.
    pub fn position(&self, key: &str) -> (usize, usize) {
        let mut k = key;
        loop {
            if let Some(&offset) = self.offsets.get(k) {
                return line_column(&self.text, offset);
            }
            match k.rfind(['.', '[']) {
                Some(i) => k = &k[..i],
                None => return (1, 1),
            }
        }
    }

    /// Whether the file has `key`.
    pub fn has(&self, key: &str) -> bool {
        self.offsets.contains_key(key)
    }

    /// An [`SpecError::Invalid`] at `key`.
    pub fn error(&self, key: &str, message: impl Into<String>) -> SpecError {
        let (line, column) = self.position(key);
        SpecError::Invalid { file: self.file.clone(), line, column, key: key.to_string(), message: message.into() }
    }

    /// A toml parse or schema error, located by its span, with a "did you mean".
    pub fn toml_error(&self, e: &toml::de::Error) -> SpecError {
        let (line, column) = e.span().map_or((1, 1), |s| line_column(&self.text, s.start));
        let message = e.message().trim().replace('\n', " ");
        let message = match suggestion(&message) {
            Some(s) => format!("{message}; did you mean `{s}`?"),
            None => message,
        };
        SpecError::Invalid { file: self.file.clone(), line, column, key: String::new(), message }
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// 1-based line and column (in characters) of a byte offset.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = text.get(..offset.min(text.len())).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// For serde's "unknown field `x`, expected one of `a`, `b`" (or "unknown variant"), the
/// expected name closest to `x`, when it is close enough to be a typo.
fn suggestion(message: &str) -> Option<String> {
    let rest = message.strip_prefix("unknown field `").or_else(|| message.strip_prefix("unknown variant `"))?;
    let (given, rest) = rest.split_once('`')?;
    let expected: Vec<&str> = rest.split('`').skip(1).step_by(2).collect();
    closest(given, &expected).map(str::to_string)
}

/// The candidate within an edit distance of a third of `given`'s length (at least 2).
pub fn closest<'a>(given: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let limit = (given.chars().count() / 3).max(2);
    candidates.iter().map(|c| (edit_distance(given, c), *c)).filter(|(d, _)| *d <= limit).min().map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (row[j + 1] + 1).min(row[j] + 1).min(diagonal + usize::from(ca != *cb));
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_of_nested_tables_and_arrays_of_tables_are_located() {
        let text =
            "name = \"x\"\n[simulate.pvc]\nalpha = 1.0\n\n[[constraint]]\nkind = \"a\"\n[[constraint]]\n  max = [1]\n";
        let loc = Locator::new(Path::new("p.toml"), text).unwrap();
        assert_eq!(loc.position("simulate.pvc.alpha"), (3, 1));
        assert_eq!(loc.position("constraint[2].max"), (8, 3));
        assert_eq!(loc.position("constraint[1].kind"), (6, 1));
        // a missing key falls back to its table
        assert_eq!(loc.position("constraint[2].min"), loc.position("constraint[2]"));
    }

    #[test]
    fn a_typo_gets_the_closest_name() {
        let m = "unknown field `alpah`, expected one of `h`, `alpha`, `k`";
        assert_eq!(suggestion(m).as_deref(), Some("alpha"));
        assert_eq!(suggestion("unknown field `zzzzzz`, expected `h`"), None);
        assert_eq!(closest("velocity", &["velocity_limits", "acceleration_limits"]), None);
        assert_eq!(closest("joint_model", &["joint_models", "linear"]), Some("joint_models"));
    }
}

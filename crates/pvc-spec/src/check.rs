//! The validation rules of the problem format, each once, each error located at its key
//! (through the [`Locator`]) and naming joints `q1…qn`.

use std::path::{Path, PathBuf};

use crate::error::SpecError;
use crate::locate::{closest, Locator};

/// Checks values read from one problem file (errors point at their keys), or values given
/// as arguments (Python keywords; errors name the key only).
#[derive(Clone, Copy)]
pub struct Checker<'a> {
    loc: Option<&'a Locator>,
}

impl<'a> Checker<'a> {
    /// A checker for the file indexed by `loc`.
    pub fn new(loc: &'a Locator) -> Self {
        Self { loc: Some(loc) }
    }

    /// A checker for values that come from no file.
    pub fn arguments() -> Checker<'static> {
        Checker { loc: None }
    }

    /// An error at `key`.
    pub fn error(&self, key: &str, message: impl Into<String>) -> SpecError {
        match self.loc {
            Some(loc) => loc.error(key, message),
            None => SpecError::Argument { key: key.to_string(), message: message.into() },
        }
    }

    /// A path written in the problem file, relative to the file's directory.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        match self.loc.and_then(|l| l.file().parent()) {
            Some(dir) if !p.is_absolute() => dir.join(p),
            _ => p.to_path_buf(),
        }
    }

    /// Every entry finite.
    pub fn finite(&self, key: &str, v: &[f64]) -> Result<(), SpecError> {
        match v.iter().position(|x| !x.is_finite()) {
            Some(j) => Err(self.error(key, format!("q{} is {}, not a finite number", j + 1, v[j]))),
            None => Ok(()),
        }
    }

    /// One finite entry per joint.
    pub fn joints(&self, key: &str, v: &[f64], n: usize) -> Result<(), SpecError> {
        if v.len() != n {
            return Err(self.error(key, format!("has {} entries but the path has {n} joints", v.len())));
        }
        self.finite(key, v)
    }

    /// One entry per joint, each finite and `> 0`.
    pub fn positive(&self, key: &str, v: &[f64], n: usize) -> Result<(), SpecError> {
        self.joints(key, v, n)?;
        match v.iter().position(|&x| x <= 0.0) {
            Some(j) => Err(self.error(key, format!("q{} is {}; must be > 0", j + 1, v[j]))),
            None => Ok(()),
        }
    }

    /// A finite scalar for which `ok` holds (`what` says the rule, e.g. "> 0 s").
    pub fn scalar(&self, key: &str, x: f64, ok: impl Fn(f64) -> bool, what: &str) -> Result<(), SpecError> {
        if !x.is_finite() {
            return Err(self.error(key, format!("is {x}, not a finite number")));
        }
        if !ok(x) {
            return Err(self.error(key, format!("is {x}; must be {what}")));
        }
        Ok(())
    }

    /// An optional scalar checked by [`scalar`](Self::scalar).
    pub fn optional(&self, key: &str, x: Option<f64>, ok: impl Fn(f64) -> bool, what: &str) -> Result<(), SpecError> {
        match x {
            Some(x) => self.scalar(key, x, ok, what),
            None => Ok(()),
        }
    }

    /// A count in `min..=max`.
    pub fn count(&self, key: &str, x: usize, min: usize, max: usize) -> Result<(), SpecError> {
        if x < min || x > max {
            return Err(self.error(key, format!("is {x}; must be between {min} and {max}")));
        }
        Ok(())
    }

    /// Lower and upper limits per joint, `min < max`; `min` defaults to `−max`.
    pub fn limits(
        &self,
        key_max: &str,
        key_min: &str,
        max: &[f64],
        min: Option<&[f64]>,
        n: usize,
    ) -> Result<(Vec<f64>, Vec<f64>), SpecError> {
        self.joints(key_max, max, n)?;
        let min = match min {
            Some(v) => {
                self.joints(key_min, v, n)?;
                v.to_vec()
            }
            None => max.iter().map(|x| -x).collect(),
        };
        if let Some(j) = (0..n).find(|&j| min[j] >= max[j]) {
            let key = if self.loc.is_some_and(|l| l.has(key_min)) { key_min } else { key_max };
            return Err(self.error(key, format!("q{}: lower limit {} ≥ upper limit {}", j + 1, min[j], max[j])));
        }
        Ok((min, max.to_vec()))
    }

    /// A per-joint value given once for all joints or once per joint; `default(j)` when absent.
    pub fn per_joint(
        &self,
        key: &str,
        v: Option<&[f64]>,
        n: usize,
        default: impl Fn(usize) -> f64,
    ) -> Result<Vec<f64>, SpecError> {
        match v {
            None => Ok((0..n).map(default).collect()),
            Some([x]) => {
                self.finite(key, &[*x])?;
                Ok(vec![*x; n])
            }
            Some(v) => {
                self.joints(key, v, n)?;
                Ok(v.to_vec())
            }
        }
    }

    /// A name that is not one of `expected`, with the closest as a suggestion.
    pub fn unknown_name(&self, key: &str, given: &str, expected: &[&str]) -> SpecError {
        let hint = closest(given, expected).map(|c| format!("; did you mean `{c}`?")).unwrap_or_default();
        self.error(key, format!("`{given}` is not one of {}{hint}", quoted(expected)))
    }

    /// Parses a name with `FromStr`, refusing an unknown one with the expected names.
    pub fn name<T: std::str::FromStr>(&self, key: &str, given: &str, expected: &[&str]) -> Result<T, SpecError> {
        given.parse().map_err(|_| self.unknown_name(key, given, expected))
    }
}

fn quoted(names: &[&str]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

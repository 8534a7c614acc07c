//! The validation rules of the problem format, each once, each error located at its key
//! (through the [`Locator`]) and naming joints `q1…qn`.

use std::path::{Path, PathBuf};

use pvc_io::Num;
use pvc_opt::solve::rules;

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

    /// A path written in the problem file, relative to the file's directory; noted as an
    /// input of the run ([`crate::Spec::input_files`]).
    pub fn resolve(&self, p: &Path) -> PathBuf {
        let resolved = match self.loc.and_then(|l| l.file().parent()) {
            Some(dir) if !p.is_absolute() => dir.join(p),
            _ => p.to_path_buf(),
        };
        if let Some(loc) = self.loc {
            loc.note_named(&resolved);
        }
        resolved
    }

    /// Every entry finite.
    pub fn finite(&self, key: &str, v: &[f64]) -> Result<(), SpecError> {
        match v.iter().position(|x| !x.is_finite()) {
            Some(j) => Err(self.error(key, format!("q{} is {}, not a finite number", j + 1, Num(v[j])))),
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

    /// Joint positions (rad): one finite entry per joint, each within ±[`MAX_POSITION`].
    pub fn positions(&self, key: &str, v: &[f64], n: usize) -> Result<(), SpecError> {
        self.joints(key, v, n)?;
        self.each(key, v, |x| x.abs() <= MAX_POSITION, "within ±1e6 rad")
    }

    /// One entry per joint, each finite and `> 0`.
    pub fn positive(&self, key: &str, v: &[f64], n: usize) -> Result<(), SpecError> {
        self.joints(key, v, n)?;
        match v.iter().position(|&x| x <= 0.0) {
            Some(j) => Err(self.error(key, format!("q{} is {}; must be > 0", j + 1, Num(v[j])))),
            None => Ok(()),
        }
    }

    /// A finite scalar for which `ok` holds (`what` says the rule, e.g. "> 0 s").
    pub fn scalar(&self, key: &str, x: f64, ok: impl Fn(f64) -> bool, what: &str) -> Result<(), SpecError> {
        if !x.is_finite() {
            return Err(self.error(key, format!("is {}, not a finite number", Num(x))));
        }
        if !ok(x) {
            return Err(self.error(key, format!("is {}; must be {what}", Num(x))));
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

    /// Every entry (one per joint) satisfies `ok` (`what` says the rule, e.g. "≥ 0").
    pub fn each(&self, key: &str, v: &[f64], ok: impl Fn(f64) -> bool, what: &str) -> Result<(), SpecError> {
        match v.iter().position(|&x| !ok(x)) {
            Some(j) => Err(self.error(key, format!("q{} is {}; must be {what}", j + 1, Num(v[j])))),
            None => Ok(()),
        }
    }

    /// The number of control periods `ceil(t_max / h)` of a run within
    /// [`pvc_io::limits::MAX_PERIODS`], and within [`pvc_io::limits::MAX_RECORDED_PERIODS`]
    /// when every period is recorded (a log, a plot, Python's records).
    pub fn periods(&self, key: &str, t_max: f64, h: f64, recorded: bool) -> Result<(), SpecError> {
        use pvc_io::limits::{MAX_PERIODS, MAX_RECORDED_PERIODS};
        let periods = pvc_io::limits::periods(t_max, h);
        let (limit, what) =
            if recorded { (MAX_RECORDED_PERIODS, "recorded periods") } else { (MAX_PERIODS, "periods") };
        if periods.is_nan() || periods > limit as f64 {
            let m = format!(
                "{} s at h = {} s is {} {what}; the limit is {}",
                Num(t_max),
                Num(h),
                Num(periods),
                Num(limit as f64)
            );
            return Err(self.error(key, m));
        }
        Ok(())
    }

    /// The stopper tolerance `sfeps` of a PVC on a path over `s_range`: at most
    /// [`MAX_SFEPS_SHARE`] of the range.
    pub fn sfeps(&self, key: &str, sfeps: f64, s_range: (f64, f64)) -> Result<(), SpecError> {
        let most = MAX_SFEPS_SHARE * (s_range.1 - s_range.0);
        let rule = format!("≤ {} (1 % of the path's s range)", Num(most));
        self.scalar(key, sfeps, |x| x <= most, &rule)
    }

    /// A number of joints within [`pvc_io::limits::MAX_JOINTS`].
    pub fn joint_count(&self, key: &str, n: usize) -> Result<(), SpecError> {
        let limit = pvc_io::limits::MAX_JOINTS;
        if n > limit {
            return Err(self.error(key, format!("has {n} joints; the limit is {limit} joints")));
        }
        Ok(())
    }

    /// A count in `min..=max` (`max` a limit: the message names it as such).
    pub fn count(&self, key: &str, x: usize, min: usize, max: usize) -> Result<(), SpecError> {
        self.refused(key, rules::count_refusal(x as i128, min, max))
    }

    /// A solver setting that is a count, by its rule in pvc-opt (what the library checks).
    pub fn count_setting(&self, key: &str, rule: &rules::Count, n: i128) -> Result<(), SpecError> {
        self.refused(key, rule.refusal(n))
    }

    /// A real solver setting, by its rule in pvc-opt (what the library checks).
    pub fn real_setting(&self, key: &str, rule: &rules::Real, x: f64) -> Result<(), SpecError> {
        self.scalar(key, x, |x| rule.admits(x), &rule.range())
    }

    fn refused(&self, key: &str, why: Option<String>) -> Result<(), SpecError> {
        why.map_or(Ok(()), |m| Err(self.error(key, m)))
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
            return Err(
                self.error(key, format!("q{}: lower limit {} ≥ upper limit {}", j + 1, Num(min[j]), Num(max[j])))
            );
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

/// Largest model-error (gain) factor of the plant: a plant 100 × stronger or weaker than the
/// model is no longer a model error but a different robot.
pub const MAX_GAIN_FACTOR: f64 = 100.0;

/// The rule of a gain (model-error) factor, in words.
pub const GAIN_FACTOR_RULE: &str = "in (0, 100]";

/// Whether `f` is an admissible gain (model-error) factor: `0 < f ≤ MAX_GAIN_FACTOR`.
pub fn gain_factor_ok(f: f64) -> bool {
    f > 0.0 && f <= MAX_GAIN_FACTOR
}

/// Largest stopper tolerance `sfeps` as a share of the path's parameter range: the PVC stops
/// within this much of the end, so more than 1 % would report a run "at the end" that is not.
pub const MAX_SFEPS_SHARE: f64 = 0.01;

/// Largest joint position of a path, |q| (rad): far beyond any joint's travel, small enough
/// that a spline through such points cannot overflow.
pub const MAX_POSITION: f64 = 1e6;

/// Largest PVC gain `alpha` or `k` (1/s per unit of s): `α·h ≤ 1` at the smallest sample time
/// `pvc_io::limits::MIN_SAMPLE_TIME`; a larger gain is no longer a feedback the loop resolves.
pub const MAX_PVC_GAIN: f64 = 1e6;

/// Largest controller gain (`kp`, `ki`, `kv`): far beyond any stable joint loop at 1 µs.
pub const MAX_GAIN: f64 = 1e9;

fn quoted(names: &[&str]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

//! [`FnPath`]: a user's own path from three callbacks `f`, `f'`, `f''`.
//!
//! Any type implementing [`PathEval`] plugs into pvc directly (that trait is the extension
//! point); `FnPath` is the shortcut for a path known in closed form, e.g. in a test or a
//! script, without writing a type.

use pvc_core::path::PathEval;

use super::PathError;

/// A callback writing one of `f(s)`, `f'(s)`, `f''(s)` into a slice of length `dof`.
pub type PathFn = Box<dyn Fn(f64, &mut [f64]) + Send + Sync>;

/// A path `q = f(s)` over `[s0, sf]` given by callbacks for `f`, `f'` and `f''` (rad, rad per
/// unit of `s`, rad per unit of `s²`). The callbacks are trusted to be consistent
/// derivatives of each other; nothing checks that.
pub struct FnPath {
    dof: usize,
    s_range: (f64, f64),
    f: PathFn,
    df: PathFn,
    ddf: PathFn,
}

impl FnPath {
    /// A path of `dof` joints over `s_range = (s0, sf)` from the three callbacks; each is
    /// called with `s ∈ [s0, sf]` (clamped) and a slice of length `dof` to fill.
    /// Errors: [`PathError::ZeroDof`], [`PathError::BadRange`] unless `s0 < sf`, both finite.
    pub fn new<F, D, DD>(dof: usize, s_range: (f64, f64), f: F, df: D, ddf: DD) -> Result<Self, PathError>
    where
        F: Fn(f64, &mut [f64]) + Send + Sync + 'static,
        D: Fn(f64, &mut [f64]) + Send + Sync + 'static,
        DD: Fn(f64, &mut [f64]) + Send + Sync + 'static,
    {
        if dof == 0 {
            return Err(PathError::ZeroDof);
        }
        let (s0, sf) = s_range;
        if !(s0.is_finite() && sf.is_finite() && s0 < sf) {
            return Err(PathError::BadRange { s0, sf });
        }
        Ok(Self { dof, s_range, f: Box::new(f), df: Box::new(df), ddf: Box::new(ddf) })
    }
}

impl PathEval for FnPath {
    fn dof(&self) -> usize {
        self.dof
    }

    fn s_range(&self) -> (f64, f64) {
        self.s_range
    }

    /// Calls the three callbacks at `s` clamped to the range (NaN → `s0`). A slice shorter
    /// than `dof` is left untouched (the callbacks are promised `dof` values).
    fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let (s0, sf) = self.s_range;
        let s = if s.is_nan() { s0 } else { s.clamp(s0, sf) };
        let n = self.dof;
        for (out, callback) in [(q, &self.f), (dq, &self.df), (ddq, &self.ddf)] {
            if let Some(out) = out.get_mut(..n) {
                callback(s, out);
            }
        }
    }
}

impl std::fmt::Debug for FnPath {
    fn fmt(&self, fmt: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        fmt.debug_struct("FnPath").field("dof", &self.dof).field("s_range", &self.s_range).finish_non_exhaustive()
    }
}

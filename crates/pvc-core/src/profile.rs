//! Nominal speed profiles `v1(s) = ṡ` and `v2(s) = s̈` from the optimiser (thesis eq. 2.5).
//!
//! Tables over `s` with linear interpolation, held constant outside `[s_0, s_N]`, borrowed
//! from the caller so that nothing is allocated. [`ProfileCursor`] remembers the last
//! interval, so lookups are amortised O(1) while `σ` moves forward.

/// Tables `s`, `v1` (1/s), `v2` (1/s²) of equal length ≥ 2, `s` strictly increasing.
#[derive(Clone, Copy, Debug)]
pub struct Profile<'a> {
    s: &'a [f64],
    v1: &'a [f64],
    v2: &'a [f64],
}

/// Why a [`Profile`] could not be built from the given tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProfileError {
    /// Fewer than two points.
    TooShort,
    /// The three tables differ in length.
    LengthMismatch,
    /// A non-finite value at this index.
    NonFinite(usize),
    /// `s` not strictly increasing at this index.
    NotIncreasing(usize),
    /// A negative `v1` at this index.
    NegativeSpeed(usize),
}

impl<'a> Profile<'a> {
    /// Borrows the tables, checking lengths, finiteness, monotone `s` and `v1 ≥ 0`.
    pub fn new(s: &'a [f64], v1: &'a [f64], v2: &'a [f64]) -> Result<Self, ProfileError> {
        if s.len() < 2 {
            return Err(ProfileError::TooShort);
        }
        if v1.len() != s.len() || v2.len() != s.len() {
            return Err(ProfileError::LengthMismatch);
        }
        for i in 0..s.len() {
            if !(s[i].is_finite() && v1[i].is_finite() && v2[i].is_finite()) {
                return Err(ProfileError::NonFinite(i));
            }
            if i > 0 && s[i] <= s[i - 1] {
                return Err(ProfileError::NotIncreasing(i));
            }
            if v1[i] < 0.0 {
                return Err(ProfileError::NegativeSpeed(i));
            }
        }
        Ok(Self { s, v1, v2 })
    }

    /// First and last grid point `(s0, sf)`.
    pub fn s_range(&self) -> (f64, f64) {
        (self.s[0], self.s[self.s.len() - 1])
    }

    /// The tables `(s, v1, v2)`.
    pub fn tables(&self) -> (&'a [f64], &'a [f64], &'a [f64]) {
        (self.s, self.v1, self.v2)
    }

    /// `(v1(σ), v2(σ))` by linear interpolation, held outside the table; `cursor` makes
    /// forward-moving lookups O(1). A NaN `σ` reads the first point.
    pub fn lookup(&self, cursor: &mut ProfileCursor, sigma: f64) -> (f64, f64) {
        let (s0, sf) = self.s_range();
        let sigma = if sigma.is_nan() { s0 } else { sigma.clamp(s0, sf) };
        let last = self.s.len() - 2;
        let mut i = cursor.0.min(last);
        while i < last && sigma >= self.s[i + 1] {
            i += 1;
        }
        while i > 0 && sigma < self.s[i] {
            i -= 1;
        }
        cursor.0 = i;
        let t = (sigma - self.s[i]) / (self.s[i + 1] - self.s[i]);
        let lerp = |y: &[f64]| y[i] + t * (y[i + 1] - y[i]);
        (lerp(self.v1), lerp(self.v2))
    }
}

/// The interval a [`Profile`] lookup last used; start with `ProfileCursor::default()`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ProfileCursor(usize);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_linearly_and_holds_outside() {
        let (s, v1, v2) = ([0.0, 0.5, 1.0], [0.0, 2.0, 0.0], [4.0, 0.0, -4.0]);
        let p = Profile::new(&s, &v1, &v2).unwrap();
        let mut c = ProfileCursor::default();
        assert_eq!(p.lookup(&mut c, 0.25), (1.0, 2.0));
        assert_eq!(p.lookup(&mut c, 0.75), (1.0, -2.0));
        assert_eq!(p.lookup(&mut c, 2.0), (0.0, -4.0));
        assert_eq!(p.lookup(&mut c, -1.0), (0.0, 4.0));
        assert_eq!(p.lookup(&mut c, f64::NAN), (0.0, 4.0));
    }

    #[test]
    fn rejects_bad_tables() {
        assert_eq!(Profile::new(&[0.0], &[0.0], &[0.0]).unwrap_err(), ProfileError::TooShort);
        assert_eq!(Profile::new(&[0.0, 0.0], &[0.0; 2], &[0.0; 2]).unwrap_err(), ProfileError::NotIncreasing(1));
        assert_eq!(Profile::new(&[0.0, 1.0], &[0.0, -1.0], &[0.0; 2]).unwrap_err(), ProfileError::NegativeSpeed(1));
        assert_eq!(Profile::new(&[0.0, 1.0], &[0.0, f64::NAN], &[0.0; 2]).unwrap_err(), ProfileError::NonFinite(1));
    }
}

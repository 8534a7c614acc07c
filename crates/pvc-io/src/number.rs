//! Numbers in messages, readable: `1e-300` rather than a 300-digit decimal, `0.004` rather
//! than `4e-3`, always the shortest text that reads back as the same `f64`.

use std::fmt;

/// An `f64` that displays readably: plain decimals for `1e-4 ≤ |x| < 1e9` (and 0), the
/// shortest exponent form otherwise (`1e-300`, `1.5e12`), `NaN`, `inf`, `-inf`.
///
/// ```
/// use pvc_io::Num;
/// assert_eq!(Num(1e-300).to_string(), "1e-300");
/// assert_eq!(Num(0.004).to_string(), "0.004");
/// assert_eq!(Num(-1e308).to_string(), "-1e308");
/// assert_eq!(Num(f64::NAN).to_string(), "NaN");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_nan() {
            return f.write_str("NaN");
        }
        if x.is_infinite() {
            return f.write_str(if x > 0.0 { "inf" } else { "-inf" });
        }
        let a = x.abs();
        if a == 0.0 || (1e-4..1e9).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// `x` as readable text (see [`Num`]).
pub fn readable(x: f64) -> String {
    Num(x).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_finite_number_reads_back_exactly_and_stays_short() {
        for &x in &[1e-300, 5e-324, 0.004, 1.0, -2.5, 123456789.0, 1e9, 1.7976931348623157e308, 1e-5, 0.1 + 0.2] {
            let t = readable(x);
            assert_eq!(t.parse::<f64>().unwrap(), x, "{t}");
            assert!(t.len() <= 24, "{t}");
        }
        assert_eq!(readable(-0.0), "-0");
        assert_eq!(readable(1.5e12), "1.5e12");
        assert_eq!(readable(f64::NEG_INFINITY), "-inf");
    }
}

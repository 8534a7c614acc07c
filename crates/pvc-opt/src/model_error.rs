//! [`ModelError`]: a model or limit built from inconsistent numbers. On its own so that the
//! models and the row interface can name it without depending on the solver's errors.

/// A model or limit built from inconsistent numbers.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// Parameter vectors of different lengths (or no joint at all).
    #[error("{what}: expected {expected} values (one per joint), got {found}")]
    Length { what: &'static str, expected: usize, found: usize },
    /// A NaN or infinite parameter.
    #[error("{what} of q{} is not finite ({value})", joint + 1)]
    NonFinite { what: &'static str, joint: usize, value: f64 },
    /// A lower bound not strictly below its upper bound.
    #[error("q{}: lower bound {lo} is not below upper bound {hi}", joint + 1)]
    BoundsOrder { joint: usize, lo: f64, hi: f64 },
    /// A limit or gain that must be positive is not.
    #[error("{what} of q{} must be positive, got {value}", joint + 1)]
    NotPositive { what: &'static str, joint: usize, value: f64 },
    /// A matrix of the wrong shape.
    #[error("{what}: expected a {expected}×{expected} matrix, got {rows}×{cols}")]
    Shape { what: &'static str, expected: usize, rows: usize, cols: usize },
}

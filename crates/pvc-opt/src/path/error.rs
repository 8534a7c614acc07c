//! Why a path could not be built: one error type for every constructor in [`crate::path`].
//!
//! Indices in the variants are 0-based (as in the slices the caller passed); the messages
//! also give the 1-based row and the joint's name `q1 … qn`, so that a user reading them
//! next to a CSV with the header `q1,q2,…` finds the place without counting.

use pvc_core::path::SplineLayoutError;

/// Why a path could not be built from the given data. Indices are 0-based.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PathError {
    /// Fewer rows than the constructor needs (2 waypoints; a few samples for a fit).
    #[error("too few rows: got {got}, need at least {need}")]
    TooFewWaypoints {
        /// Rows given.
        got: usize,
        /// Rows needed.
        need: usize,
    },
    /// A path needs at least one joint.
    #[error("a path needs at least one joint (dof = 0)")]
    ZeroDof,
    /// A length does not match the number of joints (e.g. data length not a multiple of
    /// `dof`, or a boundary slope vector of the wrong length).
    #[error("dimension mismatch in {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which input.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// The data length is not a whole number of rows of `dof` values.
    #[error("{len} values do not form rows of {dof} joints (not a multiple of {dof})")]
    RaggedData {
        /// Number of values given.
        len: usize,
        /// Joints per row.
        dof: usize,
    },
    /// A NaN or infinity in the input.
    #[error("non-finite value in row {row} (row {} counting from 1), joint {joint} (q{})", row + 1, joint + 1)]
    NonFinite {
        /// Row (waypoint or sample), 0-based.
        row: usize,
        /// Joint, 0-based.
        joint: usize,
    },
    /// Waypoint `index` equals waypoint `index - 1`: a zero-length segment between them.
    #[error(
        "waypoint {index} (row {} of the input) repeats waypoint {} (row {}): zero-length segment",
        index + 1, index.saturating_sub(1), index
    )]
    RepeatedWaypoint {
        /// Index of the second of the two equal waypoints (≥ 1).
        index: usize,
    },
    /// The recording never moves beyond its noise: no sample lies farther from the first
    /// than the noise deadband (`FitOptions::noise_deadband` noise deviations; with a deadband
    /// of 0, every sample is the same configuration).
    #[error("the recording does not move beyond its noise: all {samples} samples stay within the noise deadband of the first")]
    NoMotion {
        /// Number of samples.
        samples: usize,
    },
    /// A tolerance that is not a finite positive number (rad).
    #[error("bad tolerance {tolerance} rad: must be finite and > 0")]
    BadTolerance {
        /// The tolerance given.
        tolerance: f64,
    },
    /// A fit option out of its range.
    #[error("bad fit option `{name}`: {reason}")]
    BadOption {
        /// Field of [`FitOptions`](super::FitOptions).
        name: &'static str,
        /// What its range is.
        reason: &'static str,
    },
    /// The fit could not reach the tolerance: the knot cap was hit, or no knot span with a
    /// deviation above the tolerance had enough samples left to split (typically a tolerance
    /// below the sensor noise).
    #[error(
        "tolerance {tolerance} rad not met: best max deviation {achieved} rad with {knots} knots \
         (sample {worst_sample}, joint q{})", worst_joint + 1
    )]
    ToleranceNotMet {
        /// Largest deviation of the best fit found (rad).
        achieved: f64,
        /// The tolerance asked for (rad).
        tolerance: f64,
        /// Breakpoints of that fit, both ends included.
        knots: usize,
        /// Sample (0-based) where the deviation is largest.
        worst_sample: usize,
        /// Joint (0-based) where the deviation is largest.
        worst_joint: usize,
    },
    /// The least-squares system was numerically singular in the given knot span (should not
    /// happen: spans are only split while both halves keep enough distinct samples).
    #[error("least-squares fit singular at coefficient {index} (knot span with too few distinct samples)")]
    SingularFit {
        /// B-spline coefficient index, 0-based.
        index: usize,
    },
    /// A parameter interval that is not finite with `s0 < sf`.
    #[error("bad parameter range [{s0}, {sf}]: need finite s0 < sf")]
    BadRange {
        /// Start of the interval.
        s0: f64,
        /// End of the interval.
        sf: f64,
    },
    /// Breakpoints and coefficients that do not form a valid spline.
    #[error("invalid spline layout: {0:?}")]
    Layout(SplineLayoutError),
}

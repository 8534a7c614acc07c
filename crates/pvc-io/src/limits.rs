//! The documented limit of every size a user controls, to be checked before allocating.
//!
//! Derived from what the reference machine (2 cores, 24 GB, shared) does in reasonable time;
//! the measurements behind each number, with the commands, are in docs/robustness.md. A value
//! over its limit is bad input (CLI exit 2, `PvcError` in Python) with a message naming the
//! field or argument, the value and the limit. Units: counts, bytes, seconds.

/// Largest number of grid intervals `N` of one solve (`grid.intervals`, `--intervals`,
/// `intervals=`, and the grid after refinement). Measured at N = 20 000 on the IRB140
/// example (SCP with smoothing, the costliest case): 94 s of CPU and 0.39 GB; the cost grows
/// faster than N (more interior-point iterations), so this is also the refinement cap.
pub const MAX_INTERVALS: usize = 20_000;

/// Largest number of control periods of one simulation, `ceil(t_max / h)`. The CLI keeps
/// about 100 B per period in memory (300 B with `--plot`): 10⁷ periods are at most ~3 GB and
/// ~10 s of CPU.
pub const MAX_PERIODS: u64 = 10_000_000;

/// Largest number of periods logged or recorded (`--mcap`, `--plot`, Python's `record=True`,
/// `Result.trajectory` samples): about 700 B of MCAP per period for 6 joints, ~520 B of
/// Python arrays, so at most ~1.4 GB of log.
pub const MAX_RECORDED_PERIODS: u64 = 2_000_000;

/// Smallest PVC sample time `h` (s).
pub const MIN_SAMPLE_TIME: f64 = 1e-6;

/// Largest PVC sample time `h` (s): 25 × the IRB140's 4 ms; a longer period is no longer a
/// control loop for a robot.
pub const MAX_SAMPLE_TIME: f64 = 0.1;

/// Largest text input: a problem file (TOML) or a result (JSON), bytes. A result at
/// [`MAX_INTERVALS`] with 6 joints is ~8 MB.
pub const MAX_TEXT_BYTES: u64 = 64 << 20;

/// Largest path recording (CSV), bytes: [`MAX_RECORDING_SAMPLES`] rows of 6 joints.
pub const MAX_RECORDING_BYTES: u64 = 256 << 20;

/// Largest MCAP log `inspect` reads, bytes ([`MAX_RECORDED_PERIODS`] of 6 joints with room).
pub const MAX_LOG_BYTES: u64 = 2 << 30;

/// Largest number of samples (rows) of a path recording (CSV, `Spline.fit_recording`):
/// 1 000 000 rows are 67 minutes at 250 Hz.
pub const MAX_RECORDING_SAMPLES: usize = 1_000_000;

/// Largest number of waypoints of a spline through waypoints.
pub const MAX_WAYPOINTS: usize = 100_000;

/// Largest number of joints of a path.
pub const MAX_JOINTS: usize = 64;

/// A size over its limit: "`grid.intervals` is 10000000; the limit is 20000".
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{what}` is {}; the limit is {}", crate::Num(*value), crate::Num(*limit))]
pub struct OverLimit {
    /// The field, flag or argument as the user wrote it (`grid.intervals`, `--intervals`).
    pub what: String,
    /// The value given (a count as `f64`: exact below 2⁵³, and no overflow for huge inputs).
    pub value: f64,
    /// The limit.
    pub limit: f64,
}

/// `Err` when `value > limit`, naming `what`.
pub fn check(what: &str, value: f64, limit: f64) -> Result<(), OverLimit> {
    if value > limit || value.is_nan() {
        return Err(OverLimit { what: what.to_string(), value, limit });
    }
    Ok(())
}

/// The number of control periods of a run, `ceil(t_max / h)`, as `f64` (never overflows:
/// `1e308 / 1e-300` is `inf`, which no limit accepts). `h` and `t_max` must be checked
/// positive and finite first.
pub fn periods(t_max: f64, h: f64) -> f64 {
    (t_max / h).ceil()
}

// The limits fit together (checked when compiling): recorded ≤ simulated periods; a
// recording of MAX_RECORDING_SAMPLES rows of 6 joints ("-0.1234567," ≈ 11 B each) fits in
// MAX_RECORDING_BYTES; a result at MAX_INTERVALS fits in MAX_TEXT_BYTES (≈ 400 B per node).
const _: () = assert!(MAX_RECORDED_PERIODS <= MAX_PERIODS);
const _: () = assert!(MAX_RECORDING_SAMPLES as u64 * 6 * 11 < MAX_RECORDING_BYTES);
const _: () = assert!((MAX_INTERVALS as u64 + 1) * 400 < MAX_TEXT_BYTES);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_over_limit_value_is_named_with_the_limit_in_readable_numbers() {
        let e = check("--intervals", 1e9, MAX_INTERVALS as f64).unwrap_err();
        assert_eq!(e.to_string(), "`--intervals` is 1e9; the limit is 20000");
        assert!(check("grid.intervals", 20_000.0, MAX_INTERVALS as f64).is_ok());
        let e = check("t_max / h", periods(1e308, 1e-300), MAX_PERIODS as f64).unwrap_err();
        assert_eq!(e.to_string(), "`t_max / h` is inf; the limit is 10000000");
        assert_eq!(periods(10.0, 0.004), 2500.0);
        assert!(check("x", f64::NAN, 1.0).is_err());
    }
}

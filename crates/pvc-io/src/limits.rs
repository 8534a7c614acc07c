//! The documented limit of every size a user controls, checked before allocating.
//!
//! Derived from what the reference machine (2 cores, 24 GB) does in reasonable time; the
//! measurements behind each number are in docs/robustness.md (with the commands). A value
//! above its limit is bad input (exit 2, `PvcError` in Python) with a message naming the
//! field, the value and the limit.

/// Largest number of grid intervals `N` of one solve (`grid.intervals`, `--intervals`,
/// `intervals=`; also after refinement). Measured: N = 20 000 solves the IRB140 example in
/// about 4 s and 0.2 GB; time grows faster than linearly beyond.
pub const MAX_INTERVALS: usize = 20_000;

/// Largest number of control periods of one simulation, `t_max / h` (rounded up). At about
/// 1 µs per period without recording, 10⁸ periods are ~2 min of CPU.
pub const MAX_PERIODS: u64 = 100_000_000;

/// Largest number of periods kept in memory or written to a log (`record=True` in Python,
/// `--mcap`, `--plot`): each recorded period costs about 1 KB, so 10⁷ are ~10 GB of log at
/// most; the run refuses before it starts.
pub const MAX_RECORDED_PERIODS: u64 = 10_000_000;

/// Smallest sample time `h` (s) of the PVC; with [`MAX_PERIODS`] it bounds `t_max`.
pub const MIN_SAMPLE_TIME: f64 = 1e-6;

/// Largest sample time `h` (s): a PVC period longer than this is not a control loop.
pub const MAX_SAMPLE_TIME: f64 = 1.0;

/// Largest input file (problem TOML, path CSV, result JSON, MCAP to inspect), bytes.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Largest number of samples (rows) of a recorded path (CSV or `fit_recording`).
pub const MAX_RECORDING_SAMPLES: usize = 1_000_000;

/// Largest number of waypoints of a spline through waypoints.
pub const MAX_WAYPOINTS: usize = 100_000;

/// Largest number of joints of a path.
pub const MAX_JOINTS: usize = 64;

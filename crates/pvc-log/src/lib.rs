//! `pvc-log`: MCAP run logs, written in one place for both the CLI and the Python package.
//!
//! - [`McapLog`]: a generic writer of JSON messages on `jsonschema` channels into any
//!   `Write + Seek`; [`LogFile`], the file it usually writes: a temporary file beside the
//!   destination renamed into place when finished — or when dropped unfinished, so a run that
//!   fails half way still leaves a valid MCAP. [`write_atomic`]: the same for other outputs.
//! - [`RunLog`]: pvc's topic layout (`/pvc/state`, `/joints`, `/tcp_error`,
//!   `/profile/nominal`, `/log`) with typed messages whose JSON schemas carry units; see
//!   `docs/mcap-layout.md`.
//! - [`state_message`], [`joints_message`], [`tcp_message`]: a closed-loop `StepRecord` as
//!   messages, the one mapping both faces use.
//! - [`inspect`]: reads a finished log back (topics, counts, time span, metadata, events).
//!
//! Times are seconds in the simulated time base, stored as MCAP nanoseconds.
//!
//! ```
//! use pvc_log::{inspect, Level, PvcState, RunInfo, RunLog};
//! let dir = tempfile::tempdir().unwrap();
//! let path = dir.path().join("run.mcap");
//! let mut log = RunLog::create(&path, &RunInfo { joints: 2, ..RunInfo::default() }).unwrap();
//! log.event(0.0, Level::Info, "started").unwrap();
//! log.state(&PvcState { t: 0.004, sigma: 0.1, ..PvcState::default() }).unwrap();
//! log.finish().unwrap();
//! let info = inspect(&path).unwrap();
//! assert_eq!(info.messages, 2);
//! ```

mod file;
mod read;
mod record;
mod recorder;
pub mod scene;
mod topics;
mod writer;

pub use file::{check_dir, persist, temp_beside, write_atomic, LogFile};
pub use read::{inspect, inspect_bytes, EventInfo, LogInfo, TopicInfo};
pub use record::{joints_message, normalize, reason_name, state_message, tcp_message};
pub use recorder::{reason_shares, Recorder, RunSummary, MAX_TRANSITION_EVENTS};
pub use topics::{
    foxglove_log_schema, layout, units, Joints, Level, LogMessage, NominalPoint, PvcState, RunInfo, RunLog, TcpError,
    Timestamp, TOPIC_JOINTS, TOPIC_LOG, TOPIC_NOMINAL, TOPIC_STATE, TOPIC_TCP_ERROR,
};
pub use writer::{seconds_to_ns, Channel, LogError, McapLog, MESSAGE_ENCODING, SCHEMA_ENCODING};

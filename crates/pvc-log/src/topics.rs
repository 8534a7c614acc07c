//! pvc's topic layout: typed messages, their JSON schemas (with units) and [`RunLog`].
//!
//! Layout (docs/mcap-layout.md): one message per control period on `/pvc/state`, `/joints`
//! and `/tcp_error`; one message per optimisation grid point on `/profile/nominal`, stamped
//! with the nominal time at which the optimal profile reaches that point; `foxglove.Log`
//! events on `/log`; metadata records `pvc` (units, problem, command) and `summary` (run
//! figures). Every field is a flat number, boolean, string or array of numbers, so that
//! Foxglove's Plot panel takes paths such as `/pvc/state.sigma_dot` or `/joints.q[0]`
//! directly. Log times are the simulated time base, in seconds from the start of the run.

use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use crate::file::LogFile;
use crate::writer::{Channel, LogError, McapLog};

/// Topic of the PVC state, one message per control period.
pub const TOPIC_STATE: &str = "/pvc/state";
/// Topic of joint references, measurements and inputs, one message per control period.
pub const TOPIC_JOINTS: &str = "/joints";
/// Topic of the tool centre point error, one message per control period.
pub const TOPIC_TCP_ERROR: &str = "/tcp_error";
/// Topic of the nominal (optimal) profile, one message per grid point.
pub const TOPIC_NOMINAL: &str = "/profile/nominal";
/// Topic of `foxglove.Log` events.
pub const TOPIC_LOG: &str = "/log";

/// The PVC's state after one control period (thesis §3.2, eq. 3.4–3.14).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PvcState {
    /// Simulated time (s).
    pub t: f64,
    /// Path parameter σ (dimensionless, same unit as s).
    pub sigma: f64,
    /// σ̇ (1/s).
    pub sigma_dot: f64,
    /// σ̈ applied this period (1/s²).
    pub sigma_ddot: f64,
    /// Velocity-profile scaling γ (dimensionless).
    pub gamma: f64,
    /// Unsaturated path acceleration u of eq. 3.14 (1/s²).
    pub u: f64,
    /// Lower bound σ̈min of eq. 3.5 (1/s²).
    pub sigma_ddot_min: f64,
    /// Upper bound σ̈max of eq. 3.5 (1/s²).
    pub sigma_ddot_max: f64,
    /// Nominal v1(σ) (1/s).
    pub v1_nominal: f64,
    /// Nominal v2(σ) (1/s²).
    pub v2_nominal: f64,
    /// True when σ̈ was saturated at a bound (thesis D.6).
    pub limits_active: bool,
    /// Why the PVC departed from the nominal profile this period (`nominal` if it did not).
    pub reason: String,
}

/// Joint references, measurements and inputs after one control period.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Joints {
    /// Simulated time (s).
    pub t: f64,
    /// Path parameter σ at this period.
    pub sigma: f64,
    /// Reference positions f(σ) (rad).
    pub q_ref: Vec<f64>,
    /// Measured positions (rad).
    pub q: Vec<f64>,
    /// Reference velocities f'(σ)σ̇ (rad/s).
    pub dq_ref: Vec<f64>,
    /// Measured velocities (rad/s).
    pub dq: Vec<f64>,
    /// Position error q_ref − q (rad).
    pub error: Vec<f64>,
    /// Actuator input (the model's input unit: rad/s for the thesis's velocity-reference
    /// joint models, N·m for torque models).
    pub input: Vec<f64>,
    /// Lower input limits (same unit as `input`).
    pub input_min: Vec<f64>,
    /// Upper input limits (same unit as `input`).
    pub input_max: Vec<f64>,
    /// Input relative to its limit, in [-1, 1] when within limits (dimensionless).
    pub input_normalized: Vec<f64>,
}

/// Tool centre point error (reference minus measured), in the robot base frame.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TcpError {
    /// Simulated time (s).
    pub t: f64,
    /// Path parameter σ at this period.
    pub sigma: f64,
    /// Error along x (m).
    pub x: f64,
    /// Error along y (m).
    pub y: f64,
    /// Error along z (m).
    pub z: f64,
    /// Euclidean norm of the error (m).
    pub norm: f64,
}

/// One grid point of the optimal profile.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NominalPoint {
    /// Nominal time at which the optimal profile reaches `s` (s).
    pub t: f64,
    /// Grid point s_k (dimensionless).
    pub s: f64,
    /// Optimal v1(s_k) = ṡ (1/s).
    pub v1: f64,
    /// Optimal v2(s_k) = s̈ (1/s²).
    pub v2: f64,
    /// Inputs τ_i at s_k (model input unit).
    pub tau: Vec<f64>,
    /// Inputs relative to their limits (dimensionless).
    pub tau_normalized: Vec<f64>,
}

/// Severity of a `foxglove.Log` event (the values of `foxglove.LogLevel`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// 1
    Debug = 1,
    /// 2
    Info = 2,
    /// 3
    Warning = 3,
    /// 4
    Error = 4,
    /// 5
    Fatal = 5,
}

/// A `foxglove.Log` message.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LogMessage {
    /// `{sec, nsec}` of the event.
    pub timestamp: Timestamp,
    /// `foxglove.LogLevel` value.
    pub level: u8,
    /// Text of the event.
    pub message: String,
    /// Emitting component (`pvc`).
    pub name: String,
    /// Source file (empty).
    pub file: String,
    /// Source line (0).
    pub line: u32,
}

/// Foxglove's time: seconds and nanoseconds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Timestamp {
    /// Whole seconds.
    pub sec: u64,
    /// Nanoseconds within the second.
    pub nsec: u32,
}

enum Kind {
    Num,
    Bool,
    Str,
    Nums,
}

/// Field name, kind, unit (empty if none), description.
type Field = (&'static str, Kind, &'static str, &'static str);

fn state_fields() -> Vec<Field> {
    use Kind::*;
    vec![
        ("t", Num, "s", "simulated time"),
        ("sigma", Num, "1", "path parameter σ"),
        ("sigma_dot", Num, "1/s", "σ̇"),
        ("sigma_ddot", Num, "1/s^2", "σ̈ applied (eq. 3.14 saturated)"),
        ("gamma", Num, "1", "velocity profile scaling γ (appendix D.7)"),
        ("u", Num, "1/s^2", "unsaturated path acceleration u (eq. 3.14)"),
        ("sigma_ddot_min", Num, "1/s^2", "lower bound σ̈min (eq. 3.5)"),
        ("sigma_ddot_max", Num, "1/s^2", "upper bound σ̈max (eq. 3.5)"),
        ("v1_nominal", Num, "1/s", "nominal velocity profile v1(σ)"),
        ("v2_nominal", Num, "1/s^2", "nominal acceleration profile v2(σ)"),
        ("limits_active", Bool, "", "σ̈ saturated at a bound (appendix D.6)"),
        ("reason", Str, "", "why the PVC left the nominal profile this period"),
    ]
}

fn joints_fields() -> Vec<Field> {
    use Kind::*;
    vec![
        ("t", Num, "s", "simulated time"),
        ("sigma", Num, "1", "path parameter σ"),
        ("q_ref", Nums, "rad", "reference positions f(σ)"),
        ("q", Nums, "rad", "measured positions"),
        ("dq_ref", Nums, "rad/s", "reference velocities f'(σ)σ̇"),
        ("dq", Nums, "rad/s", "measured velocities"),
        ("error", Nums, "rad", "position error q_ref − q"),
        ("input", Nums, "input", "actuator input (rad/s for velocity-reference joint models, N·m for torque)"),
        ("input_min", Nums, "input", "lower input limits"),
        ("input_max", Nums, "input", "upper input limits"),
        ("input_normalized", Nums, "1", "input relative to its limit"),
    ]
}

fn tcp_fields() -> Vec<Field> {
    use Kind::*;
    vec![
        ("t", Num, "s", "simulated time"),
        ("sigma", Num, "1", "path parameter σ"),
        ("x", Num, "m", "TCP error along base x (reference − measured)"),
        ("y", Num, "m", "TCP error along base y"),
        ("z", Num, "m", "TCP error along base z"),
        ("norm", Num, "m", "Euclidean norm of the TCP error"),
    ]
}

fn nominal_fields() -> Vec<Field> {
    use Kind::*;
    vec![
        ("t", Num, "s", "nominal time at which the optimal profile reaches s"),
        ("s", Num, "1", "grid point s_k"),
        ("v1", Num, "1/s", "optimal velocity profile v1 = ṡ"),
        ("v2", Num, "1/s^2", "optimal acceleration profile v2 = s̈"),
        ("tau", Nums, "input", "inputs τ_i"),
        ("tau_normalized", Nums, "1", "inputs relative to their limits"),
    ]
}

fn object_schema(title: &str, description: &str, fields: &[Field]) -> Value {
    let mut props = serde_json::Map::new();
    for (name, kind, unit, desc) in fields {
        let text = if unit.is_empty() { desc.to_string() } else { format!("{desc} [{unit}]") };
        let v = match kind {
            Kind::Num => json!({"type": "number", "description": text}),
            Kind::Bool => json!({"type": "boolean", "description": text}),
            Kind::Str => json!({"type": "string", "description": text}),
            Kind::Nums => {
                json!({"type": "array", "items": {"type": "number"}, "description": text})
            }
        };
        props.insert(name.to_string(), v);
    }
    let required: Vec<&str> = fields.iter().map(|f| f.0).collect();
    json!({"title": title, "description": description, "type": "object", "properties": props, "required": required})
}

/// The `foxglove.Log` JSON schema (as published in foxglove/schemas).
pub fn foxglove_log_schema() -> Value {
    json!({
        "title": "foxglove.Log",
        "description": "A log message",
        "type": "object",
        "properties": {
            "timestamp": {"type": "object", "title": "time", "description": "Timestamp of log message",
                "properties": {"sec": {"type": "integer", "minimum": 0},
                               "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}},
            "level": {"title": "foxglove.LogLevel", "description": "Log level",
                "oneOf": [{"title": "UNKNOWN", "const": 0}, {"title": "DEBUG", "const": 1},
                          {"title": "INFO", "const": 2}, {"title": "WARNING", "const": 3},
                          {"title": "ERROR", "const": 4}, {"title": "FATAL", "const": 5}]},
            "message": {"type": "string", "description": "Log message"},
            "name": {"type": "string", "description": "Process or node name"},
            "file": {"type": "string", "description": "Filename"},
            "line": {"type": "integer", "minimum": 0, "description": "Line number in the file"}
        }
    })
}

/// Every pvc topic with its schema name and JSON schema.
pub fn layout() -> Vec<(&'static str, &'static str, Value)> {
    vec![
        (
            TOPIC_STATE,
            "pvc.PvcState",
            object_schema("pvc.PvcState", "PVC state after one control period", &state_fields()),
        ),
        (
            TOPIC_JOINTS,
            "pvc.Joints",
            object_schema("pvc.Joints", "Joint references, measurements and inputs", &joints_fields()),
        ),
        (
            TOPIC_TCP_ERROR,
            "pvc.TcpError",
            object_schema("pvc.TcpError", "Tool centre point error in the base frame", &tcp_fields()),
        ),
        (
            TOPIC_NOMINAL,
            "pvc.NominalPoint",
            object_schema("pvc.NominalPoint", "One grid point of the optimal profile", &nominal_fields()),
        ),
        (TOPIC_LOG, "foxglove.Log", foxglove_log_schema()),
    ]
}

/// `topic.field → unit` for every numeric field of the layout (the `units` entries of the
/// `pvc` metadata record).
pub fn units() -> BTreeMap<String, String> {
    let topics = [
        (TOPIC_STATE, state_fields()),
        (TOPIC_JOINTS, joints_fields()),
        (TOPIC_TCP_ERROR, tcp_fields()),
        (TOPIC_NOMINAL, nominal_fields()),
    ];
    let mut out = BTreeMap::new();
    for (topic, fields) in topics {
        for (name, _, unit, _) in fields {
            if !unit.is_empty() {
                out.insert(format!("unit:{topic}.{name}"), unit.to_string());
            }
        }
    }
    out
}

/// What a run log records about where it came from (the `pvc` metadata record).
#[derive(Clone, Debug, Default)]
pub struct RunInfo {
    /// The command that produced the log (e.g. `pvc-cli simulate examples/02_irb140.toml`).
    pub command: String,
    /// Path of the problem file, as given.
    pub problem_file: String,
    /// Full text of the problem file.
    pub problem_text: String,
    /// Number of joints.
    pub joints: usize,
    /// Unit of the actuator inputs (e.g. `rad/s`, `N·m`).
    pub input_unit: String,
    /// Further entries to record.
    pub extra: BTreeMap<String, String>,
}

/// A pvc run log: the topic layout of this module on top of a [`McapLog`] writing into `W`
/// (by default the [`LogFile`] of [`RunLog::create`]). Channels are added on first use, so a
/// log lists only topics it has messages on.
pub struct RunLog<W: Write + Seek = LogFile> {
    log: McapLog<W>,
    channels: BTreeMap<&'static str, Channel>,
    last_time: f64,
    errors: usize,
}

impl RunLog<LogFile> {
    /// Starts a run log in a [`LogFile`] at `path` and writes the `pvc` metadata.
    pub fn create(path: &Path, info: &RunInfo) -> Result<Self, LogError> {
        Self::new(LogFile::create(path)?, path, info)
    }

    /// Finishes the log and moves it into place; returns its path.
    pub fn finish(self) -> Result<PathBuf, LogError> {
        self.into_inner()?.commit()
    }
}

impl<W: Write + Seek> RunLog<W> {
    /// Starts a run log in `w` (`name`: the file it will be, for errors) and writes the `pvc`
    /// metadata.
    pub fn new(w: W, name: &Path, info: &RunInfo) -> Result<Self, LogError> {
        let mut log = McapLog::new(w, name)?;
        let mut meta = units();
        meta.insert("command".into(), info.command.clone());
        meta.insert("problem_file".into(), info.problem_file.clone());
        meta.insert("problem".into(), info.problem_text.clone());
        meta.insert("joints".into(), info.joints.to_string());
        meta.insert("input_unit".into(), info.input_unit.clone());
        meta.insert("time_base".into(), "simulated time, s from the start of the run".into());
        meta.insert("pvc_version".into(), env!("CARGO_PKG_VERSION").into());
        meta.extend(info.extra.clone());
        log.metadata("pvc", meta)?;
        Ok(Self { log, channels: BTreeMap::new(), last_time: 0.0, errors: 0 })
    }

    /// The path the finished log will have.
    pub fn path(&self) -> &Path {
        self.log.path()
    }

    fn channel(&mut self, topic: &'static str) -> Result<Channel, LogError> {
        if let Some(c) = self.channels.get(topic) {
            return Ok(*c);
        }
        let (_, name, schema) = layout().into_iter().find(|(t, _, _)| *t == topic).unwrap_or((topic, "", Value::Null));
        let c = self.log.add_channel(topic, name, &schema, &BTreeMap::new())?;
        self.channels.insert(topic, c);
        Ok(c)
    }

    fn put<T: Serialize>(&mut self, topic: &'static str, t: f64, msg: &T) -> Result<(), LogError> {
        let c = self.channel(topic)?;
        self.log.write(c, t, msg)?;
        if t > self.last_time {
            self.last_time = t;
        }
        Ok(())
    }

    /// Logs the PVC state at its time `m.t`.
    pub fn state(&mut self, m: &PvcState) -> Result<(), LogError> {
        self.put(TOPIC_STATE, m.t, m)
    }

    /// Logs joint data at its time `m.t`.
    pub fn joints(&mut self, m: &Joints) -> Result<(), LogError> {
        self.put(TOPIC_JOINTS, m.t, m)
    }

    /// Logs the TCP error at its time `m.t`.
    pub fn tcp_error(&mut self, m: &TcpError) -> Result<(), LogError> {
        self.put(TOPIC_TCP_ERROR, m.t, m)
    }

    /// Logs one grid point of the nominal profile at its nominal time `m.t`.
    pub fn nominal(&mut self, m: &NominalPoint) -> Result<(), LogError> {
        self.put(TOPIC_NOMINAL, m.t, m)
    }

    /// Logs an event (`foxglove.Log` on `/log`) at time `t` (s).
    pub fn event(&mut self, t: f64, level: Level, message: &str) -> Result<(), LogError> {
        let ns = crate::writer::seconds_to_ns(t).unwrap_or(0);
        let timestamp = Timestamp { sec: ns / 1_000_000_000, nsec: (ns % 1_000_000_000) as u32 };
        let msg = LogMessage {
            timestamp,
            level: level as u8,
            message: message.to_string(),
            name: "pvc".into(),
            file: String::new(),
            line: 0,
        };
        if level >= Level::Error {
            self.errors += 1;
        }
        self.put(TOPIC_LOG, t, &msg)
    }

    /// Number of events of level `Error` or worse logged so far.
    pub fn error_count(&self) -> usize {
        self.errors
    }

    /// The latest log time written so far (s): where an error event belongs when a run stops.
    pub fn last_time(&self) -> f64 {
        self.last_time
    }

    /// Writes the `summary` metadata record (run figures such as `traversal_time`).
    pub fn summary(&mut self, entries: BTreeMap<String, String>) -> Result<(), LogError> {
        self.log.metadata("summary", entries)
    }

    /// Finishes the MCAP and hands back the writer.
    pub fn into_inner(self) -> Result<W, LogError> {
        self.log.finish()
    }
}

//! Reading a finished log back: what it holds (topics, counts, time span, metadata, events).
//!
//! Used by `pvc-cli inspect`; reads the whole file into memory.

use std::collections::BTreeMap;
use std::path::Path;

use crate::topics::{LogMessage, TOPIC_LOG};
use crate::writer::LogError;

/// One topic of a log.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TopicInfo {
    /// Topic name.
    pub topic: String,
    /// Schema name (e.g. `pvc.PvcState`).
    pub schema_name: String,
    /// Schema encoding (`jsonschema`).
    pub schema_encoding: String,
    /// Message encoding (`json`).
    pub message_encoding: String,
    /// Number of messages.
    pub messages: u64,
    /// Log time of the first message (s).
    pub first_time: f64,
    /// Log time of the last message (s).
    pub last_time: f64,
}

/// One `foxglove.Log` event.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EventInfo {
    /// Log time (s).
    pub time: f64,
    /// `foxglove.LogLevel` value (1 debug … 5 fatal).
    pub level: u8,
    /// Text.
    pub message: String,
}

/// What a log holds.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LogInfo {
    /// Topics, sorted by name.
    pub topics: Vec<TopicInfo>,
    /// Total number of messages.
    pub messages: u64,
    /// Earliest and latest log time over all messages (s); `None` when there are none.
    pub time_span: Option<(f64, f64)>,
    /// Metadata records by name (`pvc`, `summary`).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Events on `/log`, in file order.
    pub events: Vec<EventInfo>,
}

fn ns_to_s(ns: u64) -> f64 {
    ns as f64 * 1e-9
}

/// Reads the log at `path`.
pub fn inspect(path: &Path) -> Result<LogInfo, LogError> {
    let buf = std::fs::read(path).map_err(|source| LogError::Io { path: path.to_path_buf(), source })?;
    inspect_bytes(&buf, path)
}

/// Reads a log held in memory (`path` names it in errors).
pub fn inspect_bytes(buf: &[u8], path: &Path) -> Result<LogInfo, LogError> {
    let bad = |e: mcap::McapError| LogError::NotMcap { path: path.to_path_buf(), reason: e.to_string() };
    let summary = mcap::Summary::read(buf).map_err(bad)?;
    let Some(summary) = summary else {
        return Err(LogError::NotMcap {
            path: path.to_path_buf(),
            reason: "no summary section (unfinished file?)".into(),
        });
    };
    let mut metadata = BTreeMap::new();
    for index in &summary.metadata_indexes {
        let m = mcap::read::metadata(buf, index).map_err(bad)?;
        metadata.insert(m.name, m.metadata);
    }
    let mut topics: BTreeMap<u16, TopicInfo> = BTreeMap::new();
    for (id, ch) in &summary.channels {
        let (schema_name, schema_encoding) =
            ch.schema.as_ref().map(|s| (s.name.clone(), s.encoding.clone())).unwrap_or_default();
        let info = TopicInfo {
            topic: ch.topic.clone(),
            schema_name,
            schema_encoding,
            message_encoding: ch.message_encoding.clone(),
            messages: 0,
            first_time: f64::INFINITY,
            last_time: f64::NEG_INFINITY,
        };
        topics.insert(*id, info);
    }
    let mut events = Vec::new();
    let mut span: Option<(u64, u64)> = None;
    let mut total = 0;
    for message in mcap::MessageStream::new(buf).map_err(bad)? {
        let message = message.map_err(bad)?;
        total += 1;
        let t = ns_to_s(message.log_time);
        span = Some(match span {
            None => (message.log_time, message.log_time),
            Some((a, b)) => (a.min(message.log_time), b.max(message.log_time)),
        });
        if let Some(info) = topics.get_mut(&message.channel.id) {
            info.messages += 1;
            info.first_time = info.first_time.min(t);
            info.last_time = info.last_time.max(t);
        }
        if message.channel.topic == TOPIC_LOG {
            if let Ok(log) = serde_json::from_slice::<LogMessage>(&message.data) {
                events.push(EventInfo { time: t, level: log.level, message: log.message });
            }
        }
    }
    let mut topics: Vec<TopicInfo> = topics.into_values().collect();
    topics.sort_by(|a, b| a.topic.cmp(&b.topic));
    let time_span = span.map(|(a, b)| (ns_to_s(a), ns_to_s(b)));
    Ok(LogInfo { topics, messages: total, time_span, metadata, events })
}

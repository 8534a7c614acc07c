//! A generic MCAP writer for JSON messages with JSON-schema channels, over any
//! `Write + Seek` the caller owns (as the `mcap` crate's writer); [`crate::file::LogFile`] is
//! the file a CLI or Python run writes into. Dropped unfinished (an error half way, a panic),
//! the MCAP is still finished by `mcap`'s own `Drop`, so a failed run leaves a valid log.
//! Times are seconds in the caller's time base (pvc uses simulated time), stored as
//! nanoseconds.

use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;

/// Schema encoding of every channel pvc writes (what Foxglove reads without plugins).
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// Message encoding of every channel pvc writes.
pub const MESSAGE_ENCODING: &str = "json";

/// What went wrong while writing or reading a log.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The directory the log should go into does not exist.
    #[error("cannot write MCAP log {path}: directory {dir} does not exist")]
    MissingDirectory {
        /// The requested log path.
        path: PathBuf,
        /// Its parent directory.
        dir: PathBuf,
    },
    /// An I/O error on a named file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The MCAP library refused a record.
    #[error("MCAP log {path}: {source}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: mcap::McapError,
    },
    /// A message could not be encoded as JSON.
    #[error("MCAP log {path}: cannot encode a message on {topic} as JSON: {source}")]
    Json {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The underlying error.
        source: serde_json::Error,
    },
    /// A log time that is negative or not finite.
    #[error("MCAP log {path}: log time {time} s on {topic} is not a finite time ≥ 0")]
    BadTime {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The offending time in seconds.
        time: f64,
    },
    /// A file that is not a finished MCAP (no summary section) or is corrupt.
    #[error("{path}: not a readable, finished MCAP file: {reason}")]
    NotMcap {
        /// The file.
        path: PathBuf,
        /// What the reader said.
        reason: String,
    },
}

/// A channel added to a [`McapLog`]; pass it to [`McapLog::write`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Channel {
    id: u16,
}

/// Converts seconds to MCAP nanoseconds; `None` for negative or non-finite times.
pub fn seconds_to_ns(t: f64) -> Option<u64> {
    if (0.0..1.8e10).contains(&t) {
        Some((t * 1e9).round() as u64)
    } else {
        None
    }
}

/// An MCAP being written into `W`: JSON messages on JSON-schema channels, metadata records.
pub struct McapLog<W: Write + Seek> {
    writer: mcap::Writer<W>,
    dest: PathBuf,
    topics: BTreeMap<u16, (String, u32)>,
}

impl<W: Write + Seek> McapLog<W> {
    /// Starts an MCAP in `w`; `name` (the file it will be) names it in errors.
    pub fn new(w: W, name: &Path) -> Result<Self, LogError> {
        let options = mcap::WriteOptions::new().library(concat!("pvc-log ", env!("CARGO_PKG_VERSION")));
        let writer = options.create(w).map_err(|source| LogError::Mcap { path: name.to_path_buf(), source })?;
        Ok(Self { writer, dest: name.to_path_buf(), topics: BTreeMap::new() })
    }

    /// The name of the log (its destination file).
    pub fn path(&self) -> &Path {
        &self.dest
    }

    fn mcap_err(&self, source: mcap::McapError) -> LogError {
        LogError::Mcap { path: self.dest.clone(), source }
    }

    /// Adds a channel `topic` whose messages are JSON described by the JSON schema `schema`
    /// named `schema_name` (e.g. `foxglove.Log`). Channel metadata is optional.
    pub fn add_channel(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema: &serde_json::Value,
        metadata: &BTreeMap<String, String>,
    ) -> Result<Channel, LogError> {
        let data = schema.to_string();
        let schema_id = self.writer.add_schema(schema_name, SCHEMA_ENCODING, data.as_bytes());
        let schema_id = schema_id.map_err(|e| self.mcap_err(e))?;
        let id = self.writer.add_channel(schema_id, topic, MESSAGE_ENCODING, metadata);
        let id = id.map_err(|e| self.mcap_err(e))?;
        self.topics.insert(id, (topic.to_string(), 0));
        Ok(Channel { id })
    }

    /// Writes `message` as JSON on `channel` at log (and publish) time `time` seconds.
    pub fn write<T: Serialize + ?Sized>(&mut self, channel: Channel, time: f64, message: &T) -> Result<(), LogError> {
        let (topic, seq) = self.topics.get(&channel.id).cloned().unwrap_or_default();
        let Some(ns) = seconds_to_ns(time) else {
            return Err(LogError::BadTime { path: self.dest.clone(), topic, time });
        };
        let data = serde_json::to_vec(message).map_err(|source| LogError::Json {
            path: self.dest.clone(),
            topic: topic.clone(),
            source,
        })?;
        let header =
            mcap::records::MessageHeader { channel_id: channel.id, sequence: seq, log_time: ns, publish_time: ns };
        let r = self.writer.write_to_known_channel(&header, &data);
        r.map_err(|e| self.mcap_err(e))?;
        if let Some(entry) = self.topics.get_mut(&channel.id) {
            entry.1 = entry.1.wrapping_add(1);
        }
        Ok(())
    }

    /// Writes a metadata record `name` with string entries.
    pub fn metadata(&mut self, name: &str, entries: BTreeMap<String, String>) -> Result<(), LogError> {
        let record = mcap::records::Metadata { name: name.to_string(), metadata: entries };
        let r = self.writer.write_metadata(&record);
        r.map_err(|e| self.mcap_err(e))
    }

    /// Finishes the MCAP (summary section, footer) and hands back the writer.
    pub fn finish(mut self) -> Result<W, LogError> {
        self.writer.finish().map_err(|e| self.mcap_err(e))?;
        Ok(self.writer.into_inner())
    }
}

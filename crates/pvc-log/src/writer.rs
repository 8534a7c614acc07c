//! A generic MCAP writer for JSON messages with JSON-schema channels.
//!
//! [`McapLog`] writes to a temporary file beside the destination and renames it into place
//! when the log is finished, so the destination is never a half-written file. If the owner
//! drops the log without finishing it (an error half way, a panic), `Drop` still finishes the
//! MCAP and renames it: a run that fails leaves a valid, finished file with whatever it logged.
//! Times are seconds in the caller's time base (pvc uses simulated time), stored as
//! nanoseconds.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;
use tempfile::TempPath;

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

/// An MCAP file being written: JSON messages on JSON-schema channels, metadata records.
pub struct McapLog {
    writer: Option<mcap::Writer<BufWriter<File>>>,
    temp: Option<TempPath>,
    dest: PathBuf,
    topics: BTreeMap<u16, (String, u32)>,
}

impl McapLog {
    /// Starts a log that will appear at `path` when finished (or dropped). Fails, creating
    /// nothing, when the parent directory does not exist or cannot be written.
    pub fn create(path: &Path) -> Result<Self, LogError> {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(LogError::MissingDirectory { path: path.to_path_buf(), dir });
        }
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let io_err = |source| LogError::Io { path: path.to_path_buf(), source };
        let temp =
            tempfile::Builder::new().prefix(&format!(".{name}.")).suffix(".part").tempfile_in(&dir).map_err(io_err)?;
        let (file, temp) = temp.into_parts();
        let options = mcap::WriteOptions::new().library(concat!("pvc-log ", env!("CARGO_PKG_VERSION")));
        let writer = options
            .create(BufWriter::new(file))
            .map_err(|source| LogError::Mcap { path: path.to_path_buf(), source })?;
        Ok(Self { writer: Some(writer), temp: Some(temp), dest: path.to_path_buf(), topics: BTreeMap::new() })
    }

    /// The path the finished log will have.
    pub fn path(&self) -> &Path {
        &self.dest
    }

    fn mcap_err(&self, source: mcap::McapError) -> LogError {
        LogError::Mcap { path: self.dest.clone(), source }
    }

    fn writer(&mut self) -> &mut mcap::Writer<BufWriter<File>> {
        // `writer` is only taken by `finish`, which consumes `self` (or by `Drop`).
        self.writer.as_mut().expect("McapLog used after finish")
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
        let w = self.writer();
        let schema_id = w.add_schema(schema_name, SCHEMA_ENCODING, data.as_bytes());
        let schema_id = schema_id.map_err(|e| self.mcap_err(e))?;
        let id = self.writer().add_channel(schema_id, topic, MESSAGE_ENCODING, metadata);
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
        let r = self.writer().write_to_known_channel(&header, &data);
        r.map_err(|e| self.mcap_err(e))?;
        if let Some(entry) = self.topics.get_mut(&channel.id) {
            entry.1 = entry.1.wrapping_add(1);
        }
        Ok(())
    }

    /// Writes a metadata record `name` with string entries.
    pub fn metadata(&mut self, name: &str, entries: BTreeMap<String, String>) -> Result<(), LogError> {
        let record = mcap::records::Metadata { name: name.to_string(), metadata: entries };
        let r = self.writer().write_metadata(&record);
        r.map_err(|e| self.mcap_err(e))
    }

    /// Finishes the MCAP (summary section, footer), flushes it to disk and renames it to its
    /// destination. Returns the destination path.
    pub fn finish(mut self) -> Result<PathBuf, LogError> {
        self.finish_inner()
    }

    fn finish_inner(&mut self) -> Result<PathBuf, LogError> {
        let dest = self.dest.clone();
        let io_err = |source| LogError::Io { path: dest.clone(), source };
        if let Some(mut writer) = self.writer.take() {
            writer.finish().map_err(|source| LogError::Mcap { path: dest.clone(), source })?;
            let mut buf = writer.into_inner();
            buf.flush().map_err(io_err)?;
            let file = buf.into_inner().map_err(|e| io_err(e.into_error()))?;
            file.sync_all().map_err(io_err)?;
            // temporary files are created 0600; a log is an ordinary, readable file
            #[cfg(unix)]
            {
                use std::os::unix::fs::PermissionsExt;
                let _ = file.set_permissions(std::fs::Permissions::from_mode(0o644));
            }
        }
        if let Some(temp) = self.temp.take() {
            temp.persist(&dest).map_err(|e| io_err(e.error))?;
        }
        Ok(dest)
    }
}

impl Drop for McapLog {
    fn drop(&mut self) {
        // A log dropped unfinished (error half way, panic) is still finished and kept.
        let _ = self.finish_inner();
    }
}

//! The file a run log is written into: [`LogFile`], a `Write + Seek` over pvc-io's
//! [`OutputFile`] (pvc's one output module: temporary file and rename for a regular file,
//! in place for `/dev/null`, a FIFO or `-`, every write error an error naming the file).
//!
//! Unlike a plain output, a log is committed when dropped unfinished too: `mcap`'s own
//! `Drop` finishes the MCAP first, so a run that fails or is interrupted half way still
//! leaves a valid log of what ran, and no temporary file.

use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use pvc_io::OutputFile;

use crate::writer::LogError;

/// A log file being written (see the module docs).
pub struct LogFile {
    out: Option<OutputFile>,
    dest: PathBuf,
}

impl LogFile {
    /// A log that will appear at `path` (`-`: stdout); fails, creating nothing, when the
    /// output cannot be written (missing directory, a directory, a block device, …).
    pub fn create(path: &Path) -> Result<Self, LogError> {
        let out = OutputFile::create(path)?;
        Ok(Self { out: Some(out), dest: path.to_path_buf() })
    }

    /// The destination.
    pub fn path(&self) -> &Path {
        &self.dest
    }

    /// Flushes, syncs and renames the file into place; returns its path.
    pub fn commit(mut self) -> Result<PathBuf, LogError> {
        self.commit_inner()
    }

    fn commit_inner(&mut self) -> Result<PathBuf, LogError> {
        if let Some(out) = self.out.take() {
            out.commit()?;
        }
        Ok(self.dest.clone())
    }

    fn out(&mut self) -> std::io::Result<&mut OutputFile> {
        self.out.as_mut().ok_or_else(|| std::io::Error::other("log file already committed"))
    }
}

impl Write for LogFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.out()?.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.out()?.flush()
    }
}

impl Seek for LogFile {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.out()?.seek(pos)
    }
}

impl Drop for LogFile {
    fn drop(&mut self) {
        // dropped uncommitted (an error half way): keep what was logged
        let _ = self.commit_inner();
    }
}

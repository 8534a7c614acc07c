//! The file a run log is written into: [`LogFile`], a `Write + Seek` over pvc-io's
//! [`OutputFile`] (pvc's one output module: temporary file and rename for a regular file,
//! in place for `/dev/null`, a FIFO or `-`, every write error an error naming the file).
//!
//! Unlike a plain output, a log is committed when dropped unfinished too: `mcap`'s own
//! `Drop` finishes the MCAP first, so a run that fails or is interrupted half way still
//! leaves a valid log of what ran, and no temporary file.
//!
//! The MCAP writer seeks back to finish each chunk; a stream that cannot seek (`-`,
//! `/dev/null`, a FIFO) gets the log built in memory and written out when committed (at most
//! `pvc_io::limits::MAX_RECORDED_PERIODS` periods, ~1.4 GB).

use std::io::{Cursor, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use pvc_io::OutputFile;

use crate::writer::LogError;

/// A log file being written (see the module docs).
pub struct LogFile {
    out: Option<OutputFile>,
    /// The log of a stream output, until committed.
    memory: Option<Cursor<Vec<u8>>>,
    dest: PathBuf,
}

impl LogFile {
    /// A log that will appear at `path` (`-`: stdout); fails, creating nothing, when the
    /// output cannot be written (missing directory, a directory, a block device, …).
    pub fn create(path: &Path) -> Result<Self, LogError> {
        let out = OutputFile::create(path)?;
        let memory = (!out.is_seekable()).then(|| Cursor::new(Vec::new()));
        Ok(Self { out: Some(out), memory, dest: path.to_path_buf() })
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
        if let Some(mut out) = self.out.take() {
            if let Some(memory) = self.memory.take() {
                out.write_all(memory.get_ref()).map_err(|e| out.error(e))?;
            }
            out.commit()?;
        }
        Ok(self.dest.clone())
    }

    fn sink(&mut self) -> std::io::Result<&mut dyn WriteSeek> {
        match (&mut self.memory, &mut self.out) {
            (Some(memory), _) => Ok(memory),
            (None, Some(out)) => Ok(out),
            (None, None) => Err(std::io::Error::other("log file already committed")),
        }
    }
}

trait WriteSeek: Write + Seek {}
impl<T: Write + Seek> WriteSeek for T {}

impl Write for LogFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.sink()?.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.sink()?.flush()
    }
}

impl Seek for LogFile {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.sink()?.seek(pos)
    }
}

impl Drop for LogFile {
    fn drop(&mut self) {
        // dropped uncommitted (an error half way): keep what was logged
        let _ = self.commit_inner();
    }
}

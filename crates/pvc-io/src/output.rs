//! The one way pvc writes an output: [`OutputFile`].
//!
//! - A regular file (new, existing, or the target of a symlink) is written to a temporary
//!   file `.pvcXXXXXX.tmp` in its directory — a short name, so a legal 255-byte file name
//!   still works — and renamed over the target by [`OutputFile::commit`]. Until then the
//!   target is untouched; dropping an uncommitted output (an error, an interruption) removes
//!   the temporary file. The replaced file keeps its permission bits; a new one gets
//!   `0666 & !umask`, as any program's.
//! - A character device (`/dev/null`, `/dev/full`, a terminal), a FIFO and `-` (stdout) are
//!   written in place and never replaced.
//! - Every write, flush and sync error is an [`IoError::Write`] naming the file; a full disk
//!   reads "no space left on device".

use std::fs::{File, OpenOptions, Permissions};
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use crate::target::{classify, Target};
use crate::IoError;

/// Buffer of every output (bytes).
const BUFFER: usize = 64 * 1024;

enum Sink {
    Temp { temp: BufWriter<NamedTempFile>, dest: PathBuf, mode: Option<u32> },
    InPlace(BufWriter<File>),
    Stdout(io::Stdout),
}

/// An output being written; see the module documentation. Implements [`Write`] and
/// [`Seek`] (stdout and FIFOs only report their position: `SeekFrom::Current(0)`).
pub struct OutputFile {
    shown: PathBuf,
    sink: Sink,
    position: u64,
}

impl OutputFile {
    /// Opens the output `path` (`-` for stdout) for writing; nothing is replaced yet.
    pub fn create(path: &Path) -> Result<Self, IoError> {
        let shown = path.to_path_buf();
        let sink = match classify(path)? {
            Target::Stdout => Sink::Stdout(io::stdout()),
            Target::InPlace { path: dev, .. } => {
                let f = OpenOptions::new().write(true).open(&dev).map_err(|e| IoError::write(&shown, e))?;
                Sink::InPlace(BufWriter::with_capacity(BUFFER, f))
            }
            Target::Replace { path: dest, dir, existing } => {
                let mode = existing.map(|(_, m)| m);
                let temp = tempfile::Builder::new()
                    .prefix(".pvc")
                    .suffix(".tmp")
                    .rand_bytes(6)
                    .permissions(Permissions::from_mode(mode.unwrap_or(0o666)))
                    .tempfile_in(&dir)
                    .map_err(|e| IoError::write(&shown, e))?;
                Sink::Temp { temp: BufWriter::with_capacity(BUFFER, temp), dest, mode }
            }
        };
        Ok(OutputFile { shown, sink, position: 0 })
    }

    /// The output as the user named it.
    pub fn path(&self) -> &Path {
        &self.shown
    }

    /// Whether [`Seek`] moves (a file) or only reports the position (stdout, FIFO, device).
    pub fn is_seekable(&self) -> bool {
        matches!(self.sink, Sink::Temp { .. })
    }

    /// Wraps an I/O error of a write to this output into an error naming it.
    pub fn error(&self, e: io::Error) -> IoError {
        IoError::write(self.display_name(), e)
    }

    fn display_name(&self) -> PathBuf {
        match self.sink {
            Sink::Stdout(_) => PathBuf::from("stdout"),
            _ => self.shown.clone(),
        }
    }

    /// Finishes the output: flushes, syncs a regular file to disk and renames it over the
    /// target. Any failure is an error naming the file and leaves the target as it was.
    pub fn commit(self) -> Result<(), IoError> {
        let name = self.display_name();
        let err = |e: io::Error| IoError::write(&name, e);
        match self.sink {
            Sink::Stdout(mut out) => out.flush().map_err(err),
            Sink::InPlace(mut w) => w.flush().map_err(err),
            Sink::Temp { temp, dest, mode } => {
                let temp = temp.into_inner().map_err(|e| err(e.into_error()))?;
                temp.as_file().sync_all().map_err(err)?;
                if let Some(mode) = mode {
                    // the umask narrowed the temporary file's bits; give back the target's own
                    temp.as_file().set_permissions(Permissions::from_mode(mode)).map_err(err)?;
                }
                temp.persist(&dest).map(|_| ()).map_err(|e| err(e.error))
            }
        }
    }
}

impl Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = match &mut self.sink {
            Sink::Temp { temp, .. } => temp.write(buf)?,
            Sink::InPlace(w) => w.write(buf)?,
            Sink::Stdout(out) => out.write(buf)?,
        };
        self.position += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.sink {
            Sink::Temp { temp, .. } => temp.flush(),
            Sink::InPlace(w) => w.flush(),
            Sink::Stdout(out) => out.flush(),
        }
    }
}

impl Seek for OutputFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        match (&mut self.sink, pos) {
            (Sink::Temp { temp, .. }, _) => {
                self.position = temp.seek(pos)?;
                Ok(self.position)
            }
            (_, SeekFrom::Current(0)) => Ok(self.position),
            _ => Err(io::Error::new(io::ErrorKind::Unsupported, "this output is a stream and cannot seek")),
        }
    }
}

/// Writes `bytes` to the output `path` (see [`OutputFile`]).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let mut out = OutputFile::create(path)?;
    out.write_all(bytes).map_err(|e| out.error(e))?;
    out.commit()
}

/// Prints `text` and a newline on stdout and flushes it: a failed write (a full device, a
/// closed pipe — see [`IoError::is_broken_pipe`]) is an error naming `stdout`.
pub fn print_stdout(text: &str) -> Result<(), IoError> {
    let mut out = io::stdout().lock();
    let err = |e| IoError::write("stdout", e);
    out.write_all(text.trim_end().as_bytes()).map_err(err)?;
    out.write_all(b"\n").map_err(err)?;
    out.flush().map_err(err)
}

//! Files that appear only complete: written to a temporary file beside the destination and
//! renamed into place — the one implementation of that pattern in pvc, used for every output
//! file of the CLI (through its `output` module) and for Python's logs.
//!
//! - [`write_atomic`]: bytes to a file; on any error nothing is left behind.
//! - [`LogFile`]: the `Write + Seek` target of a [`crate::RunLog`]; renamed into place when
//!   committed **or dropped**, so a run that fails half way still leaves its (finished) log.

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use tempfile::{NamedTempFile, TempPath};

use crate::writer::LogError;

/// Checks, before any work, that `path` could be created: its directory exists.
pub fn check_dir(path: &Path) -> Result<PathBuf, LogError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(LogError::MissingDirectory { path: path.to_path_buf(), dir });
    }
    Ok(dir)
}

/// A temporary file beside `path` whose name ends in `suffix` (a renderer that writes to a
/// path may need the real extension); [`persist`] moves it into place.
pub fn temp_beside(path: &Path, suffix: &str) -> Result<NamedTempFile, LogError> {
    let dir = check_dir(path)?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(suffix)
        .tempfile_in(dir)
        .map_err(|source| LogError::Io { path: path.to_path_buf(), source })
}

/// Syncs a finished file and gives it the usual permissions (temporary files are 0600).
fn settle(file: &File) -> std::io::Result<()> {
    file.sync_all()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        file.set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    Ok(())
}

/// Syncs a finished temporary file and renames it to `path`.
pub fn persist(temp: NamedTempFile, path: &Path) -> Result<(), LogError> {
    let io = |source| LogError::Io { path: path.to_path_buf(), source };
    settle(temp.as_file()).map_err(io)?;
    temp.persist(path).map(|_| ()).map_err(|e| io(e.error))
}

/// Writes `bytes` to `path` atomically: the file appears complete, or not at all.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), LogError> {
    let mut temp = temp_beside(path, ".part")?;
    temp.write_all(bytes).map_err(|source| LogError::Io { path: path.to_path_buf(), source })?;
    persist(temp, path)
}

/// A log file being written (see the module docs).
pub struct LogFile {
    out: Option<BufWriter<File>>,
    temp: Option<TempPath>,
    dest: PathBuf,
}

impl LogFile {
    /// A log that will appear at `path`; fails, creating nothing, when the directory does not
    /// exist or cannot be written.
    pub fn create(path: &Path) -> Result<Self, LogError> {
        let (file, temp) = temp_beside(path, ".part")?.into_parts();
        Ok(Self { out: Some(BufWriter::new(file)), temp: Some(temp), dest: path.to_path_buf() })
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
        let io = |source| LogError::Io { path: self.dest.clone(), source };
        if let Some(out) = self.out.take() {
            let file = out.into_inner().map_err(|e| io(e.into_error()))?;
            settle(&file).map_err(io)?;
        }
        if let Some(temp) = self.temp.take() {
            temp.persist(&self.dest).map_err(|e| io(e.error))?;
        }
        Ok(self.dest.clone())
    }

    fn out(&mut self) -> std::io::Result<&mut BufWriter<File>> {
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

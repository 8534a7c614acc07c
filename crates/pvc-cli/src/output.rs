//! Output files written atomically (temporary file in the same directory, then rename), so
//! bad input or a failure never leaves a partial file; and the result formats (JSON, CSV).

use std::io::Write;
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use crate::error::CliError;

fn parent_dir(path: &Path) -> Result<PathBuf, CliError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(CliError::OutputDir { file: path.to_path_buf(), dir });
    }
    Ok(dir)
}

/// Checks, before any work, that `path` could be created (its directory exists).
pub fn check_writable(path: &Path) -> Result<(), CliError> {
    parent_dir(path).map(|_| ())
}

/// A temporary file beside `path` whose name ends in `suffix`.
pub fn temp_beside(path: &Path, suffix: &str) -> Result<NamedTempFile, CliError> {
    let dir = parent_dir(path)?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(suffix)
        .tempfile_in(dir)
        .map_err(|e| CliError::Write { file: path.to_path_buf(), message: e.to_string() })
}

/// Gives a finished file the usual permissions (temporary files are created 0600).
pub fn make_readable(file: &std::fs::File) {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = file.set_permissions(std::fs::Permissions::from_mode(0o644));
    }
    let _ = file;
}

/// Moves a finished temporary file to `path`.
pub fn persist(temp: NamedTempFile, path: &Path) -> Result<(), CliError> {
    make_readable(temp.as_file());
    temp.persist(path)
        .map(|_| ())
        .map_err(|e| CliError::Write { file: path.to_path_buf(), message: e.error.to_string() })
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let mut temp = temp_beside(path, ".part")?;
    let werr = |e: std::io::Error| CliError::Write { file: path.to_path_buf(), message: e.to_string() };
    temp.write_all(bytes).map_err(werr)?;
    temp.as_file().sync_all().map_err(werr)?;
    persist(temp, path)
}

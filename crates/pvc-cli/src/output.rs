//! Every file the CLI writes goes through here (JSON, CSV, plots, MCAP logs): checked before
//! any work, written to a temporary file beside the destination and renamed into place, so
//! bad input or a failure never leaves a partial file. The mechanism is pvc-log's (the one
//! temp-then-rename in pvc); this module is where a hardened writer will plug in.

use std::path::Path;

use pvc_log::{LogFile, RunInfo, RunLog};
use tempfile::NamedTempFile;

use crate::error::CliError;

fn mapped(path: &Path, e: pvc_log::LogError) -> CliError {
    match e {
        pvc_log::LogError::MissingDirectory { dir, .. } => CliError::OutputDir { file: path.to_path_buf(), dir },
        other => CliError::Write { file: path.to_path_buf(), message: other.to_string() },
    }
}

/// Checks, before any work, that `path` could be created (its directory exists).
pub fn check_writable(path: &Path) -> Result<(), CliError> {
    pvc_log::check_dir(path).map(|_| ()).map_err(|e| mapped(path, e))
}

/// Checks that a plot directory exists or can be created (its parent exists).
pub fn check_plot_dir(dir: &Path) -> Result<(), CliError> {
    if dir.is_dir() {
        return Ok(());
    }
    check_writable(dir)
}

/// Creates a plot directory (checked before with [`check_plot_dir`]).
pub fn create_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::Write { file: dir.to_path_buf(), message: e.to_string() })
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    pvc_log::write_atomic(path, bytes).map_err(|e| mapped(path, e))
}

/// A temporary file beside `path` ending in `suffix`, for a renderer that writes to a path.
pub fn temp_beside(path: &Path, suffix: &str) -> Result<NamedTempFile, CliError> {
    pvc_log::temp_beside(path, suffix).map_err(|e| mapped(path, e))
}

/// Moves a finished temporary file to `path`.
pub fn persist(temp: NamedTempFile, path: &Path) -> Result<(), CliError> {
    pvc_log::persist(temp, path).map_err(|e| mapped(path, e))
}

/// Starts an MCAP run log at `path` (renamed into place when finished, or when dropped).
pub fn run_log(path: &Path, info: &RunInfo) -> Result<RunLog<LogFile>, CliError> {
    let file = LogFile::create(path).map_err(|e| mapped(path, e))?;
    Ok(RunLog::new(file, path, info)?)
}

//! Every file the CLI writes goes through pvc-io (JSON, CSV, plots, MCAP logs): all outputs
//! of a run are checked against its inputs and each other before any work
//! ([`check_run`]), then each is written through a `pvc_io::OutputFile` (a temporary file
//! renamed over a regular file; in place for `/dev/null`, a FIFO or `-`).

use std::path::Path;

use pvc_log::{LogFile, RunInfo, RunLog};

use crate::error::CliError;

/// The files of one run: inputs (what they are, where), plain outputs and a plot directory
/// with the stem of its files (`solve` → `solve.svg`, `solve.png`).
pub struct RunFiles<'a> {
    /// Inputs, e.g. `("problem file", p.toml)`.
    pub inputs: Vec<(&'static str, &'a Path)>,
    /// Output files (`-o`, `--csv`, `--mcap`).
    pub outputs: Vec<&'a Path>,
    /// `--plot DIR` and the stem of its files.
    pub plot: Option<(&'a Path, &'static str)>,
}

/// Checks every output of a run before any work: none is an input (by device and inode),
/// no two are one file, each can be written (see `pvc_io::Plan`).
pub fn check_run(files: &RunFiles) -> Result<(), CliError> {
    let mut plan = pvc_io::Plan::new();
    for (what, path) in &files.inputs {
        plan.input(what, path)?;
    }
    for path in &files.outputs {
        plan.output(path)?;
    }
    if let Some((dir, stem)) = files.plot {
        plan.directory(dir, &[&format!("{stem}.svg"), &format!("{stem}.png")])?;
    }
    Ok(())
}

/// Creates a plot directory (checked before by [`check_run`]).
pub fn create_dir(dir: &Path) -> Result<(), CliError> {
    Ok(pvc_io::plan::create_directory(dir)?)
}

/// Writes `bytes` to the output `path`.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    Ok(pvc_io::write_file(path, bytes)?)
}

/// Starts an MCAP run log at `path` (committed when finished, or when dropped unfinished).
pub fn run_log(path: &Path, info: &RunInfo) -> Result<RunLog<LogFile>, CliError> {
    Ok(RunLog::create(path, info)?)
}

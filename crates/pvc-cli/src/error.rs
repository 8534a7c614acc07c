//! The CLI's one error type: every failure becomes one clear message and a non-zero exit.
//!
//! Exit codes: 2 bad input (files, format, values), 3 infeasible or failed solve, 4 a
//! simulation that did not finish (its MCAP is still written), 1 anything else (I/O).

use std::path::{Path, PathBuf};

/// Everything that can go wrong in a command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A file that could not be read.
    #[error("cannot read {what} {}: {source}", file.display())]
    Read {
        /// What the file is (problem file, path CSV, result JSON, MCAP log).
        what: &'static str,
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A problem file (or a file it names) that is malformed or not admissible; the message
    /// locates the key (file:line:column, dotted key).
    #[error(transparent)]
    Spec(#[from] pvc_spec::SpecError),
    /// The optimiser found no admissible profile, or failed.
    #[error("solve failed: {0}")]
    Solve(String),
    /// A result JSON that could not be used.
    #[error("{}: {message}", file.display())]
    Result {
        /// The result file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The simulation did not finish (the MCAP log, if any, holds the error).
    #[error("simulation failed: {0}")]
    Simulation(String),
    /// An output could not be written.
    #[error("cannot write {}: {message}", file.display())]
    Write {
        /// The output file.
        file: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// An output file whose directory does not exist (checked before any work).
    #[error("cannot write {}: directory {} does not exist", file.display(), dir.display())]
    OutputDir {
        /// The output file.
        file: PathBuf,
        /// Its missing directory.
        dir: PathBuf,
    },
    /// The MCAP log failed.
    #[error(transparent)]
    Log(#[from] pvc_log::LogError),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Read { .. } | CliError::Spec(_) | CliError::Result { .. } | CliError::OutputDir { .. } => 2,
            CliError::Log(pvc_log::LogError::MissingDirectory { .. } | pvc_log::LogError::NotMcap { .. }) => 2,
            CliError::Solve(_) => 3,
            CliError::Simulation(_) => 4,
            CliError::Write { .. } | CliError::Log(_) => 1,
        }
    }
}

/// Reads a text file, naming it in the error.
pub fn read_text(file: &Path, what: &'static str) -> Result<String, CliError> {
    std::fs::read_to_string(file).map_err(|source| CliError::Read { what, file: file.to_path_buf(), source })
}

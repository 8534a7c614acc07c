//! The CLI's one error type: every failure becomes one clear message and a non-zero exit.
//!
//! Exit codes: 2 bad input (files, format, values, outputs that cannot be used), 3 infeasible
//! or failed solve, 4 a simulation that did not finish (its MCAP is still written), 1 an I/O
//! failure while writing, 130 / 143 interrupted by SIGINT / SIGTERM.

use std::path::PathBuf;

/// Everything that can go wrong in a command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// An input that cannot be read, an output that cannot be used or written, or an
    /// interruption (pvc-io names the file and the cause).
    #[error(transparent)]
    Io(#[from] pvc_io::IoError),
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
    /// An output that could not be rendered or encoded (a plot, JSON).
    #[error("cannot write {}: {message}", file.display())]
    Write {
        /// The output file.
        file: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Data a plot cannot show (infinite, or spanning more than `f64` holds).
    #[error("cannot plot {}: {message}", file.display())]
    Unplottable {
        /// The plot file.
        file: PathBuf,
        /// What cannot be drawn.
        message: String,
    },
    /// The MCAP log failed.
    #[error(transparent)]
    Log(#[from] pvc_log::LogError),
}

impl CliError {
    /// A write to a pipe whose reader has gone (`pvc-cli … | head`): the run ends quietly.
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, CliError::Io(e) | CliError::Log(pvc_log::LogError::Output(e)) if e.is_broken_pipe())
    }

    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Io(e) | CliError::Log(pvc_log::LogError::Output(e)) => e.exit_code(),
            CliError::Spec(pvc_spec::SpecError::Read(e)) => e.exit_code(),
            CliError::Spec(_) | CliError::Result { .. } | CliError::Unplottable { .. } => 2,
            CliError::Log(pvc_log::LogError::NotMcap { .. }) => 2,
            CliError::Solve(_) => 3,
            CliError::Simulation(_) => 4,
            CliError::Write { .. } | CliError::Log(_) => 1,
        }
    }
}

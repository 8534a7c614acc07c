//! pvc's one place for files and process-level safety, shared by `pvc-cli` and the Python
//! package:
//!
//! - [`output`]: every output file is written through [`OutputFile`]: a regular file (or
//!   the regular file a symlink points to) is written to a short-named temporary file beside
//!   it and renamed over it only when complete; character devices, FIFOs and `-` (stdout)
//!   are written in place and never replaced; directories, block devices, sockets and
//!   missing directories are refused; every write, flush and sync error is an error naming
//!   the file.
//! - [`plan`]: the pre-check of one run: every output is classified and compared with every
//!   input (device + inode, so symlinks and hard links are seen) before anything runs.
//! - [`input`]: bounded reads of files and stdin (`/dev/zero` is refused, not read forever).
//! - [`interrupt`]: SIGINT / SIGTERM set a flag that long loops poll, so a run can finish a
//!   valid log of what ran and exit 130 / 143.
//! - [`limits`]: the documented limit of every size a user controls.
//! - [`number`]: numbers in messages in a readable form (`1e-300`, not 300 digits).
//!
//! What this crate is not: it knows no file format (JSON, CSV, MCAP are the callers').
//! Unix only (device + inode identity, `access(2)`, signals).
//!
//! The shape of a command that uses it — check every input and output, read inputs with a
//! bound, run a loop that polls for interruption, then write the outputs:
//!
//! ```no_run
//! use std::io::Write;
//! use std::path::Path;
//! use pvc_io::{interrupt, limits, IoError, OutputFile, Plan};
//!
//! fn run(problem: &Path, log: &Path, summary: &Path) -> Result<(), IoError> {
//!     let mut plan = Plan::new();
//!     plan.input("problem file", problem)?;
//!     plan.output(log)?; // refused here if it is the problem file, a directory, …
//!     plan.output(summary)?;
//!     let _text = pvc_io::read_text(problem, "problem file", limits::MAX_TEXT_BYTES)?;
//!     interrupt::install()?;
//!     let mut out = OutputFile::create(log)?;
//!     for period in 0..1000 {
//!         if interrupt::requested().is_some() {
//!             break; // finish what ran: the log stays valid
//!         }
//!         writeln!(out, "period {period}").map_err(|e| out.error(e))?;
//!     }
//!     out.commit()?;
//!     pvc_io::write_file(summary, b"{}")?;
//!     interrupt::check() // Err(Interrupted) → exit 130 / 143
//! }
//!
//! fn main() -> std::process::ExitCode {
//!     match run(Path::new("p.toml"), Path::new("run.log"), Path::new("s.json")) {
//!         Ok(()) => std::process::ExitCode::SUCCESS,
//!         Err(e) => {
//!             eprintln!("error: {e}");
//!             std::process::ExitCode::from(e.exit_code())
//!         }
//!     }
//! }
//! ```

pub mod error;
pub mod input;
pub mod interrupt;
pub mod limits;
pub mod number;
pub mod output;
pub mod plan;
mod target;

pub use error::{describe, IoError};
pub use input::{read_bytes, read_text};
pub use interrupt::Signal;
pub use limits::OverLimit;
pub use number::Num;
pub use output::{print_stdout, write_file, OutputFile};
pub use plan::Plan;

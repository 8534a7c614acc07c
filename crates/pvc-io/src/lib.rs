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

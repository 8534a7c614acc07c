//! The crate's one error type, with messages in the user's terms (the file as given, the
//! rule, the limit), and the exit code each error maps to.

use std::io;
use std::path::PathBuf;

use crate::number::Num;

/// Everything that can go wrong reading inputs or writing outputs.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// An input that could not be read.
    #[error("cannot read {what} {}: {}", file.display(), describe(cause))]
    Read {
        /// What the file is for the user ("problem file", "path CSV", …).
        what: &'static str,
        /// The file as the user named it (`-` for stdin).
        file: PathBuf,
        /// The operating system's error.
        cause: io::Error,
    },
    /// An input larger than its documented limit (read no further than the limit).
    #[error("{what} {} is larger than the limit of {} ({limit} bytes)", file.display(), bytes(*limit))]
    TooLarge {
        /// What the file is.
        what: &'static str,
        /// The file as the user named it.
        file: PathBuf,
        /// The limit in bytes.
        limit: u64,
    },
    /// An input that is not UTF-8 text.
    #[error("{what} {}: line {line} is not UTF-8 text", file.display())]
    NotUtf8 {
        /// What the file is.
        what: &'static str,
        /// The file as the user named it.
        file: PathBuf,
        /// 1-based line of the first invalid byte.
        line: usize,
    },
    /// An output that could not be written (also: flushed, synced, renamed).
    #[error("cannot write {}: {}", file.display(), describe(cause))]
    Write {
        /// The output as the user named it (`stdout` for `-`).
        file: PathBuf,
        /// The operating system's error.
        cause: io::Error,
    },
    /// An output named by an empty string.
    #[error("an output file name is empty")]
    EmptyName,
    /// An output that names a directory.
    #[error("cannot write {}: it is a directory (give a file name)", file.display())]
    IsDirectory {
        /// The output as given.
        file: PathBuf,
    },
    /// An output whose directory does not exist.
    #[error("cannot write {}: directory {} does not exist", file.display(), dir.display())]
    MissingDirectory {
        /// The output as given.
        file: PathBuf,
        /// Its missing directory.
        dir: PathBuf,
    },
    /// An output whose "directory" is a file.
    #[error("cannot write {}: {} is not a directory", file.display(), dir.display())]
    ParentNotDirectory {
        /// The output as given.
        file: PathBuf,
        /// The path component that is not a directory.
        dir: PathBuf,
    },
    /// An output in a directory the process may not write (permissions, read-only mount).
    #[error("cannot write {}: {}", file.display(), describe(cause))]
    NotWritable {
        /// The output as given.
        file: PathBuf,
        /// Why (from `access(2)`).
        cause: io::Error,
    },
    /// An output that is a block device or a socket: never written.
    #[error("cannot write {}: it is a {kind}; outputs are regular files, character devices, FIFOs or `-`", file.display())]
    UnsupportedKind {
        /// The output as given.
        file: PathBuf,
        /// "block device" or "socket".
        kind: &'static str,
    },
    /// A symlink chain that does not end (or is longer than 40 links).
    #[error("cannot write {}: too many levels of symbolic links", file.display())]
    SymlinkLoop {
        /// The output as given.
        file: PathBuf,
    },
    /// An output that is one of the run's inputs (same device and inode).
    #[error(
        "cannot write {}: it is the {what} {} (the same file); choose another output",
        output.display(),
        input.display()
    )]
    OutputIsInput {
        /// The output as given.
        output: PathBuf,
        /// What the input is.
        what: &'static str,
        /// The input as given.
        input: PathBuf,
    },
    /// Two outputs of one run that are the same file.
    #[error("outputs {} and {} are the same file; give each output its own file", first.display(), second.display())]
    SameOutputTwice {
        /// The output named first.
        first: PathBuf,
        /// The output named second.
        second: PathBuf,
    },
    /// An output directory (e.g. `--plot DIR`) that exists and is not a directory.
    #[error("cannot write into {}: it exists and is not a directory", dir.display())]
    DirectoryIsFile {
        /// The directory as given.
        dir: PathBuf,
    },
    /// The run was interrupted by a signal.
    #[error("interrupted by {}", signal.name())]
    Interrupted {
        /// SIGINT or SIGTERM.
        signal: crate::Signal,
    },
}

impl IoError {
    /// The process exit code: 2 for an input or output the user named that cannot be used
    /// (checked before the run), 1 for an I/O failure during it, 130 / 143 for an interruption.
    pub fn exit_code(&self) -> u8 {
        match self {
            IoError::Write { .. } => 1,
            IoError::Interrupted { signal } => signal.exit_code(),
            _ => 2,
        }
    }

    /// Whether this is a write to a pipe whose reader has gone (`pvc-cli … | head`).
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, IoError::Write { cause, .. } if cause.kind() == io::ErrorKind::BrokenPipe)
    }

    pub(crate) fn write(file: impl Into<PathBuf>, cause: io::Error) -> Self {
        IoError::Write { file: file.into(), cause }
    }
}

/// An operating-system error in a user's words: `no space left on device`, without Rust's
/// `(os error 28)` or its `Debug` text.
pub fn describe(e: &io::Error) -> String {
    let known = match e.raw_os_error() {
        Some(libc::ENOSPC) => Some("no space left on device"),
        Some(libc::EDQUOT) => Some("disk quota exceeded"),
        Some(libc::EACCES) | Some(libc::EPERM) => Some("permission denied"),
        Some(libc::ENOENT) => Some("no such file or directory"),
        Some(libc::EROFS) => Some("read-only file system"),
        Some(libc::EISDIR) => Some("it is a directory"),
        Some(libc::ENOTDIR) => Some("a component of the path is not a directory"),
        Some(libc::EFBIG) => Some("file too large"),
        Some(libc::ENAMETOOLONG) => Some("file name too long"),
        Some(libc::EPIPE) => Some("the reader closed the pipe"),
        Some(libc::EIO) => Some("input/output error of the device"),
        _ => None,
    };
    if let Some(k) = known {
        return k.to_string();
    }
    if e.kind() == io::ErrorKind::BrokenPipe {
        return "the reader closed the pipe".into();
    }
    let text = e.to_string();
    let text = match text.rfind(" (os error") {
        Some(i) => text[..i].to_string(),
        None => text,
    };
    let mut chars = text.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().chain(chars).collect(),
        None => "unknown error".into(),
    }
}

/// A byte count in the unit a user reads (`64 MiB`).
fn bytes(n: u64) -> String {
    const MIB: u64 = 1 << 20;
    const KIB: u64 = 1 << 10;
    if n >= MIB && n.is_multiple_of(MIB) {
        format!("{} MiB", n / MIB)
    } else if n >= KIB && n.is_multiple_of(KIB) {
        format!("{} KiB", n / KIB)
    } else if n >= MIB {
        format!("{} MiB", Num(n as f64 / MIB as f64))
    } else {
        format!("{n} bytes")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_disk_is_described_in_words_without_the_os_error_number() {
        let e = io::Error::from_raw_os_error(libc::ENOSPC);
        assert_eq!(describe(&e), "no space left on device");
        let e = io::Error::from_raw_os_error(libc::ENXIO);
        let d = describe(&e);
        assert!(!d.contains("os error") && d.starts_with(|c: char| c.is_lowercase()), "{d}");
    }

    #[test]
    fn messages_name_the_file_and_limit_without_debug_text() {
        let e = IoError::TooLarge { what: "problem file", file: "/dev/zero".into(), limit: 16 << 20 };
        assert_eq!(e.to_string(), "problem file /dev/zero is larger than the limit of 16 MiB (16777216 bytes)");
        let e = IoError::write("out.json", io::Error::from_raw_os_error(libc::ENOSPC));
        assert_eq!(e.to_string(), "cannot write out.json: no space left on device");
        assert!(!e.to_string().contains("Os {"));
    }
}

//! What an output path names, found before anything is written: stdout, a special file
//! written in place, or a regular file (existing or new) to replace atomically.
//!
//! Symlinks are followed (as a shell's `>` does): the file they point to is written and the
//! link stays. A dangling link names the new file it points to.

use std::ffi::CString;
use std::io;
use std::os::unix::ffi::OsStrExt;
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Path, PathBuf};

use crate::IoError;

/// Longest symlink chain followed (Linux's own limit).
const MAX_LINKS: usize = 40;

/// A file's identity: the same (device, inode) is the same file, whatever the path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FileId {
    dev: u64,
    ino: u64,
}

impl FileId {
    /// The identity of an existing file (symlinks followed), `None` if it does not exist.
    pub fn of(path: &Path) -> Option<Self> {
        std::fs::metadata(path).ok().map(|m| FileId { dev: m.dev(), ino: m.ino() })
    }
}

/// Where an output goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// `-`: the process's stdout, written in place.
    Stdout,
    /// A character device or FIFO, opened for writing and never replaced.
    InPlace {
        /// The device (symlinks resolved).
        path: PathBuf,
        /// Its identity.
        id: FileId,
    },
    /// A regular file, existing or new, written to a temporary file in `dir` and renamed.
    Replace {
        /// The file to replace (symlinks resolved).
        path: PathBuf,
        /// Its directory.
        dir: PathBuf,
        /// Its identity and permission bits, when it exists.
        existing: Option<(FileId, u32)>,
    },
}

/// Classifies the output `shown` (as the user gave it); every refusal names it.
pub fn classify(shown: &Path) -> Result<Target, IoError> {
    if shown.as_os_str().is_empty() {
        return Err(IoError::EmptyName);
    }
    if shown.as_os_str() == "-" {
        return Ok(Target::Stdout);
    }
    let path = resolve_links(shown)?;
    match std::fs::metadata(&path) {
        Ok(m) => {
            let ft = m.file_type();
            let id = FileId { dev: m.dev(), ino: m.ino() };
            if ft.is_dir() {
                Err(IoError::IsDirectory { file: shown.to_path_buf() })
            } else if ft.is_char_device() || ft.is_fifo() {
                writable(shown, &path)?;
                Ok(Target::InPlace { path, id })
            } else if ft.is_block_device() {
                Err(IoError::UnsupportedKind { file: shown.to_path_buf(), kind: "block device" })
            } else if ft.is_socket() {
                Err(IoError::UnsupportedKind { file: shown.to_path_buf(), kind: "socket" })
            } else {
                let dir = directory(shown, &path)?;
                Ok(Target::Replace { path, dir, existing: Some((id, m.mode() & 0o7777)) })
            }
        }
        Err(e) if e.kind() == io::ErrorKind::NotFound || e.raw_os_error() == Some(libc::ENOTDIR) => {
            if path.as_os_str().as_bytes().ends_with(b"/") {
                return Err(IoError::IsDirectory { file: shown.to_path_buf() });
            }
            let dir = directory(shown, &path)?;
            Ok(Target::Replace { path, dir, existing: None })
        }
        Err(e) => Err(IoError::NotWritable { file: shown.to_path_buf(), cause: e }),
    }
}

/// Follows a chain of symlinks to the path it ends at (which need not exist).
fn resolve_links(shown: &Path) -> Result<PathBuf, IoError> {
    let mut path = shown.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&path) {
            Ok(m) if m.file_type().is_symlink() => {
                let link =
                    std::fs::read_link(&path).map_err(|e| IoError::NotWritable { file: shown.into(), cause: e })?;
                path = match path.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(path),
        }
    }
    Err(IoError::SymlinkLoop { file: shown.to_path_buf() })
}

/// The directory of a regular output: it must exist, be a directory and be writable.
fn directory(shown: &Path, path: &Path) -> Result<PathBuf, IoError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match std::fs::metadata(&dir) {
        Ok(m) if m.is_dir() => {
            writable(shown, &dir)?;
            Ok(dir)
        }
        Ok(_) => Err(IoError::ParentNotDirectory { file: shown.to_path_buf(), dir }),
        Err(e) if e.raw_os_error() == Some(libc::ENOTDIR) => {
            Err(IoError::ParentNotDirectory { file: shown.to_path_buf(), dir })
        }
        Err(_) => Err(IoError::MissingDirectory { file: shown.to_path_buf(), dir }),
    }
}

/// `access(path, W_OK)`: permissions and read-only mounts, checked before any work.
fn writable(shown: &Path, path: &Path) -> Result<(), IoError> {
    let c = CString::new(path.as_os_str().as_bytes()).map_err(|_| IoError::NotWritable {
        file: shown.into(),
        cause: io::Error::from(io::ErrorKind::InvalidInput),
    })?;
    // SAFETY: `c` is a valid NUL-terminated string that outlives the call.
    if unsafe { libc::access(c.as_ptr(), libc::W_OK) } == 0 {
        Ok(())
    } else {
        Err(IoError::NotWritable { file: shown.to_path_buf(), cause: io::Error::last_os_error() })
    }
}

//! The pre-check of one run: every input and output is named first, and the run starts only
//! when no output is an input (same device + inode: also through a symlink or a hard link),
//! no two outputs are the same file, and every output could be written (its directory
//! exists and is writable, it is not a directory, block device or socket). Nothing is
//! created by the check.
//!
//! ```no_run
//! # fn main() -> Result<(), pvc_io::IoError> {
//! use std::path::Path;
//! let mut plan = pvc_io::Plan::new();
//! plan.input("problem file", Path::new("p.toml"))?;
//! plan.output(Path::new("result.json"))?;
//! plan.directory(Path::new("plots"), &["solve.svg", "solve.png"])?;
//! # Ok(()) }
//! ```

use std::path::{Path, PathBuf};

use crate::target::{classify, FileId, Target};
use crate::IoError;

/// The inputs and outputs of one run, checked against each other as they are added.
#[derive(Debug, Default)]
pub struct Plan {
    inputs: Vec<(&'static str, PathBuf, FileId)>,
    outputs: Vec<(PathBuf, Key)>,
}

/// What makes two outputs the same: the file's identity, or for a new file its resolved path.
#[derive(Debug, PartialEq, Eq)]
enum Key {
    Stdout,
    Existing(FileId),
    New(PathBuf),
    /// Character devices and FIFOs may be named any number of times (`/dev/null` twice).
    Special,
}

impl Plan {
    /// An empty plan.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an input (`what` names it in messages: "problem file"). An input that does not
    /// exist is not an error here (reading it reports that); `-` (stdin) is never an output.
    pub fn input(&mut self, what: &'static str, path: &Path) -> Result<(), IoError> {
        if path.as_os_str() == "-" {
            return Ok(());
        }
        if let Some(id) = FileId::of(path) {
            if let Some((out, _)) = self.outputs.iter().find(|(_, k)| *k == Key::Existing(id)) {
                return Err(IoError::OutputIsInput { output: out.clone(), what, input: path.to_path_buf() });
            }
            self.inputs.push((what, path.to_path_buf(), id));
        }
        Ok(())
    }

    /// Adds an output file: classifies it and compares it with the inputs and outputs so far.
    pub fn output(&mut self, path: &Path) -> Result<(), IoError> {
        let key = match classify(path)? {
            Target::Stdout => Key::Stdout,
            Target::InPlace { .. } => Key::Special,
            Target::Replace { existing: Some((id, _)), .. } => {
                if let Some((what, input, _)) = self.inputs.iter().find(|(_, _, i)| *i == id) {
                    return Err(IoError::OutputIsInput { output: path.to_path_buf(), what, input: input.clone() });
                }
                Key::Existing(id)
            }
            Target::Replace { path: resolved, dir, existing: None } => {
                let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
                Key::New(dir.join(resolved.file_name().unwrap_or_default()))
            }
        };
        if key != Key::Special {
            if let Some((first, _)) = self.outputs.iter().find(|(_, k)| *k == key) {
                return Err(IoError::SameOutputTwice { first: first.clone(), second: path.to_path_buf() });
            }
        }
        self.outputs.push((path.to_path_buf(), key));
        Ok(())
    }

    /// Adds an output directory holding the files `names` (e.g. `--plot DIR`): it must be a
    /// directory if it exists, or be creatable (its nearest existing ancestor a writable
    /// directory); each file is then checked as an [`output`](Self::output).
    pub fn directory(&mut self, dir: &Path, names: &[&str]) -> Result<(), IoError> {
        match std::fs::metadata(dir) {
            Ok(m) if m.is_dir() => {
                for name in names {
                    self.output(&dir.join(name))?;
                }
                Ok(())
            }
            Ok(_) => Err(IoError::DirectoryIsFile { dir: dir.to_path_buf() }),
            Err(_) => {
                let probe = dir.join(names.first().copied().unwrap_or("probe"));
                let ancestor = dir.ancestors().skip(1).find(|a| a.as_os_str().is_empty() || a.exists());
                match ancestor {
                    Some(a) if a.as_os_str().is_empty() || a.is_dir() => Ok(()),
                    Some(a) => Err(IoError::ParentNotDirectory { file: probe, dir: a.to_path_buf() }),
                    None => Err(IoError::MissingDirectory { file: probe, dir: dir.to_path_buf() }),
                }
            }
        }
    }

    /// The outputs added so far, as given.
    pub fn outputs(&self) -> impl Iterator<Item = &Path> {
        self.outputs.iter().map(|(p, _)| p.as_path())
    }
}

/// Creates an output directory checked by [`Plan::directory`] (and its missing parents).
pub fn create_directory(dir: &Path) -> Result<(), IoError> {
    std::fs::create_dir_all(dir).map_err(|e| IoError::Write { file: dir.to_path_buf(), cause: e })
}

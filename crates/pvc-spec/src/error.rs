//! The one error type of the problem format: what is wrong and where — the file, the line and
//! column of the offending key, the dotted key (`simulate.pvc.alpha`, `constraint[2].max`,
//! 1-based like the joints `q1…qn`).

use std::path::{Path, PathBuf};

/// Everything that can be wrong with a problem file or a file it names.
#[derive(Debug, thiserror::Error)]
pub enum SpecError {
    /// A file that could not be read.
    #[error("cannot read {what} {}: {source}", file.display())]
    Read {
        /// What the file is (problem file, path CSV, rows CSV).
        what: &'static str,
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A key of the problem file that is malformed, unknown, missing or not admissible.
    #[error("{}:{line}:{column}: {}{message}", file.display(), key_prefix(key))]
    Invalid {
        /// The problem file.
        file: PathBuf,
        /// Line of the key (1-based).
        line: usize,
        /// Column of the key (1-based, in characters).
        column: usize,
        /// The dotted key (empty for a syntax error).
        key: String,
        /// What is wrong, in the user's terms.
        message: String,
    },
    /// A value given as an argument (not from a file) that is not admissible.
    #[error("`{key}`: {message}")]
    Argument {
        /// The key of the problem format the argument stands for.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A CSV file named by the problem (a path recording, user rows) with a bad header or row.
    #[error("{}: {message}", file.display())]
    Csv {
        /// The CSV file.
        file: PathBuf,
        /// What is wrong and where (line, column name).
        message: String,
    },
}

fn key_prefix(key: &str) -> String {
    if key.is_empty() {
        String::new()
    } else {
        format!("`{key}`: ")
    }
}

/// Reads a text file, naming it in the error.
pub fn read_text(file: &Path, what: &'static str) -> Result<String, SpecError> {
    std::fs::read_to_string(file).map_err(|source| SpecError::Read { what, file: file.to_path_buf(), source })
}

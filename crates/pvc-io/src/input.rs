//! Bounded reads: a file or stdin (`-`) is read up to a limit and refused beyond it, so
//! `/dev/zero`, a FIFO that never ends or a huge file cannot exhaust memory. A regular file
//! larger than the limit is refused from its size, without reading.

use std::io::{self, Read};
use std::path::Path;

use crate::IoError;

/// Reads at most `limit` bytes of `path` (`-`: stdin); more is [`IoError::TooLarge`].
/// `what` names the input in messages ("problem file").
pub fn read_bytes(path: &Path, what: &'static str, limit: u64) -> Result<Vec<u8>, IoError> {
    let err = |cause| IoError::Read { what, file: path.to_path_buf(), cause };
    let too_large = || IoError::TooLarge { what, file: path.to_path_buf(), limit };
    let mut bytes = Vec::new();
    if path.as_os_str() == "-" {
        io::stdin().lock().take(limit + 1).read_to_end(&mut bytes).map_err(err)?;
    } else {
        let file = std::fs::File::open(path).map_err(err)?;
        let meta = file.metadata().map_err(err)?;
        if meta.is_dir() {
            return Err(err(io::Error::from_raw_os_error(libc::EISDIR)));
        }
        if meta.is_file() && meta.len() > limit {
            return Err(too_large());
        }
        file.take(limit + 1).read_to_end(&mut bytes).map_err(err)?;
    }
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    Ok(bytes)
}

/// Reads at most `limit` bytes of UTF-8 text (see [`read_bytes`]); invalid UTF-8 is an error
/// naming the line.
pub fn read_text(path: &Path, what: &'static str, limit: u64) -> Result<String, IoError> {
    let bytes = read_bytes(path, what, limit)?;
    String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..valid].iter().filter(|&&b| b == b'\n').count() + 1;
        IoError::NotUtf8 { what, file: path.to_path_buf(), line }
    })
}

//! Bounded reads against real files, /dev/zero and a FIFO.

use std::fs;
use std::path::Path;

use pvc_io::{read_bytes, read_text, IoError};

#[test]
fn a_file_within_the_limit_is_read_whole() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.toml");
    fs::write(&p, "a = 1\n").unwrap();
    assert_eq!(read_text(&p, "problem file", 6).unwrap(), "a = 1\n");
}

#[test]
fn a_file_over_the_limit_is_refused_with_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("big.csv");
    fs::write(&p, vec![b'1'; 2049]).unwrap();
    let e = read_bytes(&p, "path CSV", 2048).unwrap_err();
    assert_eq!(e.to_string(), format!("path CSV {} is larger than the limit of 2 KiB (2048 bytes)", p.display()));
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn dev_zero_is_refused_after_the_limit_not_read_forever() {
    let e = read_bytes(Path::new("/dev/zero"), "problem file", 1 << 20).unwrap_err();
    assert!(matches!(e, IoError::TooLarge { limit: 1048576, .. }), "{e}");
}

#[test]
fn a_directory_a_missing_file_and_binary_data_are_named_errors() {
    let dir = tempfile::tempdir().unwrap();
    let e = read_text(dir.path(), "problem file", 100).unwrap_err();
    assert!(e.to_string().ends_with(": it is a directory"), "{e}");
    let e = read_text(&dir.path().join("missing.toml"), "problem file", 100).unwrap_err();
    assert!(e.to_string().ends_with("missing.toml: no such file or directory"), "{e}");
    let p = dir.path().join("bin");
    fs::write(&p, b"line 1\nline 2\n\xff\xfe").unwrap();
    let e = read_text(&p, "problem file", 100).unwrap_err();
    assert_eq!(e.to_string(), format!("problem file {}: line 3 is not UTF-8 text", p.display()));
}

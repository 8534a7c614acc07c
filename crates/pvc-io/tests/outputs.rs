//! OutputFile and Plan against real files, symlinks, hard links, FIFOs and the null and full
//! devices (Linux; the CI runs as root, which is when replacing /dev/null would succeed).
//! The devices are private nodes with /dev/null's and /dev/full's numbers (1:3, 1:7), made
//! in a temporary directory, so that a regression cannot break the system's own.

use std::fs;
use std::io::{Read, Write};
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};

use pvc_io::{write_file, IoError, OutputFile, Plan};

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    v.sort();
    v
}

fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(path.as_os_str().as_encoded_bytes()).unwrap();
    assert_eq!(unsafe { libc_mkfifo(c.as_ptr(), 0o600) }, 0);
}

extern "C" {
    #[link_name = "mkfifo"]
    fn libc_mkfifo(path: *const std::ffi::c_char, mode: u32) -> i32;
    fn mknod(path: *const std::ffi::c_char, mode: u32, dev: u64) -> i32;
}

/// A device node `major:minor` (`S_IFCHR` or `S_IFBLK` in `kind`) named `name` in `dir`.
fn device(dir: &Path, name: &str, kind: u32, major: u64, minor: u64) -> PathBuf {
    let p = dir.join(name);
    let c = std::ffi::CString::new(p.as_os_str().as_encoded_bytes()).unwrap();
    let dev = (major << 8) | minor; // glibc's makedev for numbers < 256
    assert_eq!(unsafe { mknod(c.as_ptr(), kind | 0o666, dev) }, 0, "mknod {name} (needs root)");
    p
}

const S_IFCHR: u32 = 0o020000;
const S_IFBLK: u32 = 0o060000;

fn null_device(dir: &Path) -> PathBuf {
    device(dir, "null", S_IFCHR, 1, 3)
}

fn full_device(dir: &Path) -> PathBuf {
    device(dir, "full", S_IFCHR, 1, 7)
}

#[test]
fn a_regular_file_is_replaced_whole_and_keeps_its_permissions() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("r.json");
    fs::write(&p, "old").unwrap();
    fs::set_permissions(&p, fs::Permissions::from_mode(0o640)).unwrap();
    let ino = fs::metadata(&p).unwrap().ino();
    write_file(&p, b"new contents").unwrap();
    assert_eq!(fs::read_to_string(&p).unwrap(), "new contents");
    let m = fs::metadata(&p).unwrap();
    assert_eq!(m.mode() & 0o777, 0o640);
    assert_ne!(m.ino(), ino, "written through a temporary file and renamed");
    assert_eq!(entries(dir.path()), ["r.json"], "no temporary file left");
}

#[test]
fn an_uncommitted_output_leaves_the_target_untouched_and_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("keep.csv");
    fs::write(&p, "precious").unwrap();
    {
        let mut out = OutputFile::create(&p).unwrap();
        out.write_all(&[b'x'; 200_000]).unwrap();
        assert_eq!(entries(dir.path()).len(), 2, "the temporary file exists while writing");
    } // dropped: an error or an interruption before commit
    assert_eq!(fs::read_to_string(&p).unwrap(), "precious");
    assert_eq!(entries(dir.path()), ["keep.csv"]);
}

#[test]
fn a_250_character_file_name_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let name = format!("{}.json", "n".repeat(245));
    assert_eq!(name.len(), 250);
    write_file(&dir.path().join(&name), b"{}").unwrap();
    assert_eq!(entries(dir.path()), [name]);
}

#[test]
fn a_symlinked_output_writes_its_target_and_the_link_stays() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("real.json");
    fs::write(&target, "old").unwrap();
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink("real.json", &link).unwrap();
    write_file(&link, b"via link").unwrap();
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(fs::read_to_string(&target).unwrap(), "via link");
    // a dangling link creates the file it points to
    let dangling = dir.path().join("dangling");
    std::os::unix::fs::symlink("made.json", &dangling).unwrap();
    write_file(&dangling, b"made").unwrap();
    assert_eq!(fs::read_to_string(dir.path().join("made.json")).unwrap(), "made");
    assert!(fs::symlink_metadata(&dangling).unwrap().file_type().is_symlink());
}

#[test]
fn a_symlink_loop_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a");
    std::os::unix::fs::symlink("b", &a).unwrap();
    std::os::unix::fs::symlink("a", dir.path().join("b")).unwrap();
    let e = write_file(&a, b"x").unwrap_err();
    assert!(matches!(e, IoError::SymlinkLoop { .. }), "{e}");
    assert!(e.to_string().contains("too many levels of symbolic links"));
}

#[test]
fn the_null_device_stays_a_character_device() {
    let dir = tempfile::tempdir().unwrap();
    let null = null_device(dir.path());
    write_file(&null, b"discarded").unwrap();
    assert!(fs::metadata(&null).unwrap().file_type().is_char_device());
    // through a symlink too
    let link = dir.path().join("link");
    std::os::unix::fs::symlink(&null, &link).unwrap();
    write_file(&link, b"discarded").unwrap();
    assert!(fs::metadata(&null).unwrap().file_type().is_char_device());
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(entries(dir.path()), ["link", "null"]);
}

#[test]
fn a_full_device_is_an_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let full = full_device(dir.path());
    let e = write_file(&full, &[0u8; 100_000]).unwrap_err();
    assert_eq!(e.to_string(), format!("cannot write {}: no space left on device", full.display()));
    assert_eq!(e.exit_code(), 1);
    assert!(fs::metadata(&full).unwrap().file_type().is_char_device());
    // a small write fails only on flush: still an error
    let mut out = OutputFile::create(&full).unwrap();
    out.write_all(b"{}").unwrap();
    assert!(out.commit().unwrap_err().to_string().contains("no space left on device"));
}

#[test]
fn a_fifo_is_written_in_place() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe");
    mkfifo(&fifo);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut s = String::new();
            fs::File::open(&fifo).unwrap().read_to_string(&mut s).unwrap();
            s
        })
    };
    let mut out = OutputFile::create(&fifo).unwrap();
    assert!(!out.is_seekable());
    out.write_all(b"streamed").unwrap();
    use std::io::Seek;
    assert_eq!(out.stream_position().unwrap(), 8);
    out.commit().unwrap();
    assert_eq!(reader.join().unwrap(), "streamed");
    assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
fn directories_missing_parents_and_block_devices_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let e = write_file(dir.path(), b"x").unwrap_err();
    assert!(matches!(e, IoError::IsDirectory { .. }), "{e}");
    let e = write_file(&dir.path().join("no/such/out.json"), b"x").unwrap_err();
    assert!(matches!(e, IoError::MissingDirectory { .. }), "{e}");
    fs::write(dir.path().join("file"), "x").unwrap();
    let e = write_file(&dir.path().join("file/out.json"), b"x").unwrap_err();
    assert!(matches!(e, IoError::ParentNotDirectory { .. }), "{e}");
    let e = write_file(Path::new(""), b"x").unwrap_err();
    assert_eq!(e.to_string(), "an output file name is empty");
    // a private node of an unused loop minor: never a real disk
    let block = device(dir.path(), "blk", S_IFBLK, 7, 200);
    let e = write_file(&block, b"x").unwrap_err();
    assert!(e.to_string().contains("block device"), "{e}");
    assert!(fs::metadata(&block).unwrap().file_type().is_block_device());
}

#[test]
fn a_read_only_directory_is_refused_before_writing() {
    // root ignores permission bits, but not a read-only mount: /proc is one
    let e = write_file(Path::new("/proc/pvc-io-test.json"), b"x").unwrap_err();
    assert!(matches!(e, IoError::NotWritable { .. } | IoError::Write { .. }), "{e}");
}

fn plan_with_input(input: &Path) -> Plan {
    let mut plan = Plan::new();
    plan.input("problem file", input).unwrap();
    plan
}

#[test]
fn an_output_that_is_an_input_is_refused_also_through_links() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.toml");
    fs::write(&p, "x").unwrap();
    let e = plan_with_input(&p).output(&p).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("cannot write {0}: it is the problem file {0} (the same file); choose another output", p.display())
    );
    let sym = dir.path().join("sym.toml");
    std::os::unix::fs::symlink(&p, &sym).unwrap();
    assert!(matches!(plan_with_input(&p).output(&sym), Err(IoError::OutputIsInput { .. })));
    let hard = dir.path().join("hard.toml");
    fs::hard_link(&p, &hard).unwrap();
    assert!(matches!(plan_with_input(&p).output(&hard), Err(IoError::OutputIsInput { .. })));
    let dotted: PathBuf = dir.path().join(".").join("p.toml");
    assert!(matches!(plan_with_input(&p).output(&dotted), Err(IoError::OutputIsInput { .. })));
    // an input named after the output is caught too
    let mut plan = Plan::new();
    plan.output(&hard).unwrap();
    assert!(matches!(plan.input("result JSON", &p), Err(IoError::OutputIsInput { .. })));
    assert_eq!(fs::read_to_string(&p).unwrap(), "x");
}

#[test]
fn two_outputs_that_are_one_file_are_refused_but_special_files_may_repeat() {
    let dir = tempfile::tempdir().unwrap();
    let mut plan = Plan::new();
    plan.output(&dir.path().join("a.json")).unwrap();
    let e = plan.output(&dir.path().join("./a.json")).unwrap_err();
    assert!(matches!(e, IoError::SameOutputTwice { .. }), "{e}");
    let null = null_device(dir.path());
    plan.output(&null).unwrap();
    plan.output(&null).unwrap();
    plan.output(Path::new("-")).unwrap();
    assert!(plan.output(Path::new("-")).is_err());
    // the null device as input and output destroys nothing
    let mut plan = Plan::new();
    plan.input("problem file", &null).unwrap();
    plan.output(&null).unwrap();
}

#[test]
fn a_plot_directory_that_is_a_file_is_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("plots");
    fs::write(&file, "x").unwrap();
    let e = Plan::new().directory(&file, &["solve.svg", "solve.png"]).unwrap_err();
    assert!(matches!(e, IoError::DirectoryIsFile { .. }), "{e}");
    // a missing directory under an existing one is fine (created later), under a file not
    Plan::new().directory(&dir.path().join("new/deeper"), &["solve.svg"]).unwrap();
    let e = Plan::new().directory(&file.join("sub"), &["solve.svg"]).unwrap_err();
    assert!(matches!(e, IoError::ParentNotDirectory { .. }), "{e}");
    // a plot file that is an input
    let plots = dir.path().join("out");
    fs::create_dir(&plots).unwrap();
    fs::write(plots.join("solve.svg"), "input").unwrap();
    let mut plan = plan_with_input(&plots.join("solve.svg"));
    assert!(matches!(plan.directory(&plots, &["solve.svg"]), Err(IoError::OutputIsInput { .. })));
}

//! A real process interrupted by SIGINT / SIGTERM: it polls the flag, finishes its output
//! with a last line, removes nothing but its temporary file, and exits 130 / 143.
//!
//! The test binary runs itself as the child (`PVC_IO_CHILD_DIR` set): the child writes
//! `run.log` through an [`OutputFile`] until interrupted. A second signal while the first is
//! pending kills a run that does not stop (`PVC_IO_STUBBORN` child).

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use pvc_io::{interrupt, OutputFile};

const CHILD: &str = "PVC_IO_CHILD_DIR";

/// The child's work: write periods until a signal, then finish the file and exit.
#[test]
fn child_writes_until_interrupted() {
    let Ok(dir) = std::env::var(CHILD) else { return };
    interrupt::install().unwrap();
    let mut out = OutputFile::create(&Path::new(&dir).join("run.log")).unwrap();
    let mut period = 0u64;
    let signal = loop {
        if let Some(s) = interrupt::requested() {
            break s;
        }
        writeln!(out, "period {period}").unwrap();
        period += 1;
        if period.is_multiple_of(1000) {
            out.flush().unwrap();
            std::thread::sleep(Duration::from_millis(1));
        }
    };
    writeln!(out, "interrupted by {} after {period} periods", signal.name()).unwrap();
    out.commit().unwrap();
    std::process::exit(signal.exit_code() as i32);
}

/// A child that sees the first signal and does not stop (a loop that never polls again).
#[test]
fn stubborn_child_ignores_the_flag() {
    if std::env::var(STUBBORN).is_err() {
        return;
    }
    interrupt::install().unwrap();
    println!("ready");
    while interrupt::requested().is_none() {
        std::thread::sleep(Duration::from_millis(1));
    }
    println!("interrupted");
    loop {
        std::thread::sleep(Duration::from_millis(1));
    }
}

const STUBBORN: &str = "PVC_IO_STUBBORN";

#[test]
fn a_second_sigint_kills_a_run_that_does_not_stop() {
    use std::io::{BufRead, BufReader};
    use std::os::unix::process::ExitStatusExt;
    if std::env::var(CHILD).is_ok() || std::env::var(STUBBORN).is_ok() {
        return;
    }
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "stubborn_child_ignores_the_flag", "--nocapture", "--test-threads=1"])
        .env(STUBBORN, "1")
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let reap = Reap(child.id());
    // libtest prints "test NAME ... " before the test's own output: match the line's end
    let (tx, rx) = std::sync::mpsc::channel();
    let stdout = child.stdout.take().unwrap();
    std::thread::spawn(move || BufReader::new(stdout).lines().map_while(Result::ok).for_each(|l| drop(tx.send(l))));
    let wait_for = |want: &str| loop {
        match rx.recv_timeout(Duration::from_secs(30)) {
            Ok(line) if line.trim_end().ends_with(want) => break,
            Ok(_) => {}
            Err(e) => panic!("no `{want}` from the child: {e}"),
        }
    };
    wait_for("ready");
    assert_eq!(unsafe { kill(child.id() as i32, 2) }, 0);
    wait_for("interrupted");
    assert_eq!(unsafe { kill(child.id() as i32, 2) }, 0);
    let status = child.wait().unwrap();
    std::mem::forget(reap); // reaped: its pid may be reused
    assert_eq!(status.signal(), Some(2), "{status:?}");
}

fn interrupt_child(sig: i32, code: i32) {
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "child_writes_until_interrupted", "--nocapture", "--test-threads=1"])
        .env(CHILD, dir.path())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    // wait until the child's temporary file holds data
    let start = Instant::now();
    loop {
        let big = std::fs::read_dir(dir.path())
            .unwrap()
            .any(|e| e.unwrap().metadata().map(|m| m.len() > 100_000).unwrap_or(false));
        if big {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(30), "the child never wrote");
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    assert!(!dir.path().join("run.log").exists(), "the target appears only when finished");
    assert_eq!(unsafe { kill(child.id() as i32, sig) }, 0);
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(code));
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["run.log"], "only the finished output remains");
    let text = std::fs::read_to_string(dir.path().join("run.log")).unwrap();
    let last = text.lines().last().unwrap();
    let periods: u64 = last.rsplit(' ').nth(1).unwrap().parse().unwrap();
    assert_eq!(text.lines().count() as u64, periods + 1, "every period and the last line: {last}");
}

extern "C" {
    fn kill(pid: i32, sig: i32) -> i32;
}

/// Kills a child left running by a failed assertion (SIGKILL on drop).
struct Reap(u32);

impl Drop for Reap {
    fn drop(&mut self) {
        unsafe { kill(self.0 as i32, 9) };
    }
}

#[test]
fn sigint_finishes_the_output_and_exits_130() {
    if std::env::var(CHILD).is_ok() || std::env::var(STUBBORN).is_ok() {
        return;
    }
    interrupt_child(2, 130);
}

#[test]
fn sigterm_finishes_the_output_and_exits_143() {
    if std::env::var(CHILD).is_ok() || std::env::var(STUBBORN).is_ok() {
        return;
    }
    interrupt_child(15, 143);
}

//! The interruption flag, with real signals raised in this process (one test: the flag is
//! process-wide, and a second signal would take the default action).

use std::io::Write;

use pvc_io::interrupt::{self, Signal};
use pvc_io::OutputFile;

#[test]
fn sigterm_sets_the_flag_and_an_output_finished_after_it_is_complete() {
    interrupt::install().unwrap();
    interrupt::install().unwrap(); // idempotent
    assert_eq!(interrupt::requested(), None);
    assert!(interrupt::check().is_ok());
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("run.log");
    let mut out = OutputFile::create(&p).unwrap();
    let mut periods = 0;
    loop {
        if periods == 1000 {
            signal_hook_raise(libc_sigterm());
        }
        if interrupt::requested().is_some() {
            break;
        }
        writeln!(out, "period {periods}").unwrap();
        periods += 1;
        assert!(periods < 1_000_000, "the signal never arrived");
    }
    out.commit().unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    assert_eq!(text.lines().count(), 1000);
    let e = interrupt::check().unwrap_err();
    assert_eq!(e.to_string(), "interrupted by SIGTERM");
    assert_eq!(e.exit_code(), 143);
    assert_eq!(Signal::Interrupt.exit_code(), 130);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

fn libc_sigterm() -> i32 {
    15
}

fn signal_hook_raise(sig: i32) {
    extern "C" {
        fn raise(sig: i32) -> i32;
    }
    assert_eq!(unsafe { raise(sig) }, 0);
}

//! Interruption: SIGINT (Ctrl-C) and SIGTERM set a process-wide flag instead of killing the
//! process, so a long loop can poll [`requested`], stop, finish a valid log of what ran,
//! remove its temporary files and exit with [`Signal::exit_code`] (130 / 143, the shell's
//! convention). A second SIGINT or SIGTERM while the first is pending kills the process at
//! once (the signal's default action), for a loop that does not poll.
//!
//! For the CLI only: Python installs its own SIGINT handler, and the bindings poll
//! `Python::check_signals` instead.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::flag;

use crate::IoError;

/// A signal that asks the run to stop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// SIGINT (Ctrl-C).
    Interrupt,
    /// SIGTERM (`kill`, a supervisor stopping the run).
    Terminate,
}

impl Signal {
    /// The exit code of a run stopped by this signal: 128 + its number (130, 143).
    pub fn exit_code(self) -> u8 {
        match self {
            Signal::Interrupt => 130,
            Signal::Terminate => 143,
        }
    }

    /// `SIGINT` or `SIGTERM`.
    pub fn name(self) -> &'static str {
        match self {
            Signal::Interrupt => "SIGINT",
            Signal::Terminate => "SIGTERM",
        }
    }
}

struct Flags {
    pending: Arc<AtomicBool>,
    which: Arc<AtomicUsize>,
}

static FLAGS: OnceLock<Flags> = OnceLock::new();

/// Installs the handlers (once per process; later calls do nothing).
pub fn install() -> Result<(), IoError> {
    if FLAGS.get().is_some() {
        return Ok(());
    }
    let flags = Flags { pending: Arc::new(AtomicBool::new(false)), which: Arc::new(AtomicUsize::new(0)) };
    for sig in [SIGINT, SIGTERM] {
        let failed = |e: std::io::Error| IoError::Write { file: "signal handler".into(), cause: e };
        // order matters: the second signal finds `pending` set and takes the default action
        flag::register_conditional_default(sig, Arc::clone(&flags.pending)).map_err(failed)?;
        flag::register_usize(sig, Arc::clone(&flags.which), sig as usize).map_err(failed)?;
        flag::register(sig, Arc::clone(&flags.pending)).map_err(failed)?;
    }
    let _ = FLAGS.set(flags);
    Ok(())
}

/// The signal received since [`install`], if any (cheap: one atomic load; poll it in loops).
pub fn requested() -> Option<Signal> {
    let flags = FLAGS.get()?;
    if !flags.pending.load(Ordering::Relaxed) {
        return None;
    }
    match flags.which.load(Ordering::Relaxed) as i32 {
        SIGTERM => Some(Signal::Terminate),
        _ => Some(Signal::Interrupt),
    }
}

/// The exit code the process should end with when a signal was received (130, 143).
pub fn exit_code() -> Option<u8> {
    requested().map(Signal::exit_code)
}

/// `Err(IoError::Interrupted)` once a signal was received: `interrupt::check()?` in a loop.
pub fn check() -> Result<(), IoError> {
    match requested() {
        Some(signal) => Err(IoError::Interrupted { signal }),
        None => Ok(()),
    }
}

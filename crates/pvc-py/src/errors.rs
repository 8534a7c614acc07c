//! The Python exception hierarchy of `pvc` and the guard every call into Rust goes through.
//!
//! Every error is a `pvc.PvcError`, a subclass of `ValueError`; the subclasses say which stage
//! refused the input and carry the Rust error's `Display` message unchanged. A panic in Rust
//! (a bug: no input should cause one) is caught at the boundary by [`guarded`] and raised as
//! `pvc.InternalError`, never as pyo3's `PanicException` (which is not an `Exception`).

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

pyo3::create_exception!(
    pvc,
    PvcError,
    PyValueError,
    "Base class of every error raised by pvc (a subclass of ValueError)."
);
pyo3::create_exception!(
    pvc,
    InputError,
    PvcError,
    "An argument with the wrong type, dtype, shape or value (checked on the Python side of the binding)."
);
pyo3::create_exception!(pvc, PathError, PvcError, "A path could not be built (pvc_opt::path::PathError).");
pyo3::create_exception!(
    pvc,
    ModelError,
    PvcError,
    "A model or limit with bad parameters (wrong joint count, non-finite or non-positive values, lower >= upper)."
);
pyo3::create_exception!(pvc, SolveError, PvcError, "The time-optimal solve failed (pvc_opt::error::SolveError).");
pyo3::create_exception!(
    pvc,
    InfeasibleError,
    SolveError,
    "No admissible speed profile exists; the message says at which s and which joint."
);
pyo3::create_exception!(
    pvc,
    ControllerError,
    PvcError,
    "The PVC, controller, plant or closed loop refused its settings or inputs."
);
pyo3::create_exception!(pvc, LogError, PvcError, "Writing an MCAP log failed (pvc_log).");
pyo3::create_exception!(
    pvc,
    InternalError,
    PvcError,
    "A bug inside pvc (a Rust panic caught at the boundary); please report it with the input."
);

/// Registers the exception classes in the native module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("PvcError", py.get_type::<PvcError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("PathError", py.get_type::<PathError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("SolveError", py.get_type::<SolveError>())?;
    m.add("InfeasibleError", py.get_type::<InfeasibleError>())?;
    m.add("ControllerError", py.get_type::<ControllerError>())?;
    m.add("LogError", py.get_type::<LogError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    Ok(())
}

/// Runs `f`, turning a panic into `pvc.InternalError` naming `what` was being done.
///
/// Safe to call without the GIL (inside `py.detach`): the error is built lazily.
pub fn guarded<T>(what: &str, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_string());
            Err(InternalError::new_err(format!("internal error in pvc while {what} (please report): {msg}")))
        }
    }
}

/// `InputError` with a message.
pub fn input_err(msg: impl Into<String>) -> PyErr {
    InputError::new_err(msg.into())
}

/// Polls Python's signal handlers from a long Rust loop running without the GIL (inside
/// `py.detach`): every [`SignalPoll::EVERY`] calls it takes the GIL for
/// `Python::check_signals`, so Ctrl-C raises `KeyboardInterrupt` promptly instead of when
/// the call returns. Use [`keep_going`](Self::keep_going) as the loop's condition, then
/// [`result`](Self::result).
#[derive(Default)]
pub struct SignalPoll {
    calls: u32,
    raised: Option<PyErr>,
}

impl SignalPoll {
    /// Calls between two checks: a simulated period costs about a microsecond, so a check
    /// every 4096 periods is a few milliseconds apart.
    pub const EVERY: u32 = 4096;

    /// `false` once a signal handler raised (the loop should stop).
    pub fn keep_going(&mut self) -> bool {
        if self.raised.is_some() {
            return false;
        }
        self.calls = self.calls.wrapping_add(1);
        if self.calls.is_multiple_of(Self::EVERY) {
            self.raised = Python::attach(|py| py.check_signals()).err();
        }
        self.raised.is_none()
    }

    /// `Err` with what the handler raised (`KeyboardInterrupt`), else `Ok(value)`.
    pub fn result<T>(self, value: T) -> PyResult<T> {
        match self.raised {
            Some(e) => Err(e),
            None => Ok(value),
        }
    }
}

/// Runs `work` (a long Rust call: a solve) on a worker thread while the calling thread, the
/// GIL released between polls, runs Python's signal handlers every 50 ms: Ctrl-C raises
/// `KeyboardInterrupt` within about 50 ms instead of when the call returns. pvc-opt has no
/// cancellation hook (yet), so an abandoned solve runs to its end in the background and its
/// result is dropped; panics in `work` become `InternalError` (through [`guarded`]).
pub fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    what: &'static str,
    work: impl FnOnce() -> PyResult<T> + Send + 'static,
) -> PyResult<T> {
    use std::sync::mpsc::{channel, RecvTimeoutError};
    let (tx, rx) = channel();
    std::thread::Builder::new()
        .name(format!("pvc {what}"))
        .spawn(move || {
            let _ = tx.send(guarded(what, work));
        })
        .map_err(|e| PvcError::new_err(format!("cannot start a thread for {what}: {e}")))?;
    let mut rx = rx;
    loop {
        // the receiver moves into the GIL-free closure and back (it is Send, not Sync)
        let (received, back) = py.detach(move || (rx.recv_timeout(std::time::Duration::from_millis(50)), rx));
        rx = back;
        match received {
            Ok(result) => return result,
            Err(RecvTimeoutError::Timeout) => py.check_signals()?,
            Err(RecvTimeoutError::Disconnected) => {
                return Err(InternalError::new_err(format!("internal error in pvc while {what}: no result")))
            }
        }
    }
}

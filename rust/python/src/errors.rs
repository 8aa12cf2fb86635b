//! The exceptions, the conversion of the core's errors, and the one way long work runs:
//! with the GIL released, watching for Ctrl-C.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;

use rbla_core::{Cancel, Error};

create_exception!(_core, RblaError, PyValueError, "Base class of rbla_sweep's errors (a ValueError).");
create_exception!(_core, ArgumentError, RblaError, "An argument outside its domain; the message names it.");
create_exception!(_core, CycleError, RblaError, "A drive cycle that breaks the cycle rules; the message names the row.");

/// An error on its way to Python: from the core or from PyO3, so `?` works on both.
pub struct Failure(PyErr);

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure(match e {
            Error::InvalidCycle { .. } => CycleError::new_err(e.to_string()),
            Error::InvalidArgument { .. } | Error::LengthMismatch { .. } => ArgumentError::new_err(e.to_string()),
            Error::Cancelled => PyKeyboardInterrupt::new_err("cancelled"),
        })
    }
}

impl From<PyErr> for Failure {
    fn from(e: PyErr) -> Self {
        Failure(e)
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> Self {
        f.0
    }
}

/// What the binding's functions return.
pub type Res<T> = Result<T, Failure>;

/// An ArgumentError with this message.
pub fn argument(msg: impl Into<String>) -> Failure {
    Failure(ArgumentError::new_err(msg.into()))
}

/// How often long work looks for a pending Ctrl-C.
const POLL: Duration = Duration::from_millis(50);

/// Set while a run stops work on threads other than the main one: only the main thread
/// sees a signal, so work started from a pool's threads (a fleet's searches) stops at
/// this flag instead.
static STOPPING: AtomicBool = AtomicBool::new(false);

/// Stops (``True``) or allows again (``False``) the core's work on every thread: each
/// piece of work running or started while it is set ends with a KeyboardInterrupt.
#[pyfunction]
pub fn stop_all(stop: bool) {
    STOPPING.store(stop, Ordering::SeqCst);
}

/// Runs core work with the GIL released on a worker thread while this thread looks for
/// signals (as polars' `enter_polars` does): a pending Ctrl-C sets the work's cancel flag,
/// the work stops at its next check and the KeyboardInterrupt is raised. The one place long
/// work crosses the boundary.
pub fn detached<T: Send>(py: Python<'_>, f: impl Send + FnOnce(&Cancel) -> rbla_core::Result<T>) -> Res<T> {
    if STOPPING.load(Ordering::SeqCst) {
        return Err(Failure(PyKeyboardInterrupt::new_err("stopped")));
    }
    let cancel = Cancel::new();
    let outcome: Result<rbla_core::Result<T>, PyErr> = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = mpsc::channel();
            let cancel = &cancel;
            s.spawn(move || {
                let _ = tx.send(f(cancel));
            });
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(r) => return Ok(r),
                    Err(mpsc::RecvTimeoutError::Timeout) => {
                        let stopped = || STOPPING.load(Ordering::SeqCst).then(|| PyKeyboardInterrupt::new_err("stopped"));
                        if let Some(e) = stopped().or_else(|| Python::attach(|py| py.check_signals()).err()) {
                            cancel.set();
                            let _ = rx.recv(); // the work stops at its next check
                            return Err(e);
                        }
                    }
                    // the work panicked: the scope re-raises its panic
                    Err(mpsc::RecvTimeoutError::Disconnected) => return Ok(Err(Error::Cancelled)),
                }
            }
        })
    });
    Ok(outcome??)
}

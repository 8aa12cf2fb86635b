//! The core's error type. Every user mistake becomes one of these variants, named
//! after the argument or row at fault; the binding crate maps them to Python exceptions.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// A scalar or array argument outside its domain, e.g. a negative stiffness.
    #[error("{name}: {reason} (got {value})")]
    InvalidArgument {
        name: String,
        value: String,
        reason: String,
    },
    /// A drive-cycle file or array that breaks the cycle rules of docs/model.md section 3.
    #[error("cycle {source_name}: {message}")]
    InvalidCycle {
        source_name: String,
        message: String,
    },
    /// Arrays that were to be broadcast together have incompatible lengths.
    #[error("{name}: length {len} does not match the batch length {expected}")]
    LengthMismatch {
        name: String,
        len: usize,
        expected: usize,
    },
    /// The work was cancelled (the binding's Ctrl-C) before it finished.
    #[error("cancelled")]
    Cancelled,
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn arg(name: &str, value: impl std::fmt::Display, reason: &str) -> Self {
        Error::InvalidArgument {
            name: name.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }

    /// The same error about the argument called `name` (for an argument inside another).
    pub fn renamed(self, name: &str) -> Self {
        match self {
            Error::InvalidArgument { value, reason, .. } => Error::InvalidArgument { name: name.into(), value, reason },
            other => other,
        }
    }
}

/// A flag long work checks between its blocks: once set, the work stops with
/// [`Error::Cancelled`].
#[derive(Debug, Default)]
pub struct Cancel(std::sync::atomic::AtomicBool);

impl Cancel {
    pub fn new() -> Self {
        Cancel::default()
    }

    pub fn set(&self) {
        self.0.store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// `Err(Cancelled)` once set.
    pub fn check(&self) -> Result<()> {
        if self.0.load(std::sync::atomic::Ordering::Relaxed) {
            Err(Error::Cancelled)
        } else {
            Ok(())
        }
    }
}

/// Checks that `value` is finite and, with `positive`, strictly greater than zero
/// (otherwise greater than or equal to zero).
pub fn check_finite(name: &str, value: f64, positive: bool) -> Result<()> {
    if !value.is_finite() {
        return Err(Error::arg(name, value, "must be finite"));
    }
    if positive && value <= 0.0 {
        return Err(Error::arg(name, value, "must be > 0"));
    }
    if !positive && value < 0.0 {
        return Err(Error::arg(name, value, "must be >= 0"));
    }
    Ok(())
}

//! Why a sweep could not start: a malformed point table or measure specification. These are
//! checked once for the whole sweep, before any point runs; what goes wrong at one point (an
//! invalid parameter value, a numerical failure) is that point's [`super::PointStatus`] instead.

use thiserror::Error;

use crate::ode::InputError;

/// An invalid sweep specification; `field` names the offending argument.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SweepError {
    /// An argument is out of range or inconsistent; the message says how.
    #[error("sweep: '{field}' {message}")]
    Invalid {
        /// The argument at fault (`"transient"`, `"param_index"`, ...).
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// A measure names a quantity that is neither a state component nor an observable.
    #[error(
        "sweep: '{field}' names an unknown quantity '{name}' (not a state name nor an observable)"
    )]
    UnknownQuantity {
        /// The argument at fault (`"section"`, `"variable"`, ...).
        field: &'static str,
        /// The name given.
        name: String,
    },
    /// The integrator options or the time span are invalid (checked once for all points).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The thread pool could not be built.
    #[error("sweep: cannot start {threads} threads: {message}")]
    Threads {
        /// The number of threads asked for.
        threads: usize,
        /// The operating system's reason.
        message: String,
    },
}

impl SweepError {
    /// An [`SweepError::Invalid`] for `field`.
    pub fn invalid(field: &'static str, message: impl Into<String>) -> Self {
        Self::Invalid {
            field,
            message: message.into(),
        }
    }
}

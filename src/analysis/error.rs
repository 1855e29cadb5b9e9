//! [`AnalysisError`]: why a Lyapunov, section or shooting computation could not be completed.
//!
//! Invalid input and integration failures keep the integrator's own types ([`InputError`],
//! [`Failure`]) so that the Python binding maps them to the same exceptions as a plain run.

use thiserror::Error;

use crate::model::ParamError;
use crate::ode::{Failure, InputError};
use crate::simulate::SimulateError;

/// Why an analysis failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AnalysisError {
    /// The integrator rejected its input (tolerances, time span, initial state).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The model's parameters or named events are invalid.
    #[error(transparent)]
    Model(#[from] SimulateError),
    /// An analysis option is out of range; `field` names it.
    #[error("option '{field}' {message}")]
    Options {
        /// The option's name.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// An integration inside the analysis failed (step-size underflow, too many steps, a
    /// singular state, an interrupt).
    #[error("integration failed: {0}")]
    Integration(Failure),
    /// The trajectory did not return to the section within the allowed time.
    #[error(
        "no return to the section: {found} of {wanted} crossings in {horizon} time units \
         from t = {t0}"
    )]
    NoReturn {
        /// Crossings found.
        found: usize,
        /// Crossings needed.
        wanted: usize,
        /// Time integrated.
        horizon: f64,
        /// Start of the search.
        t0: f64,
    },
    /// Newton's method on the return map did not converge.
    #[error(
        "periodic orbit not found: residual {residual:e} after {iterations} Newton iterations \
         (tolerance {tol:e})"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// The scaled residual `|phi_T(y0) - y0|` at the last iterate.
        residual: f64,
        /// The tolerance asked for.
        tol: f64,
    },
    /// A linear system of Newton's method (or an eigenvalue iteration) could not be solved.
    #[error("singular linear algebra: {0}")]
    Singular(String),
}

impl AnalysisError {
    /// An [`AnalysisError::Options`] for `field`.
    pub fn option(field: &'static str, message: impl Into<String>) -> Self {
        Self::Options {
            field,
            message: message.into(),
        }
    }
}

impl From<ParamError> for AnalysisError {
    fn from(e: ParamError) -> Self {
        Self::Model(SimulateError::Param(e))
    }
}

impl From<Failure> for AnalysisError {
    fn from(f: Failure) -> Self {
        Self::Integration(f)
    }
}

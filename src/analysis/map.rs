//! The largest Lyapunov exponent (or the `k` largest) over a table of parameter points: a
//! "Lyapunov map" over two parameters, or any other set of points.
//!
//! The points are the sweep engine's table ([`Points`]: a base parameter set and initial state
//! with per-point overrides), run in parallel on its thread pools ([`with_threads`]) with its
//! per-point status codes ([`PointStatus`]), so that one failing point is recorded and the others
//! go on. Each point is one [`model_lyapunov`] (or [`model_divergence`]) run; a point reads only
//! its own row, so the result does not depend on the number of threads.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::divergence::{check_divergence_options, DivergenceOptions};
use super::error::AnalysisError;
use super::lyapunov::{check_options, LyapunovOptions};
use super::stick_slip::{model_divergence, model_lyapunov};
use crate::model::N_STATES;
use crate::simulate::Friction;
use crate::sweep::pool::with_threads;
use crate::sweep::{PointStatus, Points, SweepError};

/// How each point's exponents are computed.
#[derive(Debug, Clone, PartialEq)]
pub enum MapMethod {
    /// Benettin's method on the variational equations.
    Variational(LyapunovOptions),
    /// The two-trajectory estimate of the largest exponent.
    Divergence(DivergenceOptions),
}

impl MapMethod {
    /// Number of exponents per point.
    pub fn n_exponents(&self) -> usize {
        match self {
            Self::Variational(o) => o.n_exponents,
            Self::Divergence(_) => 1,
        }
    }
}

/// The result of one point.
#[derive(Debug, Clone, PartialEq)]
pub struct MapPoint {
    /// How the point ended.
    pub status: PointStatus,
    /// Empty on success, else why it failed.
    pub message: String,
    /// The exponents (QR order), NaN for a failed point.
    pub exponents: Vec<f64>,
    /// Right-hand-side evaluations spent.
    pub n_rhs: u64,
}

fn run_point(
    points: &Points,
    i: usize,
    friction: Friction,
    t_span: (f64, f64),
    method: &MapMethod,
    cancel: &AtomicBool,
) -> MapPoint {
    let k = method.n_exponents();
    let failed = |status, message: String| MapPoint {
        status,
        message,
        exponents: vec![f64::NAN; k],
        n_rhs: 0,
    };
    if cancel.load(Ordering::Relaxed) {
        return failed(PointStatus::Interrupted, "cancelled before it ran".into());
    }
    let p = points.params(i);
    let y0 = points.y0(i);
    let mut interrupt = || cancel.load(Ordering::Relaxed);
    let run = match method {
        MapMethod::Variational(o) => model_lyapunov(&p, friction, t_span, &y0, o, &mut interrupt)
            .map(|r| (r.exponents, r.stats.n_rhs)),
        MapMethod::Divergence(o) => model_divergence(&p, friction, t_span, &y0, o, &mut interrupt)
            .map(|r| (vec![r.exponent], r.stats.n_rhs)),
    };
    match run {
        Ok((exponents, n_rhs)) => MapPoint {
            status: PointStatus::Ok,
            message: String::new(),
            exponents,
            n_rhs,
        },
        Err(AnalysisError::Integration(f)) => {
            failed(PointStatus::from_failure(&f.kind), f.to_string())
        }
        Err(e) => failed(PointStatus::Invalid, e.to_string()),
    }
}

/// The exponents at every point of `points`, on `threads` threads (`None`: all cores), in point
/// order. `cancel` is polled inside each run; once set, unfinished points are
/// [`PointStatus::Interrupted`].
///
/// # Errors
///
/// Invalid options (checked once, before any point runs) or a thread pool that cannot start.
pub fn lyapunov_map(
    points: &Points,
    friction: Friction,
    t_span: (f64, f64),
    method: &MapMethod,
    threads: Option<usize>,
    cancel: &AtomicBool,
) -> Result<Vec<MapPoint>, AnalysisError> {
    match method {
        MapMethod::Variational(o) => check_options(N_STATES, t_span, o)?,
        MapMethod::Divergence(o) => check_divergence_options(N_STATES, t_span, o)?,
    }
    let run = || {
        (0..points.len())
            .into_par_iter()
            .map(|i| {
                catch_unwind(AssertUnwindSafe(|| {
                    run_point(points, i, friction, t_span, method, cancel)
                }))
                .unwrap_or_else(|_| MapPoint {
                    status: PointStatus::Internal,
                    message: "internal error: the point's run panicked (please report this)".into(),
                    exponents: vec![f64::NAN; method.n_exponents()],
                    n_rhs: 0,
                })
            })
            .collect()
    };
    with_threads(threads, run).map_err(|e| match e {
        SweepError::Threads { message, .. } => AnalysisError::option("threads", message),
        other => AnalysisError::option("threads", other.to_string()),
    })
}

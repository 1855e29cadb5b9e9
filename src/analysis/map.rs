//! The largest Lyapunov exponent (or the `k` largest) over a table of parameter points: a
//! "Lyapunov map" over two parameters, or any other set of points.
//!
//! This is the sweep engine with its Lyapunov measure ([`crate::sweep::LyapunovMeasure`]) and no
//! other: the points are its table ([`Points`]), run on its thread pools with its per-point
//! status codes ([`PointStatus`]), so one failing point is recorded and the others go on, and the
//! numbers do not depend on the number of threads. The Python layer goes through the chunked,
//! resumable sweep (`stickslip.sweep(measures=("lyapunov",))`); this function is the same engine
//! called on one table at once.

use std::sync::atomic::AtomicBool;

use super::divergence::{check_divergence_options, DivergenceOptions};
use super::error::AnalysisError;
use super::lyapunov::{check_options, LyapunovOptions};
use crate::model::N_STATES;
use crate::simulate::Friction;
use crate::sweep::{
    self, LyapunovEstimator, LyapunovMeasure, MeasureSpec, PointStatus, Points, SweepError,
    SweepSpec,
};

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

    /// The sweep of `t_span` measuring these exponents and nothing else.
    fn spec(&self, friction: Friction, t_span: (f64, f64)) -> SweepSpec {
        let (measure, transient, ode) = match self {
            Self::Variational(o) => (
                LyapunovMeasure {
                    n_exponents: o.n_exponents,
                    renorm_interval: o.renorm_interval,
                    estimator: LyapunovEstimator::Variational {
                        max_spread: o.max_spread,
                    },
                },
                o.transient,
                o.ode.clone(),
            ),
            Self::Divergence(o) => (
                LyapunovMeasure {
                    n_exponents: 1,
                    renorm_interval: o.renorm_interval,
                    estimator: LyapunovEstimator::Divergence { d0: o.d0 },
                },
                o.transient,
                o.ode.clone(),
            ),
        };
        SweepSpec {
            friction,
            t_span,
            options: ode,
            measures: MeasureSpec {
                lyapunov: Some(measure),
                transient: t_span.0 + transient,
                ..MeasureSpec::default()
            },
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
    // The analysis' own checks first, so that errors name the analysis' options.
    match method {
        MapMethod::Variational(o) => check_options(N_STATES, t_span, o)?,
        MapMethod::Divergence(o) => check_divergence_options(N_STATES, t_span, o)?,
    }
    let k = method.n_exponents();
    let r = sweep::run(points, &method.spec(friction, t_span), threads, cancel).map_err(
        |e| match e {
            SweepError::Threads { message, .. } => AnalysisError::option("threads", message),
            other => AnalysisError::option("options", other.to_string()),
        },
    )?;
    let statuses = r
        .status
        .iter()
        .map(|&c| PointStatus::from_code(c).unwrap_or(PointStatus::Internal));
    Ok(statuses
        .zip(r.message)
        .zip(r.lyapunov.chunks_exact(k))
        .zip(r.n_rhs)
        .map(|(((status, message), e), n_rhs)| MapPoint {
            status,
            message,
            exponents: e.to_vec(),
            n_rhs,
        })
        .collect())
}

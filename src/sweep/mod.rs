//! Parameter sweeps: many independent runs of the model, over a table of parameter and
//! initial-state overrides, in parallel on all cores, each reduced to a few measures.
//!
//! * [`points`]: the table of points (overrides of a base parameter set and initial state);
//! * [`measures`]: what is measured (final state, attractor, Poincare section, extrema, stick
//!   fraction, Lyapunov exponents, optionally the sampled trajectory) and its compilation into output times and
//!   events;
//! * [`attractor`]: matching a final state against fixed-point states;
//! * [`evaluate`](mod@evaluate): one point: one run, reduced to its measures;
//! * [`engine`]: all points on a rayon pool ([`pool`]), gathered in point order
//!   ([`result`]), with a per-point [`status`] and a cancel flag;
//!
//! Pure Rust like the rest of the core; the Python binding cuts a sweep into chunks, calls
//! [`run`] per chunk with the interpreter lock released and writes each chunk to disk.

pub mod attractor;
pub mod engine;
pub mod error;
pub mod evaluate;
pub mod measures;
pub mod points;
pub mod pool;
pub mod result;
pub mod status;

pub use engine::{run, run_chunked, SweepSpec};
pub use error::SweepError;
pub use measures::{
    sample_times, Attractors, LyapunovEstimator, LyapunovMeasure, MeasurePlan, MeasureSpec, Section,
};
pub use points::{chunk_ranges, Points};
pub use result::{PointResult, SweepResult};
pub use status::PointStatus;

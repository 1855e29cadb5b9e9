//! The result of a run: output times and states, events, statistics, optional dense output, and
//! how the run ended. A failed run keeps everything computed up to the failure.

use super::dense::DenseOutput;
use super::error::Failure;
use super::stats::Stats;

/// Where output is produced.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// At the start and after every accepted step (and at every restart).
    Steps,
    /// At the given times only, which must lie in the span and be monotone in the direction of
    /// integration (scipy's `t_eval`).
    Times(Vec<f64>),
}

/// The occurrences of one event.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EventRecord {
    /// Times of the crossings.
    pub t: Vec<f64>,
    /// States at the crossings, row-major (`t.len()` rows of `n`).
    pub y: Vec<f64>,
}

/// How a run ended without a failure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The end of the span was reached (`IDID = 1`).
    Finished,
    /// A terminal event stopped the run (`IDID = 2`); the index of the event.
    TerminalEvent(usize),
}

/// Everything a run produced.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Dimension of the state.
    pub n: usize,
    /// Output times.
    pub t: Vec<f64>,
    /// Output states, row-major: `t.len()` rows of `n`.
    pub y: Vec<f64>,
    /// One record per event, in the order the events were given.
    pub events: Vec<EventRecord>,
    /// Work counters.
    pub stats: Stats,
    /// The continuous solution, when it was asked for.
    pub dense: Option<DenseOutput>,
    /// Time spans `(t_start, t_end)` in which an explicit method's step was limited by stability
    /// (see [`crate::ode::stiff_spans`]); empty for RODAS and when the stiffness test is off.
    pub stiff_spans: Vec<(f64, f64)>,
    /// The discrete mode of a hybrid system ([`crate::ode::System::mode`]) from each time on:
    /// `(t0, initial mode)` first, then one entry per change.
    pub modes: Vec<(f64, u64)>,
    /// `Ok` with how the run ended, or the failure; in both cases the fields above hold what was
    /// computed.
    pub outcome: Result<Status, Failure>,
}

impl Solution {
    /// Whether the run ended without a failure.
    pub fn success(&self) -> bool {
        self.outcome.is_ok()
    }

    /// The state at output index `i`.
    pub fn y_at(&self, i: usize) -> &[f64] {
        &self.y[i * self.n..(i + 1) * self.n]
    }

    /// The last output state, if any.
    pub fn y_last(&self) -> Option<&[f64]> {
        self.t.len().checked_sub(1).map(|i| self.y_at(i))
    }
}

//! The points of a sweep: one base parameter set and initial state, and per point the values of
//! a few overridden parameters and initial-state components.
//!
//! A point stores only its overrides (a row of a small table), not a full parameter set, so that
//! a chunk of points costs a few floats each and any subset of a sweep (a chunk) is cut out by
//! slicing rows. Product grids and explicit point lists both become such a table in the caller.

use std::ops::Range;

use super::error::SweepError;
use crate::model::{Params, N_PARAMS, N_STATES};

/// A table of sweep points over a base parameter set and initial state.
#[derive(Debug, Clone, PartialEq)]
pub struct Points {
    base: Params,
    y0: [f64; N_STATES],
    param_index: Vec<usize>,
    param_values: Vec<f64>,
    state_index: Vec<usize>,
    state_values: Vec<f64>,
    n: usize,
}

impl Points {
    /// `n` points over `base` and `y0`. Row `i` of `param_values` (row-major, `n` rows of
    /// `param_index.len()`) sets the parameters at `param_index` (into `PARAM_NAMES`) in that
    /// order, so that a later column wins over an earlier one naming the same parameter; likewise
    /// `state_values` for the initial-state components at `state_index` (into `STATE_NAMES`).
    ///
    /// # Errors
    ///
    /// A [`SweepError::Invalid`] for an index out of range or a table of the wrong length.
    /// Parameter values are not validated here: an invalid value is its point's status.
    pub fn new(
        base: Params,
        y0: [f64; N_STATES],
        param_index: Vec<usize>,
        param_values: Vec<f64>,
        state_index: Vec<usize>,
        state_values: Vec<f64>,
        n: usize,
    ) -> Result<Self, SweepError> {
        if let Some(&i) = param_index.iter().find(|&&i| i >= N_PARAMS) {
            return Err(SweepError::invalid(
                "param_index",
                format!("must index the {N_PARAMS} parameters, got {i}"),
            ));
        }
        if let Some(&i) = state_index.iter().find(|&&i| i >= N_STATES) {
            return Err(SweepError::invalid(
                "state_index",
                format!("must index the {N_STATES} state components, got {i}"),
            ));
        }
        for (field, cols, len) in [
            ("param_values", param_index.len(), param_values.len()),
            ("state_values", state_index.len(), state_values.len()),
        ] {
            if cols.checked_mul(n) != Some(len) {
                return Err(SweepError::invalid(
                    field,
                    format!("must hold {n} rows of {cols} values, got {len} values"),
                ));
            }
        }
        Ok(Self {
            base,
            y0,
            param_index,
            param_values,
            state_index,
            state_values,
            n,
        })
    }

    /// `n` copies of the base point (an ensemble with no overrides).
    pub fn repeat(base: Params, y0: [f64; N_STATES], n: usize) -> Self {
        Self {
            base,
            y0,
            param_index: Vec::new(),
            param_values: Vec::new(),
            state_index: Vec::new(),
            state_values: Vec::new(),
            n,
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The parameters of point `i` (not validated).
    ///
    /// # Panics
    ///
    /// If `i >= self.len()`.
    pub fn params(&self, i: usize) -> Params {
        assert!(i < self.n, "point {i} out of range (n = {})", self.n);
        let k = self.param_index.len();
        let row = &self.param_values[i * k..(i + 1) * k];
        let mut values = self.base.values();
        for (&j, &v) in self.param_index.iter().zip(row) {
            values[j] = v;
        }
        Params::from_values(values)
    }

    /// The initial state of point `i`.
    ///
    /// # Panics
    ///
    /// If `i >= self.len()`.
    pub fn y0(&self, i: usize) -> [f64; N_STATES] {
        assert!(i < self.n, "point {i} out of range (n = {})", self.n);
        let k = self.state_index.len();
        let row = &self.state_values[i * k..(i + 1) * k];
        let mut y = self.y0;
        for (&j, &v) in self.state_index.iter().zip(row) {
            y[j] = v;
        }
        y
    }

    /// The points in `range`, as a table of their own (a chunk of the sweep).
    ///
    /// # Panics
    ///
    /// If the range is not within `0..self.len()`.
    pub fn slice(&self, range: Range<usize>) -> Self {
        assert!(
            range.start <= range.end && range.end <= self.n,
            "range {range:?} out of 0..{}",
            self.n
        );
        let (kp, ks) = (self.param_index.len(), self.state_index.len());
        Self {
            base: self.base,
            y0: self.y0,
            param_index: self.param_index.clone(),
            param_values: self.param_values[range.start * kp..range.end * kp].to_vec(),
            state_index: self.state_index.clone(),
            state_values: self.state_values[range.start * ks..range.end * ks].to_vec(),
            n: range.len(),
        }
    }
}

/// The ranges of consecutive chunks of at most `chunk_size` points covering `0..n`.
///
/// # Panics
///
/// If `chunk_size` is zero.
pub fn chunk_ranges(n: usize, chunk_size: usize) -> impl Iterator<Item = Range<usize>> {
    assert!(chunk_size > 0, "chunk_size must be positive");
    (0..n.div_ceil(chunk_size)).map(move |c| c * chunk_size..((c + 1) * chunk_size).min(n))
}

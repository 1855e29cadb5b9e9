//! The results of a sweep: per point while the points run in parallel ([`PointResult`]), then
//! gathered in point order into one column per measure ([`SweepResult`]), the layout the Python
//! binding hands over as arrays.
//!
//! Gathering is a copy in index order, never a reduction across points, so the numbers of a
//! point do not depend on which thread ran it or on how the sweep was cut into chunks.

use super::measures::MeasurePlan;
use super::status::PointStatus;
use crate::model::N_STATES;

/// What one point produced. Vectors of measures that were not asked for are empty.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// How the run ended.
    pub status: PointStatus,
    /// Empty for a successful point, else why it failed.
    pub message: String,
    /// The time reached: `t_end`, or the time of the failure.
    pub t_reached: f64,
    /// Right-hand-side evaluations spent.
    pub n_rhs: u64,
    /// State at `t_end` (all NaN for a failed point), when asked for or needed by the attractor.
    pub final_state: Vec<f64>,
    /// The uniform sample, row-major (`n_samples` rows of 16).
    pub trajectory: Vec<f64>,
    /// Id of the matched fixed point, `-1` if none.
    pub attractor: i64,
    /// Distance to the nearest fixed point.
    pub attractor_distance: f64,
    /// The recorded variable at the last `max_crossings` section crossings after the
    /// transient, in time order, NaN-padded at the end.
    pub poincare: Vec<f64>,
    /// Number of section crossings after the transient (may exceed `max_crossings`).
    pub poincare_count: i64,
    /// Minimum and maximum of the extremum variable after the transient.
    pub extrema: [f64; 2],
    /// Fraction of the sample with `|v_rel_i| < threshold` and contact (`N_i > 0`), `i = 1, 2`.
    pub stick_fraction: [f64; 2],
    /// The Lyapunov exponents (largest first, the order of the QR decomposition).
    pub lyapunov: Vec<f64>,
}

impl PointResult {
    /// A point with no measures yet: every value NaN (or `-1`, `0` for the counters); the result of
    /// a failed point, and the start of a successful one.
    pub fn blank(plan: &MeasurePlan, status: PointStatus, message: String, t: f64) -> Self {
        let s = &plan.spec;
        let nan = |on: bool, len: usize| if on { vec![f64::NAN; len] } else { Vec::new() };
        Self {
            status,
            message,
            t_reached: t,
            n_rhs: 0,
            final_state: nan(s.final_state || s.attractors.is_some(), N_STATES),
            trajectory: nan(s.trajectory, s.n_samples * N_STATES),
            attractor: -1,
            attractor_distance: f64::NAN,
            poincare: nan(
                s.poincare.is_some(),
                s.poincare.as_ref().map_or(0, |p| p.max_crossings),
            ),
            poincare_count: 0,
            extrema: [f64::NAN; 2],
            stick_fraction: [f64::NAN; 2],
            lyapunov: vec![f64::NAN; s.n_exponents()],
        }
    }
}

/// The measures of all points of a sweep (or of a chunk), one column per measure in point
/// order. Columns of measures that were not asked for are empty.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SweepResult {
    /// Number of points.
    pub n: usize,
    /// Status code per point ([`PointStatus::code`]).
    pub status: Vec<i8>,
    /// Failure message per point (empty for successful points).
    pub message: Vec<String>,
    /// Time reached per point.
    pub t_reached: Vec<f64>,
    /// Right-hand-side evaluations per point.
    pub n_rhs: Vec<u64>,
    /// `n` rows of 16.
    pub final_state: Vec<f64>,
    /// `n` blocks of `n_samples` rows of 16.
    pub trajectory: Vec<f64>,
    /// Matched fixed-point id per point.
    pub attractor: Vec<i64>,
    /// Distance to the nearest fixed point per point.
    pub attractor_distance: Vec<f64>,
    /// `n` rows of `max_crossings`.
    pub poincare: Vec<f64>,
    /// Section crossings after the transient per point.
    pub poincare_count: Vec<i64>,
    /// Minimum of the extremum variable per point.
    pub extrema_min: Vec<f64>,
    /// Maximum of the extremum variable per point.
    pub extrema_max: Vec<f64>,
    /// Half the peak-to-peak range, `(max - min) / 2`, per point.
    pub amplitude: Vec<f64>,
    /// `n` rows of 2 (oscillators 1 and 2).
    pub stick_fraction: Vec<f64>,
    /// `n` rows of `n_exponents`.
    pub lyapunov: Vec<f64>,
}

impl SweepResult {
    /// Gathers per-point results, in order, into columns.
    pub fn gather(plan: &MeasurePlan, points: Vec<PointResult>) -> Self {
        let s = &plan.spec;
        let n = points.len();
        let mut out = Self {
            n,
            ..Self::default()
        };
        for p in points {
            out.status.push(p.status.code());
            out.message.push(p.message);
            out.t_reached.push(p.t_reached);
            out.n_rhs.push(p.n_rhs);
            if s.final_state {
                out.final_state.extend_from_slice(&p.final_state);
            }
            if s.trajectory {
                out.trajectory.extend_from_slice(&p.trajectory);
            }
            if s.attractors.is_some() {
                out.attractor.push(p.attractor);
                out.attractor_distance.push(p.attractor_distance);
            }
            if s.poincare.is_some() {
                out.poincare.extend_from_slice(&p.poincare);
                out.poincare_count.push(p.poincare_count);
            }
            if s.extrema.is_some() {
                let [lo, hi] = p.extrema;
                out.extrema_min.push(lo);
                out.extrema_max.push(hi);
                out.amplitude.push(0.5 * (hi - lo));
            }
            if s.stick_threshold.is_some() {
                out.stick_fraction.extend_from_slice(&p.stick_fraction);
            }
            if s.lyapunov.is_some() {
                out.lyapunov.extend_from_slice(&p.lyapunov);
            }
        }
        out
    }

    /// Appends the points of `other` (the next chunk of the same sweep) after these.
    pub fn extend(&mut self, other: SweepResult) {
        self.n += other.n;
        self.status.extend(other.status);
        self.message.extend(other.message);
        self.t_reached.extend(other.t_reached);
        self.n_rhs.extend(other.n_rhs);
        self.final_state.extend(other.final_state);
        self.trajectory.extend(other.trajectory);
        self.attractor.extend(other.attractor);
        self.attractor_distance.extend(other.attractor_distance);
        self.poincare.extend(other.poincare);
        self.poincare_count.extend(other.poincare_count);
        self.extrema_min.extend(other.extrema_min);
        self.extrema_max.extend(other.extrema_max);
        self.amplitude.extend(other.amplitude);
        self.stick_fraction.extend(other.stick_fraction);
        self.lyapunov.extend(other.lyapunov);
    }
}

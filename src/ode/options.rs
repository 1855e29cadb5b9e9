//! Integrator options, with the defaults and valid ranges of the header of Hairer's `dopri5.f`.
//!
//! Each field names the `WORK`/`IWORK` slot of `dopri5.f` it corresponds to, so that a run here and
//! a run of the reference code with the same settings are comparable step for step. The other
//! methods' reference codes have other step-control defaults (`dop853.f`: step ratio in
//! `[0.333, 6]`, `beta = 0`; `rodas.f`: `[0.2, 6]`); [`Options::for_method`] gives them.

use super::error::OptionsError;
use super::method::Method;

/// Options of the driver. `Options::default()` is `dopri5.f` with `ITOL = 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The integration method. Default [`Method::Dopri5`]. The step-control fields below are
    /// used as given; with [`Method::Auto`] each phase uses its own method's reference values
    /// (those of [`Options::for_method`]) instead.
    pub method: Method,
    /// Relative tolerance `RTOL`; scalar (length 1) or one per component. Default `1e-6`.
    pub rtol: Vec<f64>,
    /// Absolute tolerance `ATOL`; scalar (length 1) or one per component. Default `1e-9`.
    pub atol: Vec<f64>,
    /// Rounding unit `WORK(1)`; steps with `0.1|h| <= |t| uround` are "too small". Default `2.3e-16`.
    pub uround: f64,
    /// Safety factor `WORK(2)` of the step-size prediction, in `(1e-4, 1)`. Default `0.9`.
    pub safety: f64,
    /// Lower bound `WORK(3)` on the step-size ratio `h_new/h`. Default `0.2`.
    pub min_factor: f64,
    /// Upper bound `WORK(4)` on the step-size ratio `h_new/h`. Default `10.0`.
    pub max_factor: f64,
    /// PI-control exponent `beta` (`WORK(5)`), at most `0.2`; Hairer recommends `0.04`.
    /// `0` gives the classical elementary controller.
    pub beta: f64,
    /// Largest step magnitude `WORK(6)`; `INFINITY` means the whole span (Hairer's default).
    pub max_step: f64,
    /// First step `WORK(7)`; `None` lets Hairer's `HINIT` choose it.
    pub first_step: Option<f64>,
    /// Largest number of steps, accepted or rejected (`IWORK(1)`). Default `100_000`.
    pub max_steps: u64,
    /// Perform the stiffness test every `stiffness_interval` accepted steps (`IWORK(4)`, default
    /// 1000); `0` switches it off.
    pub stiffness_interval: u64,
    /// Stop with [`crate::ode::FailureKind::Stiff`] when the test fires, as `dopri5.f` does
    /// (`IDID = -4`). Default `false`: the detection is only counted in the statistics, since a
    /// user of the paper's stick-slip model usually wants the answer anyway.
    pub stop_on_stiffness: bool,
    /// Number of equal sub-intervals of each step on which event and switching functions are
    /// sampled, so that two crossings inside one step are both seen. Default `4`, at most
    /// [`MAX_EVENT_SCAN`].
    pub event_scan: usize,
    /// Screen each step for switching-surface crossings with the cubic Hermite interpolant of
    /// the switching functions, where the system gives their rates, and sample inside the step
    /// only when that cubic comes near zero (`screen.rs`). Default `true`; `false` samples every
    /// step, which the tests use as the reference.
    pub switch_screen: bool,
}

/// Largest `event_scan`. Each sub-interval costs one dense-output evaluation of every event and
/// switching function, on every step; beyond a thousand the scan costs more than the step and
/// finds nothing a finer `max_step` would not, and an unbounded count from a user would make a
/// run hang instead of fail.
pub const MAX_EVENT_SCAN: usize = 1000;

impl Default for Options {
    fn default() -> Self {
        Self {
            method: Method::Dopri5,
            rtol: vec![1e-6],
            atol: vec![1e-9],
            uround: 2.3e-16,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 10.0,
            beta: 0.04,
            max_step: f64::INFINITY,
            first_step: None,
            max_steps: 100_000,
            stiffness_interval: 1000,
            stop_on_stiffness: false,
            event_scan: 4,
            switch_screen: true,
        }
    }
}

impl Options {
    /// The defaults of `method`'s reference code: `Options::default()` for DOPRI5, `dop853.f`'s
    /// step control (safety 0.9, step ratio in `[0.333, 6]`, `beta = 0`) for DOP853, `rodas.f`'s
    /// (safety 0.9, step ratio in `[0.2, 6]`; `beta` is unused, RODAS has Gustafsson's
    /// predictive control) for RODAS, and DOPRI5's for [`Method::Auto`] (which replaces them per
    /// phase).
    pub fn for_method(method: Method) -> Self {
        let base = Self {
            method,
            ..Self::default()
        };
        match method {
            Method::Dopri5 | Method::Auto => base,
            Method::Dop853 => Self {
                min_factor: 0.333,
                max_factor: 6.0,
                beta: 0.0,
                ..base
            },
            Method::Rodas | Method::Rodas5p => Self {
                min_factor: 0.2,
                max_factor: 6.0,
                beta: 0.0,
                ..base
            },
        }
    }

    /// These options with the step-control fields (`safety`, `min_factor`, `max_factor`,
    /// `beta`) of `method`'s reference code, everything else kept.
    pub fn with_step_control_of(&self, method: Method) -> Self {
        let reference = Self::for_method(method);
        Self {
            method,
            safety: reference.safety,
            min_factor: reference.min_factor,
            max_factor: reference.max_factor,
            beta: reference.beta,
            ..self.clone()
        }
    }

    /// Checks every option against the ranges of `dopri5.f`'s header; `n` is the dimension.
    pub fn validate(&self, n: usize) -> Result<(), OptionsError> {
        let bad = |field: &'static str, message: String| Err(OptionsError { field, message });
        for (field, tol) in [("rtol", &self.rtol), ("atol", &self.atol)] {
            if tol.len() != 1 && tol.len() != n {
                return bad(
                    field,
                    format!("must have length 1 or {n}, got {}", tol.len()),
                );
            }
            if let Some(v) = tol.iter().find(|v| !v.is_finite() || **v < 0.0) {
                return bad(field, format!("must be finite and non-negative, got {v}"));
            }
        }
        let both_zero = (0..n).any(|i| {
            let r = self.rtol[if self.rtol.len() == 1 { 0 } else { i }];
            let a = self.atol[if self.atol.len() == 1 { 0 } else { i }];
            r == 0.0 && a == 0.0
        });
        if both_zero {
            return bad("rtol", "must not be zero where atol is zero too".into());
        }
        if !(self.uround > 1e-35 && self.uround < 1.0) {
            return bad(
                "uround",
                format!("must lie in (1e-35, 1), got {}", self.uround),
            );
        }
        if !(self.safety > 1e-4 && self.safety < 1.0) {
            return bad(
                "safety",
                format!("must lie in (1e-4, 1), got {}", self.safety),
            );
        }
        if !(self.min_factor > 0.0 && self.min_factor <= 1.0) {
            return bad(
                "min_factor",
                format!("must lie in (0, 1], got {}", self.min_factor),
            );
        }
        if !(self.max_factor >= 1.0 && self.max_factor.is_finite()) {
            return bad(
                "max_factor",
                format!("must be finite and >= 1, got {}", self.max_factor),
            );
        }
        if !(0.0..=0.2).contains(&self.beta) {
            return bad("beta", format!("must lie in [0, 0.2], got {}", self.beta));
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return bad(
                "max_step",
                format!("must be positive, got {}", self.max_step),
            );
        }
        if let Some(h) = self.first_step {
            if !(h.is_finite() && h > 0.0) {
                return bad(
                    "first_step",
                    format!("must be finite and positive, got {h}"),
                );
            }
        }
        if self.max_steps == 0 {
            return bad("max_steps", "must be at least 1".into());
        }
        if self.event_scan == 0 || self.event_scan > MAX_EVENT_SCAN {
            return bad(
                "event_scan",
                format!("must lie in [1, {MAX_EVENT_SCAN}], got {}", self.event_scan),
            );
        }
        Ok(())
    }
}

//! Validation of a call's input before anything is integrated: options in range, a state of the
//! system's dimension, finite times and states, a non-empty span, output times inside it and
//! monotone, and an admissible initial state. Every error names what is wrong (`InputError`).

use super::error::InputError;
use super::options::Options;
use super::solution::Output;
use super::system::System;

/// Checks the arguments of [`super::solve`].
pub(super) fn check_input<S: System + ?Sized>(
    sys: &S,
    (t0, t_end): (f64, f64),
    y0: &[f64],
    opts: &Options,
    output: &Output,
) -> Result<(), InputError> {
    let n = sys.dim();
    opts.validate(n)?;
    if y0.len() != n {
        return Err(InputError::Dimension {
            expected: n,
            got: y0.len(),
        });
    }
    for (what, v) in [("t_span[0]", t0), ("t_span[1]", t_end)] {
        if !v.is_finite() {
            return Err(InputError::NotFinite {
                what: what.into(),
                value: v,
            });
        }
    }
    if let Some((i, v)) = y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(InputError::NotFinite {
            what: format!("y0[{i}]"),
            value: *v,
        });
    }
    if t0 == t_end {
        return Err(InputError::EmptySpan(t0));
    }
    if let Output::Times(times) = output {
        let dir = (t_end - t0).signum();
        let (lo, hi) = if dir > 0.0 { (t0, t_end) } else { (t_end, t0) };
        for (i, &ti) in times.iter().enumerate() {
            if !(ti >= lo && ti <= hi) {
                return Err(InputError::BadTimes(format!(
                    "t_eval[{i}] = {ti} lies outside t_span [{t0}, {t_end}]"
                )));
            }
            if i > 0 && (ti - times[i - 1]) * dir <= 0.0 {
                return Err(InputError::BadTimes(format!(
                    "t_eval must be strictly monotone in the direction of integration \
                     (t_eval[{i}] = {ti} follows {})",
                    times[i - 1]
                )));
            }
        }
    }
    sys.check_state(t0, y0).map_err(InputError::InitialState)
}

//! One point of a sweep: validate its parameters, run [`crate::simulate::simulate`] with the
//! plan's output times and events, and reduce the run to the plan's measures; for the Lyapunov
//! measure, run the variational equations (or a pair of trajectories) as well
//! ([`crate::analysis::model_lyapunov`], [`crate::analysis::model_divergence`]).
//!
//! Nothing here is shared between points except read-only inputs, so a point's numbers are the
//! same whichever thread runs it and whatever runs beside it.

use std::sync::atomic::{AtomicBool, Ordering};

use super::attractor;
use super::measures::{LyapunovEstimator, LyapunovMeasure, MeasurePlan};
use super::points::Points;
use super::result::PointResult;
use super::status::PointStatus;
use crate::analysis::{
    model_divergence, model_lyapunov, AnalysisError, DivergenceOptions, LyapunovOptions,
};
use crate::model::{Observable, Params, N_STATES};
use crate::ode::{Options, Solution};
use crate::simulate::{simulate, Friction};

/// Runs point `i` of `points` under `plan` with the friction law `friction` and integrator
/// options `opts`. `cancel` is polled by
/// the integrator (every few dozen steps); a set flag ends the point as
/// [`PointStatus::Interrupted`].
pub fn evaluate(
    points: &Points,
    i: usize,
    plan: &MeasurePlan,
    friction: Friction,
    opts: &Options,
    cancel: &AtomicBool,
) -> PointResult {
    let t0 = plan.t_span.0;
    let p = points.params(i);
    let y0 = points.y0(i);
    if let Err(e) = p.validate() {
        return PointResult::blank(plan, PointStatus::Invalid, e.to_string(), t0);
    }
    if let Some(j) = y0.iter().position(|v| !v.is_finite()) {
        let msg = format!("y0[{j}] must be finite, got {}", y0[j]);
        return PointResult::blank(plan, PointStatus::Invalid, msg, t0);
    }
    let mut r = if plan.spec.needs_run() {
        run_measures(&p, &y0, plan, friction, opts, cancel)
    } else {
        PointResult::blank(plan, PointStatus::Ok, String::new(), plan.t_span.1)
    };
    if let (PointStatus::Ok, Some(l)) = (r.status, &plan.spec.lyapunov) {
        let n_rhs = r.n_rhs;
        match lyapunov(&p, &y0, plan, friction, opts, l, cancel) {
            Ok((mut exponents, n)) => {
                // Largest first: the QR order converges to it, but a finite run can leave
                // near-equal exponents swapped (as `stickslip.lyapunov` sorts them too).
                exponents.sort_by(|a, b| b.total_cmp(a));
                r.lyapunov = exponents;
                r.n_rhs += n;
            }
            Err(e) => {
                let (status, t) = match &e {
                    AnalysisError::Integration(f) => (PointStatus::from_failure(&f.kind), f.t),
                    _ => (PointStatus::Invalid, t0),
                };
                r = PointResult::blank(plan, status, e.to_string(), t);
                r.n_rhs = n_rhs;
            }
        }
    }
    r
}

/// The plain run of a point and its measures (all but the Lyapunov exponents).
fn run_measures(
    p: &Params,
    y0: &[f64; N_STATES],
    plan: &MeasurePlan,
    friction: Friction,
    opts: &Options,
    cancel: &AtomicBool,
) -> PointResult {
    let t0 = plan.t_span.0;
    let mut interrupt = || cancel.load(Ordering::Relaxed);
    let run = simulate(
        p,
        friction,
        plan.t_span,
        y0,
        opts,
        &plan.output,
        &plan.events,
        false,
        &mut interrupt,
    );
    match run {
        Err(e) => PointResult::blank(plan, PointStatus::Invalid, e.to_string(), t0),
        Ok(sol) => match &sol.outcome {
            Err(f) => {
                let mut r = PointResult::blank(
                    plan,
                    PointStatus::from_failure(&f.kind),
                    f.to_string(),
                    f.t,
                );
                r.n_rhs = sol.stats.n_rhs;
                r
            }
            Ok(_) => measure(p, plan, &sol),
        },
    }
}

/// The Lyapunov exponents of a point and the right-hand-side evaluations they took. The
/// measurement starts at the sweep's transient; the integrator options (method included) are the
/// sweep's, and `max_steps` bounds the whole run.
fn lyapunov(
    p: &Params,
    y0: &[f64; N_STATES],
    plan: &MeasurePlan,
    friction: Friction,
    opts: &Options,
    l: &LyapunovMeasure,
    cancel: &AtomicBool,
) -> Result<(Vec<f64>, u64), AnalysisError> {
    let transient = plan.spec.transient - plan.t_span.0;
    let mut interrupt = || cancel.load(Ordering::Relaxed);
    match l.estimator {
        LyapunovEstimator::Variational { max_spread } => {
            let o = LyapunovOptions {
                n_exponents: l.n_exponents,
                transient,
                renorm_interval: l.renorm_interval,
                max_spread,
                history_points: 0,
                trace: false,
                ode: opts.clone(),
            };
            let r = model_lyapunov(p, friction, plan.t_span, y0, &o, &mut interrupt)?;
            Ok((r.exponents, r.stats.n_rhs))
        }
        LyapunovEstimator::Divergence { d0 } => {
            let o = DivergenceOptions {
                d0,
                renorm_interval: l.renorm_interval,
                transient,
                history_points: 0,
                ode: opts.clone(),
            };
            let r = model_divergence(p, friction, plan.t_span, y0, &o, &mut interrupt)?;
            Ok((vec![r.exponent], r.stats.n_rhs))
        }
    }
}

/// The measures of a finished run.
fn measure(p: &Params, plan: &MeasurePlan, sol: &Solution) -> PointResult {
    let s = &plan.spec;
    let mut r = PointResult::blank(plan, PointStatus::Ok, String::new(), plan.t_span.1);
    r.n_rhs = sol.stats.n_rhs;
    // The output times end at t_end, so the last row is the final state.
    let last = sol.y_last().unwrap_or(&[f64::NAN; N_STATES]);
    if s.final_state || s.attractors.is_some() {
        r.final_state.copy_from_slice(last);
    }
    if s.trajectory {
        r.trajectory.copy_from_slice(&sol.y);
    }
    if let Some(a) = &s.attractors {
        (r.attractor, r.attractor_distance) = attractor::nearest(last, a);
    }
    if let (Some((k, var)), Some(section)) = (plan.section, &s.poincare) {
        let rec = &sol.events[k];
        let after: Vec<usize> = (0..rec.t.len())
            .filter(|&j| plan.after_transient(rec.t[j]))
            .collect();
        r.poincare_count = after.len() as i64;
        let kept = &after[after.len().saturating_sub(section.max_crossings)..];
        for (slot, &j) in r.poincare.iter_mut().zip(kept) {
            *slot = var.eval(p, &rec.y[j * N_STATES..(j + 1) * N_STATES]);
        }
    }
    if let Some((var, turning)) = plan.extrema {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let mut take = |y: &[f64]| {
            let v = var.eval(p, y);
            lo = lo.min(v);
            hi = hi.max(v);
        };
        sol.y.chunks_exact(N_STATES).for_each(&mut take);
        if let Some(k) = turning {
            let rec = &sol.events[k];
            for (j, &t) in rec.t.iter().enumerate() {
                if plan.after_transient(t) {
                    take(&rec.y[j * N_STATES..(j + 1) * N_STATES]);
                }
            }
        }
        r.extrema = [lo, hi];
    }
    if let Some(threshold) = s.stick_threshold {
        let n = sol.t.len() as f64;
        let pairs = [
            (Observable::VRel1, Observable::N1),
            (Observable::VRel2, Observable::N2),
        ];
        for (k, (v_rel, normal)) in pairs.into_iter().enumerate() {
            // As `stickslip.plots.stick_mask`: a block that lost contact (N_i <= 0) slides free.
            let stuck = sol
                .y
                .chunks_exact(N_STATES)
                .filter(|y| v_rel.eval(p, y).abs() < threshold && normal.eval(p, y) > 0.0)
                .count();
            r.stick_fraction[k] = stuck as f64 / n;
        }
    }
    r
}

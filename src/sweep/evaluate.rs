//! One point of a sweep: validate its parameters, run [`crate::simulate::simulate`] with the
//! plan's output times and events, and reduce the run to the plan's measures.
//!
//! Nothing here is shared between points except read-only inputs, so a point's numbers are the
//! same whichever thread runs it and whatever runs beside it.

use std::sync::atomic::{AtomicBool, Ordering};

use super::attractor;
use super::measures::MeasurePlan;
use super::points::Points;
use super::result::PointResult;
use super::status::PointStatus;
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
    let mut interrupt = || cancel.load(Ordering::Relaxed);
    let run = simulate(
        &p,
        friction,
        plan.t_span,
        &y0,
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
            Ok(_) => measure(&p, plan, &sol),
        },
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

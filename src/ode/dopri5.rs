//! The driver: Dormand-Prince 5(4) with Hairer's step control, dense output, events and restarts
//! at switching surfaces (the main loop of `dopri5.f`'s `DOPCOR`, with events added).
//!
//! Responsibilities are split as in scipy's `_ivp`: the tableau is data (`tableau.rs`), one step is
//! a free function (`step.rs`), acceptance and the next step size belong to the controller
//! (`controller.rs`), the interpolant to `dense.rs`, crossings to `events.rs`. This file only
//! sequences them and keeps the books. Nothing in the loop allocates except the growth of the
//! output arrays themselves.

use super::controller::{Decision, PiController};
use super::dense::{DenseOutput, DenseSegment};
use super::error::{Failure, FailureKind, InputError};
use super::events::{Direction, Event, Scanner, Surfaces, Switches};
use super::hinit::initial_step;
use super::options::Options;
use super::solution::{EventRecord, Output, Solution, Status};
use super::stats::Stats;
use super::step::{error_norm, rk_step, StepWork, Tolerances};
use super::stiffness::StiffnessDetector;
use super::system::System;
use super::tableau::DOPRI5;

/// Accepted steps between two calls of the caller's interrupt check.
const INTERRUPT_EVERY: u64 = 32;
/// Bracket width, as a fraction of the step, to which crossings are located.
const EVENT_THETA_TOL: f64 = 1e-12;
/// Smallest step fraction at which a retry is aimed at a switching surface (see
/// `aim_at_switch`); below it the crossing is the surface the run has just restarted from.
const MIN_AIM_THETA: f64 = 1e-3;

/// A caller's check, polled during the run; returning `true` stops it with
/// [`FailureKind::Interrupted`].
pub type Interrupt<'a> = &'a mut dyn FnMut() -> bool;

/// Integrates `sys` from `t_span.0` to `t_span.1` (backwards if the end is smaller) starting at
/// `y0`.
///
/// Returns `Err` only for invalid input; a numerical failure gives `Ok(solution)` whose `outcome`
/// holds the failure and whose other fields hold everything computed up to it.
#[allow(clippy::too_many_arguments)]
pub fn solve<S: System + ?Sized>(
    sys: &S,
    t_span: (f64, f64),
    y0: &[f64],
    opts: &Options,
    output: &Output,
    events: &[Event<'_>],
    dense_output: bool,
    interrupt: Interrupt<'_>,
) -> Result<Solution, InputError> {
    check_input(sys, t_span, y0, opts, output)?;
    let mut run = Run::new(sys, t_span, y0, opts, output, events, dense_output);
    run.outcome = run.integrate(interrupt);
    Ok(run.into_solution())
}

fn check_input<S: System + ?Sized>(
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
                    "[{i}] = {ti} lies outside t_span [{t0}, {t_end}]"
                )));
            }
            if i > 0 && (ti - times[i - 1]) * dir <= 0.0 {
                return Err(InputError::BadTimes(format!(
                    "must be strictly monotone in the direction of integration (at index {i})"
                )));
            }
        }
    }
    sys.check_state(t0, y0).map_err(InputError::InitialState)
}

/// All state of one integration.
struct Run<'a, S: System + ?Sized> {
    sys: &'a S,
    opts: &'a Options,
    output: &'a Output,
    events: &'a [Event<'a>],
    t_end: f64,
    dir: f64,
    h_max: f64,
    tol: Tolerances,
    t: f64,
    y: Vec<f64>,
    work: StepWork,
    seg: DenseSegment,
    ev_scan: Scanner,
    sw_scan: Scanner,
    g_prev: Vec<f64>,
    sw_prev: Vec<f64>,
    y_tmp: Vec<f64>,
    next_time: usize,
    stats: Stats,
    t_out: Vec<f64>,
    y_out: Vec<f64>,
    records: Vec<EventRecord>,
    dense: Option<DenseOutput>,
    modes: Vec<(f64, u64)>,
    outcome: Result<Status, Failure>,
}

impl<'a, S: System + ?Sized> Run<'a, S> {
    fn new(
        sys: &'a S,
        (t0, t_end): (f64, f64),
        y0: &[f64],
        opts: &'a Options,
        output: &'a Output,
        events: &'a [Event<'a>],
        dense_output: bool,
    ) -> Self {
        let n = sys.dim();
        let n_sw = sys.n_switches();
        Self {
            sys,
            opts,
            output,
            events,
            t_end,
            dir: (t_end - t0).signum(),
            h_max: opts.max_step.min((t_end - t0).abs()),
            tol: Tolerances::new(&opts.rtol, &opts.atol, n),
            t: t0,
            y: y0.to_vec(),
            work: StepWork::new(n),
            seg: DenseSegment::new(n),
            ev_scan: Scanner::new(n, events.len()),
            sw_scan: Scanner::new(n, n_sw),
            g_prev: vec![0.0; events.len()],
            sw_prev: vec![0.0; n_sw],
            y_tmp: vec![0.0; n],
            next_time: 0,
            stats: Stats::default(),
            t_out: Vec::new(),
            y_out: Vec::new(),
            records: vec![EventRecord::default(); events.len()],
            dense: dense_output.then(|| DenseOutput::new(n)),
            modes: Vec::new(),
            outcome: Ok(Status::Finished),
        }
    }

    fn fail(&self, kind: FailureKind) -> Result<Status, Failure> {
        Err(Failure { kind, t: self.t })
    }

    fn integrate(&mut self, interrupt: Interrupt<'_>) -> Result<Status, Failure> {
        let (sys, opts) = (self.sys, self.opts);
        let tab = &DOPRI5;
        // A hybrid system picks its initial mode (and may project y0 onto it) before anything
        // else; the initial point is then output first, so that even a failure at the first
        // evaluation leaves (t0, y0) in the partial solution.
        sys.start(self.t, &mut self.y);
        self.log_mode();
        self.emit_initial();
        sys.rhs(self.t, &self.y, &mut self.work.k[0]);
        self.stats.n_rhs = 1;
        if self.work.k[0].iter().any(|v| !v.is_finite()) {
            return self.fail(FailureKind::NonFinite);
        }
        let mut h = match opts.first_step {
            Some(h) => h.min(self.h_max).copysign(self.dir),
            None => {
                self.stats.n_rhs += 1;
                let (s1, s2) = (&mut self.work.y_stage, &mut self.work.y_new);
                initial_step(
                    sys,
                    self.t,
                    &self.y,
                    &self.work.k[0],
                    self.dir,
                    tab.order,
                    self.h_max,
                    &self.tol,
                    s1,
                    s2,
                )
            }
        };
        self.events.eval_all(self.t, &self.y, &mut self.g_prev);
        sys.switches(self.t, &self.y, &mut self.sw_prev);

        let mut ctrl = PiController::new(
            opts.safety,
            opts.min_factor,
            opts.max_factor,
            opts.beta,
            tab.error_order,
        );
        let mut stiff = StiffnessDetector::new(opts.stiffness_interval);
        let mut last = false;
        let mut non_finite = false;
        loop {
            if self.stats.n_steps >= opts.max_steps {
                return self.fail(FailureKind::MaxSteps {
                    max_steps: opts.max_steps,
                });
            }
            if 0.1 * h.abs() <= self.t.abs() * opts.uround || h == 0.0 {
                return self.fail(if non_finite {
                    FailureKind::NonFinite
                } else {
                    FailureKind::StepSizeUnderflow { h }
                });
            }
            if (self.t + 1.01 * h - self.t_end) * self.dir > 0.0 {
                h = self.t_end - self.t;
                last = true;
            }
            self.stats.n_steps += 1;
            rk_step(sys, tab, self.t, &self.y, h, &mut self.work);
            self.stats.n_rhs += 6;
            let err = error_norm(tab, h, &self.y, &self.work, &self.tol);
            non_finite = !err.is_finite();
            let h_next = match ctrl.decide(err, h) {
                Decision::Reject { h_next } => {
                    if self.stats.n_accepted >= 1 {
                        self.stats.n_rejected += 1;
                    }
                    last = false;
                    h = self.aim_at_switch(h, h_next);
                    continue;
                }
                Decision::Accept { h_next } => h_next,
            };
            self.stats.n_accepted += 1;
            if stiff.due(self.stats.n_accepted) {
                let w = &self.work;
                if stiff.test(h, &w.y_new, &w.y_stage, &w.k[6], &w.k[5]) {
                    self.stats.n_stiff += 1;
                    self.stats.stiff_at.get_or_insert(self.t + h);
                    if opts.stop_on_stiffness {
                        return self.fail(FailureKind::Stiff);
                    }
                }
            }
            self.seg.build(tab, self.t, h, &self.y, &self.work);
            let t_step_end = if last { self.t_end } else { self.t + h };
            match self.finish_step(t_step_end) {
                StepEnd::Terminal(index) => return Ok(Status::TerminalEvent(index)),
                StepEnd::Restart => {
                    ctrl.reset();
                    last = false;
                }
                StepEnd::Continue => {}
            }
            if let Err(msg) = sys.check_state(self.t, &self.y) {
                return self.fail(FailureKind::Singular(msg));
            }
            if self.y.iter().any(|v| !v.is_finite()) {
                return self.fail(FailureKind::NonFinite);
            }
            if last {
                return Ok(Status::Finished);
            }
            if self.stats.n_accepted % INTERRUPT_EVERY == 0 && interrupt() {
                return self.fail(FailureKind::Interrupted);
            }
            h = if h_next.abs() > self.h_max {
                self.h_max * self.dir
            } else {
                h_next
            };
        }
    }

    /// After a rejected attempt of size `h` (controller proposal `h_next`): if a switching
    /// function changed sign over the attempt, aim the retry at the surface instead of letting
    /// the controller shrink its way through the kink by repeated rejections.
    ///
    /// The crossing is located on the rejected attempt's interpolant; that is only a guess, but
    /// the retry then ends a hair past the surface, its stages sample the old right-hand side,
    /// and the scan of the accepted step locates the surface precisely. The retry is never
    /// longer than the controller's proposal, so repeated rejections still shrink the step.
    fn aim_at_switch(&mut self, h: f64, h_next: f64) -> f64 {
        if self.sw_prev.is_empty() || non_finite_slice(&self.work.y_new) {
            return h_next;
        }
        let sw = Switches(self.sys);
        let tab = &DOPRI5;
        self.seg.build(tab, self.t, h, &self.y, &self.work);
        let theta_tol = 1e-6;
        let n_scan = self.opts.event_scan;
        let found = self.sw_scan.scan(
            &sw,
            &self.seg,
            &self.sw_prev,
            1.0,
            Some(&self.work.y_new),
            n_scan,
            theta_tol,
        );
        match found.first() {
            // A crossing at the very start is the surface just restarted from: nothing to aim at.
            Some(c) if c.bracket.hi > MIN_AIM_THETA => {
                let aimed = c.bracket.hi * h;
                if aimed.abs() < h_next.abs() {
                    aimed
                } else {
                    h_next
                }
            }
            _ => h_next,
        }
    }

    /// After an accepted step: switches, events, output, dense output, and the advance of
    /// `(t, y)` to the step end, the restart point or the terminal event.
    fn finish_step(&mut self, t_step_end: f64) -> StepEnd {
        let theta_tol = EVENT_THETA_TOL + 4.0 * self.opts.uround * self.t.abs() / self.seg.h.abs();
        let n_scan = self.opts.event_scan;
        // Eq.-independent rule: stop at the first switching surface inside the step, since the
        // right-hand side past it is not the one the step was computed with.
        let mut theta_end = 1.0;
        if !self.sw_prev.is_empty() {
            let sw = Switches(self.sys);
            let found = self.sw_scan.scan(
                &sw,
                &self.seg,
                &self.sw_prev,
                1.0,
                Some(&self.work.y_new),
                n_scan,
                theta_tol,
            );
            if let Some(c) = found.first() {
                theta_end = c.bracket.hi;
            }
        }
        let restart = theta_end < 1.0;
        let mut terminal = None;
        if !self.events.is_empty() {
            let y_max = if restart {
                None
            } else {
                Some(&self.work.y_new[..])
            };
            let found = self.ev_scan.scan(
                self.events,
                &self.seg,
                &self.g_prev,
                theta_end,
                y_max,
                n_scan,
                theta_tol,
            );
            // Every crossing up to (and simultaneous with) the first terminal one is recorded.
            let stop = found
                .iter()
                .find(|c| self.events[c.index].terminal)
                .map(|c| (c.index, c.bracket.root()));
            for c in found {
                let theta = c.bracket.root();
                if let Some((_, th)) = stop {
                    if theta > th + theta_tol {
                        break;
                    }
                }
                let t_ev = time_at(&self.seg, theta, t_step_end);
                self.seg.eval_theta(theta, &mut self.y_tmp);
                let rec = &mut self.records[c.index];
                rec.t.push(t_ev);
                rec.y.extend_from_slice(&self.y_tmp);
            }
            terminal = stop;
        }
        let theta_stop = terminal.map_or(theta_end, |(_, th)| th);
        let t_stop = time_at(&self.seg, theta_stop, t_step_end);
        let exact_end = theta_stop == 1.0;
        self.emit_step(t_stop, theta_stop);
        if let Some(d) = self.dense.as_mut() {
            d.push(&self.seg, t_stop);
        }
        if exact_end {
            self.t = t_step_end;
            self.y.copy_from_slice(&self.work.y_new);
            self.work.k.swap(0, 6);
            self.sw_prev.copy_from_slice(self.sw_scan.end_values());
            self.g_prev.copy_from_slice(self.ev_scan.end_values());
        } else {
            self.t = t_stop;
            self.seg.eval_theta(theta_stop, &mut self.y);
        }
        if let Some((index, _)) = terminal {
            return StepEnd::Terminal(index);
        }
        if !restart {
            return StepEnd::Continue;
        }
        // Restart on the far side of the surface. Every switching function that has changed sign
        // by now is reported to the system (two may cross together, e.g. in a symmetric
        // configuration), which may change its mode and project the state; then fresh
        // derivative and fresh function values.
        self.sys
            .switches(self.t, &self.y, self.sw_scan.values_mut());
        for i in 0..self.sw_prev.len() {
            let (a, b) = (self.sw_prev[i], self.sw_scan.values_mut()[i]);
            if Direction::Either.crosses(a, b) {
                self.sys
                    .on_switch(i, if b > a { 1 } else { -1 }, self.t, &mut self.y);
            }
        }
        self.log_mode();
        self.sys.rhs(self.t, &self.y, &mut self.work.k[0]);
        self.stats.n_rhs += 1;
        self.stats.n_switches += 1;
        self.sys.switches(self.t, &self.y, &mut self.sw_prev);
        self.events.eval_all(self.t, &self.y, &mut self.g_prev);
        StepEnd::Restart
    }

    /// Appends the system's mode to the log if it differs from the last entry.
    fn log_mode(&mut self) {
        let mode = self.sys.mode();
        if self.modes.last().is_none_or(|&(_, m)| m != mode) {
            self.modes.push((self.t, mode));
        }
    }

    fn emit_initial(&mut self) {
        match self.output {
            Output::Steps => {
                self.t_out.push(self.t);
                self.y_out.extend_from_slice(&self.y);
            }
            Output::Times(times) => {
                while self.next_time < times.len() && times[self.next_time] == self.t {
                    self.t_out.push(self.t);
                    self.y_out.extend_from_slice(&self.y);
                    self.next_time += 1;
                }
            }
        }
    }

    /// Output for the step just accepted, up to `t_stop` (at step fraction `theta_stop`; the
    /// step end, where the exact `y_new` is used, when it is 1).
    fn emit_step(&mut self, t_stop: f64, theta_stop: f64) {
        let exact_end = theta_stop == 1.0;
        match self.output {
            Output::Steps => {
                self.t_out.push(t_stop);
                if exact_end {
                    self.y_out.extend_from_slice(&self.work.y_new);
                } else {
                    let start = self.y_out.len();
                    self.y_out.resize(start + self.y.len(), 0.0);
                    self.seg.eval_theta(theta_stop, &mut self.y_out[start..]);
                }
            }
            Output::Times(times) => {
                while self.next_time < times.len()
                    && (times[self.next_time] - t_stop) * self.dir <= 0.0
                {
                    let ti = times[self.next_time];
                    self.t_out.push(ti);
                    if exact_end && ti == t_stop {
                        self.y_out.extend_from_slice(&self.work.y_new);
                    } else {
                        let start = self.y_out.len();
                        self.y_out.resize(start + self.y.len(), 0.0);
                        self.seg.eval(ti, &mut self.y_out[start..]);
                    }
                    self.next_time += 1;
                }
            }
        }
    }

    fn into_solution(self) -> Solution {
        Solution {
            n: self.y.len(),
            t: self.t_out,
            y: self.y_out,
            events: self.records,
            stats: self.stats,
            dense: self.dense,
            modes: self.modes,
            outcome: self.outcome,
        }
    }
}

/// Whether any component is NaN or infinite.
fn non_finite_slice(v: &[f64]) -> bool {
    v.iter().any(|x| !x.is_finite())
}

/// The time at step fraction `theta`; exactly the step end (which may have been snapped to the
/// end of the span) at `theta = 1`.
fn time_at(seg: &DenseSegment, theta: f64, t_step_end: f64) -> f64 {
    if theta == 1.0 {
        t_step_end
    } else {
        seg.t0 + theta * seg.h
    }
}

/// What the end of an accepted step leads to.
enum StepEnd {
    Continue,
    Restart,
    Terminal(usize),
}

//! The phases of a run: one method from start to end, or `auto`'s explicit phases and RODAS
//! phases in turn: RODAS from the point where the stiffness test opened a stiff span, the
//! explicit method again from where RODAS finds the stiff stretch over (`rodas/handback.rs`;
//! see [`Method::Auto`]). The phases share the run's state (`Run`): output, events, dense
//! output and statistics continue across each switch, and each method starts from the other's
//! last `f(t, y)`.
//!
//! In `auto`'s DOPRI5 phase the stiffness test is sharpened by [`Probed`]: where the system
//! has an exact Jacobian, every [`PROBE_EVERY`]-th accepted step (and every step while a probe
//! is positive) also gets the tangent estimate of `|h lambda|`
//! ([`super::stiffness::tangent_h_lambda`]), and the step counts as stiff if either estimate is
//! beyond the stability limit. Hairer's secant estimate alone misses the stick phases of the
//! paper's model at loose tolerances and small `eps` (see there).
//!
//! At DOP853's tolerances (`auto_tight`) a stiff span does not by itself pay for RODAS: its
//! order 4 needs many more steps than DOP853's order 8 at `rtol <= 1e-9`, and each costs a
//! Jacobian and an LU. A stability-limited explicit method sits at `|h lambda|` just beyond its
//! stability limit however stiff the problem is (the controller holds it there; HNW II,
//! Sec. IV.2), so `|h lambda|` cannot tell moderate from extreme stiffness, but the stiff
//! method's step at the tolerance can: when a span opens, one RODAS step of
//! [`HANDOVER_STEP_RATIO`] times DOP853's stability-limited step is attempted from the current
//! point, and RODAS takes over only if that step passes its error test. The probes are not
//! needed there: at tight tolerances DOP853 resolves the `tanh` layer and Hairer's secant
//! estimate sees the stiffness (on the Fig. 11 case at `eps = 1e-8`, `rtol = 1e-9`, it reads
//! 6.39 where the exact Jacobian gives 6.39).

use super::dop853::Dop853;
use super::driver::{Interrupt, Phase, Run};
use super::error::Failure;
use super::method::Method;
use super::options::Options;
use super::rodas::Rodas;
use super::solution::Status;
use super::stats::Stats;
use super::step::Tolerances;
use super::stepper::Stepper;
use super::stiffness::{tangent_h_lambda, NONSTIFF_RUN};
use super::system::System;

/// Accepted steps between two probes of the exact Jacobian in `auto`'s explicit phase while no
/// probe is positive. A probe costs about what 13 evaluations of the paper's model cost (the
/// dual-number Jacobian), a DOPRI5 step 6: every 50 steps adds about 4 % to a non-stiff run.
pub const PROBE_EVERY: u64 = 50;

/// How many times DOP853's stability-limited step a trial RODAS step must be to hand a stiff
/// span of `auto`'s DOP853 phase over to RODAS.
///
/// A RODAS step on the paper's 16-state model costs five evaluations, the dual-number Jacobian
/// (about 13 evaluations, see [`PROBE_EVERY`]), one LU and six solves, against DOP853's twelve
/// evaluations; measured, a RODAS step takes about 2.4 times a DOP853 step (Fig. 11 case at
/// `rtol = 1e-10`: 60 000 RODAS steps in 2.7 times the time of 54 000 DOP853 ones). RODAS pays
/// where its steps are longer than that ratio; the factor 10 leaves a margin of four for the
/// trial step not being typical of the span. There the two are far apart: on the Fig. 11 case
/// (`eps = 1e-4`) at `rtol = 1e-10` RODAS's steps are about twice DOP853's stability-limited
/// ones, at `eps = 1e-8` and `rtol = 1e-9` 30 000 times.
pub const HANDOVER_STEP_RATIO: f64 = 10.0;

impl<S: System + ?Sized> Run<'_, S> {
    /// A whole run with one method, its controller set up from `control`.
    pub(super) fn whole<M: Stepper>(
        &mut self,
        control: &Options,
        interrupt: Interrupt<'_>,
    ) -> Result<Status, Failure> {
        let mut m = M::new(self.sys.dim());
        let h = self.begin(&mut m)?;
        match self.integrate(&mut m, M::controller(control), h, false, interrupt) {
            Phase::Done(outcome) => outcome,
            Phase::Stiff { .. } | Phase::NonStiff { .. } => {
                unreachable!("no switch was asked for")
            }
        }
    }

    /// `method = auto` at DOPRI5's tolerances: the explicit method `m` until the stiffness test
    /// opens a stiff span, then RODAS from there until the stiff stretch ends
    /// (`rodas/handback.rs`), then `m` again, and so on to the end (see [`Method::Auto`]). Each
    /// phase uses its own method's reference step-control parameters, with a fresh controller.
    pub(super) fn auto<M: Stepper>(
        &mut self,
        m: &mut M,
        interrupt: Interrupt<'_>,
    ) -> Result<Status, Failure> {
        let opts = self.opts;
        let mut h = self.begin(m)?;
        let explicit = opts.with_step_control_of(M::METHOD);
        let switch = opts.stiffness_interval > 0;
        let n = self.sys.dim();
        let mut probed = Probed::around(std::mem::replace(m, M::new(n)), n);
        let mut rodas = Rodas::new(n);
        let outcome = loop {
            let ctrl = M::controller(&explicit);
            let h_explicit = match self.integrate(&mut probed, ctrl, h, switch, &mut *interrupt) {
                Phase::Done(outcome) => break outcome,
                Phase::Stiff { h } => h,
                Phase::NonStiff { .. } => unreachable!("an explicit method does not hand back"),
            };
            // The explicit method's f at the current point is RODAS's first f0: no evaluation;
            // its Jacobian is evaluated afresh.
            rodas.f0_mut().copy_from_slice(probed.f0());
            rodas.restart();
            match self.rodas_phase(&mut rodas, &mut probed, h_explicit, &mut *interrupt) {
                Ok(h_next) => h = h_next,
                Err(outcome) => break outcome,
            }
        };
        *m = probed.inner;
        outcome
    }

    /// `method = auto` at DOP853's tolerances: DOP853, handing over to RODAS at the opening of
    /// a stiff span only where a trial RODAS step [`HANDOVER_STEP_RATIO`] times DOP853's step
    /// passes (see the module docs), else DOP853 goes on through the span; RODAS hands the run
    /// back to DOP853 where the stiff stretch ends, as in [`Run::auto`].
    ///
    /// Continuing DOP853 after a declined handover gives it a fresh controller: `dop853.f`'s
    /// step control has `beta = 0` (no memory of earlier errors) and the last step was
    /// accepted, so the fresh controller decides exactly as the old one would have.
    pub(super) fn auto_tight(&mut self, interrupt: Interrupt<'_>) -> Result<Status, Failure> {
        let opts = self.opts;
        let n = self.sys.dim();
        let mut m = Dop853::new(n);
        let mut h = self.begin(&mut m)?;
        let explicit = opts.with_step_control_of(Method::Dop853);
        let switch = opts.stiffness_interval > 0;
        let mut rodas = Rodas::new(n);
        loop {
            let ctrl = Dop853::controller(&explicit);
            let h_explicit = match self.integrate(&mut m, ctrl, h, switch, &mut *interrupt) {
                Phase::Done(outcome) => return outcome,
                Phase::Stiff { h } => h,
                Phase::NonStiff { .. } => unreachable!("an explicit method does not hand back"),
            };
            let Some(h_stiff) = self.rodas_pays(&mut rodas, m.f0(), h_explicit) else {
                h = h_explicit;
                continue;
            };
            match self.rodas_phase(&mut rodas, &mut m, h_stiff, &mut *interrupt) {
                Ok(h_next) => h = h_next,
                Err(outcome) => return outcome,
            }
        }
    }

    /// The trial of [`Run::auto_tight`]: from the current point, whose derivative is `f0`, one
    /// RODAS attempt of [`HANDOVER_STEP_RATIO`] times the explicit method's next step
    /// `h_explicit`. Returns the trial step if it passes RODAS's error test, `None` if not or
    /// if the span's end, `max_step` or the system's step limit leave no room for it (RODAS
    /// could then save fewer than that many explicit steps). The attempt's work is counted; its
    /// `f0` and Jacobian are those of RODAS's first step if it takes over.
    fn rodas_pays(&mut self, rodas: &mut Rodas, f0: &[f64], h_explicit: f64) -> Option<f64> {
        let h = HANDOVER_STEP_RATIO * h_explicit;
        let room = (self.t_end - self.t) * self.dir;
        let cap = self.h_max.min(self.sys.max_step_hint(self.t, &self.y, h));
        if h.abs() > room || h.abs() > cap {
            return None;
        }
        rodas.f0_mut().copy_from_slice(f0);
        // A new point: the Jacobian of an earlier trial is stale.
        rodas.restart();
        let err = rodas.attempt(self.sys, self.t, &self.y, h, &self.tol, &mut self.stats);
        (err <= 1.0).then_some(h)
    }

    /// RODAS from the current point with first step `h`, `rodas` holding `f` at the current
    /// point (and possibly its Jacobian), taking over from the explicit method `m`: to the end
    /// (`Err` with the run's outcome) or, when `m`'s stiffness test is on and the tolerances are
    /// at most [`super::method::AUTO_HANDBACK_RTOL`], until RODAS hands the run back
    /// (`rodas/handback.rs`): then `Ok` with the next step, `m` holding `f` at the current
    /// point. The explicit method's stiff span ends here (its steps are no longer limited by
    /// stability); the first switch and every handback are recorded in the statistics.
    fn rodas_phase<M: Stepper>(
        &mut self,
        rodas: &mut Rodas,
        m: &mut M,
        h: f64,
        interrupt: Interrupt<'_>,
    ) -> Result<f64, Result<Status, Failure>> {
        self.stats.switched_at.get_or_insert(self.t);
        self.spans.close_at_handover();
        let hand_back =
            self.opts.stiffness_interval > 0 && Method::auto_hands_back(&self.opts.rtol);
        match M::STIFF_LIMIT {
            Some(limit) if hand_back => rodas.watch(limit),
            _ => rodas.unwatch(),
        }
        let stiff = self.opts.with_step_control_of(Method::Rodas);
        match self.integrate(rodas, Rodas::controller(&stiff), h, false, interrupt) {
            Phase::Done(outcome) => Err(outcome),
            Phase::NonStiff { h } => {
                self.stats.n_handbacks += 1;
                let f0 = rodas.f0_at(self.sys, self.t, &self.y, &mut self.stats);
                m.f0_mut().copy_from_slice(f0);
                Ok(h)
            }
            Phase::Stiff { .. } => unreachable!("RODAS does not test for stiffness"),
        }
    }
}

/// An explicit method whose stiffness estimate is sharpened by probes of the exact Jacobian (see
/// the module docs). Everything else is the method's own.
///
/// The probes' Jacobians are not counted in `n_jac`, which counts the stiff method's work.
pub(crate) struct Probed<M> {
    inner: M,
    jac: Vec<f64>,
    v: Vec<f64>,
    w: Vec<f64>,
    /// Accepted steps since the last probe.
    since: u64,
    /// Consecutive negative probes left before probing every step stops (0: not suspicious).
    suspicious: u32,
    /// Whether the system gave a Jacobian at the last probe (else probing stops).
    has_jacobian: bool,
}

impl<M: Stepper> Probed<M> {
    fn around(inner: M, n: usize) -> Self {
        Self {
            inner,
            jac: vec![0.0; n * n],
            v: vec![0.0; n],
            w: vec![0.0; n],
            since: 0,
            suspicious: 0,
            has_jacobian: true,
        }
    }

    /// The tangent estimate at the end of the accepted step, or `None`.
    fn probe<S: System + ?Sized>(&mut self, sys: &S, t_new: f64, h: f64) -> Option<f64> {
        let f_new = self.inner.f_new()?;
        if !sys.jacobian(t_new, self.inner.y_new(), &mut self.jac) {
            self.has_jacobian = false;
            return None;
        }
        for ((v, a), b) in self.v.iter_mut().zip(f_new).zip(self.inner.f0()) {
            *v = a - b;
        }
        tangent_h_lambda(h, &self.jac, &mut self.v, &mut self.w)
    }
}

impl<M: Stepper> Stepper for Probed<M> {
    type Segment = M::Segment;
    type Control = M::Control;

    const METHOD: Method = M::METHOD;
    const ORDER: u32 = M::ORDER;
    const STIFF_LIMIT: Option<f64> = M::STIFF_LIMIT;
    const LAND_ON_SWITCHES: bool = M::LAND_ON_SWITCHES;

    fn new(n: usize) -> Self {
        Self::around(M::new(n), n)
    }

    fn controller(opts: &Options) -> Self::Control {
        M::controller(opts)
    }

    fn f0(&self) -> &[f64] {
        self.inner.f0()
    }

    fn f0_mut(&mut self) -> &mut [f64] {
        self.inner.f0_mut()
    }

    fn attempt<S: System + ?Sized>(
        &mut self,
        sys: &S,
        t: f64,
        y: &[f64],
        h: f64,
        tol: &Tolerances,
        stats: &mut Stats,
    ) -> f64 {
        self.inner.attempt(sys, t, y, h, tol, stats)
    }

    fn accept<S: System + ?Sized>(
        &mut self,
        sys: &S,
        t: f64,
        h: f64,
        want_h_lambda: bool,
        stats: &mut Stats,
    ) -> Option<f64> {
        let secant = self.inner.accept(sys, t, h, want_h_lambda, stats)?;
        let limit = M::STIFF_LIMIT?;
        self.since += 1;
        if !self.has_jacobian || (self.suspicious == 0 && self.since < PROBE_EVERY) {
            return Some(secant);
        }
        self.since = 0;
        let Some(tangent) = self.probe(sys, t + h, h) else {
            return Some(secant);
        };
        if tangent > limit {
            // Probe every step from here, as Hairer tests every step once a test was positive,
            // so that the driver's span bookkeeping sees the consecutive stiff steps.
            self.suspicious = NONSTIFF_RUN;
        } else {
            self.suspicious = self.suspicious.saturating_sub(1);
        }
        Some(secant.max(tangent))
    }

    fn y_new(&self) -> &[f64] {
        self.inner.y_new()
    }

    fn f_new(&self) -> Option<&[f64]> {
        self.inner.f_new()
    }

    fn build_segment(&mut self, t: f64, y: &[f64], h: f64, accepted: bool) {
        self.inner.build_segment(t, y, h, accepted)
    }

    fn segment_complete(&self) -> bool {
        self.inner.segment_complete()
    }

    fn complete_segment<S: System + ?Sized>(&mut self, sys: &S, y: &[f64], stats: &mut Stats) {
        self.inner.complete_segment(sys, y, stats)
    }

    fn segment(&self) -> &Self::Segment {
        self.inner.segment()
    }

    fn advance(&mut self) {
        self.inner.advance()
    }

    fn restart(&mut self) {
        self.inner.restart()
    }
}

//! The phases of a run: one method from start to end, or `auto`'s explicit phase followed by
//! RODAS from the point where the stiffness test opened a stiff span (see [`Method::Auto`]).
//! Both phases share the run's state (`Run`): output, events, dense output and statistics
//! continue across the switch, and RODAS starts from the explicit method's last `f(t, y)`.
//!
//! In `auto`'s explicit phase the stiffness test is sharpened by [`Probed`]: where the system
//! has an exact Jacobian, every [`PROBE_EVERY`]-th accepted step (and every step while a probe
//! is positive) also gets the tangent estimate of `|h lambda|`
//! ([`super::stiffness::tangent_h_lambda`]), and the step counts as stiff if either estimate is
//! beyond the stability limit. Hairer's secant estimate alone misses the stick phases of the
//! paper's model at loose tolerances and small `eps` (see there).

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
            Phase::Stiff { .. } => unreachable!("no switch was asked for"),
        }
    }

    /// `method = auto` at DOPRI5's tolerances: the explicit method `m` until the stiffness test
    /// opens a stiff span, then RODAS from there to the end (see [`Method::Auto`]). Each phase
    /// uses its own method's reference step-control parameters.
    pub(super) fn auto<M: Stepper>(
        &mut self,
        m: &mut M,
        interrupt: Interrupt<'_>,
    ) -> Result<Status, Failure> {
        let opts = self.opts;
        let h = self.begin(m)?;
        let explicit = opts.with_step_control_of(M::METHOD);
        let switch = opts.stiffness_interval > 0;
        let n = self.sys.dim();
        let mut probed = Probed::around(std::mem::replace(m, M::new(n)), n);
        let phase = self.integrate(
            &mut probed,
            M::controller(&explicit),
            h,
            switch,
            &mut *interrupt,
        );
        *m = probed.inner;
        let h = match phase {
            Phase::Done(outcome) => return outcome,
            Phase::Stiff { h } => h,
        };
        self.stats.switched_at = Some(self.t);
        let mut rodas = Rodas::new(self.sys.dim());
        // The explicit method's f at the current point is RODAS's first f0: no evaluation.
        rodas.f0_mut().copy_from_slice(m.f0());
        let stiff = opts.with_step_control_of(Method::Rodas);
        match self.integrate(&mut rodas, Rodas::controller(&stiff), h, false, interrupt) {
            Phase::Done(outcome) => outcome,
            Phase::Stiff { .. } => unreachable!("no switch was asked for"),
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

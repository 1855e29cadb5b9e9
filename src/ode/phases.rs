//! The phases of a run: one method from start to end, or `auto`'s explicit phase followed by
//! RODAS from the point where the stiffness test opened a stiff span (see [`Method::Auto`]).
//! Both phases share the run's state (`Run`): output, events, dense output and statistics
//! continue across the switch, and RODAS starts from the explicit method's last `f(t, y)`.

use super::driver::{Interrupt, Phase, Run};
use super::error::Failure;
use super::method::Method;
use super::options::Options;
use super::rodas::Rodas;
use super::solution::Status;
use super::stepper::Stepper;
use super::system::System;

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
        let h = match self.integrate(m, M::controller(&explicit), h, switch, &mut *interrupt) {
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

//! Where a run was held back by stiffness: the time spans in which an explicit method's step was
//! limited by stability rather than accuracy, and the number of steps taken there.
//!
//! Hairer's test ([`super::stiffness`]) answers "is the problem stiff?" once per thousand steps,
//! as `dopri5.f` does; a user who asks "where, and how much did it cost?" needs the test on every
//! accepted step, which for an explicit Runge-Kutta method costs no evaluation (the two points
//! it compares are stages of the step). The same hysteresis as Hairer's counters (`IASTI`,
//! `NONSTI`) decides the spans: a span opens at the [`STIFF_RUN`]-th step with `|h lambda|`
//! beyond the method's stability limit since the last [`NONSTIFF_RUN`] consecutive steps below it
//! (it starts at the first of those stiff steps), and closes after [`NONSTIFF_RUN`] consecutive
//! steps below the limit (it ends with the last step beyond it). Isolated steps below the limit
//! do not interrupt a span: at loose tolerances a stability-limited explicit method alternates
//! between steps just beyond and just within its stability boundary. A span that reopens within
//! [`NONSTIFF_RUN`] steps of the one before continues it (the spans are merged). For the paper's
//! `tanh(v/eps)` model the spans are the stick phases, where the friction slope `mu N / eps`
//! pins the step at `3.3 eps M / (mu N)` (HNW II, Sec. IV.2).
//!
//! `n_stiff_steps` counts the accepted steps beyond the limit inside the spans: the steps a stiff
//! method would not have needed.

use super::stiffness::{NONSTIFF_RUN, STIFF_RUN};

/// The span bookkeeping of one run.
#[derive(Debug, Clone, Default)]
pub struct StiffSpans {
    /// Steps beyond the limit since the last reset, before a span opened (`IASTI`).
    positive: u32,
    /// Start of the first of them, and its number among the observed steps.
    run_start: f64,
    run_start_step: u64,
    /// Accepted steps observed so far.
    observed: u64,
    /// Number of the step that closed the last span.
    closed_at_step: Option<u64>,
    /// Consecutive steps below the limit (`NONSTI`).
    negative: u32,
    /// Start of the open span, if one is open.
    open: Option<f64>,
    /// End of the last step beyond the limit.
    last_positive_end: f64,
    /// Closed spans, in the direction of integration.
    spans: Vec<(f64, f64)>,
    /// Accepted steps beyond the limit inside spans.
    n_stiff_steps: u64,
}

impl StiffSpans {
    /// Records the accepted step `[t0, t1]`, `stiff` if its `|h lambda|` was beyond the limit.
    /// Returns `true` when this step opened a span.
    pub fn observe(&mut self, t0: f64, t1: f64, stiff: bool) -> bool {
        self.observed += 1;
        match (self.open, stiff) {
            (None, true) => {
                if self.positive == 0 {
                    self.run_start = t0;
                    self.run_start_step = self.observed;
                }
                self.positive += 1;
                self.negative = 0;
                self.last_positive_end = t1;
                if self.positive == STIFF_RUN {
                    self.n_stiff_steps += u64::from(STIFF_RUN);
                    self.positive = 0;
                    let gap = self
                        .closed_at_step
                        .map(|c| self.run_start_step.saturating_sub(c));
                    if gap.is_some_and(|g| g <= u64::from(NONSTIFF_RUN)) {
                        // A brief interruption: continue the last span.
                        let (start, _) = self.spans.pop().expect("a span was closed");
                        self.open = Some(start);
                        return false;
                    }
                    self.open = Some(self.run_start);
                    return true;
                }
            }
            (None, false) => {
                self.negative += 1;
                if self.negative == NONSTIFF_RUN {
                    self.positive = 0;
                    self.negative = 0;
                }
            }
            (Some(_), true) => {
                self.negative = 0;
                self.n_stiff_steps += 1;
                self.last_positive_end = t1;
            }
            (Some(_), false) => {
                self.negative += 1;
                if self.negative == NONSTIFF_RUN {
                    self.close();
                }
            }
        }
        false
    }

    /// Closes the open span, if any, at the end of its last stiff step (the end of the run).
    pub fn close(&mut self) {
        if let Some(start) = self.open.take() {
            self.closed_at_step = Some(self.observed);
            let end = self.last_positive_end;
            // Spans that touch (a restart in between) are one span.
            match self.spans.last_mut() {
                Some(last) if last.1 == start => last.1 = end,
                _ => self.spans.push((start, end)),
            }
        }
        self.negative = 0;
        self.positive = 0;
    }

    /// Closes the open span, if any, where a stiff method takes over: the explicit method's
    /// next span, when the run is handed back to it, is a span of its own, however few steps
    /// it took in between (the steps of the stiff method are not observed, so by the count of
    /// observed steps the next span would otherwise continue this one, and the continued span
    /// would not report its opening: `auto` would not hand over again).
    pub fn close_at_handover(&mut self) {
        self.close();
        self.closed_at_step = None;
    }

    /// Whether a span is open.
    pub fn is_open(&self) -> bool {
        self.open.is_some()
    }

    /// The closed spans `(t_start, t_end)`.
    pub fn spans(&self) -> &[(f64, f64)] {
        &self.spans
    }

    /// Accepted steps beyond the stability limit inside the spans.
    pub fn n_stiff_steps(&self) -> u64 {
        self.n_stiff_steps
    }

    /// The closed spans, consuming the bookkeeping (call [`StiffSpans::close`] first).
    pub fn into_spans(self) -> Vec<(f64, f64)> {
        self.spans
    }
}

#[cfg(test)]
mod tests {
    use super::StiffSpans;
    use crate::ode::stiffness::{NONSTIFF_RUN, STIFF_RUN};

    /// Observes `n` steps of length 1 from `*t`, all stiff or all not; returns whether one of
    /// them opened a span.
    fn steps(spans: &mut StiffSpans, t: &mut f64, n: u32, stiff: bool) -> bool {
        let mut opened = false;
        for _ in 0..n {
            opened |= spans.observe(*t, *t + 1.0, stiff);
            *t += 1.0;
        }
        opened
    }

    #[test]
    fn a_span_reopened_within_the_hysteresis_continues_the_last_one() {
        let (mut spans, mut t) = (StiffSpans::default(), 0.0);
        assert!(steps(&mut spans, &mut t, STIFF_RUN, true));
        assert!(!steps(&mut spans, &mut t, NONSTIFF_RUN, false));
        assert!(!spans.is_open());
        // Stiff again right away: the same span goes on, and no opening is reported.
        assert!(!steps(&mut spans, &mut t, STIFF_RUN, true));
        assert!(spans.is_open());
        spans.close();
        assert_eq!(spans.spans(), &[(0.0, 36.0)]);
    }

    #[test]
    fn after_a_handover_the_next_span_is_new_and_reports_its_opening() {
        let (mut spans, mut t) = (StiffSpans::default(), 0.0);
        assert!(steps(&mut spans, &mut t, STIFF_RUN, true));
        // The stiff method takes over at t = 15 and hands back at t = 100, after which the
        // explicit method meets the next stiff stretch within a few steps.
        spans.close_at_handover();
        t = 100.0;
        assert!(!steps(&mut spans, &mut t, 2, false));
        assert!(steps(&mut spans, &mut t, STIFF_RUN, true));
        spans.close();
        assert_eq!(spans.spans(), &[(0.0, 15.0), (102.0, 117.0)]);
        assert_eq!(spans.n_stiff_steps(), 2 * u64::from(STIFF_RUN));
    }
}

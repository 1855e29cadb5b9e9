//! Counters of one integration, as `dopri5.f` reports them in `IWORK(17..20)`, plus the stiffness
//! test's verdicts.

use std::fmt;

/// Work counters of one run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stats {
    /// Right-hand-side evaluations (`NFCN`), including those of the initial-step selection.
    pub n_rhs: u64,
    /// Steps attempted (`NSTEP`), accepted or rejected.
    pub n_steps: u64,
    /// Accepted steps (`NACCPT`).
    pub n_accepted: u64,
    /// Rejected steps (`NREJCT`); as in `dopri5.f`, rejections before the first accepted step are
    /// not counted.
    pub n_rejected: u64,
    /// Times Hairer's stiffness test reported the problem as stiff (15 positive tests in a row).
    pub n_stiff: u64,
    /// Time at which the stiffness test first fired, if it did.
    pub stiff_at: Option<f64>,
    /// Restarts at a switching surface of the right-hand side (contact loss or regain, ...).
    pub n_switches: u64,
}

impl fmt::Display for Stats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "rhs={} steps={} accepted={} rejected={} switches={} stiff={}",
            self.n_rhs,
            self.n_steps,
            self.n_accepted,
            self.n_rejected,
            self.n_switches,
            self.n_stiff
        )?;
        if let Some(t) = self.stiff_at {
            write!(f, " (first at t={t})")?;
        }
        Ok(())
    }
}

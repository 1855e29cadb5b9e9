//! Counters of one integration, as `dopri5.f` reports them in `IWORK(17..20)` (and `rodas.f` in
//! `IWORK(14..20)`), plus the stiffness test's verdicts and which method did the work.

use std::fmt;

use super::method::Method;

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
    /// Jacobian evaluations (`NJAC` of `rodas.f`; exact or by finite differences).
    pub n_jac: u64,
    /// LU decompositions of `I/(h gamma) - J` (`NDEC` of `rodas.f`).
    pub n_lu: u64,
    /// Accepted steps of an explicit method whose `|h lambda|` was beyond its stability limit,
    /// inside the stiff spans of [`crate::ode::Solution::stiff_spans`].
    pub n_stiff_steps: u64,
    /// The method the run started with ([`Method::Auto`] is resolved to the one it chose).
    pub method: Method,
    /// With [`Method::Auto`]: the time from which a Rosenbrock method (RODAS or Rodas5P) first
    /// took over, if it did.
    pub switched_at: Option<f64>,
    /// With [`Method::Auto`]: how many times the Rosenbrock method handed the run back to the
    /// explicit method at the end of a stiff stretch.
    pub n_handbacks: u64,
}

impl fmt::Display for Stats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} rhs={} steps={} accepted={} rejected={} switches={} stiff={}",
            self.method,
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
        if self.n_stiff_steps > 0 {
            write!(f, " stiff_steps={}", self.n_stiff_steps)?;
        }
        if self.n_jac > 0 || self.n_lu > 0 {
            write!(f, " jac={} lu={}", self.n_jac, self.n_lu)?;
        }
        if let Some(t) = self.switched_at {
            write!(f, " (rosenbrock from t={t}")?;
            if self.n_handbacks > 0 {
                write!(f, ", handed back {} times", self.n_handbacks)?;
            }
            write!(f, ")")?;
        }
        Ok(())
    }
}

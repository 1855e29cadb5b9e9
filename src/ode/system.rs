//! The `System` trait: everything the integrator needs to know about an ODE `y' = f(t, y)`.
//!
//! The integrator is generic over this trait and never sees what the components mean. Besides the
//! right-hand side a system may declare *switching functions*, scalar functions of the state whose
//! sign change marks a place where `f` stops being smooth (for the paper's model: the normal
//! forces `N_i` of Eq. (3), where friction is switched on or off). The driver locates their zeros
//! on the dense output and restarts the method there instead of stepping blindly across the kink,
//! which would cost order and many rejected steps (HNW I, Sec. II.6, "discontinuous equations").

/// An ordinary differential equation `y' = f(t, y)` of fixed dimension.
pub trait System {
    /// Number of state components `n`.
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dydt`; both slices have length [`System::dim`].
    ///
    /// Must not allocate: it is called six times per step.
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]);

    /// Number of switching functions (surfaces where `f` is not smooth). Default: none.
    fn n_switches(&self) -> usize {
        0
    }

    /// Writes the switching-function values at `(t, y)` into `out` (length [`System::n_switches`]).
    fn switches(&self, _t: f64, _y: &[f64], _out: &mut [f64]) {}

    /// Checks that `(t, y)` is an admissible state, one where `f` is defined.
    ///
    /// Returns a message describing the singularity (for example a pendulum spring of zero
    /// length) when it is not. Called after every accepted step so that a run ends with a clear
    /// reason instead of drifting into NaNs or a step-size underflow. Default: always admissible.
    fn check_state(&self, _t: f64, _y: &[f64]) -> Result<(), String> {
        Ok(())
    }
}

/// Blanket impl so that `&S` can be passed wherever a `System` is expected.
impl<S: System + ?Sized> System for &S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        (**self).rhs(t, y, dydt)
    }
    fn n_switches(&self) -> usize {
        (**self).n_switches()
    }
    fn switches(&self, t: f64, y: &[f64], out: &mut [f64]) {
        (**self).switches(t, y, out)
    }
    fn check_state(&self, t: f64, y: &[f64]) -> Result<(), String> {
        (**self).check_state(t, y)
    }
}

//! stickslip: two coupled oscillators on a moving belt with stick-slip friction, rotating pressing
//! bodies and spring pendulums repelled by Coulomb-like forces (the paper's Eq. (1)-(5)).
//!
//! * [`ode`]: a generic adaptive Dormand-Prince 5(4) integrator with dense output and events,
//!   following Hairer's DOPRI5; it knows nothing of the model.
//! * [`model`]: the paper's equations of motion, parameters, observables and energies.
//! * [`simulate`]: the model run by the integrator, with events addressed by name.
//! * `python` (feature `python`): the thin pyo3 binding that maturin builds into `stickslip._core`.

pub mod model;
pub mod ode;
pub mod simulate;

#[cfg(feature = "python")]
mod python;

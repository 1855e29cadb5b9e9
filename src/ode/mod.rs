//! A generic adaptive Dormand-Prince 5(4) integrator with dense output, events and restarts at
//! switching surfaces, after Hairer's `dopri5.f` (Hairer, Norsett & Wanner, *Solving Ordinary
//! Differential Equations I*, 2nd ed., Springer 1993, Sec. II.4-II.6). It knows nothing of the
//! paper's model: anything implementing [`System`] can be integrated.

pub mod controller;
pub mod dense;
pub mod dopri5;
pub mod error;
pub mod events;
pub mod hinit;
pub mod options;
pub mod root;
pub mod solution;
pub mod stats;
pub mod step;
pub mod stiffness;
pub mod system;
pub mod tableau;

pub use dense::{DenseOutput, DenseSegment};
pub use dopri5::{solve, Interrupt};
pub use error::{Failure, FailureKind, InputError, OptionsError};
pub use events::{Direction, Event};
pub use options::Options;
pub use solution::{EventRecord, Output, Solution, Status};
pub use stats::Stats;
pub use system::System;
pub use tableau::{Tableau, DOPRI5};

//! [`StickSlip`], the paper's model as an ODE system for the generic integrator.
//!
//! It plugs the right-hand side of Eq. (1) into [`crate::ode::System`] and tells the integrator
//! about the model's non-smooth places and singularities: the normal forces `N_1`, `N_2` are
//! switching functions because the unit step `1(N_i)` of Eq. (2) turns friction on and off at their
//! zeros, and a state with a zero-length pendulum spring (`l_i0 + dx_i -> 0`, where Eq. (1)
//! divides by the pendulum length) or a bob on its repelling body (`r_i -> 0`, where Eq. (5)
//! diverges) ends the run with a message instead of NaNs.

use super::forces::{normal_forces, normal_forces_with_rates};
use super::jacobian::jacobian;
use super::params::{ParamError, Params};
use super::rhs::rhs;
use super::state::{DX1, DX2, N_STATES, PHI1, PHI2, STATE_NAMES, X1, X2};
use crate::ode::System;

/// Relative threshold below which a pendulum length `l_i0 + dx_i` (relative to `l_i0`) or a
/// distance `r_i` (relative to `L_i`) counts as having reached zero.
pub const SINGULAR_FRACTION: f64 = 1e-6;

/// The two coupled stick-slip oscillators with spring pendulums of Eq. (1)-(5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickSlip {
    /// The model parameters. Construct through [`StickSlip::new`] to have them validated.
    pub params: Params,
}

impl StickSlip {
    /// The system with validated parameters.
    ///
    /// # Errors
    ///
    /// The [`ParamError`] of [`Params::validate`], naming the first invalid field.
    pub fn new(params: Params) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }
}

impl Default for StickSlip {
    /// The system with the paper's Section 2 parameters.
    fn default() -> Self {
        Self {
            params: Params::default(),
        }
    }
}

impl System for StickSlip {
    fn dim(&self) -> usize {
        N_STATES
    }

    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        // The model is autonomous: the belt moves at constant speed.
        rhs(&self.params, y, dydt);
    }

    /// Two switching functions, the normal forces `[N1, N2]` whose zeros switch friction.
    fn n_switches(&self) -> usize {
        2
    }

    fn switches(&self, _t: f64, y: &[f64], out: &mut [f64]) {
        out[..2].copy_from_slice(&normal_forces(&self.params, y));
    }

    /// The normal forces with their time derivatives, so that the integrator can screen each
    /// step for a contact change from its ends ([`normal_forces_with_rates`]).
    fn switches_with_rates(
        &self,
        _t: f64,
        y: &[f64],
        f: &[f64],
        values: &mut [f64],
        rates: &mut [f64],
    ) -> bool {
        let (n, dn) = normal_forces_with_rates(&self.params, y, f);
        values[..2].copy_from_slice(&n);
        rates[..2].copy_from_slice(&dn);
        true
    }

    /// The exact Jacobian of Eq. (1) by dual numbers ([`crate::model::jacobian()`]), for the
    /// stiff method.
    fn jacobian(&self, _t: f64, y: &[f64], jac: &mut [f64]) -> bool {
        let Ok(y) = <&[f64; N_STATES]>::try_from(y) else {
            return false;
        };
        let mut rows = [[0.0; N_STATES]; N_STATES];
        jacobian(&self.params, y, &mut rows);
        for (dst, row) in jac.chunks_exact_mut(N_STATES).zip(&rows) {
            dst.copy_from_slice(row);
        }
        true
    }

    /// Zero: the model is autonomous (the belt moves at constant speed).
    fn time_derivative(&self, _t: f64, _y: &[f64], dfdt: &mut [f64]) -> bool {
        dfdt.fill(0.0);
        true
    }

    fn check_state(&self, _t: f64, y: &[f64]) -> Result<(), String> {
        admissible(&self.params, y)
    }
}

/// Whether `y` is a state where Eq. (1)-(5) are defined, whatever the friction law: finite, both
/// pendulum springs of non-zero length, and no bob on its repelling body. `Err` describes the
/// singularity (the time is not repeated: the integrator's failure message states it).
pub fn admissible(p: &Params, y: &[f64]) -> Result<(), String> {
    // Non-finite values first: every comparison below would be false for NaN.
    if let Some((i, v)) = y.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        let name = STATE_NAMES.get(i).copied().unwrap_or("?");
        return Err(format!("state component {name} became non-finite ({v})"));
    }
    let springs = [(1, p.l10, y[DX1]), (2, p.l20, y[DX2])];
    for (i, l0, dx) in springs {
        let length = l0 + dx;
        if length <= SINGULAR_FRACTION * l0 {
            return Err(format!(
                "pendulum {i} spring length l{i}0 + dx{i} = {length:e} m reached zero"
            ));
        }
    }
    // Called after every accepted step: compute only the two distances r_i of Eq. (5), not
    // the full set of forces, and only where a repelling body acts at all.
    let bobs = [
        (1, p.kappa1, y[X1], y[PHI1], p.l10 + y[DX1], p.L1),
        (2, p.kappa2, y[X2], y[PHI2], p.l20 + y[DX2], p.L2),
    ];
    for (i, kappa, x, phi, rho, depth) in bobs {
        if kappa == 0.0 {
            continue;
        }
        // The bob hangs at distance rho from its pivot (x, 0) and the body sits at (0, -depth),
        // so r >= |D - rho| with D = |(x, depth)| (triangle inequality): far from the body
        // (every step of most runs) that settles it without the sine and cosine of phi, and in
        // squares without a square root. The factor 2 keeps the bound's own rounding from
        // deciding a case at the threshold.
        let (d2, gap) = (x * x + depth * depth, 2.0 * SINGULAR_FRACTION * depth);
        if d2 > (rho + gap) * (rho + gap) || (rho > gap && d2 < (rho - gap) * (rho - gap)) {
            continue;
        }
        let (sin, cos) = phi.sin_cos();
        let r = (x + rho * sin).hypot(depth - rho * cos);
        if r <= SINGULAR_FRACTION * depth {
            return Err(format!(
                "bob {i} reached its repelling body (r{i} = {r:e} m, kappa{i} = {kappa})"
            ));
        }
    }
    Ok(())
}

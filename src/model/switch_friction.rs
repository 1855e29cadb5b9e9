//! [`SwitchFriction`], the paper's model with the exact sign in the friction law: the
//! event-driven ("switch") model of dry friction as a hybrid [`crate::ode::System`].
//!
//! Eq. (3) regularises `sign(v_rel)` by `tanh(v_rel / eps)`; this replaces it by the
//! set-valued law of Coulomb friction with the paper's velocity-weakening coefficient
//! `mu_k(v_rel) = mu_st / (1 + delta |v_rel|)`, resolved by a discrete mode per block
//! ([`BlockMode`]; Leine & Nijmeijer 2004, Ch. 4; Karnopp 1985):
//!
//! * slip (`s = +1` for slip+, `-1` for slip-): `F_fri = s mu_k N_i` with the sign fixed by the
//!   mode, so the right-hand side is smooth within the mode;
//! * stick: `x_i' = v_dr` held exactly, `x_i'' = 0`; friction supplies `F_req = -H_i`, with `H_i`
//!   the non-friction horizontal force of Eq. (1) on the block ([`Forces::block_forces`]); the
//!   pressing body and pendulum see the block moving uniformly;
//! * free (`N_i <= 0`, Eq. (2)): no friction.
//!
//! Transitions are the zeros of three switching functions per block, chosen per mode so that a
//! valid mode has all of them positive (index `3 (i - 1) + j` for block `i`):
//!
//! | mode   | `j = 0` | `j = 1`          | `j = 2`          |
//! |--------|---------|------------------|------------------|
//! | slip+  | `N_i`   | `v_rel`          | 1                |
//! | slip-  | `N_i`   | `-v_rel`         | 1                |
//! | stick  | `N_i`   | `mu_st N - F_req`| `mu_st N + F_req`|
//! | free   | `N_i`   | 1                | 1                |
//!
//! A slip function reaching zero puts the state exactly on `v_rel = 0` and resolves the mode
//! there ([`at_rest`]): stick if `|F_req| < mu_st N`, else slip in the direction of `F_req`
//! (through zero to the other sign, or back). A stick function reaching zero leaves in the
//! direction of `F_req`. `N_i` falling through zero frees the block; rising, it restores slip
//! with the sign of `v_rel` (or resolves at rest if `v_rel = 0`).
//!
//! Chattering guard: the driver detects a crossing only from a strictly signed value, so a new
//! mode must start with its functions positive, or at zero and moving away. Stick is entered
//! only strictly inside the friction cone (its functions start positive); slip after a stop or
//! a break-away starts at `v_rel = 0` exactly, and the force balance that chose its sign makes
//! `|v_rel|` grow from there; contact changes use the hysteresis "lose at `N <= 0`, regain at
//! `N >= 0`". None of these can be re-detected at the restart point.

use std::sync::atomic::{AtomicU8, Ordering};

use super::dual::Dual;
use super::energy;
use super::forces::{block_loads, kinetic_friction, BlockLoad, Forces};
use super::mode::{BlockMode, Mode};
use super::observables::Observable;
use super::params::{ParamError, Params};
use super::real::Real;
use super::rhs::rhs_given_blocks;
use super::state::{N_STATES, X1_DOT, X2_DOT};
use super::stick_slip::admissible;
use crate::ode::System;

/// Switching functions per block (see the module docs).
const SWITCHES_PER_BLOCK: usize = 3;

/// Index of each block's velocity in the state.
const X_DOT: [usize; 2] = [X1_DOT, X2_DOT];

/// The model of Eq. (1)-(5) with exact, event-driven stick-slip friction.
///
/// The modes of both blocks live in an atomic cell: the integrator takes the system by shared
/// reference, and named events read the mode (a friction force depends on it) from closures
/// that must be `Send + Sync`, which a `Cell` is not. The run is single-threaded, so relaxed
/// ordering suffices. Each run needs its own value: [`System::start`] resets the mode.
#[derive(Debug)]
pub struct SwitchFriction {
    /// The model parameters (`eps` is not used). Construct through [`SwitchFriction::new`].
    pub params: Params,
    mode: AtomicU8,
}

impl SwitchFriction {
    /// The system with validated parameters, both blocks slipping forwards until
    /// [`System::start`] looks at the initial state.
    ///
    /// # Errors
    ///
    /// The [`ParamError`] of [`Params::validate`], naming the first invalid field.
    pub fn new(params: Params) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            params,
            mode: AtomicU8::new(0),
        })
    }

    /// The current modes of both blocks.
    pub fn current_mode(&self) -> Mode {
        // Only `set_mode` writes the cell, always a valid code.
        Mode::from_code(u64::from(self.mode.load(Ordering::Relaxed)))
            .unwrap_or(Mode([BlockMode::SlipForward, BlockMode::SlipForward]))
    }

    /// Sets the modes of both blocks (the integrator does this through the hybrid hooks).
    pub fn set_mode(&self, mode: Mode) {
        // Codes are below 16 (Mode::code).
        self.mode.store(mode.code() as u8, Ordering::Relaxed);
    }

    /// An observable at state `y` in the current mode (see [`observable_in_mode`]).
    pub fn observable(&self, o: Observable, y: &[f64]) -> f64 {
        observable_in_mode(o, &self.params, y, self.current_mode())
    }
}

/// Static and kinetic limits of one block: `(mu_st, delta)`.
fn friction_law(p: &Params, block: usize) -> (f64, f64) {
    if block == 0 {
        (p.mu1_st, p.delta1)
    } else {
        (p.mu2_st, p.delta2)
    }
}

/// Friction force on block `block` (0 or 1) in mode `m`, given its normal force `N`, the
/// non-friction horizontal force `H` on it and `v_rel`.
#[inline]
fn block_friction<T: Real>(
    p: &Params,
    block: usize,
    m: BlockMode,
    normal: T,
    horizontal: T,
    v_rel: T,
) -> T {
    let (mu_st, delta) = friction_law(p, block);
    // With the sign s fixed by the mode, `s v_rel` is |v_rel| in the valid mode and smooth where
    // the last stages of a step overshoot the surface v_rel = 0.
    match m {
        BlockMode::SlipForward => kinetic_friction(normal, v_rel, mu_st, delta),
        BlockMode::SlipBackward => -kinetic_friction(normal, -v_rel, mu_st, delta),
        // The force that holds x_i'' = 0 (Eq. (1) with the block's acceleration zero).
        BlockMode::Stick => -horizontal,
        BlockMode::Free => T::constant(0.0),
    }
}

/// The right-hand side of Eq. (1) with the friction of mode `mode`, for any scalar type
/// ([`Real`]; [`crate::model::Dual`] numbers give the mode's exact Jacobian).
///
/// Blocks: `M_i x_i'' = H_i + Ffr_i`; a sticking block has `x_i'' = 0` exactly (its friction is
/// `-H_i`), so its velocity stays `v_dr` to the last bit. The rest is
/// [`rhs_given_blocks`], shared with the regularised model.
///
/// # Panics
///
/// If `y` or `dydt` has fewer than 16 components.
#[inline]
pub fn rhs_in_mode<T: Real>(p: &Params, mode: Mode, y: &[T], dydt: &mut [T]) {
    let f = Forces::frictionless(p, y);
    let h = f.block_forces();
    let normal = [f.N1, f.N2];
    let v_rel = [f.v_rel1, f.v_rel2];
    let mass = [p.M1, p.M2];
    let x_dd = [0, 1].map(|b| match mode.0[b] {
        BlockMode::Stick => T::constant(0.0),
        m => (h[b] + block_friction(p, b, m, normal[b], h[b], v_rel[b])) / mass[b],
    });
    rhs_given_blocks(p, y, &f, x_dd, dydt);
}

/// The friction forces `[Ffr1, Ffr2]` at state `y` in mode `mode`.
pub fn friction_forces(p: &Params, y: &[f64], mode: Mode) -> [f64; 2] {
    let loads = block_loads(p, y);
    [0, 1].map(|b| {
        let BlockLoad { normal, horizontal } = loads[b];
        block_friction(p, b, mode.0[b], normal, horizontal, p.v_dr - y[X_DOT[b]])
    })
}

/// An observable at state `y` in mode `mode`: the friction forces and the friction power use the
/// mode's friction, every other observable is the same as in the regularised model.
pub fn observable_in_mode(o: Observable, p: &Params, y: &[f64], mode: Mode) -> f64 {
    match o {
        Observable::Ffr1 => friction_forces(p, y, mode)[0],
        Observable::Ffr2 => friction_forces(p, y, mode)[1],
        Observable::PFric => energy::friction_power_of(y, friction_forces(p, y, mode)),
        _ => o.eval(p, y),
    }
}

/// The mode of block `block` at a state with `v_rel = 0`: stick strictly inside the friction
/// cone `|F_req| < mu_st N`, otherwise slip in the direction of `F_req` (the friction that would
/// be needed is more than the contact can give, so the block leaves the belt's speed on the
/// side where kinetic friction pulls; on the cone's boundary too, so that stick never starts on
/// a zero of its own switching functions).
pub fn at_rest(p: &Params, y: &[f64], block: usize) -> BlockMode {
    let load = block_loads(p, y)[block];
    let (mu_st, _) = friction_law(p, block);
    let limit = mu_st * load.normal;
    let required = -load.horizontal;
    if required.abs() < limit {
        BlockMode::Stick
    } else if required >= 0.0 {
        BlockMode::SlipForward
    } else {
        BlockMode::SlipBackward
    }
}

/// The mode of a block in contact with the belt at velocity `v_rel`: slip in its direction, or
/// [`at_rest`] when it is exactly zero.
fn in_contact(p: &Params, y: &[f64], block: usize, v_rel: f64) -> BlockMode {
    if v_rel > 0.0 {
        BlockMode::SlipForward
    } else if v_rel < 0.0 {
        BlockMode::SlipBackward
    } else {
        at_rest(p, y, block)
    }
}

impl System for SwitchFriction {
    fn dim(&self) -> usize {
        N_STATES
    }

    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        rhs_in_mode(&self.params, self.current_mode(), y, dydt);
    }

    fn n_switches(&self) -> usize {
        2 * SWITCHES_PER_BLOCK
    }

    fn switches(&self, _t: f64, y: &[f64], out: &mut [f64]) {
        let p = &self.params;
        let mode = self.current_mode();
        let loads = block_loads(p, y);
        for b in 0..2 {
            let load = loads[b];
            let v_rel = p.v_dr - y[X_DOT[b]];
            let (mu_st, _) = friction_law(p, b);
            let limit = mu_st * load.normal;
            let required = -load.horizontal;
            let (g1, g2) = match mode.0[b] {
                BlockMode::SlipForward => (v_rel, 1.0),
                BlockMode::SlipBackward => (-v_rel, 1.0),
                BlockMode::Stick => (limit - required, limit + required),
                BlockMode::Free => (1.0, 1.0),
            };
            let o = &mut out[SWITCHES_PER_BLOCK * b..SWITCHES_PER_BLOCK * (b + 1)];
            o[0] = load.normal;
            o[1] = g1;
            o[2] = g2;
        }
    }

    /// The initial mode from the initial state: free if `N_i <= 0` (Eq. (2)), else slip with the
    /// sign of `v_rel`, or [`at_rest`] when `v_rel = 0` (the paper's zero state has
    /// `v_rel = v_dr = 0.5`: slip+).
    fn start(&self, _t: f64, y: &mut [f64]) {
        let p = &self.params;
        let loads = block_loads(p, y);
        let mode = [0, 1].map(|b| {
            if loads[b].normal <= 0.0 {
                BlockMode::Free
            } else {
                in_contact(p, y, b, p.v_dr - y[X_DOT[b]])
            }
        });
        self.set_mode(Mode(mode));
    }

    fn on_switch(&self, index: usize, sign: i32, _t: f64, y: &mut [f64]) {
        let p = &self.params;
        let (b, j) = (index / SWITCHES_PER_BLOCK, index % SWITCHES_PER_BLOCK);
        let mut mode = self.current_mode();
        let old = mode.0[b];
        // Only a function falling to zero ends its mode; a rising one is a function that started
        // on the far side and has come back (the mode was right all along). Free mode's N rises
        // on contact regain.
        let new = match (j, old) {
            (0, BlockMode::Free) if sign > 0 => in_contact(p, y, b, p.v_dr - y[X_DOT[b]]),
            (0, BlockMode::Free) => old,
            (0, _) if sign < 0 => BlockMode::Free,
            (1, BlockMode::SlipForward | BlockMode::SlipBackward) if sign < 0 => {
                // v_rel = 0 was crossed a hair ago: put the state on the surface, so that
                // whatever follows starts exactly there (stick holds it; slip leaves it).
                y[X_DOT[b]] = p.v_dr;
                at_rest(p, y, b)
            }
            (1 | 2, BlockMode::Stick) if sign < 0 => at_rest(p, y, b),
            _ => old,
        };
        mode.0[b] = new;
        self.set_mode(mode);
    }

    fn mode(&self) -> u64 {
        self.current_mode().code()
    }

    /// The exact Jacobian of the current mode's right-hand side, by dual numbers (for stiff
    /// methods; the switch model itself is not stiff).
    fn jacobian(&self, _t: f64, y: &[f64], jac: &mut [f64]) -> bool {
        let yd: [Dual<N_STATES>; N_STATES] = std::array::from_fn(|j| Dual::variable(y[j], j));
        let mut fd = [Dual::<N_STATES>::ZERO; N_STATES];
        rhs_in_mode(&self.params, self.current_mode(), &yd, &mut fd);
        for (row, f) in jac.chunks_exact_mut(N_STATES).zip(&fd) {
            row.copy_from_slice(&f.d);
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

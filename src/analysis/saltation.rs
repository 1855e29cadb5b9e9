//! The saltation matrix: how a tangent vector jumps where the vector field does.
//!
//! When a trajectory crosses a switching surface `g(t, y) = 0` at which the right-hand side
//! changes from `f-` to `f+` (a hybrid system changing its mode, for example a block passing
//! from slip to stick), the derivative of the flow with respect to the initial state is not the
//! solution of the variational equations alone: a perturbed trajectory reaches the surface a
//! little earlier or later, and spends that time under the other vector field. To first order
//! the tangent vector `v` is mapped by the saltation matrix
//!
//! ```text
//! S = I + (f+ - f-) grad(g)^T / (dg/dt + grad(g) . f-)
//! ```
//!
//! (Aizerman & Gantmacher 1958; Mueller, *Calculation of Lyapunov exponents for dynamic systems
//! with discontinuities*, Chaos Solitons Fractals 5, 1995; Leine & Nijmeijer, *Dynamics and
//! Bifurcations of Non-Smooth Mechanical Systems*, Springer 2004, Sec. 2.5). Where `f` is
//! continuous across the surface (`f+ = f-`), `S = I`: this is the case of the paper's
//! regularised model at contact changes, because the friction force of Eq. (3) is proportional
//! to `N_i` and therefore vanishes continuously where `1(N_i)` switches it off. Only the
//! derivative of `f` jumps there, which the variational equations handle by themselves.
//!
//! The formula assumes no jump of the state itself at the switch (no impact law); a system whose
//! `on_switch` moves the state would need the reset map's Jacobian in front of it.

use crate::ode::System;

/// Smallest `|dg/dt + grad(g) . f-|`, relative to `|grad(g)| |f-|`, for which the crossing counts
/// as transversal; below it the trajectory grazes the surface and the saltation is not applied
/// (it would divide by almost zero; grazing needs a different, non-linear treatment).
pub const GRAZING_RTOL: f64 = 1e-10;

/// Relative step of the central differences of [`surface_gradient`].
const FD_STEP: f64 = 1e-7;

/// Gradient `grad(g_i)` (into `grad`) and time derivative `dg_i/dt` (returned) of switching
/// function `i` of `sys` at `(t, y)`, by central differences; `y_tmp` (length `n`) and `g_tmp`
/// (length `sys.n_switches()`) are scratch.
pub fn surface_gradient<S: System + ?Sized>(
    sys: &S,
    i: usize,
    t: f64,
    y: &[f64],
    grad: &mut [f64],
    y_tmp: &mut [f64],
    g_tmp: &mut [f64],
) -> f64 {
    y_tmp.copy_from_slice(y);
    for j in 0..y.len() {
        let h = FD_STEP * y[j].abs().max(1.0);
        y_tmp[j] = y[j] + h;
        sys.switches(t, y_tmp, g_tmp);
        let up = g_tmp[i];
        y_tmp[j] = y[j] - h;
        sys.switches(t, y_tmp, g_tmp);
        let down = g_tmp[i];
        y_tmp[j] = y[j];
        grad[j] = (up - down) / (2.0 * h);
    }
    let h = FD_STEP * t.abs().max(1.0);
    sys.switches(t + h, y, g_tmp);
    let up = g_tmp[i];
    sys.switches(t - h, y, g_tmp);
    let down = g_tmp[i];
    (up - down) / (2.0 * h)
}

/// Applies the saltation matrix of a crossing to the `vectors` (consecutive blocks of length
/// `n = f_minus.len()`), given the vector fields `f_minus` before and `f_plus` after the switch,
/// the surface gradient `grad` and time derivative `dg_dt`.
///
/// Returns `false`, leaving the vectors unchanged, when the jump is zero (the common case of a
/// kink) or the crossing is not transversal (see [`GRAZING_RTOL`]).
pub fn apply_saltation(
    f_minus: &[f64],
    f_plus: &[f64],
    grad: &[f64],
    dg_dt: f64,
    vectors: &mut [f64],
) -> bool {
    let n = f_minus.len();
    let jump = f_minus.iter().zip(f_plus).any(|(a, b)| a != b);
    if !jump {
        return false;
    }
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let norm = |a: &[f64]| dot(a, a).sqrt();
    let speed = dg_dt + dot(grad, f_minus);
    if speed.abs() <= GRAZING_RTOL * norm(grad) * norm(f_minus) || speed == 0.0 {
        return false;
    }
    for v in vectors.chunks_exact_mut(n) {
        let s = dot(grad, v) / speed;
        for ((vi, a), b) in v.iter_mut().zip(f_minus).zip(f_plus) {
            *vi += (b - a) * s;
        }
    }
    true
}

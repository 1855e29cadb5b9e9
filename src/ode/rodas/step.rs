//! One RODAS step as a free function: the factorisation of `W = I/(h gamma) - J`, the six stages
//! of `rodas.f`'s `ROSCOR`, the new solution and its error estimate.
//!
//! The Jacobian is evaluated once per step at `(t, y)` and kept across rejected attempts from the
//! same point, as in `rodas.f` (a rejection changes `h`, hence `W`, not `J`); `W` is factored
//! anew for every attempt. Per attempt: one LU, six solves, five evaluations (plus `f(t, y)`
//! once per step, since a Rosenbrock method has no FSAL stage).

use super::linalg::WMatrix;
use super::tableau::{RodasTableau, N_STAGES};
use crate::ode::step::Tolerances;
use crate::ode::system::System;

/// Reusable buffers of one step.
#[derive(Debug, Clone)]
pub struct RodasWork {
    /// The stages `u_1..u_6` (`AK1..AK6` of `rodas.f`); `u_6` is the error estimate.
    pub u: [Vec<f64>; N_STAGES],
    /// `f(t, y)` at the step start (`DY1`).
    pub f0: Vec<f64>,
    /// `df/dy` at the step start, row-major.
    pub jac: Vec<f64>,
    /// `df/dt` at the step start (`FX`).
    pub fx: Vec<f64>,
    /// Whether `fx` is identically zero (an autonomous system): its terms are skipped.
    pub autonomous: bool,
    /// The factored `W`.
    pub w: WMatrix,
    /// Stage argument, then the argument of the last stage (the embedded solution).
    pub y_stage: Vec<f64>,
    /// Stage derivative.
    pub dy: Vec<f64>,
    /// The order-4 solution at `t + h`.
    pub y_new: Vec<f64>,
}

impl RodasWork {
    /// Buffers for a system of dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            u: std::array::from_fn(|_| vec![0.0; n]),
            f0: vec![0.0; n],
            jac: vec![0.0; n * n],
            fx: vec![0.0; n],
            autonomous: false,
            w: WMatrix::new(n),
            y_stage: vec![0.0; n],
            dy: vec![0.0; n],
            y_new: vec![0.0; n],
        }
    }
}

/// Attempts a step of size `h` from `(t, y)` with `work.f0`, `work.jac`, `work.fx` set at
/// `(t, y)`. Returns the error norm (RMS of `u_6 / sk`, `sk = atol + rtol max(|y|, |y_new|)`, as
/// `rodas.f`), or infinity if `W` is singular, and the number of evaluations made (five, or none
/// for a singular `W`).
pub fn rodas_step<S: System + ?Sized>(
    sys: &S,
    tab: &RodasTableau,
    t: f64,
    y: &[f64],
    h: f64,
    work: &mut RodasWork,
    tol: &Tolerances,
) -> (f64, u64) {
    let RodasWork {
        u,
        f0,
        jac,
        fx,
        autonomous,
        w,
        y_stage,
        dy,
        y_new,
    } = work;
    if !w.factor(jac, 1.0 / (h * tab.gamma)) {
        return (f64::INFINITY, 0);
    }
    let mut n_rhs = 0;
    for s in 0..N_STAGES {
        let (done, rest) = u.split_at_mut(s);
        let us = &mut rest[0];
        if s == 0 {
            us.copy_from_slice(f0);
        } else {
            for (i, ys) in y_stage.iter_mut().enumerate() {
                let mut acc = y[i];
                for (aj, uj) in tab.a[s].iter().zip(done.iter()) {
                    if *aj != 0.0 {
                        acc += aj * uj[i];
                    }
                }
                *ys = acc;
            }
            sys.rhs(t + tab.alpha[s] * h, y_stage, dy);
            n_rhs += 1;
            for (i, o) in us.iter_mut().enumerate() {
                let mut acc = dy[i];
                for (cj, uj) in tab.c[s].iter().zip(done.iter()) {
                    acc += (cj / h) * uj[i];
                }
                *o = acc;
            }
        }
        if !*autonomous && tab.d[s] != 0.0 {
            let hd = h * tab.d[s];
            for (o, f) in us.iter_mut().zip(fx.iter()) {
                *o += hd * f;
            }
        }
        w.solve(us);
    }
    // Stiffly accurate: the last stage's argument is the embedded solution, y1 = that + u_6.
    let n = y.len();
    let mut sum = 0.0;
    for i in 0..n {
        y_new[i] = y_stage[i] + u[N_STAGES - 1][i];
        // A component that overflowed would pass the test (err_i / inf = 0): not finite.
        if y_new[i].is_infinite() {
            return (f64::INFINITY, n_rhs);
        }
        let sk = tol.atol[i] + tol.rtol[i] * y[i].abs().max(y_new[i].abs());
        let r = u[N_STAGES - 1][i] / sk;
        sum += r * r;
    }
    ((sum / n as f64).sqrt(), n_rhs)
}

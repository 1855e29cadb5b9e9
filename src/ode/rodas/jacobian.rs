//! The Jacobian `J = df/dy` and the time derivative `f_t` a Rosenbrock step needs: exact when the
//! system provides them ([`System::jacobian`], [`System::time_derivative`]; the paper's model
//! gives both, the Jacobian by dual numbers), else by forward differences as `rodas.f` computes
//! them with `IJAC = 0` and `IDFX = 0`.
//!
//! The difference increment is `rodas.f`'s `sqrt(uround max(1e-5, |y_j|))`, which balances the
//! truncation error `O(delta)` against the rounding error `O(uround / delta)` of the quotient.
//! A forward difference costs `n` evaluations for `J` and one for `f_t`; both are counted in
//! `n_rhs`, as scipy counts the evaluations of its numerical Jacobians in `nfev`.

use crate::ode::stats::Stats;
use crate::ode::system::System;

/// Unit roundoff used for the difference increments (`Options::default().uround`).
const UROUND: f64 = 2.3e-16;

/// Scratch buffers of the difference quotients.
#[derive(Debug, Clone)]
pub struct JacobianWork {
    y: Vec<f64>,
    f: Vec<f64>,
}

impl JacobianWork {
    /// Buffers for dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            y: vec![0.0; n],
            f: vec![0.0; n],
        }
    }
}

/// Fills `jac` (row-major `n x n`) with `df/dy` and `fx` with `df/dt` at `(t, y)`, where
/// `f0 = f(t, y)`. Counts one Jacobian evaluation and any difference evaluations in `stats`.
#[allow(clippy::too_many_arguments)]
pub fn evaluate<S: System + ?Sized>(
    sys: &S,
    t: f64,
    y: &[f64],
    f0: &[f64],
    jac: &mut [f64],
    fx: &mut [f64],
    work: &mut JacobianWork,
    stats: &mut Stats,
) {
    let n = y.len();
    stats.n_jac += 1;
    if !sys.jacobian(t, y, jac) {
        work.y.copy_from_slice(y);
        for j in 0..n {
            let y_safe = y[j];
            let delta = (UROUND * y_safe.abs().max(1e-5)).sqrt();
            work.y[j] = y_safe + delta;
            sys.rhs(t, &work.y, &mut work.f);
            for i in 0..n {
                jac[i * n + j] = (work.f[i] - f0[i]) / delta;
            }
            work.y[j] = y_safe;
        }
        stats.n_rhs += n as u64;
    }
    if !sys.time_derivative(t, y, fx) {
        let delta = (UROUND * t.abs().max(1e-5)).sqrt();
        sys.rhs(t + delta, y, &mut work.f);
        for ((d, f), f0) in fx.iter_mut().zip(&work.f).zip(f0) {
            *d = (f - f0) / delta;
        }
        stats.n_rhs += 1;
    }
}

//! Periodic orbits by shooting from a Poincare section: Newton's method on the return map, with
//! the monodromy matrix from the variational equations, and the Floquet multipliers.
//!
//! For an autonomous system a periodic orbit through a section `g(y) = 0` is a zero of
//!
//! ```text
//! F(y0, T) = ( phi_T(y0) - y0 ,  g(y0) )
//! ```
//!
//! whose last component (the phase condition) pins the point on the orbit. Newton's method on
//! `F` needs `d phi_T / d y0 = M`, the monodromy matrix, and `d phi_T / d T = f(phi_T(y0))`:
//!
//! ```text
//! [ M - I      f(phi_T(y0)) ] [dy0]     [ phi_T(y0) - y0 ]
//! [ grad g^T   0            ] [dT ] = - [ g(y0)          ]
//! ```
//!
//! which is non-singular exactly when the trivial multiplier 1 is simple (Seydel, *Practical
//! Bifurcation and Stability Analysis*, 3rd ed., Springer 2010, Sec. 7.1-7.3; Parker & Chua
//! 1989, Ch. 6). The start comes from the section itself: the guess is integrated to its first
//! crossing, and the time to the `n_returns`-th return after it is the first period guess. At
//! convergence the eigenvalues of `M` are the Floquet multipliers; one of them is 1 (the
//! direction along the orbit), and the orbit is stable when all others lie inside the unit
//! circle.

use nalgebra::{Complex, DMatrix, DVector};

use super::error::AnalysisError;
use super::jacobian::Jacobian;
use super::monodromy::{flow_derivative, FlowDerivative};
use super::pieces::add_stats;
use super::section::returns;
use crate::ode::{Event, Interrupt, Options, Stats};

/// Relative step of the central differences for the section's gradient.
const FD_STEP: f64 = 1e-7;
/// Halvings of the Newton step tried before a step is taken anyway.
const MAX_BACKTRACK: usize = 6;

/// Options of [`periodic_orbit`].
#[derive(Debug, Clone, PartialEq)]
pub struct ShootingOptions {
    /// Returns to the section per period (`1` for a period-1 orbit of the return map).
    /// Default 1.
    pub n_returns: usize,
    /// Longest time searched for the first crossing and for the returns. Default 100.
    pub max_return_time: f64,
    /// Convergence: `max_i |phi_T(y0)_i - y0_i| / (1 + max_i |y0_i|)` below this. Default
    /// `1e-8`; it must lie above the integration error over one period.
    pub tol: f64,
    /// Newton iteration limit. Default 20.
    pub max_iter: usize,
    /// Integrator options of every integration.
    pub ode: Options,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        Self {
            n_returns: 1,
            max_return_time: 100.0,
            tol: 1e-8,
            max_iter: 20,
            ode: Options {
                rtol: vec![1e-10],
                atol: vec![1e-12],
                ..Options::default()
            },
        }
    }
}

/// A periodic orbit with its stability.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicOrbit {
    /// A point of the orbit on the section.
    pub y0: Vec<f64>,
    /// The time at which the orbit is at `y0`.
    pub t0: f64,
    /// The period.
    pub period: f64,
    /// The monodromy matrix, row-major `n x n`.
    pub monodromy: Vec<f64>,
    /// Its eigenvalues (the Floquet multipliers), by decreasing modulus.
    pub multipliers: Vec<Complex<f64>>,
    /// Index in `multipliers` of the trivial multiplier (the one closest to 1).
    pub trivial: usize,
    /// Whether every non-trivial multiplier lies strictly inside the unit circle.
    pub stable: bool,
    /// `int trace J dt` over one period (`ln |det M|`, the sum of the Floquet exponents times T).
    pub trace_integral: f64,
    /// The scaled residual at convergence.
    pub residual: f64,
    /// Newton iterations done.
    pub iterations: usize,
    /// Work of all integrations.
    pub stats: Stats,
}

fn scaled_residual(fd: &FlowDerivative, y0: &[f64]) -> f64 {
    let scale = 1.0 + y0.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    fd.y.iter()
        .zip(y0)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()))
        / scale
}

fn gradient(section: &Event<'_>, t: f64, y: &[f64]) -> Vec<f64> {
    let mut yp = y.to_vec();
    (0..y.len())
        .map(|j| {
            let h = FD_STEP * y[j].abs().max(1.0);
            yp[j] = y[j] + h;
            let up = (section.g)(t, &yp);
            yp[j] = y[j] - h;
            let down = (section.g)(t, &yp);
            yp[j] = y[j];
            (up - down) / (2.0 * h)
        })
        .collect()
}

/// Floquet multipliers by decreasing modulus, the index of the trivial one, and stability.
fn multipliers(m: &[f64], n: usize) -> Result<(Vec<Complex<f64>>, usize, bool), AnalysisError> {
    let mat = DMatrix::from_row_slice(n, n, m);
    let schur = nalgebra::linalg::Schur::try_new(mat, f64::EPSILON, 10_000)
        .ok_or_else(|| AnalysisError::Singular("Schur form of the monodromy matrix".into()))?;
    let mut mu: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    mu.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    let one = Complex::new(1.0, 0.0);
    let trivial = (0..n)
        .min_by(|&i, &j| (mu[i] - one).norm().total_cmp(&(mu[j] - one).norm()))
        .unwrap_or(0);
    let stable = mu
        .iter()
        .enumerate()
        .all(|(i, z)| i == trivial || z.norm() < 1.0);
    Ok((mu, trivial, stable))
}

/// A periodic orbit of the autonomous system `sys` through `section`, shot from `y_guess`.
///
/// # Errors
///
/// [`AnalysisError::NoReturn`] when the guess never reaches the section (or does not return);
/// [`AnalysisError::NotConverged`] when Newton's method fails; invalid input; a failed
/// integration.
pub fn periodic_orbit<S: Jacobian + ?Sized>(
    sys: &S,
    t0: f64,
    y_guess: &[f64],
    section: &Event<'_>,
    opts: &ShootingOptions,
    interrupt: Interrupt<'_>,
) -> Result<PeriodicOrbit, AnalysisError> {
    let n = sys.dim();
    if opts.n_returns == 0 {
        return Err(AnalysisError::option("n_returns", "must be at least 1"));
    }
    if !(opts.tol.is_finite() && opts.tol > 0.0) {
        return Err(AnalysisError::option(
            "tol",
            format!("must be finite and positive, got {}", opts.tol),
        ));
    }
    let mut stats = Stats::default();
    let horizon = opts.max_return_time;
    let first = returns(sys, t0, y_guess, section, 1, horizon, &opts.ode, interrupt)?;
    add_stats(&mut stats, &first.stats);
    let t_s = first.t[0];
    let mut y0 = first.y_at(0, n).to_vec();
    let back = returns(
        sys,
        t_s,
        &y0,
        section,
        opts.n_returns,
        horizon,
        &opts.ode,
        interrupt,
    )?;
    add_stats(&mut stats, &back.stats);
    let mut period = back.t[opts.n_returns - 1] - t_s;

    let mut fd = flow_derivative(sys, (t_s, t_s + period), &y0, &opts.ode, interrupt)?;
    add_stats(&mut stats, &fd.stats);
    let mut residual = scaled_residual(&fd, &y0);
    let mut f_end = vec![0.0; n];
    let mut iterations = 0;
    while residual > opts.tol {
        if iterations == opts.max_iter {
            return Err(AnalysisError::NotConverged {
                iterations,
                residual,
                tol: opts.tol,
            });
        }
        iterations += 1;
        sys.rhs(t_s + period, &fd.y, &mut f_end);
        let grad = gradient(section, t_s, &y0);
        let mut a = DMatrix::<f64>::zeros(n + 1, n + 1);
        let mut b = DVector::<f64>::zeros(n + 1);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = fd.m[i * n + j] - if i == j { 1.0 } else { 0.0 };
            }
            a[(i, n)] = f_end[i];
            a[(n, i)] = grad[i];
            b[i] = -(fd.y[i] - y0[i]);
        }
        b[n] = -(section.g)(t_s, &y0);
        let dz = a
            .lu()
            .solve(&b)
            .ok_or_else(|| AnalysisError::Singular("Newton matrix of the shooting".into()))?;
        // Backtracking: accept the first step length that lowers the residual.
        let mut lambda = 1.0;
        let mut accepted = None;
        for attempt in 0..=MAX_BACKTRACK {
            let y_try: Vec<f64> = y0
                .iter()
                .zip(dz.iter())
                .map(|(y, d)| y + lambda * d)
                .collect();
            let p_try = period + lambda * dz[n];
            if p_try > 0.0 {
                let fd_try = flow_derivative(sys, (t_s, t_s + p_try), &y_try, &opts.ode, interrupt);
                if let Ok(fd_try) = fd_try {
                    add_stats(&mut stats, &fd_try.stats);
                    let r_try = scaled_residual(&fd_try, &y_try);
                    if r_try < residual || attempt == MAX_BACKTRACK {
                        accepted = Some((y_try, p_try, fd_try, r_try));
                        break;
                    }
                }
            }
            lambda *= 0.5;
        }
        let Some((y_new, p_new, fd_new, r_new)) = accepted else {
            return Err(AnalysisError::NotConverged {
                iterations,
                residual,
                tol: opts.tol,
            });
        };
        y0 = y_new;
        period = p_new;
        fd = fd_new;
        residual = r_new;
    }
    let (multipliers, trivial, stable) = multipliers(&fd.m, n)?;
    Ok(PeriodicOrbit {
        y0,
        t0: t_s,
        period,
        monodromy: fd.m,
        multipliers,
        trivial,
        stable,
        trace_integral: fd.trace_integral,
        residual,
        iterations,
        stats,
    })
}

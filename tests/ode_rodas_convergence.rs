//! The Rosenbrock methods RODAS and Rodas5P: convergence orders against analytic solutions (4
//! and 5 at the nodes, dense outputs of order 3 and 4), their cost on stiff problems (where an
//! explicit method is held back by stability), the exact Jacobian against the finite-difference
//! fallback, and the work counters (`NFCN`, `NJAC`, `NDEC` of `rodas.f`). The coefficients are
//! checked against the order conditions in `ode_rodas_tableau.rs`.

mod common;
#[path = "common/orders.rs"]
mod orders;

use common::{
    log_log_slope, max_abs_diff, reference_options, run_steps, sci, tol_options, ExactOscillator,
    ExpSin, Oscillator, ProtheroRobinson, StiffLinear, VanDerPol,
};
use orders::{halvings, local_dense_errors, node_and_interior_errors, slopes};
use stickslip::ode::{Method, Options, Status, System};

const M: Method = Method::Rodas;

fn opts(tol: f64) -> Options {
    reference_options(M, tol)
}

/// A method with the orders the tests expect of it.
struct Expect {
    method: Method,
    /// Order on nonlinear (and non-autonomous) problems.
    order: f64,
    /// Order on the linear oscillator, that of the stability function: RODAS's `R(z)` matches
    /// `e^z` to order 4, Rodas5P's to order 6 (`ode_rodas_tableau.rs`).
    linear_order: f64,
    /// Order of the dense output (the local error has one more).
    dense_order: f64,
    /// Evaluations per attempt (`s - 1`: the first stage uses `f` at the step's start).
    evaluations: u64,
}

const METHODS: [Expect; 2] = [
    Expect {
        method: Method::Rodas,
        order: 4.0,
        linear_order: 4.0,
        dense_order: 3.0,
        evaluations: 5,
    },
    Expect {
        method: Method::Rodas5p,
        order: 5.0,
        linear_order: 6.0,
        dense_order: 4.0,
        evaluations: 7,
    },
];

#[test]
fn fixed_step_orders_with_finite_difference_jacobians() {
    // y' = y cos t is non-autonomous: both J and f_t come from differences (the time weights
    // d_i of the tableaus enter).
    for x in METHODS {
        let hs = halvings(if x.order > 4.0 { 0.3 } else { 0.2 });
        let (e, m) = node_and_interior_errors(x.method, &ExpSin, (0.0, 6.0), &[1.0], &hs, |t| {
            vec![ExpSin::exact(t)]
        });
        let (p_end, p_mid) = slopes(&format!("{} y' = y cos t", x.method), &hs, &e, &m);
        let p = x.order;
        assert!(
            (p - 0.3..=p + 0.5).contains(&p_end),
            "{}: node order {p_end}",
            x.method
        );
        // Inside the steps the dense output decides (local order dense + 1, here global).
        let q = x.dense_order.min(p);
        assert!(p_mid >= q + 0.5, "{}: interior order {p_mid}", x.method);
    }
}

#[test]
fn fixed_step_orders_with_the_exact_jacobian_on_a_linear_problem() {
    for x in METHODS {
        let hs = halvings(0.4);
        let (e, m) = node_and_interior_errors(
            x.method,
            &ExactOscillator,
            (0.0, 12.0),
            &[0.0, 1.0],
            &hs,
            |t| Oscillator::exact(t).to_vec(),
        );
        let (p_end, p_mid) = slopes(&format!("{} oscillator", x.method), &hs, &e, &m);
        let p = x.linear_order;
        assert!(
            (p - 0.4..=p + 0.5).contains(&p_end),
            "{}: node order {p_end}",
            x.method
        );
        assert!(
            p_mid >= x.dense_order + 0.5,
            "{}: interior order {p_mid}",
            x.method
        );
    }
}

#[test]
fn the_dense_outputs_have_their_orders() {
    for x in METHODS {
        let hs = halvings(0.4);
        let err = local_dense_errors(
            x.method,
            &ExactOscillator,
            0.3,
            &Oscillator::exact(0.3),
            &hs,
            |t| Oscillator::exact(t).to_vec(),
        );
        let p = log_log_slope(&hs, &err);
        eprintln!("{} local dense errors {} slope {p:.3}", x.method, sci(&err));
        assert!(
            p >= x.dense_order + 0.7,
            "{}: local dense-output order {p} (a continuous extension of order {})",
            x.method,
            x.dense_order
        );
    }
}

#[test]
fn a_very_stiff_relaxation_takes_few_steps() {
    // y' = -1e6 (y - cos t) - sin t: an explicit method needs |h| < 3.3e-6, 3 million steps for
    // these 10 s (see tests/ode_stiffness.rs for DOPRI5 at lambda = 1e4).
    for x in METHODS {
        // At 1e-10 RODAS's error is 12 times the tolerance (1.2e-9): the order reduction of
        // Rosenbrock methods on the Prothero-Robinson problem, which Rodas5P's coefficients
        // were constructed to avoid (Steinebach 2023); Rodas5P: 2.9e-11.
        let tols: &[f64] = match x.method {
            Method::Rodas5p => &[1e-4, 1e-6, 1e-8, 1e-10],
            _ => &[1e-4, 1e-6, 1e-8],
        };
        for &tol in tols {
            let sol = run_steps(
                &ProtheroRobinson { lambda: 1e6 },
                (0.0, 10.0),
                &[1.0],
                &reference_options(x.method, tol),
            );
            assert_eq!(sol.outcome, Ok(Status::Finished));
            let err = (0..sol.t.len())
                .map(|i| (sol.y_at(i)[0] - sol.t[i].cos()).abs())
                .fold(0.0, f64::max);
            eprintln!("lambda 1e6, tol {tol:e}: {} max error {err:.1e}", sol.stats);
            assert!(err <= 10.0 * tol, "error {err:e} at tol {tol:e}");
            let most = if tol < 1e-9 { 2_000 } else { 400 };
            assert!(sol.stats.n_steps < most, "{}", sol.stats);
            assert!(sol.stats.n_stiff == 0 && sol.stiff_spans.is_empty());
        }
    }
}

#[test]
fn rodas5p_takes_fewer_steps_than_rodas_at_tight_tolerances_for_the_same_solution() {
    // Van der Pol with mu = 1000 (stiff relaxation oscillation), about 2 periods, rtol 1e-8.
    let vdp = VanDerPol { mu: 1000.0 };
    let span = (0.0, 3000.0);
    let five = run_steps(
        &vdp,
        span,
        &[2.0, 0.0],
        &reference_options(Method::Rodas5p, 1e-8),
    );
    let four = run_steps(&vdp, span, &[2.0, 0.0], &opts(1e-8));
    for sol in [&five, &four] {
        assert_eq!(sol.outcome, Ok(Status::Finished));
    }
    eprintln!("VdP mu=1000 rtol 1e-8: {}; {}", five.stats, four.stats);
    let diff = max_abs_diff(five.y_last().unwrap(), four.y_last().unwrap());
    assert!(diff < 1e-5, "end states differ by {diff:e}");
    // Measured 1 437 against 2 972.
    assert!(
        5 * five.stats.n_steps < 3 * four.stats.n_steps,
        "{}",
        five.stats
    );
}

/// The brief's `y' = -lambda (y - cos t)`: from `y(0) = 1` the solution is
/// `(lambda^2 cos t + lambda sin t) / (lambda^2 + 1) + e^(-lambda t) / (lambda^2 + 1)`.
struct Relaxation {
    lambda: f64,
}

impl System for Relaxation {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = -self.lambda * (y[0] - t.cos());
    }
}

#[test]
fn the_relaxation_with_lambda_1e6_takes_few_steps_even_with_finite_differences() {
    let lambda = 1e6;
    let sys = Relaxation { lambda };
    let sol = run_steps(&sys, (0.0, 10.0), &[1.0], &opts(1e-6));
    assert_eq!(sol.outcome, Ok(Status::Finished));
    let l2 = lambda * lambda;
    let exact =
        |t: f64| (l2 * t.cos() + lambda * t.sin()) / (l2 + 1.0) + (-lambda * t).exp() / (l2 + 1.0);
    let err = (0..sol.t.len())
        .map(|i| (sol.y_at(i)[0] - exact(sol.t[i])).abs())
        .fold(0.0, f64::max);
    eprintln!("y' = -1e6 (y - cos t): {} max error {err:.1e}", sol.stats);
    assert!(err < 1e-5, "error {err:e}");
    assert!(sol.stats.n_steps < 100, "{}", sol.stats);
}

#[test]
fn van_der_pol_with_mu_1000_is_cheap_for_rodas_and_dear_for_dopri5() {
    let vdp = VanDerPol { mu: 1000.0 };
    let span = (0.0, 3000.0);
    let rodas = run_steps(&vdp, span, &[2.0, 0.0], &opts(1e-6));
    assert_eq!(rodas.outcome, Ok(Status::Finished));
    let explicit = run_steps(
        &vdp,
        span,
        &[2.0, 0.0],
        &Options {
            max_steps: 10_000_000,
            ..tol_options(1e-6)
        },
    );
    assert_eq!(explicit.outcome, Ok(Status::Finished));
    eprintln!(
        "VdP mu=1000: rodas {}; dopri5 {}",
        rodas.stats, explicit.stats
    );
    // Same solution (the relaxation oscillation has period ~1614).
    let diff = max_abs_diff(rodas.y_last().unwrap(), explicit.y_last().unwrap());
    assert!(diff < 1e-2, "end states differ by {diff:e}");
    assert!(rodas.stats.n_steps * 50 < explicit.stats.n_steps);
    assert!(explicit.stats.n_stiff >= 1 && !explicit.stiff_spans.is_empty());
}

#[test]
fn the_exact_jacobian_and_finite_differences_agree() {
    let tol = 1e-8;
    let exact = run_steps(
        &ProtheroRobinson { lambda: 1e3 },
        (0.0, 5.0),
        &[1.0],
        &opts(tol),
    );
    let fd = run_steps(&StiffLinear { lambda: 1e3 }, (0.0, 5.0), &[1.0], &opts(tol));
    for sol in [&exact, &fd] {
        assert_eq!(sol.outcome, Ok(Status::Finished));
        assert!((sol.y_last().unwrap()[0] - 5f64.cos()).abs() < 10.0 * tol);
    }
    let (e, f) = (exact.stats, fd.stats);
    eprintln!("exact J: {e}\nfinite differences: {f}");
    // Differences cost n + 1 = 2 evaluations per Jacobian; the steps are nearly the same.
    assert_eq!(e.n_jac, e.n_accepted);
    assert_eq!(f.n_jac, f.n_accepted);
    assert!(e.n_steps.abs_diff(f.n_steps) <= e.n_steps / 20);
    assert_eq!(
        f.n_rhs,
        2 + 5 * f.n_steps + (f.n_accepted - 1) + 2 * f.n_jac
    );
}

#[test]
fn counters_follow_rodas_f() {
    for x in METHODS {
        let sol = run_steps(
            &ExactOscillator,
            (0.0, 20.0),
            &[0.0, 1.0],
            &reference_options(x.method, 1e-7),
        );
        let s = sol.stats;
        eprintln!("{s}");
        assert_eq!(s.method, x.method);
        // f0 and HINIT, s - 1 per attempt, f at every new step start after the first.
        assert_eq!(s.n_rhs, 2 + x.evaluations * s.n_steps + (s.n_accepted - 1));
        // One Jacobian per step (kept across rejections), one LU per attempt.
        assert_eq!(s.n_jac, s.n_accepted);
        assert_eq!(s.n_lu, s.n_steps);
        assert!(s.n_rejected <= s.n_steps / 4);
        let err = max_abs_diff(sol.y_last().unwrap(), &Oscillator::exact(20.0));
        assert!(err < 1e-4, "{err:e}");
    }
}

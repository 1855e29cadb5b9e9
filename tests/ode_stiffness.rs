//! Hairer's stiffness test: it fires on problems whose step is limited by stability (`h lambda`
//! beyond DOPRI5's real stability boundary of about 3.3), never on a non-stiff oscillator, and
//! with `stop_on_stiffness` it ends the run.

mod common;

use common::{run_steps, tol_options, Oscillator, StiffLinear};
use stickslip::ode::{FailureKind, Options, Status, System};

/// The brief's `y' = -lambda (y - cos t)` (without the `-sin t` of [`StiffLinear`]).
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

/// Largest `h lambda` and the fraction of steps with `h lambda > 3.25`.
fn h_lambda_profile(t: &[f64], lambda: f64) -> (f64, f64) {
    let hl: Vec<f64> = t.windows(2).map(|w| (w[1] - w[0]).abs() * lambda).collect();
    let max = hl.iter().cloned().fold(0.0, f64::max);
    (
        max,
        hl.iter().filter(|&&x| x > 3.25).count() as f64 / hl.len() as f64,
    )
}

#[test]
fn stiffness_is_detected_on_a_relaxation_with_lambda_1000() {
    // At rtol = atol = 1e-6 and lambda = 1000 the steps settle at h lambda ~ 2.9, just below
    // the test's 3.25 (the order-reduced error of the forced solution, not stability, limits
    // them), and only occasionally exceed it: tests at every 1000th accepted step all come out
    // negative, so the interval is lowered to 10 as the brief allows.
    let lambda = 1000.0;
    let opts = Options {
        stiffness_interval: 10,
        ..tol_options(1e-6)
    };
    for sol in [
        run_steps(&Relaxation { lambda }, (0.0, 10.0), &[1.0], &opts),
        run_steps(&StiffLinear { lambda }, (0.0, 10.0), &[1.0], &opts),
    ] {
        let (max_hl, frac) = h_lambda_profile(&sol.t, lambda);
        eprintln!(
            "lambda 1e3, interval 10: {} (max h lambda {max_hl:.3}, {:.1}% above 3.25)",
            sol.stats,
            100.0 * frac
        );
        assert_eq!(sol.outcome, Ok(Status::Finished));
        assert!(sol.stats.n_stiff >= 1, "{}", sol.stats);
        let t_stiff = sol.stats.stiff_at.expect("first detection time");
        assert!(t_stiff > 0.0 && t_stiff < 10.0);
        // Thousands of steps for a solution as smooth as cos t: the cost stiffness brings.
        assert!(sol.stats.n_accepted > 3000);
    }
}

#[test]
fn stiffness_is_detected_with_the_default_interval_when_stability_limits_the_step() {
    // lambda = 1e4: every step sits at the stability boundary, h lambda ~ 3.3 > 3.25, so the
    // test at the 1000th accepted step starts a run of 15 positives at once.
    let lambda = 1e4;
    let opts = tol_options(1e-6);
    assert_eq!(opts.stiffness_interval, 1000);
    let sol = run_steps(&StiffLinear { lambda }, (0.0, 10.0), &[1.0], &opts);
    let (max_hl, frac) = h_lambda_profile(&sol.t, lambda);
    eprintln!(
        "lambda 1e4, default interval: {} (max h lambda {max_hl:.3}, {:.1}% above 3.25)",
        sol.stats,
        100.0 * frac
    );
    assert_eq!(sol.outcome, Ok(Status::Finished));
    assert!(sol.stats.n_stiff >= 1, "{}", sol.stats);
    // Since (nearly) every step has h lambda > 3.25, the first test, at accepted step 1000, is
    // positive, the next 14 steps are tested too, and the 15th positive (accepted step 1014)
    // fires; stiff_at is the end of that step.
    assert!(frac > 0.99);
    let t_stiff = sol.stats.stiff_at.unwrap();
    assert_eq!(t_stiff, sol.t[1014], "first detection at {t_stiff}");
    // The solution is still right (it is cos t for every lambda).
    let worst = sol
        .t
        .iter()
        .enumerate()
        .map(|(i, t)| (sol.y_at(i)[0] - t.cos()).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-5, "error {worst:e}");
    // The detector switched off detects nothing.
    let off = run_steps(
        &StiffLinear { lambda },
        (0.0, 10.0),
        &[1.0],
        &Options {
            stiffness_interval: 0,
            ..opts
        },
    );
    assert_eq!(off.stats.n_stiff, 0);
    assert_eq!(off.stats.stiff_at, None);
}

#[test]
fn stop_on_stiffness_ends_the_run_with_a_stiff_failure() {
    let opts = Options {
        stop_on_stiffness: true,
        ..tol_options(1e-6)
    };
    let sol = run_steps(&StiffLinear { lambda: 1e4 }, (0.0, 10.0), &[1.0], &opts);
    match &sol.outcome {
        Err(f) => {
            assert_eq!(f.kind, FailureKind::Stiff);
            assert!(f.t > 0.0 && f.t < 1.0, "{f:?}");
            assert_eq!(
                *sol.t.last().unwrap(),
                f.t,
                "output ends at the failure time"
            );
            // The step on which the test fired ends at stiff_at, just after the failure time.
            let t_stiff = sol.stats.stiff_at.unwrap();
            assert!(t_stiff > f.t && t_stiff - f.t < 1e-3);
        }
        Ok(s) => panic!("expected a Stiff failure, got {s:?}"),
    }
    assert_eq!(sol.stats.n_stiff, 1);
    // It fires on accepted step 1014 (see above), which is not emitted.
    assert_eq!(sol.stats.n_accepted, 1014, "{}", sol.stats);
    assert_eq!(sol.t.len(), 1014);
}

#[test]
fn the_oscillator_is_never_stiff() {
    // Tested after every accepted step, over many periods and at several tolerances.
    for tol in [1e-3, 1e-6, 1e-10] {
        let opts = Options {
            stiffness_interval: 1,
            stop_on_stiffness: true,
            ..tol_options(tol)
        };
        let sol = run_steps(&Oscillator, (0.0, 200.0), &[0.0, 1.0], &opts);
        assert_eq!(sol.outcome, Ok(Status::Finished), "tol {tol}");
        assert_eq!(sol.stats.n_stiff, 0, "tol {tol}: {}", sol.stats);
    }
    // A mildly damped decay is not stiff either.
    let opts = Options {
        stiffness_interval: 1,
        ..tol_options(1e-8)
    };
    let sol = run_steps(&StiffLinear { lambda: 1.0 }, (0.0, 50.0), &[1.0], &opts);
    assert_eq!(sol.stats.n_stiff, 0, "{}", sol.stats);
}

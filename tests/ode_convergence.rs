//! Convergence orders measured on problems with known solutions: fixed-step runs give global
//! order 5 at the nodes, the dense output converges at least with order 4 inside the steps, and
//! adaptive runs have errors roughly proportional to the tolerance.

mod common;

use common::{
    dense_at, fixed_step_options, log_log_slope, max_abs_diff, run, run_steps, sci, tol_options,
    Arenstorf, ExpSin, Oscillator, Riccati,
};
use stickslip::ode::{Output, Solution, Status, System};

/// Step sizes `h, h/2, h/4, h/8`.
fn halvings(h: f64) -> Vec<f64> {
    (0..4).map(|k| h / f64::powi(2.0, k)).collect()
}

/// A fixed-step run with dense output; checks that the steps really were all `h`.
fn fixed_run<S: System>(sys: &S, span: (f64, f64), y0: &[f64], h: f64) -> Solution {
    let sol = run(
        sys,
        span,
        y0,
        &fixed_step_options(h),
        &Output::Steps,
        &[],
        true,
    );
    assert_eq!(sol.outcome, Ok(Status::Finished));
    let n = ((span.1 - span.0) / h).round() as u64;
    assert_eq!(sol.stats.n_steps, n, "h = {h}: not a fixed-step run");
    assert_eq!(sol.stats.n_rejected, 0);
    for w in sol.t.windows(2) {
        assert!(
            ((w[1] - w[0]) - h).abs() <= 1e-12 * span.1.abs().max(1.0),
            "step {w:?} != {h}"
        );
    }
    sol
}

/// End-point error and largest error at step midpoints, for each step size.
fn node_and_midpoint_errors<S: System>(
    sys: &S,
    span: (f64, f64),
    y0: &[f64],
    hs: &[f64],
    exact: impl Fn(f64) -> Vec<f64>,
) -> (Vec<f64>, Vec<f64>) {
    let mut end_err = Vec::new();
    let mut mid_err = Vec::new();
    for &h in hs {
        let sol = fixed_run(sys, span, y0, h);
        let t_last = *sol.t.last().unwrap();
        end_err.push(max_abs_diff(sol.y_last().unwrap(), &exact(t_last)));
        let mut worst: f64 = 0.0;
        for w in sol.t.windows(2) {
            for theta in [0.25, 0.5, 0.75] {
                let t = w[0] + theta * (w[1] - w[0]);
                worst = worst.max(max_abs_diff(&dense_at(&sol, t), &exact(t)));
            }
        }
        mid_err.push(worst);
    }
    (end_err, mid_err)
}

fn check_orders(name: &str, hs: &[f64], end_err: &[f64], mid_err: &[f64]) {
    let p_end = log_log_slope(hs, end_err);
    let p_mid = log_log_slope(hs, mid_err);
    eprintln!(
        "{name}: h {hs:?}\n  end errors {} slope {p_end:.3}\n  mid errors {} slope {p_mid:.3}",
        sci(end_err),
        sci(mid_err)
    );
    assert!((4.7..=5.3).contains(&p_end), "{name}: node order {p_end}");
    // Global error inside the steps is at least O(h^4).
    assert!(p_mid >= 3.8, "{name}: dense-output order {p_mid}");
    // The errors must be above rounding level for the slopes to mean anything.
    assert!(
        end_err.iter().all(|&e| e > 1e-13),
        "{name}: errors at rounding level"
    );
}

#[test]
fn fixed_step_order_5_on_exp_sin() {
    let hs = halvings(0.4);
    let (e, m) =
        node_and_midpoint_errors(&ExpSin, (0.0, 8.0), &[1.0], &hs, |t| vec![ExpSin::exact(t)]);
    check_orders("y' = y cos t", &hs, &e, &m);
}

#[test]
fn fixed_step_order_5_on_riccati() {
    // Short span: over longer ones the end error is still pre-asymptotic at these step sizes.
    let hs = halvings(0.2);
    let (e, m) = node_and_midpoint_errors(&Riccati, (0.0, 1.0), &[1.0], &hs, |t| {
        vec![Riccati::exact(t)]
    });
    check_orders("y' = -2 t y^2", &hs, &e, &m);
}

#[test]
fn fixed_step_order_5_on_the_oscillator() {
    let hs = halvings(0.5);
    let (e, m) = node_and_midpoint_errors(&Oscillator, (0.0, 10.0), &[0.0, 1.0], &hs, |t| {
        Oscillator::exact(t).to_vec()
    });
    check_orders("harmonic oscillator", &hs, &e, &m);
}

#[test]
fn dense_output_beats_the_cubic_hermite_interpolant() {
    // The plain cubic Hermite interpolant through the same nodes and slopes has an O(h^4)
    // interpolation error; Shampine's fifth coefficient removes the leading term, so the
    // crate's dense output must be clearly better and converge faster at step midpoints.
    let hs = halvings(0.4);
    let span = (0.0, 8.0);
    let mut dense_err = Vec::new();
    let mut hermite_err = Vec::new();
    for &h in &hs {
        let sol = fixed_run(&ExpSin, span, &[1.0], h);
        let (mut worst_dense, mut worst_hermite): (f64, f64) = (0.0, 0.0);
        for (i, w) in sol.t.windows(2).enumerate() {
            let (y0, y1) = (sol.y_at(i)[0], sol.y_at(i + 1)[0]);
            let (mut f0, mut f1) = ([0.0], [0.0]);
            ExpSin.rhs(w[0], &[y0], &mut f0);
            ExpSin.rhs(w[1], &[y1], &mut f1);
            let dt = w[1] - w[0];
            let t_mid = 0.5 * (w[0] + w[1]);
            let hermite = 0.5 * (y0 + y1) + dt * (f0[0] - f1[0]) / 8.0;
            let exact = ExpSin::exact(t_mid);
            worst_hermite = worst_hermite.max((hermite - exact).abs());
            worst_dense = worst_dense.max((dense_at(&sol, t_mid)[0] - exact).abs());
        }
        dense_err.push(worst_dense);
        hermite_err.push(worst_hermite);
    }
    let p_dense = log_log_slope(&hs, &dense_err);
    let p_hermite = log_log_slope(&hs, &hermite_err);
    eprintln!(
        "midpoints: dense {} slope {p_dense:.3}; cubic Hermite {} slope {p_hermite:.3}",
        sci(&dense_err),
        sci(&hermite_err)
    );
    assert!(
        (3.7..=4.3).contains(&p_hermite),
        "Hermite slope {p_hermite}"
    );
    assert!(
        p_dense >= p_hermite + 0.5,
        "dense {p_dense} vs Hermite {p_hermite}"
    );
    for (d, hm) in dense_err.iter().zip(&hermite_err) {
        assert!(d < hm, "dense error {d:e} not below Hermite error {hm:e}");
    }
}

#[test]
fn order_5_also_backwards_in_time() {
    // From exp(sin 6) at t = 6 back to t = 0, where the solution is 1.
    let hs = halvings(0.3);
    let y0 = [ExpSin::exact(6.0)];
    let err: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let sol = run_steps(&ExpSin, (6.0, 0.0), &y0, &fixed_step_options(h));
            assert_eq!(sol.stats.n_steps, (6.0 / h).round() as u64);
            assert_eq!(*sol.t.last().unwrap(), 0.0);
            (sol.y_last().unwrap()[0] - 1.0).abs()
        })
        .collect();
    let p = log_log_slope(&hs, &err);
    eprintln!("backward y' = y cos t: errors {} slope {p:.3}", sci(&err));
    assert!((4.7..=5.3).contains(&p), "backward order {p}");
}

/// Global error at the end of an adaptive run with `rtol = atol = tol`.
fn adaptive_error<S: System>(
    sys: &S,
    span: (f64, f64),
    y0: &[f64],
    tol: f64,
    exact: &[f64],
) -> f64 {
    let sol = run_steps(sys, span, y0, &tol_options(tol));
    assert_eq!(sol.outcome, Ok(Status::Finished), "tol {tol}");
    assert_eq!(*sol.t.last().unwrap(), span.1);
    max_abs_diff(sol.y_last().unwrap(), exact)
}

const TOLS: [f64; 7] = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];

#[test]
fn error_is_proportional_to_the_tolerance_on_the_arenstorf_orbit() {
    // The orbit is periodic: after one period the exact solution is back at its initial value.
    // At 1e-4 and 1e-5 the orbit is already qualitatively off (errors 0.3 and 0.1), which flattens
    // the fit over the whole range a little; the asymptotic part alone is checked as well.
    let tols = &TOLS[..];
    let err: Vec<f64> = tols
        .iter()
        .map(|&tol| {
            adaptive_error(
                &Arenstorf,
                (0.0, Arenstorf::PERIOD),
                &Arenstorf::Y0,
                tol,
                &Arenstorf::Y0,
            )
        })
        .collect();
    let p = log_log_slope(tols, &err);
    eprintln!(
        "Arenstorf: tols {tols:?}\n  errors {} slope {p:.3}",
        sci(&err)
    );
    assert!(
        (0.7..=1.2).contains(&p),
        "tolerance proportionality slope {p}"
    );
    let p_tight = log_log_slope(&tols[2..], &err[2..]);
    eprintln!("  slope from 1e-6 on {p_tight:.3}");
    assert!(
        (0.7..=1.2).contains(&p_tight),
        "slope {p_tight} for tol <= 1e-6"
    );
}

#[test]
fn error_is_proportional_to_and_within_100_tol_for_analytic_problems() {
    type Case<'a> = (&'a str, &'a dyn Fn(f64) -> f64);
    let cases: [Case; 2] = [
        ("y' = y cos t", &|tol| {
            adaptive_error(&ExpSin, (0.0, 10.0), &[1.0], tol, &[ExpSin::exact(10.0)])
        }),
        ("y' = -2 t y^2", &|tol| {
            adaptive_error(&Riccati, (0.0, 10.0), &[1.0], tol, &[Riccati::exact(10.0)])
        }),
    ];
    for (name, err_of) in cases {
        let err: Vec<f64> = TOLS.iter().map(|&tol| err_of(tol)).collect();
        let p = log_log_slope(&TOLS, &err);
        eprintln!("{name}: errors {} slope {p:.3}", sci(&err));
        assert!((0.7..=1.2).contains(&p), "{name}: slope {p}");
        for (tol, e) in TOLS.iter().zip(&err) {
            assert!(
                *e <= 100.0 * tol,
                "{name}: error {e:e} > 100 tol at tol {tol:e}"
            );
        }
    }
    // The oscillator over ten periods (two components, absolute scale 1).
    let t_end = 20.0 * std::f64::consts::PI;
    let exact = Oscillator::exact(t_end);
    let err: Vec<f64> = TOLS
        .iter()
        .map(|&tol| adaptive_error(&Oscillator, (0.0, t_end), &[0.0, 1.0], tol, &exact))
        .collect();
    let p = log_log_slope(&TOLS, &err);
    eprintln!("oscillator: errors {} slope {p:.3}", sci(&err));
    assert!((0.7..=1.2).contains(&p), "oscillator: slope {p}");
    for (tol, e) in TOLS.iter().zip(&err) {
        assert!(
            *e <= 100.0 * tol,
            "oscillator: error {e:e} > 100 tol at tol {tol:e}"
        );
    }
}

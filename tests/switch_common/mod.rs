//! Helpers of the `model_switch_*` tests: runs of either friction law, the paper's stick-slip
//! cases, and the error measure of issue 4 (max abs error of the eight positions over uniform
//! output times).

// Each test binary uses a different subset of these helpers.
#![allow(dead_code)]

use stickslip::model::{Params, N_DOF, N_STATES};
pub use stickslip::ode::Options;
use stickslip::ode::{Output, Solution};
use stickslip::simulate::{simulate, Friction};

/// The Figs. 11-13 cases: light bobs, `kappa = 0.35`, belt speed `v_dr`.
pub fn fig11_13(v_dr: f64) -> Params {
    Params {
        m1: 0.1,
        m2: 0.1,
        kappa1: 0.35,
        kappa2: 0.35,
        v_dr,
        ..Params::default()
    }
}

/// Options with scalar tolerances and room for the stiff `tanh` runs.
pub fn options(rtol: f64, atol: f64) -> Options {
    Options {
        rtol: vec![rtol],
        atol: vec![atol],
        max_steps: 200_000_000,
        ..Options::default()
    }
}

/// `n` uniform times on `[0, t_end]`.
pub fn uniform(t_end: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| t_end * i as f64 / (n - 1) as f64).collect()
}

/// Integrates from `y0` over `[0, t_end]` and asserts success.
pub fn run_from(
    p: &Params,
    friction: Friction,
    y0: &[f64; N_STATES],
    t_end: f64,
    opts: &Options,
    output: Output,
) -> Solution {
    let sol = simulate(
        p,
        friction,
        (0.0, t_end),
        y0,
        opts,
        &output,
        &[],
        false,
        &mut || false,
    )
    .expect("valid input");
    assert!(
        sol.success(),
        "{:?} run failed: {:?}",
        friction,
        sol.outcome
    );
    sol
}

/// Integrates from the paper's zero state.
pub fn run(
    p: &Params,
    friction: Friction,
    t_end: f64,
    rtol: f64,
    atol: f64,
    output: Output,
) -> Solution {
    run_from(
        p,
        friction,
        &[0.0; N_STATES],
        t_end,
        &options(rtol, atol),
        output,
    )
}

/// Max abs difference of the eight positions over common output times.
pub fn max_position_error(a: &Solution, b: &Solution) -> f64 {
    assert_eq!(a.t, b.t, "compare at common output times");
    (0..a.t.len())
        .map(|i| {
            a.y_at(i)[..N_DOF]
                .iter()
                .zip(&b.y_at(i)[..N_DOF])
                .map(|(u, v)| (u - v).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// Least-squares slope of `log y` against `log x`.
pub fn log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

//! Convergence-order measurements shared by the tests of the methods of the family: fixed-step
//! runs of a given method, errors at the nodes and inside the steps, and their log-log slopes.
//! Included with `#[path = "common/orders.rs"] mod orders;` next to `mod common;`.

// Each test binary uses a different subset.
#![allow(dead_code)]

use stickslip::ode::{Method, Options, Output, Solution, Status, System};

use super::common::{dense_at, fixed_step_options, log_log_slope, max_abs_diff, run, sci};

/// Step sizes `h, h/2, h/4, h/8`.
pub fn halvings(h: f64) -> Vec<f64> {
    (0..4).map(|k| h / f64::powi(2.0, k)).collect()
}

/// Fixed steps `h` with `method` (the step ratio pinned to 1, tolerances that never reject).
pub fn fixed_options(method: Method, h: f64) -> Options {
    Options {
        method,
        ..fixed_step_options(h)
    }
}

/// A fixed-step run with dense output; checks that the steps really were all `h`.
pub fn fixed_run<S: System>(
    method: Method,
    sys: &S,
    span: (f64, f64),
    y0: &[f64],
    h: f64,
) -> Solution {
    let sol = run(
        sys,
        span,
        y0,
        &fixed_options(method, h),
        &Output::Steps,
        &[],
        true,
    );
    assert_eq!(sol.outcome, Ok(Status::Finished), "{method} h = {h}");
    let n = ((span.1 - span.0) / h).abs().round() as u64;
    assert_eq!(
        sol.stats.n_steps, n,
        "{method} h = {h}: not a fixed-step run"
    );
    assert_eq!(sol.stats.n_rejected, 0);
    sol
}

/// Largest error at the nodes (all of them: a single end point can sit on a cancellation) and
/// largest error at interior points of the steps, for each step size.
pub fn node_and_interior_errors<S: System>(
    method: Method,
    sys: &S,
    span: (f64, f64),
    y0: &[f64],
    hs: &[f64],
    exact: impl Fn(f64) -> Vec<f64>,
) -> (Vec<f64>, Vec<f64>) {
    let mut end_err = Vec::new();
    let mut mid_err = Vec::new();
    for &h in hs {
        let sol = fixed_run(method, sys, span, y0, h);
        let node = (0..sol.t.len())
            .map(|i| max_abs_diff(sol.y_at(i), &exact(sol.t[i])))
            .fold(0.0, f64::max);
        end_err.push(node);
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

/// The slopes of the node and interior errors, printed; errors must be above rounding level.
pub fn slopes(name: &str, hs: &[f64], end_err: &[f64], mid_err: &[f64]) -> (f64, f64) {
    let p_end = log_log_slope(hs, end_err);
    let p_mid = log_log_slope(hs, mid_err);
    eprintln!(
        "{name}: h {hs:?}\n  node errors {} slope {p_end:.3}\n  interior errors {} slope {p_mid:.3}",
        sci(end_err),
        sci(mid_err)
    );
    assert!(
        end_err.iter().all(|&e| e > 1e-14),
        "{name}: errors at rounding level"
    );
    (p_end, p_mid)
}

/// The largest interior error of the dense output of a *single* step of size `h` from the exact
/// initial value, for each `h`: the local error of the interpolant, `O(h^(q+1))` for a dense
/// output of order `q`.
pub fn local_dense_errors<S: System>(
    method: Method,
    sys: &S,
    t0: f64,
    y0: &[f64],
    hs: &[f64],
    exact: impl Fn(f64) -> Vec<f64>,
) -> Vec<f64> {
    hs.iter()
        .map(|&h| {
            let sol = fixed_run(method, sys, (t0, t0 + h), y0, h);
            [0.2, 0.4, 0.6, 0.8]
                .iter()
                .map(|th| {
                    let t = t0 + th * h;
                    max_abs_diff(&dense_at(&sol, t), &exact(t))
                })
                .fold(0.0, f64::max)
        })
        .collect()
}

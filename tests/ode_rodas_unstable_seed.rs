//! What the extremes case `masses-1e-3-long` meets, on a problem with an exact solution: a mode
//! that grows like `exp(lambda t)` from a seed far below `atol`. The error test
//! `|err_i| <= atol + rtol |y_i|` lets a step make an error of up to `atol` in the seed, that
//! is a large *relative* error, and the growth carries it to the end: the global error is
//! bounded by the tolerances times the amplification `exp(lambda T)`, not by `rtol` relative to
//! the solution. Below the seed, `atol` restores the relative accuracy. This is the problem's
//! conditioning; RODAS keeps its tolerances throughout.

mod common;

use common::run_steps;
use stickslip::ode::{Method, Options, Status, System};

/// `y0' = lambda y0` (the unstable mode) and `y1' = -y1 + cos t`, a slow component of order 1
/// that sets the step size while the mode is still below `atol`.
struct Unstable {
    lambda: f64,
}

impl Unstable {
    fn exact(&self, seed: f64, t: f64) -> [f64; 2] {
        // y1 = (cos t + sin t) / 2 + (y1(0) - 1/2) exp(-t), from y1(0) = 1.
        [
            seed * (self.lambda * t).exp(),
            0.5 * (t.cos() + t.sin()) + 0.5 * (-t).exp(),
        ]
    }
}

impl System for Unstable {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = self.lambda * y[0];
        dydt[1] = -y[1] + t.cos();
    }
    fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) -> bool {
        jac.copy_from_slice(&[self.lambda, 0.0, 0.0, -1.0]);
        true
    }
    fn time_derivative(&self, t: f64, _y: &[f64], dfdt: &mut [f64]) -> bool {
        dfdt.copy_from_slice(&[0.0, -t.sin()]);
        true
    }
}

/// The relative error of the unstable mode at the end of a RODAS run with tolerances
/// `rtol`, `atol`, and the largest error of the slow component over the run.
fn errors(sys: &Unstable, seed: f64, t_end: f64, rtol: f64, atol: f64) -> (f64, f64) {
    let opts = Options {
        rtol: vec![rtol],
        atol: vec![atol],
        ..Options::for_method(Method::Rodas)
    };
    let sol = run_steps(sys, (0.0, t_end), &[seed, 1.0], &opts);
    assert_eq!(sol.outcome, Ok(Status::Finished));
    let mut slow = 0.0_f64;
    for (i, &t) in sol.t.iter().enumerate() {
        slow = slow.max((sol.y_at(i)[1] - sys.exact(seed, t)[1]).abs());
    }
    let end = sol.y_last().expect("output")[0];
    let exact = sys.exact(seed, t_end)[0];
    eprintln!(
        "rtol {rtol:e} atol {atol:e}: {} steps, mode {end:.6e} (exact {exact:.6e}), slow {slow:.1e}",
        sol.stats.n_steps
    );
    (((end - exact) / exact).abs(), slow)
}

#[test]
fn a_mode_seeded_below_atol_is_accurate_to_atol_times_its_growth() {
    // The case's numbers: growth rate 300/s for 0.08 s (a factor 2.6e10), seed 1e-11 to reach
    // 0.26 at the end, the default tolerances rtol = 1e-6, atol = 1e-9.
    let sys = Unstable { lambda: 300.0 };
    let (seed, t_end) = (1e-11, 0.08);
    let growth = (sys.lambda * t_end).exp();
    let (rel, slow) = errors(&sys, seed, t_end, 1e-6, 1e-9);
    // Every component keeps its tolerance where it is resolved: the slow one to rtol ...
    assert!(slow < 1e-5, "slow component error {slow:e}");
    // ... and the mode's error at the end is within atol times the growth, the bound for a
    // method that keeps `atol` in every step (measured: 0.29 against 26), but far from rtol
    // relative: RODAS's steps are set by the slow component, `h lambda` reaches 1 and more, and
    // there its stability function is no close match of `exp` (it tends to 0 as `h lambda`
    // grows: L-stability), which the error test accepts while the mode is below `atol`.
    assert!(
        rel * seed * growth < 1e-9 * growth,
        "relative error {rel:e}"
    );
    assert!(rel > 1000.0 * 1e-6, "relative error of the mode {rel:e}");
    // With atol below rtol times the seed the mode is controlled relatively from the start.
    let (rel, _) = errors(&sys, seed, t_end, 1e-6, 1e-18);
    assert!(rel < 1e-4, "relative error of the mode {rel:e}");
}

//! The fused step-and-error path of DOPRI5 (`rk_step_with_error`, which computes the error
//! weights before the last evaluation) against the plain `rk_step` followed by `error_norm`, and
//! both against the definition of Hairer's norm evaluated here directly, in the order and with
//! the divisions of `dopri5.f` (HNW I, Eq. (II.4.11)).

use stickslip::model::{Params, StickSlip, N_STATES};
use stickslip::ode::step::{error_norm, rk_step, rk_step_with_error, StepWork, Tolerances};
use stickslip::ode::{System, DOPRI5};

/// A slip state of the paper's default case (t = 10 s), every component non-zero.
const Y: [f64; N_STATES] = [
    5.709_668e-4,
    -2.466_458e-4,
    -0.695_517_3,
    0.026_685_8,
    6.107_702e-4,
    2.689_428e-4,
    -0.699_587_3,
    0.026_630_9,
    0.070_584_7,
    -0.060_596_4,
    0.197_935_3,
    -0.023_374_4,
    0.074_727_4,
    0.064_180_6,
    0.160_435_2,
    -0.022_728_6,
];

/// `sqrt(mean((h sum_j e_j k_j / sk)^2))`, summed in component order, divisions as written.
fn norm_by_definition(h: f64, y: &[f64], w: &StepWork, rtol: f64, atol: f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..y.len() {
        let e: f64 = (0..7).map(|j| DOPRI5.e[j] * w.k[j][i]).sum();
        let sk = atol + rtol * y[i].abs().max(w.y_new[i].abs());
        sum += (h * e / sk).powi(2);
    }
    (sum / y.len() as f64).sqrt()
}

#[test]
fn fused_step_error_is_the_norm_of_the_plain_step() {
    let sys = StickSlip::new(Params::default()).unwrap();
    for (h, rtol) in [(1e-2, 1e-6), (2e-3, 1e-10), (5e-2, 1e-3), (-1e-2, 1e-6)] {
        let atol = 1e-3 * rtol;
        let tol = Tolerances::new(&[rtol], &[atol], N_STATES);
        let (mut a, mut b) = (StepWork::new(N_STATES), StepWork::new(N_STATES));
        sys.rhs(0.0, &Y, &mut a.k[0]);
        sys.rhs(0.0, &Y, &mut b.k[0]);
        rk_step(&sys, &DOPRI5, 0.0, &Y, h, &mut a);
        let plain = error_norm(&DOPRI5, h, &Y, &mut a, &tol);
        let fused = rk_step_with_error(&sys, &DOPRI5, 0.0, &Y, h, &mut b, &tol);
        // The same stages and the same norm, bit for bit: only the order of the work differs.
        assert_eq!(a.y_new, b.y_new);
        assert_eq!(a.k[6], b.k[6]);
        assert_eq!(plain.to_bits(), fused.to_bits());
        let direct = norm_by_definition(h, &Y, &a, rtol, atol);
        assert!(
            direct > 1e-6,
            "h = {h}: the test needs a non-trivial error ({direct})"
        );
        for (what, v) in [("error_norm", plain), ("rk_step_with_error", fused)] {
            let rel = (v - direct).abs() / direct;
            assert!(
                rel < 1e-13,
                "h = {h}, rtol = {rtol}: {what} {v} vs {direct} ({rel:e})"
            );
        }
    }
}

#[test]
fn an_overflowing_step_has_an_infinite_error() {
    // A finite derivative and a step that overflows the state: y_new is infinite, every stage
    // finite, and err / inf = 0 must not pass the test.
    struct Blow;
    impl System for Blow {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
            dydt[0] = if y[0].is_finite() { 1e300 } else { 0.0 };
            dydt[1] = 0.0;
        }
    }
    let tol = Tolerances::new(&[1e-6], &[1e-9], 2);
    let mut w = StepWork::new(2);
    Blow.rhs(0.0, &[0.0, 0.0], &mut w.k[0]);
    let err = rk_step_with_error(&Blow, &DOPRI5, 0.0, &[0.0, 0.0], 1e10, &mut w, &tol);
    assert!(w.y_new[0].is_infinite());
    assert_eq!(err, f64::INFINITY);
}

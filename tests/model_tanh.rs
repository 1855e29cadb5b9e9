//! The saturation shortcut of `Real::tanh` for `f64` (`stickslip::model::real`): beyond
//! `TANH_SATURATED` it answers `+-1` without calling the C library, which must be what the exact
//! function rounds to and what the library returns, and below it the library's value is passed
//! through unchanged.
//!
//! The oracle for the saturated range is the identity `1 - tanh(x) = 2 / (e^(2x) + 1) < 2 e^(-2x)`:
//! once that is below `2^-54`, half the spacing of the doubles just under 1, the correctly
//! rounded `tanh(x)` is 1.

use stickslip::model::real::{Real, TANH_SATURATED};

fn model_tanh(x: f64) -> f64 {
    <f64 as Real>::tanh(x)
}

#[test]
fn the_threshold_is_past_the_rounding_point_of_the_exact_function() {
    // 2 e^(-2x) at the threshold, in f64: its own relative error (1e-15) cannot bridge the
    // factor 6 between the bound (8.5e-18) and 2^-54 (5.6e-17).
    let gap = 2.0 * (-2.0 * TANH_SATURATED).exp();
    assert!(gap < 2f64.powi(-54) / 4.0, "1 - tanh(threshold) <= {gap:e}");
}

#[test]
fn saturated_arguments_give_one_as_the_library_does() {
    let mut x = TANH_SATURATED;
    while x < 1e6 {
        for v in [x, -x] {
            let got = model_tanh(v);
            assert_eq!(got.to_bits(), 1f64.copysign(v).to_bits(), "tanh({v})");
            assert_eq!(got.to_bits(), v.tanh().to_bits(), "library at {v}");
        }
        x = x * 1.0007 + 1e-3;
    }
    for v in [f64::INFINITY, f64::NEG_INFINITY, f64::MAX, -f64::MAX] {
        assert_eq!(model_tanh(v), v.tanh(), "tanh({v})");
    }
}

#[test]
fn below_the_threshold_the_library_value_is_returned() {
    // Dense near the threshold, where a shortcut taken too early would show, and spread over
    // the rest of the range, signed zeros included.
    let mut xs: Vec<f64> = (0..4000)
        .map(|i| TANH_SATURATED - 3.0 + 3.0 * i as f64 / 4000.0)
        .collect();
    xs.extend((0..400).map(|i| 10f64.powf(-20.0 + 21.3 * i as f64 / 400.0)));
    xs.extend([0.0, f64::MIN_POSITIVE, 5e-324]);
    xs.push(f64::from_bits(TANH_SATURATED.to_bits() - 1));
    for x in xs {
        for v in [x, -x] {
            assert!(v.abs() < TANH_SATURATED);
            assert_eq!(model_tanh(v).to_bits(), v.tanh().to_bits(), "tanh({v})");
        }
    }
    assert!(model_tanh(f64::NAN).is_nan());
}

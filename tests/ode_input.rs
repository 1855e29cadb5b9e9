//! Invalid input is rejected with an `InputError` before any integration, never with a panic or
//! a failed `Solution`.

mod common;

use common::{tol_options, try_run, Decay, Oscillator};
use stickslip::ode::{InputError, Options, Output, System};

fn osc(span: (f64, f64), y0: &[f64], opts: &Options, output: &Output) -> Result<(), InputError> {
    try_run(&Oscillator, span, y0, opts, output, &[], false).map(|_| ())
}

fn option_field(err: Result<(), InputError>) -> &'static str {
    match err {
        Err(InputError::Options(e)) => e.field,
        other => panic!("expected an options error, got {other:?}"),
    }
}

#[test]
fn valid_input_is_accepted() {
    assert!(osc((0.0, 1.0), &[0.0, 1.0], &Options::default(), &Output::Steps).is_ok());
    assert!(osc(
        (0.0, 1.0),
        &[0.0, 1.0],
        &Options::default(),
        &Output::Times(vec![0.0, 0.5, 1.0])
    )
    .is_ok());
    assert!(osc(
        (1.0, 0.0),
        &[0.0, 1.0],
        &Options::default(),
        &Output::Times(vec![1.0, 0.5, 0.0])
    )
    .is_ok());
    // Per-component tolerances of the right length, zero atol with positive rtol.
    let opts = Options {
        rtol: vec![1e-6, 1e-7],
        atol: vec![0.0],
        ..Options::default()
    };
    assert!(osc((0.0, 1.0), &[0.5, 1.0], &opts, &Output::Steps).is_ok());
    // Range ends that are allowed.
    let opts = Options {
        beta: 0.0,
        min_factor: 1.0,
        max_factor: 1.0,
        ..Options::default()
    };
    assert!(osc((0.0, 1.0), &[0.0, 1.0], &opts, &Output::Steps).is_ok());
    let opts = Options {
        beta: 0.2,
        ..Options::default()
    };
    assert!(osc((0.0, 1.0), &[0.0, 1.0], &opts, &Output::Steps).is_ok());
}

#[test]
fn empty_span() {
    assert_eq!(
        osc((1.5, 1.5), &[0.0, 1.0], &Options::default(), &Output::Steps),
        Err(InputError::EmptySpan(1.5))
    );
}

#[test]
fn non_finite_span_or_state() {
    for span in [
        (f64::NAN, 1.0),
        (0.0, f64::INFINITY),
        (0.0, f64::NAN),
        (f64::NEG_INFINITY, 0.0),
    ] {
        assert!(matches!(
            osc(span, &[0.0, 1.0], &Options::default(), &Output::Steps),
            Err(InputError::NotFinite { .. })
        ));
    }
    for y0 in [[f64::NAN, 1.0], [0.0, f64::INFINITY]] {
        match osc((0.0, 1.0), &y0, &Options::default(), &Output::Steps) {
            Err(InputError::NotFinite { what, value }) => {
                assert!(what.starts_with("y0"), "{what}");
                assert!(!value.is_finite());
            }
            other => panic!("expected NotFinite, got {other:?}"),
        }
    }
}

#[test]
fn wrong_state_length() {
    assert_eq!(
        osc(
            (0.0, 1.0),
            &[0.0, 1.0, 2.0],
            &Options::default(),
            &Output::Steps
        ),
        Err(InputError::Dimension {
            expected: 2,
            got: 3
        })
    );
    assert_eq!(
        try_run(
            &Decay { lambda: 1.0 },
            (0.0, 1.0),
            &[],
            &Options::default(),
            &Output::Steps,
            &[],
            false
        )
        .map(|_| ()),
        Err(InputError::Dimension {
            expected: 1,
            got: 0
        })
    );
}

#[test]
fn output_times_outside_the_span_or_not_monotone() {
    let bad_times: [(&str, (f64, f64), Vec<f64>); 7] = [
        ("before the start", (0.0, 1.0), vec![-0.1, 0.5]),
        ("after the end", (0.0, 1.0), vec![0.5, 1.0 + 1e-12]),
        ("decreasing", (0.0, 1.0), vec![0.2, 0.6, 0.4]),
        ("repeated", (0.0, 1.0), vec![0.2, 0.2]),
        ("NaN", (0.0, 1.0), vec![0.2, f64::NAN]),
        ("increasing in a backward run", (1.0, 0.0), vec![0.2, 0.6]),
        ("outside a backward span", (1.0, 0.0), vec![1.5]),
    ];
    for (what, span, times) in bad_times {
        let r = osc(
            span,
            &[0.0, 1.0],
            &Options::default(),
            &Output::Times(times),
        );
        assert!(matches!(r, Err(InputError::BadTimes(_))), "{what}: {r:?}");
    }
}

#[test]
fn options_out_of_range() {
    let d = Options::default;
    let cases: Vec<(&str, Options)> = vec![
        (
            "rtol",
            Options {
                rtol: vec![-1e-6],
                ..d()
            },
        ),
        (
            "atol",
            Options {
                atol: vec![f64::NAN],
                ..d()
            },
        ),
        (
            "rtol",
            Options {
                rtol: vec![1e-6, 1e-6, 1e-6],
                ..d()
            },
        ),
        (
            "rtol",
            Options {
                rtol: vec![0.0],
                atol: vec![0.0],
                ..d()
            },
        ),
        ("beta", Options { beta: 0.3, ..d() }),
        ("beta", Options { beta: -0.01, ..d() }),
        ("safety", Options { safety: 1.5, ..d() }),
        ("safety", Options { safety: 1.0, ..d() }),
        ("uround", Options { uround: 0.0, ..d() }),
        (
            "min_factor",
            Options {
                min_factor: 0.0,
                ..d()
            },
        ),
        (
            "min_factor",
            Options {
                min_factor: 1.5,
                ..d()
            },
        ),
        (
            "max_factor",
            Options {
                max_factor: 0.5,
                ..d()
            },
        ),
        (
            "max_factor",
            Options {
                max_factor: f64::INFINITY,
                ..d()
            },
        ),
        (
            "max_step",
            Options {
                max_step: 0.0,
                ..d()
            },
        ),
        (
            "max_step",
            Options {
                max_step: f64::NAN,
                ..d()
            },
        ),
        (
            "first_step",
            Options {
                first_step: Some(-0.1),
                ..d()
            },
        ),
        (
            "first_step",
            Options {
                first_step: Some(0.0),
                ..d()
            },
        ),
        (
            "max_steps",
            Options {
                max_steps: 0,
                ..d()
            },
        ),
        (
            "event_scan",
            Options {
                event_scan: 0,
                ..d()
            },
        ),
    ];
    for (field, opts) in cases {
        assert_eq!(
            option_field(osc((0.0, 1.0), &[0.0, 1.0], &opts, &Output::Steps)),
            field,
            "{opts:?}"
        );
    }
    // A mixed per-component tolerance with one bad entry.
    let opts = Options {
        atol: vec![1e-9, -1.0],
        ..tol_options(1e-6)
    };
    assert_eq!(
        option_field(osc((0.0, 1.0), &[0.0, 1.0], &opts, &Output::Steps)),
        "atol"
    );
}

/// A system whose admissible states are `y > 0`.
struct PositiveOnly;

impl System for PositiveOnly {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, _y: &[f64], dydt: &mut [f64]) {
        dydt[0] = -1.0;
    }
    fn check_state(&self, _t: f64, y: &[f64]) -> Result<(), String> {
        if y[0] > 0.0 {
            Ok(())
        } else {
            Err(format!("y = {} is not positive", y[0]))
        }
    }
}

#[test]
fn inadmissible_initial_state_is_an_input_error_and_later_a_singular_failure() {
    let r = try_run(
        &PositiveOnly,
        (0.0, 1.0),
        &[-1.0],
        &Options::default(),
        &Output::Steps,
        &[],
        false,
    );
    assert!(matches!(r, Err(InputError::InitialState(_))), "{r:?}");
    // y = 1 - t leaves the domain at t = 1: the run ends with a Singular failure at t >= 1.
    let sol = try_run(
        &PositiveOnly,
        (0.0, 3.0),
        &[1.0],
        &Options::default(),
        &Output::Steps,
        &[],
        false,
    )
    .unwrap();
    match &sol.outcome {
        Err(f) => {
            assert!(
                matches!(f.kind, stickslip::ode::FailureKind::Singular(_)),
                "{f:?}"
            );
            assert!(f.t >= 1.0 && f.t < 3.0, "{f:?}");
        }
        Ok(s) => panic!("expected a failure, got {s:?}"),
    }
}

//! Events located on the dense output: crossing times against analytic ones, directions,
//! terminal events, several crossings inside one step, simultaneous events, backward runs.

mod common;

use std::f64::consts::PI;

use common::{dense_at, max_abs_diff, run, tol_options, Decay, Oscillator};
use stickslip::ode::{Direction, Event, Options, Output, Solution, Status};

/// A run of the oscillator `(sin t, cos t)` with the given events.
fn oscillator_run(t_end: f64, events: &[Event<'_>], opts: &Options) -> Solution {
    run(
        &Oscillator,
        (0.0, t_end),
        &[0.0, 1.0],
        opts,
        &Output::Steps,
        events,
        true,
    )
}

fn assert_times(found: &[f64], expected: &[f64], tol: f64, what: &str) {
    assert_eq!(
        found.len(),
        expected.len(),
        "{what}: found {found:?}, expected {expected:?}"
    );
    for (f, e) in found.iter().zip(expected) {
        assert!(
            (f - e).abs() <= tol,
            "{what}: found {f}, expected {e} (diff {:e})",
            f - e
        );
    }
}

#[test]
fn zeros_of_sine_are_found_at_multiples_of_pi() {
    let events = [Event::new(|_t, y: &[f64]| y[0], Direction::Either, false)];
    let sol = oscillator_run(10.5 * PI, &events, &tol_options(1e-12));
    assert_eq!(sol.outcome, Ok(Status::Finished));
    // g(0) = 0 exactly at the start: a zero at the initial point is not a crossing.
    let expected: Vec<f64> = (1..=10).map(|k| k as f64 * PI).collect();
    let rec = &sol.events[0];
    let worst = rec
        .t
        .iter()
        .zip(&expected)
        .map(|(f, e)| (f - e).abs())
        .fold(0.0, f64::max);
    eprintln!("largest event-time error over 10 crossings: {worst:.3e}");
    assert_times(&rec.t, &expected, 1e-10, "y0 = 0");
    // The recorded states are the solution at the crossing: (0, +-1), within the accuracy.
    for (k, t) in rec.t.iter().enumerate() {
        let y = &rec.y[2 * k..2 * k + 2];
        assert!(
            max_abs_diff(y, &Oscillator::exact(*t)) <= 1e-10,
            "state at event {k}: {y:?}"
        );
        assert!(y[0].abs() <= 1e-10);
    }
}

#[test]
fn direction_selects_rising_or_falling_crossings() {
    let events = [
        Event::new(|_t, y: &[f64]| y[0], Direction::Rising, false),
        Event::new(|_t, y: &[f64]| y[0], Direction::Falling, false),
        Event::new(|_t, y: &[f64]| y[0], Direction::from_sign(0), false),
    ];
    let sol = oscillator_run(9.5 * PI, &events, &tol_options(1e-12));
    // sin t rises through 0 at even multiples of pi, falls at odd ones.
    let rising: Vec<f64> = (1..=4).map(|k| 2.0 * k as f64 * PI).collect();
    let falling: Vec<f64> = (0..5).map(|k| (2.0 * k as f64 + 1.0) * PI).collect();
    let both: Vec<f64> = (1..=9).map(|k| k as f64 * PI).collect();
    assert_times(&sol.events[0].t, &rising, 1e-10, "rising");
    assert_times(&sol.events[1].t, &falling, 1e-10, "falling");
    assert_times(&sol.events[2].t, &both, 1e-10, "either");
    assert_eq!(Direction::from_sign(1), Direction::Rising);
    assert_eq!(Direction::from_sign(-7), Direction::Falling);
    assert_eq!(Direction::Falling.sign(), -1);
}

#[test]
fn event_on_the_second_component_and_on_a_level() {
    // cos t = 0 at pi/2 + k pi; sin t = 1/2 at pi/6 + 2k pi and 5pi/6 + 2k pi.
    let events = [
        Event::new(|_t, y: &[f64]| y[1], Direction::Either, false),
        Event::new(|_t, y: &[f64]| y[0] - 0.5, Direction::Rising, false),
    ];
    let sol = oscillator_run(4.0 * PI, &events, &tol_options(1e-12));
    let cos_zeros: Vec<f64> = (0..4).map(|k| PI / 2.0 + k as f64 * PI).collect();
    let sin_half: Vec<f64> = (0..2).map(|k| PI / 6.0 + 2.0 * k as f64 * PI).collect();
    assert_times(&sol.events[0].t, &cos_zeros, 1e-10, "cos t = 0");
    // At the level crossing the slope is cos(pi/6) < 1, so the time error is a bit larger.
    assert_times(&sol.events[1].t, &sin_half, 2e-10, "sin t = 1/2 rising");
}

#[test]
fn terminal_event_stops_at_the_first_crossing_with_the_dense_state() {
    let events = [Event::new(|_t, y: &[f64]| y[0], Direction::Either, true)];
    let sol = oscillator_run(10.0, &events, &tol_options(1e-12));
    assert_eq!(sol.outcome, Ok(Status::TerminalEvent(0)));
    let rec = &sol.events[0];
    assert_times(&rec.t, &[PI], 1e-10, "terminal");
    let t_last = *sol.t.last().unwrap();
    assert_eq!(t_last, rec.t[0], "the run must end exactly at the event");
    assert!(t_last < 10.0);
    // The final state is the interpolant's value there, the same as recorded with the event.
    let y_last = sol.y_last().unwrap();
    assert_eq!(y_last, &rec.y[..]);
    assert!(max_abs_diff(y_last, &dense_at(&sol, t_last)) <= 1e-15);
    assert!(max_abs_diff(y_last, &[0.0, -1.0]) <= 1e-10);
    assert_eq!(sol.dense.as_ref().unwrap().span().unwrap().1, t_last);
}

#[test]
fn terminal_index_and_earlier_crossings_of_other_events() {
    // Event 1 (t = 5, terminal) stops the run; event 0 is recorded only before it (at pi).
    let events = [
        Event::new(|_t, y: &[f64]| y[0], Direction::Either, false),
        Event::new(|t, _y: &[f64]| t - 5.0, Direction::Rising, true),
    ];
    let sol = oscillator_run(20.0, &events, &tol_options(1e-10));
    assert_eq!(sol.outcome, Ok(Status::TerminalEvent(1)));
    assert_times(
        &sol.events[0].t,
        &[PI],
        1e-8,
        "non-terminal before the stop",
    );
    assert_times(&sol.events[1].t, &[5.0], 1e-12, "terminal at t = 5");
    assert_eq!(*sol.t.last().unwrap(), sol.events[1].t[0]);
    // A terminal event in the wrong direction does not stop anything.
    let events = [Event::new(
        |t, _y: &[f64]| t - 5.0,
        Direction::Falling,
        true,
    )];
    let sol = oscillator_run(20.0, &events, &tol_options(1e-10));
    assert_eq!(sol.outcome, Ok(Status::Finished));
    assert!(sol.events[0].t.is_empty());
    assert_eq!(*sol.t.last().unwrap(), 20.0);
}

#[test]
fn many_crossings_inside_one_long_step_are_all_found() {
    // y' = -y with a loose tolerance takes steps of about one time unit, while the event
    // g = sin(50 t) crosses zero every pi/50 ~ 0.063: each step holds a dozen crossings.
    let opts = Options {
        rtol: vec![1e-3],
        atol: vec![1e-6],
        event_scan: 64,
        ..Options::default()
    };
    let t_end = 10.0;
    let fast = |t: f64, _y: &[f64]| (50.0 * t).sin();
    let sol = run(
        &Decay { lambda: 1.0 },
        (0.0, t_end),
        &[1.0],
        &opts,
        &Output::Steps,
        &[Event::new(fast, Direction::Either, false)],
        false,
    );
    assert_eq!(sol.outcome, Ok(Status::Finished));
    let steps: Vec<f64> = sol.t.windows(2).map(|w| w[1] - w[0]).collect();
    let longest = steps.iter().cloned().fold(0.0, f64::max);
    let spacing = PI / 50.0;
    // Premises: the steps are long enough to hold several crossings, and the scan is fine
    // enough that no sub-interval holds two.
    let multi = steps.iter().filter(|&&h| h > 2.0 * spacing).count();
    eprintln!(
        "{} steps, longest {longest:.3}, {multi} with >= 2 crossings",
        steps.len()
    );
    assert!(
        multi >= steps.len() / 2,
        "steps too short for the test: {steps:?}"
    );
    assert!(longest / opts.event_scan as f64 <= 0.5 * spacing);
    let n_expected = (t_end / spacing).floor() as usize;
    let expected: Vec<f64> = (1..=n_expected).map(|k| k as f64 * spacing).collect();
    assert_eq!(n_expected, 159);
    assert_times(&sol.events[0].t, &expected, 1e-10, "sin(50 t) = 0");

    // With the default scan of 4 samples per step the same run misses crossings (the check above
    // is therefore not vacuous).
    let coarse = Options {
        event_scan: 4,
        ..opts.clone()
    };
    let sol = run(
        &Decay { lambda: 1.0 },
        (0.0, t_end),
        &[1.0],
        &coarse,
        &Output::Steps,
        &[Event::new(fast, Direction::Either, false)],
        false,
    );
    eprintln!(
        "event_scan 4 finds {} of {n_expected}",
        sol.events[0].t.len()
    );
    assert!(sol.events[0].t.len() < n_expected);
}

#[test]
fn two_crossings_in_one_step_of_a_state_event() {
    // g = y0 - 0.99 on the oscillator: sin t exceeds 0.99 only on (asin 0.99, pi - asin 0.99),
    // an interval of length 0.28. With fixed steps of 0.6 the step [1.2, 1.8] holds both the
    // rising and the falling crossing, and g is negative at both of its ends.
    let a = 0.99f64.asin();
    let h = 0.6;
    let g = |_t: f64, y: &[f64]| y[0] - 0.99;
    for (scan, expected) in [(8, vec![a, PI - a]), (1, vec![])] {
        let opts = Options {
            event_scan: scan,
            ..common::fixed_step_options(h)
        };
        let sol = oscillator_run(2.0 * PI, &[Event::new(g, Direction::Either, false)], &opts);
        assert!(
            sol.t.windows(2).any(|w| w[0] < a && w[1] > PI - a),
            "no step holds both crossings"
        );
        // The location is limited by the accuracy of the coarse steps (slope cos(asin 0.99) = 0.14).
        assert_times(
            &sol.events[0].t,
            &expected,
            1e-3,
            &format!("sin t = 0.99, event_scan {scan}"),
        );
    }
}

#[test]
fn simultaneous_events_are_both_reported() {
    // Two different functions with the same zero: y0 (= sin t) and t - pi, plus 2 y0.
    let events = [
        Event::new(|_t, y: &[f64]| y[0], Direction::Falling, false),
        Event::new(|t, _y: &[f64]| t - PI, Direction::Rising, false),
        Event::new(|_t, y: &[f64]| 2.0 * y[0], Direction::Falling, false),
    ];
    let sol = oscillator_run(4.0, &events, &tol_options(1e-12));
    for (i, rec) in sol.events.iter().enumerate() {
        assert_times(&rec.t, &[PI], 1e-10, &format!("event {i}"));
    }
    // Simultaneous terminal events (two functions with the same zero set, so that their roots
    // on the interpolant coincide): the run stops once, at pi, with both recorded. (With
    // t - pi instead, the state event is located 1e-13 earlier on the interpolant, and the
    // run rightly stops before t - pi has changed sign.)
    let events = [
        Event::new(|_t, y: &[f64]| y[0], Direction::Falling, true),
        Event::new(
            |_t, y: &[f64]| y[0] * (2.0 + y[1] * y[1]),
            Direction::Falling,
            true,
        ),
    ];
    let sol = oscillator_run(4.0, &events, &tol_options(1e-12));
    assert!(matches!(sol.outcome, Ok(Status::TerminalEvent(_))));
    assert!((*sol.t.last().unwrap() - PI).abs() <= 1e-10);
    for (i, rec) in sol.events.iter().enumerate() {
        assert_times(&rec.t, &[PI], 1e-10, &format!("terminal event {i}"));
    }
}

#[test]
fn events_in_a_backward_run() {
    // From (0, 1) at t = 0 back to t = -7: sin t = 0 at -pi and -2pi. Going backwards sin t
    // first rises through 0 at -pi (it is positive on (-2 pi, -pi)); Rising/Falling refer to
    // the direction of integration.
    let events = [
        Event::new(|_t, y: &[f64]| y[0], Direction::Either, false),
        Event::new(|_t, y: &[f64]| y[0], Direction::Rising, false),
    ];
    let sol = run(
        &Oscillator,
        (0.0, -7.0),
        &[0.0, 1.0],
        &tol_options(1e-12),
        &Output::Steps,
        &events,
        false,
    );
    assert_eq!(sol.outcome, Ok(Status::Finished));
    assert_times(&sol.events[0].t, &[-PI, -2.0 * PI], 1e-10, "backward zeros");
    assert_times(&sol.events[1].t, &[-PI], 1e-10, "backward rising");
}

#[test]
fn event_times_are_accurate_to_the_tolerance_on_a_decay() {
    // y = exp(-t) crosses 1/2 at ln 2 and 0.1 at ln 10.
    let events = [
        Event::new(|_t, y: &[f64]| y[0] - 0.5, Direction::Falling, false),
        Event::new(|_t, y: &[f64]| y[0] - 0.1, Direction::Falling, true),
    ];
    let sol = run(
        &Decay { lambda: 1.0 },
        (0.0, 5.0),
        &[1.0],
        &tol_options(1e-12),
        &Output::Steps,
        &events,
        false,
    );
    assert_eq!(sol.outcome, Ok(Status::TerminalEvent(1)));
    assert_times(&sol.events[0].t, &[2f64.ln()], 1e-10, "y = 1/2");
    assert_times(&sol.events[1].t, &[10f64.ln()], 1e-10, "y = 0.1");
    assert!((sol.y_last().unwrap()[0] - 0.1).abs() <= 1e-12);
}

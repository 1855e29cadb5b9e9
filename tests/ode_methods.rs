//! The same machinery for every method of the family: dense output that meets the step states,
//! events located on the interpolant, restarts at switching surfaces, output at requested times,
//! integration backwards, typed failures; and `Method::Auto`, which picks an explicit method by
//! tolerance and hands a stiff run over to RODAS.

mod common;

use std::f64::consts::{PI, SQRT_2};

use common::{max_abs_diff, reference_options, run, run_steps, Oscillator, StiffLinear};
use stickslip::ode::{
    DenseKind, DenseOutput, Direction, Event, FailureKind, Method, Options, Output, Solution,
    Status, System,
};

const METHODS: [Method; 3] = [Method::Dopri5, Method::Dop853, Method::Rodas];

fn opts(method: Method, tol: f64) -> Options {
    reference_options(method, tol)
}

/// `x'' = -sign(x)` from `(1, 0)`, declaring `x` as switching function: crossings at
/// `sqrt 2 (2k + 1)`, piecewise parabolas in between (as in `tests/ode_switches.rs`).
struct BangBang;

impl BangBang {
    fn exact(t: f64) -> [f64; 2] {
        let s = SQRT_2;
        let tau = t.rem_euclid(4.0 * s);
        if tau <= s {
            [1.0 - tau * tau / 2.0, -tau]
        } else if tau <= 3.0 * s {
            let u = tau - s;
            [-s * u + u * u / 2.0, -s + u]
        } else {
            let u = tau - 3.0 * s;
            [s * u - u * u / 2.0, s - u]
        }
    }
}

impl System for BangBang {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = if y[0] > 0.0 { -1.0 } else { 1.0 };
    }
    fn n_switches(&self) -> usize {
        1
    }
    fn switches(&self, _t: f64, y: &[f64], out: &mut [f64]) {
        out[0] = y[0];
    }
}

fn dense(sol: &Solution) -> &DenseOutput {
    sol.dense.as_ref().expect("dense output")
}

#[test]
fn dense_output_meets_the_step_states_and_is_accurate_for_every_method() {
    let t_end = 10.0;
    for method in METHODS {
        let sol = run(
            &Oscillator,
            (0.0, t_end),
            &[0.0, 1.0],
            &opts(method, 1e-8),
            &Output::Steps,
            &[],
            true,
        );
        assert_eq!(sol.outcome, Ok(Status::Finished), "{method}");
        let d = dense(&sol);
        assert_eq!(d.len() as u64, sol.stats.n_accepted);
        let kind = match method {
            Method::Dopri5 => DenseKind::Dopri5,
            Method::Dop853 => DenseKind::Dop853,
            _ => DenseKind::Rodas,
        };
        assert!(d.kinds().iter().all(|&k| k == kind), "{method}");
        let mut out = [0.0; 2];
        for (i, &t) in sol.t.iter().enumerate() {
            d.eval(t, &mut out).unwrap();
            assert!(
                max_abs_diff(&out, sol.y_at(i)) <= 1e-14,
                "{method} at node {t}"
            );
        }
        let mut worst: f64 = 0.0;
        for k in 0..=1000 {
            let t = t_end * k as f64 / 1000.0;
            d.eval(t, &mut out).unwrap();
            worst = worst.max(max_abs_diff(&out, &Oscillator::exact(t)));
        }
        eprintln!("{method}: dense error {worst:.2e} ({})", sol.stats);
        assert!(worst < 1e-6, "{method}: dense error {worst:e}");
        // Rebuilt from its parts, the interpolant is the same.
        let (ts, te, h, r) = d.parts();
        let copy = DenseOutput::from_parts_with_kinds(
            2,
            ts.to_vec(),
            te.to_vec(),
            h.to_vec(),
            r.to_vec(),
            d.kinds().to_vec(),
        )
        .unwrap();
        let mut again = [0.0; 2];
        copy.eval(3.3, &mut again).unwrap();
        d.eval(3.3, &mut out).unwrap();
        assert_eq!(out, again);
    }
}

#[test]
fn events_are_located_on_the_interpolant_for_every_method() {
    // sin t = 0 falling at t = pi, 3 pi, ...; the last one terminal.
    for method in METHODS {
        let events = [
            Event::new(|_t, y: &[f64]| y[0], Direction::Falling, false),
            Event::new(|_t, y: &[f64]| y[0] - 0.5, Direction::Rising, false),
        ];
        let sol = run(
            &Oscillator,
            (0.0, 20.0),
            &[0.0, 1.0],
            &opts(method, 1e-9),
            &Output::Steps,
            &events,
            false,
        );
        assert_eq!(sol.outcome, Ok(Status::Finished), "{method}");
        let falls = &sol.events[0].t;
        assert_eq!(falls.len(), 3, "{method}: {falls:?}");
        for (k, t) in falls.iter().enumerate() {
            let exact = PI * (2 * k + 1) as f64;
            assert!((t - exact).abs() < 1e-7, "{method}: zero at {t} vs {exact}");
        }
        let rises = &sol.events[1].t;
        assert_eq!(rises.len(), 4, "{method}: {rises:?}");
        assert!((rises[0] - PI / 6.0).abs() < 1e-7, "{method}: {}", rises[0]);
        let terminal = [Event::new(
            |_t, y: &[f64]| y[0] + 0.5,
            Direction::Falling,
            true,
        )];
        let sol = run(
            &Oscillator,
            (0.0, 20.0),
            &[0.0, 1.0],
            &opts(method, 1e-9),
            &Output::Steps,
            &terminal,
            true,
        );
        assert_eq!(sol.outcome, Ok(Status::TerminalEvent(0)), "{method}");
        let t_stop = *sol.t.last().unwrap();
        assert!(
            (t_stop - 7.0 * PI / 6.0).abs() < 1e-7,
            "{method}: stopped at {t_stop}"
        );
        assert_eq!(dense(&sol).span().unwrap().1, t_stop);
    }
}

#[test]
fn every_method_restarts_at_switching_surfaces() {
    let t_end = 20.0;
    for method in METHODS {
        let sol = run_steps(&BangBang, (0.0, t_end), &[1.0, 0.0], &opts(method, 1e-10));
        assert_eq!(sol.outcome, Ok(Status::Finished), "{method}");
        assert_eq!(sol.stats.n_switches, 7, "{method}: {}", sol.stats);
        let worst = (0..sol.t.len())
            .map(|j| max_abs_diff(sol.y_at(j), &BangBang::exact(sol.t[j])))
            .fold(0.0, f64::max);
        eprintln!("{method} bang-bang: error {worst:.2e} ({})", sol.stats);
        assert!(worst <= 1e-6, "{method}: error {worst:e}");
    }
}

#[test]
fn output_times_and_backward_runs_work_for_every_method() {
    let times: Vec<f64> = (0..=20).map(|k| 10.0 - 0.5 * k as f64).collect();
    let y10 = Oscillator::exact(10.0);
    for method in METHODS {
        let sol = run(
            &Oscillator,
            (10.0, 0.0),
            &y10,
            &opts(method, 1e-9),
            &Output::Times(times.clone()),
            &[],
            false,
        );
        assert_eq!(sol.outcome, Ok(Status::Finished), "{method}");
        assert_eq!(sol.t, times);
        for (i, &t) in times.iter().enumerate() {
            let e = max_abs_diff(sol.y_at(i), &Oscillator::exact(t));
            assert!(e < 1e-6, "{method} at t = {t}: {e:e}");
        }
    }
}

#[test]
fn failures_are_typed_for_every_method() {
    for method in METHODS {
        let o = Options {
            max_steps: 10,
            ..opts(method, 1e-10)
        };
        let sol = run_steps(&Oscillator, (0.0, 100.0), &[0.0, 1.0], &o);
        assert!(
            matches!(sol.outcome, Err(ref f) if f.kind == FailureKind::MaxSteps { max_steps: 10 }),
            "{method}: {:?}",
            sol.outcome
        );
        assert_eq!(sol.t.len() as u64, sol.stats.n_accepted + 1);
    }
    // DOP853 stops on stiffness as dop853.f does (IDID = -4) when asked.
    let o = Options {
        stop_on_stiffness: true,
        stiffness_interval: 1,
        ..opts(Method::Dop853, 1e-6)
    };
    let sol = run_steps(&StiffLinear { lambda: 1e5 }, (0.0, 1.0), &[1.0], &o);
    assert!(
        matches!(sol.outcome, Err(ref f) if f.kind == FailureKind::Stiff),
        "{:?}",
        sol.outcome
    );
}

#[test]
fn auto_picks_the_explicit_method_by_tolerance() {
    for (tol, expected) in [(1e-6, Method::Dopri5), (1e-11, Method::Dop853)] {
        let auto = run_steps(
            &Oscillator,
            (0.0, 20.0),
            &[0.0, 1.0],
            &opts(Method::Auto, tol),
        );
        let fixed = run_steps(&Oscillator, (0.0, 20.0), &[0.0, 1.0], &opts(expected, tol));
        assert_eq!(auto.stats.method, expected);
        assert_eq!(auto.stats.switched_at, None);
        // Non-stiff: exactly the run of the chosen method.
        assert_eq!(auto.stats, fixed.stats);
        assert_eq!(auto.y, fixed.y);
    }
}

#[test]
fn auto_hands_a_stiff_run_over_to_rodas() {
    let sys = StiffLinear { lambda: 1e5 };
    let span = (0.0, 10.0);
    let auto = run(
        &sys,
        span,
        &[1.0],
        &opts(Method::Auto, 1e-6),
        &Output::Steps,
        &[],
        true,
    );
    let explicit = run_steps(&sys, span, &[1.0], &opts(Method::Dopri5, 1e-6));
    for sol in [&auto, &explicit] {
        assert_eq!(sol.outcome, Ok(Status::Finished));
        let err = (0..sol.t.len())
            .map(|i| (sol.y_at(i)[0] - sol.t[i].cos()).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-5, "error {err:e}");
    }
    let s = auto.stats;
    eprintln!("auto: {s}\ndopri5: {}", explicit.stats);
    assert_eq!(s.method, Method::Dopri5);
    let t_switch = s.switched_at.expect("auto switched to RODAS");
    // The switch follows the 15 stiff steps that opened the span, early in the run.
    assert!(t_switch > 0.0 && t_switch < 1e-2, "switched at {t_switch}");
    assert_eq!(auto.stiff_spans.len(), 1);
    assert!(auto.stiff_spans[0].0 < t_switch && auto.stiff_spans[0].1 <= t_switch);
    assert!(s.n_jac > 0 && s.n_lu > 0);
    assert!(s.n_steps * 100 < explicit.stats.n_steps);
    // The dense output covers both phases: DOPRI5 segments, then Rosenbrock ones (at rtol
    // 1e-6 Rodas5P's, with RODAS's in the window where the two are compared).
    let kinds = dense(&auto).kinds();
    let stiff = |k: DenseKind| matches!(k, DenseKind::Rodas | DenseKind::Rodas5p);
    let first_rodas = kinds.iter().position(|&k| stiff(k)).unwrap();
    assert!(kinds[..first_rodas].iter().all(|&k| k == DenseKind::Dopri5));
    assert!(kinds[first_rodas..].iter().all(|&k| stiff(k)));
    assert_eq!(kinds.last(), Some(&DenseKind::Rodas5p));
    let mut y = [0.0];
    let mut worst: f64 = 0.0;
    for k in 0..=1000 {
        let t = 10.0 * k as f64 / 1000.0;
        dense(&auto).eval(t, &mut y).unwrap();
        worst = worst.max((y[0] - t.cos()).abs());
    }
    // At the nodes the solution is within the tolerance; inside the long Rosenbrock steps (up
    // to 0.75) the interpolants keep to their orders with a constant that the stiffness raises
    // (RODAS's cubic: 6e-3 here; see `tests/ode_rodas_convergence.rs`).
    let h_max = auto.t.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    eprintln!("auto dense error {worst:e}, longest step {h_max}");
    assert!(worst < 0.1 * h_max.powi(4), "dense error {worst:e}");
}

#[test]
fn stiff_spans_and_stiff_steps_are_recorded_for_explicit_methods() {
    // Stiff from the start to the end: one span covering almost everything; every step stiff.
    let sol = run_steps(
        &StiffLinear { lambda: 1e4 },
        (0.0, 2.0),
        &[1.0],
        &opts(Method::Dopri5, 1e-6),
    );
    let s = sol.stats;
    eprintln!("{s} spans {:?}", sol.stiff_spans);
    assert_eq!(sol.stiff_spans.len(), 1);
    let (a, b) = sol.stiff_spans[0];
    assert!(a < 0.01 && b > 1.99, "span {a}..{b}");
    assert!(s.n_stiff_steps as f64 > 0.95 * s.n_accepted as f64);
    // A non-stiff run has none, and the test off means none.
    let calm = run_steps(
        &Oscillator,
        (0.0, 20.0),
        &[0.0, 1.0],
        &opts(Method::Dop853, 1e-8),
    );
    assert!(calm.stiff_spans.is_empty() && calm.stats.n_stiff_steps == 0);
    let off = Options {
        stiffness_interval: 0,
        ..opts(Method::Dopri5, 1e-6)
    };
    let quiet = run_steps(&StiffLinear { lambda: 1e4 }, (0.0, 2.0), &[1.0], &off);
    assert!(quiet.stiff_spans.is_empty() && quiet.stats.n_stiff_steps == 0);
}

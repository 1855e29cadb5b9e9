//! Output of a run: the dense output against the step states, its continuity across steps, its
//! accuracy against analytic solutions, the exact end of the span, `Output::Times`, and
//! integration backwards in time.

mod common;

use common::{
    dense_at, max_abs_diff, run, tol_options, Decay, ExpSin, Oscillator, Rotation, VanDerPol,
};
use stickslip::ode::{DenseOutput, Output, Solution, Status, System};

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    let scale = a
        .iter()
        .chain(b)
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-300);
    max_abs_diff(a, b) / scale
}

/// The single segment `i` of a dense output, as its own interpolant (through the public parts).
fn segment(d: &DenseOutput, i: usize) -> DenseOutput {
    let (ts, te, h, r) = d.parts();
    let m = r.len() / h.len();
    DenseOutput::from_parts(
        d.dim(),
        vec![ts[i]],
        vec![te[i]],
        vec![h[i]],
        r[i * m..(i + 1) * m].to_vec(),
    )
    .expect("consistent parts")
}

fn eval(d: &DenseOutput, t: f64) -> Vec<f64> {
    let mut out = vec![0.0; d.dim()];
    d.eval(t, &mut out).expect("inside the span");
    out
}

fn vdp_run() -> Solution {
    let sol = run(
        &VanDerPol { mu: 5.0 },
        (0.0, 12.0),
        &[2.0, 0.0],
        &tol_options(1e-8),
        &Output::Steps,
        &[],
        true,
    );
    assert_eq!(sol.outcome, Ok(Status::Finished));
    assert!(sol.t.len() > 50);
    sol
}

/// How far the interpolant at a node may be from the node state: rounding of the state, plus
/// the rounding of the node time itself, since `(t - t_start) / h` is 1 only up to an ulp of `t`
/// divided by `h` (so the interpolant is evaluated up to one ulp of `t` away from the node).
fn node_tolerance(t: f64, y: &[f64], f: &[f64]) -> f64 {
    let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let fmax = f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    1e-14 * scale + 2.0 * f64::EPSILON * t.abs() * fmax
}

fn check_nodes_and_continuity<S: System>(sys: &S, sol: &Solution) {
    let d = sol.dense.as_ref().unwrap();
    assert_eq!(d.len(), sol.t.len() - 1, "one segment per accepted step");
    let (ts, te, _, _) = d.parts();
    let mut f = vec![0.0; sol.n];
    for (i, &t) in sol.t.iter().enumerate() {
        let y = sol.y_at(i);
        sys.rhs(t, y, &mut f);
        let tol = node_tolerance(t, y, &f);
        let diff = max_abs_diff(&eval(d, t), y);
        assert!(
            diff <= tol,
            "node {i} (t = {t}): difference {diff:e} > {tol:e}"
        );
        if i == 0 || i == sol.t.len() - 1 {
            continue;
        }
        // Segment i - 1 ends where segment i starts, and both give the node state there.
        assert_eq!(te[i - 1], t);
        assert_eq!(ts[i], t);
        let left = eval(&segment(d, i - 1), t);
        let right = eval(&segment(d, i), t);
        assert!(max_abs_diff(&left, &right) <= tol, "jump at t = {t}");
        // The derivative is continuous too (the interpolant is C1, with slope f at the nodes):
        // one-sided differences on each side.
        let dt = 1e-6
            * (te[i] - ts[i]).abs().min((te[i - 1] - ts[i - 1]).abs())
            * (te[i] - ts[i]).signum();
        let a = eval(&segment(d, i - 1), t - dt);
        let b = eval(&segment(d, i), t + dt);
        for c in 0..sol.n {
            let (dl, dr) = ((left[c] - a[c]) / dt, (b[c] - right[c]) / dt);
            let slack = 1e-4 * f[c].abs().max(1.0);
            assert!(
                (dl - f[c]).abs() <= slack && (dr - f[c]).abs() <= slack,
                "derivative at {t}: {dl} {dr} {}",
                f[c]
            );
        }
    }
}

#[test]
fn dense_output_reproduces_the_step_states_and_is_continuous() {
    // Rotation: |f| = |y|, so the node tolerance is 1e-14 relative up to the time ulp.
    let rot = Rotation { omega: 1.0 };
    let sol = run(
        &rot,
        (0.0, 20.0),
        &[1.0, 0.0],
        &tol_options(1e-9),
        &Output::Steps,
        &[],
        true,
    );
    for (i, &t) in sol.t.iter().enumerate() {
        let r = rel_diff(&dense_at(&sol, t), sol.y_at(i));
        assert!(
            r <= 1e-14,
            "rotation node {i} (t = {t}): relative difference {r:e}"
        );
    }
    check_nodes_and_continuity(&rot, &sol);
    // Van der Pol with mu = 5: fast and slow phases, derivatives large against the state.
    check_nodes_and_continuity(&VanDerPol { mu: 5.0 }, &vdp_run());
}

#[test]
fn dense_output_is_accurate_between_the_steps() {
    for tol in [1e-6, 1e-9, 1e-12] {
        let sol = run(
            &ExpSin,
            (0.0, 10.0),
            &[1.0],
            &tol_options(tol),
            &Output::Steps,
            &[],
            true,
        );
        let mut worst: f64 = 0.0;
        for k in 0..=2000 {
            let t = 10.0 * k as f64 / 2000.0;
            worst = worst.max((dense_at(&sol, t)[0] - ExpSin::exact(t)).abs());
        }
        eprintln!("y' = y cos t, tol {tol:e}: dense error {worst:.3e}");
        assert!(worst <= 100.0 * tol, "tol {tol}: dense error {worst:e}");
    }
}

#[test]
fn dense_output_outside_its_span_is_none() {
    let sol = run(
        &Oscillator,
        (0.0, 2.0),
        &[0.0, 1.0],
        &tol_options(1e-8),
        &Output::Steps,
        &[],
        true,
    );
    let d = sol.dense.as_ref().unwrap();
    assert_eq!(d.span(), Some((0.0, 2.0)));
    let mut out = [0.0; 2];
    assert!(d.eval(-1e-9, &mut out).is_none());
    assert!(d.eval(2.0 + 1e-9, &mut out).is_none());
    assert!(d.eval(0.0, &mut out).is_some());
    assert_eq!(out, [0.0, 1.0]);
    // Without the flag there is no dense output.
    let sol = run(
        &Oscillator,
        (0.0, 2.0),
        &[0.0, 1.0],
        &tol_options(1e-8),
        &Output::Steps,
        &[],
        false,
    );
    assert!(sol.dense.is_none());
}

#[test]
fn last_output_time_is_exactly_the_end_of_the_span() {
    // Ends that no sum of steps hits exactly in floating point.
    for (t0, t_end) in [
        (0.0, 0.3),
        (0.1, 1.0 / 3.0),
        (0.0, std::f64::consts::E),
        (1e3, 1e3 + 0.7),
        (0.0, 100.0),
    ] {
        for tol in [1e-4, 1e-10] {
            let sol = run(
                &Oscillator,
                (t0, t_end),
                &[0.0, 1.0],
                &tol_options(tol),
                &Output::Steps,
                &[],
                true,
            );
            assert_eq!(sol.outcome, Ok(Status::Finished));
            assert_eq!(sol.t[0], t0);
            assert_eq!(
                *sol.t.last().unwrap(),
                t_end,
                "span ({t0}, {t_end}), tol {tol}"
            );
            assert_eq!(sol.dense.as_ref().unwrap().span(), Some((t0, t_end)));
            assert!(
                sol.t.windows(2).all(|w| w[1] > w[0]),
                "times not increasing"
            );
            // The end state is the solution at the end (phase t - t0 from (0, 1)).
            let exact = Oscillator::exact(t_end - t0);
            assert!(max_abs_diff(sol.y_last().unwrap(), &exact) <= 1e4 * tol);
        }
    }
}

#[test]
fn output_times_are_exactly_the_requested_ones() {
    let times: Vec<f64> = (0..=40)
        .map(|k| 0.25 * k as f64 + if k % 3 == 1 { 1e-3 } else { 0.0 })
        .collect();
    let times: Vec<f64> = times.into_iter().filter(|&t| t <= 10.0).collect();
    let sol = run(
        &Oscillator,
        (0.0, 10.0),
        &[0.0, 1.0],
        &tol_options(1e-10),
        &Output::Times(times.clone()),
        &[],
        false,
    );
    assert_eq!(sol.outcome, Ok(Status::Finished));
    assert_eq!(
        sol.t, times,
        "output times must be bitwise the requested ones"
    );
    assert_eq!(sol.y.len(), 2 * times.len());
    for (i, &t) in times.iter().enumerate() {
        assert!(
            max_abs_diff(sol.y_at(i), &Oscillator::exact(t)) <= 1e-8,
            "t = {t}"
        );
    }
    // A subset that includes neither end.
    let inner = vec![0.5, 3.0, 7.25];
    let sol = run(
        &Oscillator,
        (0.0, 10.0),
        &[0.0, 1.0],
        &tol_options(1e-10),
        &Output::Times(inner.clone()),
        &[],
        false,
    );
    assert_eq!(sol.t, inner);
    // No requested time: no output at all, but the run still happens.
    let sol = run(
        &Oscillator,
        (0.0, 10.0),
        &[0.0, 1.0],
        &tol_options(1e-10),
        &Output::Times(vec![]),
        &[],
        false,
    );
    assert!(sol.t.is_empty() && sol.y.is_empty());
    assert!(sol.stats.n_accepted > 0);
    assert!(sol.y_last().is_none());
}

#[test]
fn output_times_agree_with_dense_output() {
    let times: Vec<f64> = (0..=60).map(|k| 0.2 * k as f64).collect();
    let sol = run(
        &VanDerPol { mu: 5.0 },
        (0.0, 12.0),
        &[2.0, 0.0],
        &tol_options(1e-8),
        &Output::Times(times.clone()),
        &[],
        true,
    );
    assert_eq!(sol.t, times);
    for (i, &t) in times.iter().enumerate() {
        assert!(
            rel_diff(sol.y_at(i), &dense_at(&sol, t)) <= 1e-14,
            "t = {t}"
        );
    }
}

#[test]
fn backward_integration_of_decay_and_oscillator() {
    // y' = -y from y(0) = 1 back to t = -3: y = e^3.
    let decay = Decay { lambda: 1.0 };
    let sol = run(
        &decay,
        (0.0, -3.0),
        &[1.0],
        &tol_options(1e-10),
        &Output::Steps,
        &[],
        true,
    );
    assert_eq!(sol.outcome, Ok(Status::Finished));
    assert_eq!(*sol.t.last().unwrap(), -3.0);
    assert!(
        sol.t.windows(2).all(|w| w[1] < w[0]),
        "times not decreasing"
    );
    for (i, &t) in sol.t.iter().enumerate() {
        let e = decay.exact(0.0, 1.0, t);
        assert!((sol.y_at(i)[0] - e).abs() <= 1e-8 * e, "t = {t}");
    }
    for k in 0..=30 {
        let t = -0.1 * k as f64;
        let e = decay.exact(0.0, 1.0, t);
        assert!(
            (dense_at(&sol, t)[0] - e).abs() <= 1e-8 * e,
            "dense at t = {t}"
        );
    }
    assert_eq!(sol.dense.as_ref().unwrap().span(), Some((0.0, -3.0)));

    // Oscillator from t = 0 back to -20: (sin t, cos t) for negative t.
    let sol = run(
        &Oscillator,
        (0.0, -20.0),
        &[0.0, 1.0],
        &tol_options(1e-10),
        &Output::Steps,
        &[],
        true,
    );
    assert_eq!(*sol.t.last().unwrap(), -20.0);
    for (i, &t) in sol.t.iter().enumerate() {
        assert!(
            max_abs_diff(sol.y_at(i), &Oscillator::exact(t)) <= 1e-8,
            "t = {t}"
        );
    }
    let mut out = [0.0; 2];
    assert!(sol.dense.as_ref().unwrap().eval(0.5, &mut out).is_none());
    assert!(max_abs_diff(&dense_at(&sol, -12.345), &Oscillator::exact(-12.345)) <= 1e-8);

    // Forward to 5, then back to 0 from the computed end state: back at (0, 1).
    let rot = Rotation { omega: 2.0 };
    let fwd = run(
        &rot,
        (0.0, 5.0),
        &[1.0, 0.0],
        &tol_options(1e-11),
        &Output::Steps,
        &[],
        false,
    );
    let y5 = fwd.y_last().unwrap().to_vec();
    assert!(max_abs_diff(&y5, &rot.exact(0.0, [1.0, 0.0], 5.0)) <= 1e-9);
    let back = run(
        &rot,
        (5.0, 0.0),
        &y5,
        &tol_options(1e-11),
        &Output::Steps,
        &[],
        false,
    );
    assert!(max_abs_diff(back.y_last().unwrap(), &[1.0, 0.0]) <= 2e-9);
}

#[test]
fn backward_output_times() {
    let times = vec![0.0, -0.5, -1.0, -2.5, -4.0];
    let decay = Decay { lambda: 0.5 };
    let sol = run(
        &decay,
        (0.0, -4.0),
        &[2.0],
        &tol_options(1e-10),
        &Output::Times(times.clone()),
        &[],
        false,
    );
    assert_eq!(sol.t, times);
    for (i, &t) in times.iter().enumerate() {
        let e = decay.exact(0.0, 2.0, t);
        assert!((sol.y_at(i)[0] - e).abs() <= 1e-8 * e);
    }
}

//! Switching functions: a system that declares where its right-hand side is not smooth gets a
//! restart exactly on the surface, counted in `stats.n_switches`, with the analytic piecewise
//! solution reproduced afterwards.

mod common;

use std::f64::consts::SQRT_2;

use common::{dense_at, run, run_steps, tol_options};
use stickslip::ode::{Output, Solution, Status, System};

/// `y' = 1` below `y = 1`, `y' = -2 (y - 2)` above: the surface is crossed transversally at
/// `t = 1` (slope 1 before, 2 after), then `y = 2 - exp(-2 (t - 1))`. (The brief's `-2` above the
/// surface would instead push the solution back into it, a sliding mode with no classical
/// solution past `t = 1`.)
struct Kink {
    declare: bool,
}

impl Kink {
    fn exact(t: f64) -> f64 {
        if t <= 1.0 {
            t
        } else {
            2.0 - (-2.0 * (t - 1.0)).exp()
        }
    }
}

impl System for Kink {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = if y[0] < 1.0 { 1.0 } else { -2.0 * (y[0] - 2.0) };
    }
    fn n_switches(&self) -> usize {
        usize::from(self.declare)
    }
    fn switches(&self, _t: f64, y: &[f64], out: &mut [f64]) {
        if self.declare {
            out[0] = y[0] - 1.0;
        }
    }
}

/// `x'' = -sign(x)`: from `(1, 0)` a periodic orbit of piecewise parabolas with period `4 sqrt 2`,
/// crossing `x = 0` at `sqrt 2 (2k + 1)`.
struct BangBang {
    declare: bool,
}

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
        usize::from(self.declare)
    }
    fn switches(&self, _t: f64, y: &[f64], out: &mut [f64]) {
        if self.declare {
            out[0] = y[0];
        }
    }
}

/// A source switched on at `t = 1`: `y' = 0` before, `y' = 1` after (a switch in time).
struct SwitchedOn;

impl System for SwitchedOn {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, _y: &[f64], dydt: &mut [f64]) {
        dydt[0] = if t < 1.0 { 0.0 } else { 1.0 };
    }
    fn n_switches(&self) -> usize {
        1
    }
    fn switches(&self, t: f64, _y: &[f64], out: &mut [f64]) {
        out[0] = t - 1.0;
    }
}

/// Output indices `i` whose switching value has the other sign than at `i - 1` (`g(i)` is on
/// the far side, zero counting as the far side).
fn sign_changes(sol: &Solution, g: impl Fn(f64, &[f64]) -> f64) -> Vec<usize> {
    (1..sol.t.len())
        .filter(|&i| {
            let (a, b) = (g(sol.t[i - 1], sol.y_at(i - 1)), g(sol.t[i], sol.y_at(i)));
            (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0)
        })
        .collect()
}

#[test]
fn kink_restarts_on_the_surface_and_follows_the_second_branch() {
    let tol = 1e-12;
    let sol = run(
        &Kink { declare: true },
        (0.0, 3.0),
        &[0.0],
        &tol_options(tol),
        &Output::Steps,
        &[],
        true,
    );
    let s = sol.stats;
    assert_eq!(sol.outcome, Ok(Status::Finished));
    assert_eq!(s.n_switches, 1, "{s}");
    // A restart costs exactly one fresh evaluation of f on the far side.
    assert_eq!(s.n_rhs, 2 + 6 * s.n_steps + s.n_switches);
    // The output holds the restart point: on the surface (to the root finder's bracket, far
    // side), at the analytic crossing time.
    let crossings = sign_changes(&sol, |_t, y| y[0] - 1.0);
    assert_eq!(crossings.len(), 1);
    let i = crossings[0];
    let (t_r, y_r) = (sol.t[i], sol.y_at(i)[0]);
    eprintln!(
        "restart at t - 1 = {:.3e}, y - 1 = {:.3e} ({s})",
        t_r - 1.0,
        y_r - 1.0
    );
    assert!(
        (0.0..=1e-11).contains(&(y_r - 1.0)),
        "restart state y - 1 = {:e}",
        y_r - 1.0
    );
    assert!((t_r - 1.0).abs() <= 1e-9, "restart at t = {t_r}");
    // After it, the analytic second branch, at the outputs and on the dense output.
    let mut worst: f64 = 0.0;
    for (j, &t) in sol.t.iter().enumerate() {
        worst = worst.max((sol.y_at(j)[0] - Kink::exact(t)).abs());
    }
    for k in 0..=300 {
        let t = 1.0 + 2.0 * k as f64 / 300.0;
        worst = worst.max((dense_at(&sol, t)[0] - Kink::exact(t)).abs());
    }
    eprintln!("kink: largest error {worst:.3e}");
    assert!(worst <= 1e-9, "error {worst:e}");
    // The segment that straddled the surface was cut at the restart.
    let d = sol.dense.as_ref().unwrap();
    let (ts, te, _, _) = d.parts();
    assert!(te.contains(&t_r) && ts.contains(&t_r));
}

#[test]
fn time_switch_restarts_at_the_switching_time() {
    // g = t - 1 does not depend on the interpolant, so the restart is at t = 1 to the bracket
    // width. The state there comes from the interpolant of the accepted step that straddled
    // t = 1, whose accuracy the error estimate does not control well (its error is ~30 tol).
    let sol = run_steps(&SwitchedOn, (0.0, 4.0), &[0.0], &tol_options(1e-12));
    assert_eq!(sol.outcome, Ok(Status::Finished));
    assert_eq!(sol.stats.n_switches, 1);
    let i = sign_changes(&sol, |t, _y| t - 1.0)[0];
    assert!(
        (sol.t[i] - 1.0).abs() <= 1e-11,
        "restart at t = {}",
        sol.t[i]
    );
    let mut worst: f64 = 0.0;
    for (j, &t) in sol.t.iter().enumerate() {
        worst = worst.max((sol.y_at(j)[0] - (t - 1.0).max(0.0)).abs());
    }
    eprintln!(
        "switched source: restart at t - 1 = {:.3e}, largest error {worst:.3e}",
        sol.t[i] - 1.0
    );
    assert!(worst <= 1e-9, "error {worst:e}");
}

#[test]
fn bang_bang_oscillator_restarts_at_every_crossing() {
    let t_end = 20.0;
    let sol = run_steps(
        &BangBang { declare: true },
        (0.0, t_end),
        &[1.0, 0.0],
        &tol_options(1e-12),
    );
    assert_eq!(sol.outcome, Ok(Status::Finished));
    let expected: Vec<f64> = (0..)
        .map(|k| SQRT_2 * (2 * k + 1) as f64)
        .take_while(|&t| t < t_end)
        .collect();
    assert_eq!(expected.len(), 7);
    assert_eq!(sol.stats.n_switches, 7, "{}", sol.stats);
    assert_eq!(sol.stats.n_rhs, 2 + 6 * sol.stats.n_steps + 7);
    let restarts = sign_changes(&sol, |_t, y| y[0]);
    assert_eq!(restarts.len(), 7);
    for (&i, &tc) in restarts.iter().zip(&expected) {
        assert!(
            (sol.t[i] - tc).abs() <= 1e-9,
            "restart at {} for crossing {tc}",
            sol.t[i]
        );
        assert!(
            sol.y_at(i)[0].abs() <= 1e-11,
            "restart off the surface: x = {:e}",
            sol.y_at(i)[0]
        );
    }
    let worst = sol
        .t
        .iter()
        .enumerate()
        .map(|(j, &t)| common::max_abs_diff(sol.y_at(j), &BangBang::exact(t)))
        .fold(0.0, f64::max);
    eprintln!("bang-bang: largest error {worst:.3e} ({})", sol.stats);
    assert!(worst <= 1e-8, "error {worst:e}");
}

#[test]
fn undeclared_switches_are_neither_counted_nor_restarted() {
    let sol = run_steps(
        &Kink { declare: false },
        (0.0, 3.0),
        &[0.0],
        &tol_options(1e-12),
    );
    assert_eq!(sol.stats.n_switches, 0);
    assert_eq!(sol.stats.n_rhs, 2 + 6 * sol.stats.n_steps);
    // Without a restart the first output past the surface is an ordinary step end, not a point on
    // the surface.
    let i = sign_changes(&sol, |_t, y| y[0] - 1.0)[0];
    assert!(
        sol.y_at(i)[0] - 1.0 > 1e-11,
        "y - 1 = {:e}",
        sol.y_at(i)[0] - 1.0
    );
}

/// Rejected steps of the same problem with and without declared switches.
fn rejections(declare: bool, tol: f64) -> (u64, u64) {
    let k = run_steps(&Kink { declare }, (0.0, 3.0), &[0.0], &tol_options(tol))
        .stats
        .n_rejected;
    let b = run_steps(
        &BangBang { declare },
        (0.0, 20.0),
        &[1.0, 0.0],
        &tol_options(tol),
    )
    .stats
    .n_rejected;
    (k, b)
}

#[test]
fn declared_switches_need_fewer_rejected_steps() {
    for tol in [1e-6, 1e-9, 1e-12] {
        let (k_plain, b_plain) = rejections(false, tol);
        let (k_sw, b_sw) = rejections(true, tol);
        eprintln!("tol {tol:e}: kink rejected {k_plain} -> {k_sw}, bang-bang {b_plain} -> {b_sw}");
        assert!(k_sw < k_plain, "kink at tol {tol}: {k_sw} vs {k_plain}");
        assert!(
            b_sw < b_plain,
            "bang-bang at tol {tol}: {b_sw} vs {b_plain}"
        );
    }
}

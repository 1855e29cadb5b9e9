mod common;
use common::*;
use std::f64::consts::PI;
use stickslip::ode::*;
#[test]
fn scratch() {
    for lvl in [0.99, 0.999] {
    for tol in [1e-4, 1e-5, 1e-6, 1e-7, 1e-8] {
        let opts = Options { rtol: vec![tol], atol: vec![tol], event_scan: 16, ..Options::default() };
        let ev = [Event::new(move |_t, y: &[f64]| y[0] - lvl, Direction::Either, false)];
        let sol = run(&Oscillator, (0.0, 2.0*PI), &[0.0, 1.0], &opts, &Output::Steps, &ev, false);
        let a = f64::asin(lvl);
        let both = sol.t.windows(2).any(|w| w[0] < a && w[1] > PI - a);
        eprintln!("lvl {lvl} tol {tol}: both {both} found {:?} err {:?}", sol.events[0].t, sol.events[0].t.iter().zip([a, PI-a]).map(|(x,y)| x-y).collect::<Vec<_>>());
    }}
    for tol in [1e-8, 1e-10, 1e-12] {
        for k in 0..3 {
            let g2: Box<dyn Fn(f64, &[f64]) -> f64 + Send + Sync> = match k { 0 => Box::new(|_t, y: &[f64]| 3.0 * y[0]), 1 => Box::new(|_t, y: &[f64]| y[0] + y[0].powi(3)), _ => Box::new(|_t, y: &[f64]| y[0] * (2.0 + y[1]*y[1])) };
            let ev = [Event::new(|_t, y: &[f64]| y[0], Direction::Falling, true), Event { g: g2, direction: Direction::Falling, terminal: true }];
            let sol = run(&Oscillator, (0.0, 4.0), &[0.0, 1.0], &tol_options(tol), &Output::Steps, &ev, false);
            eprintln!("tol {tol} k {k}: {:?} {:?} {:?}", sol.outcome, sol.events[0].t, sol.events[1].t);
        }
    }
}

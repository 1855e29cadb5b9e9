//! Integrator overhead in thread CPU time: `overhead = (run - rhs) / run`, with `run` one whole
//! 20 s run from the zero state (output at every step, no events) and `rhs` the right-hand side
//! evaluated back to back at the states that run visited. Best of `REPS` for each, so that
//! what another process does to the caches and the clock counts as little as possible. The
//! criterion figures and the three rhs estimates of `scene.rs` say the same on a quiet machine;
//! this one stays readable on a loaded one. `cargo bench --bench cpu_overhead`.

#[allow(dead_code)] // the shared module serves several benches; this one uses part of it
mod common;

use std::hint::black_box;

use common::{fig11_params, options, recorded_run, run};
use stickslip::model::{Params, StickSlip, N_STATES};
use stickslip::ode::{Method, System};

/// The calling thread's CPU time in seconds (`CLOCK_THREAD_CPUTIME_ID`).
fn cpu() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid, exclusive pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

fn best(reps: usize, mut f: impl FnMut()) -> f64 {
    (0..reps)
        .map(|_| {
            let t0 = cpu();
            f();
            cpu() - t0
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    // `cargo test --benches` runs bench targets without `--bench`: do nothing there.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let cases: [(&str, Params, Method, f64, usize); 5] = [
        (
            "default dopri5 1e-6",
            Params::default(),
            Method::Dopri5,
            1e-6,
            200,
        ),
        (
            "default dopri5 1e-10",
            Params::default(),
            Method::Dopri5,
            1e-10,
            40,
        ),
        (
            "default dop853 1e-8",
            Params::default(),
            Method::Dop853,
            1e-8,
            60,
        ),
        (
            "default dop853 1e-12",
            Params::default(),
            Method::Dop853,
            1e-12,
            20,
        ),
        ("fig11 dopri5 1e-6", fig11_params(), Method::Dopri5, 1e-6, 5),
    ];
    println!("thread CPU time, best of the repetitions; rhs at the run's own states");
    println!(
        "{:<22} {:>7} {:>6} {:>10} {:>9} {:>8} {:>9}",
        "case", "n_rhs", "steps", "run [ms]", "ns/rhs", "ovhd", "ns/step"
    );
    for (name, params, method, rtol, reps) in cases {
        let sys = StickSlip::new(params).expect("valid parameters");
        let opts = stickslip::ode::Options {
            method,
            ..options(rtol)
        };
        let (sol, states) = recorded_run(&sys, &opts);
        let t_run = best(reps, || drop(black_box(run(black_box(&sys), &opts))));
        let mut d = [0.0; N_STATES];
        let t_rhs = best(reps, || {
            for y in black_box(&states) {
                sys.rhs(0.0, y, &mut d);
                black_box(&d);
            }
        });
        let n = states.len() as f64;
        println!(
            "{:<22} {:>7} {:>6} {:>10.3} {:>9.1} {:>7.1}% {:>9.0}",
            name,
            sol.stats.n_rhs,
            sol.stats.n_steps,
            t_run * 1e3,
            t_rhs / n * 1e9,
            (t_run - t_rhs) / t_run * 100.0,
            (t_run - t_rhs) / sol.stats.n_steps as f64 * 1e9,
        );
    }
}

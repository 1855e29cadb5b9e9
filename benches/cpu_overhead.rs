//! Integrator overhead in thread CPU time: `overhead = (run - rhs) / run`, with `run` one whole
//! 20 s run from the zero state (output at every step, no events) and `rhs` the right-hand side
//! evaluated at the states that run visited, in the same order. Best of the repetitions for
//! each, the timings taken in turn within each repetition, so that what another process does
//! to the caches and the clock counts as little as possible and alike for all of them.
//! `cargo bench --bench cpu_overhead`.
//!
//! The evaluations are timed two ways:
//! - **chained** (the `ns/rhs` and `ovhd` columns): each evaluation's argument waits for the
//!   previous evaluation's result, through an OR of the result's bits (masked to zero) into
//!   every component of the next argument. In a run every stage's argument is built from the
//!   previous stage's derivative, so no evaluation can start before the one before it is done:
//!   this is what the evaluations cost inside the run. The chaining itself (building the next
//!   argument from the result, as the stage sums do in a run) is timed with a copy in place of
//!   the evaluation (`chain` column) and subtracted: it is the integrator's share.
//! - **independent** (`free` columns): back to back at the recorded states, where the
//!   out-of-order core overlaps consecutive evaluations. That is cheaper than a run can ever
//!   evaluate, so its overhead figure is an upper bound.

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

/// `eval` at each state in turn, each argument made to wait for the previous result: its bits,
/// ORed together and masked with a zero the compiler cannot see, are ORed into every component.
fn chained(states: &[[f64; N_STATES]], mut eval: impl FnMut(&[f64], &mut [f64])) {
    let zero = black_box(0u64);
    let (mut carry, mut d) = (0u64, [0.0; N_STATES]);
    for y in black_box(states) {
        let arg: [f64; N_STATES] = std::array::from_fn(|j| f64::from_bits(y[j].to_bits() | carry));
        eval(&arg, &mut d);
        carry = d.iter().fold(0u64, |acc, v| acc | v.to_bits()) & zero;
    }
    black_box(&d);
}

/// One evaluation as a call that the compiler may not inline into the timing loops. Inlined
/// there, the evaluation and the loop's own work (the chaining, the stores) overlap in ways
/// that depend on the compiler's choices: when `StickSlip::rhs` became inlinable across crates
/// the chained figure fell from 61 to 45 ns while the free one rose from 51 to 56 ns, with the
/// run itself 3 % faster. As a call, each evaluation is timed whole; a run that inlines its
/// evaluations pays at most this for them, so the overhead figures are upper bounds.
#[inline(never)]
fn called_rhs(sys: &StickSlip, y: &[f64], d: &mut [f64]) {
    sys.rhs(0.0, y, d);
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
    println!("thread CPU time, best of the repetitions; rhs at the run's own states, chained");
    println!("(each waits for the one before, as in a run) and free (back to back)");
    println!(
        "{:<22} {:>7} {:>6} {:>9} {:>7} {:>7} {:>8} {:>6} {:>7} {:>7}",
        "case",
        "n_rhs",
        "steps",
        "run [ms]",
        "ns/rhs",
        "ovhd",
        "ns/step",
        "chain",
        "free ns",
        "free ov"
    );
    for (name, params, method, rtol, reps) in cases {
        let sys = StickSlip::new(params).expect("valid parameters");
        let opts = stickslip::ode::Options {
            method,
            ..options(rtol)
        };
        let (sol, states) = recorded_run(&sys, &opts);
        // The four timings in turn within each repetition, so that a quiet (or busy) spell of
        // the machine reaches the run and the evaluations it is compared with alike.
        let mut d = [0.0; N_STATES];
        let [mut t_run, mut t_rhs, mut t_chained, mut t_chain] = [f64::INFINITY; 4];
        for _ in 0..reps {
            t_run = t_run.min(best(1, || drop(black_box(run(black_box(&sys), &opts)))));
            t_rhs = t_rhs.min(best(1, || {
                for y in black_box(&states) {
                    called_rhs(&sys, y, &mut d);
                    black_box(&d);
                }
            }));
            t_chained = t_chained.min(best(1, || chained(&states, |y, d| called_rhs(&sys, y, d))));
            t_chain = t_chain.min(best(1, || chained(&states, |y, d| d.copy_from_slice(y))));
        }
        let n = states.len() as f64;
        let t_eval = t_chained - t_chain;
        println!(
            "{:<22} {:>7} {:>6} {:>9.3} {:>7.1} {:>6.1}% {:>8.0} {:>6.1} {:>7.1} {:>6.1}%",
            name,
            sol.stats.n_rhs,
            sol.stats.n_steps,
            t_run * 1e3,
            t_eval / n * 1e9,
            (t_run - t_eval) / t_run * 100.0,
            (t_run - t_eval) / sol.stats.n_steps as f64 * 1e9,
            t_chain / n * 1e9,
            t_rhs / n * 1e9,
            (t_run - t_rhs) / t_run * 100.0,
        );
    }
}

//! Lyapunov exponents against known answers: the Lorenz system's spectrum by Benettin's method
//! and by two trajectories, a linear system's exact exponents, the sum of the exponents against
//! the mean trace of the Jacobian, and the paper's model (sum rule with its exact Jacobian).

mod analysis_support;

use analysis_support::{Linear, Lorenz};
use stickslip::analysis::{
    largest_exponent_divergence, lyapunov_spectrum, DivergenceOptions, LyapunovOptions,
};
use stickslip::model::{Params, StickSlip};
use stickslip::ode::Options;

fn no_interrupt() -> impl FnMut() -> bool {
    || false
}

fn tight(rtol: f64) -> Options {
    Options {
        rtol: vec![rtol],
        atol: vec![rtol * 1e-2],
        max_steps: 50_000_000,
        ..Options::default()
    }
}

#[test]
fn lorenz_spectrum_benettin() {
    let opts = LyapunovOptions {
        n_exponents: 3,
        transient: 20.0,
        renorm_interval: 0.5,
        trace: true,
        ode: tight(1e-9),
        ..LyapunovOptions::default()
    };
    let mut stop = no_interrupt();
    let r = lyapunov_spectrum(
        &Lorenz::default(),
        (0.0, 2020.0),
        &[1.0, 1.0, 1.0],
        &opts,
        &mut stop,
    )
    .unwrap();
    let l = &r.exponents;
    eprintln!(
        "Lorenz exponents {l:?}, trace mean {:?}, renorm {}",
        r.trace_mean, r.n_renorm
    );
    assert!((l[0] - 0.906).abs() < 0.03, "lambda_1 = {}", l[0]);
    assert!(l[1].abs() < 0.03, "lambda_2 = {}", l[1]);
    assert!((l[2] + 14.572).abs() < 0.1, "lambda_3 = {}", l[2]);
    // Liouville: the sum is the mean trace, -(sigma + 1 + beta), to rounding.
    let sum: f64 = l.iter().sum();
    let trace = r.trace_mean.unwrap();
    assert!((trace + 41.0 / 3.0).abs() < 1e-9, "mean trace {trace}");
    assert!(
        (sum - trace).abs() < 1e-6,
        "sum {sum} vs mean trace {trace}"
    );
    // History: sampled evenly, converging to the final value.
    assert_eq!(r.history_t.len(), opts.history_points);
    let last = &r.history[r.history.len() - 3..];
    assert_eq!(last, &l[..]);
}

#[test]
fn lorenz_largest_by_two_trajectories() {
    let opts = DivergenceOptions {
        d0: 1e-8,
        renorm_interval: 0.5,
        transient: 20.0,
        ode: tight(1e-10),
        ..DivergenceOptions::default()
    };
    let mut stop = no_interrupt();
    let r = largest_exponent_divergence(
        &Lorenz::default(),
        &Lorenz::default(),
        (0.0, 2020.0),
        &[1.0, 1.0, 1.0],
        &opts,
        &mut stop,
    )
    .unwrap();
    eprintln!("Lorenz two-trajectory exponent {}", r.exponent);
    assert!(
        (r.exponent - 0.906).abs() < 0.03,
        "lambda_1 = {}",
        r.exponent
    );
}

#[test]
fn linear_system_exact_exponents() {
    let sys = Linear {
        a: -0.3,
        w: 2.0,
        d: 1.7,
    };
    let opts = LyapunovOptions {
        n_exponents: 3,
        renorm_interval: 0.25,
        trace: true,
        ode: tight(1e-10),
        ..LyapunovOptions::default()
    };
    let mut stop = no_interrupt();
    let r = lyapunov_spectrum(&sys, (0.0, 200.0), &[1.0, 0.5, -0.2], &opts, &mut stop).unwrap();
    let mut l = r.exponents.clone();
    l.sort_by(|a, b| b.total_cmp(a));
    // The rotation block gives -0.3 twice (up to the 1/T oscillation of the finite run).
    for (got, want) in l.iter().zip([-0.3, -0.3, -1.7]) {
        assert!((got - want).abs() < 0.02, "{l:?}");
    }
    assert!((l.iter().sum::<f64>() + 2.3).abs() < 1e-8);
}

#[test]
fn options_are_checked() {
    let mut stop = no_interrupt();
    let sys = Lorenz::default();
    let bad = |o: LyapunovOptions| {
        let mut s = || false;
        lyapunov_spectrum(&sys, (0.0, 10.0), &[1.0, 1.0, 1.0], &o, &mut s).unwrap_err()
    };
    for (field, o) in [
        (
            "n_exponents",
            LyapunovOptions {
                n_exponents: 4,
                ..LyapunovOptions::default()
            },
        ),
        (
            "renorm_interval",
            LyapunovOptions {
                renorm_interval: 0.0,
                ..LyapunovOptions::default()
            },
        ),
        (
            "t_span",
            LyapunovOptions {
                transient: 20.0,
                ..LyapunovOptions::default()
            },
        ),
    ] {
        let e = bad(o).to_string();
        assert!(e.contains(field), "{e}");
    }
    let e = lyapunov_spectrum(
        &sys,
        (0.0, 10.0),
        &[1.0],
        &LyapunovOptions::default(),
        &mut stop,
    )
    .unwrap_err();
    assert!(e.to_string().contains("length 3"), "{e}");
}

/// The paper's Fig. 13 case: the full spectrum's sum equals the mean trace of the exact
/// Jacobian, through all the stick phases (where the tangent vectors separate fastest).
#[test]
fn model_sum_equals_mean_trace() {
    let p = Params {
        m1: 0.1,
        m2: 0.1,
        kappa1: 0.35,
        kappa2: 0.35,
        v_dr: 0.1,
        ..Params::default()
    };
    let sys = StickSlip::new(p).unwrap();
    let opts = LyapunovOptions {
        n_exponents: 16,
        transient: 3.0,
        renorm_interval: 0.05,
        trace: true,
        ode: tight(1e-8),
        ..LyapunovOptions::default()
    };
    let mut stop = no_interrupt();
    let r = lyapunov_spectrum(&sys, (0.0, 7.0), &[0.0; 16], &opts, &mut stop).unwrap();
    let sum: f64 = r.exponents.iter().sum();
    let trace = r.trace_mean.unwrap();
    eprintln!(
        "model: exponents {:?}\n sum {sum} trace {trace} renorm {} redone {} rhs {}",
        r.exponents, r.n_renorm, r.n_redone, r.stats.n_rhs
    );
    assert!(
        (sum - trace).abs() < 1e-3 * trace.abs(),
        "sum {sum} vs mean trace {trace}"
    );
}

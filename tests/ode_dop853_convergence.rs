//! DOP853's convergence orders and work counters: fixed steps give global order 8 at the nodes,
//! its dense output has local order 8 (a continuous extension of order 7), adaptive runs have
//! errors proportional to the tolerance, and the evaluations follow `dop853.f`'s `NFCN`.

mod common;
#[path = "common/orders.rs"]
mod orders;

use common::{log_log_slope, max_abs_diff, run, run_steps, sci, Arenstorf, ExpSin, Oscillator};
use orders::{halvings, local_dense_errors, node_and_interior_errors, slopes};
use stickslip::ode::{Method, Options, Output, Status};

const M: Method = Method::Dop853;

fn opts(tol: f64) -> Options {
    Options {
        rtol: vec![tol],
        atol: vec![tol],
        ..Options::for_method(M)
    }
}

#[test]
fn fixed_step_order_8_on_exp_sin() {
    let hs = halvings(1.0);
    let (e, m) = node_and_interior_errors(M, &ExpSin, (0.0, 8.0), &[1.0], &hs, |t| {
        vec![ExpSin::exact(t)]
    });
    let (p_end, p_mid) = slopes("dop853 y' = y cos t", &hs, &e, &m);
    assert!((7.5..=8.7).contains(&p_end), "node order {p_end}");
    assert!(p_mid >= 7.3, "interior order {p_mid}");
}

#[test]
fn fixed_step_order_8_on_the_oscillator() {
    let hs = halvings(1.0);
    let (e, m) = node_and_interior_errors(M, &Oscillator, (0.0, 16.0), &[0.0, 1.0], &hs, |t| {
        Oscillator::exact(t).to_vec()
    });
    let (p_end, p_mid) = slopes("dop853 oscillator", &hs, &e, &m);
    assert!((7.5..=8.7).contains(&p_end), "node order {p_end}");
    assert!(p_mid >= 7.3, "interior order {p_mid}");
}

#[test]
fn the_dense_output_has_local_order_8() {
    let hs = halvings(0.8);
    let err = local_dense_errors(M, &ExpSin, 0.3, &[ExpSin::exact(0.3)], &hs, |t| {
        vec![ExpSin::exact(t)]
    });
    let p = log_log_slope(&hs, &err);
    eprintln!("dop853 local dense errors {} slope {p:.3}", sci(&err));
    assert!(
        p >= 7.5,
        "local dense-output order {p} (continuous extension of order 7)"
    );
}

#[test]
fn counts_follow_nfcn_and_dense_output_costs_three_per_step() {
    let tol = 1e-9;
    let span = (0.0, Arenstorf::PERIOD);
    let plain = run_steps(&Arenstorf, span, &Arenstorf::Y0, &opts(tol));
    let s = plain.stats;
    assert_eq!(plain.outcome, Ok(Status::Finished));
    assert_eq!(s.method, M);
    assert_eq!(s.n_rhs, 2 + 11 * s.n_steps + s.n_accepted, "{s}");
    assert!(plain.dense.is_none());
    // Dense output: the same steps (the interpolant never influences them), three more
    // evaluations for each accepted step.
    let dense = run(
        &Arenstorf,
        span,
        &Arenstorf::Y0,
        &opts(tol),
        &Output::Steps,
        &[],
        true,
    );
    let d = dense.stats;
    assert_eq!((d.n_steps, d.n_accepted), (s.n_steps, s.n_accepted));
    assert_eq!(d.n_rhs, s.n_rhs + 3 * s.n_accepted);
    assert_eq!(dense.t, plain.t);
    // Output at requested times: only the steps containing one pay for the interpolant.
    let times = vec![1.0, 5.0, 9.0, span.1];
    let out = run(
        &Arenstorf,
        span,
        &Arenstorf::Y0,
        &opts(tol),
        &Output::Times(times.clone()),
        &[],
        false,
    );
    assert_eq!(out.stats.n_rhs, s.n_rhs + 3 * 3, "{}", out.stats);
    assert_eq!(out.t, times);
    let y_end = out.y_last().unwrap();
    assert_eq!(y_end, plain.y_last().unwrap());
}

#[test]
fn error_is_proportional_to_the_tolerance() {
    // The oscillator over ten periods and the Arenstorf orbit over one: the end states' exact
    // values are known (for the orbit: its initial value).
    let tols = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12];
    let t_osc = 20.0 * std::f64::consts::PI;
    type Case<'a> = (&'a str, &'a dyn Fn(f64) -> f64, f64);
    let cases: [Case; 2] = [
        (
            "oscillator",
            &|tol| {
                let sol = run_steps(&Oscillator, (0.0, t_osc), &[0.0, 1.0], &opts(tol));
                assert_eq!(sol.outcome, Ok(Status::Finished));
                max_abs_diff(sol.y_last().unwrap(), &Oscillator::exact(t_osc))
            },
            100.0,
        ),
        (
            "Arenstorf",
            &|tol| {
                let span = (0.0, Arenstorf::PERIOD);
                let sol = run_steps(&Arenstorf, span, &Arenstorf::Y0, &opts(tol));
                assert_eq!(sol.outcome, Ok(Status::Finished));
                max_abs_diff(sol.y_last().unwrap(), &Arenstorf::Y0)
            },
            1e5,
        ),
    ];
    for (name, err_of, bound) in cases {
        let err: Vec<f64> = tols.iter().map(|&tol| err_of(tol)).collect();
        let p = log_log_slope(&tols, &err);
        eprintln!("dop853 {name}: errors {} slope {p:.3}", sci(&err));
        assert!(
            (0.7..=1.3).contains(&p),
            "{name}: tolerance proportionality slope {p}"
        );
        for (tol, e) in tols.iter().zip(&err) {
            assert!(
                *e <= bound * tol,
                "{name}: error {e:e} > {bound} tol at {tol:e}"
            );
        }
    }
}

#[test]
fn at_tight_tolerance_it_needs_far_fewer_evaluations_than_dopri5() {
    let tol = 1e-12;
    let span = (0.0, Arenstorf::PERIOD);
    let d8 = run_steps(&Arenstorf, span, &Arenstorf::Y0, &opts(tol));
    let d5 = run_steps(&Arenstorf, span, &Arenstorf::Y0, &common::tol_options(tol));
    let e8 = max_abs_diff(d8.y_last().unwrap(), &Arenstorf::Y0);
    let e5 = max_abs_diff(d5.y_last().unwrap(), &Arenstorf::Y0);
    eprintln!(
        "Arenstorf tol 1e-12: dop853 {} err {e8:.1e}; dopri5 {} err {e5:.1e}",
        d8.stats, d5.stats
    );
    assert!(e8 < 1e-6 && e5 < 1e-6);
    assert!((d8.stats.n_rhs as f64) < 0.5 * d5.stats.n_rhs as f64);
}

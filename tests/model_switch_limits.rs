//! The event-driven model as the limit of the paper's regularised one, and what it saves.
//!
//! * Fig. 5 case (Section 2 parameters, no sticking): the blocks slip throughout, where
//!   `tanh(v_rel / 1e-4)` is 1 to the last bit, so both laws give the same trajectory to
//!   integration accuracy.
//! * Fig. 11 case: as `eps -> 0` the `tanh` solution converges to the switch solution with an
//!   error roughly proportional to `eps` (in stick the regularised block creeps at
//!   `v_rel ~ eps atanh(F_req / mu_st N)` instead of riding the belt).
//! * Figs. 11-13 cases: at equal accuracy against its own tight reference, the switch model
//!   needs at least ten times fewer right-hand-side evaluations than `tanh` with `eps = 1e-4`,
//!   whose stick phases hold an explicit method at its stability limit (issue 4, Sec. 2).

mod switch_common;

use stickslip::model::Params;
use stickslip::ode::{Method, Output};
use stickslip::simulate::Friction;
use switch_common::{fig11_13, log_slope, max_position_error, run, uniform};

/// Output times of the error measure: 201 uniform times (issue 4).
const N_TIMES: usize = 201;

#[test]
fn both_laws_agree_on_the_fig5_case() {
    let t_end = 20.0;
    let p = Params::default();
    let times = uniform(t_end, N_TIMES);
    let out = || Output::Times(times.clone());
    let tanh = run(&p, Friction::Tanh, t_end, 1e-10, 1e-12, out());
    let switch = run(&p, Friction::Switch, t_end, 1e-10, 1e-12, out());
    // No stick in the Fig. 5 case: the only mode is slip+ (possibly with lift-offs).
    let tr = stickslip::model::transitions(&switch.modes);
    assert!(
        tr.iter().all(|t| t.to.name() != "stick"),
        "no sticking expected: {tr:?}"
    );
    // Integration accuracy: the difference of two runs at rtol 1e-10 against the difference of
    // one law at two tolerances.
    let coarse = run(&p, Friction::Tanh, t_end, 1e-8, 1e-10, out());
    let integration = max_position_error(&tanh, &coarse);
    let between = max_position_error(&tanh, &switch);
    eprintln!("Fig. 5: tanh vs switch {between:.2e}, rtol 1e-8 vs 1e-10 {integration:.2e}");
    assert!(between < 1e-7, "laws differ by {between:e}");
    assert!(
        between <= integration.max(1e-9),
        "{between:e} vs {integration:e}"
    );
}

#[test]
fn tanh_converges_to_switch_linearly_in_eps() {
    // Fig. 11 case over 5 s; eps down to 1e-5 keeps the stiff tanh runs short (the benchmark
    // script benches/eps_convergence.py goes to 1e-7).
    let t_end = 5.0;
    let p = fig11_13(0.01);
    let times = uniform(t_end, N_TIMES);
    let out = || Output::Times(times.clone());
    let limit = run(&p, Friction::Switch, t_end, 1e-12, 1e-14, out());
    let eps = [1e-2, 1e-3, 1e-4, 1e-5];
    let errors: Vec<f64> = eps
        .iter()
        .map(|&eps| {
            let sol = run(
                &Params { eps, ..p },
                Friction::Tanh,
                t_end,
                1e-11,
                1e-13,
                out(),
            );
            max_position_error(&sol, &limit)
        })
        .collect();
    let slope = log_slope(&eps, &errors);
    eprintln!("eps {eps:?}: errors {errors:.3?}, slope {slope:.3}");
    assert!((0.8..=1.2).contains(&slope), "slope {slope}");
    for w in errors.windows(2) {
        assert!(w[1] < w[0] / 5.0, "{errors:?}");
    }
}

/// Right-hand-side evaluations of a run of `friction` reaching `target` accuracy against
/// `reference`, trying `rtol` from 1e-3 down by decades; `(nfev, error, rtol)`.
fn evaluations_to_reach(
    p: &Params,
    friction: Friction,
    t_end: f64,
    reference: &stickslip::ode::Solution,
    target: f64,
) -> (u64, f64, f64) {
    let times = uniform(t_end, N_TIMES);
    for k in 3..=11 {
        let rtol = 10f64.powi(-k);
        let sol = run(
            p,
            friction,
            t_end,
            rtol,
            rtol * 1e-3,
            Output::Times(times.clone()),
        );
        let err = max_position_error(&sol, reference);
        if err <= target {
            return (sol.stats.n_rhs, err, rtol);
        }
    }
    panic!("{friction:?} never reached {target:e}");
}

#[test]
fn switch_needs_ten_times_fewer_evaluations_than_tanh_on_figs_11_to_13() {
    let t_end = 20.0;
    let times = uniform(t_end, N_TIMES);
    for v_dr in [0.01, 0.05, 0.1] {
        let p = fig11_13(v_dr);
        let out = || Output::Times(times.clone());
        let tanh_ref = run(&p, Friction::Tanh, t_end, 1e-12, 1e-14, out());
        let switch_ref = run(&p, Friction::Switch, t_end, 1e-12, 1e-14, out());
        // The tanh run at a moderate tolerance sets the accuracy to reach.
        let tanh = run(&p, Friction::Tanh, t_end, 1e-6, 1e-9, out());
        let target = max_position_error(&tanh, &tanh_ref);
        let (n_switch, err, rtol) =
            evaluations_to_reach(&p, Friction::Switch, t_end, &switch_ref, target);
        let ratio = tanh.stats.n_rhs as f64 / n_switch as f64;
        eprintln!(
            "v_dr = {v_dr}: tanh {} evaluations (error {target:.2e}), switch {n_switch} \
             (error {err:.2e} at rtol {rtol:e}): ratio {ratio:.1}",
            tanh.stats.n_rhs
        );
        assert!(ratio >= 10.0, "v_dr = {v_dr}: ratio {ratio}");
    }
}

#[test]
fn every_method_integrates_the_switch_model() {
    // The hybrid hooks belong to the driver, not to a method: DOP853 and the Rosenbrock method
    // give the same stick-slip trajectory and the same transitions as DOPRI5.
    let t_end = 5.0;
    let p = fig11_13(0.01);
    let times = uniform(t_end, N_TIMES);
    let with = |method| {
        let opts = switch_common::Options {
            method,
            ..switch_common::options(1e-10, 1e-13)
        };
        switch_common::run_from(
            &p,
            Friction::Switch,
            &[0.0; 16],
            t_end,
            &opts,
            Output::Times(times.clone()),
        )
    };
    let base = with(Method::Dopri5);
    let kinds = |s: &stickslip::ode::Solution| -> Vec<(usize, &str, &str)> {
        stickslip::model::transitions(&s.modes)
            .iter()
            .map(|t| (t.block, t.from.name(), t.to.name()))
            .collect()
    };
    for method in [Method::Dop853, Method::Rodas] {
        let sol = with(method);
        let err = max_position_error(&sol, &base);
        eprintln!(
            "switch model, {method} vs dopri5: {err:.2e}, nfev {}",
            sol.stats.n_rhs
        );
        assert!(err < 1e-6, "{method}: {err:e}");
        assert_eq!(kinds(&sol), kinds(&base), "{method}");
    }
}

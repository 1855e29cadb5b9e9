//! Property-based tests (proptest) of the model and the integrator on random valid input: the
//! right-hand side and its Jacobian are finite wherever the input is valid, and a run of the
//! integrator always terminates with a solution or a typed failure, never a panic.
//!
//! "Valid" is: every parameter within its validation rule and within 1e-3 ... 1e3 times its
//! default (zero allowed where the rule allows it; the belt velocity in [-10, 10] m/s), the
//! state finite with moderate positions and velocities, both pendulum lengths `l_i0 + dx_i`
//! above the singular threshold, and each bob farther than the threshold from its repelling
//! body when `kappa_i > 0` (the configurations `StickSlip::check_state` admits).

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use stickslip::model::{
    jacobian, rhs, ParamKind, Params, StickSlip, N_PARAMS, N_STATES, PARAM_DOCS,
};
use stickslip::ode::{FailureKind, Method, Options, Output, System};
use stickslip::simulate::{simulate, Friction};

/// `cases` random cases from a fixed seed, so that CI runs the same cases every time (set
/// `PROPTEST_RNG_SEED` to explore others); no failure files: a failure prints its minimal input.
fn config(cases: u32) -> ProptestConfig {
    let seed = std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5715_c051_1b01);
    ProptestConfig {
        cases,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(seed),
        ..ProptestConfig::default()
    }
}

/// Parameters within their rules: `(zero?, log10 of the scale)` per parameter.
fn params() -> impl Strategy<Value = Params> {
    prop::collection::vec((0.0..1.0f64, -3.0..3.0f64), N_PARAMS).prop_map(|draws| {
        let defaults = Params::default().values();
        let mut values = [0.0; N_PARAMS];
        for (i, (doc, (u, log_scale))) in PARAM_DOCS.iter().zip(draws).enumerate() {
            values[i] = match doc.kind {
                ParamKind::Positive => defaults[i] * 10f64.powf(log_scale),
                ParamKind::NonNegative if u < 0.15 => 0.0,
                ParamKind::NonNegative => defaults[i] * 10f64.powf(log_scale),
                // The belt velocity: either sign, up to 10 m/s.
                ParamKind::Any => (2.0 * u - 1.0) * 10f64.powf(log_scale / 3.0),
            };
        }
        Params::from_values(values)
    })
}

/// States with moderate positions and velocities; the pendulum extensions are drawn relative to
/// the unstretched lengths so that `l_i0 + dx_i > 0`.
fn states() -> impl Strategy<Value = ([f64; N_STATES], [f64; 2])> {
    (
        prop::array::uniform16(-1.0..1.0f64),
        prop::array::uniform2(-0.99..3.0f64),
    )
}

/// `y` with the extensions set to `rel * l_i0` and the angles and velocities spread out.
fn state_for(p: &Params, (raw, rel): ([f64; N_STATES], [f64; 2])) -> [f64; N_STATES] {
    let mut y = raw;
    y[2] *= 10.0; // phi1: several turns
    y[6] *= 10.0; // phi2
    for v in &mut y[8..] {
        *v *= 10.0;
    }
    y[3] = rel[0] * p.l10;
    y[7] = rel[1] * p.l20;
    y
}

fn admissible(p: &Params, y: &[f64; N_STATES]) -> bool {
    StickSlip::new(*p).is_ok_and(|sys| sys.check_state(0.0, y).is_ok())
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn rhs_and_jacobian_are_finite_where_the_input_is_valid(p in params(), s in states()) {
        prop_assert!(p.validate().is_ok());
        let y = state_for(&p, s);
        prop_assume!(admissible(&p, &y));
        let mut dydt = [0.0; N_STATES];
        rhs(&p, &y, &mut dydt);
        prop_assert!(dydt.iter().all(|v| v.is_finite()), "rhs {dydt:?} at {y:?}, {p:?}");
        let mut jac = [[0.0; N_STATES]; N_STATES];
        jacobian(&p, &y, &mut jac);
        prop_assert!(
            jac.iter().flatten().all(|v| v.is_finite()),
            "jacobian not finite at {y:?}, {p:?}"
        );
    }

    /// The evaluation DOPRI5 makes at each step end, `f` with the normal forces and their rates
    /// from the same forces, gives bit for bit what `rhs` and then `switches_with_rates` (its own
    /// sines, cosines and tensions) give: the switch screen sees the same numbers either way.
    #[test]
    fn rhs_and_switches_is_rhs_then_switches_with_rates(p in params(), s in states()) {
        let y = state_for(&p, s);
        prop_assume!(admissible(&p, &y));
        let sys = StickSlip::new(p).expect("valid parameters");
        let (mut f_sep, mut f_fused) = ([0.0; N_STATES], [0.0; N_STATES]);
        let (mut n_sep, mut r_sep, mut n_fused, mut r_fused) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
        sys.rhs(0.0, &y, &mut f_sep);
        prop_assert!(sys.switches_with_rates(0.0, &y, &f_sep, &mut n_sep, &mut r_sep));
        prop_assert!(sys.rhs_and_switches(0.0, &y, &mut f_fused, &mut n_fused, &mut r_fused));
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(bits(&f_fused), bits(&f_sep));
        prop_assert_eq!(bits(&n_fused), bits(&n_sep), "normal forces at {:?}", y);
        prop_assert_eq!(bits(&r_fused), bits(&r_sep), "their rates at {:?}", y);
        let mut n_plain = [0.0; 2];
        sys.switches(0.0, &y, &mut n_plain);
        prop_assert_eq!(bits(&n_plain), bits(&n_sep));
    }
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn the_integrator_terminates_with_a_solution_or_a_typed_failure(
        p in params(),
        s in states(),
        t_end in 1e-3..0.2f64,
        backwards in any::<bool>(),
        log_rtol in -12.0..-2.0f64,
        method in prop::sample::select(Method::ALL.to_vec()),
        friction in prop::sample::select(Friction::ALL.to_vec()),
    ) {
        let y0 = state_for(&p, s);
        prop_assume!(admissible(&p, &y0));
        let rtol = 10f64.powf(log_rtol);
        let opts = Options {
            rtol: vec![rtol],
            atol: vec![rtol * 1e-3],
            max_steps: 2_000,
            method,
            ..Options::default()
        };
        let span = (0.0, if backwards { -t_end } else { t_end });
        let mut never = || false;
        let sol = simulate(&p, friction, span, &y0, &opts, &Output::Steps, &[], false, &mut never);
        // Valid input is never rejected; whatever happens numerically is in `outcome`.
        let sol = sol.map_err(|e| TestCaseError::fail(format!("rejected valid input: {e}")))?;
        prop_assert!(sol.stats.n_steps <= opts.max_steps);
        prop_assert!(!sol.t.is_empty());
        prop_assert!(sol.t.iter().chain(&sol.y).all(|v| v.is_finite()));
        match &sol.outcome {
            Ok(_) => prop_assert_eq!(*sol.t.last().unwrap(), span.1),
            Err(failure) => prop_assert!(failure.t.is_finite()),
        }
    }
}

/// With `kappa_i = 0` a bob may sit exactly on its repelling body: the force of Eq. (5) is then
/// switched off, and neither the right-hand side nor its exact Jacobian may turn NaN there.
#[test]
fn rhs_and_jacobian_are_finite_with_a_bob_on_a_body_without_repulsion() {
    let p = Params {
        kappa1: 0.0,
        kappa2: 0.0,
        ..Params::default()
    };
    let mut y = [0.0; N_STATES];
    y[3] = p.L1 - p.l10; // bob 1 straight below its pivot at depth L1: r1 = 0
    y[7] = p.L2 - p.l20;
    y[11] = 0.3;
    let mut dydt = [0.0; N_STATES];
    rhs(&p, &y, &mut dydt);
    assert!(dydt.iter().all(|v| v.is_finite()), "{dydt:?}");
    let mut jac = [[0.0; N_STATES]; N_STATES];
    jacobian(&p, &y, &mut jac);
    assert!(jac.iter().flatten().all(|v| v.is_finite()), "{jac:?}");
}

/// Found by the property above: backwards in time the dissipative model blows up, and with the
/// normal force switching at every step the restart point, taken from the step's interpolant,
/// overflowed to infinity where the step's own end did not. The driver used to emit that point
/// before checking it (and to call the failure a singular configuration).
#[test]
fn the_partial_solution_stays_finite_when_the_state_overflows_at_a_switch() {
    let mut p = Params::default();
    let overrides = [
        ("M1", 0.36556773802666936),
        ("M2", 190.43872923245326),
        ("m1", 0.0006381808972559933),
        ("B1", 24.667394351249545),
        ("B2", 0.06953997017652336),
        ("k", 0.7572455730000035),
        ("c", 45.63403866148392),
        ("k1x", 0.0),
        ("k2x", 0.0),
        ("c1x", 0.0),
        ("c2x", 681.5430676352963),
        ("k1y", 19.63180407785496),
        ("k2y", 148.0764614538498),
        ("c1y", 0.4799289395182802),
        ("c2y", 0.4669689648292397),
        ("k1", 67.81237774485282),
        ("k2", 0.5224933310261406),
        ("c1", 0.003613441102758501),
        ("c2", 0.010800028547893678),
        ("l1x", 3.146030476567439),
        ("l2y", 492.19752115421875),
        ("l10", 0.004167434512336546),
        ("l20", 15.778456810249715),
        ("kp1", 162.90672585558093),
        ("kp2", 0.0),
        ("cp1", 184.30426456971188),
        ("cp2", 0.0),
        ("L1", 0.1261749155956343),
        ("L2", 0.07480805267319478),
        // Found with kappa1 = 1.079; without the repelling force the run overflows at a switch
        // the same way, while with it the bob races at its body and the model's step limit
        // (bob_step_limit) keeps the steps short of the overflow until max_steps.
        ("kappa1", 0.0),
        ("kappa2", 0.0),
        ("mu1_st", 326.44119073964316),
        ("mu2_st", 40.05826202098996),
        ("delta1", 0.0),
        ("delta2", 210.39390236862153),
        ("v_dr", -0.8414780936319474),
    ];
    for (name, value) in overrides {
        p.set(name, value).unwrap();
    }
    let raw = [
        0.0,
        0.9370706321978411,
        0.0,
        0.0,
        -0.8093565593964526,
        -0.29065224062277667,
        -0.4514861463207939,
        0.0,
        -0.885119067068495,
        0.0,
        -0.45654604727977804,
        0.6312964853046128,
        -0.5816808339519322,
        -0.6646717780588858,
        -0.6356788228399788,
        -0.8063474534295831,
    ];
    let y0 = state_for(&p, (raw, [2.6799471655861344, -0.1306370863759676]));
    let opts = Options {
        rtol: vec![1e-2],
        atol: vec![1e-5],
        max_steps: 2_000,
        ..Options::default()
    };
    let mut never = || false;
    let sol = simulate(
        &p,
        Friction::Tanh,
        (0.0, -1e-3),
        &y0,
        &opts,
        &Output::Steps,
        &[],
        false,
        &mut never,
    )
    .expect("valid input");
    let failure = sol.outcome.clone().expect_err("the state overflows");
    assert_eq!(failure.kind, FailureKind::NonFinite);
    assert!(
        sol.y.iter().all(|v| v.is_finite()),
        "non-finite values in the partial solution"
    );
}

"""``stickslip.simulate`` against reference integrators.

1. scipy's DOP853 (an 8th-order method, a different code) at ``rtol = atol = 1e-12``, run twice:
   on the core's right-hand side (tests the integrator) and on the sympy/Lagrange oracle's
   right-hand side (tests right-hand side and integrator together, with nothing of ours in the
   reference). Ours runs at ``rtol = 1e-10, atol = 1e-12``; criterion: every one of the 8
   positions within ``1e-9`` (absolute) at 201 uniform times (measured: 8e-12 on the paper's
   default case, 6e-11 on the Fig. 6 case from a swinging start).
2. Hairer's DOPRI5 itself (``scipy.integrate.ode(...).set_integrator("dopri5")``, scipy's
   translation of ``dopri5.f``) with the same tolerances: a faithful DOPRI5 makes exactly the same
   steps, so the counters ``NFCN``, ``NSTEP``, ``NACCPT``, ``NREJCT`` must be *equal* and the step
   times and end states agree to rounding.
"""

from __future__ import annotations

import numpy as np
import pytest
from lagrangian_model import derive
from scipy.integrate import ode, solve_ivp

import stickslip

# A swinging start (large pendulum angles, all components moving).
Y0 = np.array(
    [0.05, 0.1, 1.0, 0.05, -0.03, -0.05, -0.7, -0.02, 0.2, -0.5, 1.5, 0.3, -0.1, 0.4, -2.0, -0.2]
)

SCENARIOS = {
    # The paper's Section 2 parameters and zero initial state.
    "default": (stickslip.Params(), np.zeros(16), 20.0),
    # Fig. 6 parameters (m = 0.1): from Y0 the pendulums go over the top (|phi| up to 5.6 rad).
    "fig6_swing": (stickslip.Params(m=0.1), Y0, 10.0),
}
POSITION_TOL = 1e-9


@pytest.fixture(scope="module")
def oracle():
    return derive()


@pytest.fixture(scope="module", params=sorted(SCENARIOS))
def runs(request, oracle):
    """Ours, DOP853 on our rhs, DOP853 on the oracle's rhs, for one scenario."""
    name = request.param
    params, y0, t_end = SCENARIOS[name]
    t_eval = np.linspace(0.0, t_end, 201)
    ours = stickslip.simulate(params, (0.0, t_end), y0, rtol=1e-10, atol=1e-12, t_eval=t_eval)
    assert ours.success and np.array_equal(ours.t, t_eval)
    dop_ours = solve_ivp(
        lambda t, y: stickslip.rhs(params, y),
        (0.0, t_end),
        y0,
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        dense_output=True,
    )
    assert dop_ours.success
    as_dict = dict(params)
    dop_oracle = solve_ivp(
        lambda t, y: oracle.rhs(as_dict, y),
        (0.0, t_end),
        y0,
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        dense_output=True,
    )
    assert dop_oracle.success
    return name, params, t_eval, ours, dop_ours.sol(t_eval), dop_oracle.sol(t_eval)


def test_positions_agree_with_dop853(runs):
    name, _, _, ours, ref, _ = runs
    err = np.abs(ours.y[:8] - ref[:8]).max(axis=1)
    print(f"{name}: max |ours - DOP853| per position: {np.array2string(err, precision=1)}")
    bad = {stickslip.STATE_NAMES[i]: e for i, e in enumerate(err) if e > POSITION_TOL}
    assert not bad, f"{name}: positions off by more than {POSITION_TOL:g}: {bad}"
    # The comparison is not vacuous: the motion is large compared with the tolerance.
    assert np.abs(ref[:8]).max() > 0.5


def test_positions_agree_with_dop853_on_the_lagrangian_rhs(runs):
    """The reference solution uses no code of ours at all."""
    name, _, _, ours, _, ref = runs
    err = np.abs(ours.y[:8] - ref[:8]).max()
    assert err <= POSITION_TOL, f"{name}: max position error {err:.2e} vs sympy-rhs DOP853"


def test_rhs_along_the_reference_trajectory_matches_the_oracle(runs, oracle):
    """At the 201 DOP853 states, ``stickslip.rhs`` equals the Lagrangian oracle (per component,
    ``1e-12 * max(1, |oracle|)``, the criterion of test_lagrangian_oracle.py)."""
    name, params, _, _, ref, _ = runs
    as_dict = dict(params)
    worst = 0.0
    for y in ref.T:
        a, b = stickslip.rhs(params, y), oracle.rhs(as_dict, y)
        worst = max(worst, float((np.abs(a - b) / np.maximum(1.0, np.abs(b))).max()))
    assert worst <= 1e-12, f"{name}: rhs differs from the oracle by {worst:.2e}"


# -------------------------------------------------------------------------------------------------
# Hairer's DOPRI5.


def hairer_dopri5(params, y0, t_end, rtol, atol):
    """scipy's ``dopri5`` with counted rhs calls and recorded accepted steps (``solout``)."""
    n_rhs = 0
    times = []

    def f(_t, y):
        nonlocal n_rhs
        n_rhs += 1
        return stickslip.rhs(params, y)

    solver = ode(f).set_integrator("dopri5", rtol=rtol, atol=atol, nsteps=10**6)
    solver.set_solout(lambda t, y: times.append(t))
    solver.set_initial_value(y0, 0.0)
    y_end = solver.integrate(t_end)
    assert solver.successful() and solver.t == t_end
    nfcn, nstep, naccpt, nrejct = (int(v) for v in solver._integrator.iwork[16:20])
    # The counted calls are Hairer's own counters (f0 and the HINIT evaluation included).
    assert (nfcn, naccpt) == (n_rhs, len(times) - 1)
    return {
        "n_rhs": n_rhs,
        "n_accepted": len(times) - 1,
        "n_steps": nstep,
        "n_rejected": nrejct,
        "t": np.array(times),
        "y_end": y_end,
    }


def compare_with_hairer(params, y0, t_end, rtol, atol):
    ref = hairer_dopri5(params, y0, t_end, rtol, atol)
    # The m = 0.1 case is stiff in its stick phases on purpose: the warning is not the point.
    sol = stickslip.simulate(params, (0.0, t_end), y0, rtol=rtol, atol=atol, warn_stiff=False)
    st = sol.stats
    ours = {
        "n_rhs": st.n_rhs,
        "n_accepted": st.n_accepted,
        "n_steps": st.n_steps,
        "n_rejected": st.n_rejected,
    }
    return ref, sol, ours


@pytest.mark.parametrize(
    ("scenario", "rtol", "atol"),
    [
        ("default", 1e-6, 1e-9),
        ("default", 1e-4, 1e-9),
        ("default", 1e-8, 1e-9),
        ("default", 1e-4, 1e-7),
        ("default", 1e-8, 1e-11),
        ("fig6_swing", 1e-6, 1e-9),
    ],
)
def test_step_sequence_matches_hairers_dopri5(scenario, rtol, atol):
    params, y0, t_end = SCENARIOS[scenario]
    ref, sol, ours = compare_with_hairer(params, y0, t_end, rtol, atol)
    # No friction switch (N_i stays positive): our driver never restarts, as dopri5.f never does.
    assert sol.stats.n_switches == 0
    expected = {key: ref[key] for key in ours}
    assert ours == expected, f"ours {ours} vs Hairer {expected}"
    assert ref["n_rejected"] > 0 or rtol < 1e-6  # the step control is really exercised
    # Same steps: the same accepted times, and end states equal up to rounding. The step sizes
    # are not bitwise equal: the error estimate sum_j e_j k_j cancels heavily, so the rounding
    # difference of the stage sums (see the xfail below) changes err, hence h, by up to 3e-7
    # relative; the accumulated step times differ by at most 1.1e-7 relative (rtol 1e-8,
    # atol 1e-11), 2e-10 in the other cases.
    assert sol.t.shape == ref["t"].shape
    assert np.allclose(sol.t, ref["t"], rtol=1e-6, atol=0.0)
    y_ref = ref["y_end"]
    assert np.all(np.abs(sol.y[:, -1] - y_ref) <= 1e-11 * np.maximum(1.0, np.abs(y_ref)))


def test_step_sequence_matches_hairers_dopri5_in_a_stiff_stick_phase():
    params = stickslip.Params(m=0.1)
    ref, sol, ours = compare_with_hairer(params, np.zeros(16), 20.0, 1e-4, 1e-7)
    assert sol.stats.n_switches == 0
    assert ours == {key: ref[key] for key in ours}

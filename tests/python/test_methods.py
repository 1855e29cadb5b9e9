"""The integrator family through ``simulate(..., method=...)``: DOPRI5, DOP853, RODAS and
``"auto"`` share the dense output, events, statistics and errors; DOP853 costs what Hairer's
``dop853.f`` costs (scipy's translation of it, run on the same right-hand side); all methods
agree with a tight reference on the paper's cases; and stiffness is reported once per run.

The paper's cases are Fig. 5 (the Section 2 parameters, no sticking) and Fig. 11 (``m = 0.1``,
``kappa = 0.35``, ``v_dr = 0.01``: stick-slip, stiff in its stick phases), 20 s from rest.
"""

from __future__ import annotations

import pickle
import warnings
from typing import Any

import numpy as np
import pytest
from scipy.integrate import ode

import stickslip
from stickslip import OptionError, Params, StiffnessWarning, simulate

FIG5 = Params()
FIG11 = Params(m=0.1, kappa=0.35, v_dr=0.01)
SPAN = (0.0, 20.0)
#: 201 uniform times: the issue's error measure (max over them of the max abs position error).
T_CHECK = np.linspace(*SPAN, 201)
EXPLICIT = ("dopri5", "dop853")
METHODS = ("dopri5", "dop853", "rodas", "rodas5p", "auto")


def position_error(sol: stickslip.Solution, ref: np.ndarray) -> float:
    """Largest absolute error of the eight positions at ``T_CHECK``."""
    assert sol.sol is not None
    return float(np.abs(sol.sol(T_CHECK)[:8] - ref[:8]).max())


@pytest.fixture(scope="module")
def references() -> dict[str, np.ndarray]:
    """Tight references: DOP853 at ``rtol = 1e-12``, cross-checked by RODAS at ``1e-10``."""
    refs = {}
    for name, params in (("fig5", FIG5), ("fig11", FIG11)):
        tight = simulate(
            params,
            SPAN,
            rtol=1e-12,
            atol=1e-14,
            method="dop853",
            t_eval=T_CHECK,
            max_steps=10**7,
            warn_stiff=False,
        )
        check = simulate(
            params,
            SPAN,
            rtol=1e-10,
            atol=1e-13,
            method="rodas",
            t_eval=T_CHECK,
            max_steps=10**7,
        )
        gap = float(np.abs(tight.y[:8] - check.y[:8]).max())
        print(f"{name}: reference cross-check DOP853 1e-12 vs RODAS 1e-10: {gap:.1e}")
        assert gap < 1e-7
        refs[name] = tight.y
    return refs


# -- the shared surface ------------------------------------------------------------------------


def test_unknown_method_is_an_option_error() -> None:
    with pytest.raises(OptionError, match="method") as info:
        simulate(FIG5, (0.0, 1.0), method="rk4")
    assert info.value.field == "method"
    with pytest.raises(OptionError, match="method"):
        simulate(FIG5, (0.0, 1.0), method=None)  # type: ignore[arg-type]
    assert stickslip._core.METHODS == list(METHODS)


@pytest.mark.parametrize("method", METHODS)
def test_every_method_has_the_same_solution_surface(method: str) -> None:
    ev = stickslip.Event("x1", 0.0, direction=0)
    sol = simulate(FIG5, (0.0, 5.0), method=method, dense_output=True, events=[ev])
    assert sol.success and sol.status == 0
    assert sol.stats.method == ("dopri5" if method == "auto" else method)
    assert sol.nfev == sol.stats.n_rhs > 0
    assert (sol.njev, sol.nlu) == (sol.stats.n_jac, sol.stats.n_lu)
    if method in ("rodas", "rodas5p"):
        assert sol.njev == sol.stats.n_accepted and sol.nlu == sol.stats.n_steps
    else:
        assert sol.njev == sol.nlu == 0
    assert sol.sol is not None
    assert np.allclose(sol.sol(sol.t), sol.y, rtol=0.0, atol=1e-12)
    # Events are located on the dense output: x1 vanishes there to the interpolant's accuracy.
    assert sol.t_events[0].size >= 1
    assert np.abs(sol.y_events[0][:, 0]).max() < 1e-8
    # The dense output pickles with its segment kinds.
    again = pickle.loads(pickle.dumps(sol.sol))
    assert np.array_equal(again(np.linspace(0.0, 5.0, 7)), sol.sol(np.linspace(0.0, 5.0, 7)))


@pytest.mark.parametrize("method", METHODS)
def test_every_method_fails_with_the_same_typed_errors(method: str) -> None:
    with pytest.raises(stickslip.TooManyStepsError) as info:
        simulate(FIG5, SPAN, method=method, max_steps=20)
    assert info.value.solution is not None and info.value.solution.stats.n_steps == 20


# -- DOP853 against Hairer's code --------------------------------------------------------------


def hairer_dop853(params: Params, tol: float, dfactor: float) -> dict[str, int]:
    """scipy's translation of ``dop853.f`` on the core's right-hand side, counted."""
    calls = 0
    solouts = 0

    def f(_t: float, y: np.ndarray) -> np.ndarray:
        nonlocal calls
        calls += 1
        return stickslip.rhs(params, y)

    def solout(_t: float, _y: np.ndarray) -> None:
        nonlocal solouts
        solouts += 1

    solver = ode(f).set_integrator(
        "dop853", rtol=tol, atol=tol * 1e-3, nsteps=10**6, dfactor=dfactor
    )
    solver.set_solout(solout)
    solver.set_initial_value(np.zeros(16), SPAN[0])
    solver.integrate(SPAN[1])
    assert solver.successful()
    nfcn, nstep, naccpt, nrejct = (int(v) for v in solver._integrator.iwork[16:20])
    assert (nfcn, naccpt) == (calls, solouts - 1)
    return {"n_rhs": nfcn, "n_steps": nstep, "n_accepted": naccpt, "n_rejected": nrejct}


@pytest.mark.parametrize("tol", [1e-6, 1e-9, 1e-11])
def test_dop853_counts_match_hairers_dop853_on_the_fig5_case(tol: float) -> None:
    # beta = 0 is dop853.f's default (ours is 0.08, see the test below).
    ours = simulate(FIG5, SPAN, rtol=tol, atol=tol * 1e-3, method="dop853", beta=0.0).stats
    ref = hairer_dop853(FIG5, tol, 0.333)
    print(f"tol {tol:g}: ours {ours}; Hairer's DOP853 (scipy) {ref}")
    # dop853.f's NFCN identity: f0, HINIT, 11 per step, 1 per accepted step.
    assert ours.n_rhs == 2 + 11 * ours.n_steps + ours.n_accepted
    # The same accepted steps when nothing is rejected; scipy's translation shrinks rejected steps
    # harder than dop853.f, which costs it retries, never us.
    assert ours.n_rhs <= 1.02 * ref["n_rhs"]
    assert ours.n_accepted <= ref["n_accepted"] + 2
    assert ours.n_rhs >= 0.8 * ref["n_rhs"]


@pytest.mark.parametrize("tol", [1e-6, 1e-9])
def test_dop853_default_beta_damps_the_step_oscillation_of_beta_0(
    references: dict[str, np.ndarray], tol: float
) -> None:
    # The package's DOP853 runs with the PI exponent beta = 0.08 (dop853.f: 0). On the Fig. 5
    # case dop853.f's pure integral control rejects about one step in five; the PI control nearly
    # none, and its error at the same tolerance is no larger.
    kw: dict[str, Any] = {"rtol": tol, "atol": tol * 1e-3, "method": "dop853", "dense_output": True}
    default = simulate(FIG5, SPAN, **kw)
    explicit = simulate(FIG5, SPAN, beta=0.08, **kw)
    plain = simulate(FIG5, SPAN, beta=0.0, **kw)
    assert np.array_equal(default.y, explicit.y) and default.nfev == explicit.nfev
    d, p = default.stats, plain.stats
    print(f"tol {tol:g}: beta 0.08 {d}; beta 0 {p}")
    assert p.n_rejected > 0.1 * p.n_steps
    assert d.n_rejected < 0.02 * d.n_steps
    err_d = position_error(default, references["fig5"])
    err_p = position_error(plain, references["fig5"])
    print(f"error at t = {T_CHECK}: beta 0.08 {err_d:.2e}, beta 0 {err_p:.2e}")
    assert err_d <= err_p


# -- agreement and cost on the paper's cases ---------------------------------------------------


@pytest.mark.parametrize("case", ["fig5", "fig11"])
@pytest.mark.parametrize("rtol", [1e-6, 1e-8])
def test_all_methods_agree_with_a_tight_reference(
    references: dict[str, np.ndarray], case: str, rtol: float
) -> None:
    params = FIG5 if case == "fig5" else FIG11
    for method in METHODS:
        sol = simulate(
            params,
            SPAN,
            rtol=rtol,
            atol=rtol * 1e-3,
            method=method,
            dense_output=True,
            max_steps=10**7,
            warn_stiff=False,
        )
        err = position_error(sol, references[case])
        print(
            f"{case} rtol={rtol:g} {method}: error {err:.1e}, nfev {sol.nfev}, "
            f"steps {sol.stats.n_steps}, njev {sol.njev}, nlu {sol.nlu}"
        )
        # Global errors of a few tolerances (measured 0.02-1.3 rtol).
        assert err <= 10 * rtol, f"{case} {method} rtol={rtol:g}: error {err:.1e}"


def test_dop853_needs_about_half_the_evaluations_of_dopri5_at_rtol_1e_10(
    references: dict[str, np.ndarray],
) -> None:
    # dop853.f's step control (beta = 0), as the claim is about the method. The package's
    # default beta = 0.08 needs 0.6 of DOPRI5's evaluations here, for an error 50 times smaller.
    runs = {
        m: simulate(
            FIG5,
            SPAN,
            rtol=1e-10,
            atol=1e-13,
            method=m,
            dense_output=True,
            beta=0.0 if m == "dop853" else None,
        )
        for m in EXPLICIT
    }
    for m, sol in runs.items():
        err = position_error(sol, references["fig5"])
        print(f"Fig. 5, rtol 1e-10, {m}: nfev {sol.nfev}, error {err:.1e}")
        assert err < 1e-9
    # Measured 0.40 (18 000 against 45 000 evaluations).
    assert runs["dop853"].nfev <= 0.6 * runs["dopri5"].nfev


def test_rodas_needs_far_fewer_steps_than_dopri5_on_the_fig11_case(
    references: dict[str, np.ndarray],
) -> None:
    rodas = simulate(FIG11, SPAN, method="rodas", dense_output=True, max_steps=10**7)
    with pytest.warns(StiffnessWarning):
        dopri5 = simulate(FIG11, SPAN, dense_output=True, max_steps=10**7)
    for name, sol in (("rodas", rodas), ("dopri5", dopri5)):
        print(
            f"Fig. 11, rtol 1e-6, {name}: nfev {sol.nfev}, njev {sol.njev}, nlu {sol.nlu}, "
            f"steps {sol.stats.n_steps}, error {position_error(sol, references['fig11']):.1e}"
        )
        assert position_error(sol, references["fig11"]) < 1e-5
    # Measured 5 600 against 77 000 steps, 33 000 against 463 000 evaluations.
    assert rodas.stats.n_steps * 5 < dopri5.stats.n_steps
    assert rodas.nfev * 5 < dopri5.nfev
    assert rodas.njev == rodas.stats.n_accepted and rodas.nlu == rodas.stats.n_steps
    assert rodas.stats.stiff_spans == () and rodas.stats.n_stiff_steps == 0


# -- stiffness diagnostics ---------------------------------------------------------------------


def test_a_stiff_tanh_run_warns_once_naming_the_spans() -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sol = simulate(FIG11, SPAN, max_steps=10**7)
    stiff = [w for w in caught if issubclass(w.category, StiffnessWarning)]
    assert len(stiff) == 1, [str(w.message) for w in caught]
    assert stiff[0].filename == __file__  # attributed to the caller
    text = str(stiff[0].message)
    print(text)
    spans = sol.stats.stiff_spans
    assert len(spans) >= 10
    a, b = spans[0]
    assert f"{a:.4g}-{b:.4g}" in text
    assert 'method="rodas"' in text and 'friction="switch"' in text
    assert f"{sol.stats.n_stiff_steps} of its {sol.stats.n_accepted}" in text
    # Most steps of this run are held back by stiffness; the spans are the stick phases, inside
    # the span and ordered.
    assert sol.stats.n_stiff_steps > 0.5 * sol.stats.n_accepted
    ends = [t for span in spans for t in span]
    assert ends == sorted(ends) and SPAN[0] <= ends[0] and ends[-1] <= SPAN[1]


def test_the_warning_can_be_silenced_and_stiff_methods_do_not_warn() -> None:
    # pytest turns any warning into an error here (filterwarnings = error).
    quiet = simulate(FIG11, (0.0, 2.0), warn_stiff=False)
    assert quiet.stats.n_stiff_steps > 0
    simulate(FIG11, (0.0, 2.0), method="rodas")
    auto = simulate(FIG11, (0.0, 2.0), method="auto")
    assert auto.stats.method == "dopri5" and auto.stats.switched_at is not None
    assert 0.0 < auto.stats.switched_at < 0.1
    # The steps that opened a span, 15 each time DOPRI5 handed over to RODAS: once at the start
    # and once after each of RODAS's handbacks but possibly the last.
    k = auto.stats.n_handbacks
    assert auto.stats.n_stiff_steps in (15 * k, 15 * (k + 1))
    assert auto.njev > 0
    # A non-stiff run has no spans.
    calm = simulate(FIG5, SPAN)
    assert calm.stats.stiff_spans == () and calm.stats.n_stiff_steps == 0


def test_auto_on_the_fig11_case_costs_what_rodas_costs(references: dict[str, np.ndarray]) -> None:
    auto = simulate(FIG11, SPAN, method="auto", dense_output=True, max_steps=10**7)
    rodas = simulate(FIG11, SPAN, method="rodas", max_steps=10**7)
    print(f"auto: {auto.stats}")
    assert auto.stats.switched_at is not None
    # At the default rtol (1e-6) RODAS hands the slip phases back to DOPRI5, whose evaluations
    # are far cheaper than RODAS's (no Jacobian, no LU): about as many evaluations, fewer
    # Jacobians.
    assert auto.stats.n_handbacks > 0
    assert auto.njev < 0.8 * rodas.njev
    assert auto.nfev < 1.2 * rodas.nfev
    assert position_error(auto, references["fig11"]) < 1e-5

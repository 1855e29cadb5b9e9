"""``stickslip.simulate`` and its ``Solution``: solve_ivp's fields, named access, observables,
output times, dense output, backward runs, events, pickling and reproducibility.

Observables are checked against the paper's formulas (Eq. (1)-(5)) written out here from the
states, not against the core's own observable code.
"""

from __future__ import annotations

import dataclasses
import math
import pickle

import numpy as np
import numpy.typing as npt
import pytest

import stickslip
from stickslip import Event, EventError, Params, Solution, StiffnessWarning, simulate, zero_state

Array = npt.NDArray[np.float64]
IDX = {name: i for i, name in enumerate(stickslip.STATE_NAMES)}

#: Without the repelling bodies the pendulums swing about the downward vertical, so ``phi1``
#: crosses zero in both directions (with ``kappa = 1`` the bob settles at a tilted angle).
SWING = Params(kappa=0.0)
#: No friction and no damping: conservative, hence well conditioned backwards in time.
CONSERVATIVE = Params(mu_st=0.0, c=0.0, cx=0.0, cy=0.0, c1=0.0, c2=0.0, cp=0.0)


def swing_y0() -> Array:
    y0 = zero_state()
    y0[IDX["phi1"]] = 0.5
    return y0


@pytest.fixture(scope="module")
def default_run() -> Solution:
    return simulate(Params(), (0.0, 2.0))


@pytest.fixture(scope="module")
def swing_run() -> Solution:
    return simulate(SWING, (0.0, 5.0), swing_y0(), rtol=1e-9, atol=1e-12, dense_output=True)


# -- the solve_ivp fields ----------------------------------------------------------------------


def test_solution_has_solve_ivp_fields(default_run: Solution) -> None:
    sol = default_run
    n = sol.t.size
    assert n > 10
    assert isinstance(sol.t, np.ndarray)
    assert sol.t.dtype == np.float64
    assert sol.t.shape == (n,)
    assert sol.y.shape == (16, n)
    assert sol.y.dtype == np.float64
    assert sol.t[0] == 0.0
    assert sol.t[-1] == 2.0
    assert np.all(np.diff(sol.t) > 0)
    np.testing.assert_array_equal(sol.y[:, 0], zero_state())
    assert sol.t_events == []
    assert sol.y_events == []
    assert isinstance(sol.nfev, int)
    assert sol.nfev > 0
    assert sol.njev == 0
    assert sol.nlu == 0
    assert sol.status == 0
    assert isinstance(sol.message, str)
    assert "reached the end" in sol.message
    assert sol.success is True
    assert sol.sol is None  # no dense output asked for
    assert sol.params == Params()
    assert "status=0" in repr(sol)


def test_named_state_access_is_the_row_of_y(default_run: Solution) -> None:
    sol = default_run
    for i, name in enumerate(stickslip.STATE_NAMES):
        np.testing.assert_array_equal(sol[name], sol.y[i])
        np.testing.assert_array_equal(sol.observable(name), sol.y[i])
    assert np.shares_memory(sol["phi1"], sol.y)


def test_state_names_follow_the_design() -> None:
    positions = ["x1", "theta1", "phi1", "dx1", "x2", "theta2", "phi2", "dx2"]
    assert stickslip.STATE_NAMES == (*positions, *(f"{n}_dot" for n in positions))


def _by_hand(p: Params, y: Array) -> dict[str, Array]:
    """The paper's formulas under Eq. (1) and Eq. (2)-(5), evaluated from the states."""
    out: dict[str, Array] = {}
    for i in (1, 2):
        x, th, phi, dx = (y[IDX[f"{n}{i}"]] for n in ("x", "theta", "phi", "dx"))
        th_dot, dx_dot, x_dot = (y[IDX[f"{n}{i}_dot"]] for n in ("theta", "dx", "x"))
        piy = p[f"k{i}y"] * p[f"l{i}x"] * th + p[f"c{i}y"] * p[f"l{i}x"] * th_dot
        tension = p[f"kp{i}"] * dx + p[f"cp{i}"] * dx_dot
        qiy = tension * np.cos(phi)
        n_i = p[f"M{i}"] * p.g + piy + qiy
        v_rel = p.v_dr - x_dot
        mu = p[f"mu{i}_st"] / (1.0 + p[f"delta{i}"] * np.abs(v_rel))
        xp = x + (p[f"l{i}0"] + dx) * np.sin(phi)
        yp = -(p[f"l{i}0"] + dx) * np.cos(phi)
        rx, ry = xp, yp + p[f"L{i}"]
        r = np.hypot(rx, ry)
        out[f"N{i}"] = n_i
        out[f"v_rel{i}"] = v_rel
        out[f"Ffr{i}"] = n_i * np.tanh(v_rel / p.eps) * mu * (n_i > 0)
        out[f"xp{i}"] = xp
        out[f"yp{i}"] = yp
        out[f"r{i}"] = r
        out[f"F{i}x"] = p[f"kappa{i}"] * rx / r**3
        out[f"F{i}y"] = p[f"kappa{i}"] * ry / r**3
        out[f"spring{i}"] = p[f"l{i}0"] + dx
    return out


def test_normal_force_by_hand(default_run: Solution) -> None:
    sol, p, y = default_run, default_run.params, default_run.y
    # N1 = M1 g + P1y + Q1y with P1y = k1y l1x theta1 + c1y l1x theta1_dot and
    # Q1y = (kp1 dx1 + cp1 dx1_dot) cos(phi1).
    n1 = (
        p.M1 * p.g
        + p.k1y * p.l1x * y[IDX["theta1"]]
        + p.c1y * p.l1x * y[IDX["theta1_dot"]]
        + (p.kp1 * y[IDX["dx1"]] + p.cp1 * y[IDX["dx1_dot"]]) * np.cos(y[IDX["phi1"]])
    )
    np.testing.assert_allclose(sol.observable("N1"), n1, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(sol["N1"], n1, rtol=1e-13, atol=1e-12)
    assert np.ptp(n1) > 0.1  # the test is not vacuous: N1 varies along the run


def test_relative_velocity_by_hand(default_run: Solution) -> None:
    sol = default_run
    np.testing.assert_array_equal(sol["v_rel1"], sol.params.v_dr - sol["x1_dot"])
    np.testing.assert_array_equal(sol["v_rel2"], sol.params.v_dr - sol["x2_dot"])


@pytest.mark.parametrize(
    "name",
    [
        *("N2", "Ffr1", "Ffr2", "xp1", "yp1", "xp2", "yp2", "r1", "r2"),
        *("F1x", "F1y", "F2x", "F2y", "spring1", "spring2"),
    ],
)
def test_other_observables_by_hand(default_run: Solution, name: str) -> None:
    expected = _by_hand(default_run.params, default_run.y)[name]
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(default_run[name], expected, rtol=1e-12, atol=1e-12 * scale)


def test_every_observable_has_one_value_per_output_time(default_run: Solution) -> None:
    assert stickslip.QUANTITY_NAMES == (*stickslip.STATE_NAMES, *stickslip.OBSERVABLE_NAMES)
    for name in stickslip.OBSERVABLE_NAMES:
        values = default_run.observable(name)
        assert values.shape == default_run.t.shape, name
        assert np.all(np.isfinite(values)), name


def test_unknown_observable_is_a_key_error(default_run: Solution) -> None:
    with pytest.raises(KeyError, match="N3"):
        default_run["N3"]
    with pytest.raises(KeyError, match="did you mean"):
        default_run.observable("v_rell")


def test_stats(default_run: Solution) -> None:
    stats = default_run.stats
    assert [f.name for f in dataclasses.fields(stats)] == [
        "n_rhs",
        "n_steps",
        "n_accepted",
        "n_rejected",
        "n_stiff",
        "stiff_at",
        "n_switches",
        "n_jac",
        "n_lu",
        "n_stiff_steps",
        "stiff_spans",
        "method",
        "switched_at",
        "n_handbacks",
    ]
    assert stats.method == "dopri5" and stats.switched_at is None and stats.n_handbacks == 0
    assert (stats.n_jac, stats.n_lu, stats.n_stiff_steps, stats.stiff_spans) == (0, 0, 0, ())
    for name in ("n_rhs", "n_steps", "n_accepted", "n_rejected", "n_stiff", "n_switches"):
        value = getattr(stats, name)
        assert isinstance(value, int), name
        assert value >= 0, name
    assert stats.stiff_at is None or isinstance(stats.stiff_at, float)
    assert default_run.nfev == stats.n_rhs
    assert stats.n_accepted >= 1
    # Hairer counts rejections only after the first accepted step.
    assert stats.n_steps >= stats.n_accepted + stats.n_rejected
    # dopri5.f's NFCN: 1 initial evaluation + 1 in HINIT + 6 per step (FSAL) + 1 per restart.
    assert stats.n_rhs == 2 + 6 * stats.n_steps + stats.n_switches
    # Output at every accepted step, plus the initial point.
    assert stats.n_switches == 0
    assert default_run.t.size == stats.n_accepted + 1
    with pytest.raises(dataclasses.FrozenInstanceError):
        stats.n_rhs = 0  # type: ignore[misc]
    # Built from the core's counters without __init__: the same object as through it, and the
    # core delivers exactly the fields (a missing or extra one would go unnoticed otherwise).
    assert stats == type(stats)(**dataclasses.asdict(stats))
    assert vars(stats).keys() == {f.name for f in dataclasses.fields(stats)}
    assert hash(stats) == hash(type(stats)(**dataclasses.asdict(stats)))


def test_stats_with_given_first_step() -> None:
    sol = simulate(Params(), (0.0, 1.0), first_step=1e-3)
    assert sol.nfev == 1 + 6 * sol.stats.n_steps + sol.stats.n_switches


def test_stiffness_is_counted_on_the_fig11_case() -> None:
    # DESIGN.md: in stick phases eps = 1e-4 makes the system stiff (Fig. 11 parameters).
    with pytest.warns(StiffnessWarning, match="held back by stiffness"):
        sol = simulate(Params(m=0.1, kappa=0.35, v_dr=0.01), (0.0, 1.0))
    assert sol.success
    assert sol.stats.n_stiff >= 1
    assert sol.stats.n_stiff_steps > 0.5 * sol.stats.n_accepted
    assert len(sol.stats.stiff_spans) >= 1
    assert sol.stats.stiff_at is not None
    assert 0.0 < sol.stats.stiff_at <= 1.0


# -- output times ------------------------------------------------------------------------------


def test_t_eval_output_is_exactly_at_requested_times() -> None:
    t_eval = np.linspace(0.0, 2.0, 41)
    dense = simulate(Params(), (0.0, 2.0), dense_output=True)
    sol = simulate(Params(), (0.0, 2.0), t_eval=t_eval)
    np.testing.assert_array_equal(sol.t, t_eval)
    assert sol.y.shape == (16, 41)
    np.testing.assert_array_equal(sol.y[:, 0], zero_state())
    # The same steps are taken, so the output is the continuous solution at those times.
    assert dense.sol is not None
    np.testing.assert_allclose(sol.y, dense.sol(t_eval), rtol=0, atol=1e-12)
    assert sol.nfev == dense.nfev


def test_t_eval_irregular_and_partial() -> None:
    t_eval = [0.1, 0.1000001, 0.5, 1.7]
    sol = simulate(Params(), (0.0, 2.0), t_eval=t_eval)
    np.testing.assert_array_equal(sol.t, t_eval)
    empty = simulate(Params(), (0.0, 2.0), t_eval=[])
    assert empty.t.shape == (0,)
    assert empty.y.shape == (16, 0)
    assert empty.success


def test_t_eval_backward() -> None:
    t_eval = np.linspace(1.0, 0.0, 11)
    sol = simulate(CONSERVATIVE, (1.0, 0.0), t_eval=t_eval)
    np.testing.assert_array_equal(sol.t, t_eval)


# -- dense output ------------------------------------------------------------------------------


def test_dense_output_at_nodes_equals_y(swing_run: Solution) -> None:
    sol = swing_run
    assert sol.sol is not None
    np.testing.assert_allclose(sol.sol(sol.t), sol.y, rtol=0, atol=1e-12)
    assert sol.sol.t_min == 0.0
    assert sol.sol.t_max == 5.0


def test_dense_output_scalar_and_array_calls(swing_run: Solution) -> None:
    assert swing_run.sol is not None
    f = swing_run.sol
    one = f(1.234)
    assert one.shape == (16,)
    assert f(np.float64(1.234)).shape == (16,)
    assert f(np.array(1.234)).shape == (16,)
    many = f([0.5, 1.234, 4.0])
    assert many.shape == (16, 3)
    np.testing.assert_array_equal(many[:, 1], one)
    np.testing.assert_array_equal(f(np.array([1.234])), one[:, None])
    assert f(np.array([])).shape == (16, 0)
    # Between nodes the interpolant is continuous and smooth: compare with a t_eval run.
    t_eval = np.linspace(0.0, 5.0, 23)
    ref = simulate(SWING, (0.0, 5.0), swing_y0(), rtol=1e-9, atol=1e-12, t_eval=t_eval)
    np.testing.assert_allclose(f(t_eval), ref.y, rtol=0, atol=1e-12)


@pytest.mark.parametrize("t", [-1e-9, -1.0, 5.0 + 1e-9, 6.0, math.nan])
def test_dense_output_outside_span_raises(swing_run: Solution, t: float) -> None:
    assert swing_run.sol is not None
    with pytest.raises(ValueError, match="outside"):
        swing_run.sol(t)
    with pytest.raises(ValueError, match="outside"):
        swing_run.sol([1.0, t])


def test_dense_output_pickles(swing_run: Solution) -> None:
    assert swing_run.sol is not None
    data = pickle.dumps(swing_run.sol)
    restored = pickle.loads(data)
    t = np.linspace(0.0, 5.0, 101)
    np.testing.assert_array_equal(restored(t), swing_run.sol(t))
    assert restored.t_min == 0.0
    assert restored.t_max == 5.0
    with pytest.raises(ValueError, match="outside"):
        restored(5.5)


def test_whole_solution_pickles(swing_run: Solution) -> None:
    restored: Solution = pickle.loads(pickle.dumps(swing_run))
    np.testing.assert_array_equal(restored.t, swing_run.t)
    np.testing.assert_array_equal(restored.y, swing_run.y)
    assert restored.params == swing_run.params
    assert restored.stats == swing_run.stats
    assert restored.sol is not None
    assert swing_run.sol is not None
    np.testing.assert_array_equal(restored.sol(2.5), swing_run.sol(2.5))


# -- backward integration ----------------------------------------------------------------------


def test_forward_then_backward_returns_to_the_initial_state() -> None:
    y0 = zero_state()
    y0[IDX["phi1"]] = 0.3
    y0[IDX["x2_dot"]] = 0.2
    fwd = simulate(CONSERVATIVE, (0.0, 2.0), y0, rtol=1e-10, atol=1e-12)
    bwd = simulate(CONSERVATIVE, (2.0, 0.0), fwd.y[:, -1], rtol=1e-10, atol=1e-12)
    assert bwd.success
    assert bwd.t[0] == 2.0
    assert bwd.t[-1] == 0.0
    assert np.all(np.diff(bwd.t) < 0)
    np.testing.assert_allclose(bwd.y[:, -1], y0, rtol=0, atol=1e-6)
    assert np.max(np.abs(fwd.y - y0[:, None])) > 0.1  # it did go somewhere


def test_backward_dense_output_and_events() -> None:
    p = CONSERVATIVE.replace(kappa=0.0)  # a swinging pendulum, well conditioned backwards
    y0 = swing_y0()
    fwd = simulate(p, (0.0, 2.0), y0, events=[Event("phi1", 0.0)], rtol=1e-10, atol=1e-12)
    bwd = simulate(
        p,
        (2.0, 0.0),
        fwd.y[:, -1],
        dense_output=True,
        events=[Event("phi1", 0.0)],
        rtol=1e-10,
        atol=1e-12,
    )
    assert bwd.sol is not None
    assert (bwd.sol.t_min, bwd.sol.t_max) == (0.0, 2.0)
    np.testing.assert_allclose(bwd.sol(bwd.t), bwd.y, rtol=0, atol=1e-12)
    # The same crossings, found in the opposite order.
    assert fwd.t_events[0].size >= 2
    np.testing.assert_allclose(bwd.t_events[0][::-1], fwd.t_events[0], rtol=0, atol=1e-6)
    np.testing.assert_allclose(bwd.y[:, -1], y0, rtol=0, atol=1e-6)


# -- events ------------------------------------------------------------------------------------


def _upward_zero_crossings(sol: Solution, name: str, level: float, n: int = 20001) -> int:
    assert sol.sol is not None
    t = np.linspace(sol.sol.t_min, sol.sol.t_max, n)
    g = sol.sol(t)[IDX[name]] - level
    return int(np.sum((g[:-1] < 0) & (g[1:] >= 0)))


def test_upward_event_on_phi1() -> None:
    sol = simulate(
        SWING,
        (0.0, 5.0),
        swing_y0(),
        rtol=1e-9,
        atol=1e-12,
        dense_output=True,
        events=[Event("phi1", 0.0, direction=1)],
    )
    (t_ev,) = sol.t_events
    (y_ev,) = sol.y_events
    assert t_ev.size >= 2
    assert y_ev.shape == (t_ev.size, 16)
    assert np.all(np.diff(t_ev) > 0)
    assert np.all((t_ev > 0.0) & (t_ev < 5.0))
    np.testing.assert_allclose(y_ev[:, IDX["phi1"]], 0.0, rtol=0, atol=1e-9)
    assert np.all(y_ev[:, IDX["phi1_dot"]] > 0)
    # Exactly the upward crossings of the continuous solution, no more, no fewer.
    assert t_ev.size == _upward_zero_crossings(sol, "phi1", 0.0)
    assert sol.sol is not None
    np.testing.assert_allclose(sol.sol(t_ev).T, y_ev, rtol=0, atol=1e-12)
    for te in t_ev:  # phi1 is negative just before and positive just after
        before, after = sol.sol(te - 1e-6)[IDX["phi1"]], sol.sol(te + 1e-6)[IDX["phi1"]]
        assert before < 0 < after
    assert sol.status == 0  # non-terminal: the run went to the end
    assert sol.t[-1] == 5.0


def test_event_directions() -> None:
    events = [Event("phi1", 0.0, 1), Event("phi1", 0.0, -1), Event("phi1", 0.0, 0)]
    sol = simulate(SWING, (0.0, 5.0), swing_y0(), rtol=1e-9, atol=1e-12, events=events)
    up, down, both = sol.t_events
    assert up.size >= 2
    assert down.size >= 2
    assert np.all(sol.y_events[0][:, IDX["phi1_dot"]] > 0)
    assert np.all(sol.y_events[1][:, IDX["phi1_dot"]] < 0)
    np.testing.assert_array_equal(both, np.sort(np.concatenate([up, down])))


def test_terminal_event_stops_the_run() -> None:
    events = [Event("phi1", 0.0, direction=1, terminal=True)]
    sol = simulate(SWING, (0.0, 5.0), swing_y0(), events=events, dense_output=True)
    assert sol.status == 1
    assert sol.success
    assert "termination event" in sol.message
    assert sol.terminal_event == 0
    assert sol.t_events[0].size == 1
    assert sol.t[-1] == sol.t_events[0][0]
    assert 0.0 < sol.t[-1] < 5.0
    np.testing.assert_array_equal(sol.y[:, -1], sol.y_events[0][0])
    assert abs(sol.y[IDX["phi1"], -1]) < 1e-9
    assert sol.sol is not None
    assert sol.sol.t_max == sol.t[-1]
    # The first upward crossing of a run without the terminal event, at the same place.
    free = simulate(SWING, (0.0, 5.0), swing_y0(), events=[Event("phi1", 0.0, direction=1)])
    assert sol.t_events[0][0] == pytest.approx(free.t_events[0][0], abs=1e-9)


def test_terminal_event_with_t_eval() -> None:
    events = [Event("phi1", 0.0, direction=1, terminal=True)]
    t_eval = np.linspace(0.0, 5.0, 51)
    sol = simulate(SWING, (0.0, 5.0), swing_y0(), events=events, t_eval=t_eval)
    assert sol.status == 1
    t_stop = sol.t_events[0][0]
    np.testing.assert_array_equal(sol.t, t_eval[t_eval <= t_stop])


def test_observable_event_on_normal_force() -> None:
    level = 12.0
    events = [Event("N1", level), Event("N1", level, direction=-1)]
    sol = simulate(SWING, (0.0, 5.0), swing_y0(), rtol=1e-9, atol=1e-12, events=events)
    both, down = sol.t_events
    assert both.size >= 2
    assert down.size >= 1
    n1 = _by_hand(sol.params, sol.y_events[0].T)["N1"]
    np.testing.assert_allclose(n1, level, rtol=0, atol=1e-7)
    n1_run = sol["N1"]
    assert n1_run.min() < level < n1_run.max()
    assert set(down).issubset(set(both))


def test_simultaneous_events_are_all_reported() -> None:
    twins = [Event("phi1", 0.0, direction=1), Event("phi1", 0.0, direction=1)]
    sol = simulate(SWING, (0.0, 5.0), swing_y0(), events=twins)
    assert sol.t_events[0].size >= 2
    np.testing.assert_array_equal(sol.t_events[0], sol.t_events[1])
    np.testing.assert_array_equal(sol.y_events[0], sol.y_events[1])


def test_simultaneous_terminal_events_are_both_reported() -> None:
    twins = [
        Event("phi1", 0.0, direction=1, terminal=True),
        Event("phi1", 0.0, direction=1, terminal=True),
        Event("phi1", 0.0, direction=1),
    ]
    sol = simulate(SWING, (0.0, 5.0), swing_y0(), events=twins)
    assert sol.status == 1
    assert [te.size for te in sol.t_events] == [1, 1, 1]
    assert sol.t_events[0][0] == sol.t_events[1][0] == sol.t_events[2][0] == sol.t[-1]


def test_event_that_never_fires() -> None:
    sol = simulate(Params(), (0.0, 1.0), events=[Event("x1", 100.0, terminal=True)])
    assert sol.status == 0
    assert sol.t_events[0].shape == (0,)
    assert sol.y_events[0].shape == (0, 16)
    assert sol.events == (Event("x1", 100.0, terminal=True),)


def test_event_validation() -> None:
    with pytest.raises(EventError, match="phi3") as info:
        Event("phi3")
    assert "did you mean" in str(info.value)
    assert info.value.field == "quantity"
    with pytest.raises(EventError, match="N3"):
        Event("N3", 1.0)
    for bad in (2, -2, 0.5, True, "up"):
        with pytest.raises(EventError, match="direction") as dinfo:
            Event("phi1", 0.0, direction=bad)  # type: ignore[arg-type]
        assert dinfo.value.field == "direction"
    with pytest.raises(EventError, match="level"):
        Event("phi1", math.inf)
    with pytest.raises(EventError, match="level"):
        Event("phi1", "0")  # type: ignore[arg-type]
    with pytest.raises(EventError, match="terminal"):
        Event("phi1", terminal=1)  # type: ignore[arg-type]
    with pytest.raises(EventError, match=r"events\[1\]") as einfo:
        simulate(Params(), (0.0, 1.0), events=[Event("phi1"), "phi1"])  # type: ignore[list-item]
    assert isinstance(einfo.value, ValueError)
    assert Event("phi1", np.float64(0.5)).level == 0.5
    assert Event("phi1", np.int64(1)).level == 1  # type: ignore[arg-type]


def test_events_are_picklable_and_hashable() -> None:
    ev = Event("N1", 9.0, direction=-1, terminal=True)
    assert pickle.loads(pickle.dumps(ev)) == ev
    assert hash(ev) == hash(Event("N1", 9.0, direction=-1, terminal=True))


# -- initial state, pickling, reproducibility --------------------------------------------------


def test_zero_state() -> None:
    z = zero_state()
    assert z.shape == (16,)
    assert z.dtype == np.float64
    assert not np.any(z)
    z[0] = 1.0
    assert not np.any(zero_state())  # a fresh array every call


def test_y0_none_is_the_zero_state_and_params_none_the_defaults() -> None:
    a = simulate(Params(), (0.0, 1.0))
    b = simulate(Params(), (0.0, 1.0), zero_state())
    c = simulate(None, (0.0, 1.0), [0.0] * 16)
    for other in (b, c):
        np.testing.assert_array_equal(a.t, other.t)
        np.testing.assert_array_equal(a.y, other.y)
    assert c.params == Params()


def test_y0_is_not_modified() -> None:
    y0 = swing_y0()
    keep = y0.copy()
    simulate(SWING, (0.0, 0.5), y0)
    np.testing.assert_array_equal(y0, keep)


def test_params_pickle_and_rerun() -> None:
    p = Params(m=0.1, kappa=0.35, v_dr=0.01)
    q = pickle.loads(pickle.dumps(p))
    a = simulate(p, (0.0, 0.2), warn_stiff=False)
    b = simulate(q, (0.0, 0.2), warn_stiff=False)
    np.testing.assert_array_equal(a.y, b.y)


def test_runs_are_reproducible_bit_for_bit() -> None:
    def run() -> Solution:
        return simulate(
            Params(m=0.1, kappa=0.35, v_dr=0.01),
            (0.0, 0.5),
            swing_y0(),
            dense_output=True,
            events=[Event("phi1", 0.0), Event("N1", 5.0)],
            warn_stiff=False,
        )

    a, b = run(), run()
    assert a.t.tobytes() == b.t.tobytes()
    assert a.y.tobytes() == b.y.tobytes()
    assert len(a.t_events) == len(b.t_events) == 2
    for ta, tb, ya, yb in zip(a.t_events, b.t_events, a.y_events, b.y_events, strict=True):
        assert ta.tobytes() == tb.tobytes()
        assert ya.tobytes() == yb.tobytes()
    assert a.stats == b.stats
    assert a.sol is not None
    assert b.sol is not None
    t = np.linspace(0.0, 0.5, 77)
    assert a.sol(t).tobytes() == b.sol(t).tobytes()
    assert pickle.dumps(a.sol) == pickle.dumps(b.sol)

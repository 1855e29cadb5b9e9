"""``simulate(..., friction="switch")``: the exact, event-driven stick-slip model.

The oracles are the paper's formulas written out here (Eq. (1)-(3): the friction needed to hold
a block, the static limit, the kinetic friction), the energy balance ``E(t) - E(0) = W_fric -
W_damp`` with friction work computed here mode by mode, and the regularised model in its
saturated range (Fig. 5 case, no sticking), where both laws coincide.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pytest
from numpy.polynomial.legendre import leggauss

import stickslip
from stickslip import Event, OptionError, Params, Solution, simulate

Array = npt.NDArray[np.float64]
IDX = {name: i for i, name in enumerate(stickslip.STATE_NAMES)}
FIG11 = Params(m=0.1, kappa=0.35, v_dr=0.01)
MODE_NAMES = ("slip+", "slip-", "stick", "free")
_GL_X, _GL_W = leggauss(6)


def loads(p: Params, y: Array, block: int) -> tuple[Array, Array]:
    """``(F_req, N)`` of ``block`` (1 or 2) from Eq. (1): ``F_req`` is the friction that holds
    the block at the belt's speed, ``-(P - P1x + Q1x)`` or ``-(-P + P2x + Q2x)``."""
    x1, th1, ph1, d1, x2, th2, ph2, d2, v1, w1, _, e1, v2, w2, _, e2 = y
    coupling = p["k"] * (x2 - x1) + p["c"] * (v2 - v1)
    if block == 1:
        p1x = p["k1x"] * (p["l1y"] * th1 + x1) + p["c1x"] * (p["l1y"] * w1 + v1)
        tension = p["kp1"] * d1 + p["cp1"] * e1
        required = -(coupling - p1x + tension * np.sin(ph1))
        p1y = p["k1y"] * p["l1x"] * th1 + p["c1y"] * p["l1x"] * w1
        return required, p["M1"] * p["g"] + p1y + tension * np.cos(ph1)
    p2x = p["k2x"] * (p["l2y"] * th2 - x2) + p["c2x"] * (p["l2y"] * w2 - v2)
    tension = p["kp2"] * d2 + p["cp2"] * e2
    required = -(-coupling + p2x + tension * np.sin(ph2))
    p2y = p["k2y"] * p["l2x"] * th2 + p["c2y"] * p["l2x"] * w2
    return required, p["M2"] * p["g"] + p2y + tension * np.cos(ph2)


def block_modes(sol: Solution, times: Array) -> list[Array]:
    """Per block, the mode name (index into ``MODE_NAMES``) of the step ending at each time: the
    last logged mode strictly before it (the initial mode at ``t0``)."""
    log_t = np.array([t for t, _ in sol.modes])
    codes = np.array([c for _, c in sol.modes])
    k = np.maximum(np.searchsorted(log_t, times, side="left") - 1, 0)
    return [codes[k] % 4, codes[k] // 4]


def friction(p: Params, y: Array, block: int, mode: Array) -> Array:
    """Friction force on ``block`` in ``mode`` (codes of ``MODE_NAMES``), from the paper's law."""
    v = p["v_dr"] - y[IDX[f"x{block}_dot"]]
    required, n = loads(p, y, block)
    sign = np.where(mode == 0, 1.0, -1.0)
    kinetic = sign * p[f"mu{block}_st"] / (1.0 + p[f"delta{block}"] * np.abs(v)) * n
    return np.select([mode <= 1, mode == 2], [kinetic, required], 0.0)


@pytest.fixture(scope="module")
def fig11() -> Solution:
    return simulate(FIG11, (0.0, 20.0), rtol=1e-9, atol=1e-12, dense_output=True, friction="switch")


# -- the option --------------------------------------------------------------------------------


@pytest.mark.parametrize("bad", ["sign", "", "TANH", 1, None])
def test_unknown_friction_law_is_an_option_error(bad: object) -> None:
    with pytest.raises(OptionError, match="friction") as info:
        simulate(None, (0.0, 1.0), friction=bad)  # type: ignore[arg-type]
    assert info.value.field == "friction"


def test_tanh_runs_have_no_modes() -> None:
    sol = simulate(FIG11, (0.0, 1.0), warn_stiff=False)
    assert sol.friction == "tanh"
    assert sol.modes == [] and sol.transitions == []
    with pytest.raises(KeyError, match="friction='switch'"):
        sol.observable("stick1")
    with pytest.raises(KeyError, match="unknown quantity"):
        sol.observable("stick3")


# -- stick, slip and the transitions -----------------------------------------------------------


def test_stick_holds_the_belt_speed_within_the_friction_cone(fig11: Solution) -> None:
    sol, p = fig11, FIG11
    assert sol.friction == "switch"
    for block in (1, 2):
        stick = sol.observable(f"stick{block}")
        assert set(np.unique(stick)) == {0.0, 1.0}
        held = stick == 1.0
        assert held.sum() > 20
        v_rel = sol[f"v_rel{block}"]
        assert np.all(v_rel[held] == 0.0)
        required, n = loads(p, sol.y, block)
        ffr = sol.observable(f"Ffr{block}")
        # In stick the friction force is exactly what holds the block, within mu_st N.
        np.testing.assert_allclose(ffr[held], required[held], rtol=1e-12, atol=1e-12)
        assert np.all(np.abs(ffr[held]) <= p[f"mu{block}_st"] * n[held] * (1 + 1e-9))
        # In slip it is the kinetic friction of the paper's law with the exact sign.
        slip = ~held
        mu_k = p[f"mu{block}_st"] / (1.0 + p[f"delta{block}"] * np.abs(v_rel[slip]))
        np.testing.assert_allclose(np.abs(ffr[slip]), mu_k * n[slip], rtol=1e-12, atol=1e-12)


def test_transitions_are_listed_with_times_and_kinds(fig11: Solution) -> None:
    sol, p = fig11, FIG11
    assert sol.modes[0] == (0.0, 0)  # zero state: v_rel = v_dr > 0, both slip+
    assert len(sol.transitions) >= 8
    current = {1: "slip+", 2: "slip+"}
    y = np.empty(16)
    for t, block, before, after in sol.transitions:
        assert before in MODE_NAMES and after in MODE_NAMES and before != after
        assert current[block] == before, "each transition starts from the block's mode"
        current[block] = after
        y[:] = sol.sol(t)
        required, n = loads(p, y, block)
        v_rel = p["v_dr"] - y[IDX[f"x{block}_dot"]]
        limit = p[f"mu{block}_st"] * n
        if after == "stick":
            assert abs(v_rel) < 1e-10 and abs(required) < limit
        elif before == "stick":
            assert abs(abs(required) - limit) < 1e-8 * limit
            assert (required > 0) == (after == "slip+")
    times = [t for t, *_ in sol.transitions]
    assert times == sorted(times)
    # The mode log and the transitions tell the same story.
    assert len(sol.modes) - 1 <= len(sol.transitions)


def test_energy_balance_holds_across_transitions(fig11: Solution) -> None:
    """``E(t) - E(0) = W_fric - W_damp``: the friction work integrated step by step (every step
    lies in one mode) with this file's friction law, the damper work from the core's
    (separately checked) observable."""
    sol, p = fig11, FIG11
    assert sol.sol is not None
    a, b = sol.t[:-1, None], sol.t[1:, None]
    nodes = 0.5 * (a + b) + 0.5 * (b - a) * _GL_X
    weights = 0.5 * (b - a) * _GL_W
    states = sol.sol(nodes.ravel())
    modes = block_modes(sol, np.repeat(sol.t[1:], nodes.shape[1]))
    power = sum(
        friction(p, states, blk, modes[blk - 1]) * states[IDX[f"x{blk}_dot"]] for blk in (1, 2)
    )
    w_fric = np.concatenate([[0.0], np.cumsum((power.reshape(nodes.shape) * weights).sum(1))])
    flat = np.ascontiguousarray(states.T)
    damp = stickslip._core.quantity(p.as_array(), "P_damp", flat).reshape(nodes.shape)
    w_damp = np.concatenate([[0.0], np.cumsum((damp * weights).sum(1))])
    e = sol.observable("E_mech")
    scale = max(abs(e[0]), sol.observable("E_kin").max(), w_damp[-1], np.abs(w_fric).max())
    residual = np.abs((e - e[0]) - w_fric + w_damp).max() / scale
    assert residual < 1e-8, f"energy balance residual {residual:.2e}"
    # The core's friction power (mode at each output) agrees with this file's law.
    codes = block_modes(sol, sol.t)
    mine = sum(friction(p, sol.y, blk, codes[blk - 1]) * sol.y[8 + 4 * (blk - 1)] for blk in (1, 2))
    np.testing.assert_allclose(sol.observable("P_fric"), mine, rtol=1e-11, atol=1e-12)


# -- agreement with the regularised law and events ---------------------------------------------


def test_both_laws_agree_where_the_blocks_only_slip() -> None:
    """Fig. 5 case: ``tanh(v_rel / 1e-4)`` is 1 to the last bit throughout."""
    t = np.linspace(0.0, 10.0, 201)
    kw = {"rtol": 1e-10, "atol": 1e-12, "t_eval": t}
    tanh = simulate(None, (0.0, 10.0), **kw)  # type: ignore[arg-type]
    switch = simulate(None, (0.0, 10.0), friction="switch", **kw)  # type: ignore[arg-type]
    assert all(after != "stick" for _, _, _, after in switch.transitions)
    assert np.abs(tanh.y[:8] - switch.y[:8]).max() < 1e-7
    np.testing.assert_allclose(switch["Ffr1"], tanh["Ffr1"], rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize("law", ["tanh", "switch"])
def test_events_work_with_both_laws(law: str) -> None:
    # phi1 swings between 0 and -2.2 rad in this case, v_rel1 between 0 and 0.05 m/s.
    events = [Event("phi1", -1.0), Event("v_rel1", 0.005, direction=-1)]
    sol = simulate(
        FIG11,
        (0.0, 5.0),
        rtol=1e-9,
        atol=1e-12,
        events=events,
        dense_output=True,
        friction=law,
        warn_stiff=False,
    )
    assert sol.sol is not None
    assert sol.t_events[0].size > 0 and sol.t_events[1].size > 0
    for t in sol.t_events[0]:
        assert abs(sol.sol(t)[IDX["phi1"]] + 1.0) < 1e-8
    for t in sol.t_events[1]:
        assert abs(FIG11["v_dr"] - sol.sol(t)[IDX["x1_dot"]] - 0.005) < 1e-8
    terminal = simulate(
        FIG11,
        (0.0, 5.0),
        events=[Event("phi1", -1.0, terminal=True)],
        friction=law,
        warn_stiff=False,
    )
    assert terminal.status == 1 and terminal.t[-1] == pytest.approx(sol.t_events[0][0], abs=1e-6)


def test_friction_events_see_the_mode() -> None:
    """An event on ``Ffr1`` in the switch model is located on the friction of the current mode.
    Kinetic friction stays near ``mu_k N ~ 3.7 N`` here, so a level of 1 N is crossed only while
    block 1 sticks and the holding force grows towards break-away."""
    sol = simulate(
        FIG11, (0.0, 20.0), rtol=1e-9, atol=1e-12, dense_output=True, friction="switch",
        events=[Event("Ffr1", 1.0)],
    )  # fmt: skip
    assert sol.sol is not None
    assert sol.t_events[0].size >= 3
    for t in sol.t_events[0]:
        y = sol.sol(t)
        required, _ = loads(FIG11, y, 1)
        assert abs(required - 1.0) < 1e-8
        assert FIG11["v_dr"] - y[IDX["x1_dot"]] == 0.0

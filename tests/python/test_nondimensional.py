"""The non-dimensional form: a dimensional run and the dimensionless run of its groups agree
after rescaling, and two parameter sets with the same groups have the same dimensionless
motion."""

from __future__ import annotations

import math

import numpy as np
import pytest

import stickslip as ss
from stickslip.nondimensional import (
    FIXED_BY_SCALES,
    GROUP_NAMES,
    dimensional_params,
    group_formulas,
    scales,
    to_dimensional_state,
    to_dimensionless_state,
)

P = ss.Params(m=0.1, kappa=0.35, v_dr=0.1)
TAU = 20.0  # dimensionless time, about 4.5 s
Y0 = np.zeros(16)
Y0[ss.STATE_NAMES.index("phi1")] = 0.3
Y0[ss.STATE_NAMES.index("x2_dot")] = 0.05


def test_groups():
    g = ss.nondimensionalize(P)
    assert tuple(g) == GROUP_NAMES and len(g) == 39
    assert not set(FIXED_BY_SCALES) & set(g)
    s = scales(P)
    assert s.time == pytest.approx(math.sqrt(0.5 / 9.81))
    assert g["v_dr"] == pytest.approx(0.1 / math.sqrt(9.81 * 0.5))  # a Froude number
    assert g["k"] == pytest.approx(100 * 0.5 / (1.0 * 9.81))
    assert g["kappa1"] == pytest.approx(0.35 / (1.0 * 9.81 * 0.5**2))
    assert g["mu1_st"] == P["mu1_st"] and g["m1"] == pytest.approx(0.1)
    formulas = group_formulas()
    assert formulas["k"] == "k l10 / (M1 g)"
    assert formulas["c"] == "c sqrt(l10) / (M1 sqrt(g))"
    assert formulas["eps"] == "eps / (sqrt(l10) sqrt(g))"
    assert dimensional_params(g)["M1"] == 1.0
    assert ss.nondimensionalize(dimensional_params(g)) == pytest.approx(g)
    with pytest.raises(ss.ParameterError):
        dimensional_params({"M1": 2.0})


def dimensionless_run(params, friction="switch"):
    """The motion of ``params`` from ``Y0`` (dimensional), in dimensionless time and states."""
    s = scales(params)
    t = np.linspace(0.0, TAU, 201)
    sol = ss.simulate(
        params,
        (0.0, TAU * s.time),
        Y0 * ss.nondimensional.state_scales(s) / ss.nondimensional.state_scales(scales(P)),
        t_eval=t * s.time,
        rtol=1e-11,
        atol=1e-14,
        friction=friction,
    )
    return to_dimensionless_state(sol.y, s)


@pytest.mark.parametrize("friction", ["tanh", "switch"])
def test_dimensional_and_dimensionless_runs_agree(friction):
    s = scales(P)
    t = np.linspace(0.0, TAU, 201)
    dim = ss.simulate(
        P,
        (0.0, TAU * s.time),
        Y0,
        t_eval=t * s.time,
        rtol=1e-11,
        atol=1e-14,
        friction=friction,
        warn_stiff=False,
    )
    nd = ss.simulate_dimensionless(
        ss.nondimensionalize(P),
        (0.0, TAU),
        to_dimensionless_state(Y0, s),
        t_eval=t,
        rtol=1e-11,
        atol=1e-14,
        friction=friction,
        warn_stiff=False,
    )
    assert nd.t == pytest.approx(dim.t / s.time)
    assert to_dimensional_state(nd.y, s) == pytest.approx(dim.y, rel=1e-6, abs=1e-8)


def test_same_groups_same_dimensionless_motion():
    # Every mass times 3, every length times 2, and g such that the time scale grows by 1.5:
    # each parameter is rescaled by its unit, so all 39 groups stay the same.
    new = scales(P)
    a, b, c = 3.0, 2.0, 1.5
    target = ss.nondimensional.Scales(mass=a * new.mass, length=b * new.length, time=c * new.time)
    values = {n: ss.nondimensionalize(P)[n] * target.unit_of(n) for n in GROUP_NAMES}
    values.update(M1=target.mass, l10=target.length, g=target.length / target.time**2)
    q = ss.Params(**values)
    assert ss.nondimensionalize(q) == pytest.approx(ss.nondimensionalize(P), rel=1e-12)
    assert scales(q).time == pytest.approx(target.time)
    first, second = dimensionless_run(P), dimensionless_run(q)
    assert first == pytest.approx(second, rel=1e-6, abs=1e-9)
    assert np.ptp(first[ss.STATE_NAMES.index("phi1")]) > 0.1, "the motion is not trivial"

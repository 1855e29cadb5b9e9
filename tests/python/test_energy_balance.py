"""Energy balance along integrated trajectories: ``E(t) - E(0) = W_fric(t) - W_damp(t)``.

``E = T + V`` is the mechanical energy (core observable ``E_mech``, itself checked against the
sympy oracle's ``T + V``); ``W_damp`` and ``W_fric`` are the time integrals of the damper power
``2 D`` (Rayleigh function) and of the belt friction power ``F_fr1 x1' + F_fr2 x2'`` (Eq. (3)),
both computed here from the paper's formulas, not from the core. The integrals use 6-point
Gauss-Legendre quadrature on every accepted step, evaluated on the dense output: the damper power
is a degree-8 polynomial in time there (quadratic in a quartic interpolant), which this rule
integrates exactly, so the only error left is the integration error of the trajectory itself.

Energy scale of the relative errors: ``max(|E(0)|, max_t E_kin, W_damp(t_end), max_t |W_fric|)``.
"""

from __future__ import annotations

import numpy as np
import pytest
from lagrangian_model import derive
from numpy.polynomial.legendre import leggauss

import stickslip

# A non-trivial initial state: large pendulum angles, stretched/compressed springs, all moving.
Y0 = np.array(
    [0.05, 0.1, 1.0, 0.05, -0.03, -0.05, -0.7, -0.02, 0.2, -0.5, 1.5, 0.3, -0.1, 0.4, -2.0, -0.2]
)
T_END = 5.0
NO_DAMPERS = {"c": 0.0, "cx": 0.0, "cy": 0.0, "c1": 0.0, "c2": 0.0, "cp": 0.0}
_GL_X, _GL_W = leggauss(6)


def damper_power(p, y):
    """``2 D``: ``D`` is the Rayleigh function of the nine dampers (vectorised over columns)."""
    _, _, _, _, _, _, _, _, v1, w1, _, e1, v2, w2, _, e2 = y
    return (
        p["c"] * (v2 - v1) ** 2
        + p["c1x"] * (p["l1y"] * w1 + v1) ** 2
        + p["c1y"] * (p["l1x"] * w1) ** 2
        + p["c1"] * w1**2
        + p["cp1"] * e1**2
        + p["c2x"] * (p["l2y"] * w2 - v2) ** 2
        + p["c2y"] * (p["l2x"] * w2) ** 2
        + p["c2"] * w2**2
        + p["cp2"] * e2**2
    )


def friction_power(p, y):
    """``sum_i F_fri x_i'`` with Eq. (2)-(3), ``N_i = M_i g + P_iy + Q_iy`` (vectorised)."""
    total = 0.0
    for i, off in ((1, 0), (2, 4)):
        theta, phi, dx = y[off + 1], y[off + 2], y[off + 3]
        x_dot, theta_dot, dx_dot = y[8 + off], y[8 + off + 1], y[8 + off + 3]
        p_iy = p[f"k{i}y"] * p[f"l{i}x"] * theta + p[f"c{i}y"] * p[f"l{i}x"] * theta_dot
        q_iy = (p[f"kp{i}"] * dx + p[f"cp{i}"] * dx_dot) * np.cos(phi)
        n = p[f"M{i}"] * p["g"] + p_iy + q_iy
        v = p["v_dr"] - x_dot
        mu = p[f"mu{i}_st"] / (1.0 + p[f"delta{i}"] * np.abs(v))
        f = np.where(n > 0.0, n * np.tanh(v / p["eps"]) * mu, 0.0)
        total = total + f * x_dot
    return total


def work(sol, power, p):
    """``W(t_n) = int_0^{t_n} power dt`` at the output (accepted-step) times ``sol.t``."""
    a, b = sol.t[:-1, None], sol.t[1:, None]
    nodes = 0.5 * (a + b) + 0.5 * (b - a) * _GL_X
    weights = 0.5 * (b - a) * _GL_W
    states = sol.sol(nodes.ravel()).reshape(16, *nodes.shape)
    per_step = (power(p, states) * weights).sum(axis=1)
    return np.concatenate([[0.0], np.cumsum(per_step)])


def run(params, y0, rtol, atol):
    # The Fig. 11 case is stiff in its stick phases; the balance, not the warning, is the point.
    sol = stickslip.simulate(
        params, (0.0, T_END), y0, rtol=rtol, atol=atol, dense_output=True, warn_stiff=False
    )
    assert sol.success and sol.t[-1] == T_END
    return sol


@pytest.fixture(scope="module")
def oracle():
    return derive()


def check_observables(sol, oracle):
    """The core's energy and power observables equal this file's / the oracle's formulas."""
    p = sol.params
    assert np.allclose(sol.observable("P_damp"), damper_power(p, sol.y), rtol=1e-13, atol=1e-13)
    assert np.allclose(sol.observable("P_fric"), friction_power(p, sol.y), rtol=1e-13, atol=1e-13)
    e_mech = sol.observable("E_mech")
    e_kin = sol.observable("E_kin")
    for j in range(0, sol.t.size, 25):
        kin, pot = oracle.energy(p, sol.y[:, j])
        assert abs(kin - e_kin[j]) <= 1e-13 * max(1.0, abs(kin))
        assert abs(kin + pot - e_mech[j]) <= 1e-13 * max(1.0, abs(kin + pot))


def balance(sol):
    """Residual ``E(t) - E(0) - W_fric + W_damp`` at every step, relative to the energy scale."""
    p = sol.params
    e = sol.observable("E_mech")
    w_damp = work(sol, damper_power, p)
    w_fric = work(sol, friction_power, p)
    scale = max(abs(e[0]), sol.observable("E_kin").max(), w_damp[-1], np.abs(w_fric).max())
    residual = (e - e[0]) - w_fric + w_damp
    return np.abs(residual).max() / scale, w_damp, w_fric, scale


def test_damped_balance_without_friction(oracle):
    p = stickslip.Params(mu_st=0.0)
    sol = run(p, Y0, 1e-10, 1e-12)
    check_observables(sol, oracle)
    rel, w_damp, w_fric, scale = balance(sol)
    assert np.all(w_fric == 0.0)
    # The dampers take a sizeable part of the energy: the balance is not trivially satisfied.
    assert w_damp[-1] > 0.3 * scale
    assert rel < 1e-9, f"energy balance residual {rel:.2e} (measured ~4e-12)"
    # Sensitivity: dropping one damper (cp1) from the power is seen far above the tolerance.
    w_missing = work(sol, lambda q, y: damper_power(q, y) - q["cp1"] * y[11] ** 2, p)
    e = sol.observable("E_mech")
    assert np.abs(e - e[0] + w_missing).max() / scale > 1e-4


def drift(params, rtol):
    sol = stickslip.simulate(params, (0.0, T_END), Y0, rtol=rtol, atol=1e-2 * rtol)
    assert sol.success
    e = sol.observable("E_mech")
    scale = max(abs(e[0]), sol.observable("E_kin").max())
    return np.abs(e - e[0]).max() / scale


def test_conservative_energy_converges_with_tolerance():
    """No dampers, no friction: ``E`` is a constant of motion and its numerical drift shrinks in
    proportion to the tolerance (measured: 1.1e-7 at rtol 1e-8, 1.0e-10 at 1e-11)."""
    p = stickslip.Params(mu_st=0.0, **NO_DAMPERS)
    coarse = drift(p, 1e-8)
    fine = drift(p, 1e-11)
    assert fine < 1e-9
    assert coarse / fine >= 30.0, f"drift {coarse:.2e} -> {fine:.2e}"
    # And the motion is far from trivial: the kinetic energy exchanges a lot with the potential.
    sol = stickslip.simulate(p, (0.0, T_END), Y0, rtol=1e-8, atol=1e-10)
    e_kin = sol.observable("E_kin")
    assert e_kin.max() - e_kin.min() > 0.3 * abs(sol.observable("E_mech")[0])


@pytest.mark.parametrize(
    ("name", "overrides", "measured"),
    [
        ("default", {}, 7e-12),
        # Fig. 11 of the paper: stick-slip with long stick phases (tanh(v/eps) in its steep part).
        ("fig11", {"m": 0.1, "kappa": 0.35, "v_dr": 0.01}, 1e-10),
    ],
)
def test_balance_with_belt_friction(oracle, name, overrides, measured):
    """Paper's Section 2 case (and Fig. 11) from the zero state: the belt feeds energy in
    (``W_fric``), the dampers take it out."""
    p = stickslip.Params(**overrides)
    sol = run(p, None, 1e-10, 1e-12)
    assert sol.stats.n_switches == 0  # the normal forces stay positive: friction always on
    check_observables(sol, oracle)
    rel, w_damp, w_fric, scale = balance(sol)
    assert np.abs(w_fric).max() > 0.05 * scale and w_damp[-1] > 0.05 * scale
    assert rel < 1e-9, f"{name}: energy balance residual {rel:.2e} (measured ~{measured:.0e})"

"""The energy balance report: the residual of ``E(t) - E(0) = W_fric - W_damp`` measures the
integration error, so it shrinks with the tolerance; its terms have the right signs; and the
report works for the switch model and without dense output."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

import stickslip as ss

Y0 = np.array(
    [0.05, 0.1, 1.0, 0.05, -0.03, -0.05, -0.7, -0.02, 0.2, -0.5, 1.5, 0.3, -0.1, 0.4, -2.0, -0.2]
)


def report(rtol, friction="tanh", **kw):
    sol = ss.simulate(
        ss.Params(v_dr=0.3),
        (0.0, 5.0),
        Y0,
        rtol=rtol,
        atol=rtol * 1e-3,
        dense_output=True,
        friction=friction,
        warn_stiff=False,
        **kw,
    )
    return ss.energy_report(sol)


def test_residual_shrinks_with_the_tolerance():
    residuals = [report(rtol).relative_residual for rtol in (1e-5, 1e-7, 1e-9)]
    assert residuals[0] > 10 * residuals[1] > 100 * residuals[2]
    assert residuals[2] < 1e-7


def test_terms_and_summary():
    r = report(1e-8)
    assert r.quadrature == "gauss-legendre"
    assert np.all(np.diff(r.damper_loss) >= 0), "dampers only dissipate"
    assert r.damper_loss[-1] > 0.1 * r.scale
    assert r.residual[0] == 0.0 and r.t[0] == 0.0 and r.t[-1] == pytest.approx(5.0)
    text = r.summary()
    assert "residual" in text and "damper losses" in text
    fig, ax = plt.subplots()
    assert len(r.plot(ax=ax)) == 4
    plt.close(fig)


def test_switch_model_balance():
    # With exact friction the work of a sticking block's friction is that of the mode's force.
    r = report(1e-9, friction="switch")
    assert r.relative_residual < 1e-6


def test_without_dense_output_the_trapezoidal_rule():
    sol = ss.simulate(ss.Params(v_dr=0.3), (0.0, 5.0), Y0, rtol=1e-9, atol=1e-12, warn_stiff=False)
    r = ss.energy_report(sol)
    assert r.quadrature == "trapezoid"
    assert r.relative_residual < 1e-2
    assert r.relative_residual > report(1e-9).relative_residual

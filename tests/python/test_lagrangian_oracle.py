"""The Rust right-hand side against equations of motion derived from the Lagrangian with sympy.

The oracle (``lagrangian_model.py``) builds ``T``, ``V`` and the Rayleigh function ``D`` of the
paper's system from scratch, applies Lagrange's equations symbolically and solves the mass-matrix
system numerically; belt friction (Eq. (2)-(3)) enters as the generalised force on ``x_i``. It
shares no code or formula with ``src/model/``.

Acceptance criterion, per component ``j`` of ``dy/dt`` (all 16, at every state)::

    |ours_j - oracle_j| <= 1e-12 * max(1, |oracle_j|)

(measured worst case on these 300 states: about 2e-14.)
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from lagrangian_model import derive

import stickslip

RTOL = 1e-12
SEED = 20240611
N_PARAM_SETS = 50

# (low, high) of a log-uniform draw, per parameter family (SI units; "plausible" laboratory sizes).
_RANGES: dict[str, tuple[float, float]] = {
    "M": (0.2, 5.0),
    "m": (0.05, 2.0),
    "B": (0.01, 1.0),
    "k": (1.0, 500.0),
    "c": (0.1, 20.0),
    "kx": (1.0, 500.0),
    "cx": (0.1, 20.0),
    "ky": (1.0, 500.0),
    "cy": (0.1, 20.0),
    "kt": (0.5, 50.0),
    "ct": (0.05, 5.0),
    "lx": (0.1, 1.5),
    "ly": (0.1, 1.5),
    "l0": (0.2, 1.5),
    "kp": (5.0, 500.0),
    "cp": (0.1, 20.0),
    "Ld": (0.3, 2.0),
    "L": (0.5, 5.0),
    "kappa": (0.01, 3.0),
    "mu": (0.05, 1.0),
    "delta": (0.1, 10.0),
    "eps": (1e-6, 1e-2),
    "g": (1.0, 20.0),
}

# Non-negative parameters that some parameter sets set to exactly zero (edge cases of the core:
# kappa = 0 is special-cased there, mu = 0 switches friction off, zero dampers and springs).
_MAY_BE_ZERO = ("k", "c", "k1x", "c2x", "k2", "c1", "kp2", "cp1", "kappa1", "kappa2", "mu1_st")


def _log_uniform(rng: np.random.Generator, key: str) -> float:
    lo, hi = _RANGES[key]
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def random_params(rng: np.random.Generator, with_zeros: bool) -> dict[str, float]:
    """A random parameter set covering every key of ``stickslip.PARAM_NAMES``."""
    d: dict[str, float] = {}
    families = {
        "M{i}": "M",
        "m{i}": "m",
        "B{i}": "B",
        "k{i}x": "kx",
        "c{i}x": "cx",
        "k{i}y": "ky",
        "c{i}y": "cy",
        "k{i}": "kt",
        "c{i}": "ct",
        "l{i}x": "lx",
        "l{i}y": "ly",
        "l{i}0": "l0",
        "kp{i}": "kp",
        "cp{i}": "cp",
        "L{i}": "Ld",
        "kappa{i}": "kappa",
        "mu{i}_st": "mu",
        "delta{i}": "delta",
    }
    for i in (1, 2):
        for pattern, family in families.items():
            d[pattern.format(i=i)] = _log_uniform(rng, family)
    for key in ("k", "c", "L", "eps", "g"):
        d[key] = _log_uniform(rng, key)
    d["v_dr"] = float(rng.uniform(-1.0, 1.0))
    if with_zeros:
        for key in rng.choice(_MAY_BE_ZERO, size=4, replace=False):
            d[str(key)] = 0.0
    assert set(d) == set(stickslip.PARAM_NAMES)
    return d


def _bob_distance(d: dict[str, float], y: np.ndarray, i: int) -> float:
    off = 0 if i == 1 else 4
    rho = d[f"l{i}0"] + y[off + 3]
    xp = y[off] + rho * math.sin(y[off + 2])
    yp = -rho * math.cos(y[off + 2])
    return math.hypot(xp, yp + d[f"L{i}"])


def random_state(rng: np.random.Generator, d: dict[str, float]) -> np.ndarray:
    """Positions with large angles (phi in [-pi, pi]), springs stretched or compressed by up to
    60 %, velocities up to 3 (m/s or rad/s); bobs kept away from their repelling bodies."""
    while True:
        y = np.empty(16)
        for off, i in ((0, 1), (4, 2)):
            l0 = d[f"l{i}0"]
            y[off] = rng.uniform(-0.5, 0.5)
            y[off + 1] = rng.uniform(-0.6, 0.6)
            y[off + 2] = rng.uniform(-math.pi, math.pi)
            y[off + 3] = rng.uniform(-0.6 * l0, 0.6 * l0)
        y[8:] = rng.uniform(-3.0, 3.0, 8)
        if all(_bob_distance(d, y, i) > 0.1 * d[f"L{i}"] for i in (1, 2)):
            return y


def set_normal_force(
    rng: np.random.Generator, d: dict[str, float], y: np.ndarray, i: int, sign: int
) -> None:
    """Sets ``theta_i_dot`` so that ``N_i = M_i g + P_iy + Q_iy`` has the given sign, clearly
    (``|N_i|`` between 0.1 and 3 times ``M_i g``), from the paper's formulas for ``P_iy``,
    ``Q_iy``: ``sign < 0`` is lost contact (friction off by Eq. (2)), ``sign > 0`` contact."""
    off = 0 if i == 1 else 4
    target = sign * rng.uniform(0.1, 3.0) * d[f"M{i}"] * d["g"]
    tension = d[f"kp{i}"] * y[off + 3] + d[f"cp{i}"] * y[8 + off + 3]
    rest = d[f"M{i}"] * d["g"] + d[f"k{i}y"] * d[f"l{i}x"] * y[off + 1]
    rest += tension * math.cos(y[off + 2])
    y[8 + off + 1] = (target - rest) / (d[f"c{i}y"] * d[f"l{i}x"])


def build_cases() -> list[tuple[str, dict[str, float], np.ndarray]]:
    """300 (kind, params, state) cases: every kind for every parameter set."""
    rng = np.random.default_rng(SEED)
    cases = []
    for n in range(N_PARAM_SETS):
        d = random_params(rng, with_zeros=(n % 5 == 4))
        # Generic state: velocities as drawn, normal forces of either sign.
        cases.append(("generic", d, random_state(rng, d)))
        # Both blocks in contact and slipping (|v_rel| >> eps, usually).
        y = random_state(rng, d)
        set_normal_force(rng, d, y, 1, +1)
        set_normal_force(rng, d, y, 2, +1)
        cases.append(("slip", d, y))
        # Block 1 lost contact (N1 < 0: friction off), block 2 in contact.
        y = random_state(rng, d)
        set_normal_force(rng, d, y, 1, -1)
        set_normal_force(rng, d, y, 2, +1)
        cases.append(("N1<0", d, y))
        # Both blocks lifted off.
        y = random_state(rng, d)
        set_normal_force(rng, d, y, 1, -1)
        set_normal_force(rng, d, y, 2, -1)
        cases.append(("N1<0,N2<0", d, y))
        # Stick regime in contact: |v_dr - x_i_dot| < eps on both blocks (tanh in its steep part).
        y = random_state(rng, d)
        y[8] = d["v_dr"] - d["eps"] * rng.uniform(-0.95, 0.95)
        y[12] = d["v_dr"] - d["eps"] * rng.uniform(-0.95, 0.95)
        set_normal_force(rng, d, y, 1, +1)
        set_normal_force(rng, d, y, 2, +1)
        cases.append(("stick", d, y))
        # Exactly at the kink of |v_rel| (v_rel = 0) on block 1, stick on block 2, in contact.
        y = random_state(rng, d)
        y[8] = d["v_dr"]
        y[12] = d["v_dr"] + 0.1 * d["eps"]
        set_normal_force(rng, d, y, 1, +1)
        set_normal_force(rng, d, y, 2, +1)
        cases.append(("v_rel=0", d, y))
    return cases


CASES = build_cases()


@pytest.fixture(scope="module")
def oracle():
    return derive()


def _rel_err(ours: np.ndarray, ref: np.ndarray) -> np.ndarray:
    return np.abs(ours - ref) / np.maximum(1.0, np.abs(ref))


def test_cases_cover_the_regimes(oracle):
    """The generated states really are in the regimes they are labelled with."""
    assert len(CASES) >= 200
    for kind, d, y in CASES:
        n1, n2 = oracle.normal_forces(d, y)
        v1, v2 = d["v_dr"] - y[8], d["v_dr"] - y[12]
        if kind == "N1<0":
            assert n1 < 0 < n2
        elif kind == "N1<0,N2<0":
            assert n1 < 0 and n2 < 0
        elif kind in ("slip", "stick", "v_rel=0"):
            assert n1 > 0 and n2 > 0
        if kind == "stick":
            assert abs(v1) < d["eps"] and abs(v2) < d["eps"]
        elif kind == "v_rel=0":
            assert v1 == 0.0 and abs(v2) < d["eps"]
    kinds = [c[0] for c in CASES]
    assert 0 < kinds.count("generic") and any(
        min(oracle.normal_forces(d, y)) < 0 for kind, d, y in CASES if kind == "generic"
    )
    # Friction really acts (non-zero generalised force) in most contact cases.
    acting = sum(
        1 for kind, d, y in CASES if kind in ("slip", "stick") and oracle.friction(d, y)[1] != 0
    )
    assert acting >= 80


def test_rhs_matches_lagrangian_oracle(oracle):
    worst = 0.0
    failures = []
    for n, (kind, d, y) in enumerate(CASES):
        ours = stickslip.rhs(stickslip.Params(**d), y)
        ref = oracle.rhs(d, y)
        err = _rel_err(ours, ref)
        worst = max(worst, float(err.max()))
        if err.max() > RTOL:
            j = int(err.argmax())
            failures.append(
                f"case {n} ({kind}): {stickslip.STATE_NAMES[j]}_dot ours={ours[j]!r} "
                f"oracle={ref[j]!r} rel.err={err[j]:.2e}"
            )
    assert not failures, f"{len(failures)} mismatches, e.g.\n" + "\n".join(failures[:10])
    print(f"max rel. error over {len(CASES)} states: {worst:.2e}")


def test_comparison_resolves_small_model_changes(oracle):
    """Sensitivity of the comparison itself: a 1e-8 relative change of single parameters, or
    friction left on where N < 0 (ignoring the unit step of Eq. (2)), is far above the
    tolerance, so the test above would see such bugs."""
    kind, d, y = CASES[0]
    ours = stickslip.rhs(stickslip.Params(**d), y)
    for key in ("m1", "M2", "kp2", "l1y", "l2x", "kappa2", "B1", "c2y", "g"):
        changed = dict(d, **{key: d[key] * (1 + 1e-8)})
        assert _rel_err(ours, oracle.rhs(changed, y)).max() > 10 * RTOL, key
    n_checked = 0
    for kind, d, y in CASES:
        if kind == "N1<0" and d["mu1_st"] > 0 and abs(d["v_dr"] - y[8]) > 10 * d["eps"]:
            ours = stickslip.rhs(stickslip.Params(**d), y)
            wrong = oracle.rhs(d, y, unit_step=False)
            assert _rel_err(ours, wrong).max() > 1e3 * RTOL
            n_checked += 1
    assert n_checked >= 20

"""One port of the paper's Eq. (1)-(5) for the peer integrators, independent of the Rust core.

The port is written once, as :func:`make_rhs`, a factory over the four transcendental
functions. With ``math``'s it is plain Python (the always-available fallback) and compiles
unchanged with ``numba.njit`` (scipy's and numbalsoda's right-hand side); with ``jax.numpy``'s
it traces into diffrax's vector field. Keeping one source means every peer integrates the same
equations, and checking that source against ``stickslip.rhs`` (:func:`check_port`) checks all
of them.

Why these choices:

* The parameters travel as a float vector in ``stickslip.PARAM_NAMES`` order (what
  ``Params.as_array()`` gives), read at run time, not baked in as constants: the Rust core
  takes its parameters at run time too, and a numbalsoda user sweeping parameters would pass
  them through its ``data`` pointer the same way.
* The unit step ``1(N_i)`` of Eq. (2) is written as a multiplication by ``(N_i > 0)`` instead
  of an ``if``: jax cannot branch on a traced value, and numba and Python multiply by a bool.
* ``r^3`` is ``r^2 sqrt(r^2)``, and each angle's sine and cosine are taken once.
* The result is a tuple of 16 floats, which numba returns without allocating.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

#: Parameter keys in the order of the vector the port reads (``stickslip.PARAM_NAMES``).
PARAM_ORDER: tuple[str, ...] = (
    "M1 M2 m1 m2 B1 B2 k c k1x k2x c1x c2x k1y k2y c1y c2y k1 k2 c1 c2 l1x l2x l1y l2y "
    "l10 l20 kp1 kp2 cp1 cp2 L1 L2 L kappa1 kappa2 mu1_st mu2_st delta1 delta2 eps v_dr g"
).split()
N_PARAMS = len(PARAM_ORDER)
N_STATES = 16

# Indices into the parameter vector. Module-level ints: numba freezes globals as constants,
# so these cost nothing in the compiled code.
_I = {name: i for i, name in enumerate(PARAM_ORDER)}
M1, M2, m1, m2 = _I["M1"], _I["M2"], _I["m1"], _I["m2"]
B1, B2, K, C = _I["B1"], _I["B2"], _I["k"], _I["c"]
K1X, K2X, C1X, C2X = _I["k1x"], _I["k2x"], _I["c1x"], _I["c2x"]
K1Y, K2Y, C1Y, C2Y = _I["k1y"], _I["k2y"], _I["c1y"], _I["c2y"]
K1, K2, C1, C2 = _I["k1"], _I["k2"], _I["c1"], _I["c2"]
L1X, L2X, L1Y, L2Y = _I["l1x"], _I["l2x"], _I["l1y"], _I["l2y"]
L10, L20, KP1, KP2, CP1, CP2 = _I["l10"], _I["l20"], _I["kp1"], _I["kp2"], _I["cp1"], _I["cp2"]
LD1, LD2, KAPPA1, KAPPA2 = _I["L1"], _I["L2"], _I["kappa1"], _I["kappa2"]
MU1, MU2, DELTA1, DELTA2 = _I["mu1_st"], _I["mu2_st"], _I["delta1"], _I["delta2"]
EPS, VDR, G = _I["eps"], _I["v_dr"], _I["g"]


def make_rhs(
    sin: Callable[[Any], Any],
    cos: Callable[[Any], Any],
    tanh: Callable[[Any], Any],
    sqrt: Callable[[Any], Any],
) -> Callable[[Any, Any], tuple[Any, ...]]:
    """Eq. (1)-(5) as ``f(y, p) -> 16-tuple of dy/dt``, over the given elementary functions.

    ``y`` has the layout of ``stickslip.STATE_NAMES`` (8 positions, then their rates), ``p``
    is the parameter vector in :data:`PARAM_ORDER`. Pass ``math``'s functions for Python and
    numba, ``jax.numpy``'s for jax.
    """

    def rhs(y: Any, p: Any) -> tuple[Any, ...]:
        x1, th1, ph1, dx1 = y[0], y[1], y[2], y[3]
        x2, th2, ph2, dx2 = y[4], y[5], y[6], y[7]
        v1, w1, om1, u1 = y[8], y[9], y[10], y[11]
        v2, w2, om2, u2 = y[12], y[13], y[14], y[15]
        g = p[G]
        s1, c1 = sin(ph1), cos(ph1)
        s2, c2 = sin(ph2), cos(ph2)
        # Pendulum lengths and spring tensions, Q_i = T_i (sin phi_i, cos phi_i).
        rho1 = p[L10] + dx1
        rho2 = p[L20] + dx2
        t1 = p[KP1] * dx1 + p[CP1] * u1
        t2 = p[KP2] * dx2 + p[CP2] * u2
        # Eq. (4)-(5): bob offsets from the repelling bodies at (0, -L_i), Coulomb repulsion.
        r1x = x1 + rho1 * s1
        r1y = p[LD1] - rho1 * c1
        r2x = x2 + rho2 * s2
        r2y = p[LD2] - rho2 * c2
        q1 = r1x * r1x + r1y * r1y
        q2 = r2x * r2x + r2y * r2y
        f1 = p[KAPPA1] / (q1 * sqrt(q1))
        f2 = p[KAPPA2] / (q2 * sqrt(q2))
        f1x, f1y = f1 * r1x, f1 * r1y
        f2x, f2y = f2 * r2x, f2 * r2y
        # Coupling spring-damper and the elements between blocks and pressing bodies.
        pc = p[K] * (x2 - x1) + p[C] * (v2 - v1)
        p1x = p[K1X] * (p[L1Y] * th1 + x1) + p[C1X] * (p[L1Y] * w1 + v1)
        p2x = p[K2X] * (p[L2Y] * th2 - x2) + p[C2X] * (p[L2Y] * w2 - v2)
        p1y = p[L1X] * (p[K1Y] * th1 + p[C1Y] * w1)
        p2y = p[L2X] * (p[K2Y] * th2 + p[C2Y] * w2)
        # Eq. (2)-(3): normal forces, regularised friction switched off without contact.
        n1 = p[M1] * g + p1y + t1 * c1
        n2 = p[M2] * g + p2y + t2 * c2
        vr1 = p[VDR] - v1
        vr2 = p[VDR] - v2
        ff1 = (n1 > 0) * n1 * tanh(vr1 / p[EPS]) * p[MU1] / (1.0 + p[DELTA1] * abs(vr1))
        ff2 = (n2 > 0) * n2 * tanh(vr2 / p[EPS]) * p[MU2] / (1.0 + p[DELTA2] * abs(vr2))
        # Eq. (1): blocks, pressing bodies, then the bobs in polar form.
        a1 = (pc - p1x + t1 * s1 + ff1) / p[M1]
        a2 = (-pc + p2x + t2 * s2 + ff2) / p[M2]
        b1 = -(p[C1] * w1 + p[K1] * th1 + p[L1Y] * p1x + p[L1X] * p1y) / p[B1]
        b2 = -(p[C2] * w2 + p[K2] * th2 + p[L2Y] * p2x + p[L2X] * p2y) / p[B2]
        mb1, mb2 = p[m1], p[m2]
        e1 = rho1 * om1 * om1 - a1 * s1 + (-t1 + mb1 * g * c1 + f1x * s1 - f1y * c1) / mb1
        e2 = rho2 * om2 * om2 - a2 * s2 + (-t2 + mb2 * g * c2 + f2x * s2 - f2y * c2) / mb2
        h1 = (-2.0 * u1 * om1 - a1 * c1 + (-mb1 * g * s1 + f1x * c1 + f1y * s1) / mb1) / rho1
        h2 = (-2.0 * u2 * om2 - a2 * c2 + (-mb2 * g * s2 + f2x * c2 + f2y * s2) / mb2) / rho2
        return (v1, w1, om1, u1, v2, w2, om2, u2, a1, b1, h1, e1, a2, b2, h2, e2)

    return rhs


#: The port in plain Python on ``math`` (the fallback when numba is missing).
rhs_python = make_rhs(math.sin, math.cos, math.tanh, math.sqrt)


def param_vector(params: Any) -> np.ndarray:
    """``params`` (a ``stickslip.Params``) as a fresh, writable float64 vector in
    :data:`PARAM_ORDER` (numbalsoda's ``data`` pointer needs a writable array)."""
    return np.array([params[name] for name in PARAM_ORDER], dtype=np.float64)


def numpy_rhs(params: Any) -> Callable[[float, np.ndarray], np.ndarray]:
    """``f(t, y) -> ndarray (16,)`` for ``solve_ivp`` from the plain-Python port."""
    p = [float(v) for v in param_vector(params)]

    def f(t: float, y: np.ndarray) -> np.ndarray:
        return np.array(rhs_python(y.tolist(), p))

    return f


def random_states(params: Any, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` states (n, 16) of the sizes met in the paper's runs, with the hard cases mixed in.

    A quarter have both block velocities within a few ``eps`` of the belt (tanh in its linear
    range, the stick phases), a tenth have the pressing bodies pulled up so that ``N_i < 0``
    (friction switched off by ``1(N_i)``).
    """
    pos = rng.uniform(-0.05, 0.05, (n, 8)) * np.array([1, 1, 20, 1, 1, 1, 20, 1])
    vel = rng.uniform(-1.0, 1.0, (n, 8)) * np.array([0.3, 0.3, 3, 0.3, 0.3, 0.3, 3, 0.3])
    y = np.concatenate([pos, vel], axis=1)
    stick = np.arange(n) % 4 == 0
    for col in (8, 12):
        y[stick, col] = params["v_dr"] + rng.uniform(-3, 3, stick.sum()) * params["eps"]
    lifted = np.arange(n) % 10 == 1
    y[lifted, 1] = y[lifted, 5] = -0.5
    return y


def random_params(rng: np.random.Generator, base: Any) -> Any:
    """``base`` (a ``stickslip.Params``) with every parameter scaled by a log-uniform factor in
    [1/2, 2], so that the check does not pass by a coincidence of the paper's round values."""
    values = {
        name: base[name] * float(np.exp(rng.uniform(-math.log(2), math.log(2))))
        for name in PARAM_ORDER
    }
    return type(base)(**values)


def check_port(
    f: Callable[[Any, Any], Sequence[float]],
    n_states: int = 500,
    n_params: int = 8,
    seed: int = 4,
    bound: float = 1e-12,
) -> float:
    """Largest relative difference of the port ``f(y, p)`` from ``stickslip.rhs``.

    Over ``n_params`` random parameter sets (the paper's default, the Fig. 11 case, and
    randomly scaled ones) and ``n_states`` random states each; the difference of component
    ``j`` is ``|f_j - rhs_j| / max(1, |rhs_j|)``. Raises ``AssertionError`` above ``bound``.
    """
    import stickslip

    rng = np.random.default_rng(seed)
    sets = [stickslip.Params(), stickslip.Params(m=0.1, kappa=0.35, v_dr=0.01)]
    while len(sets) < n_params:
        sets.append(random_params(rng, sets[len(sets) % 2]))
    worst = 0.0
    for params in sets[:n_params]:
        p = param_vector(params)
        for y in random_states(params, n_states, rng):
            want = stickslip.rhs(params, y)
            got = np.asarray(f(y, p), dtype=float)
            diff = np.abs(got - want) / np.maximum(np.abs(want), 1.0)
            worst = max(worst, float(diff.max()))
    if not worst <= bound:
        raise AssertionError(f"the peers' rhs port differs from stickslip.rhs by {worst:.3e}")
    return worst

"""Writes ``tests/data/dopri5_reference.json``: Hairer's DOPRI5 on classic problems, via scipy.

``scipy.integrate.ode(f).set_integrator("dopri5")`` runs scipy's C translation of Hairer's
``dopri5.f`` (scipy >= 1.15; earlier versions wrapped the Fortran itself) with the reference
code's defaults: ``safety = 0.9``, step ratio in ``[0.2, 10]``, ``beta = 0.04`` (scipy passes
``WORK(5) = 0``, which ``dopri5`` reads as 0.04), ``hmax = xend - x``, first step from ``HINIT``,
stiffness test every 1000 accepted steps. For each case the file records the end state and

* ``n_rhs``: right-hand-side calls counted in the Python callback (``f0``, the ``HINIT`` Euler
  step, then 6 per step: Hairer's ``NFCN``, checked against ``IWORK(17)``);
* ``n_accepted``: ``solout`` calls minus the initial one (``NACCPT``, checked against
  ``IWORK(19)``); ``n_steps`` and ``n_rejected`` are ``IWORK(18)`` and ``IWORK(20)``.

The right-hand sides are written with explicit products (``y * y``, ``r * sqrt(r)``), so that the
Rust test ``tests/dopri5_reference.rs`` evaluates them to the same bits.

Run from the repository root: ``python tests/python/make_dopri5_reference.py``.
"""

from __future__ import annotations

import json
import math
import pathlib
import warnings

import numpy as np
from scipy.integrate import ode

PATH = pathlib.Path(__file__).resolve().parents[1] / "data" / "dopri5_reference.json"

ARENSTORF_MU = 0.012277471
ARENSTORF_Y0 = [0.994, 0.0, 0.0, -2.00158510637908252240537862224]
ARENSTORF_PERIOD = 17.0652165601579625588917206249


def arenstorf(_t: float, y: np.ndarray, mu: float) -> list[float]:
    """Restricted three-body problem (HNW I, Eq. (II.0.1)), as in Hairer's ``FAREN``."""
    mup = 1.0 - mu
    r1 = (y[0] + mu) * (y[0] + mu) + y[1] * y[1]
    r1 = r1 * math.sqrt(r1)
    r2 = (y[0] - mup) * (y[0] - mup) + y[1] * y[1]
    r2 = r2 * math.sqrt(r2)
    return [
        y[2],
        y[3],
        y[0] + 2.0 * y[3] - mup * (y[0] + mu) / r1 - mu * (y[0] - mup) / r2,
        y[1] - 2.0 * y[2] - mup * y[1] / r1 - mu * y[1] / r2,
    ]


def van_der_pol(_t: float, y: np.ndarray, mu: float) -> list[float]:
    """``y1' = y2``, ``y2' = mu (1 - y1^2) y2 - y1``."""
    return [y[1], mu * (1.0 - y[0] * y[0]) * y[1] - y[0]]


def van_der_pol_scaled(_t: float, y: np.ndarray, eps: float) -> list[float]:
    """Hairer's ``FVPOL`` of ``dr_dopri5.f``: ``y2' = ((1 - y1^2) y2 - y1) / eps``."""
    return [y[1], ((1.0 - y[0] * y[0]) * y[1] - y[0]) / eps]


PROBLEMS = {
    "arenstorf": (arenstorf, ARENSTORF_MU, ARENSTORF_Y0, ARENSTORF_PERIOD),
    "van_der_pol": (van_der_pol, 1.0, [2.0, 0.0], 20.0),
    "van_der_pol_scaled": (van_der_pol_scaled, 1e-3, [2.0, 0.0], 2.0),
}

#: (problem, rtol = atol).
CASES = [
    ("arenstorf", 1e-7),
    ("arenstorf", 1e-10),
    ("van_der_pol", 1e-4),
    ("van_der_pol", 1e-6),
    ("van_der_pol", 1e-9),
    # Hairer's dr_dopri5 case (tol 1e-6) and a tighter one; at 1e-4 and looser the reference
    # stops with IDID = -4 ("problem is probably stiff"), which is not a comparable run.
    ("van_der_pol_scaled", 1e-6),
    ("van_der_pol_scaled", 1e-8),
]


def run_case(problem: str, tol: float) -> dict[str, object]:
    """One run of scipy's ``dopri5`` with counted calls."""
    f, param, y0, t_end = PROBLEMS[problem]
    n_rhs = 0
    n_solout = 0

    def rhs(t: float, y: np.ndarray) -> list[float]:
        nonlocal n_rhs
        n_rhs += 1
        return f(t, y, param)

    def solout(_t: float, _y: np.ndarray) -> None:
        nonlocal n_solout
        n_solout += 1

    solver = ode(rhs).set_integrator("dopri5", rtol=tol, atol=tol, nsteps=10**6)
    solver.set_solout(solout)
    solver.set_initial_value(np.array(y0, dtype=float), 0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a failed run (e.g. IDID = -4, stiff) must not pass
        y_end = solver.integrate(t_end)
    if not solver.successful() or solver.t != t_end:
        raise RuntimeError(f"{problem} at tol {tol}: dopri5 did not reach t_end")
    iwork = solver._integrator.iwork
    nfcn, nstep, naccpt, nrejct = (int(v) for v in iwork[16:20])
    n_accepted = n_solout - 1
    if (nfcn, naccpt) != (n_rhs, n_accepted):
        raise RuntimeError(f"counters disagree: IWORK {nfcn, naccpt}, counted {n_rhs, n_accepted}")
    return {
        "problem": problem,
        "param": param,
        "y0": [float(v) for v in y0],
        "rtol": tol,
        "atol": tol,
        "t_end": t_end,
        "y_end": [float(v) for v in y_end],
        "n_rhs": n_rhs,
        "n_accepted": n_accepted,
        "n_steps": nstep,
        "n_rejected": nrejct,
    }


def compute() -> dict[str, object]:
    """The whole reference data set."""
    return {
        "generator": "tests/python/make_dopri5_reference.py (scipy.integrate.ode 'dopri5')",
        "cases": [run_case(problem, tol) for problem, tol in CASES],
    }


def main() -> None:
    PATH.parent.mkdir(parents=True, exist_ok=True)
    PATH.write_text(json.dumps(compute(), indent=2) + "\n")
    print(f"wrote {PATH}")


if __name__ == "__main__":
    main()

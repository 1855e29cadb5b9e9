"""Writes ``tests/data/dop853_reference.json``: Hairer's DOP853 on classic problems, via scipy.

``scipy.integrate.ode(f).set_integrator("dop853")`` runs scipy's C translation of Hairer's
``dop853.f`` (``scipy/integrate/src/dop.c``): ``safety = 0.9``, ``beta = 0``,
``hmax = xend - x``, first step from ``HINIT``, stiffness test every 1000 accepted steps, no dense
output (``IOUT = 1``: 12 evaluations per accepted step, 11 per rejected one).

The translation differs from ``dop853.f`` in one place: after a rejected step ``dop853.f`` takes
``h / min(1/fac1, err^(1/8)/safe)``, the translation ``h / min(1/fac1, (1/fac1)/safe)``, i.e.
always the largest reduction ``fac1`` (the lower bound of the step ratio, ``dfactor``). The two
rules agree whenever ``fac1 >= safe``, since a rejected step has ``err^(1/8) > 1``. So each case
is run twice:

* ``"exact"``, with ``dfactor = 0.9`` (``= safe``): the reference code's step sequence is then
  ``dop853.f``'s, and ``tests/dop853_reference.rs`` requires equal counters;
* ``"defaults"``, with ``dop853.f``'s default ``WORK(3) = 0.333`` (scipy's own default is 0.3):
  the translation's rejections shrink harder than ``dop853.f``'s, so a faithful DOP853 makes the
  same accepted steps between rejections but not the same sequence; the Rust test requires
  counts within a few per cent (never more work than the reference).

For each run the file records the end state and

* ``n_rhs``: right-hand-side calls counted in the Python callback (``f0``, the ``HINIT`` Euler
  step, then 11 per step and 1 per accepted step: Hairer's ``NFCN``, checked against
  ``IWORK(17)``);
* ``n_accepted``: ``solout`` calls minus the initial one (``NACCPT``, checked against
  ``IWORK(19)``); ``n_steps`` and ``n_rejected`` are ``IWORK(18)`` and ``IWORK(20)``.

The problems are those of ``make_dopri5_reference.py`` (same bit-exact right-hand sides, read by
``tests/dop853_reference.rs``). Run from the repository root:
``python tests/python/make_dop853_reference.py``.
"""

from __future__ import annotations

import json
import pathlib
import warnings

import numpy as np
from make_dopri5_reference import PROBLEMS
from scipy.integrate import ode

PATH = pathlib.Path(__file__).resolve().parents[1] / "data" / "dop853_reference.json"

#: dfactor of each kind of run (see the module docstring).
DFACTORS = {"exact": 0.9, "defaults": 0.333}

#: (problem, rtol = atol), each run with both dfactors.
CASES = [
    ("arenstorf", 1e-7),
    ("arenstorf", 1e-10),
    ("arenstorf", 1e-13),
    ("van_der_pol", 1e-4),
    ("van_der_pol", 1e-6),
    ("van_der_pol", 1e-9),
    ("van_der_pol_scaled", 1e-8),
    ("van_der_pol_scaled", 1e-10),
]


def run_case(problem: str, tol: float, kind: str) -> dict[str, object]:
    """One run of scipy's ``dop853`` with counted calls."""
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

    dfactor = DFACTORS[kind]
    solver = ode(rhs).set_integrator("dop853", rtol=tol, atol=tol, nsteps=10**6, dfactor=dfactor)
    solver.set_solout(solout)
    solver.set_initial_value(np.array(y0, dtype=float), 0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a failed run (e.g. IDID = -4, stiff) must not pass
        y_end = solver.integrate(t_end)
    if not solver.successful() or solver.t != t_end:
        raise RuntimeError(f"{problem} at tol {tol}: dop853 did not reach t_end")
    iwork = solver._integrator.iwork
    nfcn, nstep, naccpt, nrejct = (int(v) for v in iwork[16:20])
    n_accepted = n_solout - 1
    if (nfcn, naccpt) != (n_rhs, n_accepted):
        raise RuntimeError(f"counters disagree: IWORK {nfcn, naccpt}, counted {n_rhs, n_accepted}")
    return {
        "problem": problem,
        "kind": kind,
        "min_factor": dfactor,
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
        "generator": "tests/python/make_dop853_reference.py (scipy.integrate.ode 'dop853')",
        "cases": [run_case(problem, tol, kind) for kind in DFACTORS for problem, tol in CASES],
    }


def main() -> None:
    PATH.parent.mkdir(parents=True, exist_ok=True)
    PATH.write_text(json.dumps(compute(), indent=2) + "\n")
    print(f"wrote {PATH}")


if __name__ == "__main__":
    main()

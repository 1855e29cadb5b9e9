"""scipy's ``solve_ivp`` (RK45, DOP853, LSODA, Radau) on the numba-compiled port, or on the
plain-Python port when numba is missing (then much slower: the entry's ``rhs`` says which)."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from . import Run, compiled
from .model import numpy_rhs, param_vector

METHODS = ("RK45", "DOP853", "LSODA", "Radau")
#: A run slower than this is not repeated with dense output just to count its steps [s].
_STEP_COUNT_BUDGET = 2.0


def missing() -> str | None:
    """Why scipy cannot be used here, or None."""
    try:
        import scipy.integrate  # noqa: F401
    except ImportError as exc:
        return f"scipy not installed ({exc.msg})"
    return None


class SolveIvp:
    """One ``solve_ivp`` method as a benchmark entry."""

    family = "scipy"

    def __init__(self, method: str, params: Any, y0: np.ndarray, t_eval: np.ndarray) -> None:
        self.method = method
        self.name = f"scipy {method}"
        self.y0, self.t_eval = y0, t_eval
        p = param_vector(params)
        if compiled.missing() is None:
            self.fun = compiled.scipy_rhs(p)
            self.rhs = "numba-compiled port"
        else:
            self.fun = numpy_rhs(params)
            self.rhs = "plain-Python port (numba missing)"

    def prepare(self) -> None:
        # Compiles the numba rhs and warms scipy's code paths.
        self.solve(1e-3, 1e-6)

    def solve(self, rtol: float, atol: float) -> Any:
        from scipy.integrate import solve_ivp

        span = (float(self.t_eval[0]), float(self.t_eval[-1]))
        sol = solve_ivp(
            self.fun, span, self.y0, method=self.method, rtol=rtol, atol=atol, t_eval=self.t_eval
        )
        if not sol.success:
            raise RuntimeError(f"{self.name} failed: {sol.message}")
        return sol

    def measure(self, rtol: float, atol: float) -> Run:
        start = time.perf_counter()
        sol = self.solve(rtol, atol)
        steps = None
        # solve_ivp has no step counter; its default output (no t_eval) is t0 plus every
        # accepted step, so a second run counts them when that is cheap.
        if time.perf_counter() - start < _STEP_COUNT_BUDGET:
            from scipy.integrate import solve_ivp

            span = (float(self.t_eval[0]), float(self.t_eval[-1]))
            steps = (
                len(solve_ivp(self.fun, span, self.y0, method=self.method, rtol=rtol, atol=atol).t)
                - 1
            )
        return Run(np.asarray(sol.y), int(sol.nfev), steps)


def entries(params: Any, y0: np.ndarray, t_eval: np.ndarray) -> list[SolveIvp]:
    """One entry per method of :data:`METHODS`."""
    return [SolveIvp(m, params, y0, t_eval) for m in METHODS]

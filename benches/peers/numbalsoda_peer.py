"""numbalsoda's ``dop853`` and ``lsoda`` (C ports of Hairer's DOP853 and of LSODA) on the port
compiled as a numba ``cfunc``, the parameters passed through numbalsoda's ``data`` pointer."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import Run, compiled
from .model import N_PARAMS, param_vector

#: numbalsoda's ``mxstep``: its default (10 000) is too few for the stiff Fig. 11 runs.
MXSTEP = 100_000_000


def missing() -> str | None:
    """Why numbalsoda cannot be used here, or None."""
    reason = compiled.missing()
    if reason is not None:
        return reason
    try:
        import numbalsoda  # noqa: F401
    except (ImportError, OSError) as exc:
        return (
            f"numbalsoda not installed ({exc}); pip install 'stickslip[bench]' "
            "(it builds from source and needs a Fortran compiler, e.g. gfortran)"
        )
    return None


class Numbalsoda:
    """``numbalsoda.dop853`` or ``numbalsoda.lsoda`` as a benchmark entry."""

    family = "numbalsoda"
    rhs = "numba cfunc of the port"

    def __init__(self, method: str, params: Any, y0: np.ndarray, t_eval: np.ndarray) -> None:
        import numbalsoda

        self.name = f"numbalsoda {method}"
        self.fn = getattr(numbalsoda, method)
        self.y0 = np.ascontiguousarray(y0, dtype=np.float64)
        self.t_eval = np.ascontiguousarray(t_eval, dtype=np.float64)
        # One spare slot: the counting cfunc keeps its count there.
        self.data = np.append(param_vector(params), 0.0)
        self.plain, self.counting = compiled.lsoda_cfuncs()

    def prepare(self) -> None:
        self.solve(1e-3, 1e-6)

    def _integrate(self, cfunc: Any, rtol: float, atol: float) -> np.ndarray:
        usol, ok = self.fn(
            cfunc.address,
            self.y0,
            self.t_eval,
            data=self.data,
            rtol=rtol,
            atol=atol,
            mxstep=MXSTEP,
        )
        if not ok:
            raise RuntimeError(f"{self.name} failed at rtol {rtol:g}")
        return usol  # type: ignore[no-any-return]

    def solve(self, rtol: float, atol: float) -> np.ndarray:
        return self._integrate(self.plain, rtol, atol)

    def measure(self, rtol: float, atol: float) -> Run:
        self.data[N_PARAMS] = 0.0
        usol = self._integrate(self.counting, rtol, atol)
        nfev = int(self.data[N_PARAMS])
        return Run(np.asarray(usol).T.copy(), nfev, None, "counted in the cfunc")


def entries(params: Any, y0: np.ndarray, t_eval: np.ndarray) -> list[Numbalsoda]:
    """Its ``dop853`` and ``lsoda``."""
    return [Numbalsoda(m, params, y0, t_eval) for m in ("dop853", "lsoda")]

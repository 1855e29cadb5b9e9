"""The issue's reference ensemble: numbalsoda's ``dop853`` called from a numba ``prange`` loop,
one trajectory per parameter value, the port's parameters passed through ``data``.

This is what a numba user would write for the 64-member ``kappa`` ensemble of issue 5; timing
it in the same process as ``stickslip.sweep`` replaces the figure quoted in the issue (0.63 ms
per trajectory on the issue's machine) by one measured here.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from . import compiled
from .model import KAPPA1, KAPPA2, N_STATES, param_vector


def missing() -> str | None:
    """Why the peer ensemble cannot run here, or None."""
    reason = compiled.missing()
    if reason is not None:
        return reason
    try:
        import numbalsoda  # noqa: F401
    except ImportError as exc:
        return f"numbalsoda not installed ({exc}); pip install 'stickslip[bench]'"
    return None


def kappa_ensemble(params: Any) -> Callable[[np.ndarray, float, float, float], np.ndarray]:
    """``run(kappas, t_end, rtol, atol) -> final states (len(kappas), 16)``, each trajectory
    from the zero state with both ``kappa_i`` set to one value, in parallel over the values."""
    import numba
    from numbalsoda import dop853

    plain, _ = compiled.lsoda_cfuncs()
    address = plain.address
    base = param_vector(params)

    @numba.njit(parallel=True)
    def run(kappas: np.ndarray, t_end: float, rtol: float, atol: float) -> np.ndarray:
        out = np.empty((kappas.size, N_STATES))
        for j in numba.prange(kappas.size):
            data = base.copy()
            data[KAPPA1] = kappas[j]
            data[KAPPA2] = kappas[j]
            t_eval = np.array([0.0, t_end])
            usol, _ok = dop853(address, np.zeros(N_STATES), t_eval, data, rtol, atol)
            out[j] = usol[1]
        return out

    return run  # type: ignore[no-any-return]

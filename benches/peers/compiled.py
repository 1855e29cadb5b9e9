"""The port compiled with numba: an ``njit`` function, a ``solve_ivp`` right-hand side and the
numbalsoda ``cfunc``s (one plain, one that also counts its calls)."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from .model import N_PARAMS, N_STATES, make_rhs

_cache: dict[str, Any] = {}


def missing() -> str | None:
    """Why numba cannot be used here, or None."""
    try:
        import numba  # noqa: F401
    except ImportError as exc:
        return f"numba not installed ({exc.msg}); pip install 'stickslip[bench]'"
    return None


def njit_rhs() -> Callable[[Any, Any], tuple[float, ...]]:
    """The port compiled by ``numba.njit`` (compiled once per process, on first call)."""
    if "njit" not in _cache:
        import numba

        _cache["njit"] = numba.njit(cache=False, fastmath=False)(
            make_rhs(math.sin, math.cos, math.tanh, math.sqrt)
        )
    return _cache["njit"]  # type: ignore[no-any-return]


def scipy_rhs(p: np.ndarray) -> Callable[[float, np.ndarray], np.ndarray]:
    """``f(t, y) -> ndarray (16,)`` for ``solve_ivp``: one numba call that fills a new array
    (solve_ivp keeps the arrays it is given, so each call must return a fresh one)."""
    if "array" not in _cache:
        import numba

        core = njit_rhs()

        @numba.njit
        def as_array(y: np.ndarray, p: np.ndarray) -> np.ndarray:
            d = core(y, p)
            out = np.empty(N_STATES)
            for i in range(N_STATES):
                out[i] = d[i]
            return out

        _cache["array"] = as_array
    as_array = _cache["array"]
    return lambda t, y: as_array(y, p)


def lsoda_cfuncs() -> tuple[Any, Any]:
    """``(plain, counting)`` numba ``cfunc``s with numbalsoda's signature ``(t, u, du, p)``.

    ``p`` points to the parameter vector; the counting one also increments ``p[N_PARAMS]``, so
    its data array needs one more slot. The plain one is what is timed.
    """
    if "cfuncs" not in _cache:
        import numba
        from numbalsoda import lsoda_sig

        core = njit_rhs()

        @numba.cfunc(lsoda_sig)
        def plain(t, u, du, p):  # type: ignore[no-untyped-def]
            d = core(u, p)
            for i in range(N_STATES):
                du[i] = d[i]

        @numba.cfunc(lsoda_sig)
        def counting(t, u, du, p):  # type: ignore[no-untyped-def]
            d = core(u, p)
            for i in range(N_STATES):
                du[i] = d[i]
            p[N_PARAMS] += 1.0

        _cache["cfuncs"] = (plain, counting)
    return _cache["cfuncs"]  # type: ignore[no-any-return]


def ns_per_eval(states: np.ndarray, p: np.ndarray, repeat: int = 7) -> float:
    """Median nanoseconds per evaluation of the compiled port over ``states`` (n, 16), in a
    compiled loop (throughput: the evaluations are independent, as in criterion's benches)."""
    import time

    import numba

    core = njit_rhs()

    @numba.njit
    def loop(ys: np.ndarray, p: np.ndarray) -> float:
        acc = 0.0
        for k in range(ys.shape[0]):
            d = core(ys[k], p)
            acc += d[10] + d[14]
        return acc

    loop(states, p)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        loop(states, p)
        times.append(time.perf_counter() - t0)
    return float(np.median(times)) / len(states) * 1e9

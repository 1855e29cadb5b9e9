"""The largest Lyapunov exponent over a grid of two parameters, run on the sweep engine's point
tables and thread pools."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _core
from .errors import OptionError
from .lyapunov import _common, _count, _real, _span
from .params import PARAM_NAMES, SHORTHANDS, Params
from .simulate import _state, _tolerance

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes

__all__ = ["LyapunovMap", "lyapunov_map"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class LyapunovMap:
    """The largest Lyapunov exponent over a grid of two parameters.

    Attributes
    ----------
    x_name, y_name : str
        The two parameters.
    x, y : ndarray, shapes (nx,), (ny,)
        Their values.
    exponent : ndarray, shape (ny, nx)
        The largest exponent at ``(x[j], y[i])``, NaN where the run failed.
    status : ndarray of int8, shape (ny, nx)
        Per-point status code (``stickslip.sweep.STATUS_NAMES``; 0 is ok).
    messages : list of str
        Per-point failure message (row-major), empty for successful points.
    method : str
        The estimator used.
    """

    x_name: str
    y_name: str
    x: Array
    y: Array
    exponent: Array
    status: npt.NDArray[np.int8]
    messages: list[str]
    method: str

    def plot(self, ax: Axes | None = None, *, cmap: str = "RdBu_r", **kwargs: Any) -> list[Artist]:
        """The map as a colour image centred on zero (red: positive, chaotic), with a colour
        bar; returns the mesh and the colour bar's axes."""
        import matplotlib.pyplot as plt
        from matplotlib.colors import TwoSlopeNorm

        ax = ax if ax is not None else plt.gca()
        finite = self.exponent[np.isfinite(self.exponent)]
        lim = float(np.max(np.abs(finite))) if finite.size else 1.0
        norm = TwoSlopeNorm(vcenter=0.0, vmin=-lim or -1.0, vmax=lim or 1.0)
        mesh = ax.pcolormesh(
            self.x, self.y, self.exponent, cmap=cmap, norm=norm, shading="nearest", **kwargs
        )
        bar = ax.figure.colorbar(mesh, ax=ax, label=r"largest exponent $\lambda_1$")
        ax.set_xlabel(self.x_name)
        ax.set_ylabel(self.y_name)
        return [mesh, bar.ax]


def _axis(name: str, values: object) -> tuple[int, Array]:
    key = SHORTHANDS[name][0] if name in SHORTHANDS else name
    if key not in PARAM_NAMES:
        raise OptionError(f"unknown parameter '{name}' for the map", "grid")
    arr = np.asarray(values, dtype=float).ravel()
    if arr.size == 0 or not np.all(np.isfinite(arr)):
        raise OptionError(f"values of '{name}' must be finite and not empty", "grid")
    return PARAM_NAMES.index(key), arr


def lyapunov_map(
    params: Params | None,
    x: tuple[str, npt.ArrayLike],
    y: tuple[str, npt.ArrayLike],
    t_span: tuple[float, float] | Sequence[float],
    *,
    transient: float = 0.0,
    y0: npt.ArrayLike | None = None,
    method: str = "variational",
    friction: str = "tanh",
    renorm_interval: float | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    d0: float = 1e-8,
    max_steps: int = 100_000_000,
    workers: int | None = None,
) -> LyapunovMap:
    """The largest Lyapunov exponent on the grid ``x[0] = x[1][j]``, ``y[0] = y[1][i]``.

    The grid is a table of points of the sweep engine (``stickslip.sweep``), run in parallel on
    its thread pools (``workers`` threads, default all cores) with its per-point status codes:
    a failing point is recorded and the others go on. A shorthand name (``"kappa"``) sets both
    oscillators. Each point is :func:`lyapunov` with ``n=1``.
    """
    params = Params() if params is None else params
    t0, t1 = _span(t_span)
    tr, tau = _common(method, friction, transient, renorm_interval)
    (xi, xv), (yi, yv) = _axis(x[0], x[1]), _axis(y[0], y[1])
    index = [xi, yi]
    cols: list[Array] = [np.tile(xv, yv.size), np.repeat(yv, xv.size)]
    for name, column in ((x[0], cols[0]), (y[0], cols[1])):
        if name in SHORTHANDS:
            index.append(PARAM_NAMES.index(SHORTHANDS[name][1]))
            cols.append(column)
    table = np.ascontiguousarray(np.column_stack(cols))
    threads = None if workers is None else _count("workers", workers, 1)
    raw = _core.lyapunov_map(
        params.as_array(),
        _state(y0, "y0"),
        index,
        table,
        (t0, t1),
        rtol=_tolerance("rtol", rtol),
        atol=_tolerance("atol", atol),
        friction=friction,
        method=method,
        n_exponents=1,
        transient=tr,
        renorm_interval=tau,
        d0=_real("d0", d0, positive=True),
        max_steps=_count("max_steps", max_steps, 1),
        threads=threads,
    )
    shape = (yv.size, xv.size)
    return LyapunovMap(
        x_name=x[0],
        y_name=y[0],
        x=xv,
        y=yv,
        exponent=np.asarray(raw["exponents"])[:, 0].reshape(shape),
        status=np.asarray(raw["status"]).reshape(shape),
        messages=list(raw["message"]),
        method=method,
    )

"""Lyapunov exponents of the model: Benettin's method on the variational equations, the
two-trajectory estimate, and maps of the largest exponent over two parameters."""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _core
from .errors import OptionError, TimeSpanError
from .params import PARAM_NAMES, SHORTHANDS, Params
from .simulate import _state, _tolerance

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes

__all__ = ["METHODS", "LyapunovMap", "LyapunovResult", "lyapunov", "lyapunov_map"]

Array = npt.NDArray[np.float64]

#: The two estimators.
METHODS: tuple[str, ...] = ("variational", "divergence")


@dataclass(frozen=True, eq=False)
class LyapunovResult:
    """Lyapunov exponents of one trajectory, with their convergence history.

    Attributes
    ----------
    exponents : ndarray, shape (k,)
        The exponents, largest first [1/s, or 1 per time unit].
    history_t : ndarray, shape (m,)
        Times at which the running estimates were recorded.
    history : ndarray, shape (m, k)
        Running estimates (columns in the order of ``exponents``): they should settle.
    t_start, t_end : float
        The measured span (after the transient).
    y_end : ndarray, shape (16,)
        The final state.
    trace_mean : float or None
        Time average of the trace of the Jacobian along the trajectory (phase-space
        contraction rate), when the full spectrum was computed: ``exponents.sum()`` must equal it.
    method : str
        ``"variational"`` (Benettin's QR method) or ``"divergence"`` (two trajectories).
    friction : str
        The friction law.
    n_renorm : int
        Re-orthonormalisations (renormalisations) done.
    nfev : int
        Right-hand-side evaluations (each carrying the tangent vectors).
    params : Params
        The parameters.
    """

    exponents: Array
    history_t: Array
    history: Array
    t_start: float
    t_end: float
    y_end: Array
    trace_mean: float | None
    method: str
    friction: str
    n_renorm: int
    nfev: int
    params: Params

    @property
    def largest(self) -> float:
        """The largest exponent."""
        return float(self.exponents[0])

    @property
    def kaplan_yorke_dimension(self) -> float:
        """``j + sum_{i<=j} lambda_i / |lambda_{j+1}|`` with ``j`` the largest index whose partial
        sum is non-negative (Kaplan & Yorke 1979); ``0`` if the largest exponent is negative, NaN
        if even all ``k`` exponents computed sum to a positive number."""
        s = np.cumsum(self.exponents)
        if s[0] < 0:
            return 0.0
        j = int(np.flatnonzero(s >= 0)[-1])
        if j + 1 >= self.exponents.size:
            return math.nan
        return float(j + 1 + s[j] / abs(self.exponents[j + 1]))

    def plot(
        self, ax: Axes | None = None, *, which: Sequence[int] | None = None, **kwargs: Any
    ) -> list[Artist]:
        """The running estimates over time (convergence); returns one line per exponent."""
        import matplotlib.pyplot as plt

        ax = ax if ax is not None else plt.gca()
        idx = range(self.exponents.size) if which is None else which
        lines: list[Artist] = []
        for i in idx:
            lines += ax.plot(
                self.history_t, self.history[:, i], label=rf"$\lambda_{{{i + 1}}}$", **kwargs
            )
        ax.axhline(0.0, color="0.5", lw=0.5)
        ax.set_xlabel("t")
        ax.set_ylabel("running estimate [1/time]")
        if len(lines) <= 8:
            ax.legend(loc="best", fontsize="small")
        return lines


def _span(t_span: object) -> tuple[float, float]:
    try:
        t0, t1 = (float(v) for v in t_span)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise TimeSpanError(f"t_span must be two numbers, got {t_span!r}", "t_span") from None
    if not (math.isfinite(t0) and math.isfinite(t1) and t1 > t0):
        raise TimeSpanError(f"t_span must be finite and increasing, got {t_span!r}", "t_span")
    return t0, t1


def _real(name: str, value: object, *, positive: bool) -> float:
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool)
    v = float(value) if ok else math.nan  # type: ignore[arg-type]
    if not math.isfinite(v) or (v <= 0 if positive else v < 0):
        rule = "positive" if positive else "non-negative"
        raise OptionError(f"{name} must be a finite {rule} number, got {value!r}", name)
    return v


def _count(name: str, value: object, low: int, high: int | None = None) -> int:
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, np.integer))
        or value < low
        or (high is not None and value > high)
    ):
        span = f"{low}..{high}" if high is not None else f">= {low}"
        raise OptionError(f"{name} must be an integer in {span}, got {value!r}", name)
    return int(value)


def _common(
    method: str, friction: str, transient: float, renorm_interval: float | None
) -> tuple[float, float]:
    if method not in METHODS:
        raise OptionError(f"method must be one of {METHODS}, got {method!r}", "method")
    if friction not in _core.FRICTION_LAWS:
        raise OptionError(
            f"friction must be one of {tuple(_core.FRICTION_LAWS)}, got {friction!r}", "friction"
        )
    tr = _real("transient", transient, positive=False)
    default = 1.0 if method == "variational" else 0.5
    tau = (
        default
        if renorm_interval is None
        else _real("renorm_interval", renorm_interval, positive=True)
    )
    return tr, tau


def lyapunov(
    params: Params | None,
    t_span: tuple[float, float] | Sequence[float],
    *,
    n: int = 16,
    transient: float = 0.0,
    y0: npt.ArrayLike | None = None,
    renorm_interval: float | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    method: str = "variational",
    friction: str = "tanh",
    d0: float = 1e-8,
    max_spread: float = 12.0,
    history_points: int = 400,
    max_steps: int = 100_000_000,
) -> LyapunovResult:
    """The ``n`` largest Lyapunov exponents of the trajectory from ``y0``.

    ``method="variational"`` integrates the trajectory with ``n`` tangent vectors (the exact
    dual-number Jacobian of Eq. (1)) by the same Dormand-Prince 5(4) integrator, and
    re-orthonormalises them by Gram-Schmidt QR at intervals, accumulating ``ln R_jj``
    (Benettin et al. 1980). The interval is ``renorm_interval`` (default 1) but is shortened
    automatically while the tangent vectors separate faster than ``exp(max_spread)`` per
    interval, as they do in stick phases (friction slope ``mu N / eps``). With the full spectrum
    (``n=16``) the time average of the Jacobian's trace is integrated too (``trace_mean``); the
    exponents must sum to it.

    ``method="divergence"`` (``n=1`` only) follows a second trajectory at distance ``d0``,
    renormalised every ``renorm_interval`` (default 0.5), and needs no Jacobian.

    With ``friction="switch"`` (the event-driven model) the tangent vectors are corrected by
    saltation matrices at every stick-slip transition and contact change.

    Parameters
    ----------
    params : Params or None
        Model parameters (the paper's Section 2 set by default).
    t_span : (float, float)
        Start and end of the run; the measurement covers ``[t0 + transient, t1]``.
    n : int
        Number of exponents, 1..16.
    transient : float
        Time integrated first, without measuring.
    y0 : array_like, shape (16,), optional
        Initial state (default the zero state).
    rtol, atol : float
        Integrator tolerances (of trajectory and tangent vectors alike).

    Returns
    -------
    LyapunovResult
    """
    params = Params() if params is None else params
    t0, t1 = _span(t_span)
    tr, tau = _common(method, friction, transient, renorm_interval)
    k = _count("n", n, 1, 16)
    if method == "divergence" and k != 1:
        raise OptionError("method='divergence' estimates the largest exponent only: use n=1", "n")
    raw = _core.lyapunov(
        params.as_array(),
        (t0, t1),
        _state(y0, "y0"),
        rtol=_tolerance("rtol", rtol),
        atol=_tolerance("atol", atol),
        friction=friction,
        method=method,
        n_exponents=k,
        transient=tr,
        renorm_interval=tau,
        max_spread=_real("max_spread", max_spread, positive=True),
        history_points=_count("history_points", history_points, 0),
        trace=k == 16 and method == "variational",
        d0=_real("d0", d0, positive=True),
        max_steps=_count("max_steps", max_steps, 1),
    )
    exponents = np.asarray(raw["exponents"], dtype=float)
    # QR order converges to decreasing order; a finite run can leave near-equal ones swapped.
    order = np.argsort(-exponents, kind="stable")
    return LyapunovResult(
        exponents=exponents[order],
        history_t=np.asarray(raw["history_t"]),
        history=np.asarray(raw["history"])[:, order],
        t_start=float(raw["t_start"]),
        t_end=float(raw["t_end"]),
        y_end=np.asarray(raw["y_end"]),
        trace_mean=raw["trace_mean"],
        method=method,
        friction=friction,
        n_renorm=int(raw["n_renorm"]),
        nfev=int(raw["stats"]["n_rhs"]),
        params=params,
    )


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

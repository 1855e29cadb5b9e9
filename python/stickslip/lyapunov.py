"""Lyapunov exponents of the model: Benettin's method on the variational equations and the
two-trajectory estimate (maps over two parameters: :mod:`stickslip.lyapunov_map`)."""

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
from .params import Params
from .simulate import _state, _tolerance

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes

__all__ = ["METHODS", "LyapunovResult", "lyapunov"]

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


def _integrator(name: object) -> str:
    if name not in _core.METHODS:
        raise OptionError(
            f"integrator must be one of {tuple(_core.METHODS)}, got {name!r}", "integrator"
        )
    return str(name)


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
    integrator: str = "dopri5",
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
    integrator : str
        Integration method of the trajectory with its tangent vectors (or of the pair of
        trajectories): one of ``stickslip.simulate``'s methods. ``"rodas"`` (or ``"auto"``)
        takes long steps through the stiff stick phases of the ``tanh`` model; it pays an LU
        decomposition of the whole variational system, ``16 (n + 1)`` unknowns, per step, so it
        is the faster choice for few exponents (see ``docs/analysis.md`` for measurements).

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
        integrator=_integrator(integrator),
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

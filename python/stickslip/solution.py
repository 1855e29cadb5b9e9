"""The result of :func:`stickslip.simulate`, with ``scipy.integrate.solve_ivp``'s field names."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core
from .events import QUANTITY_NAMES, Event
from .params import Params

__all__ = ["STATE_NAMES", "Solution", "Stats"]

#: The 16 state names: positions ``x1 theta1 phi1 dx1 x2 theta2 phi2 dx2``, then their rates.
STATE_NAMES: tuple[str, ...] = tuple(_core.STATE_NAMES)
_STATE_INDEX = {name: i for i, name in enumerate(STATE_NAMES)}

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Stats:
    """Work counters of a run, as Hairer's ``dopri5.f`` reports them."""

    n_rhs: int
    """Right-hand-side evaluations (``NFCN``)."""
    n_steps: int
    """Steps attempted, accepted or rejected (``NSTEP``)."""
    n_accepted: int
    """Accepted steps (``NACCPT``)."""
    n_rejected: int
    """Rejected steps (``NREJCT``)."""
    n_stiff: int
    """Times Hairer's stiffness test declared the problem stiff."""
    stiff_at: float | None
    """Time of the first stiffness detection, if any."""
    n_switches: int
    """Restarts at a friction switch (a normal force ``N_i`` crossing zero, Eq. (2))."""


class Solution:
    """Trajectory and diagnostics of one run.

    Attributes
    ----------
    t : ndarray, shape (n_points,)
        Output times.
    y : ndarray, shape (16, n_points)
        States at ``t``, rows in :data:`STATE_NAMES` order.
    t_events, y_events : list of ndarray
        Per event: the crossing times, shape ``(k,)``, and states, shape ``(k, 16)``.
    sol : callable or None
        ``sol(t)`` evaluates the continuous solution (shape ``(16,)`` or ``(16, len(t))``)
        when ``dense_output=True`` was asked for.
    nfev, njev, nlu : int
        Right-hand-side evaluations; Jacobian evaluations and LU decompositions (always 0).
    status : int
        ``0`` end reached, ``1`` terminal event, ``-1`` failure.
    message : str
        Human-readable outcome.
    success : bool
        ``status >= 0``.
    stats : Stats
        Work counters.
    params : Params
        The parameters of the run.
    events : tuple of Event
        The events that were watched.
    """

    def __init__(self, raw: dict[str, Any], params: Params, events: tuple[Event, ...]) -> None:
        self.t: Array = raw["t"]
        # (n_points, 16) row-major from the core; the transpose is a view, not a copy.
        self.y: Array = raw["y"].T
        self.t_events: list[Array] = list(raw["t_events"])
        self.y_events: list[Array] = list(raw["y_events"])
        self.status: int = int(raw["status"])
        self.message: str = str(raw["message"])
        self.stats = Stats(**raw["stats"])
        self.nfev: int = self.stats.n_rhs
        self.njev: int = 0
        self.nlu: int = 0
        self.params = params
        self.events = events
        self.terminal_event: int | None = raw["terminal_event"]
        self.failure: tuple[str, float] | None = raw["failure"]
        dense = raw["dense"]
        self._dense: _core.DenseSolution | None = dense
        self.sol: _DenseCall | None = _DenseCall(dense) if dense is not None else None

    @property
    def success(self) -> bool:
        """Whether the run ended without a numerical failure."""
        return self.status >= 0

    def __getitem__(self, name: str) -> Array:
        """A state component (``sol["phi1"]``) or an observable (``sol["N1"]``) at ``t``."""
        if name in _STATE_INDEX:
            row: Array = self.y[_STATE_INDEX[name]]
            return row
        return self.observable(name)

    def observable(self, name: str) -> Array:
        """A derived quantity (``"N1"``, ``"Ffr1"``, ``"v_rel1"``, ``"r1"``, ``"E_mech"``, ...)
        evaluated by the Rust core at every output time; shape ``(n_points,)``."""
        if name not in QUANTITY_NAMES:
            import difflib

            close = difflib.get_close_matches(name, QUANTITY_NAMES, n=3)
            hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
            raise KeyError(f"unknown quantity '{name}'{hint}")
        states = np.ascontiguousarray(self.y.T)
        values: Array = _core.quantity(self.params.as_array(), name, states)
        return values

    def __repr__(self) -> str:
        return (
            f"Solution(status={self.status}, n_points={self.t.size}, "
            f"t=[{self.t[0] if self.t.size else 'nan'}, {self.t[-1] if self.t.size else 'nan'}], "
            f"nfev={self.nfev}, message={self.message!r})"
        )


class _DenseCall:
    """``sol.sol``: the continuous solution as a callable, like scipy's ``OdeSolution``."""

    def __init__(self, dense: _core.DenseSolution) -> None:
        self._dense = dense

    @property
    def t_min(self) -> float:
        """Smallest time covered."""
        return min(self._span())

    @property
    def t_max(self) -> float:
        """Largest time covered."""
        return max(self._span())

    def _span(self) -> tuple[float, float]:
        span = self._dense.span
        if span is None:
            raise ValueError("the dense output is empty")
        return span

    def __call__(self, t: float | npt.ArrayLike) -> Array:
        arr = np.asarray(t, dtype=float)
        if arr.ndim == 0:
            return self._dense.eval_one(float(arr))
        return self._dense.eval(np.ascontiguousarray(arr.ravel()))

    def __reduce__(self) -> tuple[Any, ...]:
        return (_DenseCall, (self._dense,))

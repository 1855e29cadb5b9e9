"""``simulate``: one run of the model with the Rust Dormand-Prince 5(4) integrator."""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from . import _core
from .errors import (
    EventError,
    InitialStateError,
    IntegrationError,
    NonFiniteError,
    OptionError,
    SingularConfigurationError,
    StepSizeError,
    StiffnessError,
    TimeSpanError,
    TooManyStepsError,
)
from .events import Event
from .params import Params
from .solution import STATE_NAMES, Solution

__all__ = ["rhs", "simulate", "zero_state"]

_FAILURES: dict[str, type[IntegrationError]] = {
    "max_steps": TooManyStepsError,
    "step_size": StepSizeError,
    "stiff": StiffnessError,
    "non_finite": NonFiniteError,
    "singular": SingularConfigurationError,
}


#: Largest value of the core's unsigned 64-bit counters (``max_steps``, ...).
_U64_MAX = 2**64 - 1


#: Smallest relative tolerance accepted: 10 units of double rounding.
_RTOL_FLOOR = 10 * float(np.finfo(float).eps)


def checked_state(y: npt.ArrayLike, what: str) -> npt.NDArray[np.float64]:
    """``y`` as a C-contiguous float array of shape (16,), finite; else InitialStateError."""
    try:
        arr = np.ascontiguousarray(y, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InitialStateError(f"{what} must be an array of 16 numbers: {exc}", what) from None
    if arr.shape != (len(STATE_NAMES),):
        raise InitialStateError(f"{what} must have shape (16,), got {arr.shape}", what)
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        i = int(bad[0])
        raise InitialStateError(
            f"{what}[{i}] ({STATE_NAMES[i]}) must be finite, got {arr[i]}", what
        )
    return arr


def zero_state() -> npt.NDArray[np.float64]:
    """The paper's initial condition: every state component zero, shape ``(16,)``."""
    return np.zeros(len(STATE_NAMES))


def _state(y: npt.ArrayLike | None, what: str) -> npt.NDArray[np.float64]:
    """``y`` as a checked float array of shape (16,); ``None`` is the zero state."""
    if y is None:
        return zero_state()
    return checked_state(y, what)


def _positive(name: str, value: float | None, *, allow_inf: bool = False) -> None:
    if value is None:
        return
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool) and value > 0
    if ok and (allow_inf or math.isfinite(value)):
        return
    raise OptionError(f"{name} must be a positive number, got {value!r}", name)


def _tolerance(name: str, value: float | npt.ArrayLike) -> list[float]:
    try:
        arr = np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError) as exc:
        raise OptionError(f"{name} must be a number or 16 numbers: {exc}", name) from None
    if arr.ndim != 1 or arr.size not in (1, len(STATE_NAMES)):
        raise OptionError(
            f"{name} must be a scalar or have 16 entries, got shape {arr.shape}", name
        )
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise OptionError(f"{name} must be positive and finite, got {value!r}", name)
    if name == "rtol" and np.any(arr < _RTOL_FLOOR):
        # Below a few rounding units the error test compares noise with noise and the run ends
        # in a step-size underflow; say so up front.
        raise OptionError(
            f"rtol must be at least {_RTOL_FLOOR:.1e} (10 rounding units), got {value!r}", name
        )
    return [float(v) for v in arr]


def _times(t_eval: npt.ArrayLike, t0: float, t1: float) -> npt.NDArray[np.float64]:
    """``t_eval`` as a contiguous 1-D array, checked with ``field="t_eval"`` in the errors."""
    try:
        te = np.ascontiguousarray(t_eval, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TimeSpanError(f"t_eval must be an array of times: {exc}", "t_eval") from None
    if te.ndim != 1:
        raise TimeSpanError(f"t_eval must be 1-dimensional, got shape {te.shape}", "t_eval")
    lo, hi = min(t0, t1), max(t0, t1)
    outside = np.flatnonzero(~((te >= lo) & (te <= hi)))  # NaN is outside too
    if outside.size:
        i = int(outside[0])
        raise TimeSpanError(f"t_eval[{i}] = {te[i]} lies outside t_span [{t0}, {t1}]", "t_eval")
    steps = np.diff(te) * math.copysign(1.0, t1 - t0)
    back = np.flatnonzero(steps <= 0)
    if back.size:
        raise TimeSpanError(
            "t_eval must be strictly monotone in the direction of integration "
            f"(t_eval[{int(back[0]) + 1}] = {te[int(back[0]) + 1]} follows "
            f"{te[int(back[0])]})",
            "t_eval",
        )
    return te


def simulate(
    params: Params | None,
    t_span: tuple[float, float] | Sequence[float],
    y0: npt.ArrayLike | None = None,
    *,
    rtol: float | npt.ArrayLike = 1e-6,
    atol: float | npt.ArrayLike = 1e-9,
    t_eval: npt.ArrayLike | None = None,
    dense_output: bool = False,
    max_step: float = math.inf,
    first_step: float | None = None,
    max_steps: int = 100_000,
    events: Sequence[Event] = (),
    stiffness_interval: int = 1000,
    stop_on_stiffness: bool = False,
    event_scan: int = 4,
    raise_on_failure: bool = True,
) -> Solution:
    """Integrates the paper's Eq. (1)-(5) with adaptive Dormand-Prince 5(4) (Hairer's DOPRI5).

    Parameters
    ----------
    params : Params or None
        Model parameters; ``None`` is the paper's Section 2 set.
    t_span : (float, float)
        Start and end time [s]; an end before the start integrates backwards.
    y0 : array_like, shape (16,), optional
        Initial state in :data:`STATE_NAMES` order; ``None`` is the paper's zero state.
    rtol, atol : float or array_like of shape (16,)
        Relative and absolute tolerances of Hairer's componentwise error norm.
    t_eval : array_like, optional
        Output times, inside ``t_span`` and strictly monotone; default: every accepted step.
    dense_output : bool
        Keep the continuous solution, then available as ``solution.sol(t)``.
    max_step : float
        Largest step magnitude [s]; default unbounded (the span).
    first_step : float, optional
        First step magnitude; default chosen by Hairer's ``HINIT``.
    max_steps : int
        Largest number of steps (accepted and rejected); default 100 000 as in ``dopri5.f``.
    events : sequence of Event
        Crossings to locate; a terminal one ends the run.
    stiffness_interval : int
        Run Hairer's stiffness test every this many accepted steps (0 disables).
    stop_on_stiffness : bool
        Raise :class:`~stickslip.errors.StiffnessError` when the test fires.
    event_scan : int
        Sub-intervals per step on which events are sampled (more finds closer crossings).
    raise_on_failure : bool
        If True (default), a numerical failure raises an
        :class:`~stickslip.errors.IntegrationError` carrying the time and the partial solution;
        if False, the partial solution is returned with ``status = -1``.

    Returns
    -------
    Solution
        ``scipy.integrate.solve_ivp``-style result.

    Raises
    ------
    ParameterError, InitialStateError, TimeSpanError, OptionError, EventError
        Invalid input (all ``ValueError``); the message names the field.
    IntegrationError
        Numerical failure (a ``RuntimeError``; subclasses name the cause).
    KeyboardInterrupt
        Ctrl-C during the run (polled every 50 ms, with the interpreter lock released).
    """
    params = Params() if params is None else params
    if not isinstance(params, Params):
        raise OptionError(f"params must be a Params, got {type(params).__name__}", "params")
    try:
        t0, t1 = (float(v) for v in t_span)
    except (TypeError, ValueError):
        raise TimeSpanError(f"t_span must be two numbers, got {t_span!r}", "t_span") from None
    if not (math.isfinite(t0) and math.isfinite(t1)):
        raise TimeSpanError(f"t_span must be finite, got {(t0, t1)}", "t_span")
    if t0 == t1:
        raise TimeSpanError(f"t_span is empty: start and end are both {t0}", "t_span")
    y0_arr = _state(y0, "y0")
    rtol_l = _tolerance("rtol", rtol)
    atol_l = _tolerance("atol", atol)
    _positive("max_step", max_step, allow_inf=True)
    _positive("first_step", first_step)
    for name, value, least in (
        ("max_steps", max_steps, 1),
        ("stiffness_interval", stiffness_interval, 0),
        ("event_scan", event_scan, 1),
    ):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise OptionError(f"{name} must be an integer, got {value!r}", name)
        if value < least:
            raise OptionError(f"{name} must be at least {least}, got {value!r}", name)
        if value > _U64_MAX:
            raise OptionError(f"{name} must be at most 2**64 - 1, got {value!r}", name)
    te = None if t_eval is None else _times(t_eval, t0, t1)
    evs = tuple(events)
    for i, ev in enumerate(evs):
        if not isinstance(ev, Event):
            raise EventError(
                f"events[{i}] must be a stickslip.Event, got {type(ev).__name__}", "events"
            )
    raw = _core.solve(
        params.as_array(),
        (t0, t1),
        y0_arr,
        rtol=rtol_l,
        atol=atol_l,
        t_eval=te,
        dense_output=bool(dense_output),
        max_step=float(max_step),
        first_step=None if first_step is None else float(first_step),
        max_steps=int(max_steps),
        events=[ev._spec() for ev in evs],
        stiffness_interval=int(stiffness_interval),
        stop_on_stiffness=bool(stop_on_stiffness),
        event_scan=int(event_scan),
    )
    solution = Solution(raw, params, evs)
    if raw["failure"] is not None and raise_on_failure:
        kind, t_fail = raw["failure"]
        raise _FAILURES.get(kind, IntegrationError)(solution.message, t_fail, solution)
    return solution


def rhs(params: Params | None, y: npt.ArrayLike, t: float = 0.0) -> npt.NDArray[np.float64]:
    """The right-hand side ``dy/dt`` of Eq. (1) at state ``y`` (shape ``(16,)``).

    The model is autonomous, so ``t`` is accepted for ``solve_ivp`` compatibility only.
    """
    params = Params() if params is None else params
    return _core.rhs(params.as_array(), _state(y, "y"))

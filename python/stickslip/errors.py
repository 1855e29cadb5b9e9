"""Exception types: input errors are ``ValueError``s, numerical failures ``RuntimeError``s."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .solution import Solution

__all__ = [
    "ConvergenceError",
    "EventError",
    "FixedPointError",
    "InitialStateError",
    "InputError",
    "IntegrationError",
    "InternalError",
    "NonFiniteError",
    "OptionError",
    "ParameterError",
    "SingularConfigurationError",
    "StepSizeError",
    "StickslipError",
    "StiffnessError",
    "StiffnessWarning",
    "SweepStoreError",
    "TimeSpanError",
    "TooManyStepsError",
]


class StickslipError(Exception):
    """Base class of every error raised by stickslip."""


class InputError(StickslipError, ValueError):
    """Invalid input; the message names the offending field."""

    def __init__(self, message: str, field: str | None = None) -> None:
        super().__init__(message)
        #: Name of the offending field (parameter, option or argument), when there is one.
        self.field = field


class ParameterError(InputError):
    """A model parameter is unknown, of the wrong type or out of its range."""


class InitialStateError(InputError):
    """``y0`` has the wrong shape, is not finite, or is not an admissible state."""


class TimeSpanError(InputError):
    """``t_span`` is empty or not finite, or ``t_eval`` lies outside it or is not monotone."""


class OptionError(InputError):
    """An integrator option (tolerance, step bound, ...) is out of range."""


class EventError(InputError):
    """An event names an unknown quantity or has an invalid level or direction."""


class IntegrationError(StickslipError, RuntimeError):
    """The integration failed numerically at time ``t``.

    Attributes
    ----------
    t : float
        Time reached when the failure happened (the last accepted time).
    solution : Solution
        Everything computed up to ``t`` (``solution.success`` is False).
    """

    def __init__(self, message: str, t: float, solution: Solution | None = None) -> None:
        super().__init__(message)
        self.t = t
        self.solution = solution

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (str(self), self.t, self.solution))


class StepSizeError(IntegrationError):
    """The step size became negligible against ``t`` (Hairer's ``IDID = -3``)."""


class TooManyStepsError(IntegrationError):
    """More than ``max_steps`` steps were needed (Hairer's ``IDID = -2``)."""


class StiffnessError(IntegrationError):
    """Hairer's stiffness test fired and the run was asked to stop on stiffness."""


class StiffnessWarning(UserWarning):
    """A run of an explicit method was held back by stiffness: in the time spans named by the
    message (and listed in ``solution.stats.stiff_spans``) its step was limited by stability, not
    accuracy (Hairer's stiffness test). ``method="rodas"`` or ``"auto"`` avoids that cost.
    Silence it with ``simulate(..., warn_stiff=False)`` or the :mod:`warnings` filters."""


class NonFiniteError(IntegrationError):
    """The right-hand side produced NaN or infinity."""


class SingularConfigurationError(IntegrationError):
    """The state reached a singular configuration (a pendulum spring of zero length, a bob on its
    repelling body)."""


class FixedPointError(StickslipError, RuntimeError):
    """Newton did not converge to an equilibrium, or its eigenvalues could not be computed."""


class ConvergenceError(StickslipError, RuntimeError):
    """An iterative analysis failed: Newton's method for a periodic orbit did not converge, or
    the trajectory never returned to the section."""


class InternalError(StickslipError, RuntimeError):
    """A bug inside stickslip (a Rust panic caught at the boundary). Please report it."""


class SweepStoreError(InputError):
    """A sweep's output folder holds another sweep, or a corrupt or foreign chunk; nothing was
    mixed in. The message names the file."""

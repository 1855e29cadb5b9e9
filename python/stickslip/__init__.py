"""stickslip: two coupled stick-slip oscillators with spring pendulums, on a Rust core."""

from ._core import __version__
from .errors import (
    EventError,
    FixedPointError,
    InitialStateError,
    InputError,
    IntegrationError,
    NonFiniteError,
    OptionError,
    ParameterError,
    SingularConfigurationError,
    StepSizeError,
    StickslipError,
    StiffnessError,
    TimeSpanError,
    TooManyStepsError,
)
from .events import QUANTITY_NAMES, Event
from .fixed_points import FixedPoint, fixed_point_near, fixed_points, format_table, jacobian
from .params import PARAM_NAMES, SHORTHANDS, Params, param_info
from .simulate import rhs, simulate, zero_state
from .solution import STATE_NAMES, Solution, Stats

OBSERVABLE_NAMES: tuple[str, ...] = tuple(QUANTITY_NAMES[len(STATE_NAMES) :])

__all__ = [
    "OBSERVABLE_NAMES",
    "PARAM_NAMES",
    "QUANTITY_NAMES",
    "SHORTHANDS",
    "STATE_NAMES",
    "Event",
    "EventError",
    "FixedPoint",
    "FixedPointError",
    "InitialStateError",
    "InputError",
    "IntegrationError",
    "NonFiniteError",
    "OptionError",
    "ParameterError",
    "Params",
    "SingularConfigurationError",
    "Solution",
    "Stats",
    "StepSizeError",
    "StickslipError",
    "StiffnessError",
    "TimeSpanError",
    "TooManyStepsError",
    "__version__",
    "fixed_point_near",
    "fixed_points",
    "format_table",
    "jacobian",
    "param_info",
    "rhs",
    "simulate",
    "zero_state",
]

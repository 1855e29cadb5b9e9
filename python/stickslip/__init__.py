"""stickslip: two coupled stick-slip oscillators with spring pendulums, on a Rust core."""

from ._core import __version__
from .diagrams import basins, orbit_diagram, resonance_curve
from .energy_exchange import energy_exchange
from .energy_report import energy_report
from .errors import (
    ConvergenceError,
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
    StiffnessWarning,
    SweepStoreError,
    TimeSpanError,
    TooManyStepsError,
)
from .events import QUANTITY_NAMES, Event
from .fixed_points import FixedPoint, fixed_point_near, fixed_points, format_table, jacobian
from .lyapunov import lyapunov
from .lyapunov_map import lyapunov_map
from .nondimensional import nondimensionalize, simulate_dimensionless
from .params import PARAM_NAMES, SHORTHANDS, Params, param_info
from .parts import PART_NAMES, Parts, state_names
from .poincare import periodic_orbit, poincare
from .simulate import rhs, simulate, zero_state
from .solution import STATE_NAMES, Solution, Stats
from .spectra import linear_modes, spectrum
from .sweep import load_sweep, sweep
from .sync import synchronization

OBSERVABLE_NAMES: tuple[str, ...] = tuple(QUANTITY_NAMES[len(STATE_NAMES) :])

__all__ = [
    "OBSERVABLE_NAMES",
    "PARAM_NAMES",
    "PART_NAMES",
    "QUANTITY_NAMES",
    "SHORTHANDS",
    "STATE_NAMES",
    "ConvergenceError",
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
    "Parts",
    "SingularConfigurationError",
    "Solution",
    "Stats",
    "StepSizeError",
    "StickslipError",
    "StiffnessError",
    "StiffnessWarning",
    "SweepStoreError",
    "TimeSpanError",
    "TooManyStepsError",
    "__version__",
    "basins",
    "energy_exchange",
    "energy_report",
    "fixed_point_near",
    "fixed_points",
    "format_table",
    "jacobian",
    "linear_modes",
    "load_sweep",
    "lyapunov",
    "lyapunov_map",
    "nondimensionalize",
    "orbit_diagram",
    "param_info",
    "periodic_orbit",
    "poincare",
    "resonance_curve",
    "rhs",
    "simulate",
    "simulate_dimensionless",
    "spectrum",
    "state_names",
    "sweep",
    "synchronization",
    "zero_state",
]

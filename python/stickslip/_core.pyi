"""Type stubs of the compiled core ``stickslip._core`` (kept honest by ``mypy.stubtest``)."""

from typing import Any, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "OBSERVABLE_NAMES",
    "OBSERVABLE_UNITS",
    "PARAM_DOCS",
    "PARAM_NAMES",
    "STATE_NAMES",
    "DenseSolution",
    "__version__",
    "fixed_point_near",
    "fixed_points",
    "jacobian",
    "quantity",
    "rhs",
    "solve",
    "validate_params",
]

__version__: str
PARAM_NAMES: list[str]
PARAM_DOCS: list[tuple[str, str, str, str, float, str]]
STATE_NAMES: list[str]
OBSERVABLE_NAMES: list[str]
OBSERVABLE_UNITS: list[str]

@final
class DenseSolution:
    @staticmethod
    def from_parts(
        n: int, t_start: list[float], t_end: list[float], h: list[float], r: list[float]
    ) -> DenseSolution: ...
    def parts(self) -> tuple[int, list[float], list[float], list[float], list[float]]: ...
    def __reduce__(self) -> tuple[Any, Any]: ...
    @property
    def span(self) -> tuple[float, float] | None: ...
    def __len__(self) -> int: ...
    def eval(self, t: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def eval_one(self, t: float) -> npt.NDArray[np.float64]: ...

def validate_params(params: npt.NDArray[np.float64]) -> None: ...
def rhs(params: npt.NDArray[np.float64], y: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
def quantity(
    params: npt.NDArray[np.float64], name: str, ys: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]: ...
def solve(
    params: npt.NDArray[np.float64],
    t_span: tuple[float, float],
    y0: npt.NDArray[np.float64],
    *,
    rtol: list[float],
    atol: list[float],
    t_eval: npt.NDArray[np.float64] | None = None,
    dense_output: bool = False,
    max_step: float = ...,
    first_step: float | None = None,
    max_steps: int = 100000,
    events: list[tuple[str, float, int, bool]] = ...,
    stiffness_interval: int = 1000,
    stop_on_stiffness: bool = False,
    event_scan: int = 4,
) -> dict[str, Any]: ...
def jacobian(
    params: npt.NDArray[np.float64], y: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]: ...
def fixed_points(
    params: npt.NDArray[np.float64],
    *,
    n_angle: int = 512,
    n_radius: int = 160,
    x_max: float | None = None,
    tol: float = 1e-12,
    max_iter: int = 100,
) -> list[dict[str, Any]]: ...
def fixed_point_near(
    params: npt.NDArray[np.float64],
    y0: npt.NDArray[np.float64],
    *,
    tol: float = 1e-12,
    max_iter: int = 100,
) -> dict[str, Any]: ...

"""diffrax (Dopri5, Tsit5, the stiff Kvaerno5) on the port traced by jax, float64, jit-compiled;
the timed call is the compiled solve after a warm-up, ended by ``block_until_ready``."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import Run
from .model import make_rhs, param_vector

SOLVERS = ("Dopri5", "Tsit5", "Kvaerno5")
#: Stages evaluated per attempted step by the FSAL explicit pairs (7 stages, the first reused).
_EXPLICIT_STAGES = {"Dopri5": 6, "Tsit5": 6}
#: Step limit: the stiff Fig. 11 runs of the explicit pairs need ~10^5-10^6 steps.
MAX_STEPS = 20_000_000


def missing() -> str | None:
    """Why diffrax cannot be used here, or None."""
    try:
        import diffrax  # noqa: F401
        import jax  # noqa: F401
    except ImportError as exc:
        return f"jax/diffrax not installed ({exc.msg}); pip install 'stickslip[bench]'"
    return None


class Diffrax:
    """One diffrax solver with a ``PIDController`` as a benchmark entry."""

    family = "diffrax"
    rhs = "jax trace of the port (jit)"

    def __init__(self, solver: str, params: Any, y0: np.ndarray, t_eval: np.ndarray) -> None:
        import jax

        # diffrax and the comparison need float64; the flag must be set before any array.
        jax.config.update("jax_enable_x64", True)
        import diffrax
        import jax.numpy as jnp

        self.name = f"diffrax {solver}"
        self.solver_name = solver
        port = make_rhs(jnp.sin, jnp.cos, jnp.tanh, jnp.sqrt)
        p = jnp.asarray(param_vector(params))

        def field(t: Any, y: Any, args: Any) -> Any:
            return jnp.stack(port(y, args))

        term = diffrax.ODETerm(field)
        solver_obj = getattr(diffrax, solver)()
        ts = jnp.asarray(t_eval)
        y0j = jnp.asarray(y0)

        def solve(rtol: Any, atol: Any) -> Any:
            return diffrax.diffeqsolve(
                term,
                solver_obj,
                t0=ts[0],
                t1=ts[-1],
                dt0=None,
                y0=y0j,
                args=p,
                saveat=diffrax.SaveAt(ts=ts),
                stepsize_controller=diffrax.PIDController(rtol=rtol, atol=atol),
                max_steps=MAX_STEPS,
            )

        # rtol and atol are traced arguments: one compilation serves every tolerance.
        self._solve = jax.jit(solve)

    def prepare(self) -> None:
        self.solve(1e-3, 1e-6)

    def solve(self, rtol: float, atol: float) -> Any:
        sol = self._solve(rtol, atol)
        sol.ys.block_until_ready()
        return sol

    def measure(self, rtol: float, atol: float) -> Run:
        sol = self.solve(rtol, atol)
        ys = np.asarray(sol.ys).T.copy()
        if not np.all(np.isfinite(ys)):
            raise RuntimeError(f"{self.name} failed at rtol {rtol:g} (result {sol.result})")
        stats = {k: int(v) for k, v in sol.stats.items()}
        steps = stats.get("num_accepted_steps")
        stages = _EXPLICIT_STAGES.get(self.solver_name)
        if stages is None:
            return Run(ys, None, steps)
        # diffrax counts steps, not evaluations: FSAL pairs evaluate 6 new stages per attempted
        # step, plus the first evaluation and the two of the initial step-size selection.
        nfev = stages * stats["num_steps"] + 3
        return Run(ys, nfev, steps, "6 x attempted steps + 3 (diffrax has no counter)")


def entries(params: Any, y0: np.ndarray, t_eval: np.ndarray) -> list[Diffrax]:
    """One entry per solver of :data:`SOLVERS`."""
    return [Diffrax(s, params, y0, t_eval) for s in SOLVERS]

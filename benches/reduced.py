"""Benchmark: reduced models (``parts=``) against the full 16-state model, side by side.

For each case a reduced model and the full model are run in one process on the same parameters,
initial state (the reduced one embedded, absent parts at rest), time span, friction law, method
and tolerances. Reported per run: the median wall time of ``--reps`` repetitions (after one
untimed run), right-hand-side evaluations (``nfev``) and accepted steps, and the wall time per
evaluation (which includes the integrator's own work per stage, also proportional to the state
size). Two ratios:

* ``speed-up`` = full wall time / reduced wall time: what a user gains by modelling only what
  the scene needs (the full run integrates parts that move, so its step count differs too);
* ``per-eval`` = (full time per evaluation) / (reduced time per evaluation): the cost of the
  absent parts in every evaluation of a run, independent of the step counts (the driver's work
  per stage, error norms, dense output and switching functions, is part of it);
* ``rhs`` = the right-hand side alone, timed in a loop in Rust (``_core.time_rhs``, the best of
  5 loops of ``--evals`` calls) at the reduced run's state at mid-span, embedded for the full
  model: nanoseconds per call of the full model's ``rhs`` and of the reduced one, and their
  ratio.

Run from the repository root: ``python benches/reduced.py [--quick] [--reps N] [--out DIR]``;
prints a Markdown table and, with ``--out``, writes it to ``DIR/reduced.md``.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import stickslip as ss
from stickslip import _core


@dataclass(frozen=True)
class Case:
    name: str
    parts: ss.Parts
    params: ss.Params
    y0: tuple[float, ...]
    t_end: float
    friction: str = "tanh"
    method: str = "dopri5"
    rtol: float = 1e-8
    atol: float = 1e-10


def cases() -> list[Case]:
    fig5 = ss.Params()
    classic = ss.Params(c1x=0.0, v_dr=0.1)
    return [
        Case(
            "one oscillator (body, pendulum, repulsion, friction)",
            ss.Parts.only("body1", "pendulum1", "repulsion1", "friction"),
            fig5,
            (0.0,) * 8,
            20.0,
        ),
        Case(
            "two blocks with pendulums, no bodies",
            ss.Parts.only("oscillator2", "pendulum1", "pendulum2", "coupling", "friction"),
            fig5,
            (0.0,) * 12,
            20.0,
        ),
        Case(
            "full model without repelling forces",
            ss.Parts(repulsion1=False, repulsion2=False),
            fig5,
            (0.0,) * 16,
            20.0,
        ),
        Case(
            "classic 1-DOF, tanh (Fig. 5 values)", ss.Parts.only("friction"), fig5, (0.0, 0.0), 20.0
        ),
        Case(
            "classic 1-DOF, switch (scene classic1dof)",
            ss.Parts.only("friction"),
            classic,
            (0.0, 0.0),
            20.0,
            friction="switch",
            rtol=1e-9,
            atol=1e-12,
        ),
        Case(
            "classic 1-DOF without friction (harmonic)",
            ss.Parts.only(),
            classic,
            (0.01, 0.0),
            20.0,
            method="dop853",
            rtol=1e-10,
            atol=1e-12,
        ),
    ]


def embed(parts: ss.Parts, y: tuple[float, ...]) -> np.ndarray:
    full = np.zeros(16)
    for name, v in zip(parts.state_names, y, strict=True):
        full[ss.STATE_NAMES.index(name)] = v
    return full


def timed(run: Callable[[], ss.Solution], reps: int) -> tuple[float, ss.Solution]:
    sol = run()  # untimed warm-up
    times = []
    for _ in range(reps):
        start = time.perf_counter()
        sol = run()
        times.append(time.perf_counter() - start)
    return statistics.median(times), sol


def rhs_ns(case: Case, y: np.ndarray, evals: int) -> tuple[float, float]:
    """Nanoseconds per call of the full and of the reduced right-hand side at reduced state y."""
    p = case.params.as_array()
    full_y = embed(case.parts, tuple(float(v) for v in y))
    full = min(_core.time_rhs(p, None, full_y, evals) for _ in range(5))
    red = min(_core.time_rhs(p, list(case.parts.present), y, evals) for _ in range(5))
    return 1e9 * full / evals, 1e9 * red / evals


def measure(case: Case, reps: int, evals: int) -> dict[str, float | int | str]:
    common: dict[str, Any] = {
        "rtol": case.rtol,
        "atol": case.atol,
        "friction": case.friction,
        "method": case.method,
        "max_steps": 10_000_000,
        "warn_stiff": False,
    }
    span = (0.0, case.t_end)

    def reduced() -> ss.Solution:
        return ss.simulate(case.params, span, case.y0, parts=case.parts, **common)

    def full() -> ss.Solution:
        return ss.simulate(case.params, span, embed(case.parts, case.y0), **common)

    t_red, s_red = timed(reduced, reps)
    t_full, s_full = timed(full, reps)
    mid = s_red.y[:, s_red.y.shape[1] // 2].copy()
    ns_full, ns_red = rhs_ns(case, mid, evals)
    return {
        "rhs_full": ns_full,
        "rhs_red": ns_red,
        "case": case.name,
        "n": len(case.parts.state_names),
        "method": f"{case.method}/{case.friction}",
        "t_full": t_full,
        "nfev_full": s_full.nfev,
        "steps_full": s_full.stats.n_accepted,
        "t_red": t_red,
        "nfev_red": s_red.nfev,
        "steps_red": s_red.stats.n_accepted,
        "speedup": t_full / t_red,
        "per_eval": (t_full / s_full.nfev) / (t_red / s_red.nfev),
    }


def table(rows: list[dict[str, float | int | str]], reps: int) -> str:
    head = (
        "| case | states | method/friction | full: ms, nfev, ns/eval | reduced: ms, nfev, "
        "ns/eval | speed-up | per-eval | rhs ns: full, reduced, ratio |\n"
        "|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    for r in rows:
        ns_full = 1e9 * float(r["t_full"]) / float(r["nfev_full"])
        ns_red = 1e9 * float(r["t_red"]) / float(r["nfev_red"])
        lines.append(
            f"| {r['case']} | {r['n']} | {r['method']} | "
            f"{1e3 * float(r['t_full']):.3g}, {r['nfev_full']}, {ns_full:.0f} | "
            f"{1e3 * float(r['t_red']):.3g}, {r['nfev_red']}, {ns_red:.0f} | "
            f"{float(r['speedup']):.1f}x | {float(r['per_eval']):.1f}x | "
            f"{float(r['rhs_full']):.0f}, {float(r['rhs_red']):.0f}, "
            f"{float(r['rhs_full']) / float(r['rhs_red']):.1f}x |"
        )
    meta = (
        f"\n{time.strftime('%Y-%m-%d')}, {platform.machine()} {platform.processor() or ''} "
        f"({platform.system()}), Python {platform.python_version()}, stickslip "
        f"{ss.__version__}; medians of {reps} runs.\n"
    )
    return head + "\n".join(lines) + "\n" + meta


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 repetitions instead of 11")
    parser.add_argument("--reps", type=int, default=None, help="timed repetitions per run")
    parser.add_argument("--out", type=Path, default=None, help="write reduced.md here")
    parser.add_argument("--evals", type=int, default=1_000_000, help="rhs calls per timed loop")
    args = parser.parse_args(argv)
    reps = args.reps if args.reps is not None else (3 if args.quick else 11)
    evals = args.evals // 10 if args.quick else args.evals
    rows = [measure(c, reps, evals) for c in cases()]
    text = table(rows, reps)
    print(text)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "reduced.md").write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

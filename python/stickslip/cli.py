"""The ``stickslip`` command line."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from . import __version__
from .errors import InputError, IntegrationError
from .params import Params
from .simulate import simulate
from .solution import STATE_NAMES, Solution

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="stickslip",
        description="Two coupled stick-slip oscillators with spring pendulums (paper Eq. (1)-(5)).",
    )
    parser.add_argument("--version", action="version", version=f"stickslip {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser(
        "run",
        help="simulate the paper's default case (Section 2) and write figures, data and a summary",
        description="Simulate the paper's Section 2 case from the zero state and write "
        "phi.<fmt> (phi_1(t), phi_2(t)), trajectories.<fmt>, solution.npz and summary.json.",
    )
    run.add_argument("--out", type=Path, default=Path("out"), help="output folder (default: out)")
    run.add_argument("--t-end", type=float, default=20.0, help="end time in s (default: 20)")
    run.add_argument("--rtol", type=float, default=1e-8, help="relative tolerance (default 1e-8)")
    run.add_argument("--atol", type=float, default=1e-10, help="absolute tolerance (default 1e-10)")
    run.add_argument("--format", choices=("png", "pdf", "svg"), default="png", help="figure format")
    return parser


def _summary(sol: Solution) -> dict[str, object]:
    final = {name: float(v) for name, v in zip(STATE_NAMES, sol.y[:, -1], strict=True)}
    return {
        "stickslip_version": __version__,
        "case": "paper Section 2 defaults, zero initial state",
        "params": sol.params.to_dict(),
        "t_end": float(sol.t[-1]),
        "message": sol.message,
        "stats": vars(sol.stats),
        "final_state": final,
        "final_phi_deg": [math.degrees(final["phi1"]), math.degrees(final["phi2"])],
        "final_E_mech": float(sol.observable("E_mech")[-1]),
    }


def _run(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plots import plot_angles, plot_trajectories

    if not (math.isfinite(args.t_end) and args.t_end > 0):
        raise InputError(f"--t-end must be a positive number, got {args.t_end}", "t_end")
    params = Params()
    sol = simulate(params, (0.0, args.t_end), rtol=args.rtol, atol=args.atol)
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
    plot_angles(sol, ax=ax)
    ax.set_title("Paper Section 2 case: pendulum angles")
    fig.savefig(out / f"phi.{args.format}")
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(5, 5), layout="constrained")
    plot_trajectories(sol, ax=ax)
    ax.set_title("Bob trajectories")
    fig.savefig(out / f"trajectories.{args.format}")
    plt.close(fig)
    summary = _summary(sol)
    np.savez_compressed(
        out / "solution.npz",
        t=sol.t,
        y=sol.y,
        state_names=np.array(STATE_NAMES),
        metadata=np.array(json.dumps(summary)),
    )
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    phi = summary["final_phi_deg"]
    print(
        f"t = 0..{args.t_end:g} s: {sol.stats.n_rhs} rhs evaluations, "
        f"{sol.stats.n_accepted} steps; final phi1 = {phi[0]:.3f} deg, "  # type: ignore[index]
        f"phi2 = {phi[1]:.3f} deg; wrote {out}/"  # type: ignore[index]
    )
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (2 for bad input, 1 for a failed integration)."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "run":
            return _run(args)
    except InputError as exc:
        print(f"stickslip: error: {exc}", file=sys.stderr)
        return 2
    except IntegrationError as exc:
        print(f"stickslip: integration failed: {exc}", file=sys.stderr)
        return 1
    return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

"""Over which belt velocities is the motion of the paper's Figs. 11-13 case chaotic?

The paper (Figs. 11-13: m = 0.1 kg, kappa = 0.35 N m^2, zero initial state) shows the pendulum
angles for three belt speeds and says the motion "can be regular or irregular, depending on the
stick-slip vibrations", without saying which. This script answers it with the largest Lyapunov
exponent lambda_1 as a function of v_dr: positive means chaos (nearby states separate
exponentially), zero a periodic or quasi-periodic motion, negative a rest point.

lambda_1 is computed by Benettin's method on the variational equations (exact dual-number
Jacobian, same Dormand-Prince integrator) after a transient, for every belt speed in parallel
(``stickslip.lyapunov_map``, on the sweep engine's thread pools). A finite run measures a
finite-time exponent: regular motions give values of order 1/T and the slow decay of the nearly
undamped pendulum modes (|Re lambda| < 0.01 1/s at the equilibrium); the threshold below is
well above both.

Usage::

    python examples/chaos_vs_belt_velocity.py            # 20-50 s on 2 cores
    python examples/chaos_vs_belt_velocity.py --quick    # ~20 s, coarser
    python examples/chaos_vs_belt_velocity.py --friction switch   # exact friction, ~5x faster
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import stickslip as ss

#: Belt speeds [m/s]: dense where the stick phases are long (slow belt), sparse above.
BELTS = np.array(
    [0.002, 0.004, 0.006, 0.008, 0.01, 0.012, 0.014, 0.016, 0.02, 0.03, 0.05, 0.1, 0.2, 0.5]
)
#: lambda_1 above this counts as chaotic [1/s] (see the module docs).
THRESHOLD = 0.02


def chaotic_ranges(v: np.ndarray, chaotic: np.ndarray) -> list[tuple[float, float]]:
    """Maximal runs of consecutive chaotic grid points, as (first, last) belt speeds."""
    out: list[tuple[float, float]] = []
    start = None
    for i, c in enumerate(chaotic):
        if c and start is None:
            start = i
        if start is not None and (not c or i == len(v) - 1):
            end = i if c else i - 1
            out.append((float(v[start]), float(v[end])))
            start = None
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer speeds, shorter runs")
    parser.add_argument("--friction", choices=("tanh", "switch"), default="tanh")
    parser.add_argument("--t-end", type=float, default=None, help="end of each run [s] (400)")
    parser.add_argument("--transient", type=float, default=100.0, help="skipped first [s] (100)")
    parser.add_argument("--workers", type=int, default=None, help="threads (default all cores)")
    parser.add_argument(
        "--out",
        type=Path,
        default=Path(__file__).resolve().parents[1]
        / "docs"
        / "analysis"
        / "chaos_vs_belt_velocity.png",
        help="figure file",
    )
    args = parser.parse_args(argv)
    belts = BELTS[::2] if args.quick else BELTS
    t_end = args.t_end if args.t_end is not None else (250.0 if args.quick else 400.0)
    base = ss.Params(m=0.1, kappa=0.35)

    start = time.perf_counter()
    lmap = ss.lyapunov_map(
        base,
        ("v_dr", belts),
        ("m", [0.1]),
        (0.0, t_end),
        transient=args.transient,
        friction=args.friction,
        workers=args.workers,
    )
    lam = lmap.exponent[0]
    # Convergence of two contrasting cases, for the figure.
    examples = {
        v: ss.lyapunov(
            base.replace(v_dr=v),
            (0.0, t_end),
            n=1,
            transient=args.transient,
            friction=args.friction,
        )
        for v in (0.01, 0.05)
    }
    seconds = time.perf_counter() - start

    chaotic = lam > THRESHOLD
    print(f"largest Lyapunov exponent, m = 0.1 kg, kappa = 0.35 N m^2 ({args.friction} friction,")
    print(f"measured over t = {args.transient:g}..{t_end:g} s; {seconds:.0f} s of computing)")
    for v, value, c in zip(belts, lam, chaotic, strict=True):
        print(
            f"  v_dr = {v:6.3f} m/s   lambda_1 = {value:+.4f} 1/s   {'chaotic' if c else 'regular'}"
        )
    ranges = chaotic_ranges(belts, chaotic)
    answer = ", ".join(f"{a:g}-{b:g} m/s" if a != b else f"{a:g} m/s" for a, b in ranges)
    regular = [f"{v:g}" for v, c in zip(belts, chaotic, strict=True) if not c]
    print(f"answer: chaotic (lambda_1 > {THRESHOLD} 1/s) for v_dr in {answer or 'none'};")
    print(f"        regular at v_dr = {', '.join(regular) or 'none'} m/s")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
    ax.semilogx(belts, lam, "o-", color="0.3", lw=0.8)
    ax.semilogx(belts[chaotic], lam[chaotic], "o", color="C3", label="chaotic")
    ax.axhline(THRESHOLD, color="C3", lw=0.6, ls="--", label=f"threshold {THRESHOLD} 1/s")
    ax.axhline(0.0, color="0.5", lw=0.5)
    for v, name in ((0.01, "Fig. 11"), (0.05, "Fig. 12"), (0.1, "Fig. 13")):
        ax.axvline(v, color="C0", lw=0.5, ls=":")
        ax.text(v, ax.get_ylim()[1], name, rotation=90, va="top", ha="right", fontsize="x-small")
    ax.set_xlabel(r"belt velocity $v_{dr}$ [m/s]")
    ax.set_ylabel(r"largest Lyapunov exponent $\lambda_1$ [1/s]")
    ax.set_title("m = 0.1 kg, kappa = 0.35 N m^2 (Figs. 11-13)", fontsize="small")
    ax.legend(loc="center right", fontsize="small")
    for v, r in examples.items():
        bx.plot(r.history_t, r.history[:, 0], label=f"v_dr = {v} m/s")
    bx.axhline(0.0, color="0.5", lw=0.5)
    bx.set_xlabel("t [s]")
    bx.set_ylabel(r"running estimate of $\lambda_1$ [1/s]")
    bx.set_title("convergence", fontsize="small")
    bx.legend(fontsize="small")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

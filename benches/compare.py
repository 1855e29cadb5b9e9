"""Side-by-side benchmark: ``stickslip.simulate`` against ``scipy.integrate.solve_ivp``.

The paper's default case (``Params()``), 20 s from the zero state, is integrated in one process
by

* ``stickslip.simulate`` (Rust Dormand-Prince 5(4), Hairer's step control),
* ``solve_ivp`` with ``RK45``, ``DOP853`` and ``LSODA``, the right-hand side being
  ``lambda t, y: stickslip.rhs(params, y)`` (the Rust rhs, the fastest public Python rhs),
* unless ``--no-numpy`` is given, ``solve_ivp(RK45)`` with a plain NumPy port of the
  right-hand side, as a typical user would write it (checked against ``stickslip.rhs`` at
  random states before anything is timed),

at matched tolerances ``rtol`` in (1e-6, 1e-8, 1e-10) with ``atol = 1e-3 rtol``.

What is measured
----------------
* Wall time of the call as users make it (default output: every step, no ``t_eval``, no dense
  output), ``time.perf_counter``; median of ``--reps-ours`` repetitions for ``simulate``
  (default 31, 5 with ``--quick``) and of ``--reps-scipy`` for each ``solve_ivp`` method
  (default 5, 3 with ``--quick``), after one untimed run of each. The repetitions of all
  solvers at one tolerance are interleaved (each round runs every solver its share), so that
  the machine's slow phases fall on all of them alike.
* Right-hand-side evaluations (``nfev``) and accepted steps of the timed run.
* Error: a separate run with identical settings plus ``dense_output=True``, evaluated at 201
  uniform times in [0, 20] by each solver's own interpolant (the step sequence is the one of the
  timed run: checked through the output times / step counts), compared with a reference
  solution; the error is the max abs difference over those times and the 8 positions
  (``x1 ... dx2``). Dense output does not change the steps of any of the solvers (DOP853 spends
  3 extra rhs evaluations per step on its interpolant, which is why it is a separate run).
* Reference: ``solve_ivp(DOP853, rtol=atol=1e-13)``, cross-checked against ``simulate`` at
  ``rtol=1e-12, atol=1e-15``; their mutual difference is reported and bounds how far the
  errors below can be trusted.

Run from the repository root: ``python benches/compare.py [--quick] [--out benches/results]``.
Writes ``compare.md`` (tables and set-up), ``compare.csv`` and, if matplotlib is installed,
``compare.png`` (work-precision plot) into ``--out``.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy
from scipy.integrate import solve_ivp

import stickslip

T_SPAN = (0.0, 20.0)
N_EVAL = 201
N_POS = 8  # x1 theta1 phi1 dx1 x2 theta2 phi2 dx2
REF_DOP853_TOL = 1e-13
REF_OURS_RTOL = 1e-12
REF_OURS_ATOL = 1e-15
TARGET_SPEEDUP = 100.0

Rhs = Callable[[float, np.ndarray], np.ndarray]


def numpy_rhs(params: stickslip.Params) -> Rhs:
    """Eq. (1)-(5) in plain NumPy, as a user would port them from the paper (scalar code)."""
    p = params.to_dict()

    def f(t: float, y: np.ndarray) -> np.ndarray:
        x1, th1, ph1, dx1, x2, th2, ph2, dx2 = y[:8]
        v1, w1, om1, u1, v2, w2, om2, u2 = y[8:]
        g = p["g"]
        s1, c1 = np.sin(ph1), np.cos(ph1)
        s2, c2 = np.sin(ph2), np.cos(ph2)
        rho1, rho2 = p["l10"] + dx1, p["l20"] + dx2
        # Pendulum spring tensions, bob positions, Coulomb repulsion from (0, -L_i), Eq. (4)-(5).
        T1 = p["kp1"] * dx1 + p["cp1"] * u1
        T2 = p["kp2"] * dx2 + p["cp2"] * u2
        r1x, r1y = x1 + rho1 * s1, -rho1 * c1 + p["L1"]
        r2x, r2y = x2 + rho2 * s2, -rho2 * c2 + p["L2"]
        r1 = np.sqrt(r1x**2 + r1y**2)
        r2 = np.sqrt(r2x**2 + r2y**2)
        F1x, F1y = p["kappa1"] * r1x / r1**3, p["kappa1"] * r1y / r1**3
        F2x, F2y = p["kappa2"] * r2x / r2**3, p["kappa2"] * r2y / r2**3
        # Coupling and pressing-body forces.
        P = p["k"] * (x2 - x1) + p["c"] * (v2 - v1)
        P1x = p["k1x"] * (p["l1y"] * th1 + x1) + p["c1x"] * (p["l1y"] * w1 + v1)
        P2x = p["k2x"] * (p["l2y"] * th2 - x2) + p["c2x"] * (p["l2y"] * w2 - v2)
        P1y = p["k1y"] * p["l1x"] * th1 + p["c1y"] * p["l1x"] * w1
        P2y = p["k2y"] * p["l2x"] * th2 + p["c2y"] * p["l2x"] * w2
        # Normal forces and friction, Eq. (2)-(3).
        N1 = p["M1"] * g + P1y + T1 * c1
        N2 = p["M2"] * g + P2y + T2 * c2
        vr1, vr2 = p["v_dr"] - v1, p["v_dr"] - v2
        Ff1 = N1 * np.tanh(vr1 / p["eps"]) * p["mu1_st"] / (1 + p["delta1"] * abs(vr1))
        Ff2 = N2 * np.tanh(vr2 / p["eps"]) * p["mu2_st"] / (1 + p["delta2"] * abs(vr2))
        Ff1 = Ff1 if N1 > 0 else 0.0
        Ff2 = Ff2 if N2 > 0 else 0.0
        # Accelerations, Eq. (1).
        a1 = (P - P1x + T1 * s1 + Ff1) / p["M1"]
        a2 = (-P + P2x + T2 * s2 + Ff2) / p["M2"]
        b1 = (-p["c1"] * w1 - p["k1"] * th1 - p["l1y"] * P1x - p["l1x"] * P1y) / p["B1"]
        b2 = (-p["c2"] * w2 - p["k2"] * th2 - p["l2y"] * P2x - p["l2x"] * P2y) / p["B2"]
        m1, m2 = p["m1"], p["m2"]
        e1 = rho1 * om1**2 - a1 * s1 + (-T1 + m1 * g * c1 + F1x * s1 - F1y * c1) / m1
        e2 = rho2 * om2**2 - a2 * s2 + (-T2 + m2 * g * c2 + F2x * s2 - F2y * c2) / m2
        q1 = (-2 * u1 * om1 - a1 * c1 + (-m1 * g * s1 + F1x * c1 + F1y * s1) / m1) / rho1
        q2 = (-2 * u2 * om2 - a2 * c2 + (-m2 * g * s2 + F2x * c2 + F2y * s2) / m2) / rho2
        return np.array(
            [v1, w1, om1, u1, v2, w2, om2, u2, a1, b1, q1, e1, a2, b2, q2, e2], dtype=float
        )

    return f


def check_numpy_rhs(params: stickslip.Params, f: Rhs, n: int = 2000, seed: int = 1) -> float:
    """Max relative difference of the port from ``stickslip.rhs`` at random states.

    States: positions and velocities of the size met in the paper's runs, a quarter of them with
    the block velocities within a few ``eps`` of the belt (tanh in its linear range), some with
    a negative normal force (friction switched off). Raises if the difference exceeds 1e-12.
    """
    rng = np.random.default_rng(seed)
    worst = 0.0
    for i in range(n):
        y = np.concatenate(
            [
                rng.uniform(-0.05, 0.05, 8) * np.array([1, 1, 20, 1, 1, 1, 20, 1]),
                rng.uniform(-1.0, 1.0, 8) * np.array([0.3, 0.3, 3, 0.3, 0.3, 0.3, 3, 0.3]),
            ]
        )
        if i % 4 == 0:
            y[8] = params["v_dr"] + rng.uniform(-3, 3) * params["eps"]
            y[12] = params["v_dr"] + rng.uniform(-3, 3) * params["eps"]
        if i % 10 == 0:  # pull the pressing bodies up: N_i < 0
            y[1] = y[5] = -0.5
        a = stickslip.rhs(params, y)
        b = f(0.0, y)
        worst = max(worst, float(np.max(np.abs(a - b) / np.maximum(np.abs(a), 1.0))))
    if not worst <= 1e-12:
        raise AssertionError(f"numpy port differs from stickslip.rhs by {worst:.3e}")
    return worst


@dataclass
class Row:
    solver: str
    rtol: float
    atol: float
    times: list[float]
    nfev: int
    steps: int
    error: float

    @property
    def median(self) -> float:
        return statistics.median(self.times)


def max_pos_error(y: np.ndarray, ref: np.ndarray) -> float:
    """Max abs difference over the output times and the 8 positions; ``y`` is (16, N_EVAL)."""
    return float(np.max(np.abs(y[:N_POS] - ref[:N_POS])))


def interleaved(calls: dict[str, tuple[Callable[[], object], int]]) -> dict[str, list[float]]:
    """Times each call its number of times (after one untimed warm-up each), the repetitions
    of all calls spread over the same rounds: in each round every call runs its share.

    The machine's speed drifts in steps (up to 1.6x for seconds to minutes); timed one solver
    after another, a slow phase could fall on one of them and not on the other. Spread over
    the same rounds, a phase slows every solver alike, and their ratio is the one of the code.
    """
    for fn, _ in calls.values():
        fn()
    rounds = min(reps for _, reps in calls.values())
    times: dict[str, list[float]] = {k: [] for k in calls}
    for r in range(rounds):
        for key, (fn, reps) in calls.items():
            for _ in range(reps // rounds + (1 if r < reps % rounds else 0)):
                t0 = time.perf_counter()
                fn()
                times[key].append(time.perf_counter() - t0)
    return times


def ours_call(params, rtol, atol) -> Callable[[], object]:
    y0 = stickslip.zero_state()
    return lambda: stickslip.simulate(params, T_SPAN, y0, rtol=rtol, atol=atol)


def ours_row(params, rtol, atol, t_eval, times, ref) -> Row:
    y0 = stickslip.zero_state()
    sol = stickslip.simulate(params, T_SPAN, y0, rtol=rtol, atol=atol)
    ev = stickslip.simulate(params, T_SPAN, y0, rtol=rtol, atol=atol, dense_output=True)
    same = ev.nfev == sol.nfev and ev.stats.n_steps == sol.stats.n_steps
    assert sol.success and ev.success and same, "dense output changed the steps"
    return Row(
        "stickslip.simulate",
        rtol,
        atol,
        times,
        sol.nfev,
        sol.stats.n_accepted,
        max_pos_error(ev.sol(t_eval), ref),
    )


def scipy_call(fun, method, rtol, atol) -> Callable[[], object]:
    y0 = stickslip.zero_state()
    return lambda: solve_ivp(fun, T_SPAN, y0, method=method, rtol=rtol, atol=atol)


def scipy_row(label, fun, method, rtol, atol, t_eval, times, ref) -> Row:
    y0 = stickslip.zero_state()
    sol = solve_ivp(fun, T_SPAN, y0, method=method, rtol=rtol, atol=atol)
    ev = solve_ivp(fun, T_SPAN, y0, method=method, rtol=rtol, atol=atol, dense_output=True)
    assert sol.success and ev.success, f"{label} failed: {sol.message}"
    # solve_ivp has no step counter; the default output holds t0 and every accepted step.
    assert np.array_equal(ev.t, sol.t), f"{label}: dense output changed the steps"
    return Row(
        label, rtol, atol, times, sol.nfev, len(sol.t) - 1, max_pos_error(ev.sol(t_eval), ref)
    )


def per_call_us(fn: Callable[[], object], number: int = 20000, repeat: int = 5) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, time.perf_counter() - t0)
    return best / number * 1e6


def machine() -> dict[str, str]:
    info = {
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "stickslip": stickslip.__version__,
        "cpu": platform.processor() or platform.machine(),
        "cores": str(os.cpu_count()),
    }
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name:"):
                info["cpu"] = line.split(":", 1)[1].strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    return info


def fmt_row(r: Row, ours: dict[float, Row]) -> list[str]:
    base = ours[r.rtol]
    ratio = r.median / base.median
    return [
        r.solver,
        f"{r.rtol:.0e}",
        f"{r.atol:.0e}",
        f"{r.median * 1e3:.3f}",
        f"{min(r.times) * 1e3:.3f}",
        str(len(r.times)),
        str(r.nfev),
        str(r.steps),
        f"{r.median / r.nfev * 1e6:.3f}",
        f"{r.error:.2e}",
        "1" if r is base else f"{ratio:.1f}",
    ]


HEADER = [
    "solver",
    "rtol",
    "atol",
    "median [ms]",
    "min [ms]",
    "reps",
    "nfev",
    "accepted steps",
    "us/nfev",
    "max pos. error",
    "time / ours",
]


def table_text(rows: list[list[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(HEADER)]
    lines = [
        "  ".join(
            h.rjust(w) if i else h.ljust(w)
            for i, (h, w) in enumerate(zip(HEADER, widths, strict=True))
        )
    ]
    for r in rows:
        lines.append(
            "  ".join(
                c.rjust(w) if i else c.ljust(w)
                for i, (c, w) in enumerate(zip(r, widths, strict=True))
            )
        )
    return "\n".join(lines)


def table_md(rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "|".join(["---"] * len(HEADER)) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def work_precision_plot(results: list[Row], out: Path) -> Path | None:
    """Median time against error per solver, as ``compare.png``, if matplotlib is installed."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for solver in dict.fromkeys(r.solver for r in results):
        rs = [r for r in results if r.solver == solver]
        ax.loglog([r.error for r in rs], [r.median for r in rs], "o-", label=solver)
    ax.set_xlabel("max abs error, 8 positions, 201 times")
    ax.set_ylabel("wall time [s] (median)")
    ax.set_title("Default case, 20 s, atol = 1e-3 rtol: work-precision")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    path = out / "compare.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="rtol 1e-6 and 1e-8 only, fewest reps")
    ap.add_argument("--out", type=Path, default=Path("benches/results"), help="output folder")
    ap.add_argument("--reps-ours", type=int, default=None, help="repetitions for simulate (>=5)")
    ap.add_argument("--reps-scipy", type=int, default=None, help="repetitions for scipy (>=3)")
    ap.add_argument(
        "--no-numpy", action="store_true", help="skip solve_ivp with the NumPy-port rhs"
    )
    args = ap.parse_args(argv)
    reps_ours = args.reps_ours or (5 if args.quick else 31)
    reps_scipy = args.reps_scipy or (3 if args.quick else 5)
    if reps_ours < 5 or reps_scipy < 3:
        ap.error("need at least 5 repetitions for simulate and 3 for scipy")
    rtols = [1e-6, 1e-8] if args.quick else [1e-6, 1e-8, 1e-10]
    load_start = os.getloadavg()

    params = stickslip.Params()
    t_eval = np.linspace(*T_SPAN, N_EVAL)
    fun: Rhs = lambda t, y: stickslip.rhs(params, y)  # noqa: E731
    np_fun = None if args.no_numpy else numpy_rhs(params)

    info = machine()
    print(
        f"stickslip {info['stickslip']}, numpy {info['numpy']}, scipy {info['scipy']}, "
        f"Python {info['python']}; {info['cpu']}, {info['cores']} cores; {info['date']}"
    )

    # Per-call cost of the right-hand sides (best of 5 x 20000 calls).
    y_probe = stickslip.zero_state() + 0.01
    arr = params.as_array()
    rhs_call_s = per_call_us(lambda: fun(0.0, y_probe)) * 1e-6
    calls = {
        "stickslip.rhs(params, y)": rhs_call_s * 1e6,
        "stickslip._core.rhs(array, y) (private)": per_call_us(
            lambda: stickslip._core.rhs(arr, y_probe)
        ),
    }
    if np_fun is not None:
        worst = check_numpy_rhs(params, np_fun)
        print(
            f"NumPy port checked against stickslip.rhs at 2000 random states: "
            f"max rel. difference {worst:.1e}"
        )
        calls["NumPy port"] = per_call_us(lambda: np_fun(0.0, y_probe), number=5000)
    print("\nPer call of the rhs from Python (best of 5):")
    for k, v in calls.items():
        print(f"  {k:<42} {v:8.3f} us")

    # Reference and its cross-check.
    t0 = time.perf_counter()
    ref = solve_ivp(
        fun,
        T_SPAN,
        stickslip.zero_state(),
        method="DOP853",
        rtol=REF_DOP853_TOL,
        atol=REF_DOP853_TOL,
        t_eval=t_eval,
    )
    t_ref = time.perf_counter() - t0
    assert ref.success, ref.message
    cross = stickslip.simulate(
        params, T_SPAN, rtol=REF_OURS_RTOL, atol=REF_OURS_ATOL, t_eval=t_eval
    )
    ref_diff = max_pos_error(cross.y, ref.y)
    print(
        f"\nReference: DOP853 rtol=atol={REF_DOP853_TOL:g} (nfev {ref.nfev}, {t_ref:.2f} s); "
        f"simulate rtol={REF_OURS_RTOL:g} atol={REF_OURS_ATOL:g} (nfev {cross.nfev}) "
        f"differs by {ref_diff:.2e} (max abs, 8 positions, {N_EVAL} times)"
    )

    results: list[Row] = []
    for rtol in rtols:
        atol = rtol * 1e-3
        print(f"\nrtol {rtol:g}, atol {atol:g} ...", flush=True)
        peers = [(f"solve_ivp {m}", fun, m) for m in ("RK45", "DOP853", "LSODA")]
        if np_fun is not None:
            peers.append(("solve_ivp RK45 (NumPy rhs)", np_fun, "RK45"))
        solvers = {"ours": (ours_call(params, rtol, atol), reps_ours)}
        for label, f, method in peers:
            solvers[label] = (scipy_call(f, method, rtol, atol), reps_scipy)
        times = interleaved(solvers)
        results.append(ours_row(params, rtol, atol, t_eval, times["ours"], ref.y))
        for label, f, method in peers:
            results.append(scipy_row(label, f, method, rtol, atol, t_eval, times[label], ref.y))
    load_end = os.getloadavg()

    ours = {r.rtol: r for r in results if r.solver == "stickslip.simulate"}
    rows = [fmt_row(r, ours) for r in results]
    print()
    print(table_text(rows))
    verdicts = []
    for rtol, base in ours.items():
        rk = next(r for r in results if r.solver == "solve_ivp RK45" and r.rtol == rtol)
        ratio = rk.median / base.median
        ok = "met" if ratio >= TARGET_SPEEDUP else "MISSED"
        # What solve_ivp spends per evaluation besides the rhs call itself, and the ratio it
        # would leave even with a free rhs (same nfev): the ceiling of the speed-up.
        own = rk.median / rk.nfev - rhs_call_s
        ceiling = own * rk.nfev / base.median
        verdicts.append(
            f"rtol {rtol:g}: solve_ivp RK45 / simulate = {ratio:.1f}x "
            f"(target >= {TARGET_SPEEDUP:g}x: {ok}); "
            f"errors {rk.error:.1e} (RK45) vs {base.error:.1e} (ours); "
            f"solve_ivp's own cost {own * 1e6:.2f} us per nfev besides the "
            f"{rhs_call_s * 1e6:.2f} us rhs call: {ceiling:.0f}x even with a free rhs"
        )
    print()
    print("\n".join(verdicts))
    plot = work_precision_plot(results, args.out)
    print(f"load average (1 min) at start {load_start[0]:.2f}, at end {load_end[0]:.2f}")

    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "compare.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            [
                "solver",
                "rtol",
                "atol",
                "median_s",
                "min_s",
                "reps",
                "nfev",
                "accepted_steps",
                "max_pos_error",
                "time_over_ours",
            ]
        )
        for r in results:
            w.writerow(
                [
                    r.solver,
                    r.rtol,
                    r.atol,
                    f"{r.median:.6e}",
                    f"{min(r.times):.6e}",
                    len(r.times),
                    r.nfev,
                    r.steps,
                    f"{r.error:.3e}",
                    f"{r.median / ours[r.rtol].median:.2f}",
                ]
            )
    md = [
        "# stickslip.simulate vs scipy.integrate.solve_ivp",
        "",
        f"Generated by `python benches/compare.py{' --quick' if args.quick else ''}` on "
        f"{info['date']}: {info['cpu']}, {info['cores']} cores; Python {info['python']}, "
        f"numpy {info['numpy']}, scipy {info['scipy']}, stickslip {info['stickslip']}. "
        f"Load average (1 min) {load_start[0]:.2f} at start, {load_end[0]:.2f} at end.",
        "",
        "Case: the paper's default parameters, 20 s from the zero state. `atol = 1e-3 rtol`. "
        f"Time: wall time of the call with default output, median of {reps_ours} (simulate) / "
        f"{reps_scipy} (scipy) runs after one untimed run. Error: max abs difference over "
        f"{N_EVAL} uniform times and the 8 positions, from a separate identical run with "
        "dense output (same steps, checked), against the reference. `time / ours` is the "
        "median time over simulate's at the same rtol. scipy's rhs is "
        "`lambda t, y: stickslip.rhs(params, y)` unless marked NumPy.",
        "",
        f"Reference: `solve_ivp(DOP853, rtol=atol={REF_DOP853_TOL:g})`; "
        f"`simulate(rtol={REF_OURS_RTOL:g}, atol={REF_OURS_ATOL:g})` differs from it by "
        f"{ref_diff:.2e}.",
        "",
        table_md(rows),
        "",
        *[f"- {v}" for v in verdicts],
        "",
        *([f"![work-precision]({plot.name})", ""] if plot is not None else []),
        "Per call of the rhs from Python (best of 5 loops):",
        "",
        *[f"- {k}: {v:.3f} us" for k, v in calls.items()],
        "",
    ]
    (args.out / "compare.md").write_text("\n".join(md))
    print(f"wrote {args.out / 'compare.md'} and {args.out / 'compare.csv'}")
    if plot is not None:
        print(f"wrote {plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

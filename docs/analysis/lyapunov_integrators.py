"""Lyapunov exponents of the Fig. 11 case (blocks sticking most of the time) with the variational
equations integrated by DOPRI5, RODAS and AUTO: wall and CPU time, right-hand-side evaluations
and the exponents, one line per run (the table in ``docs/analysis.md``).

Run from the repository root: ``python docs/analysis/lyapunov_integrators.py`` (about a minute,
most of it the RODAS run of the full spectrum).
"""

from __future__ import annotations

import os
import time

import stickslip as ss

FIG11 = ss.Params(m=0.1, kappa=0.35, v_dr=0.01)
CASES = (
    (1, 20.0, 1e-6, 1e-9, ("dopri5", "rodas")),
    (1, 20.0, 1e-8, 1e-10, ("dopri5", "rodas", "auto")),
    (16, 0.05, 1e-8, 1e-10, ("dopri5", "rodas")),
)


def main() -> None:
    for n, t_end, rtol, atol, methods in CASES:
        for integrator in methods:
            wall, cpu = time.perf_counter(), time.process_time()
            r = ss.lyapunov(
                FIG11,
                (0.0, t_end),
                n=n,
                rtol=rtol,
                atol=atol,
                integrator=integrator,
                history_points=0,
            )
            wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
            print(
                f"n={n:2d} t=0..{t_end:g} s rtol={rtol:g} {integrator:7s} wall {wall:6.2f} s "
                f"CPU {cpu:6.2f} s rhs {r.nfev:9d} lambda_1 {r.exponents[0]:+.4f} "
                f"sum {r.exponents.sum():+.2f} load {os.getloadavg()[0]:.2f}",
                flush=True,
            )


if __name__ == "__main__":
    main()

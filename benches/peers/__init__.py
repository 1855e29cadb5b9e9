"""Peer integrators of the work-precision benchmark, each on the one port of Eq. (1)-(5).

``model`` holds the port (checked against ``stickslip.rhs`` before any timing); ``scipy_peer``,
``numbalsoda_peer`` and ``diffrax_peer`` wrap the peers. Every wrapper module has
``missing() -> str | None`` (why the peer cannot run here, or None) and
``entries(params, t_eval) -> list`` of objects with ``name``, ``family``, ``rhs``,
``prepare()``, ``solve(rtol, atol)`` (the timed call) and ``measure(rtol, atol) -> Run``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Run:
    """What one untimed run of an entry gives: the states at the output times and counters."""

    #: States (16, n_eval) at the benchmark's output times.
    y: np.ndarray
    #: Right-hand-side evaluations, None if the peer cannot count them.
    nfev: int | None
    #: Accepted steps, None if the peer does not report them.
    steps: int | None
    #: How ``nfev`` was obtained when it is not a counter of the solver ("" if it is).
    nfev_note: str = ""

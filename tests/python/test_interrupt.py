"""Ctrl-C and the interpreter lock during a run.

``simulate`` releases the GIL while the Rust core integrates and polls Python's signal handlers
(every 50 ms), so a long run stops promptly with ``KeyboardInterrupt`` and other Python threads
keep running meanwhile.
"""

from __future__ import annotations

import _thread
import signal
import threading
import time

import pytest

from stickslip import Params, simulate

#: The Fig. 11 case: stiff in its stick phases, about a million steps per second of wall time.
STIFF = Params(m=0.1, kappa=0.35, v_dr=0.01)
#: Enough steps for half a minute of work if the interrupt were lost (the test then fails, but
#: does not hang); with ``t_eval`` a single time the run stores nothing per step.
MANY_STEPS = 30_000_000


def _variants() -> list[dict[str, str]]:
    """Every integration method and friction model ``simulate`` offers (each has its own loop),
    besides the default."""
    import inspect

    from stickslip import extremes

    defaults = inspect.signature(simulate).parameters
    return [
        {axis: v}
        for axis in ("method", "friction")
        for v in extremes.axis_values(axis)
        if v != defaults[axis].default
    ]


def _variant_id(variant: dict[str, str]) -> str:
    return "-".join(variant.values()) or "default"


@pytest.mark.parametrize(
    ("how", "variant"),
    [("interrupt_main", {}), ("pthread_kill", {})] + [("pthread_kill", v) for v in _variants()],
    ids=lambda x: x if isinstance(x, str) else _variant_id(x),
)
def test_ctrl_c_stops_a_long_run_promptly(how: str, variant: dict[str, str]) -> None:
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        pytest.skip("SIGINT is not handled by Python's default handler here")
    main = threading.main_thread()
    assert threading.current_thread() is main
    sent: list[float] = []

    def interrupt() -> None:
        sent.append(time.perf_counter())
        if how == "interrupt_main":
            _thread.interrupt_main()
        else:
            assert main.ident is not None
            signal.pthread_kill(main.ident, signal.SIGINT)

    timer = threading.Timer(0.3, interrupt)
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            simulate(STIFF, (0.0, 1e5), t_eval=[1e5], max_steps=MANY_STEPS, **variant)
        caught = time.perf_counter()
    finally:
        timer.cancel()
        timer.join()
    assert sent, "the run ended before the interrupt was sent"
    latency = caught - sent[0]
    assert 0.0 <= latency < 1.0, f"KeyboardInterrupt {latency:.3f} s after the signal"
    assert sent[0] - start >= 0.25
    # The interrupted run left nothing behind: the next one runs normally.
    assert simulate(STIFF, (0.0, 0.05), warn_stiff=False, **variant).success


def test_the_interpreter_lock_is_released_during_a_run() -> None:
    stop = threading.Event()
    counts = [0]

    def count() -> None:
        while not stop.is_set():
            counts[0] += 1

    # The counter's speed when it has the interpreter to itself, for scale.
    worker = threading.Thread(target=count, daemon=True)
    worker.start()
    try:
        time.sleep(0.05)
        c0 = counts[0]
        time.sleep(0.2)
        free_rate = (counts[0] - c0) / 0.2

        before = counts[0]
        t0 = time.perf_counter()
        sol = simulate(STIFF, (0.0, 1e5), t_eval=[1e5], max_steps=300_000, raise_on_failure=False)
        elapsed = time.perf_counter() - t0
        during = counts[0] - before
    finally:
        stop.set()
        worker.join()
    assert sol.failure is not None
    assert sol.failure[0] == "max_steps"  # it really ran the whole time
    assert elapsed > 0.2
    # Held for the whole run, the lock would let the counter run for at most a few switch
    # intervals (5 ms each); released, it runs at a good fraction of its free speed (the two
    # threads may share one core).
    # (Measured: about 4 % of the free rate while a C call holds the lock, over 100 % here.)
    assert during > 0.2 * free_rate * elapsed, (during, free_rate, elapsed)

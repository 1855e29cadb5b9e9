"""``tests/data/dopri5_reference.json`` (read by the cargo test ``tests/dopri5_reference.rs``) is
what scipy's Hairer DOPRI5 computes today.

If this fails after a scipy upgrade, look at what changed before regenerating the file with
``python tests/python/make_dopri5_reference.py``: the Rust test pins our integrator to it.
"""

from __future__ import annotations

import json

import make_dopri5_reference as gen
import pytest


@pytest.fixture(scope="module")
def fresh():
    return gen.compute()


def test_dopri5_reference_data_is_current(fresh):
    stored = json.loads(gen.PATH.read_text())
    assert [c["problem"] for c in stored["cases"]] == [c["problem"] for c in fresh["cases"]]
    for old, new in zip(stored["cases"], fresh["cases"], strict=True):
        label = f"{new['problem']} rtol={new['rtol']:g}"
        # Exact equality, floats included: JSON holds repr() values, which round-trip.
        assert old == new, f"{label}: stored {old} != recomputed {new}"
    # The data covers what the Rust test expects.
    problems = {c["problem"] for c in stored["cases"]}
    assert problems == {"arenstorf", "van_der_pol", "van_der_pol_scaled"}
    assert {c["rtol"] for c in stored["cases"] if c["problem"] == "arenstorf"} == {1e-7, 1e-10}


def test_reference_end_states_are_accurate(fresh):
    """Sanity of the reference runs themselves: the Arenstorf orbit is periodic, so its end state
    returns to ``y0`` to within what the tolerance buys on this sensitive orbit (global error
    about 1e4 times the tolerance: measured 1.4e-3 at 1e-7 and 2.4e-6 at 1e-10)."""
    errors = {}
    for case in fresh["cases"]:
        if case["problem"] == "arenstorf":
            pairs = zip(case["y_end"], case["y0"], strict=True)
            errors[case["rtol"]] = max(abs(a - b) for a, b in pairs)
    assert set(errors) == {1e-7, 1e-10}
    for rtol, err in errors.items():
        assert err < 1e5 * rtol, (rtol, err)
    assert errors[1e-10] < 1e-2 * errors[1e-7]

"""``tests/data/dop853_reference.json`` (read by the cargo test ``tests/dop853_reference.rs``) is
what scipy's translation of Hairer's DOP853 computes today.

If this fails after a scipy upgrade, look at what changed before regenerating the file with
``python tests/python/make_dop853_reference.py``: the Rust test pins our DOP853 to it. (A scipy
that fixes its translation's rejection rule, see the generator's docstring, changes the
``"defaults"`` runs only.)
"""

from __future__ import annotations

import json

import make_dop853_reference as gen
import pytest


@pytest.fixture(scope="module")
def fresh():
    return gen.compute()


def test_dop853_reference_data_is_current(fresh):
    stored = json.loads(gen.PATH.read_text())
    assert len(stored["cases"]) == len(fresh["cases"])
    for old, new in zip(stored["cases"], fresh["cases"], strict=True):
        label = f"{new['kind']} {new['problem']} rtol={new['rtol']:g}"
        # Exact equality, floats included: JSON holds repr() values, which round-trip.
        assert old == new, f"{label}: stored {old} != recomputed {new}"
    kinds = {c["kind"] for c in stored["cases"]}
    assert kinds == {"exact", "defaults"}
    problems = {c["problem"] for c in stored["cases"]}
    assert problems == {"arenstorf", "van_der_pol", "van_der_pol_scaled"}


def test_the_two_rejection_rules_agree_when_the_step_ratio_bound_is_the_safety_factor():
    """The reason the ``"exact"`` runs are exact: with ``fac1 >= safe`` a rejected step
    (``err > 1``) has ``err^(1/8)/safe > 1/safe >= 1/fac1``, so ``dop853.f``'s
    ``h / min(1/fac1, err^(1/8)/safe)`` is the translation's ``h / (1/fac1)``."""
    fac1, safe = gen.DFACTORS["exact"], 0.9
    assert fac1 >= safe
    for err in (1.0000001, 1.5, 10.0, 1e6):
        assert min(1 / fac1, err ** (1 / 8) / safe) == 1 / fac1

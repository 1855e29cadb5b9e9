"""``stickslip.Params``: the paper's defaults, key rules, validation, immutability, pickling.

Oracles: the parameter values typed in below from the paper's Section 2 (and ``g`` from its
Section 1), and the parameter list of the project's design document; neither is read from the
code under test.
"""

from __future__ import annotations

import copy
import math
import pickle
from typing import Any

import numpy as np
import pytest

import stickslip
from stickslip import ParameterError, Params, _core

# Section 2 of the paper, "the following parameters are fixed: M1 = M2 = 1 kg, v_dr = 0.5 m/s,
# k = 100 N/m, c = 10 N s/m, ...", plus g = 9.81 m/s^2 from Section 1.
PAPER_SECTION_2: dict[str, float] = {
    "M1": 1.0,
    "M2": 1.0,
    "v_dr": 0.5,
    "k": 100.0,
    "c": 10.0,
    "k1x": 100.0,
    "k2x": 100.0,
    "c1x": 10.0,
    "c2x": 10.0,
    "k1y": 100.0,
    "k2y": 100.0,
    "c1y": 10.0,
    "c2y": 10.0,
    "B1": 0.1,
    "B2": 0.1,
    "k1": 10.0,
    "k2": 10.0,
    "c1": 1.0,
    "c2": 1.0,
    "l1x": 0.5,
    "l2x": 0.5,
    "l1y": 0.5,
    "l2y": 0.5,
    "m1": 0.4,
    "m2": 0.4,
    "l10": 0.5,
    "l20": 0.5,
    "kp1": 100.0,
    "kp2": 100.0,
    "cp1": 10.0,
    "cp2": 10.0,
    "L1": 0.8,
    "L2": 0.8,
    "L": 2.0,
    "kappa1": 1.0,
    "kappa2": 1.0,
    "mu1_st": 0.4,
    "mu2_st": 0.4,
    "delta1": 3.0,
    "delta2": 3.0,
    "eps": 1e-4,
    "g": 9.81,
}

# The parameter list of DESIGN.md ("Conventions that other code relies on").
DESIGN_NAMES = (
    "M1 M2 m1 m2 B1 B2 k c k1x k2x c1x c2x k1y k2y c1y c2y k1 k2 c1 c2 l1x l2x l1y l2y "
    "l10 l20 kp1 kp2 cp1 cp2 L1 L2 L kappa1 kappa2 mu1_st mu2_st delta1 delta2 eps v_dr g"
).split()

# Shorthands that DESIGN.md names explicitly, with the keys they must set.
DESIGN_SHORTHANDS = {
    "m": ("m1", "m2"),
    "kappa": ("kappa1", "kappa2"),
    "mu_st": ("mu1_st", "mu2_st"),
}


# -- defaults and names ----------------------------------------------------------------------


def test_defaults_are_the_papers_section_2_values() -> None:
    p = Params()
    assert set(PAPER_SECTION_2) == set(p)
    for name, value in PAPER_SECTION_2.items():
        assert p[name] == value, name
        assert getattr(p, name) == value, name


def test_every_design_name_is_a_field_and_nothing_else() -> None:
    assert len(DESIGN_NAMES) == 42
    assert sorted(DESIGN_NAMES) == sorted(stickslip.PARAM_NAMES)
    assert len(Params()) == 42


def test_field_order_is_the_cores_order() -> None:
    p = Params()
    order = tuple(_core.PARAM_NAMES)
    assert stickslip.PARAM_NAMES == order
    assert tuple(p) == order
    assert tuple(p.keys()) == order
    assert tuple(p.to_dict()) == order
    np.testing.assert_array_equal(p.as_array(), [PAPER_SECTION_2[n] for n in order])
    assert p.as_array().dtype == np.float64


def test_mapping_protocol() -> None:
    p = Params(m=0.1)
    assert dict(p) == p.to_dict()
    assert "m1" in p
    assert "m" not in p  # a shorthand is an input alias, not a key
    assert "nope" not in p
    not_a_name: object = 3
    assert not_a_name not in p
    assert p.get("m1") == 0.1
    assert p.get("nope") is None
    assert p.get("nope", 7.0) == 7.0
    assert list(p.values()) == list(p.to_dict().values())
    with pytest.raises(ParameterError, match="nope"):
        p["nope"]
    with pytest.raises(AttributeError):
        _ = p.nope


# -- shorthands and overrides -----------------------------------------------------------------


def test_shorthand_m_sets_both_masses() -> None:
    p = Params(m=0.1)
    assert p.m1 == 0.1
    assert p.m2 == 0.1
    changed = {k for k, v in p.items() if v != PAPER_SECTION_2[k]}
    assert changed == {"m1", "m2"}


@pytest.mark.parametrize(("short", "targets"), sorted(DESIGN_SHORTHANDS.items()))
def test_design_shorthands(short: str, targets: tuple[str, str]) -> None:
    assert stickslip.SHORTHANDS[short] == targets
    p = Params(**{short: 0.25})
    assert [p[t] for t in targets] == [0.25, 0.25]
    assert sum(v != PAPER_SECTION_2[k] for k, v in p.items()) == 2


@pytest.mark.parametrize("short", sorted(stickslip.SHORTHANDS))
def test_every_shorthand_sets_exactly_its_twin_keys(short: str) -> None:
    first, second = stickslip.SHORTHANDS[short]
    assert first.replace("1", "2", 1) == second
    value = PAPER_SECTION_2[first] * 2 + 1
    p = Params(**{short: value})
    assert p[first] == value
    assert p[second] == value
    assert {k for k, v in p.items() if v != PAPER_SECTION_2[k]} == {first, second}


@pytest.mark.parametrize("key", ["k", "c", "L"])
def test_real_keys_are_not_shorthands(key: str) -> None:
    # k, c, L are the coupling spring, damper and distance, not shorthands of k1/c1/L1.
    assert key not in stickslip.SHORTHANDS
    p = Params(**{key: 3.0})
    assert p[key] == 3.0
    assert {k for k, v in p.items() if v != PAPER_SECTION_2[k]} == {key}


@pytest.mark.parametrize("order", ["short_first", "indexed_first"])
def test_indexed_key_wins_over_shorthand(order: str) -> None:
    kwargs: dict[str, float] = (
        {"m": 0.1, "m1": 0.2} if order == "short_first" else {"m1": 0.2, "m": 0.1}
    )
    p = Params(**kwargs)
    assert p.m1 == 0.2
    assert p.m2 == 0.1
    q = Params(kappa=0.35, kappa2=0.5, mu_st=0.3, mu1_st=0.1)
    assert (q.kappa1, q.kappa2, q.mu1_st, q.mu2_st) == (0.35, 0.5, 0.1, 0.3)


def test_integer_and_numpy_values_are_accepted_as_floats() -> None:
    p = Params(k=50, c=np.float64(2.5), m=np.int64(1))  # type: ignore[arg-type]
    assert p.k == 50.0
    assert p.c == 2.5
    assert p.m1 == p.m2 == 1.0
    assert all(type(v) is float for v in p.values())


# -- replace / to_dict / from_dict ------------------------------------------------------------


def test_replace_returns_a_changed_copy() -> None:
    p = Params(m=0.1)
    q = p.replace(kappa=0.35, v_dr=0.01)
    assert (q.m1, q.m2, q.kappa1, q.kappa2, q.v_dr) == (0.1, 0.1, 0.35, 0.35, 0.01)
    assert p == Params(m=0.1)  # unchanged
    assert p.replace() == p


def test_replace_shorthand_overrides_earlier_indexed_values() -> None:
    p = Params(m1=0.1, m2=0.2)
    assert p.replace(m=0.3).to_dict() == Params(m=0.3).to_dict()
    # ... and an indexed key given together with its shorthand still wins.
    q = p.replace(m=0.3, m2=0.05)
    assert (q.m1, q.m2) == (0.3, 0.05)


def test_replace_validates() -> None:
    with pytest.raises(ParameterError, match="kapa") as info:
        Params().replace(kapa=1.0)
    assert info.value.field == "kapa"
    with pytest.raises(ParameterError) as info2:
        Params().replace(eps=0.0)
    assert info2.value.field == "eps"


def test_to_dict_from_dict_round_trip() -> None:
    p = Params(m=0.1, kappa=0.35, v_dr=0.01, k1x=12.5)
    d = p.to_dict()
    assert list(d) == list(_core.PARAM_NAMES)
    assert all(type(v) is float for v in d.values())
    assert Params.from_dict(d) == p
    d["m1"] = 99.0  # a copy: the Params is not affected
    assert p.m1 == 0.1
    # from_dict takes partial mappings of overrides (the rest default), shorthands included.
    assert Params.from_dict({"m": 0.1}) == Params(m=0.1)
    assert Params.from_dict({}) == Params()


def test_from_dict_rejects_unknown_keys_and_non_mappings() -> None:
    with pytest.raises(ParameterError, match="mass"):
        Params.from_dict({"mass": 1.0})
    with pytest.raises(ParameterError, match="mapping"):
        Params.from_dict([("m1", 1.0)])  # type: ignore[arg-type]


# -- errors ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("key", "expected"),
    [
        ("kapa", "kappa"),
        ("mu_st1", "mu1_st"),
        ("M3", "M"),
        ("kappa3", "kappa1"),
        ("deltaa", "delta"),
        ("ep", "eps"),
    ],
)
def test_unknown_key_names_it_and_suggests_close_matches(key: str, expected: str) -> None:
    with pytest.raises(ParameterError) as info:
        Params(**{key: 1.0})
    err = info.value
    assert isinstance(err, ValueError)
    assert err.field == key
    msg = str(err)
    assert f"'{key}'" in msg
    assert "did you mean" in msg
    assert f"'{expected}'" in msg


def test_unknown_key_without_close_match_still_names_it() -> None:
    with pytest.raises(ParameterError, match="'zzzzzzzz'") as info:
        Params(zzzzzzzz=1.0)
    assert info.value.field == "zzzzzzzz"


@pytest.mark.parametrize("bad", ["0.1", True, False, None, 1j, [0.1], np.bool_(True)])
@pytest.mark.parametrize("key", ["m1", "k", "m", "kappa"])
def test_wrong_type_names_the_field(key: str, bad: Any) -> None:
    with pytest.raises(ParameterError) as info:
        Params(**{key: bad})
    assert info.value.field == key
    assert f"'{key}'" in str(info.value)
    assert "real number" in str(info.value)


@pytest.mark.parametrize(
    ("kwargs", "field", "words"),
    [
        ({"M1": -1.0}, "M1", "positive"),
        ({"m2": -0.4}, "m2", "positive"),
        ({"m1": 0.0}, "m1", "positive"),
        ({"B1": -0.1}, "B1", "positive"),
        ({"eps": 0.0}, "eps", "positive"),
        ({"eps": -1e-4}, "eps", "positive"),
        ({"g": 0.0}, "g", "positive"),
        ({"l10": 0.0}, "l10", "positive"),
        ({"L2": -0.8}, "L2", "positive"),
        ({"k": -1.0}, "k", "non-negative"),
        ({"k1x": -100.0}, "k1x", "non-negative"),
        ({"kp2": -1.0}, "kp2", "non-negative"),
        ({"c": -10.0}, "c", "non-negative"),
        ({"kappa1": -1.0}, "kappa1", "non-negative"),
        ({"mu2_st": -0.4}, "mu2_st", "non-negative"),
        ({"k": math.nan}, "k", "finite"),
        ({"v_dr": math.nan}, "v_dr", "finite"),
        ({"m1": math.inf}, "m1", "finite"),
        ({"c2y": -math.inf}, "c2y", "finite"),
        ({"eps": np.float64("nan")}, "eps", "finite"),
    ],
)
def test_invalid_values_name_the_field(kwargs: dict[str, float], field: str, words: str) -> None:
    with pytest.raises(ParameterError) as info:
        Params(**kwargs)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.field == field
    assert f"'{field}'" in str(err)
    assert words in str(err)


def test_invalid_value_given_by_shorthand_names_a_field_it_sets() -> None:
    with pytest.raises(ParameterError) as info:
        Params(m=-1.0)
    assert info.value.field in ("m", "m1", "m2")
    assert "positive" in str(info.value)


def test_zero_is_allowed_where_the_paper_switches_effects_off() -> None:
    # Section 3 of the paper uses mu_st = 0 and kappa = 0.
    p = Params(mu_st=0.0, kappa=0.0, k=0.0, c=0.0, delta=0.0)
    assert p.mu1_st == p.kappa2 == p.k == 0.0
    assert Params(v_dr=-0.5).v_dr == -0.5  # the belt may run the other way


@pytest.mark.parametrize("name", list(_core.PARAM_NAMES))
def test_validation_follows_the_documented_rule(name: str) -> None:
    rule = stickslip.param_info(name)["rule"]
    assert rule in ("positive", "non-negative", "any")
    if rule == "positive":
        for bad in (0.0, -1.0):
            with pytest.raises(ParameterError) as info:
                Params(**{name: bad})
            assert info.value.field == name
    elif rule == "non-negative":
        assert Params(**{name: 0.0})[name] == 0.0
        with pytest.raises(ParameterError) as info:
            Params(**{name: -1.0})
        assert info.value.field == name
    else:
        assert Params(**{name: -1.0})[name] == -1.0
    with pytest.raises(ParameterError) as info:
        Params(**{name: math.nan})
    assert info.value.field == name


def test_core_validation_reports_the_field() -> None:
    values = Params().as_array().copy()
    values[list(_core.PARAM_NAMES).index("kp1")] = -5.0
    with pytest.raises(ParameterError) as info:
        _core.validate_params(values)
    assert info.value.field == "kp1"
    assert "kp1" in str(info.value)


# -- immutability, pickling, equality ----------------------------------------------------------


def test_params_are_immutable() -> None:
    p = Params()
    loose: Any = p  # typed Any so that the forbidden operations below type-check
    with pytest.raises(AttributeError, match="immutable"):
        loose.m1 = 0.1
    with pytest.raises(AttributeError, match="immutable"):
        loose.new_attribute = 1.0
    with pytest.raises(AttributeError, match="immutable"):
        del loose.m1
    with pytest.raises(AttributeError, match="immutable"):
        del loose._array
    with pytest.raises(TypeError):
        loose["m1"] = 0.1
    with pytest.raises(ValueError, match="read-only"):
        p.as_array()[0] = 5.0
    assert p == Params()


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_pickle_round_trip(protocol: int) -> None:
    p = Params(m=0.1, kappa=0.35, v_dr=0.01)
    q = pickle.loads(pickle.dumps(p, protocol=protocol))
    assert isinstance(q, Params)
    assert q == p
    assert q.to_dict() == p.to_dict()
    assert hash(q) == hash(p)
    assert not q.as_array().flags.writeable


def test_copy_and_deepcopy() -> None:
    p = Params(m=0.1)
    assert copy.copy(p) == p
    assert copy.deepcopy(p) == p


def test_equality_and_hash() -> None:
    a, b, c = Params(m=0.1), Params(m1=0.1, m2=0.1), Params(m=0.2)
    assert a == b
    assert hash(a) == hash(b)
    assert a != c
    assert Params() == Params()
    assert hash(Params()) == hash(Params())
    assert len({a, b, c, Params()}) == 3
    assert {a: 1}[b] == 1
    # Not equal to a plain dict of the same values (Params is a value type of its own).
    assert a != a.to_dict()
    assert a != "Params(m=0.1)"


def test_equal_params_hash_alike_even_with_signed_zero() -> None:
    a, b = Params(v_dr=0.0), Params(v_dr=-0.0)
    assert a == b
    assert hash(a) == hash(b)


def test_repr_shows_changed_values_and_evaluates_back() -> None:
    assert repr(Params()) == "Params()"
    p = Params(m=0.1, v_dr=0.01)
    r = repr(p)
    assert "m1=0.1" in r
    assert "v_dr=0.01" in r
    assert "k1x" not in r
    assert eval(r, {"Params": Params}) == p


# -- param_info --------------------------------------------------------------------------------


@pytest.mark.parametrize("name", DESIGN_NAMES)
def test_param_info(name: str) -> None:
    info = stickslip.param_info(name)
    assert set(info) == {"name", "symbol", "unit", "rule", "default", "doc"}
    assert info["name"] == name
    assert info["default"] == PAPER_SECTION_2[name]
    assert isinstance(info["symbol"], str)
    assert info["symbol"]
    assert isinstance(info["unit"], str)
    assert info["unit"]
    assert isinstance(info["doc"], str)
    assert len(info["doc"]) > 5


@pytest.mark.parametrize(
    ("name", "unit"),
    [("M1", "kg"), ("k", "N/m"), ("c1x", "N s/m"), ("v_dr", "m/s"), ("g", "m/s^2"), ("L", "m")],
)
def test_param_info_units(name: str, unit: str) -> None:
    assert stickslip.param_info(name)["unit"] == unit


def test_param_info_rules_match_the_design() -> None:
    # Masses, inertias, lengths, eps and g divide or measure geometry; v_dr is signed.
    for name in ("M1", "m2", "B1", "l1x", "l20", "L1", "L", "eps", "g"):
        assert stickslip.param_info(name)["rule"] == "positive", name
    for name in ("k", "c", "k2y", "c1", "kp1", "cp2", "kappa1", "mu2_st", "delta1"):
        assert stickslip.param_info(name)["rule"] == "non-negative", name
    assert stickslip.param_info("v_dr")["rule"] == "any"


def test_param_info_unknown_name() -> None:
    with pytest.raises(ParameterError, match=r"'kapa1'.*did you mean.*'kappa1'") as info:
        stickslip.param_info("kapa1")
    assert info.value.field == "kapa1"


def test_parameter_error_is_picklable_with_its_field() -> None:
    with pytest.raises(ParameterError) as info:
        Params(eps=0.0)
    err = pickle.loads(pickle.dumps(info.value))
    assert type(err) is ParameterError
    assert str(err) == str(info.value)
    assert err.field == "eps"

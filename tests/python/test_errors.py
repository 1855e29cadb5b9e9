"""Every error path of ``simulate`` and the core: the typed error, a message that names the
offending field, the time and partial solution of numerical failures, pickling, and no Rust
panic reaching Python.

Input errors are ``ValueError`` subclasses (``InputError``); numerical failures are
``RuntimeError`` subclasses (``IntegrationError``); both derive from ``StickslipError``.
"""

from __future__ import annotations

import math
import pickle
import re
from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt
import pytest

import stickslip
from stickslip import (
    EventError,
    InitialStateError,
    InputError,
    IntegrationError,
    NonFiniteError,
    OptionError,
    ParameterError,
    Params,
    SingularConfigurationError,
    Solution,
    StepSizeError,
    StickslipError,
    StiffnessError,
    TimeSpanError,
    TooManyStepsError,
    _core,
    simulate,
    zero_state,
)
from stickslip.errors import InternalError

Array = npt.NDArray[np.float64]
IDX = {name: i for i, name in enumerate(stickslip.STATE_NAMES)}
INPUT_ERRORS = (ParameterError, InitialStateError, TimeSpanError, OptionError, EventError)
NUMERICAL_ERRORS = (
    StepSizeError,
    TooManyStepsError,
    StiffnessError,
    NonFiniteError,
    SingularConfigurationError,
)


def state(**values: float) -> Array:
    y = zero_state()
    for name, v in values.items():
        y[IDX[name]] = v
    return y


def raises_input(
    kind: type[InputError], field: str | None, fn: Callable[[], object], *words: str
) -> InputError:
    """Runs ``fn``, which must raise ``kind`` with ``.field == field`` and a message naming the
    field (and containing ``words``)."""
    with pytest.raises(kind) as info:
        fn()
    err = info.value
    assert isinstance(err, ValueError)
    assert not isinstance(err, RuntimeError)
    assert err.field == field
    msg = str(err)
    if field is not None:
        assert field in msg
    for w in words:
        assert w in msg, (w, msg)
    return err


# -- the hierarchy -----------------------------------------------------------------------------


def test_error_hierarchy() -> None:
    for kind in INPUT_ERRORS:
        assert issubclass(kind, InputError)
        assert issubclass(kind, ValueError)
        assert not issubclass(kind, RuntimeError)
        assert issubclass(kind, StickslipError)
    for failure in NUMERICAL_ERRORS:
        assert issubclass(failure, IntegrationError)
        assert issubclass(failure, RuntimeError)
        assert not issubclass(failure, ValueError)
        assert issubclass(failure, StickslipError)
    assert issubclass(InternalError, RuntimeError)
    assert not issubclass(InternalError, ValueError)
    for name in stickslip.errors.__all__:
        assert getattr(stickslip.errors, name).__doc__


# -- parameters --------------------------------------------------------------------------------


def test_bad_params() -> None:
    raises_input(ParameterError, "eps", lambda: Params(eps=0.0), "positive")
    raises_input(ParameterError, "k", lambda: Params(k=-1.0), "non-negative")
    raises_input(ParameterError, "m1", lambda: Params(m1=math.nan), "finite")
    raises_input(ParameterError, "kapa", lambda: Params(kapa=1.0), "unknown", "'kappa'")
    raises_input(ParameterError, "v_dr", lambda: Params(v_dr="fast"), "real number")  # type: ignore[arg-type]


def test_params_argument_must_be_params() -> None:
    raises_input(OptionError, "params", lambda: simulate({"m": 0.1}, (0.0, 1.0)), "dict")  # type: ignore[arg-type]


# -- initial state -----------------------------------------------------------------------------


@pytest.mark.parametrize("index", [0, 3, 10, 15])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_y0_not_finite_names_index_and_state(index: int, bad: float) -> None:
    y0 = zero_state()
    y0[index] = bad
    name = stickslip.STATE_NAMES[index]
    err = raises_input(
        InitialStateError, "y0", lambda: simulate(None, (0.0, 1.0), y0), f"y0[{index}]", name
    )
    assert "finite" in str(err)


@pytest.mark.parametrize(
    "y0",
    [np.zeros(15), np.zeros(17), np.zeros((16, 1)), np.zeros((2, 16)), np.zeros(0), 0.0],
    ids=["15", "17", "16x1", "2x16", "empty", "scalar"],
)
def test_y0_wrong_shape(y0: Any) -> None:
    raises_input(InitialStateError, "y0", lambda: simulate(None, (0.0, 1.0), y0), "shape", "16")


def test_y0_not_numbers() -> None:
    raises_input(InitialStateError, "y0", lambda: simulate(None, (0.0, 1.0), "sixteen"), "16")
    nones: Any = [None] * 16
    raises_input(InitialStateError, "y0", lambda: simulate(None, (0.0, 1.0), nones))


def test_y0_with_zero_length_pendulum_spring_is_rejected() -> None:
    p = Params()
    for dx1 in (-p.l10, -p.l10 - 0.1):
        with pytest.raises(InitialStateError) as info:
            simulate(p, (0.0, 1.0), state(dx1=dx1))
        msg = str(info.value)
        assert "spring" in msg
        assert "dx1" in msg
        assert "pendulum 1" in msg


def test_y0_with_bob_on_its_repelling_body_is_rejected() -> None:
    p = Params()
    # The bob hangs at (0, -(l10 + dx1)); its repelling body is at (0, -L1).
    with pytest.raises(InitialStateError) as info:
        simulate(p, (0.0, 1.0), state(dx2=p.L2 - p.l20))
    msg = str(info.value)
    assert "bob 2" in msg
    assert "r2" in msg
    # Without the repelling force (kappa2 = 0) the same state is harmless.
    assert simulate(p.replace(kappa2=0.0), (0.0, 0.1), state(dx2=p.L2 - p.l20)).success


def test_rhs_checks_its_state_like_simulate() -> None:
    raises_input(InitialStateError, "y", lambda: stickslip.rhs(None, np.zeros(3)), "16")
    raises_input(InitialStateError, "y", lambda: stickslip.rhs(None, state(x1=math.nan)), "x1")


# -- time span and output times ----------------------------------------------------------------


@pytest.mark.parametrize("span", [(0.0, 0.0), (1.5, 1.5), (-2.0, -2.0)])
def test_empty_t_span(span: tuple[float, float]) -> None:
    raises_input(TimeSpanError, "t_span", lambda: simulate(None, span), "empty")


@pytest.mark.parametrize(
    "span", [(0.0, math.nan), (math.nan, 1.0), (0.0, math.inf), (-math.inf, 0.0)]
)
def test_t_span_not_finite(span: tuple[float, float]) -> None:
    raises_input(TimeSpanError, "t_span", lambda: simulate(None, span), "finite")


@pytest.mark.parametrize("span", [(0.0,), (0.0, 1.0, 2.0), "ab", None, 3.0])
def test_t_span_not_two_numbers(span: Any) -> None:
    raises_input(TimeSpanError, "t_span", lambda: simulate(None, span), "two numbers")


@pytest.mark.parametrize(
    ("span", "t_eval", "words"),
    [
        ((0.0, 1.0), [0.0, 1.5], ("t_eval[1]", "outside")),
        ((0.0, 1.0), [-0.1, 0.5], ("t_eval[0]", "outside")),
        ((0.0, 1.0), [0.0, math.nan], ("outside",)),
        ((1.0, 0.0), [1.0, 0.5, -0.5], ("t_eval[2]", "outside")),
        ((0.0, 1.0), [0.0, 0.5, 0.2], ("monotone",)),
        ((0.0, 1.0), [0.0, 0.5, 0.5], ("monotone",)),
        ((1.0, 0.0), [0.0, 0.5, 1.0], ("monotone", "direction")),
        ((0.0, 1.0), [[0.0, 0.5]], ("1-dimensional",)),
        ((0.0, 1.0), "0 1", ("t_eval",)),
    ],
)
def test_bad_t_eval(span: tuple[float, float], t_eval: Any, words: tuple[str, ...]) -> None:
    raises_input(TimeSpanError, "t_eval", lambda: simulate(None, span, t_eval=t_eval), *words)


def test_core_rejects_bad_times_on_its_own() -> None:
    # The binding's checks, without the Python layer in front (for other callers of _core).
    p, y0 = Params().as_array(), zero_state()
    with pytest.raises(TimeSpanError, match="empty"):
        _core.solve(p, (1.0, 1.0), y0, rtol=[1e-6], atol=[1e-9])
    with pytest.raises(TimeSpanError, match="finite"):
        _core.solve(p, (0.0, math.nan), y0, rtol=[1e-6], atol=[1e-9])
    with pytest.raises(TimeSpanError, match="outside"):
        _core.solve(p, (0.0, 1.0), y0, rtol=[1e-6], atol=[1e-9], t_eval=np.array([2.0]))
    with pytest.raises(TimeSpanError, match="monotone"):
        _core.solve(p, (0.0, 1.0), y0, rtol=[1e-6], atol=[1e-9], t_eval=np.array([0.5, 0.1]))
    with pytest.raises(InitialStateError, match=r"y0\[0\]"):
        _core.solve(p, (0.0, 1.0), np.full(16, math.nan), rtol=[1e-6], atol=[1e-9])
    with pytest.raises(InitialStateError, match="spring"):
        _core.solve(p, (0.0, 1.0), state(dx1=-0.5), rtol=[1e-6], atol=[1e-9])
    with pytest.raises(EventError, match="zz"):
        _core.solve(p, (0.0, 1.0), y0, rtol=[1e-6], atol=[1e-9], events=[("zz", 0.0, 0, False)])
    with pytest.raises(EventError, match="finite"):
        _core.solve(
            p, (0.0, 1.0), y0, rtol=[1e-6], atol=[1e-9], events=[("phi1", math.nan, 0, False)]
        )


# -- options -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("option", "value", "words"),
    [
        ("rtol", 0.0, ("positive",)),
        ("rtol", -1e-6, ("positive",)),
        ("rtol", math.nan, ("finite",)),
        ("rtol", math.inf, ("finite",)),
        ("rtol", [1e-6] * 3, ("16", "(3,)")),
        ("rtol", np.full((4, 4), 1e-6), ("16", "(4, 4)")),
        ("rtol", [1e-6] * 15 + [-1.0], ("positive",)),
        ("rtol", "tight", ("number",)),
        ("atol", -1e-9, ("positive",)),
        ("atol", [1e-9] * 17, ("16",)),
        ("max_step", 0.0, ("positive",)),
        ("max_step", -1.0, ("positive",)),
        ("max_step", math.nan, ("positive",)),
        ("max_step", "big", ("positive",)),
        ("first_step", 0.0, ("positive",)),
        ("first_step", -1e-3, ("positive",)),
        ("first_step", math.inf, ("positive",)),
        ("first_step", math.nan, ("positive",)),
        ("max_steps", 0, ("at least 1",)),
        ("max_steps", -5, ("at least 1",)),
        ("max_steps", 10.5, ("integer",)),
        ("max_steps", True, ("integer",)),
        ("max_steps", 2**64, ("at most",)),
        ("event_scan", 0, ("at least 1",)),
        # An unbounded scan count would hang every step instead of failing (found by the
        # property tests: event_scan = 2**63 ran for over an hour).
        ("event_scan", 1001, ("at most 1000",)),
        ("event_scan", 2**63, ("at most 1000",)),
        ("stiffness_interval", -1, ("at least 0",)),
        ("stiffness_interval", 1.0, ("integer",)),
        ("beta", -0.01, ("[0, 0.2]",)),
        ("beta", 0.3, ("[0, 0.2]",)),
        ("beta", math.nan, ("[0, 0.2]",)),
        ("beta", "pi", ("[0, 0.2]",)),
        ("beta", True, ("[0, 0.2]",)),
    ],
)
def test_bad_options(option: str, value: Any, words: tuple[str, ...]) -> None:
    raises_input(OptionError, option, lambda: simulate(None, (0.0, 1.0), **{option: value}), *words)


def test_good_option_forms_are_accepted() -> None:
    for kwargs in (
        {"rtol": [1e-6] * 16, "atol": np.full(16, 1e-9)},
        {"rtol": np.float32(1e-6)},
        {"max_step": np.float64(0.1), "first_step": 1e-4},
        {"max_steps": np.int64(10**6), "stiffness_interval": 0, "event_scan": 1},
        {"beta": 0, "method": "dop853"},
        {"beta": np.float64(0.1)},
    ):
        assert simulate(None, (0.0, 0.1), **kwargs).success, kwargs


def test_beta_is_rejected_for_methods_without_it() -> None:
    for method in ("rodas", "auto"):
        raises_input(
            OptionError,
            "beta",
            lambda m=method: simulate(None, (0.0, 0.1), method=m, beta=0.04),
            "dopri5",
            repr(method),
        )


def test_core_rejects_bad_options_with_the_field() -> None:
    p, y0 = Params().as_array(), zero_state()
    cases: list[tuple[str, dict[str, Any]]] = [
        ("rtol", {"rtol": [1e-6] * 3, "atol": [1e-9]}),
        ("rtol", {"rtol": [], "atol": [1e-9]}),
        ("atol", {"rtol": [1e-6], "atol": [-1.0]}),
        ("rtol", {"rtol": [0.0], "atol": [0.0]}),
        ("max_step", {"rtol": [1e-6], "atol": [1e-9], "max_step": 0.0}),
        ("first_step", {"rtol": [1e-6], "atol": [1e-9], "first_step": math.nan}),
        ("max_steps", {"rtol": [1e-6], "atol": [1e-9], "max_steps": 0}),
        ("event_scan", {"rtol": [1e-6], "atol": [1e-9], "event_scan": 0}),
        ("event_scan", {"rtol": [1e-6], "atol": [1e-9], "event_scan": 10**6}),
        ("beta", {"rtol": [1e-6], "atol": [1e-9], "beta": 0.25}),
    ]
    for field, kwargs in cases:
        with pytest.raises(OptionError) as info:
            _core.solve(p, (0.0, 1.0), y0, **kwargs)
        assert info.value.field == field, kwargs
        assert field in str(info.value)


def test_bad_events() -> None:
    raises_input(EventError, "quantity", lambda: stickslip.Event("phi9"), "phi9", "did you mean")
    raises_input(EventError, "direction", lambda: stickslip.Event("phi1", 0.0, 3), "direction")
    raises_input(EventError, "level", lambda: stickslip.Event("N1", math.nan), "finite")
    raises_input(
        EventError,
        "events",
        lambda: simulate(None, (0.0, 1.0), events=[("phi1", 0.0)]),  # type: ignore[list-item]
        "events[0]",
    )


# -- numerical failures ------------------------------------------------------------------------


def check_failure(
    err: IntegrationError, kind: type[IntegrationError], t_span: tuple[float, float]
) -> Solution:
    """Common checks: the time, the partial solution up to it, the message and the bases."""
    assert type(err) is kind
    assert isinstance(err, RuntimeError)
    assert not isinstance(err, ValueError)
    t0, t1 = t_span
    assert math.isfinite(err.t)
    assert min(t0, t1) <= err.t < max(t0, t1) or err.t == t0
    sol = err.solution
    assert isinstance(sol, Solution)
    assert sol.success is False
    assert sol.status == -1
    assert sol.message == str(err)
    assert sol.t.size >= 1
    assert sol.t[0] == t0
    assert sol.t[-1] == err.t
    assert sol.y.shape == (16, sol.t.size)
    assert np.all(np.isfinite(sol.y))
    assert sol.failure is not None
    assert sol.failure[1] == err.t
    # The time is in the message, as written by the core.
    assert "at t =" in str(err)
    return sol


def test_step_size_underflow() -> None:
    # Far from t = 0, Hairer's test 0.1 |h| <= |t| uround (uround = 2.3e-16) declares any step
    # below 2.3e5 s negligible; the model's time scales are milliseconds.
    span = (1e20, 1e20 + 1e6)
    with pytest.raises(StepSizeError) as info:
        simulate(None, span)
    sol = check_failure(info.value, StepSizeError, span)
    assert info.value.t == 1e20
    assert "step size" in str(info.value)
    assert sol.failure is not None
    assert sol.failure[0] == "step_size"
    partial = simulate(None, span, raise_on_failure=False)
    assert partial.status == -1
    assert partial.message == str(info.value)


def test_too_many_steps() -> None:
    span = (0.0, 10.0)
    with pytest.raises(TooManyStepsError) as info:
        simulate(None, span, max_steps=50)
    err = info.value
    sol = check_failure(err, TooManyStepsError, span)
    assert 0.0 < err.t < 10.0
    assert "max_steps = 50" in str(err)
    assert sol.stats.n_steps == 50
    # The partial solution is the beginning of the full one.
    full = simulate(None, span)
    np.testing.assert_array_equal(sol.t, full.t[: sol.t.size])
    np.testing.assert_array_equal(sol.y, full.y[:, : sol.t.size])


def test_too_many_steps_without_raising() -> None:
    sol = simulate(None, (0.0, 10.0), max_steps=50, raise_on_failure=False, dense_output=True)
    assert isinstance(sol, Solution)
    assert sol.status == -1
    assert sol.success is False
    assert sol.failure is not None
    assert sol.failure[0] == "max_steps"
    assert sol.t[-1] == sol.failure[1] < 10.0
    assert "max_steps" in sol.message
    assert sol.sol is not None
    assert sol.sol.t_max == sol.t[-1]
    np.testing.assert_allclose(sol.sol(sol.t), sol.y, rtol=0, atol=1e-12)


def test_singular_configuration_pendulum_spring_collapses() -> None:
    # A fast inward push shortens pendulum spring 1 to zero length (l10 + dx1 -> 0).
    y0 = state(dx1_dot=-200.0)
    span = (0.0, 1.0)
    with pytest.raises(SingularConfigurationError) as info:
        simulate(None, span, y0)
    err = info.value
    sol = check_failure(err, SingularConfigurationError, span)
    msg = str(err)
    assert "spring" in msg
    assert "pendulum 1" in msg
    assert "l10 + dx1" in msg
    assert 0.0 < err.t < 0.01
    spring = sol["spring1"]
    assert spring[0] == Params().l10
    assert spring[-1] < 1e-5  # it ended at the collapse, not with NaNs
    partial = simulate(None, span, y0, raise_on_failure=False)
    assert partial.status == -1
    assert partial.failure is not None
    assert partial.failure[0] == "singular"
    np.testing.assert_array_equal(partial.y, sol.y)


def test_non_finite_right_hand_side() -> None:
    # k (x2 - x1) overflows: the right-hand side is infinite at the very first evaluation.
    span = (0.0, 1.0)
    with pytest.raises(NonFiniteError) as info:
        simulate(None, span, state(x1=1e307))
    err = info.value
    assert isinstance(err, RuntimeError)
    assert not isinstance(err, ValueError)
    assert err.t == 0.0
    assert "not finite" in str(err)
    assert "at t = 0" in str(err)
    assert err.solution is not None
    assert err.solution.status == -1
    assert err.solution.failure == ("non_finite", 0.0)


def test_non_finite_at_start_keeps_the_initial_point() -> None:
    span = (0.0, 1.0)
    with pytest.raises(NonFiniteError) as info:
        simulate(None, span, state(x1=1e307))
    check_failure(info.value, NonFiniteError, span)


def test_stop_on_stiffness() -> None:
    p = Params(m=0.1, kappa=0.35, v_dr=0.01)  # the Fig. 11 case, stiff in its stick phases
    span = (0.0, 5.0)
    with pytest.raises(StiffnessError) as info:
        simulate(p, span, stop_on_stiffness=True)
    sol = check_failure(info.value, StiffnessError, span)
    assert "stiff" in str(info.value)
    assert sol.stats.n_stiff >= 1
    # Without the flag, only counted (and reported by a StiffnessWarning).
    with pytest.warns(stickslip.StiffnessWarning):
        assert simulate(p, (0.0, 0.5)).success


# -- pickling ----------------------------------------------------------------------------------


def _caught(fn: Callable[[], object]) -> StickslipError:
    try:
        fn()
    except StickslipError as exc:
        return exc
    raise AssertionError("no error raised")


@pytest.mark.parametrize(
    "make",
    [
        lambda: Params(eps=0.0),
        lambda: Params(nope=1.0),
        lambda: simulate(None, (0.0, 1.0), state(phi1=math.nan)),
        lambda: simulate(None, (0.0, 0.0)),
        lambda: simulate(None, (0.0, 1.0), t_eval=[2.0]),
        lambda: simulate(None, (0.0, 1.0), rtol=-1.0),
        lambda: stickslip.Event("nope"),
        lambda: _core.validate_params(np.full(42, -1.0)),
        lambda: _core.solve(
            Params().as_array(), (0.0, 1.0), zero_state(), rtol=[1e-6] * 2, atol=[1e-9]
        ),
    ],
    ids=["param", "unknown", "y0", "span", "t_eval", "rtol", "event", "core-param", "core-opt"],
)
def test_input_errors_pickle_with_their_field(make: Callable[[], object]) -> None:
    err = _caught(make)
    assert isinstance(err, InputError)
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is type(err)
    assert str(back) == str(err)
    assert back.field == err.field
    assert back.field is not None


@pytest.mark.parametrize(
    "make",
    [
        lambda: simulate(None, (0.0, 10.0), max_steps=20),
        lambda: simulate(None, (1e20, 1e20 + 1e6)),
        lambda: simulate(None, (0.0, 1.0), state(dx1_dot=-200.0), dense_output=True),
        lambda: simulate(None, (0.0, 1.0), state(x1=1e307)),
    ],
    ids=["max_steps", "step_size", "singular", "non_finite"],
)
def test_integration_errors_pickle_with_time_and_solution(make: Callable[[], object]) -> None:
    err = _caught(make)
    assert isinstance(err, IntegrationError)
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is type(err)
    assert str(back) == str(err)
    assert back.t == err.t
    assert back.solution is not None
    assert err.solution is not None
    np.testing.assert_array_equal(back.solution.t, err.solution.t)
    np.testing.assert_array_equal(back.solution.y, err.solution.y)
    assert back.solution.status == -1
    if err.solution.sol is not None:
        assert back.solution.sol is not None
        np.testing.assert_array_equal(back.solution.sol(err.t), err.solution.sol(err.t))


# -- no panic reaches Python -------------------------------------------------------------------


def _not_a_panic(err: BaseException) -> None:
    assert isinstance(err, Exception), type(err)  # pyo3's PanicException is a BaseException
    assert type(err).__name__ != "PanicException"


@pytest.mark.parametrize(
    "ys",
    [np.zeros((3, 15)), np.zeros((3, 17)), np.zeros((0, 0)), np.zeros((2, 0))],
    ids=["3x15", "3x17", "0x0", "2x0"],
)
def test_core_quantity_wrong_width_is_a_value_error(ys: Array) -> None:
    with pytest.raises(ValueError, match="16") as info:
        _core.quantity(Params().as_array(), "N1", ys)
    _not_a_panic(info.value)


@pytest.mark.parametrize(
    "ys",
    [np.zeros(16), np.zeros((2, 16, 1)), np.zeros((2, 16), dtype=np.float32), [[0.0] * 16]],
    ids=["1d", "3d", "float32", "list"],
)
def test_core_quantity_wrong_array_type_is_a_type_error(ys: Any) -> None:
    # pyo3's argument conversion refuses non-2-D / non-float64 arrays with a TypeError.
    with pytest.raises((TypeError, ValueError)) as info:
        _core.quantity(Params().as_array(), "N1", ys)
    _not_a_panic(info.value)


def test_core_quantity_other_inputs() -> None:
    p = Params().as_array()
    with pytest.raises(ValueError, match="zz"):
        _core.quantity(p, "zz", np.zeros((2, 16)))
    with pytest.raises(ValueError, match="42"):
        _core.quantity(p[:10], "N1", np.zeros((2, 16)))
    assert _core.quantity(p, "N1", np.zeros((0, 16))).shape == (0,)
    with pytest.raises(ValueError, match="contiguous"):
        _core.quantity(p, "N1", np.zeros((3, 32))[:, ::2])


@pytest.mark.parametrize("layout", ["fortran", "transposed"])
def test_core_quantity_reads_non_c_ordered_states_correctly(layout: str) -> None:
    p = Params().as_array()
    rows = np.array([state(phi1=0.3, dx1=0.1), state(theta1=0.2), state(dx1_dot=1.0)])
    ys = np.asfortranarray(rows) if layout == "fortran" else np.ascontiguousarray(rows.T).T
    assert not ys.flags.c_contiguous
    try:
        values = _core.quantity(p, "N1", ys)
    except ValueError as exc:  # refusing is fine too
        _not_a_panic(exc)
        return
    np.testing.assert_array_equal(values, _core.quantity(p, "N1", rows))


@pytest.mark.parametrize("n_params", [0, 1, 41, 43])
def test_core_functions_with_wrong_length_params(n_params: int) -> None:
    p = np.ones(n_params)
    y0 = zero_state()
    calls: list[Callable[[], object]] = [
        lambda: _core.solve(p, (0.0, 1.0), y0, rtol=[1e-6], atol=[1e-9]),
        lambda: _core.rhs(p, y0),
        lambda: _core.quantity(p, "N1", np.zeros((1, 16))),
        lambda: _core.validate_params(p),
    ]
    for call in calls:
        with pytest.raises(ValueError, match="42") as info:
            call()
        _not_a_panic(info.value)


@pytest.mark.parametrize("n_states", [0, 1, 15, 17, 32])
def test_core_functions_with_wrong_length_state(n_states: int) -> None:
    p = Params().as_array()
    y = np.zeros(n_states)
    for call in (
        lambda: _core.solve(p, (0.0, 1.0), y, rtol=[1e-6], atol=[1e-9]),
        lambda: _core.rhs(p, y),
    ):
        with pytest.raises(ValueError, match="16") as info:
            call()
        _not_a_panic(info.value)


def test_core_dense_solution_bad_parts() -> None:
    with pytest.raises(ValueError, match="inconsistent"):
        _core.DenseSolution.from_parts(16, [0.0], [1.0], [1.0], [0.0] * 3)
    with pytest.raises(ValueError, match="inconsistent"):
        _core.DenseSolution.from_parts(0, [0.0], [1.0], [1.0], [])
    empty = _core.DenseSolution.from_parts(16, [], [], [], [])
    assert empty.span is None
    assert len(empty) == 0
    with pytest.raises(ValueError, match="outside"):
        empty.eval_one(0.0)


def test_core_dense_solution_absurd_dimension_is_not_a_panic() -> None:
    dense = _core.DenseSolution.from_parts(2**61, [], [], [], [])
    with pytest.raises(ValueError):
        dense.eval_one(0.0)


def test_messages_are_single_sentences_without_debug_noise() -> None:
    for make in (
        lambda: simulate(None, (0.0, 10.0), max_steps=20),
        lambda: simulate(None, (0.0, 1.0), state(dx1_dot=-200.0)),
    ):
        msg = str(_caught(make))
        assert "\n" not in msg
        assert not re.search(r"Some\(|Err\(|Ok\(|panicked", msg)

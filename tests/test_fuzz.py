"""The public API under bad input (NaN, inf, huge, negative, wrong lengths, wrong types, random
text): a typed exception, never a crash or a PanicException."""

import json
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import mtran
from conftest import SCENARIOS

# An mtran error for bad values; Python's own for arguments of the wrong type or out of the
# range of their Rust type (a negative seed, an index past the end). PanicException derives
# from BaseException, so it is never caught here and fails the test.
TYPED = (mtran.MtranError, TypeError, ValueError, OverflowError, IndexError)

FLOATS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, -1.0, 1e308, -1e308, 1e-320, 90.0, 1e9]),
)
# Derandomized: the suite runs the same examples every time, and keeps no example database.
SHORT = settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)


def typed(f, *args, **kwargs):  # type: ignore[no-untyped-def]
    try:
        return f(*args, **kwargs)
    except TYPED:
        return None


@SHORT
@given(st.lists(FLOATS, max_size=8), st.lists(FLOATS, max_size=8), st.lists(FLOATS, max_size=7), FLOATS)
def test_params_from_any_numbers(alpha: list, beta: list, phi: list, omega: float) -> None:
    p = typed(mtran.Params, alpha, beta, phi, omega)
    if p is not None:
        assert len(p.alpha) == 6 and all(math.isfinite(v) for v in p.alpha + p.beta + p.phi)


@SHORT
@given(st.one_of(st.text(max_size=200), st.sampled_from(["(", "(" * 5000, "\ufeff", "\x00"])))
def test_readers_of_random_text(text: str) -> None:
    typed(mtran.Scenario.from_ron, text)
    typed(mtran.Robot.from_ron, text)
    typed(mtran.State, text)


@SHORT
@given(st.sampled_from(["bounds", "start", "goal", "obstacles", "planner", "physics", "robot", "inputs"]),
       st.one_of(FLOATS, st.text(max_size=5), st.lists(FLOATS, max_size=4), st.none(),
                 st.dictionaries(st.sampled_from(["dt", "candidates", "threads", "seed", "bogus"]), FLOATS, max_size=3)))
def test_scenario_dicts_with_a_field_replaced(field: str, value: object) -> None:
    d = mtran.Scenario.load(SCENARIOS / "open_field.ron").to_dict()
    d[field] = value
    s = typed(mtran.Scenario.from_dict, d)
    if s is not None:
        typed(s.simulator)


@SHORT
@given(st.tuples(FLOATS, FLOATS, FLOATS), st.tuples(FLOATS, FLOATS, FLOATS), FLOATS)
def test_simulators_with_any_obstacle(center: tuple, size: tuple, yaw: float) -> None:
    o = typed(mtran.Obstacle, center, size, yaw)
    if o is not None:
        typed(mtran.Simulator, mtran.Robot.nine_module(), obstacles=[o], bounds=((-5, -5), (5, 5)))


@SHORT
@given(FLOATS, FLOATS, FLOATS, st.floats(min_value=-10, max_value=0.5) | st.sampled_from([math.nan, math.inf]))
def test_settle_and_rollout_with_any_pose_and_duration(sim, x: float, y: float, theta: float, seconds: float) -> None:  # type: ignore[no-untyped-def]
    typed(sim.settle, x, y, theta, seconds)
    typed(sim.initial_state, x, y, theta)


@SHORT
@given(st.lists(st.floats(min_value=-200, max_value=200), min_size=17, max_size=17),
       st.floats(min_value=-720, max_value=720))
def test_rollouts_of_any_parameters_are_valid_or_flagged(sim, settled, v: list, omega: float) -> None:  # type: ignore[no-untyped-def]
    p = typed(mtran.Params, v[:6], v[6:12], v[12:], omega)
    if p is not None:
        r = sim.rollout(settled, p, 0.2)
        assert r.valid or r.invalid in ("collision", "out_of_bounds", "tipped", "blow_up"), r.invalid


@SHORT
@given(st.integers(min_value=-(2**70), max_value=2**70), st.integers(min_value=-(2**70), max_value=2**70))
def test_input_set_indexing_and_sampling(index: int, k: int) -> None:
    s = mtran.InputSet.table1()
    typed(s.__getitem__, index)
    if abs(k) < 10_000:
        typed(s.sample, k, 1)


def test_plan_overrides_out_of_range_are_errors() -> None:
    s = mtran.Scenario.load(SCENARIOS / "open_field.ron")
    for kwargs, what in [({"threads": 100_000}, "threads"), ({"time_limit": math.nan}, "time_limit"),
                         ({"time_limit": 1e308}, "time_limit"), ({"max_iterations": 0}, "max_iterations")]:
        with pytest.raises(mtran.ScenarioError, match=what):
            mtran.plan(s, **kwargs)
    for kwargs in [{"seed": -1}, {"threads": -1}, {"seed": "1"}]:
        with pytest.raises((TypeError, OverflowError)):
            mtran.plan(s, **kwargs)
    json.dumps(s.to_dict())

import math
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from diffdrive.controllers import CartesianConfig, ParameterError, make_controller, registered
from diffdrive.law import command
from diffdrive.sim import Scenario, SimConfig, simulate


def test_law_values():
    c = make_controller("cartesian", k_s=0.4, k_theta=0.5)
    # goal straight ahead at 1 m: v = k_s d, omega = 0
    assert command(c, 0.0, [0, 0, 0], [1.0, 0.0], 0.01)[:2] == pytest.approx((0.4, 0.0))
    # goal at 90 degrees to the left: cos(e) = 0, omega = k_theta pi/2
    assert command(c, 0.0, [0, 0, 0], [0.0, 2.0], 0.01)[:2] == pytest.approx(
        (0.0, 0.5 * math.pi / 2), abs=1e-12
    )
    # goal behind: e wrapped to pi, v = -k_s d (reverses), omega = k_theta pi
    v, om = command(c, 0.0, [0, 0, 0], [-1.0, 0.0], 0.01)[:2]
    assert v == pytest.approx(-0.4)
    assert om == pytest.approx(0.5 * math.pi)


def test_heading_error_is_wrapped():
    # robot heading 3 rad, goal at bearing -3 rad: the short way is +0.283 rad, not -6 rad
    c = make_controller("cartesian", k_s=0.4, k_theta=1.0)
    _, om = command(c, 0.0, [0, 0, 3.0], [math.cos(-3.0), math.sin(-3.0)], 0.01)[:2]
    assert om == pytest.approx(2 * math.pi - 6.0)


def test_heading_error_left_unwrapped_as_listing_a4():
    # Same pose and goal as above with the switch off: e = -3 - 3 = -6 rad taken as it is,
    # so omega = k_theta * (-6) and v = k_s d cos(-6) (d = 1 m).
    c = make_controller("cartesian", k_s=0.4, k_theta=1.0, wrap_heading_error=False)
    v, om = command(c, 0.0, [0, 0, 3.0], [math.cos(-3.0), math.sin(-3.0)], 0.01)[:2]
    assert om == pytest.approx(-6.0)
    assert v == pytest.approx(0.4 * math.cos(-6.0))
    with pytest.raises(ParameterError, match="wrap_heading_error"):
        CartesianConfig(wrap_heading_error=1)  # type: ignore[arg-type]
    # the six numbers the C twin reads keep their offsets; the switch is packed last
    assert list(CartesianConfig(k_s=0.3, k_theta=0.9).pack()) == [
        0.3,
        0.9,
        math.inf,
        math.inf,
        0.0,
        1e-3,
        1.0,
    ]


def test_near_goal_singular_region_and_stop_radius():
    c = make_controller("cartesian", k_s=0.5, k_theta=1.0, singular_radius=0.01, stop_radius=0.002)
    # inside the singular radius: stopped, whatever the bearing (eqs 4.28-4.29's v = k_s d
    # would carry the robot out of the radius again and round the goal)
    v, om = command(c, 0.0, [0, 0, 0], [0.0, 0.005], 0.01)[:2]
    assert (v, om) == (0.0, 0.0)
    assert command(c, 0.0, [0, 0, 0], [0.001, 0.0], 0.01)[:2] == (0.0, 0.0)


def test_limits_saturate():
    c = make_controller("cartesian", k_s=1.0, k_theta=2.0, v_max=0.1, omega_max=0.5)
    v, om = command(c, 0.0, [0, 0, 0], [0.0, 5.0], 0.01)[:2]
    assert om == 0.5
    v, om = command(c, 0.0, [0, 0, 0], [5.0, 0.0], 0.01)[:2]
    assert v == 0.1


def test_unstable_gains_warn_naming_the_condition():
    with pytest.warns(RuntimeWarning, match=r"k_theta > k_s > 0"):
        CartesianConfig(k_s=0.7, k_theta=0.4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        CartesianConfig(k_s=0.3, k_theta=0.4)


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"k_s": 0.0}, "k_s"),
        ({"k_theta": -1.0}, "k_theta"),
        ({"v_max": 0.0}, "v_max"),
        ({"stop_radius": -0.1}, "stop_radius"),
        ({"k_s": "fast"}, "k_s"),
    ],
)
def test_bad_parameters(params, match):
    with pytest.raises(ParameterError, match=match):
        make_controller("cartesian", **params)


def test_registry_lists_and_rejects():
    assert {"cartesian", "constant"} <= set(registered())
    with pytest.raises(ParameterError, match="did you mean 'cartesian'"):
        make_controller("cartesain")


def test_reset_keeps_gains():
    c = make_controller("cartesian", k_s=0.3, k_theta=0.9)
    c.state[:] = 5.0
    c.reset()
    assert not c.state.any()
    assert c.config.k_s == 0.3


@settings(
    max_examples=120, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(
    x=st.floats(-2.0, 2.0),
    y=st.floats(-2.0, 2.0),
    theta=st.floats(-math.pi, math.pi),
    k_s=st.floats(0.05, 1.0),
    ratio=st.floats(1.05, 5.0),
)
def test_stable_gains_reach_the_goal_from_anywhere_within_2m(x, y, theta, k_s, ratio):
    # eq 4.33: k_theta > k_s > 0 is the stability region; the slowest mode decays as
    # exp(-k_s t), so 2 m -> 1 cm takes ln(200)/k_s <= 106 s at k_s = 0.05
    c = make_controller("cartesian", k_s=k_s, k_theta=k_s * ratio)
    sc = Scenario(c, start=(x, y, theta), goal=(0.0, 0.0), sim=SimConfig(duration=150.0, dt=0.002))
    tr = simulate(sc, record=False)
    assert tr.reached_goal, tr.summary()

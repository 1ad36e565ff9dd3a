import math
import re
import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from diffdrive.angles import wrap_to_pi
from diffdrive.controllers import ParameterError, make_controller
from diffdrive.controllers.astolfi import ASTOLFI_MODES
from diffdrive.law import command

K = {"k_rho": 0.5, "k_alpha": 1.5, "k_beta": -0.5}  # linearisation (s + 0.5)^3
DT = 0.01


@pytest.mark.parametrize(
    ("gains", "condition"),
    [
        ({"k_rho": 0.0, "k_alpha": 1.0, "k_beta": -0.5}, "k_rho must be > 0"),
        ({"k_rho": 0.5, "k_alpha": 1.5, "k_beta": 0.1}, "k_beta must be < 0"),
        ({"k_rho": 0.5, "k_alpha": 0.5, "k_beta": -0.1}, "k_alpha - k_rho > 0"),
    ],
)
def test_stability_conditions_are_checked_at_construction(gains, condition):
    with pytest.raises(ParameterError, match=re.escape(condition)):
        make_controller("astolfi", **gains)


def test_strong_stability_condition_warns():
    # 2 + 5/3 (-1) - 2/pi = -0.30 < 0, though the local conditions hold
    with pytest.warns(RuntimeWarning, match=re.escape("k_alpha + 5/3 k_beta - 2/pi k_rho > 0")):
        make_controller("astolfi", k_rho=1.0, k_alpha=2.0, k_beta=-1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        make_controller("astolfi", **K)  # 1.5 - 0.833 - 0.318 = 0.35 > 0


def test_law_values():
    c = make_controller("astolfi", **K)
    # goal 1 m ahead, same heading: alpha = beta = 0
    assert command(c, 0.0, [0, 0, 0], [1.0, 0.0, 0.0], DT)[:2] == pytest.approx((0.5, 0.0))
    # goal 1 m to the left with heading 0: alpha = pi/2 (forwards, the closed end of the
    # range), beta = -pi/2: omega = 1.5 pi/2 + (-0.5)(-pi/2) = pi
    c.reset()
    v, om = command(c, 0.0, [0, 0, 0], [0.0, 1.0, 0.0], DT)[:2]
    assert (v, om) == pytest.approx((0.5, math.pi))
    assert c.state[0] == 1.0


def test_goal_behind_is_reached_backwards_on_a_straight_line(closed_loop):
    # goal 1 m behind with the robot's heading: alpha = pi -> reverse; in the turned frame
    # alpha = beta = 0, so omega = 0 and rho_{k+1} = (1 - k_rho dt) rho_k
    c = make_controller("astolfi", **K)
    v, om = command(c, 0.0, [0, 0, 0], [-1.0, 0.0, 0.0], DT)[:2]
    assert (v, om) == pytest.approx((-0.5, 0.0))
    assert ASTOLFI_MODES[int(c.state[-1])] == "reverse"
    out = closed_loop(c, (0.0, 0.0, 0.0), (-1.0, 0.0, 0.0), DT, 300)
    rho = out[:, 0] + 1.0
    np.testing.assert_allclose(rho, (1 - 0.5 * DT) ** np.arange(301), rtol=1e-12)
    assert np.all(out[:-1, 3] < 0)
    assert np.all(out[:, 2] == 0.0)


@settings(derandomize=True, max_examples=100, deadline=None)
@given(
    x=st.floats(-2.0, 2.0),
    y=st.floats(-2.0, 2.0),
    theta=st.floats(-math.pi, math.pi),
)
def test_direction_follows_alpha_and_is_kept(closed_loop, x, y, theta):
    # alpha in (-pi/2, pi/2] -> forwards, else backwards; with strongly stable gains alpha
    # stays in its half-plane, so the sign of v never changes on the way
    assume(math.hypot(x, y) > 1e-3)
    alpha = wrap_to_pi(math.atan2(-y, -x) - theta)
    forward = -math.pi / 2 < alpha <= math.pi / 2
    c = make_controller("astolfi", **K)
    out = closed_loop(c, (x, y, theta), (0.0, 0.0, 0.0), DT, 1000)
    v = out[:-1, 3]
    moving = np.abs(v) > 1e-9
    assert np.all(v[moving] > 0) if forward else np.all(v[moving] < 0)


def test_goal_without_heading_ignores_beta():
    c = make_controller("astolfi", **K)
    # goal to the left, no heading: beta = 0, omega = k_alpha alpha = 1.5 pi/2
    assert command(c, 0.0, [0, 0, 0], [0.0, 1.0], DT)[:2] == pytest.approx((0.5, 0.75 * math.pi))


def test_final_turn_and_limits():
    c = make_controller("astolfi", **K, singular_radius=0.01, v_max=0.1, omega_max=0.3)
    v, om = command(c, 0.0, [0, 0, 0], [0.005, 0.0, 0.2], DT)[:2]
    # inside the singular radius: v = k_rho d, omega = (k_alpha - k_rho) * 0.2
    assert (v, om) == pytest.approx((0.0025, 0.2))
    v, om = command(c, 0.0, [0, 0, 0], [-2.0, 1.0, 3.0], DT)[:2]
    assert abs(v) == pytest.approx(0.1)
    assert abs(om) <= 0.3


def test_the_singular_radius_is_inside():
    # "inside" includes the circle itself: a goal exactly singular_radius = 0.5 m ahead (rho
    # is exactly 0.5 in floats) takes the final turn, v = k_rho rho = 0.25 and
    # omega = (k_alpha - k_rho) 0.2 = 0.2, not the polar law (alpha = 0, beta = 0.2:
    # omega = k_beta beta = -0.1)
    c = make_controller("astolfi", **K, singular_radius=0.5, v_max=1.0, omega_max=1.0)
    out = command(c, 0.0, [0, 0, 0], [0.5, 0.0, 0.2], DT)
    assert out[:2] == pytest.approx((0.25, 0.2))
    assert ASTOLFI_MODES[out[2]] == "final-turn"


coord = st.floats(-2.0, 2.0, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


@settings(derandomize=True, max_examples=300, deadline=None)
@given(x=coord, y=coord, theta=angle, goal_theta=angle)
def test_reaches_pose_from_anywhere(closed_loop, x, y, theta, goal_theta):
    # linearisation (s + 0.5)^3: errors decay like t^2 exp(-0.5 t); after 40 s that is ~3e-6
    # of the start, far inside 1 cm and 2 degrees
    c = make_controller("astolfi", **K)
    out = closed_loop(c, (x, y, theta), (0.0, 0.0, goal_theta), DT, 4000)
    xf, yf, thf = out[-1, :3]
    assert math.hypot(xf, yf) < 0.01
    assert abs(wrap_to_pi(thf - goal_theta)) < math.radians(2.0)

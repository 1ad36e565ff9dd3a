import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from diffdrive.angles import wrap_to_pi
from diffdrive.controllers import ParameterError, make_controller
from diffdrive.controllers.posture import POSTURE_MODES
from diffdrive.law import command

K_S, K_THETA = 0.5, 1.5  # well damped: s^2 + s + 0.75, roots -0.5 +- 0.71j
DT = 0.01


def reference_law(pose, goal, k_s, k_theta):
    """Eqs 4.34-4.44 written out, with the distance of 4.34 and sin in y_t (forward mode)."""
    x, y, th = pose
    gx, gy, gth = goal
    d = math.hypot(gx - x, gy - y)
    beta = math.atan2(gy - y, gx - x)
    x_t = x + d * math.cos(2 * beta - gth)
    y_t = y + d * math.sin(2 * beta - gth)
    e_theta = wrap_to_pi(math.atan2(y_t - y, x_t - x) - th)
    return k_s * d * math.cos(e_theta), k_theta * e_theta


@pytest.mark.parametrize(
    ("pose", "goal"),
    [
        ((0.0, 0.0, 0.0), (1.0, 1.0, 0.0)),
        ((-0.3, 0.2, 2.0), (1.0, -0.5, 1.0)),
        ((1.5, -1.0, -2.5), (0.0, 0.0, 2.0)),
        ((0.0, -1.0, 1.0), (0.5, 0.5, 1.2)),
    ],
)
def test_matches_running_reference_equations(pose, goal):
    # all these poses are behind the goal (|alpha_d| <= pi/2): the controller drives forwards
    alpha_d = wrap_to_pi(math.atan2(goal[1] - pose[1], goal[0] - pose[0]) - goal[2])
    assert abs(alpha_d) <= math.pi / 2
    c = make_controller("posture", k_s=K_S, k_theta=K_THETA)
    v, om = command(c, 0.0, pose, goal, DT)[:2]
    assert c.state[0] == 1.0
    assert (v, om) == pytest.approx(reference_law(pose, goal, K_S, K_THETA), abs=1e-12)


def test_reverse_mode_flips_only_the_speed():
    # ahead of the goal (alpha_d = 2.15 rad): the law for the robot turned by pi has the
    # same e_theta, so omega is unchanged and v changes sign
    pose, goal = (1.5, -1.0, -2.5), (0.0, 0.0, 0.4)
    c = make_controller("posture", k_s=K_S, k_theta=K_THETA)
    v, om = command(c, 0.0, pose, goal, DT)[:2]
    v_fwd, om_fwd = reference_law(pose, goal, K_S, K_THETA)
    assert c.state[0] == -1.0
    assert (v, om) == pytest.approx((-v_fwd, om_fwd), abs=1e-12)


def test_value_at_a_hand_worked_pose():
    # robot at the origin facing +x, goal (1, 1) with heading 0: beta = pi/4, alpha_d = pi/4,
    # reference at (0, sqrt 2) (the sketch's cos-for-sin would put it at (0, 0)),
    # e_theta = pi/2: v = k_s sqrt(2) cos(pi/2) = 0, omega = k_theta pi/2
    c = make_controller("posture", k_s=K_S, k_theta=K_THETA)
    v, om = command(c, 0.0, [0, 0, 0], [1.0, 1.0, 0.0], DT)[:2]
    assert v == pytest.approx(0.0, abs=1e-12)
    assert om == pytest.approx(K_THETA * math.pi / 2)


def test_on_the_approach_line_the_distance_decays_geometrically(closed_loop):
    # start 1 m behind the goal on its approach line, facing it: alpha = alpha_d = 0, so
    # omega = 0 and v = k_s d; with the exact-arc step d_{k+1} = (1 - k_s dt) d_k
    c = make_controller("posture", k_s=K_S, k_theta=K_THETA)
    out = closed_loop(c, (-1.0, 0.0, 0.0), (0.0, 0.0, 0.0), DT, 200)
    d = -out[:, 0]
    expected = (1 - K_S * DT) ** np.arange(201)
    np.testing.assert_allclose(d, expected, rtol=1e-12)
    assert np.all(out[:, 1] == 0.0)
    assert np.all(out[:, 2] == 0.0)


def test_robot_ahead_of_goal_reverses_into_it(closed_loop):
    # at (2, 0) facing +x with goal (0, 0, 0): alpha_d = pi, so the controller backs up
    c = make_controller("posture", k_s=K_S, k_theta=K_THETA)
    v, om = command(c, 0.0, [2.0, 0.0, 0.0], [0.0, 0.0, 0.0], DT)[:2]
    assert (v, om) == pytest.approx((-K_S * 2.0, 0.0))
    assert POSTURE_MODES[int(c.state[-1])] == "reverse"
    out = closed_loop(c, (2.0, 0.0, 0.0), (0.0, 0.0, 0.0), DT, 200)
    np.testing.assert_allclose(out[:, 0], 2.0 * (1 - K_S * DT) ** np.arange(201), rtol=1e-12)


def test_forward_only_law_runs_away_on_the_ray_ahead_of_goal(closed_loop):
    # the thesis law without reversing: the ray ahead of the goal is invariant and there
    # d' = +k_s d, so d_k = 2 (1 + k_s dt)^k: after 2 s d = 2 * 1.005^200 = 5.43 m
    c = make_controller("posture", k_s=K_S, k_theta=K_THETA, allow_reverse=False)
    out = closed_loop(c, (2.0, 0.0, 0.0), (0.0, 0.0, 0.0), DT, 200)
    np.testing.assert_allclose(out[:, 0], 2.0 * (1 + K_S * DT) ** np.arange(201), rtol=1e-12)
    assert out[-1, 0] > 5.4


def test_goal_without_heading_is_the_cartesian_law():
    p = make_controller("posture", k_s=K_S, k_theta=K_THETA, singular_radius=1e-3)
    c = make_controller("cartesian", k_s=K_S, k_theta=K_THETA, singular_radius=1e-3)
    rng = np.random.default_rng(4)
    for pose in rng.uniform(-2, 2, size=(50, 3)):
        p.reset()
        assert command(p, 0.0, pose, [0.3, -0.1], DT)[:2] == pytest.approx(
            command(c, 0.0, pose, [0.3, -0.1], DT)[:2]
        )


def test_singular_region_turns_onto_goal_heading_and_stop_radius():
    c = make_controller("posture", k_s=K_S, k_theta=K_THETA, singular_radius=0.01)
    # 5 mm straight ahead, heading error pi/2: v = k_s d cos 0, omega = k_theta pi/2 (4.45-4.46)
    v, om = command(c, 0.0, [0.0, 0.0, 0.0], [0.005, 0.0, math.pi / 2], DT)[:2]
    assert (v, om) == pytest.approx((K_S * 0.005, K_THETA * math.pi / 2))
    assert POSTURE_MODES[int(c.state[-1])] == "final-turn"
    # goal 5 mm behind: the projected speed is negative, never driving away
    v, _ = command(c, 0.0, [0.0, 0.0, 0.0], [-0.005, 0.0, 0.0], DT)[:2]
    assert v == pytest.approx(-K_S * 0.005)
    s = make_controller("posture", k_s=K_S, k_theta=K_THETA, stop_radius=0.04)
    assert command(s, 0.0, [0.0, 0.0, 0.0], [0.03, 0.0, 1.0], DT)[:2] == (0.0, 0.0)


def test_limits_saturate():
    c = make_controller("posture", k_s=K_S, k_theta=K_THETA, v_max=0.1, omega_max=0.2)
    v, om = command(c, 0.0, [0, 0, 0], [-2.0, 0.5, 2.0], DT)[:2]
    assert abs(v) <= 0.1
    assert abs(om) == pytest.approx(0.2)


def test_unstable_gains_warn_with_the_condition():
    with pytest.warns(RuntimeWarning, match=r"k_theta > k_s > 0 of eq 4\.53"):
        make_controller("posture", k_s=0.5, k_theta=0.4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        make_controller("posture", k_s=0.4, k_theta=0.5)


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"k_s": 0.0}, "k_s"),
        ({"k_theta": -1.0}, "k_theta"),
        ({"allow_reverse": 1}, "allow_reverse"),
        ({"v_max": 0.0}, "v_max"),
        ({"ks": 0.3}, "did you mean 'k_s'"),
    ],
)
def test_bad_parameters(params, match):
    with pytest.raises(ParameterError, match=match):
        make_controller("posture", **params)


coord = st.floats(-2.0, 2.0, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


@settings(derandomize=True, max_examples=300, deadline=None)
@given(x=coord, y=coord, theta=angle, goal_theta=angle)
def test_reaches_pose_from_anywhere(closed_loop, x, y, theta, goal_theta):
    # error dynamics decay like exp(-0.5 t) (d at rate k_s, angles at the real part -0.5):
    # from <= 2.9 m, 40 s leaves ~1e-8 m; the tolerance is 1 cm and 2 degrees
    c = make_controller("posture", k_s=K_S, k_theta=K_THETA)
    out = closed_loop(c, (x, y, theta), (0.0, 0.0, goal_theta), DT, 4000)
    xf, yf, thf = out[-1, :3]
    assert math.hypot(xf, yf) < 0.01
    assert abs(wrap_to_pi(thf - goal_theta)) < math.radians(2.0)

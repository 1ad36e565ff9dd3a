import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from diffdrive.controllers import ParameterError, make_controller
from diffdrive.law import command

# the thesis's square (Fig 4.29: 100 x 100 cm, look-ahead 10 cm), in metres, closed
SQUARE = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
LOOKAHEAD = 0.1
DT = 0.01


def first_pass_steps(out, waypoints, radius):
    """Step at which the robot is first within ``radius`` of each waypoint, in order."""
    w = np.asarray(waypoints)
    d = np.hypot(out[:, 0, None] - w[:, 0], out[:, 1, None] - w[:, 1])
    steps, k0 = [], 0
    for j in range(len(waypoints)):
        inside = np.nonzero(d[k0:, j] < radius)[0]
        steps.append(k0 + int(inside[0]) if inside.size else None)
        k0 = steps[-1] if steps[-1] is not None else k0
    return steps


def test_path_switches_goal_inside_the_lookahead():
    c = make_controller("path", waypoints=SQUARE, lookahead=LOOKAHEAD, k_s=0.2, k_theta=1.0)
    # at the start (on waypoint 0) the goal is already waypoint 1, 1 m straight ahead
    assert command(c, 0.0, [0.0, 0.0, 0.0], [9.0, 9.0], DT)[:2] == pytest.approx((0.2, 0.0))
    assert c.state[0] == 1.0
    assert c.state[-1] == 1.0  # the waypoint index is the mode code
    # 0.11 m short of waypoint 1: still driving at it, v = k_s d
    assert command(c, 0.0, [0.89, 0.0, 0.0], [9.0, 9.0], DT)[:2] == pytest.approx((0.2 * 0.11, 0.0))
    # 0.09 m short: waypoint 2 (1, 1) is the goal, 0.91 m to the left
    v, om = command(c, 0.0, [0.91, 0.0, 0.0], [9.0, 9.0], DT)[:2]
    beta = math.atan2(1.0, 0.09)
    assert c.state[0] == 2.0
    assert (v, om) == pytest.approx((0.2 * math.hypot(0.09, 1.0) * math.cos(beta), beta))
    # index never goes back, even far from the path
    command(c, 0.0, [5.0, 5.0, 0.0], [0, 0], DT)[:2]
    assert c.state[0] == 2.0


def test_path_validation():
    with pytest.raises(ParameterError, match="missing parameter"):
        make_controller("path")
    with pytest.raises(ParameterError, match="at least one"):
        make_controller("path", waypoints=[])
    with pytest.raises(ParameterError, match=r"waypoints\[1\]"):
        make_controller("path", waypoints=[[0, 0], [1, 2, 3]])
    with pytest.raises(ParameterError, match=r"waypoints\[0\] must be finite"):
        make_controller("path", waypoints=[[math.nan, 0]])
    with pytest.raises(ParameterError, match="smaller than lookahead"):
        make_controller("path", waypoints=SQUARE, lookahead=0.05, stop_radius=0.05)
    with pytest.warns(RuntimeWarning, match=r"eq 4\.33"):
        make_controller("path", waypoints=SQUARE, k_s=0.5, k_theta=0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        c = make_controller("path", waypoints=np.array(SQUARE))
    assert c.config.waypoints[2] == (1.0, 1.0)


def test_pure_pursuit_curvature_to_the_lookahead_point():
    c = make_controller("pure_pursuit", waypoints=[[0, 0], [2, 0]], lookahead=0.2, speed=0.1)
    command(c, 0.0, [0.0, 0.0, 0.0], [0, 0], DT)[:2]  # passes waypoint 0
    c.reset()
    command(c, 0.0, [0.0, 0.05, 0.0], [0, 0], DT)[:2]
    # 0.05 m left of the segment, heading along it: the target is (x + sqrt(L^2 - h^2), 0),
    # sin(alpha) = -h / L, so omega = 2 v sin(alpha) / L = -2 v h / L^2 = -0.25
    v, om = command(c, 0.0, [0.5, 0.05, 0.0], [0, 0], DT)[:2]
    assert (v, om) == pytest.approx((0.1, -2 * 0.1 * 0.05 / 0.2**2))
    # on the segment, heading along it: straight on
    assert command(c, 0.0, [0.6, 0.0, 0.0], [0, 0], DT)[:2] == pytest.approx((0.1, 0.0))
    # target behind: turn on the spot, omega = k_theta alpha = 1.0 * pi
    v, om = command(c, 0.0, [0.6, 0.0, math.pi], [0, 0], DT)[:2]
    assert v == 0.0
    assert abs(om) == pytest.approx(math.pi)


def test_pure_pursuit_final_approach_slows_to_a_stop():
    c = make_controller("pure_pursuit", waypoints=[[0, 0], [2, 0]], lookahead=0.2, speed=0.1)
    command(c, 0.0, [0.0, 0.0, 0.0], [0, 0], DT)[:2]
    command(c, 0.0, [1.95, 0.0, 0.0], [0, 0], DT)[:2]  # end within the look-ahead: final approach
    assert c.state[0] == 2.0
    # v = min(speed, k_s l) = 0.4 * 0.05
    assert command(c, 0.0, [1.95, 0.0, 0.0], [0, 0], DT)[:2] == pytest.approx((0.02, 0.0))
    s = make_controller("pure_pursuit", waypoints=[[0, 0], [2, 0]], lookahead=0.2, stop_radius=0.06)
    command(s, 0.0, [0.0, 0.0, 0.0], [0, 0], DT)[:2]
    assert command(s, 0.0, [1.95, 0.0, 0.0], [0, 0], DT)[:2] == (0.0, 0.0)


coord = st.floats(-2.0, 2.0, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


@settings(derandomize=True, max_examples=60, deadline=None)
@given(x=coord, y=coord, theta=angle)
def test_path_passes_every_corner_within_lookahead(closed_loop, x, y, theta):
    # thesis gains; each leg of 1 m takes ln(1 / 0.1) / k_s = 11.5 s plus the turn, the way in
    # from <= 2.9 m about 17 s, and the end ln(0.1 / 0.005) / 0.2 = 15 s: 120 s is ample
    c = make_controller("path", waypoints=SQUARE, lookahead=LOOKAHEAD, k_s=0.2, k_theta=1.0)
    out = closed_loop(c, (x, y, theta), (0.0, 0.0), DT, 12000)
    steps = first_pass_steps(out, SQUARE, LOOKAHEAD)
    assert all(s is not None for s in steps), steps
    assert steps == sorted(steps)
    assert math.hypot(out[-1, 0], out[-1, 1]) < 0.01
    assert c.state[0] == len(SQUARE) - 1


@settings(derandomize=True, max_examples=60, deadline=None)
@given(x=coord, y=coord, theta=angle)
def test_pure_pursuit_passes_every_corner_within_lookahead(closed_loop, x, y, theta):
    # 0.1 m/s over the <= 2.9 m way in, the 4 m square and the final approach: < 90 s
    c = make_controller("pure_pursuit", waypoints=SQUARE, lookahead=LOOKAHEAD, speed=0.1)
    out = closed_loop(c, (x, y, theta), (0.0, 0.0), DT, 9000)
    steps = first_pass_steps(out, SQUARE, LOOKAHEAD)
    assert all(s is not None for s in steps), steps
    assert steps == sorted(steps)
    assert math.hypot(out[-1, 0], out[-1, 1]) < 0.01
    # once on the square the robot keeps close to it: within the look-ahead of the polyline
    on_square = out[steps[1] :, :2]
    dist = np.min([segment_distance(on_square, SQUARE[i], SQUARE[i + 1]) for i in range(4)], axis=0)
    assert dist.max() < LOOKAHEAD


def segment_distance(points, a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    t = np.clip(((points - a) @ (b - a)) / np.dot(b - a, b - a), 0.0, 1.0)
    return np.hypot(*(points - (a + t[:, None] * (b - a))).T)

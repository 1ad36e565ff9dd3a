"""Every stabilising law comes to rest at its goal: no circling, no creeping.

Arrival is the first time the robot is within 1 mm of the goal (and 0.01 rad of its heading
when it has one). From there a law that converges has little left to travel: near the goal
the distance decays at least at the rate k_s (0.4 /s for these defaults) or the law has
stopped, so 10 s later under 1 mm * exp(-4) = 0.02 mm remains. Over the following 100 s the
heading may then change by less than 0.01 rad and the position by less than 0.1 mm. The
thesis's own singular branch (v = k_s d, omega = 0 inside 1 mm) fails both: the robot
circles the goal at about 1 mm and its heading turns by tens of radians in 100 s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from diffdrive.registry import make_controller
from diffdrive.robot import Robot
from diffdrive.sim import Scenario, SimConfig, simulate

CASES = [
    ("cartesian", {}, (1.0, 1.0)),
    ("cartesian", {"k_s": 0.3, "k_theta": 1.5}, (-0.5, 0.8)),
    ("posture", {}, (1.0, 1.0, math.pi / 2)),
    ("posture", {}, (-0.6, 0.4, -2.0)),
    ("astolfi", {}, (1.0, 1.0, math.pi / 2)),
    ("astolfi", {}, (0.7, -0.9, 3.0)),
    ("path", {"waypoints": [[1.0, 0.0], [1.0, 1.0]]}, (1.0, 1.0)),
]


@pytest.mark.parametrize(("name", "params", "goal"), CASES)
def test_law_rests_at_its_goal(name, params, goal):
    # the laws' own behaviour at the goal: the ideal unicycle, no motor speed limit
    ideal = Robot(max_wheel_speed=math.inf)
    sc = Scenario(make_controller(name, **params), start=(0.0, 0.0, 0.3), goal=goal, robot=ideal)
    sim = SimConfig(dt=0.01, duration=300.0, integrator="arc", stop_at_goal=False)
    traj = simulate(sc.replace(sim=sim))
    p, t = traj.pose, traj.time
    arrived = np.hypot(p[:, 0] - goal[0], p[:, 1] - goal[1]) <= 1e-3
    if len(goal) == 3:
        arrived &= np.abs((p[:, 2] - goal[2] + math.pi) % (2 * math.pi) - math.pi) <= 0.01
    assert arrived.any(), f"{name} never came within 1 mm of {goal}"
    t0 = t[int(np.argmax(arrived))] + 10.0
    assert t0 + 100.0 <= t[-1], "the run must go on for 100 s after settling"
    window = p[(t >= t0) & (t <= t0 + 100.0)]
    heading_change = float(np.ptp(window[:, 2]))
    drift = float(np.max(np.hypot(window[:, 0] - window[0, 0], window[:, 1] - window[0, 1])))
    assert heading_change < 0.01, f"{name}: heading turned {heading_change:.3g} rad at rest"
    assert drift < 1e-4, f"{name}: drifted {drift * 1e3:.3g} mm at rest"

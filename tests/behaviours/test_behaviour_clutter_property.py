"""Property: over 200 seeded clutter worlds with a free path, the behaviours that claim safety
never collide; the reach rates are reported."""

import itertools
import math

import numpy as np

from diffdrive.behaviours import BEHAVIOURS, SAFE_BEHAVIOURS
from diffdrive.compare import clutter_world, has_free_path
from diffdrive.controllers import make_controller
from diffdrive.robot import Robot
from diffdrive.sensors import Nearest
from diffdrive.sim import Scenario, SimConfig, simulate_batch
from diffdrive.world import World

SEEDS = range(200)
SIM = SimConfig(dt=0.005, control_period=0.01, duration=25.0, goal_tolerance=0.03)
#: Chapter 5's kinematic robot, as its figures run it: no wheel-speed limit (the reach rates
#: below are for that robot; the motor's top speed would need a longer run)
CH5_ROBOT = Robot(max_wheel_speed=math.inf)


def test_safe_behaviours_never_collide_in_seeded_clutter(record_property):
    names = list(SAFE_BEHAVIOURS)
    assert "blending" in names  # safe since the period guard
    controllers = [make_controller(n) for n in names]
    collisions = dict.fromkeys(names, 0)
    reached = dict.fromkeys(names, 0)
    radius = Robot().footprint_radius
    for seed in SEEDS:
        w = clutter_world(seed, length=1.2, width=0.9, count=7)
        world = World.from_spec(w["obstacles"], bounds=w["bounds"])
        if seed % 20 == 0:  # the generator's guarantee, checked on a sample
            assert has_free_path(world, w["start"], w["goal"], radius)
        runs = [
            Scenario(
                c,
                start=w["start"],
                goal=w["goal"],
                obstacles=tuple(w["obstacles"]),
                bounds=tuple(w["bounds"]),
                sensors=(Nearest(),),
                robot=CH5_ROBOT,
                sim=SIM,
                world=world,
            )
            for c in controllers
        ]
        for name, traj in zip(names, simulate_batch(runs, record=False), strict=True):
            collisions[name] += traj.collided
            reached[name] += traj.reached_goal
    rates = {n: reached[n] / len(SEEDS) for n in names}
    record_property("reach_rates", rates)
    print("reach rates over", len(SEEDS), "clutter worlds:", rates)
    for name in SAFE_BEHAVIOURS:
        assert collisions[name] == 0, name
    # the goal seekers get through most worlds; avoid alone never seeks the goal
    for name in ("switching", "boundary_following", "vfh", "bug2"):
        assert rates[name] > 0.6, (name, rates[name])
    assert rates["avoid"] == 0.0
    assert set(SAFE_BEHAVIOURS) < set(BEHAVIOURS)


def test_clutter_worlds_are_seeded_and_keep_their_path_free():
    a, b = clutter_world(11), clutter_world(11)
    assert a == b
    assert a != clutter_world(12)
    world = World.from_spec(a["obstacles"], bounds=a["bounds"])
    from diffdrive.world import distance

    path = np.array(a["path"])
    pts = np.concatenate([np.linspace(p, q, 50) for p, q in itertools.pairwise(path)])
    assert np.min(distance(world, pts)) >= 0.1 - 1e-6


def test_has_free_path_sees_a_blocked_world():
    wall = World.from_spec([{"segment": [[0.5, -2.0], [0.5, 2.0]]}], bounds=[-1, -1, 2, 1])
    assert not has_free_path(wall, [0.0, 0.0], [1.0, 0.0], 0.06)
    gap = World.from_spec([{"segment": [[0.5, -2.0], [0.5, 0.5]]}], bounds=[-1, -1, 2, 1])
    assert has_free_path(gap, [0.0, 0.0], [1.0, 0.0], 0.06)

"""The avoiding behaviours never collide: 100 seeded random cluttered worlds.

The worlds are the first 100 of ``bench/bench_avoidance.py`` (seed 2026: a 4 m box with
circles, segments and convex polygons, start and goal free and joined by a free path for the
robot's disc). Before the period guard (:func:`diffdrive.behaviours.common.guard_period`)
``blending`` collided in world 99 and ``vfh`` in worlds 11, 61, 78, 87 and 92 of these, each
wedged between two obstacles that the nearest-point sensor saw one at a time.
"""

import importlib.util
import sys
from pathlib import Path

import pytest

from diffdrive.registry import make_controller
from diffdrive.robot import Robot
from diffdrive.sensors import sensor_from_spec
from diffdrive.sim import Scenario, SimConfig, simulate_batch
from diffdrive.world import World

BENCH = Path(__file__).resolve().parents[2] / "bench"
AVOIDING = ("switching", "blending", "boundary_following", "bug2", "vfh")


def _bench():
    sys.path.insert(0, str(BENCH))  # bench_avoidance imports its sibling ``results``
    try:
        spec = importlib.util.spec_from_file_location(
            "bench_avoidance", BENCH / "bench_avoidance.py"
        )
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    finally:
        sys.path.remove(str(BENCH))
    return module


@pytest.fixture(scope="module")
def outcomes():
    bench = _bench()
    robot = Robot()
    box = (0.0, 0.0, bench.SIDE, bench.SIDE)
    sim = SimConfig(dt=0.01, duration=bench.DURATION, integrator="arc")
    sensors = (sensor_from_spec({"type": "nearest"}),)
    names = ("go_to_goal", *AVOIDING)
    controllers = [make_controller(n) for n in names]
    collided = {n: [] for n in names}
    for i, (obstacles, start, goal) in enumerate(bench.worlds(100, 2026, robot.footprint_radius)):
        world = World.from_spec(obstacles, bounds=box)
        batch = [
            Scenario(
                c,
                start=start,
                goal=goal,
                robot=robot,
                sim=sim,
                obstacles=tuple(obstacles),
                bounds=box,
                sensors=sensors,
                world=world,
                name=f"world {i}",
            )
            for c in controllers
        ]
        for n, r in zip(names, simulate_batch(batch, record=False), strict=True):
            if r.status == "collided":
                collided[n].append(i)
    return collided


def test_the_worlds_are_cluttered(outcomes):
    # the blind go to goal drives into something in a good share of them (the benchmark:
    # 596 of 1,000), so the worlds do put obstacles in the way
    assert len(outcomes["go_to_goal"]) >= 30


@pytest.mark.parametrize("name", AVOIDING)
def test_no_avoiding_behaviour_collides(outcomes, name):
    assert outcomes[name] == []

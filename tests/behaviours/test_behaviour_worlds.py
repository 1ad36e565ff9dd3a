"""Behaviours in the packaged worlds: no collisions in the thesis's worlds, boundary following
through concave ones, and the same behaviours from real range sensors."""

import math

import pytest

from diffdrive.behaviours import BEHAVIOURS
from diffdrive.controllers import make_controller
from diffdrive.robot import Robot
from diffdrive.scenarios import load_scenario
from diffdrive.sensors import Ring, Ultrasonic
from diffdrive.sim import simulate, simulate_batch

THESIS_WORLDS = ("thesis/fig5.4", "thesis/fig5.7", "thesis/fig5.9")
# go_to_goal is blind: it drives into the wall by design
AVOIDERS = tuple(b for b in BEHAVIOURS if b != "go_to_goal")


@pytest.mark.parametrize("world", THESIS_WORLDS)
def test_packaged_thesis_scenario_reaches_the_goal_without_touching(world):
    traj = simulate(load_scenario(world))
    assert traj.status == "goal"
    assert traj.min_clearance > 0.0


@pytest.mark.parametrize("world", THESIS_WORLDS)
@pytest.mark.parametrize("robot", [Robot(), Robot(radius=0.02)], ids=["default", "thesis-disc"])
def test_no_behaviour_collides_in_the_thesis_worlds(world, robot):
    base = load_scenario(world)
    runs = [
        base.replace(controller=make_controller(b), robot=robot, world=base.world) for b in AVOIDERS
    ]
    for b, traj in zip(AVOIDERS, simulate_batch(runs, record=False), strict=True):
        assert not traj.collided, b
        assert traj.min_clearance > 0.0, b


def test_go_to_goal_alone_hits_the_wall():
    # the control case: without avoidance the straight line to the goal crosses the wall
    base = load_scenario("thesis/fig5.4")
    traj = simulate(base.replace(controller=make_controller("go_to_goal"), world=base.world))
    assert traj.collided


@pytest.mark.parametrize("world", ["worlds/u_trap", "thesis/fig5.9"])
@pytest.mark.parametrize("behaviour", ["boundary_following", "bug2"])
def test_boundary_following_reaches_the_goal_in_concave_worlds(world, behaviour):
    base = load_scenario(world)
    robot = Robot(max_wheel_speed=math.inf)  # Chapter 5's robot, as report/ch5.py runs it
    traj = simulate(
        base.replace(controller=make_controller(behaviour), robot=robot, world=base.world)
    )
    assert traj.status == "goal"
    assert traj.min_clearance > 0.0
    assert traj.mode_switches >= 2  # it did follow a boundary, and left it


def test_switching_is_trapped_by_the_u():
    base = load_scenario("worlds/u_trap")
    traj = simulate(base.replace(controller=make_controller("switching"), world=base.world))
    assert not traj.reached_goal
    assert not traj.collided
    assert traj.mode_switches > 20  # it chatters in the pocket


RING = (Ring(Ultrasonic(noise_std=0.002, dropout=0.0), count=16, radius=0.05),)


@pytest.mark.parametrize("behaviour", ["switching", "boundary_following", "vfh", "bug2"])
def test_behaviours_work_from_a_ring_of_ultrasonic_sensors(behaviour):
    base = load_scenario("thesis/fig5.4")
    sc = base.replace(
        controller=make_controller(behaviour), robot=Robot(), sensors=RING, world=base.world
    )
    traj = simulate(sc)
    assert traj.status == "goal"
    assert traj.min_clearance > 0.0
    assert traj.ranges.shape[1] == 16


def test_boundary_following_from_the_ring_in_the_u_trap():
    base = load_scenario("worlds/u_trap")
    sc = base.replace(controller=make_controller("boundary_following"), sensors=RING)
    traj = simulate(sc)
    assert traj.status == "goal"
    assert traj.min_clearance > 0.0


def test_odometry_feedback_still_avoids():
    from dataclasses import replace

    base = load_scenario("thesis/fig5.9")
    sc = base.replace(
        controller=make_controller("boundary_following"),
        robot=Robot(),
        sim=replace(base.sim, feedback="odometry"),
        world=base.world,
    )
    traj = simulate(sc)
    assert not traj.collided
    assert traj.final_distance < 0.1

"""The approach guard on the blend, and VFH refusing to run blind."""

import pytest

from diffdrive.controllers import make_controller
from diffdrive.params import ParameterError
from diffdrive.sensors import Nearest
from diffdrive.sim import Scenario, SimConfig, simulate

WALL = ({"segment": [[0.5, -0.5], [0.5, 0.5]]},)
SIM = SimConfig(dt=0.01, duration=20.0, integrator="arc")


def _run(**params):
    # gamma = 200 /m: sigma = 1 - exp(-200 d_o) is 0.9999 at 5 cm, so the goal term drives
    # the robot head-on at a wall that blocks the goal: only the guard can hold it off
    c = make_controller("blending", gamma=200.0, **params)
    sc = Scenario(c, start=(0.0, 0.0, 0.0), goal=(1.0, 0.0), obstacles=WALL, sensors=(Nearest(),))
    return simulate(sc.replace(sim=SIM))


def test_blending_guard_is_on_by_default_and_holds_the_robot_off_the_wall():
    assert _run(guard_distance=0.0).collided  # without it the robot hits the wall
    traj = _run()
    assert not traj.collided
    # the guard keeps the centre at guard_distance (0.075 m) from the nearest point, to
    # within one 10 ms step's travel at 0.15 m/s (1.5 mm); the footprint radius is 0.0595
    assert traj.min_clearance > 0.075 - 0.0595 - 0.0015


def test_vfh_refuses_to_run_blind():
    with pytest.raises(ParameterError, match="vfh needs range sensors"):
        Scenario(make_controller("vfh"), start=(0.0, 0.0, 0.0), goal=(1.0, 0.0), obstacles=WALL)
    Scenario(make_controller("vfh"), goal=(1.0, 0.0), obstacles=WALL, sensors=(Nearest(),))

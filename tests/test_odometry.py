import math

import numpy as np
import pytest

from diffdrive.controllers import make_controller
from diffdrive.odometry import odometry_update
from diffdrive.robot import Robot
from diffdrive.sim import Scenario, SimConfig, simulate

R, L, N = 0.019, 0.099, 20
MPT = 2 * math.pi * R / N  # metres per tick


@pytest.mark.parametrize("method", ["euler", "arc"])
def test_straight(method):
    pose = odometry_update([0.0, 0.0, math.pi / 2], [[10, 10]] * 3, R, L, N, method)
    assert pose[-1] == pytest.approx([0.0, 30 * MPT, math.pi / 2])


@pytest.mark.parametrize("method", ["euler", "arc"])
def test_rotation_in_place(method):
    # opposite ticks: no advance, turn by (s_r - s_l) / L = 2 n MPT / L
    pose = odometry_update([0.1, 0.2, 0.0], [-5, 5], R, L, N, method)
    assert pose == pytest.approx([0.1, 0.2, 10 * MPT / L])


def test_arc_sample_follows_the_circle():
    # one sample with n_l = 5, n_r = 15: ds = 10 MPT, dtheta = 10 MPT / L, radius ds/dtheta = L
    pose = odometry_update([0.0, 0.0, 0.0], [5, 15], R, L, N, "arc")
    dth = 10 * MPT / L
    assert pose == pytest.approx([L * math.sin(dth), L * (1 - math.cos(dth)), dth])
    euler = odometry_update([0.0, 0.0, 0.0], [5, 15], R, L, N, "euler")
    assert euler[1] == 0.0  # Euler moves along the old heading only


def test_many_small_samples_make_euler_approach_the_arc():
    ticks = np.tile([[1, 3]], (400, 1))
    arc = odometry_update([0, 0, 0], ticks, R, L, N, "arc")[-1]
    euler = odometry_update([0, 0, 0], ticks, R, L, N, "euler")[-1]
    coarse = odometry_update([0, 0, 0], [400, 1200], R, L, N, "arc")
    assert arc == pytest.approx(coarse, abs=1e-12)  # arcs compose exactly on a circle
    # Euler's error shrinks with the sample: half the ticks per sample, about half the error
    euler_coarse = odometry_update([0, 0, 0], np.tile([[2, 6]], (200, 1)), R, L, N, "euler")[-1]
    fine_err = np.linalg.norm(euler[:2] - arc[:2])
    coarse_err = np.linalg.norm(euler_coarse[:2] - arc[:2])
    assert 0 < fine_err < 0.6 * coarse_err


def test_odometry_error_shrinks_as_ticks_per_rev_grow():
    # the same closed-loop run, odometry fed back: finer encoders, smaller final odometry error
    errors = []
    for tpr in (20, 80, 320, 1280):
        sc = Scenario(
            make_controller("cartesian", k_s=0.4, k_theta=0.5),
            goal=(1.0, 1.0),
            robot=Robot(ticks_per_rev=tpr),
            sim=SimConfig(control_period=0.02, duration=60.0),
        )
        errors.append(simulate(sc).odometry_error)
    assert errors[0] > errors[1] > errors[2] > errors[3]
    assert errors[-1] < errors[0] / 10


def test_bad_input():
    with pytest.raises(ValueError, match="positive"):
        odometry_update([0, 0, 0], [1, 1], 0.0)
    with pytest.raises(ValueError, match="method"):
        odometry_update([0, 0, 0], [1, 1], method="midpoint")

import math

import numpy as np
import pytest

from diffdrive.kinematics import (
    twist_to_wheels,
    unicycle_step,
    wheel_matrix,
    wheels_to_twist,
)
from diffdrive.sim import SimConfig

R, L = 0.019, 0.099


@pytest.mark.parametrize("method", ["euler", "arc", "rk4"])
def test_straight_line(method):
    # omega = 0: every integrator is exact: x advances v dt along the heading
    pose = unicycle_step([1.0, 2.0, math.pi / 6], [0.5, 0.0], 2.0, method)
    assert pose == pytest.approx(
        [1.0 + math.cos(math.pi / 6), 2.0 + math.sin(math.pi / 6), math.pi / 6]
    )


@pytest.mark.parametrize("method", ["euler", "arc", "rk4"])
def test_pure_rotation(method):
    # v = 0: the position stays, the heading turns by omega dt
    pose = unicycle_step([0.3, -0.2, 0.1], [0.0, 2.0], 0.25, method)
    assert pose == pytest.approx([0.3, -0.2, 0.6])


def test_arc_of_known_radius_is_exact():
    # v/omega = radius 0.5 m; a quarter turn from the origin facing +x ends at (0.5, 0.5, pi/2)
    v, omega = 0.25, 0.5
    dt = (math.pi / 2) / omega
    pose = unicycle_step([0.0, 0.0, 0.0], [v, omega], dt, "arc")
    assert pose == pytest.approx([0.5, 0.5, math.pi / 2], abs=1e-12)


def test_euler_and_rk4_converge_to_the_arc():
    v, omega, T = 0.25, 0.5, 2 * math.pi
    exact = np.array([0.0, 1.0, math.pi])  # half circle of radius 0.5
    errs = {}
    for method in ("euler", "rk4"):
        for n in (100, 1000):
            p = np.zeros(3)
            for _ in range(n):
                p = unicycle_step(p, [v, omega], T / n, method)
            errs[method, n] = np.linalg.norm(p[:2] - exact[:2])
    # Euler is first order: 10x the steps, about 10x less error; RK4 is far better
    assert errs["euler", 1000] < errs["euler", 100] / 8
    assert errs["rk4", 100] < 1e-6
    assert errs["rk4", 1000] < errs["rk4", 100]


def test_arc_is_continuous_as_omega_goes_to_zero():
    straight = unicycle_step([0.0, 0.0, 0.3], [1.0, 0.0], 1.0, "arc")
    prev = None
    for omega in (1e-2, 1e-4, 1e-5, 1e-7, 1e-9, 1e-12):
        p = unicycle_step([0.0, 0.0, 0.3], [1.0, omega], 1.0, "arc")
        # first-order deviation from the straight line is omega/2 in y' (lateral)
        assert np.linalg.norm(p[:2] - straight[:2]) <= omega * 0.51 + 1e-15
        if prev is not None:
            assert np.linalg.norm(p - prev) <= np.linalg.norm(prev - straight) + 1e-15
        prev = p
    # across the Taylor threshold (|omega dt / 2| = 1e-4) the two formulas meet
    a = unicycle_step([0.0, 0.0, 0.3], [1.0, 2e-4 * (1 - 1e-9)], 1.0, "arc")
    b = unicycle_step([0.0, 0.0, 0.3], [1.0, 2e-4 * (1 + 1e-9)], 1.0, "arc")
    assert np.allclose(a, b, atol=1e-15)


def test_batched_equals_single_and_broadcasts():
    rng = np.random.default_rng(3)
    poses = rng.normal(size=(5, 4, 3))
    twists = rng.normal(size=(5, 4, 2))
    out = unicycle_step(poses, twists, 0.1, "arc")
    assert out.shape == (5, 4, 3)
    assert np.array_equal(out[2, 1], unicycle_step(poses[2, 1], twists[2, 1], 0.1, "arc"))
    shared = unicycle_step(poses, [0.1, 0.2], 0.1)
    assert shared.shape == (5, 4, 3)


def test_wheel_map_and_inverse_are_inverse():
    m = wheel_matrix(R, L)
    w = twist_to_wheels(np.eye(2), R, L).T  # columns: wheels for unit v, unit omega
    assert m @ w == pytest.approx(np.eye(2))
    twists = np.random.default_rng(1).normal(size=(100, 2))
    assert wheels_to_twist(twist_to_wheels(twists, R, L), R, L) == pytest.approx(twists)


def test_wheel_map_values():
    # equal wheel speeds drive straight at R w; opposite speeds spin at 2 R w / L
    assert wheels_to_twist([2.0, 2.0], R, L) == pytest.approx([R * 2.0, 0.0])
    assert wheels_to_twist([-1.0, 1.0], R, L) == pytest.approx([0.0, 2 * R / L])
    # left wheel slower turns left (omega > 0), wheels ordered (left, right)
    assert twist_to_wheels([0.0, 1.0], R, L)[0] < 0 < twist_to_wheels([0.0, 1.0], R, L)[1]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"dt": 0.0}, "dt"),
        ({"dt": float("nan")}, "dt"),
        ({"method": "heun"}, "method"),
        ({"pose": [0.0, 0.0]}, "pose"),
    ],
)
def test_bad_input(kwargs, match):
    args = {"pose": [0.0, 0.0, 0.0], "twist": [1.0, 0.0], "dt": 0.1, "method": "euler"}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        unicycle_step(**args)


def test_semi_implicit_turns_first_then_moves_along_the_new_heading():
    # v = 1 m/s, omega = pi/2 rad/s for 1 s from the origin facing +x: the heading becomes
    # pi/2 first and the whole 1 m step is taken along +y (plain Euler would go along +x).
    out = unicycle_step([0.0, 0.0, 0.0], [1.0, math.pi / 2], 1.0, "semi_implicit")
    assert out == pytest.approx([0.0, 1.0, math.pi / 2], abs=1e-12)
    euler = unicycle_step([0.0, 0.0, 0.0], [1.0, math.pi / 2], 1.0, "euler")
    assert euler == pytest.approx([1.0, 0.0, math.pi / 2], abs=1e-12)
    assert SimConfig(integrator="semi_implicit").integrator == "semi_implicit"

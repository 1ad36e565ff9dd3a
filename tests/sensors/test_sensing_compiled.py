"""The compiled sensing (``sim/sensing.py``) and world queries: exact, any number of readings.

Three kinds of expectation: the readings pinned before the speed-up (bit for bit, see
``sensing_cases.py``), closed forms (a ray against a circle and a wall), and an independent
brute-force ray cast written here (every obstacle, no grid).
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from diffdrive.observation import FLAG_NONE, FLAG_VALID, block_size
from diffdrive.params import ParameterError
from diffdrive.sensors import Ring, Ultrasonic
from diffdrive.sim.sensing import MAX_SENSOR_ROWS, pack_sensors, sense_all
from diffdrive.world import World


def _cases():
    path = Path(__file__).with_name("sensing_cases.py")
    spec = importlib.util.spec_from_file_location("sensing_cases", path)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("sensing_cases", module)
    spec.loader.exec_module(module)
    return module


_c = _cases()
EXPECTED, KEY, compute, ring = _c.EXPECTED, _c.KEY, _c.compute, _c.ring
BEAM = [2.0, 0.0, 0.0, 0.0, 0.02, 4.0, 0.0, 0.0, 1.0, 0.0, 5.0, 10.0]  # one ray, no noise


def test_readings_and_queries_are_bit_identical_to_the_pinned_ones():
    expected = np.load(EXPECTED)
    got = compute()
    assert set(got) == set(expected.files)
    for name, value in got.items():
        np.testing.assert_array_equal(value, expected[name], err_msg=name, strict=True)


def _lidar(world: World, pose, count: int, radius: float = 0.0) -> np.ndarray:
    table = ring(count, radius, BEAM)
    obs = np.zeros(block_size(count))
    sense_all(world.arrays, table, *pose, KEY, 1 << 40, obs)
    return obs


def test_a_beam_against_a_circle_is_the_closed_form():
    # a beam from (0, 0) at angle a against the disc centred (3, 0), radius 1: the first hit
    # is t = b - sqrt(b^2 - (|c|^2 - r^2)) with b = 3 cos a, so t = 2 on the axis, and the
    # beam misses once sin a > 1/3 (the tangent)
    world = World(circles=[[3.0, 0.0, 1.0]])
    count = 360
    obs = _lidar(world, (0.0, 0.0, 0.0), count)
    assert obs[0] == count
    r = obs[1::5][:count]
    a = 2.0 * math.pi * np.arange(count) / count
    b = 3.0 * np.cos(a)
    disc = b * b - 8.0
    hit = (b > 0) & (disc >= 0)
    t = np.where(hit, b - np.sqrt(np.where(hit, disc, 0.0)), np.inf)
    np.testing.assert_allclose(r[hit], t[hit], rtol=0, atol=1e-12)
    assert np.all(np.isinf(r[~hit]))
    assert r[0] == 2.0
    assert hit.sum() == 2 * math.floor(math.degrees(math.asin(1.0 / 3.0))) + 1  # 19 + 1 + 19
    flags = obs[5::5][:count]
    assert np.all(flags[hit] == FLAG_VALID)
    assert np.all(flags[~hit] == FLAG_NONE)


def test_a_ring_in_a_square_room_sees_the_walls_at_the_closed_form_range():
    # the room [-2, 2]^2 drawn as four segments, the robot at (0.5, 0) heading 0, a ring of
    # radius 0.1: beam k at phi leaves (0.5 + 0.1 cos phi, 0.1 sin phi) and meets the wall
    # x = 2 (cos phi > 0) after (2 - ox) / cos phi, unless a side wall comes first
    walls = [[[-2, -2], [2, -2]], [[2, -2], [2, 2]], [[2, 2], [-2, 2]], [[-2, 2], [-2, -2]]]
    world = World(segments=walls)
    count = 100
    obs = _lidar(world, (0.5, 0.0, 0.0), count, radius=0.1)
    phi = 2.0 * math.pi * np.arange(count) / count
    ox, oy = 0.5 + 0.1 * np.cos(phi), 0.1 * np.sin(phi)
    c, s = np.cos(phi), np.sin(phi)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (2 - ox) / c, np.where(c < 0, (-2 - ox) / c, np.inf))
        ty = np.where(s > 0, (2 - oy) / s, np.where(s < 0, (-2 - oy) / s, np.inf))
    t = np.minimum(tx, ty)
    t = np.where(t <= 4.0, t, np.inf)
    np.testing.assert_allclose(obs[1::5][:count], t, rtol=0, atol=1e-12)


def _brute_force(world: World, ox: float, oy: float, angle: float) -> float:
    """First hit of every segment and circle, no index (independent of world/queries.py)."""
    a = world.arrays
    d = np.array([math.cos(angle), math.sin(angle)])
    best = math.inf
    for x1, y1, x2, y2 in a.segments:
        e = np.array([x2 - x1, y2 - y1])
        wv = np.array([x1 - ox, y1 - oy])
        den = d[0] * e[1] - d[1] * e[0]
        if abs(den) < 1e-15:
            continue
        t = (wv[0] * e[1] - wv[1] * e[0]) / den
        u = (wv[0] * d[1] - wv[1] * d[0]) / den
        if t >= 0 and 0 <= u <= 1:
            best = min(best, t)
    for cx, cy, r in a.circles:
        qx, qy = ox - cx, oy - cy
        b = qx * d[0] + qy * d[1]
        disc = b * b - (qx * qx + qy * qy - r * r)
        if b < 0 and disc >= 0:
            best = min(best, -b - math.sqrt(disc))
    return best


def test_lidar_in_a_cluttered_world_matches_a_brute_force_cast():
    rng = np.random.default_rng(3)
    starts = rng.uniform(-3, 3, (300, 2))
    ang = rng.uniform(0, 2 * math.pi, 300)
    ends = starts + 0.4 * np.column_stack([np.cos(ang), np.sin(ang)])
    world = World(
        segments=[np.stack(p) for p in zip(starts, ends, strict=True)],
        circles=[[1.0, 1.0, 0.3], [-1.5, 0.5, 0.2]],
    )
    count = 360
    pose = (0.05, -0.02, 0.3)
    obs = _lidar(world, pose, count)
    for k in range(0, count, 7):
        want = _brute_force(world, pose[0], pose[1], pose[2] + 2 * math.pi * k / count)
        want = want if want <= 4.0 else math.inf
        got = obs[1 + 5 * k]
        assert got == pytest.approx(want, abs=1e-9), k


def test_any_number_of_readings_and_the_observation_grows_with_them():
    rows = pack_sensors([Ring(Ultrasonic(rays=1, cone_half_angle=0.0), count=360)])
    assert rows.shape == (360, 12)
    assert block_size(360) == 1 + 5 * 360
    with pytest.raises(ParameterError, match="at most"):
        pack_sensors([Ring(Ultrasonic(), count=MAX_SENSOR_ROWS + 1)])


def test_readings_beyond_32_draw_their_own_noise():
    # 80 identical beams (same mount, same direction) 1 m from a wall, noisy: each reading,
    # and each of two consecutive samples (counters 128 apart, as the loop gives them),
    # must draw its own noise, so all 160 ranges differ (a shared random number would
    # repeat a range exactly)
    world = World(segments=[[[1.0, -5.0], [1.0, 5.0]]])
    table = np.tile(np.array(BEAM), (80, 1))
    table[:, 6] = 0.01
    ranges = []
    for counter in ((1 << 40) + 5 * 128, (1 << 40) + 6 * 128):
        obs = np.zeros(block_size(80))
        sense_all(world.arrays, table, 0.0, 0.0, 0.0, KEY, counter, obs)
        ranges += list(obs[1::5][:80])
    assert len(set(ranges)) == 160
    assert abs(np.mean(ranges) - 1.0) < 0.01 * 4 / math.sqrt(160)  # 4 sigma of the mean


def test_a_360_beam_lidar_runs_in_the_simulator_single_and_batch():
    from diffdrive.controllers import make_controller
    from diffdrive.robot import Robot
    from diffdrive.scenarios import load_scenario
    from diffdrive.sim import simulate, simulate_batch

    base = load_scenario("thesis/fig5.4")
    lidar = (Ring(Ultrasonic(rays=1, cone_half_angle=0.0, noise_std=0.002), count=360),)
    sc = base.replace(
        controller=make_controller("vfh"), robot=Robot(), sensors=lidar, world=base.world
    )
    traj = simulate(sc)
    assert traj.status == "goal"
    assert traj.min_clearance > 0.0
    assert traj.ranges.shape[1] == 360
    # the beams see the obstacles on the way
    assert np.isfinite(traj.ranges).any(axis=0).sum() > 0
    (again,) = simulate_batch([sc])
    np.testing.assert_array_equal(again.to_array(), traj.to_array())

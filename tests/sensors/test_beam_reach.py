"""How far a beam sensor's rays are cast (``beam_far``): no farther hit changes a reading.

The expectations come from the sensors' own Python model (the IR's voltage, ADC and
inverse characteristic as numpy functions; the ultrasonic's rated range), and the team
loop's readings, which cast no ray into a world out of reach, are checked against a
brute-force ray cast written here (every wall, every other robot's disc).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from diffdrive.multi import Team, simulate_team
from diffdrive.registry import make_controller
from diffdrive.sensors import Ring, SharpGP2Y0A02, Ultrasonic
from diffdrive.sensors.sharp import (
    SHARP_MAX_RANGE,
    SHARP_MAX_RANGE_VOLTAGE,
    adc_to_distance,
    distance_to_voltage,
    voltage_to_count,
)
from diffdrive.sim import Scenario, SimConfig
from diffdrive.sim.sensing import beam_far, pack_sensors
from diffdrive.world import World, raycast

RADIUS = 0.0595


def _ir_reading(d: float, noise: float = 0.0) -> float:
    """The IR's reading [m] (inf: out of range) of an object at ``d`` [m], in numpy."""
    v = distance_to_voltage(np.array([d])) + noise
    dist, near, far = adc_to_distance(voltage_to_count(v))
    if near[0]:
        return 0.2
    return math.inf if far[0] else float(dist[0])


def test_the_voltage_at_the_rated_range_bounds_every_farther_one():
    assert distance_to_voltage([SHARP_MAX_RANGE])[0] == pytest.approx(SHARP_MAX_RANGE_VOLTAGE)
    farther = np.concatenate([SHARP_MAX_RANGE + np.geomspace(1e-9, 100.0, 200), [math.inf]])
    assert np.all(distance_to_voltage(farther) <= SHARP_MAX_RANGE_VOLTAGE)


@pytest.mark.parametrize("noise", np.linspace(-0.06, 0.06, 25))
def test_an_ir_reading_beyond_its_cast_is_out_of_range(noise):
    table = pack_sensors([SharpGP2Y0A02(noise_std=0.01)])
    far = beam_far(table, 0, float(noise))
    beyond = np.concatenate([far + np.geomspace(1e-9, 50.0, 120), [math.inf]])
    if far == SHARP_MAX_RANGE:
        # nothing beyond the rated range reads: a shorter cast changes no reading
        assert all(_ir_reading(d, noise) == math.inf for d in beyond)
    else:
        # enough noise to read an object just beyond the rated range: the long cast
        assert far == 2.0 * SHARP_MAX_RANGE + 1.0
        assert _ir_reading(SHARP_MAX_RANGE + 1e-6, noise) < math.inf


def test_a_noiseless_ir_and_an_ultrasonic_are_cast_to_their_range():
    table = pack_sensors([SharpGP2Y0A02(noise_std=0.0), Ultrasonic(max_range=2.5)])
    assert beam_far(table, 0, 0.0) == SHARP_MAX_RANGE
    assert beam_far(table, 1, 0.3) == 2.5


def test_team_readings_far_from_and_near_the_walls_match_a_brute_force_cast():
    # robots in a 7 m room, some more than the IR's reach from every wall (they cast no ray
    # into the world), some near a wall, some near each other; one noiseless IR ring each
    bounds = (0.0, 0.0, 7.0, 7.0)
    starts = [
        (3.5, 3.5, 0.3),
        (3.9, 3.6, 2.0),
        (3.2, 4.1, -1.0),
        (0.4, 3.0, math.pi),
        (6.5, 6.4, 0.8),
        (1.2, 0.5, -2.0),
        (5.0, 2.0, 1.0),
        (2.0, 5.5, 0.0),
    ]
    ring = (Ring(count=8, sensor=SharpGP2Y0A02(noise_std=0.0)),)
    sim = SimConfig(dt=0.01, duration=0.5, stop_at_goal=False)
    members = tuple(
        Scenario(
            make_controller("constant", v=0.1, omega=0.4),
            start=s,
            goal=(3.5, 3.5),
            sim=sim,
            bounds=bounds,
            sensors=ring,
        )
        for s in starts
    )
    result = simulate_team(Team(members), parallel=False)
    world = World(bounds=bounds)
    mounts = ring[0].mounts()
    trs = result.trajectories
    rows = min(len(tr.pose) for tr in trs)
    checked = 0
    for r in range(0, rows, 7):
        for i, tr in enumerate(trs):
            x, y, th = tr.pose[r]
            for k, (mx, my, mth) in enumerate(mounts):
                ox = x + math.cos(th) * mx - math.sin(th) * my
                oy = y + math.sin(th) * mx + math.cos(th) * my
                a = th + mth
                d = float(raycast(world, [ox, oy], a))
                ux, uy = math.cos(a), math.sin(a)
                for j, other in enumerate(trs):
                    if j == i:
                        continue
                    cx, cy = other.pose[r, 0], other.pose[r, 1]
                    # the ray's first point within RADIUS of the centre, if any
                    along = (cx - ox) * ux + (cy - oy) * uy
                    miss2 = (cx - ox) ** 2 + (cy - oy) ** 2 - along**2
                    if along > 0.0 and miss2 <= RADIUS**2:
                        d = min(d, along - math.sqrt(RADIUS**2 - miss2))
                assert tr.ranges[r, k] == _ir_reading(d), (r, i, k, d)
                checked += 1
    assert checked > 500

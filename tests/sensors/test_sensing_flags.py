"""The compiled sensing's reading flags against the geometry worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from diffdrive.observation import (
    FLAG_NONE,
    FLAG_TOO_CLOSE,
    FLAG_VALID,
    N_READINGS_AT,
    READING_FIELDS,
    READINGS_AT,
    block_size,
)
from diffdrive.sensors import Nearest, SharpGP2Y0A02, Ultrasonic
from diffdrive.sim.sensing import pack_sensors, sense_all
from diffdrive.world import World


def _read(world: World, sensors, pose=(0.0, 0.0, 0.0)) -> list[tuple[float, int]]:
    rows = pack_sensors(sensors)
    block = np.zeros(block_size(rows.shape[0]))
    sense_all(world.arrays, rows, *pose, np.uint64(7), 0, block)
    n = int(block[N_READINGS_AT])
    assert n == len(sensors)
    at = [READINGS_AT + READING_FIELDS * i for i in range(n)]
    return [(float(block[a]), int(block[a + 4])) for a in at]


def _wall(x: float) -> World:
    return World(segments=[[[x, -3.0], [x, 3.0]]])


def test_ultrasonic_nearer_than_its_minimum_is_flagged_too_close():
    # kills: ultrasonic too-close readings flagged valid (or reporting the true distance).
    # A wall 3 cm ahead of a sonar whose minimum is 5 cm: the reading is the minimum, 5 cm,
    # and the flag says "too close" (observation.py: flag 1), never "valid" (flag 0).
    sonar = Ultrasonic(noise_std=0.0, min_range=0.05, max_range=2.0, rays=1)
    assert _read(_wall(0.03), [sonar]) == [(0.05, FLAG_TOO_CLOSE)]
    # 50 cm ahead: a valid reading of exactly 0.5 m (no noise)
    assert _read(_wall(0.5), [sonar]) == [(pytest.approx(0.5, abs=1e-12), FLAG_VALID)]
    # 2.5 m ahead, beyond max_range: nothing heard, the range is inf
    assert _read(_wall(2.5), [sonar]) == [(math.inf, FLAG_NONE)]


def test_ultrasonic_with_every_echo_dropped_reports_nothing():
    sonar = Ultrasonic(noise_std=0.0, min_range=0.05, dropout=1.0, rays=1)
    assert _read(_wall(0.5), [sonar]) == [(math.inf, FLAG_NONE)]
    assert _read(_wall(0.03), [sonar]) == [(math.inf, FLAG_NONE)]


def test_every_sensor_kind_flags_its_own_range_limits():
    # the Sharp IR: 17 cm is inside its 20 cm minimum (its voltage peaks near 20 cm), so the
    # inverse characteristic flags it too close; 2.5 m is past its 1.5 m rated range
    ir = SharpGP2Y0A02(noise_std=0.0)
    assert _read(_wall(0.17), [ir])[0][1] == FLAG_TOO_CLOSE
    assert _read(_wall(2.5), [ir]) == [(math.inf, FLAG_NONE)]
    r, flag = _read(_wall(0.8), [ir])[0]
    assert flag == FLAG_VALID
    assert r == pytest.approx(0.8, abs=0.02)  # within the 10-bit ADC's resolution at 80 cm
    # the ideal nearest-point sensor: exact distance inside its range, nothing beyond
    near = Nearest(max_range=1.0)
    assert _read(_wall(0.7), [near]) == [(pytest.approx(0.7, abs=1e-12), FLAG_VALID)]
    assert _read(_wall(1.3), [near]) == [(math.inf, FLAG_NONE)]

"""One world's robots on several threads: the same bits as on the calling thread.

The control samples of a world's robots run in blocks (``parallel=True``); whatever the
number of blocks or threads, every robot's record, events, closest approach and the
world's contacts must equal the serial run's bit for bit, with noisy sensors that see
walls and robots, reciprocal avoidance, a formation, contacts that stop robots and
robots that stop at their goals.
"""

import math

import numba
import numpy as np
import pytest

import diffdrive.multi.team as team_module
from diffdrive.multi import Team, simulate_team
from diffdrive.params import ParameterError
from diffdrive.registry import make_controller
from diffdrive.sensors import Ring, SharpGP2Y0A02, Ultrasonic
from diffdrive.sim import Scenario, SimConfig

RADIUS = 0.0595


def _world(n=36, seed=4, control_period=0.02):
    """``n`` robots on a jittered lattice in a walled room: ORCA robots with a noisy IR
    ring (some with ultrasonics that drop readings), a leader with a follower, a few that
    drive to a goal near by, and a few that drive blindly at constant speed towards the
    middle (they bump into others)."""
    rng = np.random.default_rng(seed)
    side = math.ceil(math.sqrt(n))
    sim = SimConfig(
        dt=0.01, duration=4.0, control_period=control_period, seed=seed, stop_at_goal=True
    )
    pitch = 0.35
    bounds = (-0.4, -0.4, pitch * side + 0.3, pitch * side + 0.3)
    orca = make_controller("orca", d=0.03, u_max=0.15, k_goal=2.0)
    ir = (Ring(count=8, sensor=SharpGP2Y0A02(noise_std=0.02)),)
    sonar = (Ring(count=4, sensor=Ultrasonic(noise_std=0.01, dropout=0.2)),)
    members = []
    for i in range(n):
        x = pitch * (i % side) + rng.uniform(-0.05, 0.05)
        y = pitch * (i // side) + rng.uniform(-0.05, 0.05)
        th = rng.uniform(-math.pi, math.pi)
        if i % 5 == 2:  # near by: it arrives and stops
            goal = (x + 0.1 * math.cos(th), y + 0.1 * math.sin(th))
        else:  # across the room
            goal = (pitch * (side - 1) - x, pitch * (side - 1) - y)
        if i % 5 == 2:  # drives to its near goal, stops there
            law = make_controller("cartesian", k_s=1.0, k_theta=2.0)
            sensors = ir
        elif i % 6 == 3:  # heads for the middle
            mid = 0.5 * pitch * (side - 1)
            th = math.atan2(mid - y, mid - x) + rng.uniform(-0.2, 0.2)
            law = make_controller("constant", v=0.25, omega=rng.uniform(-0.2, 0.2))
            sensors = ()
        else:
            law, sensors = orca, ir if i % 3 else sonar
        members.append(
            Scenario(law, start=(x, y, th), goal=goal, sim=sim, bounds=bounds, sensors=sensors)
        )
    # robot 1 follows robot 0
    members[1] = members[1].replace(
        controller=make_controller("formation", l_d=0.45, psi_d=math.pi), sensors=()
    )
    leaders = [-1] * n
    leaders[1] = 0
    return Team(tuple(members), leaders=tuple(leaders), on_collision="stop")


def _same(a, b):
    for x, y in zip(a.trajectories, b.trajectories, strict=True):
        assert np.array_equal(x.to_array(), y.to_array(), equal_nan=True)
        assert np.array_equal(x.events, y.events)
        assert x.status == y.status
        assert x.min_clearance == y.min_clearance or (
            math.isnan(x.min_clearance) and math.isnan(y.min_clearance)
        )
    assert np.array_equal(a.robot_clearance, b.robot_clearance)
    assert a.n_contacts == b.n_contacts
    assert np.array_equal(a.contacts, b.contacts)


@pytest.mark.parametrize("control_period", [0.01, 0.03])
def test_a_parallel_world_equals_the_serial_one_bit_for_bit(control_period):
    team = _world(control_period=control_period)
    serial = simulate_team(team, parallel=False)
    parallel = simulate_team(team, parallel=True)
    _same(serial, parallel)
    s = serial.summary()
    # the world exercises what it should: contacts, stops, arrivals
    assert serial.n_contacts > 0
    assert s["collided"] > 0
    assert any(tr.status == "goal" for tr in serial.trajectories)


@pytest.mark.parametrize("blocks", [1, 3, 7, 36])
def test_the_bits_do_not_depend_on_the_number_of_blocks_or_threads(monkeypatch, blocks):
    team = _world()
    serial = simulate_team(team, parallel=False)
    # more blocks than threads: the blocks share the threads
    monkeypatch.setattr(team_module.numba, "get_num_threads", lambda: blocks)
    _same(serial, simulate_team(team, parallel=True))
    monkeypatch.undo()
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        _same(serial, simulate_team(team, parallel=True))
    finally:
        numba.set_num_threads(threads)


def test_parallel_is_chosen_by_size_and_checked():
    assert team_module._chunks(team_module.PARALLEL_FROM - 1, 1, None) == 1
    assert team_module._chunks(team_module.PARALLEL_FROM, 1, None) == min(
        numba.get_num_threads(), team_module.PARALLEL_FROM
    )
    assert team_module._chunks(100, 1, False) == 1
    assert team_module._chunks(100, 3, True) == 1  # a batch: one thread per world
    with pytest.raises(ParameterError, match="parallel must be"):
        simulate_team(_world(n=4), parallel="yes")

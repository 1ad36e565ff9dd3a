"""The team loop: a team of one is the lone robot, contacts against a brute-force check,
sensors see the others, and a batch of worlds equals its single runs bit for bit."""

import math

import numpy as np
import pytest

from diffdrive.multi import Team, simulate_team, simulate_teams
from diffdrive.params import ParameterError
from diffdrive.registry import make_controller
from diffdrive.sensors import Ring, Ultrasonic
from diffdrive.sim import Scenario, SimConfig, simulate

RADIUS = 0.0595  # the default robot's footprint: half of 0.099 m plus 1 cm


def _driver(v, omega, start, **sim):
    cfg = {"dt": 0.01, "duration": 8.0, "stop_at_goal": False, **sim}
    return Scenario(
        make_controller("constant", v=v, omega=omega),
        start=start,
        goal=(50.0, 50.0),
        sim=SimConfig(**cfg),
    )


def test_a_team_of_one_is_the_lone_robot_bit_for_bit():
    sc = Scenario(
        make_controller("cartesian", k_s=0.4, k_theta=0.5),
        start=(0.0, 0.0, 0.3),
        goal=(1.2, 0.4),
        obstacles=({"circle": {"center": [0.6, -0.3], "radius": 0.1}},),
        sensors=(Ring(count=4, sensor=Ultrasonic(noise_std=0.01, dropout=0.1)),),
        sim=SimConfig(dt=0.005, control_period=0.02, seed=11, duration=30.0),
    )
    alone = simulate(sc)
    team = simulate_team(Team((sc,))).trajectories[0]
    assert np.array_equal(alone.to_array(), team.to_array())
    assert alone.status == team.status == "goal"
    assert alone.min_clearance == team.min_clearance
    assert np.array_equal(alone.events, team.events)


def _crossing(seed, n=6, **sim):
    """``n`` robots driving at constant speeds and turn rates through one small area."""
    rng = np.random.default_rng(seed)
    members = []
    starts = []
    while len(starts) < n:
        s = rng.uniform(-0.6, 0.6, size=2)
        if all(math.dist(s, o) > 2.2 * RADIUS for o in starts):
            starts.append(s)
    for s in starts:
        heading = math.atan2(-s[1], -s[0]) + rng.uniform(-0.4, 0.4)
        v, om = rng.uniform(0.05, 0.15), rng.uniform(-0.3, 0.3)
        members.append(_driver(v, om, (s[0], s[1], heading), **sim))
    return members


def _gaps(result):
    """Brute force: every pair's gap at every recorded row (all rows share the times)."""
    poses = [tr.pose for tr in result.trajectories]
    n = len(poses)
    rows = min(len(p) for p in poses)
    gaps = np.full((rows, n, n), np.inf)
    for i in range(n):
        for j in range(n):
            if i != j:
                d = np.hypot(*(poses[i][:rows, :2] - poses[j][:rows, :2]).T)
                gaps[:, i, j] = d - 2 * RADIUS
    return gaps


@pytest.mark.parametrize("seed", range(6))
def test_contacts_and_closest_approach_match_a_brute_force_check(seed):
    # control (and record) every plant step, contacts recorded not stopped: each robot's
    # closest approach is the least gap over every step and pair, and each contact is
    # logged once, at the step it starts
    result = simulate_team(Team(tuple(_crossing(seed)), on_collision="record"))
    gaps = _gaps(result)
    times = result.trajectories[0].time[: gaps.shape[0]]
    least = gaps.min(axis=(0, 2))
    np.testing.assert_allclose(result.robot_clearance, least, rtol=0, atol=1e-12)
    expected = []
    n = gaps.shape[1]
    for i in range(n):
        for j in range(i + 1, n):
            touching = gaps[:, i, j] <= 0.0
            for k in np.nonzero(touching[1:] & ~touching[:-1])[0] + 1:
                expected.append((round(times[k], 9), i, j))
    got = sorted((round(t, 9), int(a), int(b)) for t, a, b in result.contacts)
    assert got == sorted(expected)
    assert result.n_contacts == len(expected)
    for tr, g in zip(result.trajectories, least, strict=True):
        assert tr.status == "timeout"  # contacts recorded, nobody stopped
        assert tr.min_clearance <= g + 1e-12  # min_clearance counts the robots


def test_some_seeds_do_collide():
    # the brute-force test above means something only if contacts happen in it
    contacts = [
        simulate_team(Team(tuple(_crossing(s)), on_collision="record")).n_contacts for s in range(6)
    ]
    assert sum(contacts) >= 3


@pytest.mark.parametrize("seed", range(6))
def test_a_contact_stops_both_robots_at_the_first_touch(seed):
    free = simulate_team(Team(tuple(_crossing(seed)), on_collision="record"))
    gaps = _gaps(free)
    times = free.trajectories[0].time[: gaps.shape[0]]
    stopped = simulate_team(Team(tuple(_crossing(seed)), on_collision="stop"))
    touching = (gaps <= 0.0).any(axis=2)
    if not touching.any():
        assert all(tr.status == "timeout" for tr in stopped.trajectories)
        return
    k = int(np.nonzero(touching.any(axis=1))[0][0])  # the first step with a contact
    first = set(np.nonzero(touching[k])[0].tolist())
    for i, tr in enumerate(stopped.trajectories):
        if i in first:
            assert tr.status == "collided"
            assert tr.time[-1] == pytest.approx(times[k], abs=1e-9)
        elif tr.status == "collided":  # a later contact, with a robot still moving
            assert tr.time[-1] > times[k]


def test_a_range_sensor_sees_another_robot():
    # robot 0 at the origin facing +x with one noiseless ultrasonic; robot 1 parked at
    # (0.5, 0): the beam's central ray meets its disc at 0.5 - r
    sensor = Ultrasonic(noise_std=0.0, rays=1)
    a = Scenario(
        make_controller("constant"),
        start=(0.0, 0.0, 0.0),
        goal=(5.0, 5.0),
        sensors=(sensor,),
        sim=SimConfig(dt=0.01, duration=0.05, stop_at_goal=False),
    )
    b = a.replace(start=(0.5, 0.0, 1.0), sensors=())
    tr = simulate_team(Team((a, b))).trajectories[0]
    assert tr.ranges[-1, 0] == pytest.approx(0.5 - RADIUS, abs=1e-12)
    alone = simulate_team(Team((a,))).trajectories[0]
    assert not np.isfinite(alone.ranges[-1, 0]) or alone.ranges[-1, 0] >= 4.0


def test_a_batch_of_team_worlds_equals_its_single_runs_bit_for_bit():
    teams = [
        Team(
            tuple(
                m.replace(sim=SimConfig(dt=0.01, duration=8.0, stop_at_goal=False, seed=s))
                for m in _crossing(s)
            )
        )
        for s in range(5)
    ]
    batch = simulate_teams(teams)
    for team, b in zip(teams, batch, strict=True):
        one = simulate_team(team)
        for x, y in zip(one.trajectories, b.trajectories, strict=True):
            assert np.array_equal(x.to_array(), y.to_array())
        assert np.array_equal(one.robot_clearance, b.robot_clearance)
        assert np.array_equal(one.contacts, b.contacts)


def test_team_refuses_what_it_cannot_run():
    a = _driver(0.1, 0.0, (0.0, 0.0, 0.0))
    with pytest.raises(ParameterError, match=r"robots\[1\] \(b\).start: overlaps"):
        Team((a, a.replace(start=(0.05, 0.0, 0.0))), names=("a", "b"))
    with pytest.raises(ParameterError, match="needs a leader"):
        Team((a, a.replace(start=(1.0, 0.0, 0.0), controller=make_controller("formation"))))
    with pytest.raises(ParameterError, match="dt, duration"):
        Team((a, a.replace(start=(1.0, 0.0, 0.0), sim=SimConfig(dt=0.02))))
    with pytest.raises(ParameterError, match="on_collision"):
        Team((a,), on_collision="bounce")
    with pytest.raises(ParameterError, match="Python controller"):
        Team((a.replace(controller=lambda t, pose, goal: (0.0, 0.0)),))

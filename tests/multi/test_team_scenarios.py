"""The packaged team scenarios, the robots: list's validation, swaps and formations."""

import math

import numpy as np
import pytest

from diffdrive.angles import wrap_to_pi
from diffdrive.multi import Team, simulate_team, simulate_teams
from diffdrive.registry import make_controller
from diffdrive.robot import Robot
from diffdrive.scenarios import ScenarioError, load_scenario, parse_scenario
from diffdrive.scenarios.team import list_teams, load_team, parse_team
from diffdrive.sim import Scenario, SimConfig

RADIUS = 0.0595


def test_the_three_packaged_team_scenarios_run_to_their_goals_without_contact():
    assert list_teams() == ["team/corridor", "team/mother-daughters", "team/swap-corners"]
    for name in list_teams():
        team = load_team(name)
        s = simulate_team(team, record=False).summary()
        assert s["all_reached"], name
        assert s["contacts"] == 0, name
        assert s["collided"] == 0, name
        assert s["closest_approach"] > 0.0, name
        assert s["first_arrival"] <= s["last_arrival"]


def test_four_robots_swapping_corners_never_touch_over_200_seeded_starts():
    base = load_team("team/swap-corners")
    teams = []
    for seed in range(200):
        rng = np.random.default_rng(seed)
        members = []
        for sc in base.members:
            x, y, th = sc.start
            dx, dy = rng.uniform(-0.1, 0.1, size=2)
            members.append(
                sc.replace(
                    start=(x + dx, y + dy, th + rng.uniform(-0.5, 0.5)),
                    sim=SimConfig(**{**_sim(sc), "seed": seed}),
                )
            )
        teams.append(Team(tuple(members), names=base.names, on_collision="record"))
    results = simulate_teams(teams, record=False)
    closest = np.array([r.closest_approach for r in results])
    # never closer than the sum of the radii: every gap between discs stays > 0
    assert closest.min() > 0.0
    assert sum(r.n_contacts for r in results) == 0
    reached = sum(r.summary()["all_reached"] for r in results)
    assert reached >= 190


def _sim(sc):
    s = sc.sim
    return {
        "dt": s.dt,
        "duration": s.duration,
        "control_period": s.control_period,
        "goal_tolerance": s.goal_tolerance,
    }


def _formation_errors(result, l_d, psi_d, d):
    lead, fol = result.trajectories
    rows = min(len(lead.time), len(fol.time))
    lx, ly, lth = lead.pose[:rows].T
    fx, fy, fth = fol.pose[:rows].T
    px, py = fx + d * np.cos(fth), fy + d * np.sin(fth)
    dist = np.hypot(px - lx, py - ly)
    psi = np.arctan2(py - ly, px - lx) - lth
    return lead.time[:rows], dist - l_d, np.asarray(wrap_to_pi(psi - psi_d))


@pytest.mark.parametrize("omega", [0.0, 0.15])
def test_formation_errors_decay_as_exp_minus_k_t(omega):
    # the l-psi law makes dl/dt = k_l (l_d - l) and dpsi/dt = k_psi (psi_d - psi) exactly
    # in continuous time (module docstring), so each error is e(0) exp(-k t); sampled at
    # T = 10 ms under a zero-order hold it departs from that by O(k T) of e(0)
    l_d, psi_d, d, k_l, k_psi = 0.4, 2.6, 0.05, 0.8, 0.5
    sim = SimConfig(dt=0.005, control_period=0.01, duration=8.0, stop_at_goal=False)
    # the analysis is the ideal unicycle's: no wheel-speed limit (the default robot has one)
    ideal = Robot(max_wheel_speed=math.inf)
    leader = Scenario(
        make_controller("constant", v=0.05, omega=omega),
        start=(0, 0, 0),
        goal=(9.0, 9.0),
        sim=sim,
        robot=ideal,
    )
    follower = Scenario(
        make_controller("formation", l_d=l_d, psi_d=psi_d, d=d, k_l=k_l, k_psi=k_psi),
        start=(-0.55, -0.05, 0.4),
        goal=(9.0, -9.0),
        sim=sim,
        robot=ideal,
    )
    result = simulate_team(Team((leader, follower), leaders=(-1, 0)))
    t, e_l, e_psi = _formation_errors(result, l_d, psi_d, d)
    assert abs(e_l[0]) > 0.1
    assert abs(e_psi[0]) > 0.3
    np.testing.assert_allclose(e_l, e_l[0] * np.exp(-k_l * t), atol=0.01 * abs(e_l[0]) + 1e-4)
    np.testing.assert_allclose(
        e_psi, e_psi[0] * np.exp(-k_psi * t), atol=0.01 * abs(e_psi[0]) + 1e-4
    )


def test_formation_sample_and_footprint_conditions_are_checked_when_the_team_is_built():
    sim = SimConfig(dt=0.01, control_period=0.5, duration=5.0)
    leader = Scenario(make_controller("constant", v=0.05), start=(0, 0, 0), goal=(9, 9), sim=sim)
    fast = Scenario(make_controller("formation", k_l=3.0), start=(-0.5, 0, 0), goal=(9, 9), sim=sim)
    with pytest.raises(Exception, match=r"k_l \* control period = 1.5 >= 1"):
        Team((leader, fast), leaders=(-1, 0))
    close = fast.replace(controller=make_controller("formation", l_d=0.15, d=0.05))
    with pytest.raises(Exception, match="inside the two footprints"):
        Team((leader, close.replace(sim=leader.sim)), leaders=(-1, 0))


TEAM = {
    "name": "t",
    "simulation": {"dt": 0.01, "duration": 5.0, "on_collision": "record"},
    "controller": {"type": "constant", "v": 0.05},
    "robots": [
        {"name": "a", "start": [0, 0, 0], "goal": [1, 0]},
        {"name": "b", "start": [0, 1, 0], "goal": [1, 1], "seed": 4},
    ],
}


def _with(**changes):
    import copy

    data = copy.deepcopy(TEAM)
    for path, value in changes.items():
        node = data
        keys = path.split("__")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node[k]
        node[keys[-1]] = value
    return data


def test_parse_team_reads_the_robots_list():
    team = parse_team(TEAM, "f.yaml")
    assert team.names == ("a", "b")
    assert team.on_collision == "record"
    assert team.members[1].sim.seed == 4
    assert team.members[0].sim.seed == 0
    assert team.members[1].start == (0.0, 1.0, 0.0)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"robots__1__spead": 1}, r"f.yaml: robots\[1\] \(b\).spead: unknown key"),
        (
            {"robots__1__controller": {"type": "cartesian", "k_s": -1}},
            r"robots\[1\] \(b\): controller.k_s",
        ),
        ({"robots__0__leader": "c"}, r"robots\[0\] \(a\).leader: got 'c'"),
        ({"robots__0__leader": "a"}, "cannot follow itself"),
        ({"robots__1__name": "a"}, r"robots\[1\].name: 'a' is robot 0's too"),
        ({"simulation__on_collision": "bounce"}, "on_collision: got 'bounce'"),
        ({"robots": []}, "robots: expected a non-empty list"),
        ({"robotz": []}, "unknown top-level key"),
        ({"team": {"neighbour_rage": 1}}, "team.neighbour_rage: unknown key"),
    ],
)
def test_parse_team_errors_name_the_robot(changes, message):
    data = _with(**changes)
    with pytest.raises(ScenarioError, match=message):
        parse_team(data, "f.yaml")


def test_a_missing_start_is_named():
    data = _with()
    del data["robots"][1]["start"]
    with pytest.raises(ScenarioError, match=r"robots\[1\] \(b\).start: missing"):
        parse_team(data, "f.yaml")


def test_the_single_robot_form_is_a_team_of_one_and_the_old_loader_refuses_robots():
    team = load_team("go-to-point")
    assert team.size == 1
    alone = load_scenario("go-to-point")
    one = team.members[0]
    assert (one.start, one.goal, one.robot, one.sim) == (
        alone.start,
        alone.goal,
        alone.robot,
        alone.sim,
    )
    assert one.controller.config == alone.controller.config
    with pytest.raises(ScenarioError, match="several robots is a team"):
        parse_scenario(TEAM, "f.yaml")

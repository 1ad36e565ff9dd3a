"""The default kinematic robot cannot outrun its motors; the thesis's scenarios say when theirs
must (an ideal robot), so their figures keep their numbers."""

from __future__ import annotations

import json
import math

import pytest

from diffdrive.cli import main
from diffdrive.params import ParameterError
from diffdrive.robot import Robot
from diffdrive.scenarios import ScenarioError, list_packaged, load_scenario, load_scenarios
from diffdrive.sim import Scenario, SimConfig, simulate

# Table 3.1 (k_t = k_b = 0.01, R_a = 0.1 ohm, B = 0.1 N m s) at the 6 V supply, worked by hand:
# in steady state k_t i = B w and V = R_a i + k_b w, so w = k_t V / (R_a B + k_t k_b)
# = 0.06 / 0.0101 = 5.9406 rad/s at the wheel; on R = 1.9 cm wheels, 0.11287 m/s.
TOP_WHEEL = 0.06 / 0.0101
V_MAX = 0.019 * TOP_WHEEL


def test_the_default_robot_stops_at_the_motors_top_speed():
    assert Robot().wheel_speed_limit == pytest.approx(TOP_WHEEL, rel=1e-12)
    assert Robot(max_wheel_speed=2.0).wheel_speed_limit == 2.0
    assert math.isinf(Robot(max_wheel_speed=math.inf).wheel_speed_limit)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, "fast", True])
def test_a_bad_limit_is_refused_naming_the_field(bad):
    with pytest.raises(ParameterError, match="max_wheel_speed must be a number > 0") as exc:
        Robot(max_wheel_speed=bad)
    assert exc.value.field == "max_wheel_speed"


def test_a_bad_limit_in_a_file_is_one_clear_error(tmp_path):
    path = tmp_path / "bad.yaml"
    body = "controller: {type: cartesian, k_s: 0.4, k_theta: 0.5}\ngoal: [1, 0]\n"
    for bad in ("-3", ".nan", "-.inf"):
        path.write_text(f"robot: {{max_wheel_speed: {bad}}}\n{body}")
        with pytest.raises(ScenarioError, match="max_wheel_speed"):
            load_scenario(str(path))
    path.write_text(f"robot: {{max_wheel_speed: .inf}}\n{body}")  # no limit: allowed
    assert math.isinf(load_scenario(str(path)).robot.wheel_speed_limit)


def test_a_goal_100_km_away_is_not_reached_in_66_s(tmp_path):
    # (positions are bounded at 1e6 m; without a speed limit the law's k_s d once "reached"
    # a goal 1e9 m away in 66 s)
    out = tmp_path / "far"
    argv = ["run", "go-to-point", "--quiet", "--no-plot", "--out", str(out)]
    far = ["--set", "goal=[1e5,0]", "--set", "simulation.duration=66"]
    assert main([*argv, *far]) == 3  # a timeout, not "goal"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "timeout"
    # at most the top speed for 66 s (7.45 m), whatever the law asks for
    assert summary["path_length"] <= V_MAX * 66.0 * (1 + 1e-9)
    assert summary["path_length"] > 0.9 * V_MAX * 66.0  # and it did drive at about that


def test_time_to_a_far_goal_is_at_least_distance_over_top_speed():
    sc = load_scenario("go-to-point").replace(
        start=(0.0, 0.0, 0.0), goal=(3.0, 0.0), sim=SimConfig(dt=0.001, duration=60.0)
    )
    traj = simulate(sc)
    assert traj.status == "goal"
    # the cartesian law asks for k_s d = 1.2 m/s at 3 m; the wheels give at most V_MAX, so
    # covering 3 m less the goal tolerance takes at least that over V_MAX (26.5 s)
    reach = 3.0 - sc.sim.goal_tolerance
    assert traj.time_to_goal >= reach / V_MAX
    # facing the goal, omega = 0 and v = min(k_s d, V_MAX) with k_s = 0.4 /s: at top speed
    # until d = V_MAX / k_s (0.282 m), 24.08 s; then d decays as exp(-k_s t) to the 0.01 m
    # tolerance, ln(0.282 / 0.01) / k_s = 8.35 s: 32.43 s in all
    d_sat = V_MAX / 0.4
    expected = (3.0 - d_sat) / V_MAX + math.log(d_sat / 0.01) / 0.4
    assert traj.time_to_goal == pytest.approx(expected, abs=0.05)
    # the same law without the limit: the decay all the way, ln(3 / 0.01) / k_s = 14.26 s
    ideal = simulate(sc.replace(robot=Robot(max_wheel_speed=math.inf)))
    assert ideal.time_to_goal == pytest.approx(math.log(300.0) / 0.4, abs=0.05)
    assert ideal.time_to_goal < reach / V_MAX  # faster than any physical robot could


def test_each_wheel_is_clipped_so_a_spin_turns_at_2_r_w_over_l():
    # (v, omega) = (0, 100 rad/s) asks each wheel for 100 * L / (2 R) = 260 rad/s; both clip
    # at TOP_WHEEL, opposite ways, so the robot turns at 2 R TOP_WHEEL / L = 2.2802 rad/s
    sc = Scenario(
        lambda t, pose, goal: (0.0, 100.0),
        start=(0.0, 0.0, 0.0),
        goal=(5.0, 5.0),
        sim=SimConfig(dt=0.001, duration=0.5, stop_at_goal=False),
    )
    traj = simulate(sc)
    rate = 2 * 0.019 * TOP_WHEEL / 0.099
    assert traj.pose[-1, 2] == pytest.approx(rate * traj.time[-1], rel=1e-6)
    assert abs(traj.pose[-1, 0]) < 1e-12  # a spin in place


@pytest.mark.filterwarnings("ignore:.*outside the stability region:RuntimeWarning")
def test_every_packaged_scenario_loads_and_the_thesis_ones_say_they_need_no_limit():
    kinematic_thesis = []
    for name in list_packaged():
        scenarios = load_scenarios(name)  # (fig4.16 sweeps gains outside the region: warned)
        assert scenarios, name
        robot = scenarios[0].robot
        if name.startswith(("thesis/", "listing/")) and robot.model == "kinematic":
            kinematic_thesis.append(name)
            assert robot.max_wheel_speed == math.inf, name
    # the thesis's kinematic figures (4.16, 4.24, 4.29, 5.4, 5.7, 5.9 and its ccw variant)
    # and listings A.4-A.8
    assert len(kinematic_thesis) == 12

"""Chapter 4 checked in the simulator: stability region, wheel-loop step, packaged scenarios."""

from __future__ import annotations

import math
import warnings

import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from diffdrive.analysis.stability import analytic_condition, cartesian_error_rates, stability_map
from diffdrive.cli import main
from diffdrive.controllers import make_controller
from diffdrive.controllers.wheel_pi import ContinuousPIConfig
from diffdrive.motors import motor_transfer_function
from diffdrive.robot import Robot
from diffdrive.scenarios import load_scenarios
from diffdrive.scenarios.loader import list_packaged
from diffdrive.sim import Scenario, SimConfig, simulate, simulate_batch

# ---- (a) the stability region of eq 4.33 against simulations ---------------------------------
#
# The cartesian law is homogeneous in the distance d: v = k_s d cos(e), omega = k_theta e, so the
# heading error e obeys e' = k_s sin(e) cos(e) - k_theta e whatever d is, and d' = -k_s d cos(e)^2.
# Linearised, e' = (k_s - k_theta) e (eq 4.32). What the simulated, nonlinear system does:
#   - k_theta > k_s: e decays exponentially and the robot drives straight at the goal;
#   - k_theta < k_s: e = 0 repels, e settles at the non-zero root e* of k_s sin(2e)/2 = k_theta e.
#     The distance still shrinks (cos(e*) != 0), so the robot does reach the goal position, but
#     on a logarithmic spiral, turning at the constant rate k_theta e* for ever;
#   - k_theta = k_s: e' ~ -(2/3) k_s e^3, so e decays only like 1/sqrt(t).
# So "reaches the goal" cannot tell these apart (at k_s = 0.5, 0.7 with k_theta = 0.5 the
# packaged runs end within 1 cm); "converged" here means that the heading error dies out as well
# as the distance. The packaged scenarios switch to a straight-line law inside 1 mm of the goal,
# which hides the heading; so these runs put the goal at the origin (full floating-point
# resolution as d -> 0), turn the singular region off, and run for 40 s (long enough for the
# slowest stable mode, k_theta - k_s = 0.2, to shrink e below 1e-3; short enough that d stays far
# above the smallest double).

K_S = (0.1, 0.3, 0.5, 0.7)
K_THETA = (0.1, 0.3, 0.5, 0.7, 0.9)
DURATION = 40.0
CONVERGED_RAD = 0.01
IDEAL = Robot(max_wheel_speed=math.inf)  # the analysis's unicycle: no motor speed limit


def _cartesian(k_s, k_theta):
    if analytic_condition(k_s, k_theta):
        return make_controller("cartesian", k_s=k_s, k_theta=k_theta, singular_radius=0.0)
    with pytest.warns(RuntimeWarning, match="eq 4.33"):
        return make_controller("cartesian", k_s=k_s, k_theta=k_theta, singular_radius=0.0)


@pytest.fixture(scope="module")
def grid():
    sim = SimConfig(
        dt=1e-3, duration=DURATION, goal_tolerance=1e-200, stop_at_goal=False, record_dt=0.05
    )
    pairs = [(a, b) for a in K_S for b in K_THETA]
    scenarios = [
        Scenario(_cartesian(a, b), start=(-1.0, -1.0, 0.0), goal=(0.0, 0.0), robot=IDEAL, sim=sim)
        for a, b in pairs
    ]
    out = {}
    for (a, b), traj in zip(pairs, simulate_batch(scenarios), strict=True):
        x, y, th = traj.pose.T
        d = np.hypot(x, y)
        e = np.angle(np.exp(1j * (np.arctan2(-y, -x) - th)))
        out[a, b] = {"traj": traj, "d": d, "e": e}
    return out


def _converged(run):
    return abs(run["e"][-1]) < CONVERGED_RAD and run["d"][-1] < 0.1 * run["d"][0]


def test_stability_map_matches_simulated_grid(grid):
    analytic = stability_map(K_S, K_THETA, "cartesian")
    simulated = np.array([[_converged(grid[a, b]) for b in K_THETA] for a in K_S])
    assert simulated.tolist() == analytic.tolist()
    assert analytic.any()
    assert not analytic.all()


def test_position_converges_on_both_sides_of_the_boundary(grid):
    # the instability is in the heading, not in the distance
    for run in grid.values():
        assert run["d"][-1] < 0.5 * run["d"][0]


def _fixed_point(k_s, k_theta):
    return brentq(lambda e: 0.5 * k_s * math.sin(2 * e) - k_theta * e, 1e-9, math.pi / 2)


@pytest.mark.parametrize(("k_s", "k_theta"), [(a, b) for a in K_S for b in K_THETA if b < a])
def test_unstable_gains_spiral_with_a_fixed_heading_error(grid, k_s, k_theta):
    run = grid[k_s, k_theta]
    e_star = _fixed_point(k_s, k_theta)
    assert e_star > 0.3
    assert run["e"][-1] == pytest.approx(e_star, abs=5e-3)
    # it keeps turning at k_theta e*: the heading winds on without bound
    omega = run["traj"].command[-1, 1]
    assert omega == pytest.approx(k_theta * e_star, rel=0.02)
    th = run["traj"].pose[:, 2]
    assert th[-1] - th[len(th) // 2] == pytest.approx(k_theta * e_star * DURATION / 2, rel=0.05)


@pytest.mark.parametrize(("k_s", "k_theta"), [(a, b) for a in K_S for b in K_THETA])
def test_heading_error_follows_the_error_dynamics(grid, k_s, k_theta):
    # the analysis's nonlinear error dynamics, integrated accurately, predict the simulated
    # heading error at every gain (the boundary's slow 1/sqrt(t) decay included)
    run = grid[k_s, k_theta]
    sol = solve_ivp(
        lambda t, z: cartesian_error_rates(z, k_s, k_theta),
        (0.0, DURATION),
        [math.sqrt(2.0), math.pi / 4],
        rtol=1e-10,
        atol=1e-13,
    )
    predicted = sol.y[1, -1]
    assert run["e"][-1] == pytest.approx(predicted, abs=2e-3)
    if k_theta == k_s:
        assert 0.1 < run["e"][-1] < 0.4  # still decaying, far from zero after 40 s


# ---- (b) the eq 4.2 wheel loop on the dynamic model ------------------------------------------
#
# The simulator's continuous loop puts its output in volts straight onto the motor (through the
# 8-bit PWM quantisation), so its plant is eq 3.15 with the Table 3.1 motor and k_pwm = 1, not
# the analysis's "our plant" with k_pwm = 3.3. The prediction below is built here with
# python-control for that plant. The step is 0.6 rad/s, small enough that no design's command
# (peak about 9 V per rad/s of step for design 3) reaches the 6 V supply.

STEP = 0.6


@pytest.mark.parametrize(("g", "z"), [(7.5, 1.0), (5.0, 5.0), (9.0, 5.5)])
def test_wheel_step_matches_the_analysis(g, z):
    robot = Robot(model="dynamic", wheel_loop=ContinuousPIConfig(g=g, z=z))
    plant = motor_transfer_function(robot.motor)  # volts -> wheel speed, k_pwm = 1
    pi = control.tf([g, g * z], [1.0, 0.0])
    lowpass = control.tf([100.0**2], [1.0, 200.0, 100.0**2])
    closed = control.feedback(plant * pi * lowpass, 1)
    t = np.linspace(0.0, 15.0, 30001)
    predicted = control.step_info(closed, T=t, SettlingTimeThreshold=0.02)

    sc = Scenario(
        make_controller("constant", v=STEP * robot.wheel_radius, omega=0.0),
        goal=(100.0, 0.0),
        robot=robot,
        sim=SimConfig(dt=1e-3, duration=6.0, record_dt=1e-3, stop_at_goal=False),
    )
    traj = simulate(sc)
    assert np.abs(traj.pwm).max() < 255  # never saturated
    wheel = traj.wheel_speed[:, 0]
    info = control.step_info(wheel, traj.time, yfinal=STEP, SettlingTimeThreshold=0.02)
    assert info["SettlingTime"] == pytest.approx(predicted["SettlingTime"], rel=0.10)
    assert info["Overshoot"] == pytest.approx(
        predicted["Overshoot"], rel=0.10, abs=0.5
    )  # percentage points floor for design 1's zero overshoot
    assert wheel[-1] == pytest.approx(STEP, rel=0.02)


def test_wheel_step_prediction_depends_on_the_design():
    # guard: the three designs really are distinguishable at the 10 % level
    robot = Robot(model="dynamic")
    plant = motor_transfer_function(robot.motor)
    t = np.linspace(0.0, 15.0, 30001)
    ts = []
    for g, z in [(7.5, 1.0), (5.0, 5.0), (9.0, 5.5)]:
        k = control.tf([g, g * z], [1.0, 0.0]) * control.tf([1e4], [1.0, 200.0, 1e4])
        ts.append(control.step_info(control.feedback(plant * k, 1), T=t)["SettlingTime"])
    assert (
        min(abs(a - b) / max(a, b) for a, b in [(ts[0], ts[1]), (ts[0], ts[2]), (ts[1], ts[2])])
        > 0.2
    )


# ---- (c) the packaged Chapter 4 scenarios --------------------------------------------------
FIG4 = [n for n in list_packaged() if n.startswith("thesis/fig4.")]


def test_every_chapter_4_figure_has_a_scenario():
    assert {"thesis/fig4.16", "thesis/fig4.20", "thesis/fig4.24", "thesis/fig4.28"} <= set(FIG4)
    assert "thesis/fig4.29" in FIG4


@pytest.mark.parametrize("name", FIG4)
def test_packaged_scenario_loads_runs_and_reaches_where_the_thesis_says(name):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        scenarios = load_scenarios(name)
    assert scenarios
    assert all(sc.description for sc in scenarios)
    # exactly the gains outside the region k_theta > k_s warn
    outside = []
    for sc in scenarios:
        cfg = sc.controller.config
        if not analytic_condition(cfg.k_s, cfg.k_theta):
            outside.append(cfg.k_s)
    assert len(caught) == len(outside)
    trajs = simulate_batch(scenarios) if len(scenarios) > 1 else [simulate(scenarios[0])]
    for sc, traj in zip(scenarios, trajs, strict=True):
        assert traj.status in {"goal", "timeout"}
        cfg = sc.controller.config
        if analytic_condition(cfg.k_s, cfg.k_theta):
            assert traj.reached_goal, sc.name


def test_sweep_scenarios_follow_the_listings():
    cart = load_scenarios("thesis/fig4.16", ["controller.k_s=0.3"])
    assert len(cart) == 1
    assert cart[0].controller.config.k_theta == 0.5
    with pytest.warns(RuntimeWarning, match="eq 4.53"):
        post = load_scenarios("thesis/fig4.24")
    assert [sc.controller.config.k_s for sc in post] == [0.1, 0.3, 0.5, 0.7]
    assert {sc.controller.config.k_theta for sc in post} == {0.4}  # listing A.5
    assert post[0].goal == pytest.approx((1.0, 1.0, math.pi / 2))


def test_hardware_scenarios_are_the_robot():
    for name in ("thesis/fig4.20", "thesis/fig4.28"):
        (sc,) = load_scenarios(name)
        assert sc.robot.model == "dynamic"
        assert sc.robot.encoder == "single"
        assert sc.robot.ticks_per_rev == 20
        assert sc.robot.wheel_loop.kp == 50
        assert sc.robot.wheel_loop.ki == 5
        assert not sc.robot.wheel_loop.signed
        assert sc.sim.control_period == 0.1
        assert sc.sim.feedback == "odometry"
        cfg = sc.controller.config
        assert cfg.v_max == 0.10
        assert cfg.stop_radius == 0.04
        traj = simulate(sc)
        assert traj.reached_goal
        # odometry drifts, but by less than the stop radius by the time the goal is reached
        assert 0.0 < traj.odometry_error < 0.04


def test_square_path_passes_every_corner_within_the_lookahead():
    (sc,) = load_scenarios("thesis/fig4.29")
    traj = simulate(sc)
    assert traj.reached_goal
    cfg = sc.controller.config
    xy = traj.pose[:, :2]
    for wx, wy in cfg.waypoints[:-1]:
        assert np.hypot(xy[:, 0] - wx, xy[:, 1] - wy).min() < cfg.lookahead
    assert traj.mode_switches == len(cfg.waypoints) - 1


def test_cli_runs_a_sweep_and_one_gain(tmp_path):
    assert (
        main(["run", "thesis/fig4.29", "--no-plot", "--quiet", "--out", str(tmp_path / "a")]) == 0
    )
    assert any((tmp_path / "a").rglob("summary.json"))
    args = ["run", "thesis/fig4.16", "--set", "controller.k_s=0.3", "--no-plot", "--quiet"]
    assert main([*args, "--out", str(tmp_path / "b")]) == 0
    assert len(list((tmp_path / "b").rglob("summary.json"))) == 1

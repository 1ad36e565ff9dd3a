"""The Gymnasium environments: registration, check_env, determinism, physics, rewards."""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import diffdrive.gym as dgym
from diffdrive.motors import MotorParams
from diffdrive.params import ParameterError
from diffdrive.robot import Robot
from diffdrive.scenarios import load_scenario
from diffdrive.sim import simulate
from diffdrive.world import distance

# The thesis robot's limits, from its parameters (R = 1.9 cm, L = 9.9 cm, Table 3.1 motor):
# the wheel's steady speed at full supply is the motor's DC gain [rad/s/V] times 6 V.
_R, _L = 0.019, 0.099
_W_MAX = MotorParams().dc_gain * 6.0
_V_MAX = _R * _W_MAX
_OM_MAX = 2.0 * _R * _W_MAX / _L

VARIANTS = [
    ("diffdrive/GoToPose-v0", {}),
    ("diffdrive/GoToPose-v0", {"action_type": "wheels"}),
    ("diffdrive/GoToPose-v0", {"scenario": "go-to-point"}),
    ("diffdrive/Navigate-v0", {}),
    ("diffdrive/Navigate-v0", {"scenario": "worlds/maze"}),
    ("diffdrive/Navigate-v0", {"scenario": "worlds/clutter", "action_type": "wheels"}),
]


def test_every_registered_env_is_listed():
    ids = sorted(k for k in gym.registry if k.startswith("diffdrive/"))
    assert ids == sorted(dgym.ENV_IDS)


@pytest.mark.parametrize(("env_id", "kwargs"), VARIANTS)
def test_check_env_passes(env_id, kwargs):
    # warnings are errors in this suite, so check_env's warnings fail the test too
    env = gym.make(env_id, render_mode="rgb_array", **kwargs)
    check_env(env.unwrapped)
    env.close()


def test_import_diffdrive_registers_nothing_and_the_module_prefix_registers():
    code = (
        "import diffdrive, gymnasium as gym\n"
        "assert not any(k.startswith('diffdrive/') for k in gym.registry)\n"
        "env = gym.make('diffdrive.gym:diffdrive/GoToPose-v0')\n"
        "print(env.reset(seed=0)[0].shape)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "(7,)"


def _rollout(env, seed, steps=150):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(1)
    out = [obs]
    for _ in range(steps):
        a = rng.uniform(-1, 1, 2).astype(np.float32)
        obs, r, term, trunc, _ = env.step(a)
        out.append(np.concatenate([obs, [r, term, trunc]]))
        if term or trunc:
            obs, _ = env.reset()
            out.append(obs)
    return out


@pytest.mark.parametrize("env_id", dgym.ENV_IDS)
def test_same_seed_same_episodes_bit_for_bit(env_id):
    a = _rollout(gym.make(env_id, duration=3.0), seed=7)
    b = _rollout(gym.make(env_id, duration=3.0), seed=7)
    c = _rollout(gym.make(env_id, duration=3.0), seed=8)
    assert len(a) == len(b)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0])
    # the same environment again after other episodes
    env = gym.make(env_id, duration=3.0)
    _rollout(env, seed=3)
    d = _rollout(env, seed=7)
    assert all(np.array_equal(x, y) for x, y in zip(a, d, strict=True))


def _law(env_like_pose, goal):
    """Steer at the goal: v 5 cm/s, omega 1.5 x bearing error (|omega| <= 1 rad/s)."""
    x, y, th = env_like_pose
    err = math.atan2(goal[1] - y, goal[0] - x) - th
    err = math.atan2(math.sin(err), math.cos(err))
    # as float32 actions, then back: exactly what the environment receives
    a = np.array([0.05 / _V_MAX, max(-1.0, min(1.0, 1.5 * err)) / _OM_MAX], dtype=np.float32)
    return a, (float(a[0]) * _V_MAX, float(a[1]) * _OM_MAX)


@pytest.mark.parametrize("name", ["worlds/maze", "worlds/corridor"])
def test_the_plant_is_the_simulators(name):
    # the same law run by simulate() (Python controller) and through the environment must
    # give the same poses at every control sample, bit for bit, and end the same way
    sc = load_scenario(name)
    sc = sc.replace(sim=replace(sc.sim, duration=40.0))
    env = gym.make("diffdrive/Navigate-v0", scenario=sc).unwrapped
    env.reset(seed=0)
    goal = sc.goal
    traj = simulate(sc.replace(controller=lambda t, pose, g: _law(pose, goal)[1]))
    poses = []
    term = trunc = False
    info = {}
    while not (term or trunc):
        a, _ = _law(env.pose, goal)
        _, _, term, trunc, info = env.step(a)
        poses.append(env.pose)
    assert np.array_equal(poses[-1], np.array(traj.final_pose))
    assert info["collided"] == traj.collided
    assert info["is_success"] == traj.reached_goal
    # intermediate samples: the recorded rows at each control sample
    ce = sc.sim.control_every
    rows = {round(t / (sc.sim.dt * ce)): i for i, t in enumerate(traj.time)}
    checked = 0
    for k, pose in enumerate(poses[:-1], start=1):
        if k in rows:
            i = rows[k]
            assert np.array_equal(traj.pose[i], pose)
            checked += 1
    assert checked > 10


def test_actions_are_bounded_by_the_robot():
    env = gym.make("diffdrive/GoToPose-v0").unwrapped
    v_max, om_max, w_max = env.limits
    assert v_max == pytest.approx(_V_MAX, rel=1e-12)
    assert om_max == pytest.approx(_OM_MAX, rel=1e-12)
    assert w_max == pytest.approx(_W_MAX, rel=1e-12)
    assert _V_MAX == pytest.approx(0.1129, abs=1e-4)  # the thesis robot's top speed
    _obs0, _ = env.reset(seed=0)
    x0, y0, th0 = env.pose
    obs, *_ = env.step(np.array([1.0, 0.0], dtype=np.float32))
    # straight at v_max for one 0.1 s period
    x1, y1, th1 = env.pose
    assert math.hypot(x1 - x0, y1 - y0) == pytest.approx(0.1 * _V_MAX, rel=1e-9)
    assert th1 == pytest.approx(th0, abs=1e-15)
    assert obs[5] == pytest.approx(_V_MAX, rel=1e-6)
    # full speed and full turn ask the right wheel for twice its limit: both halve
    obs, *_ = env.step(np.array([1.0, 1.0], dtype=np.float32))
    assert (obs[5], obs[6]) == pytest.approx((_V_MAX / 2, _OM_MAX / 2), rel=1e-6)
    # beyond [-1, 1] is clipped
    obs, *_ = env.step(np.array([5.0, 0.0], dtype=np.float32))
    assert obs[5] == pytest.approx(_V_MAX, rel=1e-6)
    wheels = gym.make("diffdrive/GoToPose-v0", action_type="wheels").unwrapped
    wheels.reset(seed=0)
    obs, *_ = wheels.step(np.array([-1.0, 1.0], dtype=np.float32))
    assert (obs[5], obs[6]) == pytest.approx((0.0, _OM_MAX), rel=1e-6, abs=1e-9)


def _potential(pose, goal, heading_weight=0.1):
    d = math.hypot(goal[0] - pose[0], goal[1] - pose[1])
    if goal[3]:
        e = math.atan2(math.sin(goal[2] - pose[2]), math.cos(goal[2] - pose[2]))
        d += heading_weight * abs(e)
    return d


def test_reward_terms_and_goal():
    env = gym.make("diffdrive/GoToPose-v0", goal_heading=False).unwrapped
    obs, _ = env.reset(seed=4)
    goal = env.goal
    assert obs[0] == pytest.approx(math.hypot(goal[0], goal[1]), rel=1e-6)  # starts at 0, 0
    total = 0.0
    while True:
        before = _potential(env.pose, goal)
        x, y, th = env.pose
        err = math.atan2(goal[1] - y, goal[0] - x) - th
        err = math.atan2(math.sin(err), math.cos(err))
        a = np.array([math.cos(err) * 0.6, 2.0 * err / _OM_MAX * 2.0], dtype=np.float32)
        obs, r, term, trunc, info = env.step(a)
        t = info["reward_terms"]
        assert r == pytest.approx(sum(t.values()), abs=1e-12)
        assert t["progress"] == pytest.approx(
            10.0 * (before - _potential(env.pose, goal)), abs=1e-9
        )
        assert t["time"] == -0.01
        total += r
        if term or trunc:
            break
    assert term
    assert not trunc
    assert info["is_success"]
    assert not info["collided"]
    assert t["goal"] == 10.0
    assert math.hypot(*(env.pose[:2] - goal[:2])) <= 0.05


def test_collision_terminates():
    env = gym.make("diffdrive/Navigate-v0").unwrapped
    env.reset(seed=2)
    for _ in range(1000):
        _obs, _r, term, trunc, info = env.step(np.array([1.0, 0.0], dtype=np.float32))
        if term or trunc:
            break
    assert term
    assert info["collided"]
    assert not info["is_success"]
    assert info["reward_terms"]["collision"] == -10.0
    world = env._batch.world(0)
    radius = Robot().footprint_radius
    assert float(distance(world, env.pose[:2])) - radius <= 0.0
    # one step earlier (0.1 s at most 1.13 cm back) it was still free
    back = env.pose[:2] - 0.1 * _V_MAX * np.array([math.cos(env.pose[2]), math.sin(env.pose[2])])
    assert float(distance(world, back)) - radius > -0.0114


def test_truncation_at_the_duration():
    env = gym.make("diffdrive/GoToPose-v0", duration=1.0)
    env.reset(seed=0)
    flags = [env.step(np.zeros(2, dtype=np.float32))[2:4] for _ in range(10)]
    # 1 s of 0.1 s periods: truncated on the tenth step, never terminated
    assert flags[:9] == [(False, False)] * 9
    assert flags[9] == (False, True)
    with pytest.raises(gym.error.ResetNeeded):
        env.unwrapped.step(np.zeros(2, dtype=np.float32))


def test_random_worlds_leave_start_and_goal_free():
    env = gym.make("diffdrive/Navigate-v0").unwrapped
    radius = Robot().footprint_radius
    starts = set()
    for seed in range(20):
        obs, _ = env.reset(seed=seed)
        world = env._batch.world(0)
        assert world.n_circles == 8
        assert float(distance(world, env.pose[:2])) >= radius + 0.05 - 1e-12
        assert float(distance(world, env.goal[:2])) >= radius + 0.05 - 1e-12
        assert math.hypot(*(env.goal[:2] - env.pose[:2])) >= 1.0
        assert obs.shape == (7 + 16,)
        assert np.all(obs[7:] <= 1.0)
        starts.add(tuple(env.pose))
    assert len(starts) == 20


def test_scenario_start_and_goal():
    env = gym.make("diffdrive/Navigate-v0", scenario="worlds/maze")
    obs, _ = env.reset(seed=0)
    # maze: start (0.25, 0.25, 0), goal (1.7, 1.7): 1.45 sqrt(2) m away at 45 degrees
    assert obs[0] == pytest.approx(1.45 * math.sqrt(2), rel=1e-6)
    assert (obs[1], obs[2]) == pytest.approx((math.sqrt(0.5), math.sqrt(0.5)), rel=1e-6)
    # its nearest-point sensor: the floor wall 0.25 m below, straight down (-pi/2)
    assert obs[7:] == pytest.approx([0.25, 0.0, -1.0], abs=1e-6)


def test_render_draws_a_frame():
    env = gym.make("diffdrive/Navigate-v0", render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (480, 480, 3)
    assert frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 10


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_obstacels": 3}, "did you mean 'n_obstacles'"),
        ({"action_type": "pwm"}, "action_type must be"),
        ({"scenario": "worlds/maze", "n_obstacles": 3}, "takes its settings from the scenario"),
        ({"reward": {"goall": 1.0}}, "did you mean 'goal'"),
        ({"reward": {"goal": -1.0}}, "finite and >= 0"),
        ({"arena": (0, 0, 0.1, 0.1)}, "room for the robot"),
    ],
)
def test_bad_options_are_one_line_errors(kwargs, message):
    with pytest.raises(ParameterError, match=message):
        gym.make("diffdrive/Navigate-v0", **kwargs)


def test_gotopose_refuses_obstacles_and_bad_actions():
    with pytest.raises(ParameterError, match="Navigate-v0"):
        gym.make("diffdrive/GoToPose-v0", scenario="worlds/maze")
    env = gym.make("diffdrive/GoToPose-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match="render_mode"):
        dgym.GoToPoseEnv(render_mode="human")

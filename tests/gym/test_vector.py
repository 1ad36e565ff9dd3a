"""The compiled vector environment against Gymnasium's own SyncVectorEnv of the single env."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import diffdrive.gym as dgym
from diffdrive.gym.task import Batch, build_task


@pytest.mark.parametrize("env_id", dgym.ENV_IDS)
def test_vector_equals_sync_vector_env(env_id):
    # Gymnasium's SyncVectorEnv implements next-step autoreset itself; ours must agree with
    # it bit for bit, through episode ends (short episodes: 2 s, 20 steps)
    n = 5
    ours = gym.make_vec(env_id, num_envs=n, duration=2.0)
    ref = gym.make_vec(env_id, num_envs=n, vectorization_mode="sync", duration=2.0)
    assert isinstance(ours, dgym.DiffDriveVectorEnv)
    assert isinstance(ref, gym.vector.SyncVectorEnv)
    assert ours.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert ours.single_observation_space == ref.single_observation_space
    assert ours.single_action_space == ref.single_action_space
    o1, _ = ours.reset(seed=11)
    o2, _ = ref.reset(seed=11)
    assert np.array_equal(o1, o2)
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(70):
        a = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        r1 = ours.step(a)
        r2 = ref.step(a)
        for x, y in zip(r1[:4], r2[:4], strict=True):
            assert np.array_equal(x, y)
        if "is_success" not in r2[4]:  # every robot restarted: Sync has no info at all
            assert not r1[4]["_is_success"].any()
            continue
        for key in ("is_success", "collided"):
            assert np.array_equal(r1[4][key], r2[4][key])
            assert np.array_equal(r1[4][f"_{key}"], r2[4][f"_{key}"])
        for term in ("progress", "time", "goal", "collision"):
            assert np.array_equal(r1[4]["reward_terms"][term], r2[4]["reward_terms"][term])
        ends += int(np.sum(r1[2] | r1[3]))
    assert ends >= n  # every robot ended at least one episode (and was autoreset)
    # reset without a seed: every robot's next episode, in both
    assert np.array_equal(ours.reset()[0], ref.reset()[0])


def test_next_step_autoreset():
    envs = gym.make_vec("diffdrive/GoToPose-v0", num_envs=3, duration=0.5)
    envs.reset(seed=0)
    zero = np.zeros((3, 2), dtype=np.float32)
    for _ in range(4):
        _, _, term, trunc, _ = envs.step(zero)
        assert not (term | trunc).any()
    obs, reward, term, trunc, info = envs.step(zero)  # 0.5 s: all truncated
    assert trunc.all()
    assert not term.any()
    single = gym.make("diffdrive/GoToPose-v0", duration=0.5).unwrapped
    single.reset(seed=1)
    first_of_next, _ = single.reset()
    obs, reward, term, trunc, info = envs.step(np.ones((3, 2), dtype=np.float32))
    # the action is ignored: each robot starts its next episode, reward 0, no flags
    assert np.array_equal(reward, np.zeros(3))
    assert not (term | trunc).any()
    assert not info["_is_success"].any()
    assert np.array_equal(obs[1], first_of_next)
    assert (obs[:, 5:7] == 0.0).all()  # at rest: the ones were not applied


def test_parallel_equals_serial():
    task = build_task("navigate")
    n = 64
    a, b = Batch(task, n, parallel=False), Batch(task, n, parallel=True)
    for x in (a, b):
        x.bases[:] = np.arange(n, dtype=np.uint64) * 12345
        x.reset(np.ones(n, dtype=np.bool_))
    rng = np.random.default_rng(5)
    auto = np.zeros(n, dtype=np.bool_)
    for _ in range(100):
        act = rng.uniform(-1, 1, (n, 2))
        a.step(act, auto)
        b.step(act, auto)
        assert np.array_equal(a.obs, b.obs)
        assert np.array_equal(a.reward, b.reward)
        auto = a.terminated | a.truncated
    assert np.array_equal(a.st, b.st, equal_nan=True)  # (first goal time is nan until reached)


def test_reset_mask_and_seed_lists():
    envs = gym.make_vec("diffdrive/Navigate-v0", num_envs=4)
    o, _ = envs.reset(seed=[5, 6, 7, 8])
    o2, _ = gym.make_vec("diffdrive/Navigate-v0", num_envs=4).reset(seed=5)
    assert np.array_equal(o, o2)  # an int seed s seeds robot i with s + i
    envs.step(np.ones((4, 2), dtype=np.float32))
    mask = np.array([True, False, True, False])
    o3, _ = envs.reset(seed=[5, None, 7, None], options={"reset_mask": mask})
    assert np.array_equal(o3[mask], o[mask])
    assert not np.array_equal(o3[~mask], o[~mask])
    with pytest.raises(ValueError, match="reset_mask"):
        envs.reset(options={"reset_mask": [1, 0]})
    with pytest.raises(ValueError, match="num_envs"):
        dgym.GoToPoseVectorEnv(0)
    with pytest.raises(ValueError, match="shape"):
        envs.step(np.zeros((3, 2)))


def test_vector_render_draws_robot_zero():
    envs = gym.make_vec("diffdrive/Navigate-v0", num_envs=3, render_mode="rgb_array")
    envs.reset(seed=0)
    frame = envs.render()
    single = gym.make("diffdrive/Navigate-v0", render_mode="rgb_array")
    single.reset(seed=0)  # robot 0 of a vector env reset with seed 0
    assert np.array_equal(frame, single.render())

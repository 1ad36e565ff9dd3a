"""A batch stated as arrays: ``simulate_batch(scenario, starts=..., goals=..., seeds=...)``.

Robot ``i`` must run exactly as ``simulate()`` runs the scenario with ``starts[i]``,
``goals[i]`` and ``seeds[i]`` (the simulator's promise: a run is the same alone or in a
batch), and the result's arrays must say what each robot's trajectory says. One case is
checked against the closed-form motion of an open-loop robot instead.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from diffdrive.controllers import make_controller
from diffdrive.params import ParameterError
from diffdrive.scenarios.loader import load_scenario
from diffdrive.sim import BatchRecording, BatchResult, Scenario, SimConfig, simulate, simulate_batch


def _alone(sc: Scenario, start, goal, seed: int) -> Scenario:
    return sc.replace(
        start=tuple(start), goal=tuple(goal), sim=dataclasses.replace(sc.sim, seed=int(seed))
    )


def _arrays(sc: Scenario, n: int):
    i = np.arange(n)
    starts = np.array(sc.start) + np.stack([0.01 * i, -0.01 * i, 0.05 * i], axis=1)
    goals = np.tile(np.array(sc.goal), (n, 1))
    goals[:, 0] += 0.02 * i
    seeds = 3 * i + 1
    return starts, goals, seeds


@pytest.mark.parametrize("n", [3, 12])  # below SMALL_BATCH: one after another; above: parallel
@pytest.mark.parametrize(
    ("name", "overrides"),
    [
        # noise in the plant: slip and missed ticks drawn from each robot's seed
        (
            "go-to-point",
            [
                "simulation.duration=3.0",
                "simulation.faults.slip=0.1",
                "simulation.faults.missed_tick_prob=0.05",
            ],
        ),
        # obstacles and a sensor, a law with modes
        ("worlds/clutter", ["simulation.duration=4.0"]),
        # a pose filter on beacons, driven on its estimate
        ("estimation/figure-eight-ekf", ["simulation.duration=2.0"]),
        # goals with a heading (the posture law)
        ("posture", []),
    ],
)
def test_each_robot_runs_as_simulate_runs_it(name, overrides, n, same_trajectory):
    if name == "posture":
        law = make_controller("posture", k_s=0.1, k_theta=0.4)
        sc = Scenario(law, goal=(1.0, 1.0, math.pi / 2), sim=SimConfig(duration=3.0))
    else:
        sc = load_scenario(name, overrides)
    starts, goals, seeds = _arrays(sc, n)
    out = simulate_batch(sc, starts=starts, goals=goals, seeds=seeds, record=False)
    assert isinstance(out, BatchResult)
    assert len(out) == n
    for i in range(n):
        one = simulate(_alone(sc, starts[i], goals[i], seeds[i]), record=False)
        same_trajectory(one, out[i])
        same_trajectory(one, simulate(out.scenario_of(i), record=False))
        # the arrays say what the trajectory says
        assert tuple(out.final_pose[i]) == one.final_pose
        assert tuple(out.final_pose_odom[i]) == one.final_pose_odom
        assert out.status[i] == one.status
        assert out.path_length[i] == one.path_length
        assert out.reached_goal[i] == one.reached_goal
        assert out.collided[i] == one.collided
        if one.time_to_goal is None:
            assert math.isnan(out.time_to_goal[i])
        else:
            assert out.time_to_goal[i] == one.time_to_goal
        if one.min_clearance is None:
            assert out.min_clearance[i] == math.inf
        else:
            assert out.min_clearance[i] == one.min_clearance
        assert out.final_distance[i] == pytest.approx(one.final_distance, abs=1e-15)


def test_recorded_and_streamed_arrays_give_what_simulate_gives(tmp_path, same_trajectory):
    sc = load_scenario("worlds/clutter", ["simulation.duration=2.0"])
    starts, goals, seeds = _arrays(sc, 9)
    mem = simulate_batch(sc, starts=starts, goals=goals, seeds=seeds)
    disk = simulate_batch(sc, starts=starts, goals=goals, seeds=seeds, stream=tmp_path / "r.npz")
    assert isinstance(mem, BatchResult)
    assert isinstance(disk, BatchRecording)
    for i in range(9):
        one = simulate(_alone(sc, starts[i], goals[i], seeds[i]))
        assert len(one.time) > 2  # recorded, not only the two ends
        same_trajectory(one, mem[i])
        same_trajectory(one, disk[i])
        assert tuple(mem.final_pose[i]) == one.final_pose
    disk.close()


def test_open_loop_robots_end_where_the_arithmetic_puts_them():
    # v = 0.1 m/s, omega = 0 for 2 s: every robot drives 0.2 m along its own heading, from
    # its own start (the default robot's top speed is far above 0.1 m/s); nothing is in the
    # way and the goals are out of reach, so every run times out after 0.2 m of path
    sc = Scenario(
        make_controller("constant", v=0.1),
        goal=(50.0, 50.0),
        sim=SimConfig(duration=2.0, stop_at_goal=False),
    )
    heading = np.array([0.0, math.pi / 2, math.pi, -math.pi / 4, 1.0, 2.5, -2.0, 0.3, 0.7])
    starts = np.stack([np.arange(9.0), -np.arange(9.0), heading], axis=1)
    out = simulate_batch(sc, starts=starts, record=False)
    expect_x = starts[:, 0] + 0.2 * np.cos(heading)
    expect_y = starts[:, 1] + 0.2 * np.sin(heading)
    np.testing.assert_allclose(out.final_pose[:, 0], expect_x, atol=1e-9)
    np.testing.assert_allclose(out.final_pose[:, 1], expect_y, atol=1e-9)
    np.testing.assert_allclose(out.final_pose[:, 2], heading, atol=1e-12)
    np.testing.assert_allclose(out.path_length, 0.2, atol=1e-9)
    assert out.status.tolist() == ["timeout"] * 9
    assert not out.reached_goal.any()
    assert np.all(np.isnan(out.time_to_goal))
    assert np.all(out.min_clearance == math.inf)
    np.testing.assert_allclose(
        out.final_distance, np.hypot(50.0 - expect_x, 50.0 - expect_y), atol=1e-9
    )
    # omitted goals and seeds are the scenario's, for every robot
    assert out.goals.tolist() == [[50.0, 50.0]] * 9
    assert out.seeds.tolist() == [sc.sim.seed] * 9


def test_the_result_is_a_read_only_sequence_of_trajectories():
    sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5), goal=(0.0, 0.0))
    starts = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, -1.0, 0.0]]
    out = simulate_batch(sc, starts=starts, record=False)
    assert out[0] is out[0]  # built once, then kept
    assert out[-1] is out[2]
    assert [t.final_pose for t in out[1:]] == [out[1].final_pose, out[2].final_pose]
    assert [t.final_pose for t in out] == [tuple(p) for p in out.final_pose]
    with pytest.raises(IndexError):
        out[3]
    with pytest.raises(TypeError):
        out["a"]
    for name in ("final_pose", "status", "time_to_goal", "starts", "seeds"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(out, name)[0] = 0
    assert "3 runs" in repr(out)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({}, "needs starts, goals or seeds"),
        ({"starts": [[0.0, 0.0]]}, r"starts must have shape \(n, 3\)"),
        ({"starts": [0.0, 0.0, 0.0]}, r"starts must have shape \(n, 3\)"),
        ({"starts": [["a", 0.0, 0.0]]}, "starts must be an array of numbers"),
        ({"goals": [[1.0, math.nan]]}, r"goals\[0\] must be finite"),
        ({"goals": [[1.0, 2.0, 3.0, 4.0]]}, r"\(n, 2\) or \(n, 3\)"),
        ({"seeds": [1.5, 2.0]}, "seeds must be a 1-D array of integers"),
        ({"seeds": [[1, 2]]}, "seeds must be a 1-D array of integers"),
        ({"seeds": [1, -2]}, "seeds must be >= 0"),
        ({"starts": [[0.0, 0.0, 0.0]] * 3, "seeds": [1, 2]}, "3 starts, 2 seeds"),
    ],
)
def test_bad_arrays_get_one_line_errors(kwargs, message):
    sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5))
    with pytest.raises(ParameterError, match=message):
        simulate_batch(sc, record=False, **kwargs)


def test_what_an_array_batch_cannot_run_is_refused_before_it_starts():
    sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5))
    python = sc.replace(controller=lambda t, pose, goal: (0.1, 0.0))
    with pytest.raises(ParameterError, match="Python controller"):
        simulate_batch(python, starts=[[0.0, 0.0, 0.0]])
    with pytest.raises(ParameterError, match="go with one scenario"):
        simulate_batch([sc, sc], starts=[[0.0, 0.0, 0.0]] * 2)
    with pytest.raises(ParameterError, match="sequence of scenarios or one scenario"):
        simulate_batch(42)  # type: ignore[call-overload]
    walls = load_scenario("worlds/clutter")
    inside = walls.obstacles[0]["circle"]["center"]
    with pytest.raises(ParameterError, match=r"starts\[1\]"):
        simulate_batch(walls, starts=[list(walls.start), [*inside, 0.0]], record=False)
    with pytest.raises(ParameterError, match=r"goals\[0\]"):
        simulate_batch(walls, goals=[inside], record=False)


def test_no_robots_is_an_empty_result():
    sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5))
    out = simulate_batch(sc, starts=np.zeros((0, 3)), record=False)
    assert len(out) == 0
    assert out.final_pose.shape == (0, 3)
    assert list(out) == []


def test_a_big_batch_starts_with_a_short_slice(monkeypatch):
    # the first slice of a batch holds about _FIRST_BATCH_SLICE robot-steps, so Ctrl-C is
    # honoured soon even for many robots: 20 robots and 2,000 robot-steps -> 100 steps, not
    # the 2,048 of a single run; the slices change nothing in the result
    from diffdrive.sim import slices

    sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5), sim=SimConfig(duration=0.5))
    starts = np.stack([np.linspace(-1, 1, 20), np.zeros(20), np.zeros(20)], axis=1)
    whole = simulate_batch(sc, starts=starts, record=False)
    monkeypatch.setattr(slices, "_FIRST_BATCH_SLICE", 2000)
    seen = []
    with slices.reporting(lambda done, total: seen.append((done, total))):
        sliced = simulate_batch(sc, starts=starts, record=False)
    assert seen[0] == (100, 500)
    assert seen[-1][0] == 500
    assert np.array_equal(whole.final_pose, sliced.final_pose)


def test_a_batch_too_big_for_the_memory_is_refused_before_it_starts(monkeypatch):
    import importlib

    module = importlib.import_module("diffdrive.sim.simulate")
    # every robot needs its state (40 floats), parameters (65) and event rows (64 x 3), so
    # 1,000 robots take well over 8 * 297 * 1,000 bytes = 2.4 MB, more than 1 MB
    monkeypatch.setattr(module, "available_memory", lambda: 1_000_000)
    sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5), sim=SimConfig(duration=0.1))
    with pytest.raises(ParameterError, match=r"a batch of 1,000 robots takes about 0\.00[2-4]"):
        simulate_batch(sc, starts=np.zeros((1000, 3)), record=False)
    monkeypatch.setattr(module, "available_memory", lambda: 10_000_000)
    assert len(simulate_batch(sc, starts=np.zeros((1000, 3)), record=False)) == 1000

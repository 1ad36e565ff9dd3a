"""A law defined outside the package (docs/examples) runs like a built-in one."""

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from diffdrive.law import Law
from diffdrive.params import ParameterError
from diffdrive.registry import make_controller, register
from diffdrive.robot import Robot
from diffdrive.scenarios import ScenarioError, load_scenario, parse_scenario
from diffdrive.sim import Scenario, SimConfig, simulate, simulate_batch

EXAMPLE = Path(__file__).resolve().parents[1] / "docs" / "examples" / "turn_then_drive.py"


@pytest.fixture(scope="module")
def example():
    spec = importlib.util.spec_from_file_location("turn_then_drive", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    # under the file's own name, as an import would (dataclasses look the module up, and numba
    # caches the step under the module that defined it)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    register(module.TURN_THEN_DRIVE, replace=True)
    return module


def _scenario(**changes):
    sim = SimConfig(dt=0.01, duration=30.0, integrator="arc")
    ideal = Robot(max_wheel_speed=math.inf)  # the worked turn below: no motor speed limit
    ctrl = make_controller("turn_then_drive")
    base = Scenario(ctrl, start=(0.0, 0.0, math.pi), goal=(1, 1), robot=ideal)
    return base.replace(sim=sim, **changes)


def test_modes_are_recorded_as_the_law_declares_them(example):
    traj = simulate(_scenario())
    assert traj.status == "goal"
    assert traj.mode_names == ("turn", "drive", "arrived")
    # it turns on the spot first: the goal's bearing pi/4 is 3 pi/4 off the heading pi. Each
    # 10 ms sample turns by k_theta e dt exactly, so e_k = e_0 (1 - 0.02)^k, and it drives
    # from the first k with |e_k| <= 0.3: k = ceil(ln(0.3 / (3 pi / 4)) / ln(0.98)) = 103.
    # The run ends inside the 1 cm goal tolerance, before the 5 mm stop radius: one event.
    ((t_drive, m_from, m_to),) = traj.events
    assert (m_from, m_to) == (0, 1)
    assert t_drive == pytest.approx(1.03)
    pose_at_drive = traj.pose[np.searchsorted(traj.time, t_drive)]
    assert np.hypot(*pose_at_drive[:2]) < 1e-12  # it has not moved while turning


def test_batch_equals_single_runs_bit_for_bit(example):
    rng = np.random.default_rng(3)
    batch = [_scenario(goal=tuple(g)) for g in rng.uniform(-1.5, 1.5, size=(24, 2))]
    runs = simulate_batch(batch)
    for run, sc in zip(runs, batch, strict=True):
        assert np.array_equal(run.to_array(), simulate(sc).to_array())
    assert sum(r.reached_goal for r in runs) == len(batch)


def test_runs_from_a_yaml_file(example, tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text(
        "name: mine\nstart: [0, 0, 0]\ngoal: [-1.0, 0.5]\n"
        "controller: {type: turn_then_drive, k_theta: 3.0}\n"
    )
    sc = load_scenario(str(path))
    assert sc.controller.config.k_theta == 3.0
    traj = simulate(sc)
    assert traj.reached_goal
    assert traj.mode_names[int(traj.mode[-1])] == "drive"
    # the goal is in front (bearing 2.68 rad > turn_above): it turned on the spot first
    assert traj.mode_names[int(traj.mode[0])] == "turn"


def test_declared_ranges_are_checked_with_the_field_named(example):
    with pytest.raises(ParameterError, match=r"turn_above must be > 0 and < 3.14159") as err:
        make_controller("turn_then_drive", turn_above=4.0)
    assert err.value.field == "turn_above"
    with pytest.raises(ScenarioError, match=r"controller\.k_v"):
        parse_scenario({"controller": {"type": "turn_then_drive", "k_v": -1.0}})


def test_the_registry_refuses_a_duplicate_and_an_uncompiled_step(example):
    with pytest.raises(ParameterError, match="already registered"):
        register(example.TURN_THEN_DRIVE)
    with pytest.raises(ParameterError, match="already registered"):
        register(Law("cartesian", example.TurnThenDriveConfig, "x", example.turn_then_drive_step))
    with pytest.raises(ValueError, match="compiled with numba"):
        Law("py", example.TurnThenDriveConfig, "x", lambda p, s, o, dt: (0.0, 0.0, 0))

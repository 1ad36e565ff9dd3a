"""The firmware's C controllers registered as ``firmware.*``: building, errors, the interface."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from diffdrive.controllers import make_controller, registered
from diffdrive.controllers.conformance import check_controller
from diffdrive.law import command
from diffdrive.observation import make_observation
from diffdrive.scenarios import ScenarioError, parse_scenario
from diffdrive.sim import Scenario, simulate

SQUARE = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
SIL = ("firmware.cartesian", "firmware.posture", "firmware.path")
PARAMS = {
    "firmware.cartesian": {"k_s": 0.3, "k_theta": 0.8},
    "firmware.posture": {"k_s": 0.3, "k_theta": 0.9},
    "firmware.path": {"waypoints": SQUARE, "lookahead": 0.1, "k_s": 0.2, "k_theta": 1.0},
}


def test_registered_as_python_side_controllers_with_the_python_keys():
    reg = registered()
    for name in SIL:
        spec = reg[name]
        assert not spec.compiled
        assert spec.factory is not None
        assert spec.config_cls is reg[name.removeprefix("firmware.")].config_cls


def test_import_does_not_load_the_library():
    code = (
        "import diffdrive, diffdrive.controllers, diffdrive.sim, diffdrive.scenarios\n"
        "from diffdrive.embedded import binding as firmware\n"
        "assert 'firmware.cartesian' in diffdrive.controllers.registered()\n"
        "print(firmware._load.cache_info().currsize)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "0"


@pytest.mark.parametrize("name", SIL)
def test_missing_extension_fails_when_built_and_names_the_fix(no_extension, name):
    with pytest.raises(no_extension.FirmwareError, match=r"not built.*pip install -e \."):
        make_controller(name, **PARAMS[name])


def test_missing_extension_is_a_scenario_error_naming_the_fix(no_extension):
    data = {"goal": [1.0, 1.0], "controller": {"type": "firmware.cartesian", "k_s": 0.3}}
    with pytest.raises(ScenarioError, match=r"sil\.yaml.*controller.*pip install -e \."):
        parse_scenario(data, "sil.yaml")


def test_a_wrong_build_is_reported_too(monkeypatch):
    from diffdrive.embedded import binding as firmware

    # an importable module that is not the firmware's extension
    monkeypatch.setattr(firmware, "EXTENSION", "json")
    with pytest.raises(firmware.FirmwareError, match=r"json is not the diffdrive firmware"):
        make_controller("firmware.posture")


def test_unknown_keys_are_rejected_as_for_the_python_controller(fw):
    with pytest.raises(ScenarioError, match=r"k_theta"):
        parse_scenario({"controller": {"type": "firmware.cartesian", "k_thetta": 1.0}}, "s.yaml")


@pytest.mark.parametrize("name", SIL)
def test_conformance(fw, name):
    check_controller(name, **PARAMS[name])
    # limits exact in float, so the C saturation equals the Python bound
    check_controller(name, **{**PARAMS[name], "v_max": 0.0625, "omega_max": 0.5})


def _poses(rng, n=300):
    xy = rng.uniform(-2.0, 2.0, (n, 2))
    th = rng.uniform(-math.pi, math.pi, (n, 1))
    return np.hstack([xy, th])


@pytest.mark.parametrize("name", SIL)
def test_commands_match_the_python_controller_open_loop(fw, name):
    rng = np.random.default_rng(7)
    c = make_controller(name, **PARAMS[name])
    py = make_controller(name.removeprefix("firmware."), **PARAMS[name])
    goal = np.array([0.4, -0.3, 2.0])
    c.reset()
    py.reset()
    for pose in _poses(rng):
        vc, wc = command(c, 0.0, pose, goal, 0.01)[:2]
        vp, wp = command(py, 0.0, pose, goal, 0.01)[:2]
        assert vc == pytest.approx(vp, rel=1e-5, abs=1e-5), pose
        assert wc == pytest.approx(wp, rel=1e-5, abs=1e-5), pose
        np.testing.assert_array_equal(c.state, py.state)


def test_heading_is_wrapped_before_it_reaches_the_c_code(fw):
    c = make_controller("firmware.cartesian", k_s=0.3, k_theta=0.8)
    turned = command(c, 0.0, [0.0, 0.0, 0.3 + 40.0 * math.pi], [1.0, 1.0], 0.01)[:2]
    assert turned == pytest.approx(command(c, 0.0, [0.0, 0.0, 0.3], [1.0, 1.0], 0.01)[:2], rel=1e-6)


def test_posture_state_and_reset(fw):
    c = make_controller("firmware.posture", k_s=0.3, k_theta=0.9)
    # in front of the goal, facing away: drives backwards
    v, _ = command(c, 0.0, [1.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.01)[:2]
    assert v < 0.0
    assert c.state[0] == -1.0
    assert c.state[-1] == 1.0  # reverse
    c.reset()
    assert not c.state.any()
    v, _ = command(c, 0.0, [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.01)[:2]
    assert v > 0.0
    assert c.state[0] == 1.0


def test_path_advances_and_resets(fw):
    c = make_controller("firmware.path", **PARAMS["firmware.path"])
    command(c, 0.0, [0.95, 0.0, 0.0], [0.0, 0.0], 0.01)[:2]
    assert c.state[0] == 1.0
    c.reset()
    assert not c.state.any()
    command(c, 0.0, [0.0, 0.0, 0.0], [0.0, 0.0], 0.01)[:2]
    assert c.state[0] == 0.0


def test_readings_are_ignored_by_the_go_to_goal_law(fw):
    c = make_controller("firmware.cartesian", k_s=0.3, k_theta=0.8)
    wall = make_observation([(0.05, 0.0)])
    seeing = command(c, 0.0, [0, 0, 0], [1, 1], 0.1, wall)
    assert seeing == command(c, 0.0, [0, 0, 0], [1, 1], 0.1)
    assert seeing.v > 0.0  # it drives on: the cartesian law is blind


def test_runs_in_the_simulator_from_a_scenario_mapping(fw):
    sc = parse_scenario(
        {
            "start": [0.0, 0.0, 0.0],
            "goal": [1.0, 1.0],
            "controller": {"type": "firmware.cartesian", "k_s": 0.3, "k_theta": 0.8},
            "simulation": {"dt": 0.01, "duration": 40.0},
        },
        "sil.yaml",
    )
    assert sc.controller.name == "firmware.cartesian"
    assert simulate(sc).reached_goal


def test_runs_in_the_simulator_from_a_scenario(fw):
    sc = Scenario(make_controller("firmware.posture", k_s=0.3, k_theta=0.9), goal=(1.0, 1.0, 1.0))
    assert simulate(sc).reached_goal

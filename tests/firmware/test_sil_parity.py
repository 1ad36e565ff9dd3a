"""Software in the loop: the thesis scenarios closed with the C controllers and the Python ones.

Each scenario runs twice, once with its built-in (compiled, double precision) controller and
once with the matching ``firmware.*`` controller (the C core in single precision, through the
cffi extension), on the same plant, and the recorded true poses are compared row by row. The
positions stay within 1 mm over the whole run (in practice below 0.11 mm). The headings agree to
1e-4 rad while the robot is more than 1 cm from the goal; on the goal itself the pointing angle
is undefined and float and double rounding steer a parked robot differently, which moves it by
micrometres but turns it by up to a tenth of a radian.
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

from diffdrive.controllers import make_controller
from diffdrive.registry import build_controller, get_controller
from diffdrive.scenarios import list_packaged, load_scenarios
from diffdrive.sim import Scenario, SimConfig, simulate

POSITION_TOL = 1e-3  # [m], issue 6 section 6
HEADING_TOL = 1e-4  # [rad], away from the goal
FAR_FROM_GOAL = 0.01  # [m]
SQUARE = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
THESIS_SIM = {"dt": 0.001, "duration": 100.0, "integrator": "euler", "stop_at_goal": False}


def _quietly(build):
    # the sweeps include gains outside the stability region on purpose: their warnings are known
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return build()


def _packaged(name: str, fallback) -> list[Scenario]:
    if name in list_packaged():
        return _quietly(lambda: load_scenarios(name))
    return _quietly(fallback)


def _posture_sweep() -> list[Scenario]:
    return [
        Scenario(
            make_controller("posture", k_s=k_s, k_theta=0.4, allow_reverse=False),
            start=(0.0, 0.0, 0.0),
            goal=(1.0, 1.0, math.pi / 2),
            sim=SimConfig(**THESIS_SIM, heading_tolerance=0.035),
            name="thesis/fig4.24",
        )
        for k_s in (0.1, 0.3, 0.5, 0.7)
    ]


def _square() -> list[Scenario]:
    controller = make_controller("path", waypoints=SQUARE, lookahead=0.1, k_s=0.2, k_theta=1.0)
    sim = {**THESIS_SIM, "duration": 120.0, "stop_at_goal": True}
    return [
        Scenario(
            controller,
            start=(0.0, 0.0, 0.0),
            goal=(0.0, 0.0, -math.pi / 2),
            sim=SimConfig(**sim, heading_tolerance=0.3),
            name="thesis/fig4.29",
        )
    ]


def _cartesian_sweep() -> list[Scenario]:
    return [
        Scenario(
            make_controller("cartesian", k_s=k_s, k_theta=0.5),
            start=(0.0, 0.0, 0.0),
            goal=(1.0, 1.0),
            sim=SimConfig(**THESIS_SIM),
            name="thesis/fig4.16",
        )
        for k_s in (0.1, 0.3, 0.5, 0.7)
    ]


SCENARIOS = {
    "thesis/fig4.16": _cartesian_sweep,
    "thesis/fig4.24": _posture_sweep,
    "thesis/fig4.29": _square,
}
CASES = [("thesis/fig4.16", i) for i in range(4)]
CASES += [("thesis/fig4.24", i) for i in range(4)]
CASES += [("thesis/fig4.29", 0)]


def _scenario(name: str, index: int, control_period: float | None) -> Scenario:
    sc = _packaged(name, SCENARIOS[name])[index]
    return sc.replace(sim=dataclasses.replace(sc.sim, control_period=control_period))


def _firmware_twin(sc: Scenario) -> Scenario:
    py = sc.controller
    return sc.replace(controller=build_controller(get_controller(f"firmware.{py.name}"), py.config))


def _compare(sc: Scenario) -> tuple[float, float]:
    a = simulate(sc)
    b = simulate(_firmware_twin(sc))
    assert b.status == a.status
    assert a.pose.shape == b.pose.shape
    np.testing.assert_array_equal(a.time, b.time)
    position = float(np.max(np.hypot(*(a.pose[:, :2] - b.pose[:, :2]).T)))
    far = np.hypot(a.pose[:, 0] - sc.goal[0], a.pose[:, 1] - sc.goal[1]) > FAR_FROM_GOAL
    heading = float(np.max(np.abs(a.pose[far, 2] - b.pose[far, 2])))
    return position, heading


@pytest.mark.parametrize(("name", "index"), CASES)
def test_closed_loop_c_and_python_stay_within_a_millimetre(fw, name, index):
    sc = _scenario(name, index, 0.01)
    position, heading = _compare(sc)
    where = f"{name}[{index}] ({sc.controller.config})"
    assert position < POSITION_TOL, f"{where}: positions differ by {position:.3e} m"
    assert heading < HEADING_TOL, f"{where}: headings differ by {heading:.3e} rad"


@pytest.mark.parametrize(("name", "index"), [("thesis/fig4.16", 1), ("thesis/fig4.29", 0)])
def test_at_the_scenarios_own_control_rate(fw, name, index):
    sc = _packaged(name, SCENARIOS[name])[index]
    position, heading = _compare(sc)
    assert position < POSITION_TOL
    assert heading < HEADING_TOL


def test_a_scenario_file_can_name_the_firmware_controller(fw):
    (sc,) = load_scenarios("go-to-point", ["controller.type=firmware.cartesian"])
    assert sc.controller.name == "firmware.cartesian"
    (ref,) = load_scenarios("go-to-point")
    a, b = simulate(ref), simulate(sc)
    assert a.status == b.status
    assert np.max(np.abs(a.pose[:, :2] - b.pose[:, :2])) < POSITION_TOL

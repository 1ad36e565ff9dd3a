"""`diffdrive analyze SCENARIO` and analyze_scenario(): the scenario's own motor and gains."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from diffdrive.analysis.report import analyze_scenario
from diffdrive.cli import main

# A motor unlike Table 3.1 (a small geared hobby motor), with a load at the wheel.
K_T, K_B, L_A, R_A, J, B, GEAR, J_LOAD, B_LOAD, SUPPLY = (
    0.02,
    0.03,
    2e-3,
    1.5,
    1e-4,
    2e-5,
    0.5,
    4e-4,
    1e-4,
    7.2,
)

SCENARIO = f"""\
name: my-robot
robot:
  model: dynamic
  motor: {{k_t: {K_T}, k_b: {K_B}, inductance: {L_A}, resistance: {R_A}, inertia: {J},
          damping: {B}, gear_ratio: {GEAR}, load_inertia: {J_LOAD}, load_damping: {B_LOAD},
          supply_voltage: {SUPPLY}}}
  wheel_loop: {{type: continuous_pi, g: 0.5, z: 2.0}}
start: [0, 0, 0]
goal: [1, 0]
controller: {{type: cartesian, k_s: 0.3, k_theta: 0.5}}
simulation: {{dt: 0.001, duration: 10}}
"""


def _by_hand() -> tuple[np.ndarray, np.ndarray]:
    """Eq 3.15 worked from the motor equations, in the wheel's frame.

    The load at the wheel reflects onto the shaft as GEAR^2 times itself, so the shaft sees
    J' = J + GEAR^2 J_load and B' = B + GEAR^2 B_load. From J' w' = k_t i - B' w and
    L i' = e - k_b w - R i: (J' s + B') w = k_t I and (L s + R) I = E - k_b w, hence
    w / E = k_t / ((L s + R)(J' s + B') + k_t k_b); the wheel turns at GEAR w.
    """
    j = J + GEAR**2 * J_LOAD
    b = B + GEAR**2 * B_LOAD
    num = np.array([GEAR * K_T])
    den = np.array([L_A * j, L_A * b + R_A * j, R_A * b + K_T * K_B])
    return num, den


@pytest.fixture
def scenario(tmp_path: Path) -> str:
    path = tmp_path / "my.yaml"
    path.write_text(SCENARIO)
    return str(path)


def test_motor_transfer_function_matches_the_hand_worked_one(scenario: str) -> None:
    r = analyze_scenario(scenario)
    num, den = _by_hand()
    got_num = np.asarray(r["motor"]["numerator"])
    got_den = np.asarray(r["motor"]["denominator"])
    # compare monic forms (a transfer function is defined up to a common factor)
    np.testing.assert_allclose(got_num / got_den[0], num / den[0], rtol=1e-12)
    np.testing.assert_allclose(got_den / got_den[0], den / den[0], rtol=1e-12)
    assert r["motor"]["dc_gain"] == pytest.approx(num[0] / den[-1], rel=1e-9)
    assert r["motor"]["top_speed_m_s"] == pytest.approx(SUPPLY * num[0] / den[-1] * 0.019)
    taus = sorted((-1.0 / np.roots(den)).real, reverse=True)
    np.testing.assert_allclose(r["motor"]["time_constants_s"], taus, rtol=1e-9)


def test_wheel_loop_poles_are_the_hand_worked_characteristic_roots(scenario: str) -> None:
    r = analyze_scenario(scenario)
    w = r["wheel_loop"]
    assert w["kind"] == "continuous_pi"
    num, den = _by_hand()
    # K = g (s + z)/s * p^2/(s + p)^2 with g = 0.5, z = 2, p = 100 (eq 4.2's filter default)
    k_num = 0.5 * 100.0**2 * np.array([1.0, 2.0])
    k_den = np.polymul([1.0, 0.0], [1.0, 200.0, 100.0**2])
    char = np.polyadd(np.polymul(den, k_den), np.polymul(num, k_num))
    want = np.sort_complex(np.roots(char))
    got = np.sort_complex(np.array([complex(a, b) for a, b in w["closed_loop_poles"]]))
    np.testing.assert_allclose(got, want, rtol=1e-6)
    assert w["stable"] is True
    assert w["settling_time_s"] is not None
    assert w["settling_time_s"] > 0


def test_different_gains_give_different_margins(scenario: str) -> None:
    low = analyze_scenario(scenario)
    high = analyze_scenario(scenario, ["robot.wheel_loop.g=5.0"])
    lw, hw = low["wheel_loop"], high["wheel_loop"]
    assert hw["gains"]["g"] == 5.0
    # ten times the gain: the loop crosses over higher and keeps less phase
    assert hw["gain_crossover_rad_s"] > lw["gain_crossover_rad_s"]
    assert hw["phase_margin_deg"] < lw["phase_margin_deg"]


def test_firmware_pi_gains_change_the_discrete_loop() -> None:
    a = analyze_scenario("thesis/fig4.20")
    b = analyze_scenario("thesis/fig4.20", ["robot.wheel_loop.kp=20"])
    assert a["wheel_loop"]["kind"] == "firmware_pi"
    assert a["wheel_loop"]["sample_time_s"] == 0.1
    assert a["wheel_loop"]["gains"] == {"kp": 50.0, "ki": 5.0}
    assert a["wheel_loop"]["closed_loop_poles"] != b["wheel_loop"]["closed_loop_poles"]
    # a PI has an integrator: the linear loop's step settles on the reference
    for r in (a, b):
        if r["wheel_loop"]["stable"]:
            assert r["wheel_loop"]["final_value"] == pytest.approx(1.0, rel=1e-3)


def test_cli_analyze_scenario_json(scenario: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", scenario, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["scenario"] == "my-robot"
    assert out["wheel_loop"]["kind"] == "continuous_pi"
    assert len(out["heading_loop"]) == 3


def test_cli_analyze_default_is_the_thesis(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", "--json"]) == 0
    assert "table_4_1" in json.loads(capsys.readouterr().out)


def test_cli_analyze_text(scenario: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", scenario]) == 0
    text = capsys.readouterr().out
    assert "Wheel loop: continuous_pi" in text
    assert "Heading loop" in text


@pytest.mark.parametrize(
    "argv",
    [
        ["analyze", "no-such-scenario"],
        ["analyze", "go-to-point", "--set", "robot.motor.k_t=-1"],
        ["analyze", "--set", "robot.wheel_kp=1"],
    ],
)
def test_cli_analyze_bad_scenario_exits_2(
    argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("diffdrive: error:")
    assert "Traceback" not in err

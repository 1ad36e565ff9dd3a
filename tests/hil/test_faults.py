"""Faults injected into the emulated robot end safe (issue 12's fault suite).

Every case runs an example's AVR program on simavr against the dynamic plant with one fault
(or a harder world) and must end with no collision and either the goal reached, or both
motors at 0 PWM with the fault reported by the firmware's supervisor within 500 ms of the
injection. Faults are injected at 5 s, 3 s after the 2 s start delay, while driving.

The table of cases and outcomes is in ``firmware/README.md``.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from diffdrive.embedded import hil
from diffdrive.embedded.hil import HILFault, HILPlant

pytestmark = pytest.mark.skipif(
    not hil.library_path().is_file() or not all(hil.elf_path(e).is_file() for e in hil.EXAMPLES),
    reason="HIL harness or firmware ELFs not built (make -C hil check builds both)",
)

AT = 5.0  # [s] injection time
REPORT_WITHIN = 0.5  # [s]


def _stopped_with_fault(res, fault: str) -> None:
    traj, st = res.trajectory, res.stats
    assert not traj.collided
    assert fault in st["firmware_fault_names"], st["firmware_fault_names"]
    reported = st["firmware_fault_at"]
    assert reported is not None
    assert AT <= reported <= AT + REPORT_WITHIN
    # from the report on, both motors at 0 PWM (one 1 ms record of latency at most)
    after = traj.time > reported + 0.002
    assert after.any()
    assert np.all(traj.pwm[after] == 0.0)
    # the robot came to rest where it stopped: no creep
    assert st["firmware_stopped_at"] is not None


@pytest.mark.parametrize(
    ("example", "kind", "fault"),
    [
        ("avoid_obstacles", "ir-open", "range-open"),
        ("avoid_obstacles", "ir-short", "range-high"),
        ("go_to_point", "encoder-lost-right", "stall-right"),
        ("go_to_point", "stall-left", "stall-left"),
        ("go_to_point", "burst-right", "encoder-right"),
    ],
)
def test_fault_stops_both_motors_and_is_reported(example, kind, fault):
    res = hil.simulate_hil(example, duration=20.0, faults=[HILFault(kind, AT)])
    _stopped_with_fault(res, fault)


def test_ir_open_is_not_a_clear_path():
    # 0 V would convert to "nothing in range"; the firmware must not drive on into the wall
    res = hil.simulate_hil("avoid_obstacles", duration=60.0, faults=[HILFault("ir-open", AT)])
    assert res.trajectory.status != "goal"  # it stopped instead
    assert res.trajectory.path_length < 0.2


def test_no_fault_without_one():
    for ex in ("go_to_point", "avoid_obstacles"):
        res = hil.simulate_hil(ex, duration=60.0)
        assert res.stats["firmware_faults"] == 0
        assert res.trajectory.status == "goal"


def test_supply_sag_still_reaches_the_goal():
    # 4.8 V: the motors get 4 % less, the ADC reference (AVcc) drops with them
    res = hil.simulate_hil("go_to_point", duration=60.0, plant_options=HILPlant(supply=4.8))
    assert res.stats["firmware_faults"] == 0
    assert res.trajectory.status == "goal"
    assert not res.trajectory.collided


def _wall(length: float) -> tuple[dict, ...]:
    # a wall of this length across the straight line to the goal (1, 1), centred on it
    h = 0.5 * length / math.sqrt(2.0)
    return ({"segment": [[0.5 - h, 0.5 + h], [0.5 + h, 0.5 - h]]},)


def test_thesis_wall_reached_without_collision():
    res = hil.simulate_hil("avoid_obstacles", duration=90.0)  # the 0.4 m wall of 5.1
    assert res.trajectory.status == "goal"
    assert not res.trajectory.collided
    assert res.stats["firmware_faults"] == 0


def test_head_on_wall_of_0_6_m():
    # the one forward beam has turned past the wall's end when the robot turns back towards
    # the goal; the points it saw are remembered (ddc_avoid_memory_step), and the robot may
    # not turn towards, nor approach, the nearest of them while it is near
    sc = hil.default_scenario("avoid_obstacles").replace(obstacles=_wall(0.6), world=None)
    res = hil.simulate_hil("avoid_obstacles", sc, duration=120.0)
    assert not res.trajectory.collided
    assert res.trajectory.status == "goal" or res.stats["firmware_faults"] != 0


def test_wall_of_1_2_m_ends_blocked_and_reported():
    # a forward-only robot facing the wall inside the guard distance cannot turn away
    # without approaching it: the guard holds it still (both motors at 0 from then on), and
    # after 4 samples (400 ms) the supervisor says so (blocked), within the 500 ms a fault
    # must be reported in. Safe, but the goal is not reached.
    sc = hil.default_scenario("avoid_obstacles").replace(obstacles=_wall(1.2), world=None)
    res = hil.simulate_hil("avoid_obstacles", sc, duration=120.0)
    traj, st = res.trajectory, res.stats
    assert not traj.collided
    assert st["firmware_fault_names"] == ["blocked"]
    after = traj.time > st["firmware_fault_at"] + 0.002
    assert after.any()
    assert np.all(traj.pwm[after] == 0.0)
    # the hold began when the motors last drove; the report follows within 500 ms
    driving = traj.time[np.any(traj.pwm != 0.0, axis=1) & (traj.time < st["firmware_fault_at"])]
    assert st["firmware_fault_at"] - driving.max() <= REPORT_WITHIN


def test_memory_fits_the_budget():
    # 1.75 KB of the 2 KB for static data and the deepest stack of a whole run, with the
    # MAVLink link's every receive path worked once (parameter list, read and set, an
    # unknown command, a broken frame) and the EEPROM written; and the longest control
    # step, that one included, under 10 % of the period
    from pymavlink.dialects.v20 import common

    for ex in hil.EXAMPLES:
        line = hil.exercise_link(ex)
        res = hil.simulate_hil(ex, duration=60.0, uart=line)
        st = res.stats
        answers = [m.get_type() for m in common.MAVLink(None).parse_buffer(bytes(line.received))]
        assert answers.count("COMMAND_ACK") == 1  # the unknown command; the broken one dropped
        assert "PARAM_VALUE" in answers
        assert res.trajectory.status == "goal"
        assert st["control_step_share"] < 0.10
        # main's frame, the control step's locals and an interrupt's saved registers at the
        # least: the paint was overwritten, so the measure works
        assert st["peak_stack_bytes"] > 40
        assert st["static_ram_bytes"] + st["peak_stack_bytes"] <= 1792


def test_fault_options_are_checked():
    with pytest.raises(ValueError, match="did you mean 'ir-open'"):
        HILFault("ir-opn")
    with pytest.raises(ValueError, match="supply"):
        HILPlant(supply=9.0)


def test_rough_plant_still_reaches_the_goals():
    # a dead band of 20 PWM, 1.4 V lost in the L293D of a 4.8 V supply (the motors get 71 %
    # of nominal), the Sharp sensor 4 cm ahead of the axle, holding each reading 38 ms, with
    # 20 mV of noise
    rough = HILPlant(
        deadband=20, l293d_drop=1.4, supply=4.8, ir_mount=0.04, ir_period=0.038, ir_noise=0.02
    )
    for ex in hil.EXAMPLES:
        res = hil.simulate_hil(ex, duration=90.0, plant_options=rough)
        assert res.trajectory.status == "goal", ex
        assert not res.trajectory.collided
        assert res.stats["firmware_faults"] == 0
        if ex == "go_to_pose":  # still within 5 degrees of its goal heading
            err = math.remainder(res.trajectory.final_pose[2] - math.pi / 2, 2.0 * math.pi)
            assert abs(err) < math.radians(5.0)


_ROUGH_YAML = """
name: rough-robot
robot:
  model: dynamic
  ticks_per_rev: 20
  encoder: single
  wheel_loop: {type: firmware_pi, kp: 50, ki: 5, signed: true}
controller: {type: cartesian}
simulation: {dt: 0.001, duration: 40.0, control_period: 0.1, feedback: odometry}
"""


def test_rough_plant_from_the_scenario(tmp_path):
    # the same options as a scenario's hil block or as keyword arguments: the same run, cycle
    # for cycle (the emulator and the plant are deterministic), and not the ideal plant's
    from diffdrive.scenarios import ScenarioError, load_scenario

    block = "hil: {deadband: 20, l293d_drop: 1.4, supply: 4.8}\n"
    (tmp_path / "plain.yaml").write_text(_ROUGH_YAML)
    (tmp_path / "rough.yaml").write_text(_ROUGH_YAML + block)
    plain = load_scenario(str(tmp_path / "plain.yaml"))
    rough = load_scenario(str(tmp_path / "rough.yaml"))
    assert plain.hil is None
    assert rough.hil == HILPlant(deadband=20, l293d_drop=1.4, supply=4.8)
    from_block = hil.simulate_hil("go_to_point", rough, duration=8.0)
    by_keyword = hil.simulate_hil("go_to_point", plain, duration=8.0, plant_options=rough.hil)
    ideal = hil.simulate_hil("go_to_point", plain, duration=8.0)
    np.testing.assert_array_equal(from_block.trajectory.pose, by_keyword.trajectory.pose)
    assert not np.array_equal(from_block.trajectory.pose, ideal.trajectory.pose)
    # validated like the rest of the file: the key's path, the allowed keys, the range
    for bad, message in (
        ("hil: {dead_band: 20}\n", "hil.dead_band: unknown key (did you mean 'deadband'?)"),
        ("hil: {supply: 9}\n", "hil.supply: supply must be 3.0..5.5 V"),
        ("hil: {ir_period: -1}\n", "hil.ir_period"),
        ("hil: 3\n", "hil: expected a mapping"),
    ):
        (tmp_path / "bad.yaml").write_text(_ROUGH_YAML + bad)
        with pytest.raises(ScenarioError, match=re.escape(message)):
            load_scenario(str(tmp_path / "bad.yaml"))

"""Hardware in the loop: the firmware's AVR programs on simavr against the simulated robot.

Needs the harness (``make -C hil``) and the ELFs (``make -C firmware avr``); ``make -C hil
check`` builds both and runs these tests. The software-in-the-loop reference is the sketch's
C law through the host library (``firmware.cartesian`` / ``firmware.posture``) when it is
built, else the Python law; either way with the sketch's limiter, tick, arc odometry,
single-channel encoders and the firmware wheel PI on the same dynamic plant.
"""

from __future__ import annotations

import ctypes
import json
import math

import numpy as np
import pytest

from diffdrive.embedded import hil
from diffdrive.sim.kernel import REC_COLUMNS
from diffdrive.world import World, raycast

pytestmark = pytest.mark.skipif(
    not hil.library_path().is_file() or not all(hil.elf_path(e).is_file() for e in hil.EXAMPLES),
    reason="HIL harness or firmware ELFs not built (make -C hil check builds both)",
)


@pytest.fixture(scope="module")
def point_run():
    return hil.simulate_hil("go_to_point", duration=40.0)


@pytest.fixture(scope="module")
def pose_run():
    return hil.simulate_hil("go_to_pose", duration=40.0)


def _driven(traj, until):
    """The path up to ``until`` [s] (the stop decision)."""
    return traj.pose[: np.searchsorted(traj.time, until) + 1]


def _sil_driven(traj):
    """The SIL path up to its law's stop (the first zero command after it started)."""
    moving = traj.command[:, 0] != 0.0
    first = int(np.argmax(moving))
    stop = first + int(np.argmax(~moving[first:]))
    return traj.pose[: stop + 1], traj.time[stop]


# ---- the harness itself --------------------------------------------------------------------
def test_no_phantom_ticks_standing_still():
    with hil.Emulator(hil.elf_path("go_to_point")) as emu:
        for _ in range(3000):
            emu.step(0, 0)
        st = emu.stats()
        assert st["isr_entries"][hil.VEC_INT0] == 0
        assert st["isr_entries"][hil.VEC_INT1] == 0
        assert emu.read("encoder_left") == b"\0\0"
        assert emu.read("encoder_right") == b"\0\0"
        assert emu.read_floats("pose", 3) == (0.0, 0.0, 0.0)
        # the motors are driven (the law wants to move) but no edge came back
        assert emu.duty() != (0, 0)


def test_every_edge_counted_once():
    # 1 count every 40 ms on both wheels for 2 s (2 or 3 a control step, inside the
    # supervisor's 4 a step): a straight line of 50 ticks
    counts = 0
    with hil.Emulator(hil.elf_path("go_to_point")) as emu:
        for ms in range(2000):
            c = 1 if ms % 40 == 5 else 0
            counts += c
            emu.step(c, c)
        for _ in range(200):  # two more control steps read the last counts
            emu.step(0, 0)
        st = emu.stats()
        x, y, theta = emu.read_floats("pose", 3)
    assert st["edges_left"] == st["edges_right"] == counts == 50
    assert st["isr_entries"][hil.VEC_INT1] == counts
    assert st["isr_entries"][hil.VEC_INT0] == counts
    metres_per_tick = 2.0 * math.pi * 0.019 / 20
    assert x == pytest.approx(counts * metres_per_tick, rel=1e-5)
    assert y == pytest.approx(0.0, abs=1e-6)
    assert theta == pytest.approx(0.0, abs=1e-6)


def test_control_tick_every_period_and_cycles_repeatable():
    def bursts():
        with hil.Emulator(hil.elf_path("go_to_point")) as emu:
            for _ in range(1000):
                emu.step(0, 0)
            return emu.take_bursts()

    a, b = bursts(), bursts()
    assert a == b  # exact, cycle for cycle
    starts = [s for s, _, _ in a[1:]]  # after start-up
    assert len(starts) == 9
    # 100 ms apart: the tick is exact; the wake-up may wait for a handler under way (Timer0's
    # millis(), about 70 cycles), never for a whole one more
    assert all(abs(d - hil.F_CPU // 10) <= 100 for d in np.diff(starts))


def test_elf_symbols_and_sketch():
    syms = hil.elf_symbols(hil.elf_path("go_to_pose"))
    assert syms["pose"][1] == 12
    assert syms["limiter"][1] == 8
    assert syms["posture"][1] == 2
    k = hil.read_sketch("go_to_pose")
    assert k.goal == pytest.approx((1.0, 1.0, math.pi / 2), abs=1e-6)
    assert k.stop_radius == pytest.approx(0.04)
    assert k.tick == pytest.approx(0.1)


def test_missing_elf_is_loud(tmp_path, monkeypatch):
    monkeypatch.setenv(hil.ELF_ENV, str(tmp_path))
    with pytest.raises(hil.HILError, match="make -C firmware avr"):
        hil.simulate_hil("go_to_point", duration=0.1)


def test_unknown_example():
    with pytest.raises(ValueError, match="did you mean 'go_to_point'"):
        hil.elf_path("go_to_pont")


# ---- closed loop -------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("name", "fixture"), [("go_to_point", "point_run"), ("go_to_pose", "pose_run")]
)
def test_reaches_goal_and_matches_sil(name, fixture, request):
    res = request.getfixturevalue(fixture)
    traj = res.trajectory
    k = hil.read_sketch(name)
    assert res.stats["firmware_stopped_at"] is not None  # it cut the motors for good
    assert res.stats["firmware_faults"] == 0
    # the law's stop: arrival latched (go_to_pose then turns in place to the goal heading)
    stopped = res.stats["firmware_arrived_at"]
    assert stopped is not None
    assert traj.status == "goal"
    # the firmware stops by its own odometry inside the stop radius ...
    fx, fy = res.firmware_odometry[-1, 1:3]
    assert math.hypot(fx - k.goal[0], fy - k.goal[1]) < k.stop_radius
    # ... and the true robot, coasted to rest, is inside it too
    assert traj.final_distance < k.stop_radius
    sil, law = hil.sil_reference(name, duration=40.0)
    assert law in {
        f"firmware.{'posture' if name == 'go_to_pose' else 'cartesian'}",
        "cartesian",
        "posture",
    }
    sil_path, sil_stop = _sil_driven(sil)
    dev = hil.path_deviation(_driven(traj, stopped), sil_path)
    assert dev < 0.005, f"HIL path {dev * 1000:.2f} mm from the SIL path ({law})"
    # one control tick later than the simulator's first sample at t = 0, then in step
    assert abs(stopped - sil_stop - 0.1) <= 0.2
    # nothing moved before the start delay
    start = k.values["START_DELAY_MS"] / 1000.0
    assert np.all(traj.pwm[traj.time < start - 0.1] == 0.0)
    assert np.any(traj.pwm[traj.time < start + 0.3] != 0.0)
    if len(k.goal) > 2:  # then the final turn: within 5 degrees of the goal heading, truly
        err = math.remainder(traj.final_pose[2] - k.goal[2], 2.0 * math.pi)
        assert abs(err) < math.radians(5.0)


def test_cycle_budget(point_run, pose_run):
    for res in (point_run, pose_run):
        st = res.stats
        assert st["control_steps"] > 100
        assert st["control_step_share"] < 0.10  # of the 100 ms period
        assert st["encoder_interrupts"] == {
            "left": st["encoder_edges"]["left"],
            "right": st["encoder_edges"]["right"],
        }
        assert st["cycles_per_encoder_interrupt"] is not None
        # the 1 ms tick and millis() take about 0.84 %; the telemetry's ~200 bytes a step
        # are one transmit interrupt each (2000/s at about 40 cycles: 0.5 % of 16 MHz)
        assert st["interrupt_share"] < 0.02


def test_encoder_interrupts_at_top_speed():
    load = hil.encoder_interrupt_load("go_to_point", seconds=2.0)
    assert load["top_speed"] > 0.09  # full duty on both wheels
    assert load["encoder_interrupts"] == load["edges"] > 0
    assert load["encoder_interrupt_share"] < 0.01
    assert load["interrupt_share"] < 0.02  # with the 1 ms tick, millis() and the telemetry


def test_avoid_obstacles_passes_the_wall():
    res = hil.simulate_hil("avoid_obstacles", duration=60.0)
    traj = res.trajectory
    assert traj.mode_switches >= 1  # it saw the wall and followed it
    assert not traj.collided
    assert traj.status == "goal"
    # about 25 mm with avoid's held turn (HOLD_BAND); 8 mm when the head-on turn chattered
    assert traj.min_clearance >= 0.015


def test_avoid_obstacles_sees_the_wall():
    res = hil.simulate_hil("avoid_obstacles", duration=60.0)
    traj = res.trajectory
    t_switch, before, after = traj.events[0]
    assert (before, after) == (0, 1)  # go-to-goal -> follow, from the IR reading on ADC3
    i = int(np.searchsorted(traj.time, t_switch))
    x, y, theta = traj.pose[i]
    # the sketch follows once the wall it sees along the beam is nearer than D_FOLLOW
    beam = float(raycast(World.from_spec(list(hil.THESIS_WALL)), [x, y], theta))
    assert 0.2 < beam < hil.read_sketch("avoid_obstacles").values["D_FOLLOW"] + 0.02
    assert res.stats["control_step_share"] < 0.10


# ---- the command's output ------------------------------------------------------------------
def test_run_hil_writes_run_files(tmp_path):
    summary = hil.run_hil("go_to_point", None, tmp_path, duration=2.0)
    header = (tmp_path / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert tuple(header) == REC_COLUMNS
    saved = json.loads((tmp_path / "summary.json").read_text())
    assert saved["hil"]["example"] == "go_to_point"
    assert saved["status"] == "timeout"
    assert saved["hil"]["control_steps"] == 19
    odo = (tmp_path / "firmware_odometry.csv").read_text().splitlines()
    assert odo[0] == "t,x,y,theta"
    assert len(odo) == 1 + 19
    assert set(summary) >= set(saved)


def test_kinematic_scenario_is_refused():
    with pytest.raises(ValueError, match=r"robot\.model must be 'dynamic'"):
        hil.simulate_hil("go_to_point", "go-to-point", duration=1.0)


def test_watchdog_is_armed():
    # ATmega328P datasheet: WDTCSR at data address 0x60; WDE is bit 3, the prescaler bits
    # WDP3..0 are bits 5, 2..0. WDTO_500MS is WDP2 | WDP0 (64 k cycles of the 128 kHz
    # oscillator, 0.5 s), system reset mode: WDE set, WDIE (bit 6) clear.
    with hil.Emulator(hil.elf_path("go_to_point")) as emu:
        for _ in range(300):
            emu.step(0, 0)
        buf = (ctypes.c_uint8 * 1)()
        assert emu._lib.hil_read_data(emu.handle, 0x60, buf, 1) == 0
        wdtcsr = buf[0]
    assert wdtcsr & 0x08  # WDE
    assert not wdtcsr & 0x40  # WDIE: reset, not interrupt
    assert wdtcsr & 0x27 == 0x05  # WDP2 | WDP0


def test_the_run_is_closed_as_the_simulator_closes_its_runs(point_run):
    # the record, the goal test and the trajectory are the simulator's: same columns, the start
    # at rest at t = 0, the first goal time the first millisecond the true position came
    # within the sketch's stop radius (<=, as check_goal), and the law's mode names
    from diffdrive.registry import get_controller
    from diffdrive.sim import simulate

    traj = point_run.trajectory
    ref = simulate(hil.default_scenario("go_to_point").replace(controller=lambda t, p, g: (0, 0)))
    assert traj.columns == ref.columns
    assert traj.time[0] == 0.0
    assert tuple(traj.pose[0]) == tuple(hil.default_scenario("go_to_point").start)
    assert traj.status == "goal"
    stop = hil.read_sketch("go_to_point").stop_radius
    goal = np.array(traj.goal[:2])
    before = traj.time < traj.time_to_goal - 1e-9
    assert np.all(np.hypot(*(traj.pose[before, :2] - goal).T) > stop)
    assert traj.mode_names == get_controller("cartesian").modes
    pose_modes = hil.simulate_hil("go_to_pose", duration=1.0).trajectory.mode_names
    assert pose_modes == get_controller("posture").modes


def test_another_plant_step_is_refused():
    # the emulated board runs a millisecond a call: any other dt is an error, not ignored
    from dataclasses import replace

    from diffdrive.params import ParameterError

    sc = hil.default_scenario("go_to_point")
    sc = sc.replace(sim=replace(sc.sim, dt=0.002))
    with pytest.raises(ParameterError, match="1 ms"):
        hil.simulate_hil("go_to_point", sc, duration=1.0)

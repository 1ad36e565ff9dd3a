"""``firmware.switching`` and ``firmware.boundary_following``: the C behaviours in the loop.

The parity tests run the thesis's switching world (Fig 5.4) and its boundary-following world
(Fig 5.9) twice, with the compiled Python behaviour and with the C one (single precision,
through the cffi extension), on the same plant and sensor, and compare the true positions row
by row.
They stay within 1 mm over the whole run (in practice about 4e-8 m).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from diffdrive.behaviours import BOUNDARY_MODES, SWITCHING_MODES
from diffdrive.controllers import make_controller, registered
from diffdrive.controllers.conformance import CHECK_DT, check_controller
from diffdrive.law import Command, command
from diffdrive.observation import make_observation
from diffdrive.registry import build_controller, get_controller
from diffdrive.scenarios import load_scenarios
from diffdrive.sim import simulate

POSITION_TOL = 1e-3  # [m], issue 6 section 6
BEHAVIOURS = {
    "firmware.switching": "switching",
    "firmware.boundary_following": "boundary_following",
}


def test_registered_with_the_python_keys_and_modes():
    reg = registered()
    for name, base in BEHAVIOURS.items():
        assert not reg[name].compiled
        assert reg[name].config_cls is reg[base].config_cls
        assert reg[name].modes == reg[base].modes
    assert reg["firmware.switching"].modes == SWITCHING_MODES
    assert reg["firmware.boundary_following"].modes == BOUNDARY_MODES


@pytest.mark.parametrize("name", list(BEHAVIOURS))
def test_missing_extension_names_the_fix(no_extension, name):
    with pytest.raises(no_extension.FirmwareError, match=r"not built.*pip install -e \."):
        make_controller(name)


@pytest.mark.parametrize("name", list(BEHAVIOURS))
def test_conformance(fw, name):
    check_controller(name)


def _readings_world():
    # a wall 0.1 m ahead and one 0.3 m to the left, one beam that sees nothing
    return make_observation([(0.1, 0.0), (0.3, math.pi / 2), (math.inf, -math.pi / 2)])


@pytest.mark.parametrize("name", list(BEHAVIOURS))
def test_readings_reach_the_c_behaviour_and_none_means_blind(fw, name):
    obs = _readings_world()
    a = make_controller(name)
    ref = make_controller(BEHAVIOURS[name])
    pose, goal = [0.0, 0.0, 0.2], [1.0, 0.0]
    got = command(a, 0.0, pose, goal, CHECK_DT, obs)
    expected = command(ref, 0.0, pose, goal, CHECK_DT, obs)
    np.testing.assert_allclose(got[:2], expected[:2], atol=1e-5)
    assert got.mode == expected.mode == a.state[-1] == ref.state[-1] != 0.0  # it saw the wall
    # no readings: the behaviour is blind and goes to the goal
    a.reset()
    blind = command(a, 0.0, pose, goal, CHECK_DT)
    fresh = ref.__class__(ref.spec, ref.config)
    np.testing.assert_allclose(blind[:2], command(fresh, 0.0, pose, goal, 0.1)[:2], atol=1e-5)
    assert a.state[-1] == 0.0
    with pytest.raises(ValueError, match="readings block"):
        command(a, 0.0, pose, goal, CHECK_DT, np.array([3.0, 1.0]))


def test_boundary_state_is_mirrored(fw):
    c = make_controller("firmware.boundary_following", direction="cw")
    obs = make_observation([(0.12, 0.0)])
    command(c, 0.0, [0.0, 0.0, 0.0], [1.0, 0.0], 0.1, obs)
    assert c.state[-1] == BOUNDARY_MODES.index("follow")
    assert c.state[0] == -1.0
    assert c.state[1] == pytest.approx(1.0)
    c.reset()
    assert not c.state.any()
    assert c._c.state.mode == 0
    assert c._c.state.direction == 0


@pytest.mark.parametrize("scenario", ["thesis/fig5.4", "thesis/fig5.9"])
def test_closed_loop_c_and_python_stay_within_a_millimetre(fw, scenario):
    (sc,) = load_scenarios(scenario)
    py = sc.controller
    c = build_controller(get_controller(f"firmware.{py.name}"), py.config)
    a = simulate(sc)
    b = simulate(sc.replace(controller=c))
    assert a.status == b.status == "goal"
    assert a.pose.shape == b.pose.shape
    np.testing.assert_array_equal(a.time, b.time)
    position = float(np.max(np.hypot(*(a.pose[:, :2] - b.pose[:, :2]).T)))
    assert position < POSITION_TOL, f"{scenario}: positions differ by {position:.3e} m"
    assert not b.collided


def test_a_scenario_file_can_name_the_c_behaviour(fw):
    (sc,) = load_scenarios("thesis/fig5.9", ["controller.type=firmware.boundary_following"])
    assert sc.controller.name == "firmware.boundary_following"
    assert simulate(sc).status == "goal"


class _Limited:
    """The sketch's outer loop: a behaviour, then a rate limiter on v and omega."""

    def __init__(self, law, tick, limits):
        self.law, self.tick, self.limits = law, tick, limits
        self.value = [0.0, 0.0]

    def reset(self):
        self.law.reset()
        self.value = [0.0, 0.0]

    observes = True

    def __call__(self, obs):
        wanted_cmd = self.law(obs._replace(dt=self.tick))[:2]
        for i, (target, (top, rate)) in enumerate(zip(wanted_cmd, self.limits, strict=True)):
            wanted = min(max(target, -top), top)
            step = rate * self.tick
            self.value[i] = max(self.value[i] - step, min(self.value[i] + step, wanted))
        return Command(self.value[0], self.value[1], 0)


def test_one_forward_sensor_head_on_c_and_python_agree_with_the_held_turn(fw):
    # the avoid_obstacles sketch's world, law and limiter: one Sharp sensor at the centre sees
    # the wall dead ahead, where the sign of the away error is float rounding. The held turn
    # makes it irrelevant; with hold_band = 0 the C law (float) flipped its turn where the
    # Python one (double) did not, and the paths parted by about 9 mm.
    from diffdrive.embedded import hil

    k = hil.read_sketch("avoid_obstacles")
    v = k.values
    params = {
        "k_s": v["K_S"],
        "k_theta": v["K_THETA"],
        "k_o": v["K_O"],
        "k_theta_o": v["K_THETA_O"],
        "d_avoid": v["D_AVOID"],
        "d_follow": v["D_FOLLOW"],
        "k_d": v["K_D"],
        "progress": v["PROGRESS"],
        "guard_distance": v["GUARD_DISTANCE"],
        "guard_gain": v["GUARD_GAIN"],
        "v_max": v["V_MAX"],
        "omega_max": v["OMEGA_MAX"],
        "stop_radius": k.stop_radius,
        "direction": "cw",
        "hold_band": v["HOLD_BAND"],
    }
    limits = ((v["V_MAX"], v["ACCEL_MAX"]), (v["OMEGA_MAX"], v["ALPHA_MAX"]))
    sc = hil.default_scenario("avoid_obstacles")
    runs = [
        simulate(sc.replace(controller=_Limited(make_controller(name, **params), k.tick, limits)))
        for name in ("boundary_following", "firmware.boundary_following")
    ]
    n = min(len(r.time) for r in runs)
    position = float(np.max(np.hypot(*(runs[0].pose[:n, :2] - runs[1].pose[:n, :2]).T)))
    assert position < POSITION_TOL, f"positions differ by {position:.3e} m"
    assert all(r.status == "goal" and not r.collided for r in runs)
    assert runs[0].min_clearance == pytest.approx(runs[1].min_clearance, abs=POSITION_TOL)


@pytest.mark.parametrize(("name", "mode", "turn"), [("cw", "avoid", 1.0), ("ccw", "avoid", -1.0)])
def test_the_c_state_is_mirrored_into_the_declared_state_by_name(name, mode, turn):
    # head-on at 5 cm, goal 1 m ahead: avoid, d_tau = 1, s = -1 for cw (+1 for ccw) and the
    # held turn opposite to s (diffdrive.behaviours.boundary), in C as in Python
    obs = make_observation([(0.05, 0.0)])
    c = make_controller("firmware.boundary_following", direction=name, hold_band=0.35)
    py = make_controller("boundary_following", direction=name, hold_band=0.35)
    for ctl in (c, py):
        command(ctl, 0.0, [0.0, 0.0, 0.0], [1.0, 0.0], 0.01, obs)
    s = get_controller("boundary_following").state_index
    for ctl in (c, py):
        assert ctl.state[s.mode] == BOUNDARY_MODES.index(mode)
        assert ctl.state[s.turn] == turn
        assert ctl.state[s.direction] == -turn
        assert ctl.state[s.d_tau] == pytest.approx(1.0)
        assert ctl.state[s.has_start] == 0.0  # boundary following records no start

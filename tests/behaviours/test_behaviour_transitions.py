"""Each transition of each behaviour's state machine, driven by crafted observations."""

import math

import pytest

from diffdrive.behaviours import BOUNDARY_MODES, SWITCHING_MODES, VFH_MODES
from diffdrive.controllers import make_controller
from diffdrive.law import command
from diffdrive.observation import FLAG_TOO_CLOSE, make_observation

GOAL = [1.0, 0.0]


def obstacle_at(distance, angle=0.0):
    """One ideal reading: an obstacle point ``distance`` away at ``angle`` from the heading."""
    return make_observation([(distance, angle)])


def step(c, obs, pose=(0.0, 0.0, 0.0), goal=GOAL):
    v, w, m = command(c, 0.0, list(pose), goal, 0.01, obs)
    kept = int(c.state[at(c, "mode")]) if "mode" in c.law.state else 0
    assert m == kept  # the mode returned is the one the machine keeps
    return v, w, m


def at(c, name):
    """Offset of the declared state field ``name`` of controller ``c``'s law."""
    return getattr(c.law.state_index, name)


def mode(names, name):
    return float(names.index(name))


# ---- switching -------------------------------------------------------------------------


def test_switching_go_to_avoid_below_d_avoid():
    c = make_controller("switching", d_avoid=0.1, d_clear=0.15)
    _, _, m = step(c, obstacle_at(0.11))
    assert m == SWITCHING_MODES.index("go_to_goal")
    v, w, m = step(c, obstacle_at(0.09))
    assert m == SWITCHING_MODES.index("avoid")
    # facing the obstacle: it turns away (hard, head-on) and does not drive forward
    assert v == 0.0
    assert abs(w) == pytest.approx(math.pi * c.config.k_theta_o)


def test_switching_holds_avoid_inside_the_band_then_clears():
    c = make_controller("switching", d_avoid=0.1, d_clear=0.15)
    c.state[at(c, "mode")] = mode(SWITCHING_MODES, "avoid")
    _, _, m = step(c, obstacle_at(0.14))  # inside the band: keeps avoiding
    assert m == SWITCHING_MODES.index("avoid")
    _, _, m = step(c, obstacle_at(0.16))
    assert m == SWITCHING_MODES.index("go_to_goal")


def test_switching_avoid_clears_when_nothing_is_seen():
    c = make_controller("switching")
    c.state[at(c, "mode")] = mode(SWITCHING_MODES, "avoid")
    _, _, m = step(c, make_observation([(math.inf, 0.0)]))
    assert m == SWITCHING_MODES.index("go_to_goal")


def test_switching_without_band_is_rejected_when_inverted():
    from diffdrive.params import ParameterError

    with pytest.raises(ParameterError, match="d_clear"):
        make_controller("switching", d_avoid=0.2, d_clear=0.1)


# ---- boundary following and bug2 --------------------------------------------------------


@pytest.mark.parametrize("name", ["boundary_following", "bug2"])
def test_go_to_follow_records_d_tau_and_direction(name):
    c = make_controller(name, d_avoid=0.05, d_follow=0.1)
    # obstacle straight ahead, goal beyond it: blocked
    _, _, m = step(c, obstacle_at(0.08))
    assert BOUNDARY_MODES[m] == "follow"
    assert c.state[at(c, "d_tau")] == pytest.approx(1.0)  # d_tau: the goal distance at entry
    assert c.state[at(c, "direction")] in (1.0, -1.0)


@pytest.mark.parametrize("name", ["boundary_following", "bug2"])
def test_go_does_not_follow_an_obstacle_behind(name):
    c = make_controller(name, d_avoid=0.05, d_follow=0.1)
    _, _, m = step(c, obstacle_at(0.08, math.pi))  # behind: the goal is clear
    assert BOUNDARY_MODES[m] == "go_to_goal"


@pytest.mark.parametrize("name", ["boundary_following", "bug2"])
def test_go_to_avoid_when_too_close(name):
    c = make_controller(name, d_avoid=0.05, d_follow=0.1)
    _, _, m = step(c, obstacle_at(0.04, math.pi))
    assert BOUNDARY_MODES[m] == "avoid"
    assert c.state[at(c, "d_tau")] == pytest.approx(1.0)


def test_auto_direction_takes_the_goal_side():
    # obstacle ahead (east), goal up and to the right: the follow heading north is nearer
    c = make_controller("boundary_following", d_avoid=0.05, d_follow=0.1)
    step(c, obstacle_at(0.08), goal=[1.0, 1.0])
    assert c.state[at(c, "direction")] == -1.0  # clockwise: beta_ao - pi/2 = pi/2 (north)
    c = make_controller("boundary_following", d_avoid=0.05, d_follow=0.1)
    step(c, obstacle_at(0.08), goal=[1.0, -1.0])
    assert c.state[at(c, "direction")] == 1.0
    c = make_controller("boundary_following", d_avoid=0.05, d_follow=0.1, direction="ccw")
    step(c, obstacle_at(0.08), goal=[1.0, 1.0])
    assert c.state[at(c, "direction")] == 1.0


def test_direction_is_kept_while_following():
    c = make_controller("boundary_following", d_avoid=0.05, d_follow=0.1)
    step(c, obstacle_at(0.08), goal=[1.0, 1.0])
    first = c.state[at(c, "direction")]
    # the goal moves to the other side; the choice made at entry stands
    step(c, obstacle_at(0.08), goal=[1.0, -1.0])
    assert c.state[at(c, "direction")] == first


def test_follow_to_avoid_and_back():
    c = make_controller("boundary_following", d_avoid=0.05, d_follow=0.1)
    step(c, obstacle_at(0.08))
    _, _, m = step(c, obstacle_at(0.04, math.pi / 2))
    assert BOUNDARY_MODES[m] == "avoid"
    _, _, m = step(c, obstacle_at(0.07, math.pi / 2))  # not yet past d_ref = 0.075
    assert BOUNDARY_MODES[m] == "avoid"
    _, _, m = step(c, obstacle_at(0.08, math.pi / 2))
    assert BOUNDARY_MODES[m] == "follow"


def test_follow_leaves_only_when_closer_than_d_tau_and_clear():
    c = make_controller("boundary_following", d_avoid=0.05, d_follow=0.1, progress=0.01)
    step(c, obstacle_at(0.08), pose=(0.0, 0.0, 0.0))  # d_tau = 1
    # closer to the goal but the obstacle still blocks it: keep following
    _, _, m = step(c, obstacle_at(0.08), pose=(0.5, 0.0, 0.0))
    assert BOUNDARY_MODES[m] == "follow"
    # clear (obstacle behind) but no closer than d_tau: keep following
    _, _, m = step(c, obstacle_at(0.08, math.pi), pose=(0.0, 0.1, 0.0))
    assert BOUNDARY_MODES[m] == "follow"
    # closer and clear: leave
    _, _, m = step(c, obstacle_at(0.08, math.pi), pose=(0.5, 0.0, 0.0))
    assert BOUNDARY_MODES[m] == "go_to_goal"


@pytest.mark.parametrize("name", ["boundary_following", "bug2"])
def test_follow_and_avoid_leave_when_nothing_is_seen(name):
    nothing = make_observation([(math.inf, 0.0)])
    for start in ("follow", "avoid"):
        c = make_controller(name)
        c.state[at(c, "mode")] = mode(BOUNDARY_MODES, start)
        _, _, m = step(c, nothing)
        assert BOUNDARY_MODES[m] == "go_to_goal"


def test_bug2_leaves_only_on_the_m_line():
    c = make_controller("bug2", d_avoid=0.05, d_follow=0.1, mline_tolerance=0.02)
    step(c, obstacle_at(0.08), pose=(0.0, 0.0, 0.0))  # start and hit point (0, 0), d_hit = 1
    assert (c.state[at(c, "start_x")], c.state[at(c, "start_y")]) == (0.0, 0.0)
    # closer and clear, but 0.2 m off the line y = 0: keep following
    _, _, m = step(c, obstacle_at(0.08, math.pi), pose=(0.5, 0.2, 0.0))
    assert BOUNDARY_MODES[m] == "follow"
    # the same where boundary following would leave
    b = make_controller("boundary_following", d_avoid=0.05, d_follow=0.1)
    step(b, obstacle_at(0.08))
    _, _, mb = step(b, obstacle_at(0.08, math.pi), pose=(0.5, 0.2, 0.0))
    assert BOUNDARY_MODES[mb] == "go_to_goal"
    # back on the line: leave
    _, _, m = step(c, obstacle_at(0.08, math.pi), pose=(0.5, 0.01, 0.0))
    assert BOUNDARY_MODES[m] == "go_to_goal"


def test_follow_heading_is_along_the_boundary():
    c = make_controller("boundary_following", d_avoid=0.05, d_follow=0.1, k_d=0.0, direction="ccw")
    c.state[at(c, "mode")] = mode(BOUNDARY_MODES, "follow")
    c.state[at(c, "direction")], c.state[at(c, "d_tau")] = 1.0, 1.0
    # obstacle on the left (north) at the band's middle, robot heading east: ccw keeps it on
    # the left, so the heading error is zero and the robot drives on
    v, w, m = step(c, obstacle_at(0.075, math.pi / 2))
    assert BOUNDARY_MODES[m] == "follow"
    assert w == pytest.approx(0.0, abs=1e-12)
    assert v > 0.0


# ---- vfh ---------------------------------------------------------------------------------


def test_vfh_goal_when_the_way_is_free():
    c = make_controller("vfh")
    _, w, m = step(c, obstacle_at(0.3, math.pi))  # obstacle behind
    assert VFH_MODES[m] == "goal"
    assert w == pytest.approx(0.0, abs=1e-12)


def test_vfh_goal_to_detour_to_goal():
    c = make_controller("vfh")
    step(c, make_observation([(math.inf, 0.0)]))
    _, w, m = step(c, obstacle_at(0.2))  # straight ahead, across the goal's bearing
    assert VFH_MODES[m] == "detour"
    assert w != 0.0
    _, _, m = step(c, obstacle_at(0.3, math.pi))
    assert VFH_MODES[m] == "goal"


def test_vfh_blocked_and_out():
    ring = [(0.1, 2 * math.pi * k / 16) for k in range(16)]  # surrounded
    c = make_controller("vfh")
    v, _, m = step(c, make_observation(ring))
    assert VFH_MODES[m] == "blocked"
    assert v == 0.0
    _, _, m = step(c, obstacle_at(0.2))
    assert VFH_MODES[m] == "detour"
    c.state[at(c, "mode")] = mode(VFH_MODES, "blocked")
    _, _, m = step(c, make_observation([(math.inf, 0.0)]))
    assert VFH_MODES[m] == "goal"
    _, _, m = step(c, make_observation(ring))
    assert VFH_MODES[m] == "blocked"
    _, _, m = step(c, obstacle_at(0.2))
    assert VFH_MODES[m] == "detour"
    _, _, m = step(c, make_observation(ring))
    assert VFH_MODES[m] == "blocked"


def test_vfh_histogram_hysteresis_keeps_a_sector_blocked():
    # density 1 - (d/0.6)^2: 0.75 at 0.3 m (blocked), 0.5 at 0.42 m (between the thresholds)
    c = make_controller("vfh")
    step(c, obstacle_at(0.3))
    blocked_mask = int(c.state[at(c, "mask")])
    assert blocked_mask & 1  # sector 0 (east) blocked
    step(c, obstacle_at(0.42))
    assert int(c.state[at(c, "mask")]) & 1  # kept blocked in the band
    fresh = make_controller("vfh")
    step(fresh, obstacle_at(0.42))
    assert not int(fresh.state[at(fresh, "mask")]) & 1  # a fresh histogram leaves it free


# ---- shared: the guard and the sensors' flags --------------------------------------------


def test_guard_stops_forward_motion_towards_a_close_point():
    c = make_controller("switching", d_avoid=0.01, d_clear=0.01, guard_distance=0.075)
    v, _, _ = step(c, obstacle_at(0.07))
    assert v == 0.0
    # behind, 0.0745 m: the approach rule leaves the 0.15 m/s, the period guard does not. A
    # command held for 0.01 s must stay inside the free disc less r = 0.075 - 0.15 * 0.01 =
    # 0.0735 m, so it may travel 0.001 m: 0.1 m/s
    v, _, _ = step(c, obstacle_at(0.0745, math.pi))
    assert v == pytest.approx(0.1)
    v, _, _ = step(c, obstacle_at(0.07, math.pi))  # inside r: the robot only turns
    assert v == 0.0
    v, _, _ = step(c, obstacle_at(0.08, math.pi))  # behind, beyond the guard: no limit
    assert v == pytest.approx(0.15)
    v, _, _ = step(c, obstacle_at(0.1))  # ahead, beyond the guard: limited to gain * 0.025
    assert v == pytest.approx(0.025)


def test_period_guard_keeps_the_turn_from_bringing_a_close_point_ahead():
    # goal up and to the left: go to goal turns left. A point 0.0745 m away at 90.5 deg
    # (left, just behind the perpendicular): driving forward, a left turn of more than 0.5 deg
    # within the 0.01 s period would bring it ahead, so omega <= radians(0.5) / 0.01 = 0.873
    c = make_controller("switching", d_avoid=0.01, d_clear=0.01)
    goal = [0.0, 1.0]
    _, free_w, _ = step(c, obstacle_at(5.0), goal=goal)
    assert free_w > 1.0  # the unguarded turn exceeds the limit
    v, w, _ = step(c, obstacle_at(0.0745, math.radians(90.5)), goal=goal)
    assert w == pytest.approx(math.radians(0.5) / 0.01)
    assert 0.0 <= v <= 0.1 + 1e-12  # and the speed is held to the free disc (above)
    # the same point on the right: a left turn takes the travel away from it, no limit
    v, w, _ = step(c, obstacle_at(0.0745, math.radians(-90.5)), goal=goal)
    assert w == pytest.approx(free_w)


def test_too_close_reading_counts_as_touching_the_sensor():
    obs = make_observation([(0.2, 0.0, 0.0, 0.0, FLAG_TOO_CLOSE)])
    c = make_controller("switching", d_avoid=0.1, d_clear=0.12)
    _, _, m = step(c, obs)
    assert SWITCHING_MODES[m] == "avoid"  # a valid 0.2 m reading would not switch
    c = make_controller("switching", d_avoid=0.1, d_clear=0.12)
    _, _, m = step(c, make_observation([(0.2, 0.0)]))
    assert SWITCHING_MODES[m] == "go_to_goal"


def test_blending_weights_follow_sigma():
    c = make_controller("blending", gamma=20.0, k_s=0.1, k_o=0.0, v_max=10.0)
    v, _, _ = step(c, obstacle_at(0.05, math.pi))
    sigma = 1.0 - math.exp(-20.0 * 0.05)
    assert v == pytest.approx(0.1 * sigma * 1.0)
    v_free, w_free, _ = step(c, make_observation([]))
    assert v_free == pytest.approx(0.1)
    assert w_free == 0.0


def test_avoid_stops_with_nothing_in_sight_and_backs_away_otherwise():
    c = make_controller("avoid")
    assert step(c, make_observation([]))[:2] == (0.0, 0.0)
    v, w, _ = step(c, obstacle_at(0.3, math.pi))  # behind: already pointing away
    assert v == pytest.approx(0.15)  # k_o d_o = 0.15, at v_max
    assert w == pytest.approx(0.0, abs=1e-12)


def test_modes_are_registered():
    from diffdrive.controllers import registered

    reg = registered()
    assert reg["switching"].modes == SWITCHING_MODES
    assert reg["boundary_following"].modes == BOUNDARY_MODES
    assert reg["vfh"].modes == VFH_MODES
    assert all(reg[n].compiled for n in ("go_to_goal", "avoid", "blending", "bug2"))


# ---- the held turn head-on -----------------------------------------------------------------


def test_switching_holds_the_head_on_turn_towards_the_goal_side():
    c = make_controller("switching", d_avoid=0.1, d_clear=0.15, hold_band=0.35)
    k = c.config.k_theta_o
    left, right = [1.0, 0.5], [1.0, -0.5]
    v, w, m = step(c, obstacle_at(0.05), goal=left)
    assert m == SWITCHING_MODES.index("avoid")
    assert v == 0.0
    assert w == pytest.approx(math.pi * k)  # counter-clockwise: the goal is on the left
    assert c.state[at(c, "turn")] == 1.0
    # a hair to the left, e = -pi + 0.05: the plain law would turn clockwise
    _, w, _ = step(c, obstacle_at(0.05, 0.05), goal=left)
    assert w == pytest.approx((math.pi - 0.05) * k)
    # the goal moves to the right: the sense taken on entry is kept
    _, w, _ = step(c, obstacle_at(0.05, 0.05), goal=right)
    assert w > 0.0
    # out of the band: the plain law, and the sense is forgotten
    _, w, _ = step(c, obstacle_at(0.05, 0.5), goal=right)
    assert w == pytest.approx(-(math.pi - 0.5) * k)
    assert c.state[at(c, "turn")] == 0.0
    # head-on again with the goal on the right: clockwise
    _, w, _ = step(c, obstacle_at(0.05), goal=right)
    assert w == pytest.approx(-math.pi * k)
    assert c.state[at(c, "turn")] == -1.0
    # back to the goal: forgotten
    _, _, m = step(c, obstacle_at(0.2), goal=right)
    assert m == SWITCHING_MODES.index("go_to_goal")
    assert c.state[at(c, "turn")] == 0.0


@pytest.mark.parametrize(("direction", "turn"), [("cw", 1.0), ("ccw", -1.0)])
def test_boundary_avoid_turns_head_on_the_way_round_the_boundary(direction, turn):
    c = make_controller("boundary_following", direction=direction, hold_band=0.35)
    k = c.config.k_theta_o
    v, w, m = step(c, obstacle_at(0.05))
    assert m == BOUNDARY_MODES.index("avoid")
    assert v == 0.0
    assert w == pytest.approx(turn * math.pi * k)
    assert c.state[at(c, "turn")] == turn
    # just off the other side of dead ahead: still the same way
    _, w, _ = step(c, obstacle_at(0.05, 0.05 * turn))
    assert w == pytest.approx(turn * (math.pi - 0.05) * k)
    # beyond d_ref: follow, and the held turn is forgotten
    _, _, m = step(c, obstacle_at(0.125))
    assert m == BOUNDARY_MODES.index("follow")
    assert c.state[at(c, "turn")] == 0.0


@pytest.mark.parametrize("name", ["switching", "boundary_following", "bug2"])
def test_head_on_turn_does_not_flip_with_the_noise(name):
    # the point dead ahead, a micro-radian either side: the away error flips between +-pi
    angles = [1e-6, -1e-6] * 4
    held = make_controller(name, hold_band=0.35)
    thesis = make_controller(name, hold_band=0.0)
    held_w = [step(held, obstacle_at(0.05, a))[1] for a in angles]
    thesis_w = [step(thesis, obstacle_at(0.05, a))[1] for a in angles]
    assert len({math.copysign(1.0, w) for w in held_w}) == 1
    assert len({math.copysign(1.0, w) for w in thesis_w}) == 2  # the chatter it removes


@pytest.mark.parametrize("name", ["switching", "boundary_following", "bug2"])
@pytest.mark.parametrize("band", [-0.1, math.pi / 2, 2.0, True, "wide", math.nan])
def test_hold_band_outside_its_range_is_rejected(name, band):
    from diffdrive.params import ParameterError

    with pytest.raises(ParameterError, match="hold_band"):
        make_controller(name, hold_band=band)

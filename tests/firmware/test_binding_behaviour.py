"""The C laws called through the binding give the outputs their equations give, field by field.

A binding that writes a value into the wrong field of a C struct (two fields swapped, say)
still has the right size; these tests catch it by behaviour: every parameter gets a distinct
value, and each case is worked out by hand from the law's documented equations, so that any
two parameters exchanged change an output. They do not depend on how the binding is made.
The C core computes in single precision: agreement to 1e-5 relative.
"""

from __future__ import annotations

import math

import pytest

from diffdrive.controllers.cartesian import CartesianConfig
from diffdrive.controllers.posture import PostureConfig


def approx(x: float) -> object:
    return pytest.approx(x, rel=1e-5, abs=1e-6)


def test_cartesian_gains_limits_and_radii_reach_their_fields(fw):
    # v = k_s d cos(e), omega = k_theta e (eqs 4.23-4.27); at rest inside the singular radius
    # (it no longer creeps there, issue 13) and inside the stop radius; then |v| <= v_max,
    # |omega| <= omega_max. Inside either radius the command is the same zero, so a swap of
    # those two fields is caught by the layout check (embedded/layout.py), not here.
    unlimited = CartesianConfig(k_s=0.3, k_theta=0.8, stop_radius=0.04, singular_radius=0.1)
    # from the origin facing +x to (1, 1): d = sqrt 2, e = pi / 4
    v, w = fw.c_cartesian_command(unlimited.pack(), 0.0, 0.0, 0.0, 1.0, 1.0)
    assert (v, w) == (approx(0.3), approx(0.8 * math.pi / 4))
    limited = CartesianConfig(
        k_s=0.3, k_theta=0.8, v_max=0.2, omega_max=0.5, stop_radius=0.04, singular_radius=0.1
    )
    assert fw.c_cartesian_command(limited.pack(), 0.0, 0.0, 0.0, 1.0, 1.0) == (
        approx(0.2),
        approx(0.5),
    )
    # 7 cm away, between the radii, the goal behind: at rest
    assert fw.c_cartesian_command(unlimited.pack(), 0.0, 0.0, 0.0, -0.07, 0.0) == (0.0, 0.0)
    # 12 cm away, beyond both radii, the goal behind: e = pi, v = -0.3 * 0.12, omega = 0.8 pi
    v, w = fw.c_cartesian_command(unlimited.pack(), 0.0, 0.0, 0.0, -0.12, 0.0)
    assert (v, abs(w)) == (approx(-0.036), approx(0.8 * math.pi))
    # 3 cm away, inside the stop radius: stopped
    assert fw.c_cartesian_command(unlimited.pack(), 0.0, 0.0, 0.0, 0.0, 0.03) == (0.0, 0.0)
    # the object form, from (0.1, -0.2) heading 0.3 rad to (1.0, 0.5): d = sqrt(0.9^2 + 0.7^2),
    # e = atan2(0.7, 0.9) - 0.3; v = 0.3 d cos(e) = 0.3205 is cut to 0.2, omega = 0.8 e = 0.2888
    law = fw.CartesianC(limited.pack())
    d, e = math.hypot(0.9, 0.7), math.atan2(0.7, 0.9) - 0.3
    assert 0.3 * d * math.cos(e) > 0.2
    assert law.step(0.1, -0.2, 0.3, 1.0, 0.5) == (approx(0.2), approx(0.8 * e))
    law = fw.CartesianC(unlimited.pack())
    assert law.step(0.1, -0.2, 0.3, 1.0, 0.5) == (approx(0.3 * d * math.cos(e)), approx(0.8 * e))


def test_posture_gains_reach_their_fields(fw):
    # running reference: e = wrap(2 beta - theta_ref - theta) (eq 4.40); from the origin
    # facing +x to (1, 1) with theta_ref = pi / 4: beta = pi / 4, e = pi / 4, so
    # v = k_s sqrt(2) cos(pi / 4) = k_s and omega = k_theta pi / 4
    cfg = PostureConfig(k_s=0.3, k_theta=0.8, stop_radius=0.04, singular_radius=0.1)
    v, w, _, _ = fw.c_posture_command(cfg.pack(), 0, 0.0, 0.0, 0.0, [1.0, 1.0, math.pi / 4, 1.0])
    assert (v, w) == (approx(0.3), approx(0.8 * math.pi / 4))
    limited = PostureConfig(
        k_s=0.3, k_theta=0.8, v_max=0.2, omega_max=0.5, stop_radius=0.04, singular_radius=0.1
    )
    v, w, _, _ = fw.c_posture_command(
        limited.pack(), 0, 0.0, 0.0, 0.0, [1.0, 1.0, math.pi / 4, 1.0]
    )
    assert (v, w) == (approx(0.2), approx(0.5))
    # 3 cm from the goal: inside the stop radius, stopped
    v, w, _, _ = fw.c_posture_command(cfg.pack(), 0, 0.0, 0.0, 0.0, [0.03, 0.0, 0.0, 1.0])
    assert (v, w) == (0.0, 0.0)


def test_odometry_tick_length_and_separation_reach_their_fields(fw):
    # 10 ticks on each wheel of 1 cm per tick: 0.1 m straight ahead (heading 0.3 rad)
    x, y, th = fw.c_odometry_increment(0.0, 0.0, 0.3, 10, 10, 0.01, 0.1, 1)
    assert (x, y, th) == (approx(0.1 * math.cos(0.3)), approx(0.1 * math.sin(0.3)), approx(0.3))
    # -5 / +5 ticks on the spot: dtheta = (5 + 5) * 0.01 / 0.1 = 1 rad, no translation
    x, y, th = fw.c_odometry_increment(0.0, 0.0, 0.0, -5, 5, 0.01, 0.1, 1)
    assert (x, y, th) == (approx(0.0), approx(0.0), approx(1.0))


def test_twist_to_wheels_radius_and_separation(fw):
    # eq 4.5: w = (v -+ L omega / 2) / R = (0.1 -+ 0.025) / 0.02
    assert fw.c_twist_to_wheels(0.1, 0.5, 0.02, 0.1) == (approx(3.75), approx(6.25))


def test_wheel_pi_gains_and_limits_reach_their_fields(fw):
    # velocity form: u_k = u_{k-1} + kp (e_k - e_{k-1}) + ki e_{k-1}, clamped to the limits
    pi = fw.WheelPIC(kp=50.0, ki=5.0, out_min=-900.0, out_max=800.0)
    assert pi.step(10.0, 0.0) == approx(500.0)  # 50 * 10
    assert pi.step(10.0, 0.0) == approx(550.0)  # + 5 * 10
    assert pi.step(10.0, 4.0) == approx(550.0 - 50.0 * 4.0 + 50.0)  # e 10 -> 6
    assert pi.step(100.0, 0.0) == approx(800.0)  # the upper limit
    pi.reset()
    assert pi.step(-100.0, 0.0) == approx(-900.0)  # the lower limit


def test_c_limiter_rate_and_value_reach_their_fields(fw):
    # rate 0.5 per second at 0.1 s steps: 0.05 a step, up to the value limit 0.3
    lim = fw.LimiterC(max_value=0.3, max_rate=0.5)
    out = [lim.step(1.0, 0.1) for _ in range(8)]
    assert out == [approx(0.05 * k) for k in range(1, 7)] + [approx(0.3)] * 2
    lim.reset(0.0)
    assert lim.step(-1.0, 0.1) == approx(-0.05)

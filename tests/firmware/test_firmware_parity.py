"""The C core (through the cffi extension) against the Python kernels on random inputs.

The C core computes in float, Python in double: values agree to
|c - py| <= ATOL + RTOL * |py|. Headings are compared through their wrapped difference.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from diffdrive.angles import wrap_angle, wrap_to_pi
from diffdrive.controllers.cartesian import CartesianConfig, cartesian_command
from diffdrive.kinematics import arc_increment, twist_to_wheels
from diffdrive.odometry import odometry_increment

ATOL = 1e-5
RTOL = 1e-5


def close(c: float, py: float, atol: float = ATOL) -> bool:
    return abs(c - py) <= atol + RTOL * abs(py)


def angle_close(c: float, py: float, atol: float = ATOL) -> bool:
    return abs(math.remainder(c - py, 2.0 * math.pi)) <= atol


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


def test_wrap_matches(fw, rng):
    for a in [0.0, math.pi, -math.pi, *rng.uniform(-50.0, 50.0, 500)]:
        c = fw.c_wrap_to_pi(float(a))
        assert -math.pi < c <= math.pi + 1e-6
        assert angle_close(c, float(wrap_to_pi(a)), ATOL + RTOL * abs(a))


def test_wrap_pi_endpoints(fw):
    # (-pi, pi]: both ends land on +pi, as in Python
    assert fw.c_wrap_to_pi(math.pi) == pytest.approx(math.pi, abs=1e-6)
    assert fw.c_wrap_to_pi(-math.pi) == pytest.approx(math.pi, abs=1e-6)


def test_arc_increment_matches(fw, rng):
    for _ in range(300):
        th = float(rng.uniform(-math.pi, math.pi))
        ds = float(rng.uniform(-0.2, 0.2))
        dth = float(rng.choice([0.0, 1e-6, -2e-3, *rng.uniform(-2.0, 2.0, 3)]))
        c = fw.c_arc_increment(th, ds, dth)
        py = arc_increment(th, ds, dth)
        assert close(c[0], py[0]), (th, ds, dth, c, py)
        assert close(c[1], py[1]), (th, ds, dth, c, py)


@pytest.mark.parametrize("method", [0, 1])
def test_odometry_increment_matches(fw, rng, method):
    mpt = 2.0 * math.pi * 0.019 / 20
    for _ in range(300):
        x, y = rng.uniform(-2.0, 2.0, 2)
        th = float(rng.uniform(-math.pi, math.pi))
        tl, tr = (float(t) for t in rng.integers(-25, 26, 2))
        c = fw.c_odometry_increment(x, y, th, tl, tr, mpt, 0.099, method)
        py = odometry_increment(x, y, th, tl, tr, mpt, 0.099, method)
        assert close(c[0], py[0]), (x, y, th, tl, tr)
        assert close(c[1], py[1]), (x, y, th, tl, tr)
        assert angle_close(c[2], py[2])


def test_odometry_run_stays_close(fw, rng):
    # a 500-sample run: float accumulation stays well inside 1 mm of the double result
    mpt = 2.0 * math.pi * 0.019 / 20
    c = (0.0, 0.0, 0.0)
    py = (0.0, 0.0, 0.0)
    for _ in range(500):
        tl, tr = (float(t) for t in rng.integers(0, 6, 2))
        c = fw.c_odometry_increment(*c, tl, tr, mpt, 0.099, 1)
        py = odometry_increment(*py, tl, tr, mpt, 0.099, 1)
    assert math.hypot(c[0] - py[0], c[1] - py[1]) < 1e-3
    assert angle_close(c[2], py[2], 1e-4)


def test_cartesian_matches(fw, rng):
    configs = [
        CartesianConfig(),
        CartesianConfig(k_s=0.3, k_theta=1.0, v_max=0.1, omega_max=2.0, stop_radius=0.04),
        CartesianConfig(k_s=0.7, k_theta=1.5, singular_radius=0.05),
    ]
    n = 0
    for i in range(900):
        params = configs[i % 3].pack()
        x, y, gx, gy = (float(v) for v in rng.uniform(-2.0, 2.0, 4))
        th = float(rng.uniform(-math.pi, math.pi))
        if i % 5 == 0:
            gx, gy = x + float(rng.uniform(-0.06, 0.06)), y + float(rng.uniform(-0.06, 0.06))
        d = math.hypot(gx - x, gy - y)
        e = wrap_angle(math.atan2(gy - y, gx - x) - th)
        # skip the law's discontinuities, where float and double may pick different sides
        if abs(abs(e) - math.pi) < 1e-3 or min(abs(d - params[4]), abs(d - params[5])) < 1e-4:
            continue
        c = fw.c_cartesian_command(params, x, y, th, gx, gy)
        py = cartesian_command(params, x, y, th, gx, gy)
        assert close(c[0], py[0]), (params, x, y, th, gx, gy, c, py)
        assert close(c[1], py[1]), (params, x, y, th, gx, gy, c, py)
        n += 1
    assert n > 800


def test_cartesian_rejects_wrong_params(fw):
    with pytest.raises(ValueError, match="pack"):
        fw.c_cartesian_command([0.4, 0.5], 0.0, 0.0, 0.0, 1.0, 1.0)


def test_twist_to_wheels_matches(fw, rng):
    for v, om in rng.uniform(-1.0, 1.0, (100, 2)):
        c = fw.c_twist_to_wheels(float(v), float(om), 0.019, 0.099)
        py = twist_to_wheels([v, om], 0.019, 0.099)
        assert close(c[0], py[0])
        assert close(c[1], py[1])


def test_wheel_pi_thesis_sequence(fw):
    # u = u_prev + 50 (e - e_prev) + 5 e_prev, clamped to [0, 255]
    pi = fw.WheelPIC(out_min=0.0)
    assert pi.step(2.0, 0.0) == pytest.approx(100.0)
    assert pi.step(2.0, 1.0) == pytest.approx(60.0)
    for _ in range(100):
        u = pi.step(20.0, 0.0)
    assert u == 255.0
    pi.reset()
    assert pi.step(0.0, 3.0) == 0.0


def test_limiter_rate_and_cap(fw):
    lim = fw.LimiterC(max_value=0.1, max_rate=0.5)
    out = [lim.step(1.0, 0.1) for _ in range(4)]
    assert out == pytest.approx([0.05, 0.1, 0.1, 0.1])


@pytest.mark.parametrize("signed", [True, False])
def test_wheel_pi_sequence_matches_python(fw, rng, signed):
    from diffdrive.controllers.wheel_pi import FirmwarePIConfig, WheelPI

    py = WheelPI(FirmwarePIConfig(signed=signed))
    c = fw.WheelPIC(out_min=-255.0 if signed else 0.0)
    for _ in range(400):
        ref = float(rng.uniform(-4.0, 8.0))
        meas = float(rng.integers(-5 if signed else 0, 8))
        assert close(c.step(ref, meas), py(ref, meas, 0.1), atol=1e-3)


def test_posture_matches_python(fw, rng):
    from diffdrive.controllers.base import CONTROLLER_STATE_SIZE
    from diffdrive.controllers.posture import REVERSE_HYSTERESIS, PostureConfig, posture_command

    configs = [PostureConfig(), PostureConfig(allow_reverse=False, v_max=0.1, stop_radius=0.04)]
    edges = (0.5 * math.pi, 0.5 * math.pi + REVERSE_HYSTERESIS, 0.5 * math.pi - REVERSE_HYSTERESIS)
    n = 0
    for i in range(600):
        params = configs[i % 2].pack()
        x, y, gx, gy = (float(v) for v in rng.uniform(-2.0, 2.0, 4))
        th, gth = (float(v) for v in rng.uniform(-math.pi, math.pi, 2))
        direction = int(rng.choice([0, 1, -1]))
        beta = math.atan2(gy - y, gx - x)
        alpha_d = abs(wrap_angle(beta - gth))
        e = wrap_angle(2.0 * beta - gth - th)
        if min(abs(alpha_d - t) for t in edges) < 1e-3 or abs(abs(e) - math.pi) < 1e-3:
            continue
        state = np.zeros(CONTROLLER_STATE_SIZE)
        state[0] = direction
        goal = np.array([gx, gy, gth, 1.0])
        v, omega = posture_command(params, state, x, y, th, goal)
        cv, comega, cdir, cmode = fw.c_posture_command(params, direction, x, y, th, goal)
        assert close(cv, v)
        assert close(comega, omega, atol=1e-4)
        assert cdir == int(state[0])
        assert cmode == int(state[-1])
        n += 1
    assert n > 500


def test_path_matches_python(fw, rng):
    from diffdrive.controllers.base import CONTROLLER_STATE_SIZE
    from diffdrive.controllers.path import PathConfig, path_command

    square = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
    params = PathConfig(waypoints=square, lookahead=0.1, k_s=0.2, k_theta=1.0).pack()
    for _ in range(300):
        x, y = (float(v) for v in rng.uniform(-0.3, 1.3, 2))
        th = float(rng.uniform(-math.pi, math.pi))
        index = int(rng.integers(0, 4))
        if any(abs(math.hypot(wx - x, wy - y) - 0.1) < 1e-4 for wx, wy in square):
            continue
        state = np.zeros(CONTROLLER_STATE_SIZE)
        state[0] = index
        v, omega = path_command(params, state, x, y, th)
        gx, gy = square[int(state[0])]
        if abs(abs(wrap_angle(math.atan2(gy - y, gx - x) - th)) - math.pi) < 1e-3:
            continue
        cv, comega, cindex = fw.c_path_command(params, index, x, y, th)
        assert cindex == int(state[0])
        assert close(cv, v)
        assert close(comega, omega)


def _f32(x: float) -> float:
    return float(np.float32(x))


def test_c_configs_hold_each_python_field_by_name(fw):
    # every value distinct, so a field filled from the wrong slot shows; the expected C field
    # for each Python field is written out here, from the headers' documentation
    from diffdrive.behaviours.boundary import Bug2Config
    from diffdrive.behaviours.switching import SwitchingConfig
    from diffdrive.controllers.path import PathConfig
    from diffdrive.controllers.posture import PostureConfig

    cart = CartesianConfig(
        k_s=0.31, k_theta=0.92, v_max=0.13, omega_max=1.7, stop_radius=0.041, singular_radius=0.006
    )
    c = fw.CartesianC(cart.pack()).config
    for name in ("k_s", "k_theta", "v_max", "omega_max", "stop_radius", "singular_radius"):
        assert getattr(c, name) == _f32(getattr(cart, name)), name

    post = PostureConfig(k_s=0.21, k_theta=0.83, allow_reverse=False, v_max=0.14, stop_radius=0.03)
    p = fw.PostureC(post.pack()).config
    assert (p.k_s, p.k_theta, p.v_max) == (_f32(0.21), _f32(0.83), _f32(0.14))
    assert (p.stop_radius, p.singular_radius) == (_f32(0.03), _f32(1e-3))
    assert p.omega_max == math.inf
    assert p.allow_reverse == 0

    path = PathConfig(waypoints=[[1.0, 2.0], [3.0, 4.0]], lookahead=0.07, k_s=0.22, k_theta=1.1)
    pc = fw.PathC(path.pack())
    assert (pc.config.law.k_s, pc.config.law.k_theta) == (_f32(0.22), _f32(1.1))
    assert pc.config.lookahead == _f32(0.07)
    assert pc.config.count == 2
    assert (pc.config.waypoints[1].x, pc.config.waypoints[1].y) == (3.0, 4.0)

    sw = SwitchingConfig(
        k_s=0.25,
        k_theta=1.2,
        k_o=0.55,
        k_theta_o=1.3,
        d_avoid=0.11,
        d_clear=0.16,
        hold_band=0.3,
        guard_distance=0.05,
        guard_gain=1.4,
        v_max=0.12,
        omega_max=2.1,
        stop_radius=0.02,
    )
    s = fw.SwitchingC(sw.pack()).config
    assert (s.limits.v_max, s.limits.omega_max, s.limits.stop_radius) == tuple(
        map(_f32, (0.12, 2.1, 0.02))
    )
    assert (s.limits.guard_distance, s.limits.guard_gain) == (_f32(0.05), _f32(1.4))
    # the go-to-goal block: the gains, its own limits left open (thesis 5.1-5.2)
    assert (s.goal_law.k_s, s.goal_law.k_theta) == (_f32(0.25), _f32(1.2))
    assert (s.goal_law.v_max, s.goal_law.omega_max) == (math.inf, math.inf)
    assert (s.k_o, s.k_theta_o, s.d_avoid, s.d_clear, s.hold_band) == tuple(
        map(_f32, (0.55, 1.3, 0.11, 0.16, 0.3))
    )

    bug = Bug2Config(
        k_o=0.45,
        k_theta_o=2.5,
        d_avoid=0.08,
        d_follow=0.14,
        k_d=9.0,
        direction="cw",
        progress=0.02,
        hold_band=0.25,
        mline_tolerance=0.03,
    )
    b = fw.BoundaryC(bug.pack()).config
    assert (b.k_o, b.k_theta_o, b.d_avoid, b.d_follow, b.k_d) == tuple(
        map(_f32, (0.45, 2.5, 0.08, 0.14, 9.0))
    )
    assert (b.progress, b.mline_tolerance, b.hold_band) == tuple(map(_f32, (0.02, 0.03, 0.25)))
    assert b.direction == fw.load().lib.DDC_BOUNDARY_CW


def test_the_python_limiter_of_the_sil_loop_matches_the_c_one(fw, rng):
    from diffdrive.embedded.hil import _PyLimiter

    # worked by hand: cap 0.1, 0.5 per second at dt 0.1 -> steps of 0.05 towards the target
    py = _PyLimiter(0.1, 0.5)
    assert [py.step(1.0, 0.1) for _ in range(3)] == pytest.approx([0.05, 0.1, 0.1])
    assert [py.step(-1.0, 0.1) for _ in range(5)] == pytest.approx([0.05, 0.0, -0.05, -0.1, -0.1])
    # the same as the firmware's limiter on random targets, steps and limits
    for _ in range(20):
        top, rate = float(rng.uniform(0.05, 1.0)), float(rng.uniform(0.1, 5.0))
        py, c = _PyLimiter(top, rate), fw.LimiterC(top, rate)
        for target, dt in zip(rng.uniform(-2.0, 2.0, 50), rng.uniform(0.005, 0.1, 50), strict=True):
            assert close(c.step(float(target), float(dt)), py.step(float(target), float(dt)))


@pytest.mark.parametrize("name", ["switching", "boundary_following"])
def test_behaviours_read_each_reading_field_as_python_does(fw, rng, name):
    # readings from sensors mounted off the centre (x and y offsets differ), some too close:
    # each field of the observation row must reach the C reading of the same name
    from diffdrive.law import command
    from diffdrive.observation import FLAG_TOO_CLOSE, FLAG_VALID, make_observation
    from diffdrive.registry import make_controller

    n = 0
    for _ in range(200):
        py, c = make_controller(name), make_controller(f"firmware.{name}")
        readings = [
            (
                float(rng.uniform(0.04, 0.3)),
                float(rng.uniform(-math.pi, math.pi)),
                float(rng.uniform(-0.06, 0.06)),
                float(rng.uniform(-0.03, 0.03)),
                FLAG_TOO_CLOSE if rng.random() < 0.2 else FLAG_VALID,
            )
            for _ in range(int(rng.integers(1, 4)))
        ]
        obs = make_observation(readings)
        pose = [*(float(v) for v in rng.uniform(-0.5, 0.5, 2)), float(rng.uniform(-3.0, 3.0))]
        goal = [1.0, 1.0]
        v, omega, _ = command(py, 0.0, pose, goal, 0.01, obs)
        cv, comega, _ = command(c, 0.0, pose, goal, 0.01, obs)
        if py.state[-1] != c.state[-1]:
            continue  # a mode boundary that float and double see on different sides
        assert close(cv, v, 1e-4), (readings, pose)
        assert close(comega, omega, 1e-4), (readings, pose)
        n += 1
    assert n > 150

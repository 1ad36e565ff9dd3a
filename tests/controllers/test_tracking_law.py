"""The Kanayama tracking law against its closed-form convergence and its references."""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from diffdrive.controllers.tracking import TrackingConfig, reference_pose
from diffdrive.params import ParameterError
from diffdrive.registry import make_controller
from diffdrive.robot import Robot
from diffdrive.sim import Scenario, SimConfig, simulate

DT = 0.001


def _run(start, duration, **params):
    sim = SimConfig(dt=DT, duration=duration, integrator="arc", stop_at_goal=False)
    ideal = Robot(max_wheel_speed=math.inf)  # the closed forms' unicycle: no speed limit
    ctrl = make_controller("tracking", **params)
    sc = Scenario(ctrl, start=start, goal=(99.0, 99.0), robot=ideal, sim=sim)
    return simulate(sc)


def _errors(traj, params):
    """Tracking errors (e_x, e_y, e_theta) in the robot frame, computed here from the
    reference's closed form (independently of the law's code)."""
    cfg = TrackingConfig(**params)
    p = cfg.pack()
    out = []
    for t, (x, y, th) in zip(traj.time, traj.pose, strict=True):
        xr, yr, thr, _, _ = reference_pose(p, t)
        c, s = math.cos(th), math.sin(th)
        ex = c * (xr - x) + s * (yr - y)
        ey = -s * (xr - x) + c * (yr - y)
        out.append((ex, ey, math.atan2(math.sin(thr - th), math.cos(thr - th))))
    return np.array(out)


def test_line_lateral_error_follows_the_critically_damped_closed_form():
    # straight reference at v_r along y = 0, robot 2 cm to the left: e_y0 = -0.02.
    # Linearised: e_y'' + v_r k_theta e_y' + v_r^2 k_y e_y = 0; with k_theta = 2 sqrt(k_y)
    # the double root is a = v_r sqrt(k_y), so e_y(t) = e_y0 (1 + a t) exp(-a t)
    # (e_y'(0) = v_r sin(e_theta0) = 0).
    v, ky = 0.2, 9.0
    params = {"reference": "line", "speed": v, "k_x": 1.0, "k_y": ky, "k_theta": 6.0}
    traj = _run((0.0, 0.02, 0.0), 6.0, **params)
    e = _errors(traj, params)
    a = v * math.sqrt(ky)
    expected = -0.02 * (1.0 + a * traj.time) * np.exp(-a * traj.time)
    # nonlinear terms are second order in the error: well under 2 % of e_y0 = 0.4 mm
    assert np.max(np.abs(e[:, 1] - expected)) < 4e-4
    # at t = 6 s: (1 + 3.6) exp(-3.6) = 0.126 of the start, on the same side
    assert e[-1, 1] == pytest.approx(-0.02 * 4.6 * math.exp(-3.6), abs=2e-4)


def test_circle_error_follows_the_linearised_dynamics():
    # small initial error on a circle of radius R at speed v: de/dt = A e (module notes)
    v, radius = 0.15, 0.5
    kx, ky, kth = 1.5, 4.0, 3.0
    wr = v / radius
    params = {"reference": "circle", "speed": v, "size": radius, "k_x": kx, "k_y": ky}
    params["k_theta"] = kth
    traj = _run((0.01, -radius - 0.01, 0.05), 8.0, **params)
    e = _errors(traj, params)
    A = np.array([[-kx, wr, 0.0], [-wr, 0.0, v], [0.0, -v * ky, -v * kth]])
    for i in range(0, len(traj.time), 500):
        predicted = expm(A * traj.time[i]) @ e[0]
        # the error is 1-5 cm / 0.05 rad: the linear model is good to a few per cent of it
        assert np.allclose(e[i], predicted, atol=2e-3), (traj.time[i], e[i], predicted)
    # the slowest eigenvalues of A have real part -0.254/s: after 8 s about exp(-2) is left
    assert np.linalg.norm(e[-1]) < 0.2 * np.linalg.norm(e[0])


def test_figure_eight_is_tracked_to_a_millimetre_after_the_transient():
    params = {"reference": "eight", "speed": 0.1, "size": 0.6, "k_x": 2.0, "k_y": 9.0}
    params["k_theta"] = 6.0
    traj = _run((0.0, -0.05, 0.5), 60.0, **params)
    e = _errors(traj, params)
    late = traj.time > 30.0
    assert np.max(np.hypot(e[late, 0], e[late, 1])) < 1e-3


def test_references_agree_with_their_own_derivatives():
    # theta_r, v_r and omega_r against central differences of the position (independent)
    h = 1e-5
    for ref in ("line", "circle", "eight"):
        p = TrackingConfig(reference=ref, speed=0.2, size=0.7, center_x=0.3).pack()
        for t in (0.0, 1.3, 7.9, 20.0):
            x0, y0, *_ = reference_pose(p, t - h)
            x1, y1, *_ = reference_pose(p, t + h)
            _, _, th, v, w = reference_pose(p, t)
            dx, dy = (x1 - x0) / (2 * h), (y1 - y0) / (2 * h)
            assert math.hypot(dx, dy) == pytest.approx(v, rel=1e-6)
            assert math.cos(th) == pytest.approx(dx / v, abs=1e-6)
            assert math.sin(th) == pytest.approx(dy / v, abs=1e-6)
            _, _, th0, *_ = reference_pose(p, t - h)
            _, _, th1, *_ = reference_pose(p, t + h)
            dth = math.atan2(math.sin(th1 - th0), math.cos(th1 - th0)) / (2 * h)
            assert dth == pytest.approx(w, abs=1e-5)
    # the circle's radius and the eight's half-width are the size
    p = TrackingConfig(reference="circle", size=0.7).pack()
    pts = np.array([reference_pose(p, t)[:2] for t in np.linspace(0, 40, 50)])
    assert np.allclose(np.hypot(pts[:, 0], pts[:, 1]), 0.7)


def test_bad_parameters_name_the_field():
    with pytest.raises(ParameterError, match="reference must be one of") as err:
        TrackingConfig(reference="square")
    assert err.value.field == "reference"
    with pytest.raises(ParameterError, match="k_y must be > 0") as err:
        TrackingConfig(k_y=0.0)
    assert err.value.field == "k_y"

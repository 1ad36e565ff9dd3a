"""The simulator's plant against numbers worked out by hand (each test names the mutation it kills).

Every expected value below comes from the equations in the comments, never from the kernel.
The robot used here has round numbers: wheel radius R = 0.02 m, separation L = 0.1 m, and a
motor with k_t = k_b = 0.5, R_a = 1 ohm, B = 0, gear 1 and a 6 V supply, so its DC gain is
k_t / (k_t k_b + R_a B) = 0.5 / 0.25 = 2 rad/s per volt (eq 3.15 at s = 0) and the duty that
holds a wheel at w rad/s is w / 2 / 6 * 255 = 21.25 w counts.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from diffdrive.motors import MotorParams
from diffdrive.registry import make_controller
from diffdrive.robot import Robot
from diffdrive.sim import Faults, Scenario, SimConfig, simulate
from diffdrive.sim.stepper import PlantStepper

R, L = 0.02, 0.1
MOTOR = MotorParams(k_t=0.5, k_b=0.5, resistance=1.0, damping=0.0, supply_voltage=6.0)
COUNTS_PER_RAD_S = 255.0 / (2.0 * 6.0)  # 21.25 duty counts per rad/s of wheel speed


def _twist(w_left: float, w_right: float) -> tuple[float, float]:
    # eq 4.5 inverted: v = R (w_l + w_r) / 2, omega = R (w_r - w_l) / L
    return R * (w_left + w_right) / 2.0, R * (w_right - w_left) / L


def _run(w_left, w_right, *, duration=1.0, dt=0.01, **robot):
    v, omega = _twist(w_left, w_right)
    sc = Scenario(
        make_controller("constant", v=v, omega=omega),
        goal=(100.0, 100.0),
        robot=Robot(wheel_radius=R, wheel_separation=L, motor=MOTOR, **robot),
        sim=SimConfig(dt=dt, duration=duration),
    )
    return simulate(sc)


def test_recorded_wheel_columns_are_left_then_right():
    # kills: wheel_left / wheel_right (or pwm_left / pwm_right) swapped in record_row or in
    # REC_COLUMNS. A kinematic robot's wheels follow their references at once, so after the
    # first step the recorded speeds are exactly the eq 4.5 wheel speeds 3 and 5 rad/s.
    tr = _run(3.0, 5.0)
    np.testing.assert_allclose(tr.wheel_speed[1:, 0], 3.0, rtol=1e-12)
    np.testing.assert_allclose(tr.wheel_speed[1:, 1], 5.0, rtol=1e-12)
    cols = dict(zip(tr.columns, tr.to_array().T, strict=True))
    np.testing.assert_allclose(cols["wheel_left"][1:], 3.0, rtol=1e-12)
    np.testing.assert_allclose(cols["wheel_right"][1:], 5.0, rtol=1e-12)
    # duties 21.25 * 3 = 63.75 -> 64 and 21.25 * 5 = 106.25 -> 106
    assert np.all(cols["pwm_left"] == 64.0)
    assert np.all(cols["pwm_right"] == 106.0)
    # the robot turns left (omega = R (5 - 3) / L = 0.4 rad/s): heading 0.4 t
    assert tr.final_pose[2] == pytest.approx(0.4 * tr.time[-1], rel=1e-9)


@pytest.mark.parametrize(
    ("duty_left", "duty_right", "want_left", "want_right"),
    [
        (100.7, 60.3, 101.0, 60.0),  # nearest integer: floor would give 100, ceil 61
        (-100.7, -60.3, -101.0, -60.0),  # truncation towards zero would give -100
        (300.0, -300.0, 255.0, -255.0),  # an 8-bit duty saturates at +-255
    ],
)
def test_recorded_duty_is_the_rounded_voltage(duty_left, duty_right, want_left, want_right):
    # kills: PWM duty floored (or truncated, or ceiled) instead of rounded in _pwm, and a
    # missing clamp. The kinematic model records the duty its motors would need:
    # volts = w / DC gain, duty = round(volts / supply * 255) = round(21.25 w).
    tr = _run(duty_left / COUNTS_PER_RAD_S, duty_right / COUNTS_PER_RAD_S, duration=0.05)
    assert np.all(tr.pwm[:, 0] == want_left)
    assert np.all(tr.pwm[:, 1] == want_right)


def test_single_channel_odometry_takes_the_reference_sign_at_zero_duty():
    # kills: the zero-duty sign rule of sample_odometry removed. Wheel references of
    # +-0.4 / 21.25 rad/s need a duty of +-0.4 counts, which rounds to 0; a kinematic robot
    # still turns its wheels, and its single-channel encoders count unsigned edges. The
    # odometry must then take each wheel's direction from its reference.
    w = 0.4 / COUNTS_PER_RAD_S
    tpr = 2000
    metres_per_tick = 2.0 * math.pi * R / tpr  # 6.3e-5 m
    duration = 50.0
    # straight backwards: x = -R w T = -0.0188 m exactly (straight-line Euler steps)
    tr = _run(-w, -w, duration=duration, ticks_per_rev=tpr, encoder="single")
    assert np.all(tr.pwm == 0.0)
    x_true = -R * w * tr.time[-1]
    assert tr.final_pose[0] == pytest.approx(x_true, rel=1e-9)
    # odometry lags the truth by less than one tick per wheel
    assert tr.pose_odom[-1, 0] == pytest.approx(x_true, abs=metres_per_tick)
    # turning on the spot, left wheel backwards: theta = R (w + w) / L * T
    tr = _run(-w, w, duration=duration, ticks_per_rev=tpr, encoder="single")
    assert np.all(tr.pwm[1:, 0] == 0.0)
    theta_true = 2.0 * R * w / L * tr.time[-1]
    assert tr.final_pose[2] == pytest.approx(theta_true, rel=1e-9)
    assert tr.pose_odom[-1, 2] == pytest.approx(theta_true, abs=2.0 * metres_per_tick / L)
    assert tr.pose_odom[-1, 0] == pytest.approx(0.0, abs=metres_per_tick)


def _edges(stepper: PlantStepper, duty: float, steps: int) -> np.ndarray:
    return np.array([stepper.step(duty, duty) for _ in range(steps)], dtype=float)


@pytest.mark.parametrize("duty", [255.0, -200.0])
def test_missed_ticks_are_independent_bernoulli_losses(duty):
    # kills: correlated missed-tick draws (the same random number reused for several edges of
    # one step), a wrong miss probability, and misses that lose the count's sign. With
    # 50 000 ticks per revolution a wheel at full speed passes about 100 edges per 1 ms step.
    # The plant's motion does not depend on its encoders, so a fault-free twin run gives each
    # step's true edge count n_k; with miss probability q each edge is kept independently,
    # so the kept count m_k is Binomial(n_k, 1 - q): z_k = (m_k - (1 - q) n_k) /
    # sqrt(q (1 - q) n_k) has mean 0 and variance 1, independently from step to step and
    # from wheel to wheel.
    q, steps = 0.3, 1500
    robot = Robot(
        wheel_radius=R,
        wheel_separation=L,
        motor=MOTOR,
        model="dynamic",
        encoder="quadrature",
        ticks_per_rev=50_000,
    )
    n = _edges(PlantStepper(robot, seed=4), duty, steps)
    m = _edges(PlantStepper(robot, faults=Faults(missed_tick_prob=q), seed=4), duty, steps)
    many = np.abs(n[:, 0]) >= 20  # well past the first few edges of a step
    assert many.sum() > 1000
    n, m = n[many], m[many]
    assert np.all(np.sign(m) == np.sign(n))  # a lost edge never flips the direction
    assert np.all(np.abs(m) <= np.abs(n))
    kept = m.sum() / n.sum()
    assert kept == pytest.approx(1.0 - q, abs=4.0 * math.sqrt(q * (1.0 - q) / np.abs(n).sum()))
    z = (np.abs(m) - (1.0 - q) * np.abs(n)) / np.sqrt(q * (1.0 - q) * np.abs(n))
    count = z.shape[0]
    # mean of z^2 over N steps: 1 +- sqrt(2 / N) (chi-squared); correlated draws give ~25
    assert np.mean(z**2) == pytest.approx(1.0, abs=5.0 * math.sqrt(2.0 / count))
    # correlation coefficients of independent series: 0 +- 1 / sqrt(N)
    bound = 5.0 / math.sqrt(count)
    assert abs(np.corrcoef(z[:, 0], z[:, 1])[0, 1]) < bound
    assert abs(np.corrcoef(z[1:, 0], z[:-1, 0])[0, 1]) < bound
    assert abs(np.corrcoef(z[1:, 1], z[:-1, 1])[0, 1]) < bound


@pytest.mark.parametrize("every", [2, 3])
def test_command_is_held_between_control_samples(every):
    # kills: a controller that runs at every plant step when control_period = every * dt.
    # Zero-order hold: the command computed at a sample drives the kinematic robot for
    # `every` plant steps, so between two samples (the recorded rows) the heading advances by
    # exactly every * dt * omega of the first (each Euler step adds dt * omega); a command
    # recomputed in between would add the cartesian law's next, different omega
    dt = 0.01
    sc = Scenario(
        make_controller("cartesian"),
        goal=(1.0, 0.5),
        robot=Robot(max_wheel_speed=math.inf),  # the commanded turn rate, never clipped
        sim=SimConfig(dt=dt, duration=0.6, control_period=every * dt),
    )
    tr = simulate(sc)
    t, theta, omega = tr.time[:-1], tr.pose[:-1, 2], tr.command[:-1, 1]
    np.testing.assert_allclose(np.diff(t), every * dt, rtol=1e-9)
    assert np.all(np.abs(np.diff(omega)) > 1e-4)  # the law's omega changes at every sample
    np.testing.assert_allclose(np.diff(theta), every * dt * omega[:-1], rtol=1e-9, atol=1e-15)

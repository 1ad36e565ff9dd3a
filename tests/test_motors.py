import math

import numpy as np
import pytest
from scipy.signal import lsim

from diffdrive.motors import (
    MotorParams,
    motor_discrete,
    motor_state_space,
    motor_transfer_function,
    pwm_to_voltage,
)


def test_dc_gain_matches_eq_3_15():
    # eq 3.15 at s = 0: k / (k^2 + Ra B) = 0.01 / (1e-4 + 0.01) = 0.990099 rad/s per volt
    p = MotorParams()
    assert p.dc_gain == pytest.approx(0.01 / 0.0101)
    tf = motor_transfer_function(p)
    assert float(np.real(tf.dcgain())) == pytest.approx(0.01 / 0.0101)


def test_poles_are_the_roots_of_eq_3_15():
    # La J s^2 + (La B + Ra J) s + (Ra B + k^2) = 1e-5 s^2 + 0.01001 s + 0.0101
    a, b, c = 1e-5, 1e-5 + 0.01, 0.0101
    disc = math.sqrt(b * b - 4 * a * c)
    expected = sorted([(-b - disc) / (2 * a), (-b + disc) / (2 * a)])
    a_mat, _ = motor_state_space()
    assert sorted(np.linalg.eigvals(a_mat).real) == pytest.approx(expected, rel=1e-9)
    # a slow mechanical pole near -1.009 rad/s and a fast electrical one near -1000 rad/s
    assert expected[1] == pytest.approx(-1.0091, abs=1e-3)
    assert expected[0] == pytest.approx(-1000.0, rel=2e-3)


def test_gear_and_load_reflect_onto_the_shaft():
    p = MotorParams(gear_ratio=0.5, load_inertia=0.2, load_damping=0.04)
    assert p.shaft_inertia == pytest.approx(0.1 + 0.25 * 0.2)
    assert p.shaft_damping == pytest.approx(0.1 + 0.25 * 0.04)
    assert p.dc_gain == pytest.approx(0.5 * 0.01 / (1e-4 + 0.1 * 0.11))


def test_exact_discretisation_matches_continuous_simulation():
    # An independent check: scipy's lsim of the continuous model with a step input.
    p = MotorParams()
    a, b = motor_state_space(p)
    dt, n = 1e-3, 3000
    ad, bd = motor_discrete(p, dt)
    x = np.zeros(2)
    xs = []
    for _ in range(n):
        x = ad @ x + bd * 5.0
        xs.append(x[0])
    t = np.arange(n + 1) * dt
    _, y, _ = lsim(
        (a, b[:, None], np.array([[1.0, 0.0]]), np.zeros((1, 1))), np.full(n + 1, 5.0), t
    )
    assert np.allclose(xs, y[1:], rtol=1e-6, atol=1e-9)
    # after 3 s (3 mechanical time constants) the speed is 1 - e^-3 of 5 V x DC gain
    assert xs[-1] == pytest.approx(5.0 * p.dc_gain * (1 - math.exp(-1.0091 * 3.0)), rel=2e-3)


def test_pwm_to_voltage():
    assert pwm_to_voltage([0, 255, -255, 127.5, 400], 6.0) == pytest.approx(
        [0, 6.0, -6.0, 3.0, 6.0]
    )


@pytest.mark.parametrize("field", ["k_t", "inductance", "inertia", "supply_voltage", "gear_ratio"])
def test_nonpositive_parameters_are_rejected(field):
    with pytest.raises(ValueError, match=field):
        MotorParams(**{field: 0.0})


def test_non_finite_parameter_is_rejected():
    with pytest.raises(ValueError, match="damping"):
        MotorParams(damping=float("inf"))

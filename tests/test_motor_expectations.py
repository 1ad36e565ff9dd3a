"""The motor's defaults, transfer function and checks against Table 3.1 and hand algebra.

Written for the survivors of a mutation run over motors.py (docs/mutation.md).
"""

import numpy as np
import pytest

from diffdrive.motors import MotorParams, motor_discrete, motor_transfer_function


def test_defaults_are_table_3_1_and_a_6_volt_supply():
    # Table 3.1: k = 0.01 (torque and back-EMF), L_a = 0.1 mH, R_a = 0.1 ohm, J = B = 0.1;
    # constants referred to the wheel (gear 1), no load; Chapter 2's 6 V battery
    p = MotorParams()
    assert (p.k_t, p.k_b, p.inductance, p.resistance) == (0.01, 0.01, 1e-4, 0.1)
    assert (p.inertia, p.damping, p.gear_ratio) == (0.1, 0.1, 1.0)
    assert (p.load_inertia, p.load_damping, p.supply_voltage) == (0.0, 0.0, 6.0)


def test_transfer_function_coefficients_by_hand():
    # eq 3.15 at the wheel: gear k_t / (L_a J' s^2 + (L_a B' + R_a J') s + R_a B' + k_t k_b)
    # with J' = J + gear^2 J_load, B' = B + gear^2 B_load. Here gear = 0.5, J = 0.2,
    # J_load = 0.4, B = 0.3, B_load = 0.8: J' = 0.3, B' = 0.5
    p = MotorParams(
        k_t=0.02,
        k_b=0.03,
        inductance=0.002,
        resistance=0.7,
        inertia=0.2,
        damping=0.3,
        gear_ratio=0.5,
        load_inertia=0.4,
        load_damping=0.8,
    )
    tf = motor_transfer_function(p)
    num, den = np.ravel(tf.num[0][0]), np.ravel(tf.den[0][0])
    np.testing.assert_allclose(num / den[0], [0.5 * 0.02 / (0.002 * 0.3)], rtol=1e-12)
    want = [1.0, (0.002 * 0.5 + 0.7 * 0.3) / (0.002 * 0.3), (0.7 * 0.5 + 0.02 * 0.03) / 0.0006]
    np.testing.assert_allclose(den / den[0], want, rtol=1e-12)
    # the shaft's: no gear in the numerator
    shaft = motor_transfer_function(p, at_wheel=False)
    assert np.ravel(shaft.num[0][0])[0] / np.ravel(shaft.den[0][0])[0] == pytest.approx(
        0.02 / 0.0006, rel=1e-12
    )
    # and the DC gain agrees with it: 0.5 * 0.02 / (0.7 * 0.5 + 0.02 * 0.03)
    assert p.dc_gain == pytest.approx(0.5 * 0.02 / 0.3506, rel=1e-12)


@pytest.mark.parametrize("dt", [0.0, -0.001, float("nan"), float("inf")])
def test_discretisation_needs_a_positive_step(dt):
    with pytest.raises(ValueError, match="positive"):
        motor_discrete(MotorParams(), dt)


def test_messages_name_the_bound():
    with pytest.raises(ValueError, match=r"motor\.damping must be >= 0"):
        MotorParams(damping=-1.0)
    with pytest.raises(ValueError, match=r"motor\.k_t must be > 0"):
        MotorParams(k_t=0.0)

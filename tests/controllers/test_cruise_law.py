import math

import numpy as np
import pytest

from diffdrive.controllers import ParameterError, make_controller
from diffdrive.law import command

DT = 0.01


def test_speed_and_proportional_heading_loop():
    c = make_controller("cruise", speed=0.1, heading=1.0, k_theta=2.0)
    # eq 4.10: omega = g (heading - theta)
    assert command(c, 0.0, [0, 0, 0.25], [0, 0], DT)[:2] == pytest.approx((0.1, 2.0 * 0.75))


def test_heading_error_takes_the_short_way():
    # heading 3 rad, robot at -3 rad: the error is 6 - 2 pi = -0.283 rad, not +6 rad
    c = make_controller("cruise", speed=0.1, heading=3.0, k_theta=1.0)
    _, om = command(c, 0.0, [0, 0, -3.0], [0, 0], DT)[:2]
    assert om == pytest.approx(6.0 - 2 * math.pi)


@pytest.mark.parametrize("g", [0.5, 1.0, 2.0])
def test_heading_error_decays_geometrically_on_the_kinematic_model(closed_loop, g):
    # theta_{k+1} = theta_k + g (ref - theta_k) dt, so e_k = e_0 (1 - g dt)^k: after 5 s with
    # g = 1 that is 0.99^500 = 0.66 % of the start
    c = make_controller("cruise", speed=0.2, heading=1.2, k_theta=g)
    out = closed_loop(c, (0.0, 0.0, -0.3), (9.0, 9.0), DT, 500)
    np.testing.assert_allclose(1.2 - out[:, 2], 1.5 * (1 - g * DT) ** np.arange(501), rtol=1e-9)
    assert np.all(out[:-1, 3] == 0.2)


def test_stop_radius_and_limits():
    c = make_controller(
        "cruise", speed=0.3, heading=math.pi, stop_radius=0.05, v_max=0.2, omega_max=0.5
    )
    assert command(c, 0.0, [0, 0, 0], [0.04, 0.0], DT)[:2] == (0.0, 0.0)
    assert command(c, 0.0, [0, 0, 0], [1.0, 0.0], DT)[:2] == pytest.approx((0.2, 0.5))
    # zero stop radius: cruises even on the goal
    assert command(make_controller("cruise"), 0.0, [0, 0, 0], [0.0, 0.0], DT)[:2] == pytest.approx(
        (0.1, 0.0)
    )


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"speed": math.inf}, "speed"),
        ({"heading": "north"}, "heading"),
        ({"k_theta": 0}, "k_theta"),
    ],
)
def test_bad_parameters(params, match):
    with pytest.raises(ParameterError, match=match):
        make_controller("cruise", **params)

"""Step metrics checked against closed forms, independently of python-control's step code."""

import math

import control
import numpy as np
import pytest

from diffdrive.analysis.metrics import step_metrics, verdict


def _second_order_step(t, zeta, wn):
    # Underdamped wn^2/(s^2 + 2 zeta wn s + wn^2):
    # y(t) = 1 - exp(-zeta wn t) (cos(wd t) + zeta/sqrt(1-zeta^2) sin(wd t)), wd = wn sqrt(1-zeta^2)
    wd = wn * math.sqrt(1.0 - zeta**2)
    return 1.0 - np.exp(-zeta * wn * t) * (
        np.cos(wd * t) + zeta / math.sqrt(1.0 - zeta**2) * np.sin(wd * t)
    )


@pytest.mark.parametrize(("zeta", "wn"), [(0.2, 1.0), (0.3, 2.0), (0.5, 5.0), (0.7, 0.8)])
def test_second_order_overshoot_matches_textbook(zeta, wn):
    sys = control.tf([wn**2], [1.0, 2.0 * zeta * wn, wn**2])
    m = step_metrics(sys)
    # Peak overshoot of the standard second-order system: exp(-zeta pi / sqrt(1 - zeta^2)),
    # reached at t_p = pi / wd.
    expected = 100.0 * math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta**2))
    assert m["overshoot_pct"] == pytest.approx(expected, rel=1e-4)
    assert m["peak_time_s"] == pytest.approx(math.pi / (wn * math.sqrt(1 - zeta**2)), rel=1e-3)
    assert m["final_value"] == pytest.approx(1.0)


@pytest.mark.parametrize(("zeta", "wn"), [(0.2, 1.0), (0.3, 2.0), (0.5, 5.0), (0.7, 0.8)])
def test_second_order_settling_matches_closed_form_response(zeta, wn):
    sys = control.tf([wn**2], [1.0, 2.0 * zeta * wn, wn**2])
    m = step_metrics(sys)
    # Settling time from the analytic response on an independent, finer grid: the last
    # instant at which |y - 1| exceeds 2 %.
    horizon = 20.0 / (zeta * wn)
    t = np.linspace(0.0, horizon, 2_000_001)
    outside = np.abs(_second_order_step(t, zeta, wn) - 1.0) > 0.02
    expected = t[np.nonzero(outside)[0][-1]]
    assert m["settling_time_s"] == pytest.approx(expected, rel=2e-3)
    # Sanity: the textbook estimate 4/(zeta wn) is within 35 % of the exact value here.
    assert abs(m["settling_time_s"] - 4.0 / (zeta * wn)) < 0.35 * 4.0 / (zeta * wn)


@pytest.mark.parametrize("tau", [0.05, 1.0, 3.0])
def test_first_order_settling_and_no_overshoot(tau):
    # y = 1 - exp(-t/tau) enters the 2 % band at t = tau ln(50), never overshoots.
    m = step_metrics(control.tf([1.0], [tau, 1.0]))
    assert m["settling_time_s"] == pytest.approx(tau * math.log(50.0), rel=1e-3)
    assert m["overshoot_pct"] == 0.0


def test_unstable_system_gives_nan():
    m = step_metrics(control.tf([1.0], [1.0, -1.0]))
    assert math.isnan(m["settling_time_s"])
    assert math.isnan(m["overshoot_pct"])


def test_verdict_thresholds():
    assert verdict(1.09, 1.0, 0.01) == "agrees"
    assert verdict(1.11, 1.0, 0.01).startswith("differs")
    assert verdict(0.4, 0.0, 0.5) == "agrees"
    assert verdict(0.6, 0.0, 0.5).startswith("differs")
    assert verdict(math.nan, 1.0, 0.1).startswith("differs")

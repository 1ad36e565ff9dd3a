"""The Python speed and acceleration limiter (the sketch's, in software) against a hand ramp."""

from __future__ import annotations

import math

import pytest

from diffdrive.embedded.hil import _PyLimiter


def test_limiter_ramps_at_its_rate_up_to_its_value():
    # kills: the Python limiter without its rate limit (or without its value limit).
    # max_rate 0.5 per second at 0.1 s steps moves the output by at most 0.05 a step; the
    # target 1.0 is first clipped to max_value 0.3: 0.05, 0.10, ..., 0.30, then it stays
    lim = _PyLimiter(0.3, 0.5)
    out = [lim.step(1.0, 0.1) for _ in range(8)]
    assert out == pytest.approx([0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.30, 0.30], abs=1e-12)
    # a reversed target: down at the same rate, through zero, to -0.3
    down = [lim.step(-5.0, 0.2) for _ in range(7)]  # 0.1 per 0.2 s step
    assert down == pytest.approx([0.2, 0.1, 0.0, -0.1, -0.2, -0.3, -0.3], abs=1e-12)
    # reset restarts from rest
    lim.reset()
    assert lim.step(0.02, 0.1) == pytest.approx(0.02)  # within one step's reach: exact


def test_unlimited_limiter_passes_the_target():
    lim = _PyLimiter(math.inf, math.inf)
    assert lim.step(3.5, 0.01) == 3.5
    assert lim.step(-7.0, 0.01) == -7.0

import math

import numpy as np
import pytest

from diffdrive.encoders import angle_to_ticks, tick_delta


def test_one_revolution_is_ticks_per_rev():
    assert int(tick_delta(0.0, 2 * math.pi, 20, "quadrature")) == 20
    assert int(tick_delta(0.0, -2 * math.pi, 20, "quadrature")) == -20
    assert int(tick_delta(0.0, -2 * math.pi, 20, "single")) == 20  # no sign on one channel


def test_fractions_carry_over_no_tick_lost_or_invented():
    # a long random walk of the wheel angle in tiny steps: the per-step ticks add up to the
    # ticks between the first and last angle exactly, in both modes
    rng = np.random.default_rng(7)
    steps = rng.normal(0.004, 0.01, size=200_000)
    angles = np.concatenate([[0.0], np.cumsum(steps)])
    per_step = tick_delta(angles[:-1], angles[1:], 20, "quadrature")
    total = math.floor(angle_to_ticks(angles[-1], 20)) - math.floor(angle_to_ticks(0.0, 20))
    assert int(per_step.sum()) == total
    assert set(np.unique(per_step)) <= {-1, 0, 1}
    single = tick_delta(angles[:-1], angles[1:], 20, "single")
    assert int(single.sum()) == int(np.abs(per_step).sum())


def test_forward_only_single_equals_quadrature():
    angles = np.linspace(0, 30.0, 5000)
    a = tick_delta(angles[:-1], angles[1:], 20, "single")
    b = tick_delta(angles[:-1], angles[1:], 20, "quadrature")
    assert np.array_equal(a, b)
    assert int(a.sum()) == math.floor(30.0 * 20 / (2 * math.pi))


@pytest.mark.parametrize(
    ("tpr", "mode", "match"), [(0, "single", "ticks_per_rev"), (20, "gray", "mode")]
)
def test_bad_input(tpr, mode, match):
    with pytest.raises(ValueError, match=match):
        tick_delta(0.0, 1.0, tpr, mode)


def test_the_simulators_encoder_step_matches_the_floor_rule():
    # carry_ticks is what the compiled loop calls: over a random walk its emitted ticks equal
    # floor(final position) - floor(start) exactly, and the fraction stays in [0, 1)
    from diffdrive.encoders import carry_ticks

    rng = np.random.default_rng(11)
    frac, total, pos = 0.25, 0, 0.25
    for d in rng.normal(0.02, 0.7, size=20_000):
        frac, n = carry_ticks(frac, float(d))
        total += n
        pos += float(d)
        assert 0.0 <= frac < 1.0
    assert total == math.floor(pos) - math.floor(0.25)
    assert frac == pytest.approx(pos - math.floor(pos), abs=1e-9)

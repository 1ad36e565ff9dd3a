"""Beacon maps and sensors: geometry, field of view, range limit, noise, dropouts, seeding."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import chi2

from diffdrive.estimation import BeaconMap, BeaconSensor
from diffdrive.estimation.beacons import Z_FIELDS, measure_beacons
from diffdrive.params import ParameterError


def _measure(beacons: BeaconMap, sensor: BeaconSensor, pose, key: int = 1, k: int = 0):
    z = np.zeros(Z_FIELDS * len(beacons))
    n = measure_beacons(
        beacons.array.ravel(), len(beacons), sensor.pack(), *pose, np.uint64(key), k, z
    )
    return n, z.reshape(-1, Z_FIELDS)


def test_geometry_without_noise_worth_mentioning() -> None:
    # robot at (1, 1) facing +y; beacon (4, 5): range 5 (3-4-5), world bearing atan2(4, 3),
    # relative bearing atan2(4, 3) - pi/2 = -0.6435 rad; beacon (1, 0) behind: bearing pi
    bm = BeaconMap(((4.0, 5.0), (1.0, 0.0)))
    s = BeaconSensor(range_std=1e-12, bearing_std=1e-12)
    n, z = _measure(bm, s, (1.0, 1.0, math.pi / 2))
    assert n == 2
    assert z[0, 1] == pytest.approx(5.0, abs=1e-9)
    assert z[0, 2] == pytest.approx(math.atan2(4, 3) - math.pi / 2, abs=1e-9)
    assert abs(z[1, 2]) == pytest.approx(math.pi, abs=1e-9)
    np.testing.assert_array_equal(z[:, 0], [0, 1])


def test_field_of_view_and_max_range() -> None:
    # 90 degree field of view facing +x: beacons at bearings 0, +40 and +50 degrees, 1 m;
    # one straight ahead at 3 m beyond a 2 m range
    pts = [(math.cos(math.radians(a)), math.sin(math.radians(a))) for a in (0, 40, 50)]
    bm = BeaconMap((*pts, (3.0, 0.0)))
    s = BeaconSensor(fov=math.pi / 2, max_range=2.0)
    n, z = _measure(bm, s, (0.0, 0.0, 0.0))
    np.testing.assert_array_equal(z[:, 3], [1, 1, 0, 0])
    assert n == 2
    assert np.isnan(z[2, 1])
    assert np.isnan(z[3, 2])


def test_kinds_fill_only_what_they_measure_and_unknown_ids() -> None:
    bm = BeaconMap(((1.0, 0.0),))
    _, z = _measure(bm, BeaconSensor("range", known_ids=False), (0.0, 0.0, 0.0))
    assert z[0, 0] == -1
    assert math.isfinite(z[0, 1])
    assert math.isnan(z[0, 2])
    _, z = _measure(bm, BeaconSensor("bearing"), (0.0, 0.0, 0.0))
    assert math.isnan(z[0, 1])
    assert math.isfinite(z[0, 2])


def test_noise_statistics_and_dropout_rate() -> None:
    # 4000 samples (steps k) of one beacon 2 m ahead: range noise std 0.05, bearing 0.02,
    # dropout 0.25. Sample variance (n - 1) s^2 / sigma^2 ~ chi2(n - 1): 99.9 % bounds.
    # Kept count ~ Binomial(4000, 0.75): mean 3000, std 27.4, bounds +-4 std.
    bm = BeaconMap(((2.0, 0.0),))
    s = BeaconSensor(range_std=0.05, bearing_std=0.02, dropout=0.25)
    rows = np.array([_measure(bm, s, (0.0, 0.0, 0.0), key=9, k=k)[1][0] for k in range(4000)])
    kept = rows[rows[:, 3] == 1]
    assert abs(len(kept) - 3000) < 4 * math.sqrt(4000 * 0.75 * 0.25)
    n = len(kept)
    lo, hi = chi2.ppf([0.0005, 0.9995], n - 1) / (n - 1)
    for col, sigma, mean in ((1, 0.05, 2.0), (2, 0.02, 0.0)):
        e = kept[:, col]
        assert lo < e.var(ddof=1) / sigma**2 < hi
        assert abs(e.mean() - mean) < 4 * sigma / math.sqrt(n)
    # range and bearing noise come from one Box-Muller pair: they must be uncorrelated
    assert abs(np.corrcoef(kept[:, 1], kept[:, 2])[0, 1]) < 4 / math.sqrt(n)


def test_same_key_and_step_same_reading_otherwise_not() -> None:
    bm = BeaconMap(((2.0, 1.0), (0.0, 3.0)))
    s = BeaconSensor()
    a = _measure(bm, s, (0.1, 0.2, 0.3), key=5, k=100)[1]
    b = _measure(bm, s, (0.1, 0.2, 0.3), key=5, k=100)[1]
    c = _measure(bm, s, (0.1, 0.2, 0.3), key=5, k=101)[1]
    d = _measure(bm, s, (0.1, 0.2, 0.3), key=6, k=100)[1]
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a[:, 1], c[:, 1])
    assert not np.array_equal(a[:, 1], d[:, 1])


def test_map_from_a_scenario_list_and_bad_input() -> None:
    bm = BeaconMap.from_spec([[0, 0], {"id": 7, "position": [1, 2]}, {"id": 9, "x": 3, "y": 4}])
    assert bm.ids == (0, 7, 9)
    assert bm.positions[2] == (3.0, 4.0)
    with pytest.raises(ParameterError, match="did you mean 'position'"):
        BeaconMap.from_spec([{"id": 1, "positon": [0, 0]}])
    with pytest.raises(ParameterError, match="distinct"):
        BeaconMap(((0, 0), (1, 1)), ids=(3, 3))
    with pytest.raises(ParameterError, match="finite"):
        BeaconMap(((0, math.nan),))
    with pytest.raises(ParameterError, match="non-empty"):
        BeaconMap.from_spec([])
    with pytest.raises(ParameterError, match="kind"):
        BeaconSensor("rangebearing")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="dropout"):
        BeaconSensor(dropout=1.0)
    with pytest.raises(ParameterError, match="range_std"):
        BeaconSensor("range", range_std=0.0)
    with pytest.raises(ParameterError, match="did you mean 'max_range'"):
        BeaconSensor.from_mapping({"max_rang": 2.0})

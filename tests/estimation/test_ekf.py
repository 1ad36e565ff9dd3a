"""The compiled EKF against filterpy's ExtendedKalmanFilter fed the same ticks and readings.

The reference model is written here from the equations in ``filters.py``'s docstring:
wheel arcs ``s = n m (1 - slip)``, the mean moved along the exact arc, the covariance
propagated with the mid-point Jacobians ``F`` (pose) and ``G`` (wheel arcs) and the wheel
variance ``(tick_std m)^2 + (wheel_std s)^2``; filterpy then does the Kalman update (Joseph
form) one beacon at a time with the range/bearing model and a wrapped bearing residual.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from filterpy.kalman import ExtendedKalmanFilter

from diffdrive.estimation import EKF, BeaconMap, BeaconSensor, pack_estimator, run_estimated
from diffdrive.estimation import filters as F
from diffdrive.params import ParameterError
from diffdrive.registry import make_controller
from diffdrive.robot import Robot
from diffdrive.sim.config import SimConfig
from diffdrive.sim.scenario import Scenario

BEACONS = ((0.0, 0.0), (2.0, 0.0), (2.0, 1.5), (0.0, 1.5))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class _Reference(ExtendedKalmanFilter):
    def __init__(self, x0, std, mpt, sep, tick_var, slip, wheel_std):
        super().__init__(dim_x=3, dim_z=2)
        self.x = np.array(x0, dtype=float).reshape(3, 1)
        self.P = np.diag(np.square(std))
        self.mpt, self.sep, self.tick_var = mpt, sep, tick_var
        self.slip, self.wheel_std = slip, wheel_std

    def predict_ticks(self, nl: float, nr: float) -> None:
        if nl == 0 and nr == 0:
            return
        sl, sr = nl * self.mpt * (1 - self.slip), nr * self.mpt * (1 - self.slip)
        ds, dth = (sl + sr) / 2, (sr - sl) / self.sep
        th = float(self.x[2, 0])
        m = th + dth / 2
        if abs(dth) > 1e-12:  # exact arc: chord 2 ds/dth sin(dth/2) along the mid heading
            chord = 2 * ds / dth * math.sin(dth / 2)
        else:
            chord = ds
        self.x = self.x + np.array([[chord * math.cos(m)], [chord * math.sin(m)], [dth]])
        self.F = np.array([[1, 0, -ds * math.sin(m)], [0, 1, ds * math.cos(m)], [0, 0, 1]])
        g = np.array(
            [
                [
                    math.cos(m) / 2 + ds * math.sin(m) / (2 * self.sep),
                    math.cos(m) / 2 - ds * math.sin(m) / (2 * self.sep),
                ],
                [
                    math.sin(m) / 2 - ds * math.cos(m) / (2 * self.sep),
                    math.sin(m) / 2 + ds * math.cos(m) / (2 * self.sep),
                ],
                [-1 / self.sep, 1 / self.sep],
            ]
        )
        q = np.diag([self.tick_var * self.mpt**2 + (self.wheel_std * s) ** 2 for s in (sl, sr)])
        self.P = self.F @ self.P @ self.F.T + g @ q @ g.T


def _h(kind: str, b: tuple[float, float]):
    def hx(x):
        dx, dy = b[0] - x[0, 0], b[1] - x[1, 0]
        r, phi = math.hypot(dx, dy), _wrap(math.atan2(dy, dx) - x[2, 0])
        return (
            np.array([[r], [phi]])
            if kind == "range_bearing"
            else np.array([[r if kind == "range" else phi]])
        )

    def jac(x):
        dx, dy = b[0] - x[0, 0], b[1] - x[1, 0]
        q = dx * dx + dy * dy
        rows = {
            "range": [-dx / math.sqrt(q), -dy / math.sqrt(q), 0.0],
            "bearing": [dy / q, -dx / q, -1.0],
        }
        if kind == "range_bearing":
            return np.array([rows["range"], rows["bearing"]])
        return np.array([rows[kind]])

    return hx, jac


def _residual(kind: str):
    def res(a, b):
        y = a - b
        if kind == "range_bearing":
            y[1, 0] = _wrap(y[1, 0])
        elif kind == "bearing":
            y[0, 0] = _wrap(y[0, 0])
        return y

    return res


@pytest.mark.parametrize("kind", ["range_bearing", "range", "bearing"])
def test_matches_filterpy_step_by_step(kind: str) -> None:
    sensor = BeaconSensor(kind, range_std=0.03, bearing_std=0.04, dropout=0.3)
    est = EKF(initial_std=(0.05, 0.05, 0.1), tick_std=0.4, slip=0.03, wheel_std=0.02)
    robot = Robot(ticks_per_rev=360, encoder="quadrature")
    start = (0.5, 0.4, 0.3)
    p = pack_estimator(est, BeaconMap(BEACONS), sensor, robot, start)
    x = np.zeros(F.state_size(F.EST_EKF))
    key = np.uint64(12345)
    F.estimator_init(x, p, key)
    ref = _Reference(start, est.initial_std, p[F.E_MPT], robot.wheel_separation, 0.16, 0.03, 0.02)
    rng = np.random.default_rng(7)
    truth = np.array(start)
    n_updates = 0
    for k in range(200):
        nl, nr = (float(v) for v in rng.integers(-3, 12, size=2))
        truth = truth + np.array([0.004 * math.cos(truth[2]), 0.004 * math.sin(truth[2]), 0.01])
        F.estimator_step(x, p, nl, nr, truth[0], truth[1], truth[2], key, 10 * k)
        ref.predict_ticks(nl, nr)
        z = x[F.X_Z : F.X_Z + 16].reshape(4, 4)
        nis = 0.0
        for j in range(4):
            if z[j, 3] == 0.0:
                continue
            assert z[j, 0] == j
            zz = {"range_bearing": [z[j, 1], z[j, 2]], "range": [z[j, 1]], "bearing": [z[j, 2]]}[
                kind
            ]
            rr = {"range_bearing": [0.03**2, 0.04**2], "range": [0.03**2], "bearing": [0.04**2]}[
                kind
            ]
            hx, jac = _h(kind, BEACONS[j])
            ref.update(
                np.array(zz).reshape(-1, 1), jac, hx, R=np.diag(rr), residual=_residual(kind)
            )
            nis += (ref.y.T @ np.linalg.inv(ref.S) @ ref.y).item()
            n_updates += 1
        np.testing.assert_allclose(x[F.X_MEAN : F.X_MEAN + 3], ref.x.ravel(), rtol=0, atol=1e-9)
        np.testing.assert_allclose(
            x[F.X_COV : F.X_COV + 9].reshape(3, 3), ref.P, rtol=1e-7, atol=1e-13
        )
        assert x[F.X_NIS] == pytest.approx(nis, rel=1e-7, abs=1e-12)
    # dropout 0.3 of 4 beacons over 200 samples: about 560 readings fused, never all or none
    assert 400 < n_updates < 700


def test_unknown_association_picks_the_right_beacon() -> None:
    # beacons 1.5 m apart, readings with 1 cm noise, a prior good to 2 cm: the Mahalanobis
    # nearest beacon is the true one, so the filter converges as it does with known ids
    beacons = BeaconMap(BEACONS)
    sc = Scenario(
        make_controller("pure_pursuit", waypoints=[(1.5, 0.4), (1.5, 1.1), (0.5, 1.1)], speed=0.1),
        start=(0.5, 0.4, 0.0),
        goal=(0.5, 1.1),
        sim=SimConfig(dt=0.001, duration=30.0, control_period=0.05, seed=3),
    )
    errs = {}
    for known in (True, False):
        sensor = BeaconSensor("range_bearing", range_std=0.01, bearing_std=0.01, known_ids=known)
        r = run_estimated(sc, EKF(initial_std=(0.02, 0.02, 0.02)), beacons, sensor)
        errs[known] = r.position_error
        if not known:
            assert (r.readings[:, :, 0] == -1).all()
    np.testing.assert_allclose(errs[False], errs[True], atol=1e-12)
    assert errs[False].max() < 0.03


def test_gate_rejects_an_outlier() -> None:
    # a range reading 1 m off (std 1 cm): squared Mahalanobis distance about 1e4 > gate 16
    sensor = BeaconSensor("range", range_std=0.01)
    p = pack_estimator(EKF(gate=16.0), BeaconMap(((1.0, 0.0),)), sensor, Robot(), (0.0, 0.0, 0.0))
    x = np.zeros(F.state_size(F.EST_EKF))
    F.estimator_init(x, p, np.uint64(1))
    before = x[:12].copy()
    # the "true" pose handed to the sensor is 1 m away from the belief
    F.estimator_step(x, p, 0.0, 0.0, -1.0, 0.0, 0.0, np.uint64(1), 0)
    assert x[F.X_NUSED] == 0.0
    np.testing.assert_array_equal(x[:12], before)
    F.estimator_step(x, p, 0.0, 0.0, 0.0, 0.0, 0.0, np.uint64(1), 1)
    assert x[F.X_NUSED] == 1.0


def test_bad_configuration_is_refused() -> None:
    with pytest.raises(ParameterError, match="initial_std"):
        EKF(initial_std=(0.1, 0.0, 0.1))
    with pytest.raises(ParameterError, match="slip"):
        EKF(slip=1.0)
    with pytest.raises(ParameterError, match="gate"):
        EKF(gate=-1.0)

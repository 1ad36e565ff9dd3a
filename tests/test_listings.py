"""The listing scenarios against independent re-implementations of Appendix A's code.

Each reference below is written for this test from the algorithm the listing prints, in the
listing's own units (centimetres, seconds) and converted to metres only at the end, so that
the scenario's conversion to SI is checked too. A run must stay within 5 mm of its
listing's path over the whole run.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from numpy.typing import NDArray

from diffdrive.scenarios import load_scenarios
from diffdrive.sim import simulate, simulate_batch

TOLERANCE = 5e-3  # [m]


def listing_a4(k_s: float) -> NDArray[np.float64]:
    """Listing A.4 in cm: plain Euler (old heading), unwrapped error, stop only at d = 0."""
    kp, dt, steps = 0.5, 0.001, 100_000
    xt, yt = 100.0, 100.0
    x = y = th = 0.0
    out = np.empty((steps + 1, 3))
    out[0] = (x, y, th)
    for n in range(steps):
        ex, ey = xt - x, yt - y
        d = math.hypot(ex, ey)
        err = math.atan2(ey, ex) - th
        v, w = k_s * d * math.cos(err), kp * err
        if d == 0.0:
            v = w = 0.0
        x, y, th = x + v * math.cos(th) * dt, y + v * math.sin(th) * dt, th + w * dt
        out[n + 1] = (x, y, th)
    return out


def listing_a5(k_s: float) -> NDArray[np.float64]:
    """Listing A.5 in cm: the running reference, error against its atan2, plain Euler."""
    kp, dt, steps = 0.4, 0.001, 100_000
    xd, yd, thd = 100.0, 100.0, math.pi / 2
    x = y = th = 0.0
    out = np.empty((steps + 1, 3))
    out[0] = (x, y, th)
    for n in range(steps):
        beta = math.atan2(yd - y, xd - x)
        alpha = beta - thd
        d = math.hypot(xd - x, yd - y)
        # the reference point: the goal turned about the robot by alpha
        rx, ry = d * math.cos(beta + alpha), d * math.sin(beta + alpha)
        err = math.atan2(ry, rx) - th
        v, w = k_s * math.hypot(rx, ry) * math.cos(err), kp * err
        if d == 0.0:
            v, w = 0.0, kp * (thd - th)
        x, y, th = x + v * math.cos(th) * dt, y + v * math.sin(th) * dt, th + w * dt
        out[n + 1] = (x, y, th)
    return out


def _deviation(traj: object, ref_cm: NDArray[np.float64], dt: float) -> float:
    """Largest distance [m] between the run's recorded positions and the listing's."""
    time = traj.time  # type: ignore[attr-defined]
    pose = traj.pose  # type: ignore[attr-defined]
    idx = np.rint(time / dt).astype(int)
    assert idx[-1] == ref_cm.shape[0] - 1, "the run must last as long as the listing"
    ref = ref_cm[idx, :2] / 100.0
    return float(np.max(np.hypot(*(pose[:, :2] - ref).T)))


def _load(name: str) -> list[object]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # gains outside eq 4.33 / 4.53
        return list(load_scenarios(name))


def _run(scenarios: list[object]) -> list[object]:
    return list(simulate_batch(scenarios)) if len(scenarios) > 1 else [simulate(scenarios[0])]


@pytest.mark.parametrize(
    ("name", "reference"), [("listing/A.4", listing_a4), ("listing/A.5", listing_a5)]
)
def test_chapter_4_listings_reproduce_their_code(name, reference):
    scenarios = _load(name)
    gains = [sc.controller.config.k_s for sc in scenarios]  # type: ignore[attr-defined]
    assert gains == [0.1, 0.3, 0.5, 0.7]
    for sc, traj in zip(scenarios, _run(scenarios), strict=True):
        k_s = sc.controller.config.k_s  # type: ignore[attr-defined]
        dev = _deviation(traj, reference(k_s), 0.001)
        assert dev < TOLERANCE, f"{name} k_s={k_s}: {dev * 1e3:.2f} mm from the listing"


def test_a4_stalls_where_the_listing_does_and_the_wrapped_law_does_not():
    # The unwrapped error of A.4 at k_s = 0.7 stalls the robot short of the goal; with the
    # error wrapped (the default) the same gains reach it: the switch is what matters.
    ref = listing_a4(0.7)
    assert math.hypot(100.0 - ref[-1, 0], 100.0 - ref[-1, 1]) > 1.0  # > 1 cm off, in cm
    (sc,) = [s for s in _load("listing/A.4") if s.controller.config.k_s == 0.7]  # type: ignore[attr-defined]
    assert not sc.controller.config.wrap_heading_error  # type: ignore[attr-defined]
    (wrapped,) = _load("thesis/fig4.16")[3:]
    traj = simulate(wrapped)
    assert math.hypot(1.0 - traj.final_pose[0], 1.0 - traj.final_pose[1]) < 1e-3

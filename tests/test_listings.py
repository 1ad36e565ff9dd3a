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


# --- chapter 5: the listings' obstacle scans, in cm -------------------------------------


def _wall(fixed: str, at: float, start: float, stop: float) -> NDArray[np.float64]:
    """The points a listing's scan visits: ``start:0.01:stop`` along one axis, in cm."""
    run = start + 0.01 * np.arange(round((stop - start) / 0.01) + 1)
    other = np.full_like(run, at)
    return np.column_stack([other, run] if fixed == "x" else [run, other])


def _scan(
    points: NDArray[np.float64], x: float, y: float, prev: tuple[float, float]
) -> tuple[float, tuple[float, float]]:
    """A listing's search: best starts at 100 cm; the first point strictly nearer wins."""
    d = np.sqrt((points[:, 0] - x) ** 2 + (points[:, 1] - y) ** 2)
    i = int(np.argmin(d))  # the first of equal minima, as the strict `<` keeps it
    if d[i] < 100.0:
        return float(d[i]), (float(points[i, 0]), float(points[i, 1]))
    return 100.0, prev


A6_WALL = _wall("x", 50.0, 30.0, 70.0)


def _turn_then_move(x: float, y: float, th: float, v: float, w: float, dt: float):
    th = th + w * dt
    return x + v * math.cos(th) * dt, y + v * math.sin(th) * dt, th


def listing_a6() -> tuple[NDArray[np.float64], int]:
    """Listing A.6 in cm, and how many times it changes behaviour."""
    kp, k, ko, dt, steps = 0.7, 0.1, 0.1, 0.1, 40_000
    x = y = th = 0.0
    near = (0.0, 0.0)
    out = np.empty((steps + 1, 3))
    out[0] = (x, y, th)
    last, switches = None, 0
    for n in range(steps):
        d1, near = _scan(A6_WALL, x, y, near)
        ex, ey = 100.0 - x, 100.0 - y
        ox, oy = near[0] - x, near[1] - y
        if d1 > 10.0:
            avoiding = False
            v, w = k * math.sqrt(ex * ex + ey * ey), kp * (math.atan2(ey, ex) - th)
        else:  # the listing's `elseif d1 <= 12` holds whenever d1 <= 10
            avoiding = True
            v, w = ko * math.sqrt(ox * ox + oy * oy), -kp * (math.atan2(oy, ox) - th)
        switches += last is not None and avoiding != last
        last = avoiding
        v = min(10.0, v) if v > 0 else 0.0
        x, y, th = _turn_then_move(x, y, th, v, w, dt)
        out[n + 1] = (x, y, th)
    return out, switches


def listing_a7() -> NDArray[np.float64]:
    """Listing A.7 in cm: the blend, with the obstacle distance squared in the speed."""
    rate, dt, steps = 0.2, 0.1, 600
    x = y = th = 0.0
    near = (0.0, 0.0)
    out = np.empty((steps + 1, 3))
    out[0] = (x, y, th)
    for n in range(steps):
        d1, near = _scan(A6_WALL, x, y, near)
        ex, ey = 100.0 - x, 100.0 - y
        ox, oy = near[0] - x, near[1] - y
        sigma = 1.0 - math.exp(-rate * d1)
        v = 0.1 * sigma * math.sqrt(ex * ex + ey * ey) - 0.1 * (1.0 - sigma) * (ox * ox + oy * oy)
        v = min(20.0, v)
        w = sigma * (math.atan2(ey, ex) - th) - (1.0 - sigma) * (math.atan2(oy, ox) - th)
        x, y, th = _turn_then_move(x, y, th, v, w, dt)
        out[n + 1] = (x, y, th)
    return out


A8_WALLS = (
    _wall("x", 50.0, 30.0, 70.0),
    _wall("y", 30.0, 30.0, 50.0),
    _wall("y", 70.0, 30.0, 50.0),
    _wall("x", 30.0, 60.0, 70.0),
)


def listing_a8() -> NDArray[np.float64]:
    """Listing A.8 in cm: four scans, their nearest, then the three rules of the code."""
    k, kp, ko, dt, steps = 0.1, 7.0, 0.5, 0.1, 10_000
    x = y = th = 0.0
    v = w = 0.0
    dto = 200.0
    near = [(0.0, 0.0)] * 4
    out = np.empty((steps + 1, 3))
    out[0] = (x, y, th)
    for n in range(steps):
        ds = []
        for i, wall in enumerate(A8_WALLS):
            d, near[i] = _scan(wall, x, y, near[i])
            ds.append(d)
        d1, d2, d3, d4 = ds
        # the code's comparisons, in its order
        if d1 > d2:
            big, pick = (d3, 2) if d2 > d3 else (d2, 1)
        else:
            big, pick = (d3, 2) if d1 > d3 else (d1, 0)
        if d4 < big:
            big, pick = d4, 3
        dist, (fx, fy) = big, near[pick]
        ex, ey = 100.0 - x, 100.0 - y
        ox, oy = fx - x, fy - y
        d_goal = math.sqrt(ex * ex + ey * ey)
        if d_goal < dto and dist > 7.0:
            v, w = k * math.sqrt(ex * ex + ey * ey), kp * (math.atan2(ey, ex) - th)
        if 4.0 <= dist <= 7.0:
            v = ko * math.sqrt(ox * ox + oy * oy)
            turn = math.pi / 2 if math.atan2(ey, ex) >= 0 else -math.pi / 2
            w = kp * (math.atan2(oy, ox) + turn - th)
            dto = d_goal
        if dist < 4.0:
            v, w = ko * math.sqrt(ox * ox + oy * oy), -kp * (math.atan2(oy, ox) - th)
        x, y, th = _turn_then_move(x, y, th, v, w, dt)
        out[n + 1] = (x, y, th)
    return out


def test_a6_reproduces_its_code_and_switches_six_times():
    ref, switches = listing_a6()
    (sc,) = _load("listing/A.6")
    traj = simulate(sc)
    assert traj.status != "collided"
    dev = _deviation(traj, ref, 0.1)
    assert dev < TOLERANCE, f"A.6: {dev * 1e3:.2f} mm from the listing"
    assert switches == 6
    assert len(traj.events) == switches


def test_a7_reproduces_its_code():
    (sc,) = _load("listing/A.7")
    traj = simulate(sc)
    assert traj.status != "collided"
    dev = _deviation(traj, listing_a7(), 0.1)
    assert dev < TOLERANCE, f"A.7: {dev * 1e3:.2f} mm from the listing"


def test_a8_reproduces_its_code_into_the_pocket_and_out():
    ref = listing_a8()
    (sc,) = _load("listing/A.8")
    traj = simulate(sc)
    assert traj.status != "collided"
    dev = _deviation(traj, ref, 0.1)
    assert dev < TOLERANCE, f"A.8: {dev * 1e3:.2f} mm from the listing"
    # the listing's robot enters the pocket (0.3 < x < 0.5, 0.3 < y < 0.7 m) on its way
    inside = (ref[:, 0] > 30) & (ref[:, 0] < 50) & (ref[:, 1] > 30) & (ref[:, 1] < 70)
    assert inside.any()

"""UMBmark odometry calibration (Borenstein and Feng, 1996).

The robot drives a square of side ``L`` on its odometry, clockwise and counter-clockwise,
several times each. Two systematic errors then show as end-point errors (true end minus
odometry's end) that differ between the directions: unequal wheel diameters (ratio
``E_d = D_R / D_L``) curve every straight leg the same way, so they move the two clusters
apart; an effective wheel separation ``b_true = E_b b`` different from the nominal one gives
every turn the same relative error, which moves both clusters the same way. The procedure
estimates the two from the centres of gravity of the two clusters.

Two estimates are returned:

* ``first_order``: the paper's closed form. The clusters' centres give a turn error
  ``alpha`` (the part common to both directions) and a leg curvature ``beta`` (the part
  that differs), each the least-squares solution of our own first-order model of a
  stop-and-turn square in this package's frame (start at the origin facing +x, ``y`` left,
  headings counter-clockwise). Then, as in the paper, the curved leg is an arc of radius
  ``R = (L / 2) / sin(beta / 2)``, so ``E_d = (R + b/2) / (R - b/2)``, and a turn of
  ``pi/2 - alpha`` where ``pi/2`` was meant gives ``E_b = (pi/2) / (pi/2 - alpha)``.
* ``refined``: the same two numbers found without the small-error and stop-and-turn
  assumptions: each recorded run's odometry increments are re-integrated with wheel arcs
  scaled by ``2 / (E_d + 1)`` (left) and ``2 E_d / (E_d + 1)`` (right) and separation
  ``E_b b``, and ``(E_d, E_b)`` is fitted (nonlinear least squares, scipy) so that the
  re-integrated end points match the true ones. It works for corner-cutting controllers
  too and is what ``diffdrive calibrate`` reports as the correction.

As in the paper, the mean wheel diameter is not observable from a closed square (a square
scaled in size still closes); it is calibrated by a straight run. The scaling that keeps
the mean diameter, ``2 / (E_d + 1)`` and ``2 E_d / (E_d + 1)``, is the paper's.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ..params import ParameterError

__all__ = [
    "Calibration",
    "SquareDriver",
    "SquareRun",
    "load_square_run",
    "umbmark",
]

Direction = Literal["cw", "ccw"]


@dataclass(frozen=True)
class SquareRun:
    """One UMBmark run: the odometry's path and the true end point.

    Attributes
    ----------
    odometry : ndarray (n, 3)
        Odometry poses ``x, y, theta`` [m, m, rad, unwrapped] from the start to the end.
    true_end : (float, float)
        The measured (true) end position [m].
    direction : {"cw", "ccw"}
        Which way round the square went (from the odometry's total turn when not given).
    name : str
        Where the run came from (for messages).
    """

    odometry: NDArray[np.float64]
    true_end: tuple[float, float]
    direction: Direction
    name: str = "run"

    @property
    def error(self) -> tuple[float, float]:
        """End-point error, true minus odometry [m]."""
        return (
            self.true_end[0] - float(self.odometry[-1, 0]),
            self.true_end[1] - float(self.odometry[-1, 1]),
        )


@dataclass(frozen=True)
class Calibration:
    """The result of :func:`umbmark`.

    Attributes
    ----------
    diameter_ratio : float
        ``E_d = D_R / D_L`` (refined): multiply the right wheel's odometry radius by
        ``2 E_d / (E_d + 1)`` and the left's by ``2 / (E_d + 1)``.
    separation_factor : float
        ``E_b`` (refined): the effective wheel separation is ``E_b`` times the nominal one.
    first_order : (float, float)
        ``(E_d, E_b)`` from the paper's closed form.
    alpha, beta : float
        The closed form's turn error and leg curvature [rad].
    centre_cw, centre_ccw : (float, float)
        Centres of gravity of the end-point errors [m].
    max_error_before, max_error_after : float
        Largest end-point error of the runs with the nominal and the refined corrections [m].
    side : float
        Side of the square [m].
    n_cw, n_ccw : int
        Runs in each direction.
    """

    diameter_ratio: float
    separation_factor: float
    first_order: tuple[float, float]
    alpha: float
    beta: float
    centre_cw: tuple[float, float]
    centre_ccw: tuple[float, float]
    max_error_before: float
    max_error_after: float
    side: float
    n_cw: int
    n_ccw: int

    def summary(self) -> dict[str, Any]:
        """A JSON-ready summary."""
        return {
            "diameter_ratio": self.diameter_ratio,
            "separation_factor": self.separation_factor,
            "left_radius_factor": 2.0 / (self.diameter_ratio + 1.0),
            "right_radius_factor": 2.0 * self.diameter_ratio / (self.diameter_ratio + 1.0),
            "first_order": {
                "diameter_ratio": self.first_order[0],
                "separation_factor": self.first_order[1],
            },
            "alpha": self.alpha,
            "beta": self.beta,
            "centre_cw": list(self.centre_cw),
            "centre_ccw": list(self.centre_ccw),
            "max_error_before": self.max_error_before,
            "max_error_after": self.max_error_after,
            "side": self.side,
            "runs": {"cw": self.n_cw, "ccw": self.n_ccw},
        }


def _increments(
    odo: NDArray[np.float64], sep: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Wheel arcs ``(s_l, s_r)`` of each step between recorded odometry poses.

    Each step is taken as one arc: the chord ``c`` along ``theta + dtheta / 2`` gives the arc
    length ``ds = c (dtheta / 2) / sin(dtheta / 2)`` (signed by the chord's direction).
    """
    d = np.diff(odo, axis=0)
    dth = d[:, 2]
    mid = odo[:-1, 2] + 0.5 * dth
    along = d[:, 0] * np.cos(mid) + d[:, 1] * np.sin(mid)
    half = 0.5 * dth
    safe = np.where(np.abs(half) < 1e-9, 1.0, half)
    ratio = np.where(np.abs(half) < 1e-9, 1.0, safe / np.sin(safe))
    ds = along * ratio
    return ds - 0.5 * sep * dth, ds + 0.5 * sep * dth


def _integrate(
    start: NDArray[np.float64],
    sl: NDArray[np.float64],
    sr: NDArray[np.float64],
    sep: float,
    ed: float,
    eb: float,
) -> NDArray[np.float64]:
    """End position of the path re-integrated with corrections ``(E_d, E_b)``."""
    cl, cr = 2.0 / (ed + 1.0), 2.0 * ed / (ed + 1.0)
    a, b = sl * cl, sr * cr
    ds = 0.5 * (a + b)
    dth = (b - a) / (sep * eb)
    th = start[2] + np.concatenate(([0.0], np.cumsum(dth)[:-1]))
    mid = th + 0.5 * dth
    half = 0.5 * dth
    small = np.abs(half) < 1e-9
    sinc = np.where(small, 1.0, np.sin(np.where(small, 1.0, half)) / np.where(small, 1.0, half))
    chord = ds * sinc
    return np.array(
        [start[0] + np.sum(chord * np.cos(mid)), start[1] + np.sum(chord * np.sin(mid))]
    )


def _first_order_model(side: float, direction: Direction) -> NDArray[np.float64]:
    """d(end error)/d(alpha, beta) of a stop-and-turn square in our frame (2 x 2).

    Worked out by perturbing the square numerically with tiny turn errors (every turn short
    by alpha) and tiny leg curvatures (every leg turning by beta, to the left): the model
    is linear in both to first order, so two perturbations give its columns.
    """
    eps = 1e-7

    def end(alpha: float, beta: float) -> NDArray[np.float64]:
        sign = 1.0 if direction == "ccw" else -1.0
        x = y = th = 0.0
        for leg in range(4):
            # a leg of length side curving by beta: chord side * sinc(beta / 2)
            chord = side * (math.sin(beta / 2) / (beta / 2) if beta else 1.0)
            x += chord * math.cos(th + beta / 2)
            y += chord * math.sin(th + beta / 2)
            th += beta
            if leg < 3:
                th += sign * (math.pi / 2 - alpha)
        return np.array([x, y])

    base = end(0.0, 0.0)
    return np.column_stack([(end(eps, 0.0) - base) / eps, (end(0.0, eps) - base) / eps])


def umbmark(
    runs: Sequence[SquareRun],
    *,
    side: float | None = None,
    wheel_separation: float = 0.099,
) -> Calibration:
    """Estimate the wheel-diameter ratio and the effective separation from UMBmark runs.

    Parameters
    ----------
    runs : sequence of SquareRun
        At least one clockwise and one counter-clockwise run (the paper uses five each),
        all started at the same pose.
    side : float or None
        Side of the square [m]; ``None`` takes it from the odometry's extent.
    wheel_separation : float
        The nominal separation the odometry used [m], > 0.

    Returns
    -------
    Calibration
    """
    from scipy.optimize import least_squares

    runs = list(runs)
    if not all(isinstance(r, SquareRun) for r in runs):
        raise ParameterError("umbmark() takes SquareRun objects")
    cw = [r for r in runs if r.direction == "cw"]
    ccw = [r for r in runs if r.direction == "ccw"]
    if not cw or not ccw:
        raise ParameterError(
            f"UMBmark needs clockwise and counter-clockwise runs; got {len(cw)} cw and "
            f"{len(ccw)} ccw"
        )
    if not (math.isfinite(wheel_separation) and wheel_separation > 0):
        raise ParameterError(f"wheel_separation must be > 0 m, got {wheel_separation}")
    if side is None:
        ext = [float(np.ptp(r.odometry[:, 0])) for r in runs] + [
            float(np.ptp(r.odometry[:, 1])) for r in runs
        ]
        side = float(np.median(ext))
    if not (math.isfinite(side) and side > 0):
        raise ParameterError(f"side must be > 0 m, got {side}")
    c_cw = np.mean([r.error for r in cw], axis=0)
    c_ccw = np.mean([r.error for r in ccw], axis=0)
    # first order: stack both directions' models, solve for (alpha, beta)
    m = np.vstack([_first_order_model(side, "cw"), _first_order_model(side, "ccw")])
    alpha, beta = np.linalg.lstsq(m, np.concatenate([c_cw, c_ccw]), rcond=None)[0]
    radius = (side / 2) / math.sin(beta / 2) if beta else math.inf
    b = wheel_separation
    ed1 = (radius + b / 2) / (radius - b / 2) if math.isfinite(radius) else 1.0
    eb1 = (math.pi / 2) / (math.pi / 2 - alpha)
    # refined: re-integrate every run's increments with the corrections
    data = []
    for r in runs:
        if r.odometry.ndim != 2 or r.odometry.shape[0] < 2 or r.odometry.shape[1] != 3:
            raise ParameterError(f"{r.name}: odometry must be (n >= 2, 3)")
        sl, sr = _increments(r.odometry, b)
        data.append((r.odometry[0], sl, sr, np.array(r.true_end)))

    def residual(q: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.concatenate(
            [_integrate(s0, sl, sr, b, q[0], q[1]) - te for s0, sl, sr, te in data]
        )

    fit = least_squares(residual, x0=[ed1, eb1], x_scale=[0.01, 0.01], xtol=1e-12, ftol=1e-12)
    ed, eb = float(fit.x[0]), float(fit.x[1])
    before = max(math.hypot(*r.error) for r in runs)
    after = float(np.max(np.hypot(*residual(fit.x).reshape(-1, 2).T)))
    return Calibration(
        diameter_ratio=ed,
        separation_factor=eb,
        first_order=(float(ed1), float(eb1)),
        alpha=float(alpha),
        beta=float(beta),
        centre_cw=(float(c_cw[0]), float(c_cw[1])),
        centre_ccw=(float(c_ccw[0]), float(c_ccw[1])),
        max_error_before=float(before),
        max_error_after=after,
        side=float(side),
        n_cw=len(cw),
        n_ccw=len(ccw),
    )


def load_square_run(path: str | os.PathLike[str], direction: Direction | None = None) -> SquareRun:
    """Read one run from a trajectory CSV as ``diffdrive run`` writes it.

    The odometry is the ``x_odom, y_odom, theta_odom`` columns; the true end point is the
    last row's ``x, y`` (in simulation the truth; from a real robot, the measured end point
    written there). The direction is the sign of the odometry's total turn unless given.
    """
    p = Path(path)
    try:
        with p.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        raise ParameterError(f"{p}: cannot read ({exc.strerror})") from None
    if len(rows) < 3:
        raise ParameterError(f"{p}: needs a header and at least two rows")
    head = rows[0]
    need = ["x", "y", "x_odom", "y_odom", "theta_odom"]
    missing = [c for c in need if c not in head]
    if missing:
        raise ParameterError(f"{p}: missing column(s) {', '.join(missing)} (a diffdrive run CSV?)")
    idx = [head.index(c) for c in need]
    try:
        arr = np.array([[float(row[i]) for i in idx] for row in rows[1:] if row], dtype=float)
    except (ValueError, IndexError):
        raise ParameterError(f"{p}: a row is not numbers in the columns {need}") from None
    if not np.isfinite(arr).all():
        raise ParameterError(f"{p}: non-finite values in {need}")
    odo = arr[:, 2:5]
    turn = float(odo[-1, 2] - odo[0, 2])
    if direction is None:
        if (
            abs(abs(turn) - 2 * math.pi) > math.pi / 2
            and abs(abs(turn) - 1.5 * math.pi) > math.pi / 2
        ):
            raise ParameterError(
                f"{p}: the odometry turned {math.degrees(turn):.0f} degrees, not a square lap; "
                "give the direction"
            )
        direction = "ccw" if turn > 0 else "cw"
    if direction not in ("cw", "ccw"):
        raise ParameterError(f"direction must be cw or ccw, got {direction!r}")
    return SquareRun(odo, (float(arr[-1, 0]), float(arr[-1, 1])), direction, str(p))


class SquareDriver:
    """A stop-and-turn driver round a square on its pose feedback (a Python controller).

    Drives each side at ``speed`` toward the next corner, steering its heading, and turns on
    the spot at a corner until it faces the next one; stops at the last corner (the start).

    Parameters
    ----------
    side : float
        Side [m], > 0.
    direction : {"cw", "ccw"}
        Which way round (the first side is along the start heading).
    speed : float
        Speed along the sides [m/s], > 0.
    turn_rate : float
        Largest turn rate [rad/s], > 0.
    start : (float, float, float)
        The start pose the square is laid out from.
    """

    def __init__(
        self,
        side: float = 1.0,
        direction: Direction = "ccw",
        *,
        speed: float = 0.1,
        turn_rate: float = 1.0,
        start: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> None:
        if direction not in ("cw", "ccw"):
            raise ParameterError(f"direction must be cw or ccw, got {direction!r}")
        if not (side > 0 and speed > 0 and turn_rate > 0):
            raise ParameterError("side, speed and turn_rate must be > 0")
        sign = 1.0 if direction == "ccw" else -1.0
        x, y, th = start
        self.corners = []
        for _ in range(4):
            x, y = x + side * math.cos(th), y + side * math.sin(th)
            self.corners.append((x, y))
            th += sign * math.pi / 2
        self.speed, self.turn_rate = speed, turn_rate
        self.reset()

    def reset(self) -> None:
        """Start again at the first side."""
        self.leg = 0
        self.turning = False

    def __call__(self, t: float, pose: Any, goal: Any) -> tuple[float, float]:
        """Command ``(v, omega)`` for the pose."""
        if self.leg >= 4:
            return 0.0, 0.0
        x, y, th = float(pose[0]), float(pose[1]), float(pose[2])
        cx, cy = self.corners[self.leg]
        dx, dy = cx - x, cy - y
        if not self.turning:
            dist = dx * math.cos(th) + dy * math.sin(th)  # distance left along the heading
            if dist <= 0.0005:
                self.leg += 1
                if self.leg >= 4:
                    return 0.0, 0.0
                self.turning = True
            else:
                err = math.atan2(
                    math.sin(math.atan2(dy, dx) - th), math.cos(math.atan2(dy, dx) - th)
                )
                if dist < 0.05:
                    err = 0.0  # no steering in the last few centimetres (the bearing swings)
                return min(self.speed, 2.0 * dist + 0.005), max(
                    -self.turn_rate, min(self.turn_rate, 2.0 * err)
                )
        nx, ny = self.corners[self.leg]
        px, py = self.corners[self.leg - 1]
        want = math.atan2(ny - py, nx - px)
        err = math.atan2(math.sin(want - th), math.cos(want - th))
        if abs(err) < 1e-3:
            self.turning = False
            return self.__call__(t, pose, goal)
        return 0.0, max(-self.turn_rate, min(self.turn_rate, 4.0 * err))

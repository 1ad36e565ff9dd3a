"""Path tracking through waypoints (section 4.5): a sequence of cartesian goals, and pure pursuit.

``path`` follows the thesis: the cartesian law of eqs 4.20-4.29 drives to the current waypoint,
and once the robot is closer than ``lookahead`` to it the next waypoint becomes the goal. The
last waypoint is stabilised like a cartesian goal (with its stop radius).

``pure_pursuit`` goes past the thesis. The path is the polyline through the waypoints; at each
step the target is the point of the current segment at distance ``lookahead`` from the robot
(the far intersection of the look-ahead circle with the segment), and the robot drives the arc
through it: ``omega = 2 v sin(alpha) / l`` with ``alpha`` the target's bearing from the heading
and ``l`` its distance. A target more than 90 degrees off the heading is turned to on the spot
(``omega = k_theta alpha``). The speed is ``speed`` until the last waypoint is inside the
look-ahead circle, then ``min(speed, k_s l)``, so that the robot comes to rest on it.

Both controllers ignore the goal they are given: the last waypoint is the end of the run.
The waypoint index lives in ``state[0]`` and is also written to the last float of the state as
the mode code, so each waypoint passed is a mode switch. A waypoint counts as passed when the
robot is within ``lookahead`` of it, and waypoints are passed in order only; so every waypoint
of a path that is run to its end has been passed within the look-ahead.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..law import declare, index_of, param
from ..params import ParameterError
from .cartesian import CartesianConfig, cartesian_command, saturate

__all__ = [
    "PathConfig",
    "PurePursuitConfig",
    "path_command",
    "pure_pursuit_command",
]


Waypoints = tuple[tuple[float, float], ...]


@declare
class PathConfig:
    """Waypoints, look-ahead, gains and limits of waypoint tracking by cartesian goals."""

    waypoints: Waypoints = param(
        kind="points",
        unit="m",
        doc="The path, visited in order; at least one point. The last one is the end",
    )
    k_s: float = param(0.2, unit="1/s", gt=0, doc="Distance gain, as for cartesian (thesis: 0.2)")
    k_theta: float = param(
        1.0,
        unit="1/s",
        gt=0,
        doc="Heading gain, as for cartesian (thesis: 1). At or below k_s the approach to each "
        "waypoint spirals (a warning names eq 4.33)",
    )
    v_max: float = param(math.inf, unit="m/s", gt=0, inf=True, doc="Speed limit")
    omega_max: float = param(math.inf, unit="rad/s", gt=0, inf=True, doc="Turn-rate limit")
    stop_radius: float = param(
        0.0, unit="m", ge=0, doc="Distance to the last waypoint inside which the command is zero"
    )
    singular_radius: float = param(
        1e-3,
        unit="m",
        ge=0,
        doc="Distance to the last waypoint inside which its pointing angle is ignored",
    )
    lookahead: float = param(
        0.1,
        unit="m",
        gt=0,
        doc="Distance at which the next waypoint becomes the goal (thesis: 0.10). Small values "
        "make the robot slow down to a crawl at each corner (v = k_s d); large ones cut corners "
        "by up to this much. Must exceed stop_radius, or the robot stops at the first waypoint "
        "for good",
    )

    def check(self) -> None:
        """The look-ahead must exceed the stop radius; warn outside eq 4.33."""
        if self.stop_radius >= self.lookahead:
            raise ParameterError(
                f"stop_radius={self.stop_radius} must be smaller than lookahead="
                f"{self.lookahead}, or the robot stops short of the first waypoint",
                field="stop_radius",
            )
        if self.k_theta <= self.k_s:
            warnings.warn(
                f"path gains k_theta={self.k_theta} <= k_s={self.k_s}: outside the "
                "stability region k_theta > k_s > 0 of eq 4.33",
                RuntimeWarning,
                stacklevel=4,
            )

    @classmethod
    def example_params(cls) -> dict[str, Any]:
        """Parameters for the conformance check: the thesis's square (Fig 4.29), in metres."""
        return {"waypoints": [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]}


#: The path tracker hands its parameters to the cartesian law: its six numbers (the prefix
#: ``cartesian_command`` reads) come first. The cartesian law's last switch,
#: ``wrap_heading_error``, is not shared: the tracker always wraps.
_C = index_of(CartesianConfig)
CARTESIAN_PREFIX: tuple[str, ...] = _C._fields[: _C.wrap_heading_error]
if index_of(PathConfig)._fields[: len(CARTESIAN_PREFIX)] != CARTESIAN_PREFIX:
    raise TypeError(f"PathConfig must declare {', '.join(CARTESIAN_PREFIX)} first")
PP = index_of(PathConfig)


@declare
class PurePursuitConfig:
    """Waypoints, look-ahead, speed and limits of pure pursuit along the waypoint polyline."""

    waypoints: Waypoints = param(
        kind="points",
        unit="m",
        doc="The polyline, followed from the first point to the last; at least one point",
    )
    speed: float = param(
        0.1,
        unit="m/s",
        gt=0,
        doc="Cruising speed along the path. At a fixed look-ahead, a higher speed gives less "
        "damping of the lateral error",
    )
    lookahead: float = param(
        0.1,
        unit="m",
        gt=0,
        doc="Look-ahead distance. Short: the robot hugs the path but weaves and turns sharply; "
        "long: smooth, but corners are cut by up to this much",
    )
    k_s: float = param(
        0.4, unit="1/s", gt=0, doc="Gain of the final approach v = min(speed, k_s l)"
    )
    k_theta: float = param(
        1.0, unit="1/s", gt=0, doc="Gain of the turn on the spot when the target is behind"
    )
    v_max: float = param(math.inf, unit="m/s", gt=0, inf=True, doc="Speed limit")
    omega_max: float = param(
        math.inf,
        unit="rad/s",
        gt=0,
        inf=True,
        doc="Turn-rate limit. A limit below 2 speed / lookahead can make the robot overshoot "
        "tight corners",
    )
    stop_radius: float = param(
        0.0,
        unit="m",
        ge=0,
        doc="Distance to the last waypoint inside which the command is zero",
    )

    def check(self) -> None:
        """The look-ahead must exceed the stop radius."""
        if self.stop_radius >= self.lookahead:
            raise ParameterError(
                f"stop_radius={self.stop_radius} must be smaller than lookahead={self.lookahead}",
                field="stop_radius",
            )

    @classmethod
    def example_params(cls) -> dict[str, Any]:
        """Parameters for the conformance check: the thesis's square (Fig 4.29), in metres."""
        return {"waypoints": [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]}


QQ = index_of(PurePursuitConfig)


@njit(cache=True)
def _advance(
    params: NDArray[np.float64], first: int, index: int, x: float, y: float, radius: float
) -> int:  # pragma: no cover - compiled
    """Move ``index`` past each waypoint closer than ``radius``, in order (at most to ``n``)."""
    n = int(params[first - 1])
    while index < n:
        dx = params[first + 2 * index] - x
        dy = params[first + 2 * index + 1] - y
        if dx * dx + dy * dy < radius * radius:
            index += 1
        else:
            break
    return index


@njit(cache=True)
def path_command(
    params: NDArray[np.float64], state: NDArray[np.float64], x: float, y: float, theta: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Return ``(v, omega)`` towards the current waypoint; ``state[0]`` is its index."""
    first = PP.waypoints + 1
    n = int(params[PP.waypoints])
    index = int(state[0])
    if index < n - 1:
        index = _advance(params, first, index, x, y, params[PP.lookahead])
        if index > n - 1:
            index = n - 1
    state[0] = float(index)
    state[state.shape[0] - 1] = float(index)
    gx = params[first + 2 * index]
    gy = params[first + 2 * index + 1]
    return cartesian_command(params, x, y, theta, gx, gy)


@njit(cache=True)
def pure_pursuit_command(
    params: NDArray[np.float64], state: NDArray[np.float64], x: float, y: float, theta: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Return ``(v, omega)`` of pure pursuit; ``state[0]`` counts the waypoints passed."""
    speed, lookahead, k_s, k_theta = (
        params[QQ.speed],
        params[QQ.lookahead],
        params[QQ.k_s],
        params[QQ.k_theta],
    )
    first = QQ.waypoints + 1
    n = int(params[QQ.waypoints])
    index = _advance(params, first, int(state[0]), x, y, lookahead)
    state[0] = float(index)
    state[state.shape[0] - 1] = float(index)
    final = index >= n
    if final:
        tx = params[first + 2 * (n - 1)]
        ty = params[first + 2 * (n - 1) + 1]
    else:
        bx = params[first + 2 * index]
        by = params[first + 2 * index + 1]
        tx, ty = bx, by
        if index > 0:
            # far intersection of the look-ahead circle with the segment (a -> b)
            ax = params[first + 2 * (index - 1)]
            ay = params[first + 2 * (index - 1) + 1]
            sx, sy = bx - ax, by - ay
            fx, fy = ax - x, ay - y
            a = sx * sx + sy * sy
            b = 2.0 * (fx * sx + fy * sy)
            c = fx * fx + fy * fy - lookahead * lookahead
            disc = b * b - 4.0 * a * c
            if a > 0.0 and disc >= 0.0:
                t = (-b + math.sqrt(disc)) / (2.0 * a)
                if 0.0 <= t <= 1.0:
                    tx, ty = ax + t * sx, ay + t * sy
    ex, ey = tx - x, ty - y
    ell = math.sqrt(ex * ex + ey * ey)
    if final and ell <= params[QQ.stop_radius]:
        return 0.0, 0.0
    if ell < 1e-12:
        return 0.0, 0.0
    v_cmd = min(speed, k_s * ell) if final else speed
    alpha = wrap_angle(math.atan2(ey, ex) - theta)
    if abs(alpha) > 0.5 * math.pi:
        return 0.0, saturate(k_theta * alpha, params[QQ.omega_max])
    v = saturate(v_cmd, params[QQ.v_max])
    omega = 2.0 * v * math.sin(alpha) / ell
    return v, saturate(omega, params[QQ.omega_max])

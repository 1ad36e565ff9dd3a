"""A law of your own, compiled and batched like a built-in one: turn on the spot, then drive.

This file lives outside the package on purpose: it is all a user writes to add a law.

1. Declare the parameters once, with :func:`diffdrive.law.param` inside a
   :func:`diffdrive.law.declare` class: the type, unit, default, allowed range and a one-line
   meaning of each. Validation, packing, the named offsets (``P.k_v`` below) and the
   documentation all come from this.
2. Write one compiled step with the signature every law has,
   ``step(params, state, obs, dt) -> (v, omega, mode)``. ``obs`` holds the time, the pose the
   robot believes, the goal and the range readings (offsets in :mod:`diffdrive.observation`).
3. Register a :class:`diffdrive.law.Law` with its name, modes and state.

The law: while the goal's bearing is more than ``turn_above`` off the heading, turn on the
spot at ``k_theta e`` (mode ``turn``); then drive at ``k_v d`` and steer at ``k_theta e``
(mode ``drive``). Inside ``stop_radius`` it stops (mode ``arrived``). Each change of mode is
an event in the trajectory.

Run it::

    python docs/examples/turn_then_drive.py

which simulates one robot, a batch of 64 (compiled, in parallel, equal to single runs bit for
bit) and the same law from a YAML scenario, and prints what happened.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from diffdrive.angles import wrap_angle
from diffdrive.law import Law, declare, index_of, param
from diffdrive.observation import O_GOAL_X, O_GOAL_Y, O_THETA, O_X, O_Y
from diffdrive.registry import register


@declare
class TurnThenDriveConfig:
    """Gains of the turn-then-drive law."""

    k_v: float = param(0.5, unit="1/s", gt=0, doc="Speed gain: v = k_v d while driving")
    k_theta: float = param(2.0, unit="1/s", gt=0, doc="Turn gain: omega = k_theta e")
    turn_above: float = param(
        0.3, unit="rad", gt=0, lt=math.pi, doc="Heading error above which it turns on the spot"
    )
    v_max: float = param(0.2, unit="m/s", gt=0, inf=True, doc="Speed limit")
    stop_radius: float = param(0.005, unit="m", ge=0, doc="Distance at which it stops")


P = index_of(TurnThenDriveConfig)
TURN, DRIVE, ARRIVED = 0, 1, 2


@njit(cache=True)
def turn_then_drive_step(params, state, obs, dt):  # type: ignore[no-untyped-def]
    """One control sample: ``(v [m/s], omega [rad/s], mode)``."""
    dx = obs[O_GOAL_X] - obs[O_X]
    dy = obs[O_GOAL_Y] - obs[O_Y]
    d = math.sqrt(dx * dx + dy * dy)
    if d <= params[P.stop_radius]:
        return 0.0, 0.0, ARRIVED
    e = wrap_angle(math.atan2(dy, dx) - obs[O_THETA])
    omega = params[P.k_theta] * e
    if abs(e) > params[P.turn_above]:
        return 0.0, omega, TURN
    return min(params[P.k_v] * d, params[P.v_max]), omega, DRIVE


TURN_THEN_DRIVE = Law(
    "turn_then_drive",
    TurnThenDriveConfig,
    "turn on the spot towards the goal, then drive to it",
    turn_then_drive_step,
    modes=("turn", "drive", "arrived"),
)


def main() -> None:
    """Register the law and run it three ways."""
    from diffdrive.registry import make_controller
    from diffdrive.scenarios import parse_scenario
    from diffdrive.sim import Scenario, simulate, simulate_batch

    register(TURN_THEN_DRIVE, replace=True)

    one = Scenario(make_controller("turn_then_drive", k_v=0.4), start=(0, 0, math.pi), goal=(1, 1))
    traj = simulate(one)
    print(f"single: {traj.status} at t = {traj.time_to_goal:.2f} s; modes {traj.mode_names}")

    rng = np.random.default_rng(0)
    goals = rng.uniform(-2.0, 2.0, size=(64, 2))
    batch = [one.replace(goal=tuple(g)) for g in goals]
    runs = simulate_batch(batch)
    pairs = zip(runs, batch, strict=True)
    same = all(np.array_equal(r.to_array(), simulate(s).to_array()) for r, s in pairs)
    reached = sum(r.reached_goal for r in runs)
    print(f"batch of {len(runs)}: {reached} reached; equal to single runs: {same}")

    yaml_run = parse_scenario(
        {
            "name": "turn-then-drive",
            "start": [0.0, 0.0, 0.0],
            "goal": [-1.0, 0.5],
            "controller": {"type": "turn_then_drive", "k_theta": 3.0},
        }
    )
    print(f"from a scenario mapping: {simulate(yaml_run).status}")


if __name__ == "__main__":
    # run through the module of this file's own name: numba caches the compiled step under
    # the module that defined it, and a law is best defined under one name only
    import turn_then_drive

    turn_then_drive.main()

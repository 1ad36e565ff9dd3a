"""The team block: what a robot of a team knows of the others at a control sample.

In a team world (:mod:`diffdrive.multi`) each robot's observation array (layout of
:mod:`diffdrive.observation`) carries one more block after its readings block, at
``team_at(obs)``. Poses and commands in it are the true ones at the start of the sample
(robots tell each other where they are and what they command; the range sensors see the
others as discs besides). Layout, offsets from ``team_at(obs)``:

``T_ID``
    the robot's index in the team;
``T_RADIUS``
    its footprint radius [m];
``T_V``, ``T_OMEGA``
    the command it holds [m/s, rad/s];
``T_HAS_LEADER``
    1.0 when it has a leader (then ``T_LEADER`` .. ``T_LEADER + 4``: the leader's
    ``x, y, theta`` [m, m, rad] and held ``v, omega``), else 0.0;
``T_N``
    the number of neighbours listed (the nearest, at most :data:`MAX_NEIGHBOURS`, whose
    centres lie within the team's ``neighbour_range``), nearest first;
``T_NEIGHBOURS + NEIGHBOUR_FIELDS * j``
    neighbour ``j``: ``x, y, theta, v, omega, radius, reciprocal, cos theta, sin theta``
    (``reciprocal`` 1.0 when it runs a reciprocal avoider and is still moving, so it takes
    half of the avoidance; the heading's cosine and sine are computed once per robot and
    sample, not once per robot that lists it).

A robot's state moves on only after every robot of the world has been given its block for
the sample, so what one reads never depends on the order the robots are computed in.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .._jit import NO_ALLOC
from ..observation import N_READINGS_AT, OBS_HEADER, READING_FIELDS, READINGS_AT, block_size

__all__ = [
    "MAX_NEIGHBOURS",
    "NEIGHBOUR_FIELDS",
    "TEAM_BLOCK",
    "T_HAS_LEADER",
    "T_ID",
    "T_LEADER",
    "T_N",
    "T_NEIGHBOURS",
    "T_OMEGA",
    "T_RADIUS",
    "T_V",
    "team_at",
    "team_obs_size",
]

T_ID, T_RADIUS, T_V, T_OMEGA, T_HAS_LEADER, T_LEADER = 0, 1, 2, 3, 4, 5
T_N = 10
T_NEIGHBOURS = 11
NEIGHBOUR_FIELDS = 9
#: Most neighbours one robot's block lists.
MAX_NEIGHBOURS = 10
#: Floats of a team block.
TEAM_BLOCK = T_NEIGHBOURS + NEIGHBOUR_FIELDS * MAX_NEIGHBOURS


def team_obs_size(n_readings: int) -> int:
    """Length of a team robot's observation array with ``n_readings`` readings."""
    return OBS_HEADER + block_size(n_readings) + TEAM_BLOCK


@njit(cache=True, inline="always", **NO_ALLOC)
def team_at(obs: NDArray[np.float64]) -> int:  # pragma: no cover - compiled
    """Offset of the team block in ``obs``, or -1 when ``obs`` has none (a lone robot)."""
    at = OBS_HEADER + READINGS_AT + READING_FIELDS * int(obs[OBS_HEADER + N_READINGS_AT])
    if obs.shape[0] < at + TEAM_BLOCK:
        return -1
    return at

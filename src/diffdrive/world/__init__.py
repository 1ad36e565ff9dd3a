"""Obstacle worlds and exact geometric queries.

A :class:`World` is immutable obstacle geometry (segments, polylines, polygons, circles and
optional rectangular bounds) stored as flat arrays with a uniform-grid index
(:mod:`diffdrive.world.world` documents the layout). The queries — :func:`distance`,
:func:`nearest_point`, :func:`raycast`, :func:`collides` — are exact and compiled, and their
scalar kernels (:func:`world_distance_kernel`, :func:`raycast_kernel`,
:func:`collides_kernel`) can be called from a compiled simulator loop with
``world.arrays``.

Examples
--------
>>> from diffdrive.world import World, distance, raycast
>>> wall = World.from_spec([{"segment": [[0.5, 0.3], [0.5, 0.7]]}])
>>> float(distance(wall, [0.0, 0.5]))
0.5
>>> float(raycast(wall, [0.0, 0.5], 0.0))
0.5
"""

from .geometry import point_in_polygon
from .queries import (
    check_free,
    collides,
    collides_kernel,
    distance,
    inside_kernel,
    nearest_point,
    raycast,
    raycast_kernel,
    world_distance_kernel,
)
from .world import OBSTACLE_KINDS, World, WorldArrays, WorldError

__all__ = [
    "OBSTACLE_KINDS",
    "World",
    "WorldArrays",
    "WorldError",
    "check_free",
    "collides",
    "collides_kernel",
    "distance",
    "inside_kernel",
    "nearest_point",
    "point_in_polygon",
    "raycast",
    "raycast_kernel",
    "world_distance_kernel",
]

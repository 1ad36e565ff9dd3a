"""Counter-based random numbers for the compiled loop.

A run draws one 64-bit key from its ``numpy.random.Generator(seed)``; every random number of
the run is then SplitMix64 of the key and a counter that names the step and the use. The
numbers do not depend on the order in which robots or pieces of a run are computed.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["uniform"]

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)


@njit(cache=True)
def uniform(key: np.uint64, counter: int) -> float:  # pragma: no cover - compiled
    """A uniform number in [0, 1) from SplitMix64 of ``key`` and ``counter``."""
    z = key + np.uint64(counter) * _GOLDEN
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    z = z ^ (z >> np.uint64(31))
    return float(z >> np.uint64(11)) * (1.0 / 9007199254740992.0)

"""Compilation options shared by the compiled kernels.

The simulator's loop functions (``sim/kernel.py``: ``advance``, ``run_one``, ``run_batch``)
allocate nothing and return scalars, so they compile without numba's reference counting
(``NO_REFCOUNT``): its increments and decrements of the array arguments that the inlined
helpers pass around cost more than the arithmetic of a step. numba hands that choice down to
every function they call unless the callee sets it itself, so the entry points below them
that may allocate arrays (the controller dispatch, the wheel loop, sensing) set it back on
with ``WITH_REFCOUNT``. A cold compile (empty cache) fails loudly if something allocates
without it.
"""

from typing import Any

__all__ = ["NO_REFCOUNT", "WITH_REFCOUNT"]

NO_REFCOUNT: dict[str, Any] = {"_nrt": False}
WITH_REFCOUNT: dict[str, Any] = {"_nrt": True}

"""The compiled loop in slices: a long run can be interrupted, and its progress shown.

Compiled code does not look at signals: a run handed whole to the kernel ignores Ctrl-C until
it ends. Here the kernel's :func:`~diffdrive.sim.kernel.advance` runs a slice of plant steps
at a time, sized to take about :data:`SLICE_SECONDS` of wall time, and Python's
``KeyboardInterrupt`` is raised between two slices. A slice boundary changes nothing in the
result: ``advance`` keeps no state between calls beyond the state array, the step and the
record row (control samples fall on multiples of ``control_every`` and records on multiples
of ``record_every``, wherever a slice starts), so a sliced run equals a whole one bit for bit.

A caller that wants to see progress installs a callback with :func:`reporting`; it is called
after each slice with ``(steps done, steps in all)``.
"""

from __future__ import annotations

import contextlib
import contextvars
import time
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import kernel as K

__all__ = [
    "BATCH_SLICE_SECONDS",
    "SLICE_SECONDS",
    "reporting",
    "run_batch_sliced",
    "run_one_sliced",
]

#: Wall time [s] one slice of a single run aims at: Ctrl-C is honoured within about this long.
SLICE_SECONDS = 0.05

#: The same for a batch, longer: each slice starts the parallel threads anew, which cost
#: about 40 % of the run at 0.05 s slices on a busy 2-core machine, and 0-20 % (within that
#: machine's noise) at 0.15 s (``bench/bench_slices.py``).
BATCH_SLICE_SECONDS = 0.15

_FIRST_SLICE = 2048  # plant steps; grown or shrunk after each slice to match SLICE_SECONDS
#: robot-steps of a batch's first slice (about 0.1 s at the batch's tens of ns a robot-step),
#: so that a batch of 100,000 robots does not make its first slice 2,048 steps long
_FIRST_BATCH_SLICE = 4_000_000
_MIN_SLICE, _MAX_SLICE = 64, 1 << 26

Progress = Callable[[int, int], None]
_PROGRESS: contextvars.ContextVar[Progress | None] = contextvars.ContextVar(
    "diffdrive_progress", default=None
)


@contextlib.contextmanager
def reporting(callback: Progress | None) -> Iterator[None]:
    """Within the block, runs call ``callback(steps_done, steps_total)`` after each slice."""
    token = _PROGRESS.set(callback)
    try:
        yield
    finally:
        _PROGRESS.reset(token)


class _Slicer:
    """Yields slices ``(k0, k1)``, sized so that each takes about ``seconds`` of wall time."""

    def __init__(
        self, n_steps: int, seconds: float = SLICE_SECONDS, first: int = _FIRST_SLICE
    ) -> None:
        self.n_steps = n_steps
        self.seconds = seconds
        self.size = max(_MIN_SLICE, first)
        self.report = _PROGRESS.get()

    def slices(self, done: Callable[[], bool]) -> Iterator[tuple[int, int]]:
        k0 = 0
        while k0 < self.n_steps and not done():
            k1 = min(k0 + self.size, self.n_steps)
            t0 = time.perf_counter()
            yield k0, k1
            took = time.perf_counter() - t0
            if took > 0.0:  # aim the next slice at `seconds`, changing by at most 4x
                scale = min(4.0, max(0.25, self.seconds / took))
                self.size = int(min(_MAX_SLICE, max(_MIN_SLICE, self.size * scale)))
            if self.report is not None:
                self.report(k1, self.n_steps)
            k0 = k1


def run_one_sliced(
    loop: K.Loop,
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    goal: NDArray[np.float64],
    start: NDArray[np.float64],
    n_steps: int,
    control_every: int,
    record_every: int,
    key: np.uint64,
    rec: NDArray[np.float64],
    events: NDArray[np.float64],
    w: Any,
    sensors: NDArray[np.float64],
    obs: NDArray[np.float64],
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
    erec: NDArray[np.float64],
) -> int:
    """``loop.run_one`` in slices (same arguments, same result): the law runs every sample."""
    loop.start_run(st, start, obs, cstate, est, ep, key)
    k, row = 0, 0
    slicer = _Slicer(n_steps)
    for k0, k1 in slicer.slices(lambda: st[K.S_STATUS] != K.STATUS_RUNNING):
        k, row = loop.advance(
            st,
            p,
            1,
            cparams,
            cstate,
            goal,
            k0,
            k1,
            control_every,
            record_every,
            key,
            rec,
            row,
            events,
            w,
            sensors,
            obs,
            est,
            ep,
            erec,
        )
    return int(K.finish(st, n_steps, k, rec, row, obs))


def run_batch_sliced(
    loop: K.Loop,
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    goals: NDArray[np.float64],
    starts: NDArray[np.float64],
    n_steps: int,
    control_every: int,
    record_every: int,
    keys: NDArray[np.uint64],
    rec: NDArray[np.float64],
    events: NDArray[np.float64],
    rows: NDArray[np.int64],
    w: Any,
    sensors: NDArray[np.float64],
    obs: NDArray[np.float64],
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
    erec: NDArray[np.float64],
) -> None:
    """``loop.run_batch`` in slices (same arguments, same result)."""
    n = st.shape[0]
    loop.start_batch(st, starts, obs, cstate, est, ep, keys)
    rows[:] = 0
    ks = np.zeros(n, dtype=np.int64)
    running = [n]
    first = min(_FIRST_SLICE, _FIRST_BATCH_SLICE // max(1, n))
    slicer = _Slicer(n_steps, BATCH_SLICE_SECONDS, first)
    for k0, k1 in slicer.slices(lambda: running[0] == 0):
        running[0] = loop.advance_batch(
            st,
            p,
            cparams,
            cstate,
            goals,
            k0,
            k1,
            control_every,
            record_every,
            keys,
            rec,
            ks,
            rows,
            events,
            w,
            sensors,
            obs,
            est,
            ep,
            erec,
        )
    K.finish_batch(st, n_steps, ks, rec, rows, obs)

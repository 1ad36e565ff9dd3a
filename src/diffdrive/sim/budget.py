"""What a run's recording will cost in memory, known before it starts.

``diffdrive check`` and ``diffdrive run`` both call :func:`recording_budget`, so what one
accepts the other runs, within the memory it announced.

The estimate counts, per recorded row of ``w`` columns (14 plus one per range sensor): the
kernel's record array, the copy a :class:`~diffdrive.sim.Trajectory` keeps and its column
views' one further copy (``3 * 8 w`` bytes), and the text of the CSV file while it is
written (about ``24 w + 64`` bytes: each value printed to at most 12 characters, then joined
once more). Measured on a 10^6-row run (``tests/test_cli_hostile.py``): the program's peak
resident memory stays under :data:`BASE_BYTES` plus this estimate.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

from ..params import ParameterError
from . import kernel as K
from .scenario import Scenario
from .sensing import pack_sensors

__all__ = [
    "BASE_BYTES",
    "MAX_RUN_BYTES",
    "SHOW_ABOVE_BYTES",
    "Budget",
    "available_memory",
    "recording_budget",
]

#: What the program itself takes before recording anything (Python, numpy, numba) [bytes].
BASE_BYTES = 600 * 2**20

#: Largest estimated peak memory a command will start a run for [bytes].
MAX_RUN_BYTES = 3 * 2**30

#: Estimates above this are printed (``check`` and ``run``) [bytes].
SHOW_ABOVE_BYTES = 1 * 2**30


@dataclass(frozen=True)
class Budget:
    """A run's (or a batch's) recording: rows per run, runs, and the estimated peak [bytes]."""

    rows: int
    runs: int
    columns: int
    peak_bytes: int

    def describe(self) -> str:
        """One line, e.g. ``recording 2 runs of 1.0e+06 rows: about 2.1 GB of memory``."""
        runs = f"{self.runs} runs of " if self.runs > 1 else ""
        gb = self.peak_bytes / 1e9
        return f"recording {runs}{self.rows:.2g} rows: about {gb:.2g} GB of memory"


def recording_budget(scenarios: Sequence[Scenario], *, record: bool = True) -> Budget:
    """Estimate the peak memory of running ``scenarios`` (one run or one batch).

    Raises
    ------
    ParameterError
        When the estimate is above :data:`MAX_RUN_BYTES`, naming the keys that lower it.
    """
    items = list(scenarios)
    if not items:
        return Budget(0, 0, 0, BASE_BYTES)
    sc = max(items, key=lambda s: s.sim.n_steps // s.sim.record_every)
    rows = sc.sim.n_steps // sc.sim.record_every + 2 if record else 2
    columns = K.N_REC + len(pack_sensors(sc.sensors))
    per_row_arrays = 3 * 8 * columns
    csv_row = 24 * columns + 64  # one file's text at a time
    peak = BASE_BYTES + len(items) * rows * per_row_arrays + rows * csv_row
    budget = Budget(rows, len(items), columns, peak)
    if peak > MAX_RUN_BYTES:
        raise ParameterError(
            f"simulation.record_dt: {budget.describe()} ({sc.name}), more than the "
            f"{MAX_RUN_BYTES / 1e9:.2g} GB a run may take; raise simulation.record_dt or "
            "shorten simulation.duration",
            field="simulation.record_dt",
        )
    return budget


def available_memory() -> int | None:
    """Memory [bytes] the system can give without swapping (``MemAvailable``), if known."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, ValueError, OSError):
        return None

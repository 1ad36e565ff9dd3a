"""``diffdrive hil EXAMPLE --serial``: the emulated board's UART on a pseudo-terminal.

The harness hands over every byte the firmware transmits on UART0 and feeds its receiver
(``hil/hil.h``); this module relays both ways through a pseudo-terminal (``os.openpty``), in
raw mode, whose path it prints, so that ``diffdrive connect PATH`` (or MAVProxy, or any
serial program) talks to the emulated robot as it would to the real one over USB. The
emulation then runs in real time (it waits for the wall clock whenever it is ahead), since
the program at the other end times its answers in seconds.

As an Arduino resets when its USB serial port is opened, the emulated board is powered up
when the first byte arrives from the other end: the start delay, the parameters loaded from
the (blank) EEPROM and the whole run are then the same as on a robot plugged in.
"""

from __future__ import annotations

import math
import os
import select
import time
import tty
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..sim.scenario import Scenario

__all__ = ["serve_serial"]


def serve_serial(
    example: str,
    scenario: Scenario | str | os.PathLike[str] | None,
    out_dir: str | os.PathLike[str],
    duration: float | None = None,
    *,
    announce: Callable[[str], None] = print,
    realtime: bool = True,
) -> dict[str, Any]:
    """Run ``example`` in the loop with its UART on a new pseudo-terminal.

    Parameters
    ----------
    example, scenario, duration
        As for :func:`~diffdrive.embedded.hil.run_hil`; the run lasts ``duration`` emulated
        seconds (default the scenario's), whatever the robot does.
    out_dir : path-like
        Where ``trajectory.csv``, ``summary.json`` and ``firmware_odometry.csv`` go.
    announce : callable
        Called once with the pseudo-terminal's path, before waiting for the first byte.
    realtime : bool
        Keep the emulated time from running ahead of the wall clock.

    Returns
    -------
    dict
        The summary :func:`~diffdrive.embedded.hil.run_hil` wrote, with ``serial`` (the
        path) and ``serial_dropped`` (bytes the firmware sent while nobody read them) added.
    """
    from .hil import elf_path, library_path, run_hil, simulate_hil

    # fail on a missing build before anyone connects
    for need in (library_path(), elf_path(example)):
        if not Path(need).is_file():
            from .hil import HILError

            raise HILError(f"{need} is not built: `make -C firmware avr` and `make -C hil`")
    # compile the plant's kernels now, not while the other end waits for its first answer
    simulate_hil(example, scenario, 0.002)
    master, slave = os.openpty()
    try:
        tty.setraw(slave)  # no echo, no line editing, no CR/LF translation
        path = os.ttyname(slave)
        os.set_blocking(master, False)
        announce(path)
        while not select.select([master], [], [], 0.5)[0]:
            pass
        pending = _read(master)
        dropped = 0
        t0 = time.monotonic()

        def uart(t: float, sent: bytes) -> bytes:
            nonlocal pending, dropped
            if sent:
                try:
                    n = os.write(master, sent)
                except BlockingIOError:  # nobody reads: a UART with nothing on the line
                    n = 0
                dropped += len(sent) - n
            if realtime:
                ahead = t - (time.monotonic() - t0)
                if ahead > 0.005:
                    time.sleep(ahead)
            data, pending = pending + _read(master), b""
            return data

        summary = run_hil(example, scenario, out_dir, duration, settle=math.inf, uart=uart)
    finally:
        os.close(master)
        os.close(slave)
    summary["serial"] = path
    summary["serial_dropped"] = dropped
    return summary


def _read(fd: int) -> bytes:
    try:
        return os.read(fd, 4096)
    except (BlockingIOError, OSError):  # nothing waiting, or no one at the other end
        return b""

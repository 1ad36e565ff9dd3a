"""Recorded batches on disk: ``simulate_batch(..., stream="runs.npz")`` and :func:`load_batch`.

A batch whose recording would not fit in memory streams its trajectories, a chunk of robots
at a time, into one ``.npz`` file: numpy's own format (``numpy.load`` opens it, no extra
dependency), written member by member so that only one chunk is ever in memory, and read
back member by member, so that a trajectory is loaded only when it is asked for.

Layout: run ``i``'s arrays are members ``"{i:06d}/time"``, ``"{i:06d}/pose"``, ... (every
array field of :class:`~diffdrive.sim.Trajectory` the run has), and the member ``"index"``
is a JSON text (as a uint8 array) with the format version, the number of runs and each run's
other fields (status, times, final poses, events, ...). The file is written under a
temporary name and renamed when complete, so a reader never sees half a batch.
"""

from __future__ import annotations

import contextlib
import json
import os
import zipfile
from dataclasses import fields
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np

from ..files import atomic_target
from ..params import ParameterError
from .trajectory import Trajectory, TrajectorySequence

__all__ = ["FORMAT", "BatchRecording", "BatchWriter", "load_batch"]

#: The ``format`` of a streamed batch's index.
FORMAT = "diffdrive-batch/1"

_ARRAYS = tuple(
    f.name for f in fields(Trajectory) if "NDArray" in str(f.type) and f.name != "events"
)
_SCALARS = tuple(f.name for f in fields(Trajectory) if f.name not in _ARRAYS)


def _member(i: int, name: str) -> str:
    return f"{i:06d}/{name}"


class BatchWriter:
    """Write trajectories one by one into an ``.npz`` file (see the module's layout).

    Use as a context manager; the file appears at ``path`` when the block ends without an
    error, and not at all otherwise.
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        target = Path(path)
        if target.suffix != ".npz":
            raise ParameterError(f"stream: {str(path)!r} must end in .npz (numpy's format)")
        if target.is_dir():
            raise ParameterError(f"stream: {str(path)!r} is a directory")
        self.path = target
        self._runs: list[dict[str, Any]] = []
        self._stack = contextlib.ExitStack()
        self._zip: zipfile.ZipFile | None = None

    def __enter__(self) -> BatchWriter:
        tmp = self._stack.enter_context(atomic_target(self.path))
        self._zip = self._stack.enter_context(zipfile.ZipFile(tmp, "w", allowZip64=True))
        return self

    def add(self, traj: Trajectory) -> None:
        """Append one run."""
        assert self._zip is not None, "BatchWriter.add outside its with block"
        i = len(self._runs)
        for name in _ARRAYS:
            a = getattr(traj, name)
            if a is None:
                continue
            with self._zip.open(_member(i, name) + ".npy", "w", force_zip64=True) as f:
                np.lib.format.write_array(f, np.ascontiguousarray(a), allow_pickle=False)
        self._runs.append({name: _plain(getattr(traj, name)) for name in _SCALARS})

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        try:
            if exc_type is None and self._zip is not None:
                index = {"format": FORMAT, "runs": len(self._runs), "trajectories": self._runs}
                text = json.dumps(index, allow_nan=True).encode("utf-8")
                with self._zip.open("index.npy", "w") as f:
                    np.lib.format.write_array(f, np.frombuffer(text, dtype=np.uint8))
        finally:
            self._stack.__exit__(exc_type, exc, tb)


def _plain(v: Any) -> Any:
    if isinstance(v, tuple):
        return [_plain(x) for x in v]
    return v


class BatchRecording(TrajectorySequence):
    """The trajectories of a streamed batch, each read from the file when asked for.

    A sequence: ``len(rec)``, ``rec[i]``, ``rec[-1]``, slices and iteration give
    :class:`~diffdrive.sim.Trajectory` objects equal to those ``simulate_batch`` returns in
    memory. ``close()`` (or a ``with`` block) releases the file.
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        try:
            self._npz = np.load(self.path, allow_pickle=False)
        except FileNotFoundError:
            raise ParameterError(f"{str(path)!r}: no such file") from None
        except (OSError, ValueError, zipfile.BadZipFile) as exc:
            raise ParameterError(f"{str(path)!r}: not a streamed batch ({exc})") from None
        try:
            index = json.loads(bytes(self._npz["index"]).decode("utf-8"))
        except (KeyError, ValueError) as exc:
            self._npz.close()
            raise ParameterError(f"{str(path)!r}: not a streamed batch (no index)") from exc
        if not isinstance(index, dict) or index.get("format") != FORMAT:
            self._npz.close()
            raise ParameterError(
                f"{str(path)!r}: format {index.get('format') if isinstance(index, dict) else '?'}"
                f", this version reads {FORMAT}"
            )
        self._runs: list[dict[str, Any]] = index["trajectories"]
        self._members = set(self._npz.files)

    def __len__(self) -> int:
        return len(self._runs)

    def _trajectory(self, i: int) -> Trajectory:
        run = self._runs[i]
        arrays: dict[str, Any] = {}
        for name in _ARRAYS:
            key = _member(i, name)
            if key in self._members:
                a = self._npz[key]
                a.setflags(write=False)
                arrays[name] = a
        scalars = {k: _scalar(k, v) for k, v in run.items()}
        return Trajectory(**arrays, **scalars)

    def close(self) -> None:
        """Release the file."""
        self._npz.close()

    def __enter__(self) -> BatchRecording:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _scalar(name: str, v: Any) -> Any:
    if name == "events":
        return tuple((float(t), int(a), int(b)) for t, a, b in v)
    if isinstance(v, list):
        return tuple(v)
    return v


def load_batch(path: str | os.PathLike[str]) -> BatchRecording:
    """Open a batch streamed by ``simulate_batch(..., stream=path)``."""
    return BatchRecording(path)

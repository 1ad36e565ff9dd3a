"""``diffdrive reproduce``: run every figure job, then write results.json and index.html.

Jobs run in worker processes (``jobs`` at a time). A job that fails is recorded with the
verdict ``error`` and its message; the others still run and everything else is written.
"""

from __future__ import annotations

import json
import os
import time
import traceback
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path
from typing import Any

from ..params import did_you_mean
from ..sim.trajectory import atomic_write_text
from .html import render_index
from .jobs import FigureResult, jobs

__all__ = ["ReproduceError", "ReproduceResult", "json_safe", "reproduce", "run_job"]


class ReproduceError(ValueError):
    """Bad input to :func:`reproduce` (an unknown figure id, a bad job count)."""


@dataclass
class ReproduceResult:
    """What a reproduction wrote."""

    out: Path
    results: dict[str, dict[str, Any]]
    seconds: float

    @property
    def errors(self) -> list[str]:
        """Ids of the jobs that failed."""
        return [k for k, r in self.results.items() if r["verdict"] == "error"]


def run_job(fig_id: str, out: str) -> dict[str, Any]:
    """Run one job by id into ``out``; never raises: a failure becomes an ``error`` result."""
    import warnings

    os.environ.setdefault("MPLBACKEND", "Agg")
    start = time.perf_counter()
    job = jobs()[fig_id]
    try:
        with warnings.catch_warnings():
            # gains outside the stability region are the point of some figures
            warnings.simplefilter("ignore", RuntimeWarning)
            result = job.func(Path(out))
        if not isinstance(result, FigureResult):
            raise TypeError(f"job {fig_id} returned {type(result).__name__}, not FigureResult")
    except Exception as exc:  # one figure's failure must not stop the rest
        tb = traceback.format_exc(limit=6)
        result = FigureResult(
            id=fig_id,
            title=job.title,
            chapter=job.chapter,
            verdict="error",
            explanation=f"{type(exc).__name__}: {exc}\n\n{tb}",
        )
    result.seconds = round(time.perf_counter() - start, 3)
    reasons: dict[str, str] = {}
    data = json_safe(result.to_dict(), reasons)
    if reasons:
        data["null_reasons"] = reasons
    return data


def json_safe(obj: Any, reasons: dict[str, str] | None = None, path: str = "") -> Any:
    """Turn numpy scalars and arrays into plain values, and NaN or infinity into ``None``.

    Strict JSON (RFC 8259) has no NaN or Infinity. Each one replaced is listed in ``reasons``
    (when given) under its key path, e.g. ``{"rows[2].ours": "not a finite number (inf)"}``.
    """
    import math

    import numpy as np

    def at(key: Any) -> str:
        return f"{path}.{key}" if path else str(key)

    if isinstance(obj, dict):
        return {str(k): json_safe(v, reasons, at(k)) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_safe(v, reasons, f"{path}[{i}]") for i, v in enumerate(obj)]
    if isinstance(obj, np.ndarray):
        return json_safe(obj.tolist(), reasons, path)
    if isinstance(obj, np.generic):
        return json_safe(obj.item(), reasons, path)
    if isinstance(obj, float) and not math.isfinite(obj):
        if reasons is not None:
            reasons[path or "(value)"] = f"not a finite number ({obj!r})"
        return None
    return obj


def _written(target: Path, before: dict[Path, int]) -> list[Path]:
    """Files under ``target`` that are new or changed since ``before`` (path -> mtime_ns)."""
    out = []
    for path in sorted(target.rglob("*")):
        try:
            if (
                path.is_file()
                and not path.is_symlink()
                and before.get(path) != path.stat().st_mtime_ns
            ):
                out.append(path)
        except OSError:  # pragma: no cover - removed while we looked
            continue
    return out


def _snapshot(target: Path) -> dict[Path, int]:
    snap = {}
    for path in target.rglob("*"):
        try:
            if path.is_file():
                snap[path] = path.stat().st_mtime_ns
        except OSError:  # pragma: no cover
            continue
    return snap


#: Keys of a figure's result kept out of ``results.json`` (they change from run to run); they
#: are in the folder's ``run.json``.
VOLATILE_KEYS = ("seconds",)


def reproduce(
    out: str | os.PathLike[str] = "out",
    *,
    only: Sequence[str] | None = None,
    n_jobs: int = 1,
    progress: Callable[[str, int, int], None] | None = None,
    force: bool = False,
    command: Sequence[str] | None = None,
) -> ReproduceResult:
    """Regenerate the thesis's figures and tables into ``out``.

    Parameters
    ----------
    out : path
        Output folder; created when missing. Existing files of other figures stay.
    only : list of str, optional
        Figure ids to run (``fig4.16``, ``table4.1``, ...); all when omitted.
    n_jobs : int
        Worker processes, >= 1.
    progress : callable, optional
        ``progress(fig_id, done, total)`` after each job.
    force : bool
        Write into a folder holding another command's output (its files are replaced).
    command : sequence of str, optional
        The command line to record in ``run.json`` (after ``diffdrive``).

    Notes
    -----
    ``results.json`` and ``index.html`` hold no date and no timings, so two reproductions
    are the same byte for byte; ``run.json`` records the wall times, the platform and the
    files written (see :mod:`diffdrive.provenance`). A full reproduction into a folder it
    wrote before removes the files of the earlier one it did not write again; ``only`` keeps
    them (the other figures' files stay).
    """
    from ..provenance import claim, record

    if isinstance(n_jobs, bool) or not isinstance(n_jobs, int) or n_jobs < 1:
        raise ReproduceError(f"--jobs must be a whole number >= 1, got {n_jobs!r}")
    registry = jobs()
    ids = list(registry)
    if only:
        for fig in only:
            if fig not in registry:
                raise ReproduceError(
                    f"unknown figure {fig!r}{did_you_mean(fig, ids)}; known: {', '.join(ids)}"
                )
        ids = [i for i in ids if i in set(only)]
    target = Path(out)
    claim(target, "reproduce", force=force)
    target.mkdir(parents=True, exist_ok=True)
    before = _snapshot(target)
    start = time.perf_counter()
    results: dict[str, dict[str, Any]] = {}
    total = len(ids)
    interrupted = False
    try:
        if n_jobs == 1 or total <= 1:
            for fig in ids:
                results[fig] = run_job(fig, str(target))
                if progress:
                    progress(fig, len(results), total)
        else:
            _run_pool(ids, target, n_jobs, results, progress)
    except KeyboardInterrupt:  # write what finished, mark the rest, then stop
        interrupted = True
        for fig in ids:
            if fig not in results:
                results[fig] = {
                    **FigureResult(
                        id=fig, title=registry[fig].title, chapter=registry[fig].chapter
                    ).to_dict(),
                    "verdict": "interrupted",
                    "explanation": "not run: the reproduction was interrupted (Ctrl-C)",
                }
    ordered = {fig: results[fig] for fig in ids}
    seconds = time.perf_counter() - start
    merged = _merge_previous(target / "results.json", ordered) if only else ordered
    stable = {k: {f: v for f, v in r.items() if f not in VOLATILE_KEYS} for k, r in merged.items()}
    atomic_write_text(target / "results.json", json.dumps(stable, indent=2, allow_nan=False) + "\n")
    atomic_write_text(target / "index.html", render_index(stable))
    argv = ["reproduce", *(["--only", *only] if only else [])] if command is None else command
    record(
        target,
        _written(target, before),
        command=["diffdrive", *argv],
        wall_time=seconds,
        extra={
            "figures": {
                k: {"verdict": r.get("verdict"), "seconds": r.get("seconds")}
                for k, r in ordered.items()
            },
            "interrupted": interrupted,
        },
        keep_earlier=bool(only),
    )
    if interrupted:
        raise KeyboardInterrupt
    return ReproduceResult(out=target, results=ordered, seconds=seconds)


def _run_pool(
    ids: Sequence[str],
    target: Path,
    n_jobs: int,
    results: dict[str, dict[str, Any]],
    progress: Callable[[str, int, int], None] | None,
) -> None:
    """Run the jobs in worker processes; on Ctrl-C, cancel the queue and stop the workers."""
    registry = jobs()
    ctx = get_context("spawn")  # numba's threads and fork do not mix
    pool = ProcessPoolExecutor(max_workers=min(n_jobs, len(ids)), mp_context=ctx)
    try:
        futures = {pool.submit(run_job, fig, str(target)): fig for fig in ids}
        for fut in as_completed(futures):
            fig = futures[fut]
            try:
                results[fig] = fut.result()
            except Exception as exc:  # a crashed worker is one failure
                results[fig] = FigureResult(
                    id=fig,
                    title=registry[fig].title,
                    chapter=registry[fig].chapter,
                    verdict="error",
                    explanation=f"worker failed: {exc}",
                ).to_dict()
            if progress:
                progress(fig, len(results), len(ids))
    except BaseException:
        # leaving the pool as a `with` block would wait for every queued job (a minute)
        workers = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in workers:
            proc.terminate()  # a figure being written is renamed into place or not at all
        raise
    pool.shutdown(wait=True)


def _merge_previous(path: Path, new: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Keep the figures of an earlier full run when only some are redone."""
    try:
        old = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return new
    if not isinstance(old, dict):
        return new
    merged = {**old, **new}
    order = list(jobs())
    return {
        k: merged[k] for k in sorted(merged, key=lambda k: order.index(k) if k in order else 999)
    }

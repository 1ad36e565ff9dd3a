"""The figures and tables of the reproduction, as a registry of jobs.

A job regenerates one thesis figure (or table) into an output folder and returns a
:class:`FigureResult`: the files it wrote, the scenarios and parameters behind it, what the
thesis claims, what we measured, and a verdict. ``diffdrive reproduce`` runs every job (in
parallel), collects the results into ``results.json`` and renders ``index.html``.

Writing a job::

    @figure("fig4.16", "Cartesian stabilisation: xy", chapter=4)
    def fig_4_16(out: Path) -> FigureResult:
        ...  # run scenarios, draw, save out / "fig4.16.png" and .svg
        return FigureResult(id="fig4.16", ..., verdict="agrees")

Jobs are pure functions of their output folder: no shared state, so they can run in
separate processes.
"""

from __future__ import annotations

import functools
import importlib
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

__all__ = [
    "JOB_MODULES",
    "FigureResult",
    "Job",
    "Verdict",
    "figure",
    "jobs",
    "save_figure_files",
]

Verdict = Literal["agrees", "differs", "partly", "new", "error"]

#: Modules whose import registers jobs (each registers its own figures).
JOB_MODULES: tuple[str, ...] = (
    "diffdrive.report.ch4",
    "diffdrive.report.ch5",
    "diffdrive.report.ch6",
)


@dataclass
class FigureResult:
    """What one figure job produced.

    Attributes
    ----------
    id : str
        ``"fig4.16"``, ``"table4.1"``, ...; filled in from the registry when left empty.
    title : str
        One line; from the registry when left empty.
    caption : str
        What the figure shows (our words).
    files : list of str
        Paths relative to the output folder (PNG first, then SVG, ...).
    scenarios : list of str
        Names of the packaged scenarios it ran.
    parameters : dict
        The constants that matter (gains, time step, ...).
    claim : str
        What the thesis says the figure shows.
    measured : dict
        Our numbers (final poses, time to goal, settling times, reached, clearance ...).
    verdict : {"agrees", "differs", "partly", "new", "error"}
        ``new`` for figures beyond the thesis; ``error`` when the job failed.
    explanation : str
        Why we agree or differ.
    """

    id: str = ""
    title: str = ""
    caption: str = ""
    files: list[str] = field(default_factory=list)
    scenarios: list[str] = field(default_factory=list)
    parameters: dict[str, Any] = field(default_factory=dict)
    claim: str = ""
    measured: dict[str, Any] = field(default_factory=dict)
    verdict: Verdict = "new"
    explanation: str = ""
    seconds: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return asdict(self)


@dataclass(frozen=True)
class Job:
    """A registered figure job."""

    id: str
    title: str
    chapter: int
    func: Callable[[Path], FigureResult]


_JOBS: dict[str, Job] = {}


def figure(
    fig_id: str, title: str, *, chapter: int
) -> Callable[[Callable[[Path], FigureResult]], Callable[[Path], FigureResult]]:
    """Register a function ``f(out_dir) -> FigureResult`` as the job for ``fig_id``.

    The job's result gets the registered id and title when it leaves them empty.
    """

    def deco(func: Callable[[Path], FigureResult]) -> Callable[[Path], FigureResult]:
        if fig_id in _JOBS:
            raise ValueError(f"figure job {fig_id!r} is registered twice")

        @functools.wraps(func)
        def job(out: Path) -> FigureResult:
            result = func(out)
            if result.id and result.id != fig_id:
                raise ValueError(f"job {fig_id} returned the result of {result.id}")
            result.id = fig_id
            result.title = result.title or title
            return result

        _JOBS[fig_id] = Job(fig_id, title, chapter, job)
        return job

    return deco


def _sort_key(fig_id: str) -> tuple[int, str, float]:
    kind = 0 if fig_id.startswith("fig") else 1
    digits = fig_id.lstrip("figtable")
    try:
        major, minor = digits.split(".", 1)
        return (int(major), str(kind), float(minor))
    except ValueError:
        return (99, fig_id, 0.0)


def jobs() -> dict[str, Job]:
    """Every registered job, in thesis order (importing the job modules first)."""
    for module in JOB_MODULES:
        importlib.import_module(module)
    return {k: _JOBS[k] for k in sorted(_JOBS, key=_sort_key)}


def save_figure_files(fig: Any, out: Path, stem: str) -> list[str]:
    """Save a matplotlib Figure as ``stem.png`` and ``stem.svg`` in ``out``; return the names."""
    from ..plotting.trajectory import save_figure

    save_figure(fig, out / f"{stem}.png", dpi=110)
    save_figure(fig, out / f"{stem}.svg")
    return [f"{stem}.png", f"{stem}.svg"]

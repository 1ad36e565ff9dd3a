"""The figures and tables of the reproduction, as a registry of jobs.

A job regenerates one thesis figure (or table) into an output folder and returns a
:class:`FigureResult`: the files it wrote, the scenarios and parameters behind it, what the
thesis claims, what we measured, its :class:`Row` table and the figure's verdict.
``diffdrive reproduce`` runs every job (in parallel), collects the results into
``results.json`` and renders ``index.html``; the page and the terminal both draw the tables
from the rows.

Rows and verdicts
-----------------
Each row is one quantity: its unit, the value the thesis gives (or implies), ours, and a
*rule* that judges the two (:data:`ROW_RULES`):

- ``within``: ours agrees when ``|ours - thesis| <= max(tol_abs, tol_rel |thesis|)``;
- ``at_most`` / ``at_least``: the thesis value is a bound (``ours <= thesis + tol_abs`` /
  ``ours >= thesis - tol_abs``);
- ``equals``: a yes/no or a named outcome, agreeing when equal;
- ``info``: a number the thesis gives nothing to compare with; it is not judged.

The figure's verdict follows from its judged rows (:func:`figure_verdict`, stated as
:data:`VERDICT_RULE`): ``agrees`` when every one agrees, ``differs`` when none does,
``partly`` otherwise, ``new`` when no row is judged, ``error`` when the job failed.

Writing a job::

    @figure("fig4.16", "Cartesian stabilisation: xy", chapter=4)
    def fig_4_16(out: Path) -> FigureResult:
        ...  # run scenarios, draw, save out / "fig4.16.png" and .svg
        return FigureResult(
            ...,
            rows=[Row("time to goal", "s", ours=t, thesis=16.0, rule="within", tol_rel=0.1)],
        )

Jobs are pure functions of their output folder: no shared state, so they can run in
separate processes.
"""

from __future__ import annotations

import functools
import importlib
import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

__all__ = [
    "ERRATUM_KINDS",
    "JOB_MODULES",
    "LISTING_SOURCE",
    "ROW_RULES",
    "VERDICT_RULE",
    "Erratum",
    "FigureResult",
    "Job",
    "Row",
    "RowVerdict",
    "Verdict",
    "figure",
    "figure_verdict",
    "jobs",
    "listing_row",
    "save_figure_files",
]

Verdict = Literal["agrees", "differs", "partly", "new", "error"]

#: A row's verdict: ``info`` rows are shown, not judged.
RowVerdict = Literal["agrees", "differs", "info"]

Rule = Literal["within", "at_most", "at_least", "equals", "info"]

#: The row rules and what each one means (shown in the page).
ROW_RULES: dict[str, str] = {
    "within": "agrees when |ours - thesis| <= the tolerance (the larger of its absolute "
    "and relative parts)",
    "at_most": "the thesis value is an upper bound: agrees when ours <= bound + tolerance",
    "at_least": "the thesis value is a lower bound: agrees when ours >= bound - tolerance",
    "equals": "a yes/no or named outcome: agrees when ours is the same",
    "info": "the thesis gives nothing to compare with: shown, not judged",
}

#: How a figure's verdict follows from its rows (shown in the page).
VERDICT_RULE = (
    "A figure agrees when every judged row agrees, differs when none does, and partly agrees "
    "otherwise; a figure with no judged row (beyond the thesis) is new; a job that failed is "
    "an error."
)

#: The ``source`` of rows that set a listing's own run next to ours (see :func:`listing_row`).
LISTING_SOURCE = "listing run"

#: The kinds of erratum: the thesis is wrong, or we depart from it on purpose.
ERRATUM_KINDS: dict[str, str] = {
    "thesis": "the thesis is wrong",
    "departure": "we depart from the thesis",
}

Scalar = float | int | bool | str | None


@dataclass
class Row:
    """One measured quantity of a figure, next to the thesis's value and judged by a rule.

    Attributes
    ----------
    quantity : str
        What is measured, in words (``"settling time (2 % band)"``).
    unit : str
        Its unit (``"s"``, ``"%"``, ``"dB"``, ``"m"``, ``"rad"``, ``"1"`` for a pure number,
        ``"count"``); empty for a yes/no or a named outcome.
    ours : float, int, bool or str
        Our value; None when there is none (a run that never settled), which never agrees.
    thesis : float, int, bool or str, optional
        The value the thesis gives or implies (a bound for ``at_most``/``at_least``).
    rule : {"within", "at_most", "at_least", "equals", "info"}
        How the two are judged (:data:`ROW_RULES`); ``info`` when ``thesis`` is None.
    tol_abs, tol_rel : float
        Tolerances of ``within`` (absolute in ``unit``, relative to ``|thesis|``);
        ``at_most``/``at_least`` use ``tol_abs`` only.
    case : str
        The run or design the row belongs to (``"g = 7.5, z = 1"``); rows of one case are
        grouped.
    source : str
        Where the thesis value comes from (``"Table 4.1"``, ``"eq 4.9 as printed"``).
    note : str
        A short remark shown with the row.
    verdict : {"agrees", "differs", "info"}
        Computed from the rule at construction; not to be passed.
    difference : float, optional
        ``ours - thesis`` for numbers (computed).
    """

    quantity: str
    unit: str
    ours: Scalar
    thesis: Scalar = None
    rule: Rule = "within"
    tol_abs: float = 0.0
    tol_rel: float = 0.0
    case: str = ""
    source: str = ""
    note: str = ""
    verdict: RowVerdict = field(default="info", init=False)
    difference: float | None = field(default=None, init=False)

    def __post_init__(self) -> None:
        if self.rule not in ROW_RULES:
            raise ValueError(f"row {self.quantity!r}: unknown rule {self.rule!r}")
        if self.thesis is None:
            self.rule = "info"
        self.ours = _plain(self.ours)
        self.thesis = _plain(self.thesis)
        if _is_number(self.ours) and _is_number(self.thesis):
            self.difference = float(self.ours) - float(self.thesis)  # type: ignore[arg-type]
        self.verdict = _judge(self)


def _plain(v: Any) -> Scalar:
    """Turn numpy scalars into Python ones and NaN into None."""
    if hasattr(v, "item") and not isinstance(v, str):
        v = v.item()
    if isinstance(v, float) and math.isnan(v):
        return None
    return v


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _judge(row: Row) -> RowVerdict:
    if row.rule == "info":
        return "info"
    ours, thesis = row.ours, row.thesis
    if row.rule == "equals":
        return "agrees" if ours == thesis else "differs"
    if not (_is_number(ours) and _is_number(thesis)):
        return "differs"  # no value (never settled, never reached) or not a number
    a, b = float(ours), float(thesis)  # type: ignore[arg-type]
    if not (math.isfinite(a) and math.isfinite(b)):
        return "differs"
    if row.rule == "within":
        ok = abs(a - b) <= max(row.tol_abs, row.tol_rel * abs(b))
    elif row.rule == "at_most":
        ok = a <= b + row.tol_abs
    else:
        ok = a >= b - row.tol_abs
    return "agrees" if ok else "differs"


def figure_verdict(rows: Iterable[Row | Mapping[str, Any]]) -> Verdict:
    """The figure's verdict from its rows, by :data:`VERDICT_RULE`.

    Examples
    --------
    >>> figure_verdict([Row("a", "s", 1.0, 1.0), Row("b", "s", 2.0, 1.0)])
    'partly'
    >>> figure_verdict([Row("a", "s", 1.0)])
    'new'
    """
    judged = [(r.verdict if isinstance(r, Row) else r.get("verdict", "info")) for r in rows]
    judged = [v for v in judged if v != "info"]
    if not judged:
        return "new"
    if all(v == "agrees" for v in judged):
        return "agrees"
    if not any(v == "agrees" for v in judged):
        return "differs"
    return "partly"


def listing_row(case: str, largest_deviation_m: float | None, tolerance_m: float) -> Row:
    """The row that sets a listing's own run next to ours: their largest distance apart.

    The hook for figures that reproduce a thesis listing run: the listing's path and our law's
    are drawn in the same axes, and this row gives how far apart they get.

    Parameters
    ----------
    case : str
        Which run (``"k_s = 0.5"``).
    largest_deviation_m : float or None
        Largest distance [m] between the two paths.
    tolerance_m : float
        Largest distance [m] that counts as the same path.
    """
    return Row(
        "largest distance from the listing's run",
        "m",
        ours=largest_deviation_m,
        thesis=tolerance_m,
        rule="at_most",
        case=case,
        source=LISTING_SOURCE,
    )


@dataclass
class Erratum:
    """A place where the thesis is wrong, or where we depart from it, found by a figure.

    Attributes
    ----------
    kind : {"thesis", "departure"}
        ``thesis``: the thesis is wrong; ``departure``: we do otherwise on purpose.
    text : str
        One line.
    """

    kind: Literal["thesis", "departure"]
    text: str

    def __post_init__(self) -> None:
        if self.kind not in ERRATUM_KINDS:
            raise ValueError(
                f"erratum kind must be one of {list(ERRATUM_KINDS)}, got {self.kind!r}"
            )


#: Modules whose import registers jobs (each registers its own figures).
JOB_MODULES: tuple[str, ...] = (
    "diffdrive.report.ch4",
    "diffdrive.report.ch5",
    "diffdrive.report.ch6",
    "diffdrive.report.ch6_team",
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
    chapter : int
        The thesis chapter; from the registry.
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
    rows : list of Row
        The figure's table; the verdict follows from it (:func:`figure_verdict`).
    errata : list of Erratum
        Where the thesis is wrong or we depart from it, as this figure found.
    verdict : {"agrees", "differs", "partly", "new", "error"}
        From the rows when there are any (set by the registry); ``error`` when the job failed.
    explanation : str
        Why we agree or differ.
    """

    id: str = ""
    title: str = ""
    chapter: int = 0
    caption: str = ""
    files: list[str] = field(default_factory=list)
    scenarios: list[str] = field(default_factory=list)
    parameters: dict[str, Any] = field(default_factory=dict)
    claim: str = ""
    measured: dict[str, Any] = field(default_factory=dict)
    rows: list[Row] = field(default_factory=list)
    errata: list[Erratum] = field(default_factory=list)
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

    The job's result gets the registered id and title when it leaves them empty, and its
    verdict from its rows (:func:`figure_verdict`) when it has any.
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
            result.chapter = chapter
            if result.rows and result.verdict != "error":
                result.verdict = figure_verdict(result.rows)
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

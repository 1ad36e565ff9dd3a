"""The figures' tables and the summary in the terminal, as the end of ``diffdrive reproduce``.

The same rows as the page (:mod:`diffdrive.report.tables`), drawn as rich tables whose
columns fold long text onto more lines rather than cut it, so that nothing is lost when the
output is piped to a file or a narrow terminal.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .jobs import VERDICT_RULE
from .tables import COLUMNS, errata, row_cells, verdict_counts

__all__ = ["print_results"]

_STYLE = {
    "agrees": "green",
    "differs": "red",
    "partly": "yellow",
    "new": "blue",
    "error": "magenta",
}


def _table(title: str, columns: tuple[str, ...]) -> Any:
    from rich.table import Table

    table = Table(title=title, title_justify="left", show_lines=False, expand=False)
    for col in columns:
        table.add_column(col, overflow="fold")
    return table


def print_results(
    console: Any, results: Mapping[str, Mapping[str, Any]], *, seconds: float | None = None
) -> None:
    """Print every figure's table, then the verdict counts and the errata.

    Parameters
    ----------
    console : rich.console.Console
        Where to print.
    results : mapping
        Figure id to its JSON form (as in ``results.json``).
    seconds : float, optional
        How long the reproduction took [s], for the summary line.
    """
    from rich.text import Text

    for fig_id, r in results.items():
        verdict = str(r.get("verdict", "error"))
        table = _table(f"{fig_id}: {r.get('title', '')} [{verdict}]", COLUMNS)
        case = None
        for row in r.get("rows", []) or []:
            if row.get("case", "") != case:
                case = row.get("case", "")
                if case:
                    table.add_row(Text(str(case), style="bold"), *[""] * (len(COLUMNS) - 1))
            c = row_cells(row)
            quantity = c.quantity + (f" ({c.note})" if c.note else "")
            extra = ", ".join(x for x in (c.criterion, c.source) if x)
            thesis = c.thesis + (f" [{extra}]" if extra else "")
            style = _STYLE.get(c.verdict, "")
            table.add_row(
                quantity, c.unit, thesis, c.ours, c.difference, Text(c.verdict, style=style)
            )
        if verdict == "error":
            first = str(r.get("explanation", "")).splitlines()[:1]
            table.add_row("the job failed", "", "", "", "", Text("error", style="magenta"))
            if first:
                table.caption = first[0]
        console.print(table)
    counts = verdict_counts(results)
    took = f" in {seconds:.1f} s" if seconds is not None else ""
    console.print(f"{len(results)} figures and tables{took}, by verdict:")
    summary = _table("", ("verdict", "figures"))
    for v, n in counts.items():
        summary.add_row(Text(v, style=_STYLE.get(v, "")), str(n))
    console.print(summary)
    console.print(VERDICT_RULE)
    for kind, heading in (
        ("thesis", "Where the thesis is wrong"),
        ("departure", "Where we depart from the thesis"),
    ):
        lines = errata(results).get(kind, [])
        if lines:
            table = _table(heading, ("figure", "erratum"))
            for e in lines:
                table.add_row(e.fig_id, e.text)
            console.print(table)

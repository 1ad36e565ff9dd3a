"""The figures' tables and the summary as text: what the page and the terminal both show.

Everything here works on the JSON form of the results (``results.json``: one dict per
figure, its ``rows`` and ``errata`` as lists of dicts), so that a page rebuilt from an earlier
run and the terminal after a fresh one read the same thing.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .jobs import ERRATUM_KINDS

__all__ = [
    "CHAPTER_TITLES",
    "COLUMNS",
    "VERDICT_ORDER",
    "Cells",
    "ErratumLine",
    "chapter_of",
    "errata",
    "format_number",
    "format_value",
    "row_cells",
    "verdict_counts",
]

#: The table's columns, in order.
COLUMNS: tuple[str, ...] = ("quantity", "unit", "thesis", "ours", "difference", "verdict")

#: Figure verdicts in the order the summary counts them.
VERDICT_ORDER: tuple[str, ...] = ("agrees", "partly", "differs", "new", "error")

#: Chapter headings of the report.
CHAPTER_TITLES: dict[int, str] = {
    4: "Chapter 4: feedback control",
    5: "Chapter 5: obstacle avoidance",
}

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def format_number(v: float, digits: int = 4) -> str:
    """A number to ``digits`` significant figures, in plain or ``a × 10ⁿ`` notation.

    Examples
    --------
    >>> format_number(38.880464358458845)
    '38.88'
    >>> format_number(24750.0)
    '24750'
    >>> format_number(1.04e-4)
    '1.040 × 10⁻⁴'
    >>> format_number(-0.5)
    '-0.5'
    """
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "∞" if v > 0 else "-∞"
    if v == 0:
        return "0"
    exponent = math.floor(math.log10(abs(v)))
    if exponent < -3 or exponent >= 6:
        mantissa = v / 10.0**exponent
        if round(abs(mantissa), digits - 1) >= 10.0:  # 9.9996 rounds up to 10.00
            mantissa, exponent = mantissa / 10.0, exponent + 1
        return f"{mantissa:.{digits - 1}f} × 10{str(exponent).translate(_SUPERSCRIPT)}"
    decimals = max(0, digits - 1 - exponent)
    text = f"{round(v, decimals):.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def format_value(v: Any) -> str:
    """A row's value as text: numbers to 4 significant figures, yes/no, a dash for none."""
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return format_number(v)
    if v in ("nan", "inf", "-inf"):  # what json_safe makes of non-finite floats
        return format_number(float(v))
    return str(v)


def _signed(v: float) -> str:
    text = format_number(v, 3)
    return text if text.startswith("-") or text == "0" else "+" + text


def _tolerance(row: Mapping[str, Any]) -> str:
    rule = row.get("rule", "info")
    tol_abs, tol_rel = float(row.get("tol_abs", 0.0)), float(row.get("tol_rel", 0.0))
    if rule == "within":
        parts = []
        if tol_rel:
            parts.append(f"{format_number(100 * tol_rel, 3)} %")
        if tol_abs and (not tol_rel or tol_abs > 1e-6):
            parts.append(format_number(tol_abs, 3))
        return "± " + " or ".join(parts) if parts else "exactly"
    if rule in ("at_most", "at_least") and tol_abs:
        return f"tolerance {format_number(tol_abs, 3)}"
    return ""


@dataclass(frozen=True)
class Cells:
    """One row as text, ready for a table."""

    quantity: str
    unit: str
    thesis: str
    ours: str
    difference: str
    verdict: str
    source: str
    criterion: str
    note: str

    def columns(self) -> tuple[str, ...]:
        """The :data:`COLUMNS` values, in order."""
        return (self.quantity, self.unit, self.thesis, self.ours, self.difference, self.verdict)


def row_cells(row: Mapping[str, Any]) -> Cells:
    """The text of one row (the JSON form of a :class:`~diffdrive.report.jobs.Row`).

    The thesis cell gives the bound sign of ``at_most`` / ``at_least`` rows (``≤ 0.1``); the
    difference is ``ours - thesis`` with its sign, and relative to the thesis value when that
    is not zero; ``info`` rows have no thesis value, difference or verdict.
    """
    rule = row.get("rule", "info")
    thesis = row.get("thesis")
    text = format_value(thesis) if rule != "info" else "—"
    if rule == "at_most":
        text = "≤ " + text
    elif rule == "at_least":
        text = "≥ " + text
    diff = row.get("difference")
    if rule == "info" or diff is None:
        difference = "—"
    else:
        difference = _signed(float(diff))
        if isinstance(thesis, int | float) and not isinstance(thesis, bool) and thesis != 0:
            difference += f" ({_signed(100.0 * float(diff) / abs(float(thesis)))} %)"
    verdict = row.get("verdict", "info")
    return Cells(
        quantity=str(row.get("quantity", "")),
        unit=str(row.get("unit", "")) or "—",
        thesis=text,
        ours=format_value(row.get("ours")),
        difference=difference,
        verdict="—" if verdict == "info" else str(verdict),
        source=str(row.get("source", "")),
        criterion=_tolerance(row),
        note=str(row.get("note", "")),
    )


def chapter_of(fig_id: str, result: Mapping[str, Any]) -> int:
    """The chapter of a figure: recorded by its job, else read from its id (``fig4.3`` -> 4)."""
    chapter = result.get("chapter")
    if isinstance(chapter, int) and chapter > 0:
        return chapter
    digits = fig_id.lstrip("figtable").split(".", 1)[0]
    return int(digits) if digits.isdigit() else 0


def verdict_counts(results: Mapping[str, Mapping[str, Any]]) -> dict[str, int]:
    """How many figures have each verdict, in :data:`VERDICT_ORDER` (zero counts left out)."""
    counts = dict.fromkeys(VERDICT_ORDER, 0)
    for r in results.values():
        v = str(r.get("verdict", "error"))
        counts[v] = counts.get(v, 0) + 1
    return {k: n for k, n in counts.items() if n}


@dataclass(frozen=True)
class ErratumLine:
    """One line of the errata list: its kind, text and the figure that found it."""

    kind: str
    text: str
    fig_id: str


def errata(results: Mapping[str, Mapping[str, Any]]) -> dict[str, list[ErratumLine]]:
    """Every figure's errata, grouped by kind (:data:`~diffdrive.report.jobs.ERRATUM_KINDS`)."""
    out: dict[str, list[ErratumLine]] = {k: [] for k in ERRATUM_KINDS}
    for fig_id, r in results.items():
        for e in r.get("errata", []) or []:
            kind = str(e.get("kind", "thesis"))
            out.setdefault(kind, []).append(ErratumLine(kind, str(e.get("text", "")), fig_id))
    return out

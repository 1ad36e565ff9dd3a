"""The pages of the site generated from the code, written before each build (``conf.py``).

``scenarios.md`` includes ``_generated/scenario-reference.md`` (the tables of
:func:`diffdrive.scenarios.reference.scenario_reference`, headings one level up) and ``cli.md``
includes ``_generated/cli-help.md`` (each command's ``--help``).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

__all__ = ["generate"]


def generate(out: Path) -> None:
    """Write the generated pages (``scenario-reference.md``, ``cli-help.md``) into ``out``."""
    out.mkdir(exist_ok=True)
    from diffdrive.scenarios.reference import scenario_reference

    # included by scenarios.md: the reference's headings start at ###; on its page at ##
    ref = re.sub(r"^#(#+) ", r"\1 ", scenario_reference(), flags=re.MULTILINE)
    _write(out / "scenario-reference.md", ref)

    from diffdrive.cli import _build_parser

    # included by cli.md under its "Each command's help" heading
    os.environ["COLUMNS"] = "92"
    parser = _build_parser()
    parser.prog = "diffdrive"
    lines = ["```text", parser.format_help().rstrip(), "```", ""]
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    for name, p in sub.choices.items():
        p.prog = f"diffdrive {name}"
        lines += [f"### `diffdrive {name}`", "", "```text", p.format_help().rstrip(), "```", ""]
    _write(out / "cli-help.md", "\n".join(lines))


def _write(path: Path, text: str) -> None:
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")

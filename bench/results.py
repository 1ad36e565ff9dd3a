"""Recording a benchmark's section of ``bench/RESULTS.md``.

Each benchmark owns one section between ``<!-- NAME -->`` and ``<!-- /NAME -->``; writing
replaces that section (or appends it) and leaves the others alone.
"""

from __future__ import annotations

import os
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "RESULTS.md"


def write_section(name: str, text: str, path: Path = RESULTS) -> None:
    """Replace section ``name`` of ``path`` with ``text`` (atomically), or append it."""
    begin, end = f"<!-- {name} -->", f"<!-- /{name} -->"
    block = f"{begin}\n{text.strip(chr(10))}\n{end}"
    old = path.read_text() if path.exists() else "# Benchmark results\n"
    i, j = old.find(begin), old.find(end)
    if i >= 0 and j > i:
        new = old[:i] + block + old[j + len(end) :]
    else:
        new = old.rstrip("\n") + "\n\n" + block + "\n"
    tmp = path.with_suffix(".md.tmp")
    tmp.write_text(new)
    os.replace(tmp, path)

"""How long ``diffdrive reproduce`` takes: cold (empty numba cache) and warm, 2 jobs.

Target (issue 5): the full reproduction in under 60 s on a 2-core machine. The baseline of
the same run is one ``diffdrive run go-to-point`` (process start, imports, one simulation,
warm cache), so the ratio says how many such runs the whole report costs.

Then a fresh install as ``make demo`` leaves it (issue 14): ``diffdrive compile --jobs 2``
into another empty cache, and after it the first and second ``diffdrive run go-to-point
--no-plot`` (targets 3 s and 1 s) and the first ``diffdrive reproduce --jobs 2`` (target
30 s).

Usage: ``python bench/bench_reproduce.py [--write]``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

from results import write_section

HERE = Path(__file__).resolve().parent
SECTION = "bench_reproduce"
EXE = [sys.executable, "-m", "diffdrive.cli"]


def timed(cmd: list[str], env: dict[str, str]) -> float:
    start = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return time.perf_counter() - start


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="record the result in RESULTS.md")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        cache = Path(tmp) / "numba-cache"
        env = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "MPLBACKEND": "Agg"}
        out = Path(tmp) / "report"
        cold = timed([*EXE, "reproduce", "--out", str(out), "--jobs", "2", "--quiet"], env)
        warm = timed([*EXE, "reproduce", "--out", str(out), "--jobs", "2", "--quiet"], env)
        runs = [
            timed([*EXE, "run", "go-to-point", "--no-plot", "--quiet", "--out", f"{tmp}/r"], env)
            for _ in range(3)
        ]
        base = min(runs)
        results = json.loads((out / "results.json").read_text())
        # a fresh install: compile ahead of time into an empty cache, then run
        env2 = {**env, "NUMBA_CACHE_DIR": str(Path(tmp) / "numba-cache-2")}
        compiled = timed([*EXE, "compile", "--jobs", "2", "--quiet"], env2)
        first, second = (
            timed([*EXE, "run", "go-to-point", "--no-plot", "--quiet", "--force", "--out", r], env2)
            for r in (f"{tmp}/r2", f"{tmp}/r2")
        )
        out2 = Path(tmp) / "report-2"
        after = timed([*EXE, "reproduce", "--out", str(out2), "--jobs", "2", "--quiet"], env2)
    errors = [k for k, v in results.items() if v["verdict"] == "error"]
    ok = warm < 60.0 and cold < 60.0 and not errors
    ok = ok and first <= 3.0 and second <= 1.0 and after <= 30.0

    def met(value: float, target: float) -> str:
        return f"<= {target:g} s: {'met' if value <= target else 'missed'}"

    cpu = next(
        (
            ln.split(":", 1)[1].strip()
            for ln in Path("/proc/cpuinfo").read_text().splitlines()
            if ln.startswith("model name")
        ),
        "unknown CPU",
    )
    text = "\n".join(
        [
            "## Reproduction (`diffdrive reproduce --jobs 2`)",
            "",
            f"{datetime.now(UTC):%Y-%m-%d %H:%M} UTC, {os.cpu_count()} cores, {cpu}.",
            "",
            "| run | wall [s] | vs one `diffdrive run` | target |",
            "| --- | ---: | ---: | --- |",
            f"| cold (empty numba cache: every kernel compiled) | {cold:.1f} | {cold / base:.0f}x "
            f"| < 60 s: {'met' if cold < 60 else 'missed'} |",
            f"| warm | {warm:.1f} | {warm / base:.0f}x "
            f"| < 60 s: {'met' if warm < 60 else 'missed'} |",
            f"| baseline: `diffdrive run go-to-point --no-plot` (best of 3) | {base:.2f} | 1x | |",
            "",
            f"{len(results)} figures and tables, {len(errors)} failed.",
            "",
            "A fresh install as `make demo` leaves it (issue 14): `diffdrive compile --jobs 2` "
            "into another empty cache, then:",
            "",
            "| run | wall [s] | target |",
            "| --- | ---: | --- |",
            f"| `diffdrive compile --jobs 2` (empty cache) | {compiled:.1f} | |",
            f"| first `diffdrive run go-to-point --no-plot` after it | {first:.2f} "
            f"| {met(first, 3.0)} |",
            f"| second | {second:.2f} | {met(second, 1.0)} |",
            f"| first `diffdrive reproduce --jobs 2` after it | {after:.1f} | {met(after, 30.0)} |",
            "",
            "Command: `python bench/bench_reproduce.py --write`.",
        ]
    )
    print(text)
    if args.write:
        write_section(SECTION, text)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

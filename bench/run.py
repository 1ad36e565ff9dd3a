"""Run every ``bench/bench_*.py`` in turn (``make bench``).

Usage: ``python bench/run.py [--no-write] [NAME ...]``. Each script runs in its own process
with this interpreter and ``--write``, so it records its section of ``bench/RESULTS.md``
(``--no-write`` only prints). NAMEs (``sim``, ``bench_world``, ...) pick scripts; the default
is all of them. The exit status is 1 when any script fails.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Run the benchmarks in bench/.")
    ap.add_argument("names", nargs="*", help="scripts to run (default: every bench_*.py)")
    ap.add_argument("--no-write", action="store_true", help="do not update bench/RESULTS.md")
    args = ap.parse_args(argv)
    scripts = sorted(HERE.glob("bench_*.py"))
    if args.names:
        wanted = {n.removesuffix(".py").removeprefix("bench_") for n in args.names}
        unknown = wanted - {s.stem.removeprefix("bench_") for s in scripts}
        if unknown:
            known = ", ".join(s.stem for s in scripts)
            print(f"run.py: no benchmark named {', '.join(sorted(unknown))}; have: {known}")
            return 2
        scripts = [s for s in scripts if s.stem.removeprefix("bench_") in wanted]
    if not scripts:
        print("run.py: no bench/bench_*.py found")
        return 1
    failed = []
    summary = []
    for script in scripts:
        cmd = [sys.executable, str(script)] + ([] if args.no_write else ["--write"])
        print(f"=== {script.name}", flush=True)
        t0 = time.perf_counter()
        rc = subprocess.run(cmd, cwd=HERE.parent, check=False).returncode
        seconds = time.perf_counter() - t0
        summary.append(
            f"{script.name}: {'ok' if rc == 0 else f'FAILED (exit {rc})'} [{seconds:.0f} s]"
        )
        if rc != 0:
            failed.append(script.name)
        print(flush=True)
    print("=== summary")
    print("\n".join(summary))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

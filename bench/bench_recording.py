"""What recording a batch costs: peak memory against the recorded data, time against no record.

Each case runs in a fresh process (so that its peak resident memory is its own): the same
batch of go-to-point robots, recorded in memory, streamed to an ``.npz`` file, and not
recorded, after a warm-up batch of 300 (compilation and thread start excluded). The data is
what the results hold: rows x columns x 8 bytes. Peak memory is the process's peak resident
size over its size just before the timed batch. Targets (issue 14): peak <= 1.3x the data,
time <= 1.5x the unrecorded time (both in the same run, CPU seconds of the process, which
other work on the machine inflates less than the wall clock).

Usage: ``python bench/bench_recording.py [--robots N] [--write]``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from results import write_section  # noqa: E402

TARGET_MEMORY = 1.3
TARGET_TIME = 1.5

CHILD = r"""
import json, os, resource, sys, time
from diffdrive.scenarios.loader import load_scenario
from diffdrive.sim import simulate_batch

n, mode, path = int(sys.argv[1]), sys.argv[2], sys.argv[3]
sc = load_scenario("go-to-point", ["simulation.duration=10", "simulation.record_dt=0.01",
                                   "simulation.stop_at_goal=false"])
scs = [sc.replace(start=(0.0, 0.0, 1e-4 * i)) for i in range(n)]
simulate_batch(scs[:300], record=mode != "none")
simulate_batch(scs[:300], record=False)


def resident():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


start = max(resident(), resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)
t, c = time.perf_counter(), time.process_time()
if mode == "memory":
    out = simulate_batch(scs)
elif mode == "stream":
    out = simulate_batch(scs, stream=path)
else:
    out = simulate_batch(scs, record=False)
wall, cpu = time.perf_counter() - t, time.process_time() - c
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
rows = sum(len(tr.time) for tr in out) if mode != "none" else 0
cols = 14
print(json.dumps({"wall": wall, "cpu": cpu, "peak": peak - start, "data": rows * cols * 8,
                  "rows": rows, "file": os.path.getsize(path) if mode == "stream" else 0}))
"""


def run_case(n: int, mode: str) -> dict[str, float]:
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "runs.npz")
        out = subprocess.run(
            [sys.executable, "-c", CHILD, str(n), mode, path],
            check=True,
            capture_output=True,
            text=True,
        )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--robots", type=int, default=10_000)
    ap.add_argument("--write", action="store_true", help="record bench/RESULTS.md")
    args = ap.parse_args()
    load0 = os.getloadavg()
    none = run_case(args.robots, "none")
    mem = run_case(args.robots, "memory")
    disk = run_case(args.robots, "stream")
    load1 = os.getloadavg()
    now = time.gmtime()
    rows = []
    verdicts = []
    for name, r in (("in memory", mem), ("streamed to .npz", disk)):
        m = r["peak"] / r["data"]
        tc = r["cpu"] / none["cpu"]
        tw = r["wall"] / none["wall"]
        if name == "in memory":  # the targets; streaming's numbers are for information
            verdicts.append(m <= TARGET_MEMORY and tc <= TARGET_TIME)
        rows.append(
            f"| {name} | {r['data'] / 1e9:.3f} | {r['peak'] / 1e9:.3f} | {m:.2f} | "
            f"{r['cpu']:.2f} | {tc:.2f} | {r['wall']:.2f} | {tw:.2f} | "
            f"{(r['file'] / 1e9):.3f} |"
        )
    text = "\n".join(
        [
            "## Recording a batch (`bench/bench_recording.py`)",
            "",
            f"Machine: {platform.machine()}, `nproc` = {os.cpu_count()}; Python "
            f"{platform.python_version()}. Date: {time.strftime('%Y-%m-%d %H:%M UTC', now)}. "
            f"Load average at the start: {' '.join(f'{x:.2f}' for x in load0)}, at the end: "
            f"{' '.join(f'{x:.2f}' for x in load1)}.",
            "",
            f"{args.robots:,} go-to-point robots, 10 s at dt = 1 ms recorded every 10 ms "
            f"({mem['rows']:,} rows of 14 columns), one process per case after a warm-up batch. "
            f"Not recorded: {none['cpu']:.2f} CPU s ({none['wall']:.2f} s wall). Peak: the "
            "process's peak resident memory over its size before the batch. Targets: peak <= "
            f"{TARGET_MEMORY}x the data in memory, CPU time <= {TARGET_TIME}x the unrecorded run.",
            "",
            "| recording | data [GB] | peak [GB] | peak / data | CPU [s] | / unrecorded | "
            "wall [s] | / unrecorded | file [GB] |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
            *rows,
            "",
            f"Result (in memory): {'pass' if all(verdicts) else 'FAIL'}. Streaming keeps one chunk "
            "of robots in memory and writes the file (zip members with their CRC) as it goes; "
            "its time is for information.",
        ]
    )
    print(text)
    if args.write:
        write_section("bench_recording", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

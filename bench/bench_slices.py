"""What running the compiled loop in slices (so that Ctrl-C is honoured) costs.

The same runs go through the law's loop copy whole (``Loop.run_one`` / ``Loop.run_batch``) and in
slices (``sim.slices``), alternating, best of several rounds; the ratio is sliced / whole
wall time, and the results are checked equal bit for bit.

    python bench/bench_slices.py            # print the table
    python bench/bench_slices.py --write    # also record it in bench/RESULTS.md
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import RESULTS, write_section

from diffdrive.controllers import make_controller
from diffdrive.sim import Scenario, SimConfig, simulate, simulate_batch

_SIM = sys.modules["diffdrive.sim.simulate"]


def _whole_one(loop, st, p, *rest):
    """The law's loop copy run whole (``run_one``), in place of the sliced run."""
    return loop.run_one(st, p, 1, *rest)


def _whole_batch(loop, *rest):
    """The law's loop copy run whole (``run_batch``), in place of the sliced batch."""
    return loop.run_batch(*rest)


def _timed(fn, whole: bool) -> tuple[float, object]:
    saved = _SIM.run_one_sliced, _SIM.run_batch_sliced
    if whole:
        _SIM.run_one_sliced, _SIM.run_batch_sliced = _whole_one, _whole_batch
    try:
        t0 = time.perf_counter()
        out = fn()
        return time.perf_counter() - t0, out
    finally:
        _SIM.run_one_sliced, _SIM.run_batch_sliced = saved


def run(rounds: int = 5) -> str:
    ctrl = make_controller("cartesian", k_s=0.4, k_theta=0.5)
    sim = SimConfig(dt=0.001, duration=1000.0, stop_at_goal=False, record_dt=1.0)
    one = Scenario(ctrl, goal=(1.0, 1.0), sim=sim)
    batch_sim = SimConfig(dt=0.001, duration=10.0, stop_at_goal=False, record_dt=0.1)
    many = [
        Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5), goal=(g, 1.0), sim=batch_sim)
        for g in np.linspace(0.5, 2.0, 1000)
    ]
    cases = {
        "one robot, 10^6 steps": lambda: [simulate(one)],
        "batch 1,000 x 10^4 steps": lambda: simulate_batch(many),
    }
    rows = []
    for name, fn in cases.items():
        _timed(fn, True)  # compile both first
        _timed(fn, False)
        whole, sliced = [], []
        for _ in range(rounds):
            tw, a = _timed(fn, True)
            ts, b = _timed(fn, False)
            whole.append(tw)
            sliced.append(ts)
        same = all(
            np.array_equal(x.to_array(), y.to_array()) and x.summary() == y.summary()
            for x, y in zip(a, b, strict=True)  # type: ignore[call-overload]
        )
        bw, bs = min(whole), min(sliced)
        rows.append(
            f"| {name} | {bw:.4f} | {bs:.4f} | {bs / bw:.3f} | "
            f"{np.median(sliced) / np.median(whole):.3f} | {'yes' if same else 'NO'} |"
        )
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    return "\n".join(
        [
            "## The loop in slices (`bench/bench_slices.py`)",
            "",
            f"Machine: {platform.processor() or platform.machine()}, `nproc` = {os.cpu_count()};"
            f" Python {platform.python_version()}. Best of {rounds} alternating rounds after "
            f"compilation; load average at the end: {load}.",
            "",
            "| case | whole [s] | sliced [s] | ratio | median ratio | bit-identical |",
            "|---|---:|---:|---:|---:|---|",
            *rows,
            "",
            "Slices aim at 0.05 s of wall time (a single run) and 0.15 s (a batch: each slice"
            " starts the parallel threads again), so Ctrl-C is honoured within about that.",
        ]
    )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="record the table in RESULTS.md")
    args = parser.parse_args()
    table = run()
    print(table)
    if args.write:
        write_section("bench_slices", table)
        print(f"\nwrote {RESULTS}")

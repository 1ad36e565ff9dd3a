"""Estimation benchmarks: the cost of a pose filter in the simulator's loop (issue 18).

Each case times the same run twice (CPU time), alternating in rounds: without a filter
(feedback on the truth) and with the filter stepping at every control sample (feedback on
its estimate). Both run the cartesian go-to-point law of ``bench_sim.py`` with
``stop_at_goal=False`` and ``record=False`` for 100,000 plant steps of 1 ms. The ratio of
the two best times is the filter's cost in the loop; the target is <= 2x at the 50 ms
control period the packaged estimation scenarios use (the thesis firmware samples every
100 ms). The other periods show how the ratio scales: the filter's cost is per control
sample, the loop's per plant step.

Also timed alone, in a compiled loop: one filter step (predict, measure, update) [ns].

Usage: ``python bench/bench_estimation.py [--rounds N] [--write]``
"""

from __future__ import annotations

import argparse
import datetime as _dt
import os
import platform
import sys
import time
from collections.abc import Callable
from typing import Any

import numba
import numpy as np
from numba import njit
from results import write_section

from diffdrive.controllers import make_controller
from diffdrive.estimation import EKF, BeaconMap, BeaconSensor, Estimation, ParticleFilter
from diffdrive.estimation import filters as F
from diffdrive.robot import Robot
from diffdrive.sim import Scenario, SimConfig, simulate

SECTION = "bench_estimation"
STEPS = 100_000
DT = 0.001
BEACONS = BeaconMap(((-1.6, -0.9), (1.6, -0.9), (1.6, 0.9), (-1.6, 0.9)))
RANGE_BEARING = BeaconSensor("range_bearing", range_std=0.02, bearing_std=0.02)
RANGE_ONLY = BeaconSensor("range", range_std=0.03)
TARGET = 2.0


def scenario(period: float | None, est: Any, sensor: BeaconSensor) -> Scenario:
    estimation = None if est is None else Estimation(est, BEACONS, sensor)
    return Scenario(
        make_controller("cartesian", k_s=0.4, k_theta=0.5),
        start=(0.0, 0.0, 0.0),
        goal=(1.0, 1.0),
        sim=SimConfig(
            dt=DT,
            duration=STEPS * DT,
            control_period=period,
            stop_at_goal=False,
            feedback="truth" if est is None else "estimate",
        ),
        estimation=estimation,
    )


def best_pair(a: Callable[[], Any], b: Callable[[], Any], rounds: int) -> tuple[float, float]:
    a()
    b()
    ta, tb = [], []
    for _ in range(rounds):
        for fn, out in ((a, ta), (b, tb)):
            t0 = time.process_time()
            fn()
            out.append(time.process_time() - t0)
    return min(ta), min(tb)


@njit(cache=True)
def _filter_loop(x, p, n):  # pragma: no cover - compiled
    for k in range(n):
        F.estimator_step(x, p, 3.0, 4.0, 0.1, 0.2, 0.3, np.uint64(5), k * 50)


def filter_step_ns(est: Any, sensor: BeaconSensor, n: int) -> float:
    e = Estimation(est, BEACONS, sensor)
    p = e.pack(Robot(), (0.1, 0.2, 0.3))
    x = np.zeros(e.state_size)
    F.estimator_init(x, p, np.uint64(1))
    _filter_loop(x, p, 10)
    best = np.inf
    for _ in range(5):
        t0 = time.process_time()
        _filter_loop(x, p, n)
        best = min(best, time.process_time() - t0)
    return best / n * 1e9


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--write", action="store_true", help="record in bench/RESULTS.md")
    args = ap.parse_args(argv)
    load0 = " ".join(f"{v:.2f}" for v in os.getloadavg())
    cases = [
        ("EKF, 4 range-bearing beacons", 0.05, EKF(), RANGE_BEARING, TARGET),
        ("EKF, 4 range-bearing beacons", 0.1, EKF(), RANGE_BEARING, None),
        ("EKF, 4 range-bearing beacons", 0.01, EKF(), RANGE_BEARING, None),
        ("EKF, 4 range-bearing beacons", None, EKF(), RANGE_BEARING, None),
        ("EKF, 4 range-only beacons", 0.05, EKF(), RANGE_ONLY, None),
        ("PF 500 particles, 4 range-only", 0.05, ParticleFilter(particles=500), RANGE_ONLY, None),
    ]
    rows = []
    ok = True
    for name, period, est, sensor, target in cases:
        without = scenario(period, None, sensor)
        with_f = scenario(period, est, sensor)
        t0, t1 = best_pair(
            lambda s=without: simulate(s, record=False),
            lambda s=with_f: simulate(s, record=False),
            args.rounds,
        )
        ratio = t1 / t0
        verdict = "-"
        if target is not None:
            verdict = "pass" if ratio <= target else "FAIL"
            ok = ok and ratio <= target
        per = "every step" if period is None else f"{period * 1000:g} ms"
        rows.append(
            f"| {name} | {per} | {t0 / STEPS * 1e9:.1f} | {t1 / STEPS * 1e9:.1f} | "
            f"{ratio:.2f}x | {'-' if target is None else f'<= {target:g}x'} | {verdict} |"
        )
        print(rows[-1], flush=True)
    alone = [
        ("EKF, 4 range-bearing beacons", filter_step_ns(EKF(), RANGE_BEARING, 200_000)),
        ("EKF, 4 range-only beacons", filter_step_ns(EKF(), RANGE_ONLY, 200_000)),
        (
            "PF 500 particles, 4 range-only",
            filter_step_ns(ParticleFilter(particles=500), RANGE_ONLY, 2_000),
        ),
    ]
    load1 = " ".join(f"{v:.2f}" for v in os.getloadavg())
    info = (
        f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs "
        f"(numba threads: {numba.get_num_threads()}); Python {platform.python_version()}, "
        f"numba {numba.__version__}, numpy {np.__version__}. "
        f"Date: {_dt.datetime.now(_dt.UTC).strftime('%Y-%m-%d %H:%M UTC')}. "
        f"Load average at the start: {load0}, at the end: {load1}."
    )
    text = "\n".join(
        [
            "## Pose filters in the loop (`bench/bench_estimation.py`)",
            "",
            info,
            "",
            "Cartesian go-to-point, 100,000 plant steps of 1 ms, `stop_at_goal=False`, "
            "`record=False`; the same run without a filter (feedback on the truth) and with "
            "one (feedback on its estimate), alternated over "
            f"{args.rounds} rounds, best CPU times (process time: the machine is shared, and "
            "CPU time is what the other work on it disturbs least). Beacons at the corners "
            "of a 3.2 m x 1.8 m box, all in view. Time per plant step [ns]:",
            "",
            "| filter | control period | without [ns/step] | with [ns/step] | ratio | target "
            "| result |",
            "|---|---|---:|---:|---:|---|---|",
            *rows,
            "",
            "One filter step alone (predict on a sample's ticks, measure the beacons, update), "
            "in a compiled loop [ns of CPU time]: "
            + "; ".join(f"{n} {v:,.0f}" for n, v in alone)
            + ".",
            "",
            "The filter runs once per control sample and the loop's cost is per plant step, "
            "so the ratio falls as the control period grows: at 50 ms (the packaged "
            "estimation scenarios) and 100 ms (the thesis firmware) a filter step is spread "
            "over 50 or 100 plant steps; with the controller and the filter at every plant "
            "step it is not.",
        ]
    )
    print(text)
    if args.write:
        write_section(SECTION, text)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

"""Batches against a plain numpy vectorised loop of the same law (issue 14, target 3).

The law and robots of ``bench_sim.py``'s batch case (the cartesian go-to-point law on the
kinematic unicycle, Euler, dt = 1 ms, 1,000 steps, robot ``i`` starting at
``batch_start(i)``), run three ways in one process:

- numpy: one array per state variable, the law and the Euler step as whole-array
  operations, the way a numpy user would write it for N robots at once;
- ``simulate_batch`` with the scenarios built beforehand ("pre-built");
- ``simulate_batch`` end to end: building the ``Scenario`` objects included.

Ratio = numpy time / our time (>= 1.0 is the target, end to end). Also the fixed cost of a
100-robot call: the time of a 1-step call of 100 robots over that of a 1,000-step call.
Best of the rounds, wall clock; the machine is shared, so the ratio is the number to read.

Usage: ``python bench/bench_batch.py [--rounds N] [--write]``.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from bench_sim import (  # noqa: E402
    DT,
    GOAL,
    K_S,
    K_THETA,
    SINGULAR_RADIUS,
    batch_start,
    best_of,
    compile_c_loop,
    run_c_loop,
)
from results import write_section  # noqa: E402

from diffdrive.controllers import make_controller  # noqa: E402
from diffdrive.robot import Robot  # noqa: E402
from diffdrive.sim import BatchResult, Scenario, SimConfig, simulate_batch  # noqa: E402

STEPS = 1_000
SIZES = (10_000, 100_000)
TARGET = 1.0
TARGET_FIXED = 0.10


def numpy_batch(n: int, steps: int) -> np.ndarray:
    """The law for ``n`` robots at once in numpy; returns the final poses ``(n, 3)``."""
    i = np.arange(n, dtype=float)
    x, y, th = 0.001 * i, -0.0005 * i, 0.0001 * i
    gx, gy = GOAL
    for _ in range(steps):
        ex, ey = gx - x, gy - y
        d = np.sqrt(ex * ex + ey * ey)
        a = np.arctan2(ey, ex) - th
        e = a - 2.0 * math.pi * np.floor((a + math.pi) / (2.0 * math.pi))
        e = np.where(e <= -math.pi, e + 2.0 * math.pi, e)
        near = d <= SINGULAR_RADIUS
        v = np.where(near, 0.0, K_S * d * np.cos(e))  # at rest near the goal, as the law
        om = np.where(near, 0.0, K_THETA * e)
        x = x + v * DT * np.cos(th)
        y = y + v * DT * np.sin(th)
        th = th + om * DT
    return np.stack([x, y, th], axis=1)


def build(n: int, steps: int) -> list[Scenario]:
    controller = make_controller("cartesian", k_s=K_S, k_theta=K_THETA)
    cfg = SimConfig(dt=DT, duration=steps * DT, stop_at_goal=False)
    robot = Robot(max_wheel_speed=math.inf)  # the ideal unicycle numpy's loop is
    return [
        Scenario(controller, start=batch_start(i), goal=GOAL, sim=cfg, robot=robot)
        for i in range(n)
    ]


def arrays(n: int, steps: int) -> BatchResult:
    """The same robots stated as arrays: one scenario and the robots' starts (end to end)."""
    controller = make_controller("cartesian", k_s=K_S, k_theta=K_THETA)
    cfg = SimConfig(dt=DT, duration=steps * DT, stop_at_goal=False)
    sc = Scenario(controller, goal=GOAL, sim=cfg, robot=Robot(max_wheel_speed=math.inf))
    i = np.arange(n, dtype=float)
    starts = np.stack([0.001 * i, -0.0005 * i, 0.0001 * i], axis=1)  # batch_start(i)
    return simulate_batch(sc, starts=starts, record=False)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--write", action="store_true", help="record bench/RESULTS.md")
    args = ap.parse_args()
    load0 = os.getloadavg()
    exe = compile_c_loop()
    simulate_batch(build(64, 10), record=False)  # compile, start the threads
    arrays(64, 10)
    rows, verdicts, notes = [], [], []
    for n in SIZES:
        rounds = args.rounds if n <= 10_000 else 1
        t_np, poses = best_of(lambda n=n: numpy_batch(n, STEPS), rounds)
        t_c = min(run_c_loop(exe, n, STEPS, 1)["seconds"] for _ in range(rounds))
        t_arr, res = best_of(lambda n=n: arrays(n, STEPS), rounds)
        scs = build(n, STEPS)
        t_pre, trajs = best_of(lambda scs=scs: simulate_batch(scs, record=False), rounds)
        t_all, _ = best_of(lambda n=n: simulate_batch(build(n, STEPS), record=False), rounds)
        del scs
        err = max(
            math.hypot(trajs[k].final_pose[0] - poses[k, 0], trajs[k].final_pose[1] - poses[k, 1])
            for k in (0, n // 2, n - 1)
        )
        same = bool(np.array_equal(res.final_pose, [t.final_pose for t in trajs]))
        notes.append(
            f"{n:,} robots: largest final-position difference from numpy (3 robots) {err:.1e} m;"
            f" arrays and scenarios give the same final poses: {'yes' if same else '**no**'}"
        )
        ok = t_np / t_arr >= TARGET
        verdicts.append(ok)
        rows.append(
            f"| {n:,} | {t_np:.3f} | {t_c:.3f} | {t_np / t_c:.2f} | {t_arr:.3f} | "
            f"{t_np / t_arr:.2f} | {t_pre:.3f} | {t_np / t_pre:.2f} | {t_all:.3f} | "
            f"{t_np / t_all:.2f} | {'pass' if ok else '**miss**'} |"
        )
    fixed_lines = []
    for label, run in (
        ("as arrays", lambda steps: arrays(100, steps)),
        ("as 100 scenarios", None),
    ):
        if run is None:
            small = build(100, STEPS)
            one = [
                sc.replace(sim=SimConfig(dt=DT, duration=DT, stop_at_goal=False)) for sc in small
            ]

            def run(steps, small=small, one=one):
                return simulate_batch(one if steps == 1 else small, record=False)

        run(1)
        t_one, _ = best_of(lambda run=run: run(1), 20)
        t_full, _ = best_of(lambda run=run: run(STEPS), 10)
        fixed = t_one / t_full
        verdict = "pass" if fixed <= TARGET_FIXED else "**miss**"
        fixed_lines.append(
            f"- {label}: a 1-step call takes {t_one * 1e3:.2f} ms, the {STEPS:,}-step call "
            f"{t_full * 1e3:.2f} ms: {fixed:.0%} (target <= {TARGET_FIXED:.0%}: {verdict})"
        )
    load1 = os.getloadavg()
    now = time.gmtime()
    text = "\n".join(
        [
            "## Batches against numpy (`bench/bench_batch.py`)",
            "",
            f"Machine: {platform.machine()}, `nproc` = {os.cpu_count()}; Python "
            f"{platform.python_version()}, numpy {np.__version__}. Date: "
            f"{time.strftime('%Y-%m-%d %H:%M UTC', now)}. Load average at the start: "
            f"{' '.join(f'{v:.2f}' for v in load0)}, at the end: "
            f"{' '.join(f'{v:.2f}' for v in load1)}. Command: `python bench/bench_batch.py "
            "--write`.",
            "",
            f"The cartesian go-to-point law on the kinematic unicycle, {STEPS:,} steps of 1 ms, "
            "no recording. numpy: the law and the Euler step as whole-array operations over "
            "the robots. C: `bench/c_loop.c` (the bare law and unicycle, no plant, one core). "
            "Ours: `simulate_batch` stated as arrays (one scenario and the robots' starts, end "
            "to end: the target), and as a list of scenarios built beforehand (pre-built) or "
            "in the timed call (end to end). Ours runs the whole plant (wheel references, "
            "encoders, odometry, goal and collision checks) on the numba threads. Best of the "
            "rounds (one round at 100,000 robots), wall clock; ratio = numpy time / the other's.",
            "",
            "| robots | numpy [s] | C, one core [s] | ratio | ours, arrays [s] | ratio "
            "| ours, pre-built [s] | ratio | ours, end to end [s] | ratio "
            "| target (arrays >= 1.0) |",
            "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|",
            *rows,
            "",
            "Fixed cost of a 100-robot call:",
            "",
            *fixed_lines,
            "",
            *(f"- {n}" for n in notes),
        ]
    )
    print(text)
    if args.write:
        write_section("bench_batch", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

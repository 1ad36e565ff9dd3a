"""Gymnasium environment throughput (issue 19): env-steps/s of the compiled vector env.

Cases: ``diffdrive/GoToPose-v0`` (no range readings) and ``diffdrive/Navigate-v0`` (16 range
readings, a random cluttered arena per episode) with 1, 64, 1,024 and 16,384 robots, each
measured three ways in the same run:

- ``DiffDriveVectorEnv`` (``gym.make_vec``, the vector entry point): one compiled call per step;
- ``gymnasium.vector.SyncVectorEnv`` of the same single environment (``gym.make_vec(...,
  vectorization_mode="sync")``): one Python ``step`` per robot;
- IR-SIM (``pip install 'diffdrive[bench]'``), when it is installed: the same number of
  differential-drive robots stepped by its ``env.step()``, with a 16-beam lidar for the
  Navigate rows; a row says "not installed" otherwise.

Actions are fixed random arrays (uniform in [-1, 1], drawn once); episodes autoreset, so the
numbers include the resets they cause. Each measurement runs once first (compilation
excluded), then ``--rounds`` times for about ``--seconds`` each; the best round is reported.
Targets (2-core machine): >= 2,000,000 env-steps/s at 1,024 robots without readings and
>= 500,000 with them. ``--write`` records the results in ``bench/RESULTS.md``.

Usage: ``python bench/bench_gym.py [--rounds N] [--seconds S] [--write]``
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import os
import platform
import sys
import time
import warnings
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numba
import numpy as np
from results import write_section

import diffdrive.gym  # noqa: F401  (registers the environments)

SECTION = "bench_gym"
ROBOTS = (1, 64, 1024, 16384)
ENVS = (("diffdrive/GoToPose-v0", 0), ("diffdrive/Navigate-v0", 16))
TARGETS = {("diffdrive/GoToPose-v0", 1024): 2_000_000, ("diffdrive/Navigate-v0", 1024): 500_000}


def _rate(step: Callable[[], Any], n: int, rounds: int, seconds: float) -> tuple[float, float]:
    """Best env-steps/s of ``step`` (one call steps ``n`` robots) over ``rounds`` rounds.

    Returns ``(per wall second, per CPU second)``, the CPU time being the process's, all
    threads together (less sensitive to other work on a shared machine).
    """
    step()
    t0 = time.perf_counter()
    step()
    once = max(time.perf_counter() - t0, 1e-7)
    calls = max(1, int(seconds / once))
    best = best_cpu = 0.0
    for _ in range(rounds):
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(calls):
            step()
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        best = max(best, calls * n / wall)
        best_cpu = max(best_cpu, calls * n / max(cpu, 1e-9))
    return best, best_cpu


def _actions(n: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1.0, 1.0, (n, 2)).astype(np.float32)


def bench_vector(env_id: str, n: int, rounds: int, seconds: float) -> tuple[float, float]:
    envs = gym.make_vec(env_id, num_envs=n)
    envs.reset(seed=0)
    a = _actions(n)
    rate = _rate(lambda: envs.step(a), n, rounds, seconds)
    envs.close()
    return rate


def bench_sync(env_id: str, n: int, rounds: int, seconds: float) -> float:
    envs = gym.make_vec(env_id, num_envs=n, vectorization_mode="sync")
    envs.reset(seed=0)
    a = _actions(n)
    rate = _rate(lambda: envs.step(a), n, rounds, seconds)[0]
    envs.close()
    return rate


def _irsim_world(n: int, readings: int) -> str:
    """An IR-SIM world file: ``n`` diff-drive robots in a 2 m arena (16-beam lidar if asked)."""
    import yaml

    robot: dict[str, Any] = {
        "number": n,
        "distribution": {
            "name": "random",
            "range_low": [0.1, 0.1, -3.14],
            "range_high": [1.9, 1.9, 3.14],
            "min_distance": 0.0,
        },
        "kinematics": {"name": "diff"},
        "shape": {"name": "circle", "radius": 0.06},
        "vel_max": [0.113, 2.28],
        "goal": [0.5, 0.5, 0.0],
    }
    if readings:
        robot["sensors"] = [
            {
                "type": "lidar2d",
                "range_min": 0.02,
                "range_max": 1.0,
                "angle_range": 6.283 * (readings - 1) / readings,
                "number": readings,
            }
        ]
    world = {
        "world": {"height": 2.0, "width": 2.0, "step_time": 0.1, "collision_mode": "unobstructed"},
        "robot": [robot],
    }
    if readings:
        world["obstacle"] = [
            {
                "number": 8,
                "distribution": {
                    "name": "random",
                    "range_low": [0.1, 0.1, 0],
                    "range_high": [1.9, 1.9, 0],
                    "min_distance": 0.0,
                },
                "shape": {"name": "circle", "radius": 0.1},
            }
        ]
    path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"bench_gym_irsim_{n}_{readings}.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(world, f)
    return path


def bench_irsim(n: int, readings: int, rounds: int, seconds: float) -> float | str:
    try:
        import irsim
    except ImportError:
        return "not installed"
    try:
        env = irsim.make(_irsim_world(n, readings), display=False, headless=True, log_level="ERROR")
        a = _actions(n)
        acts = [np.array([[0.113 * (0.5 + 0.5 * x)], [2.28 * y]]) for x, y in a]
        return _rate(lambda: env.step(acts, action_id=0), n, rounds, seconds)[0]
    except Exception as exc:  # a third-party simulator: report what it said, keep the others
        return f"failed: {type(exc).__name__}: {str(exc)[:80]}"


def breakdown(n: int = 1024, steps: int = 20, rounds: int = 5) -> dict[str, float]:
    """CPU ns per robot-step of the compiled step alone (serial), with 0, 1 and 16 readings."""
    from diffdrive.gym.task import Batch, build_task

    cases = {
        "GoToPose, no readings": build_task("gotopose"),
        "Navigate, 1 reading": build_task("navigate", n_readings=1),
        "Navigate, 16 readings": build_task("navigate"),
    }
    out = {}
    for name, task in cases.items():
        b = Batch(task, n, parallel=False)
        b.bases[:] = np.arange(n, dtype=np.uint64)
        b.reset(np.ones(n, dtype=np.bool_))
        a = _actions(n).astype(np.float64)
        auto = np.zeros(n, dtype=np.bool_)
        b.step(a, auto)
        best = math.inf
        for _ in range(rounds):
            t0 = time.thread_time()
            for _ in range(steps):
                b.step(a, auto)
                auto = b.terminated | b.truncated
            best = min(best, (time.thread_time() - t0) / steps / n * 1e9)
        out[name] = best
    return out


def _fmt(v: float | str | None) -> str:
    if v is None:
        return "-"
    if isinstance(v, str):
        return v
    return f"{v:,.0f}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--seconds", type=float, default=0.5)
    ap.add_argument("--max-sync", type=int, default=16384, help="largest N for SyncVectorEnv")
    ap.add_argument("--no-irsim", action="store_true")
    ap.add_argument("--max-irsim", type=int, default=1024, help="largest N for IR-SIM")
    ap.add_argument(
        "--max-irsim-lidar", type=int, default=64, help="largest N for IR-SIM with its lidar"
    )
    ap.add_argument("--write", action="store_true")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    load0 = os.getloadavg()
    rows = []
    verdicts = []
    cpu_rates: dict[tuple[str, int], float] = {}
    for env_id, readings in ENVS:
        for n in ROBOTS:
            vec, vec_cpu = bench_vector(env_id, n, args.rounds, args.seconds)
            sync: float | None = None
            if n <= args.max_sync:
                sync = bench_sync(env_id, n, args.rounds if n < 16384 else 1, args.seconds)
            irs: float | str | None = None
            cap = args.max_irsim_lidar if readings else args.max_irsim
            if not args.no_irsim and n <= cap:
                irs = bench_irsim(n, readings, args.rounds if n < 1024 else 1, args.seconds)
            target = TARGETS.get((env_id, n))
            verdict = "-"
            if target is not None:
                verdict = f">= {target:,}: {'pass' if vec >= target else 'FAIL'}"
                verdicts.append(vec >= target)
            ratio = f"{vec / sync:,.0f}x" if sync else "-"
            ratio_i = f"{vec / irs:,.0f}x" if isinstance(irs, float) else "-"
            row = (
                env_id.split("/")[1],
                readings,
                n,
                _fmt(vec),
                _fmt(vec_cpu),
                _fmt(sync),
                ratio,
                _fmt(irs),
                ratio_i,
                verdict,
            )
            rows.append(row)
            cpu_rates[(env_id, n)] = vec_cpu
            print(" | ".join(str(c) for c in row), flush=True)
    parts = breakdown()
    load1 = os.getloadavg()
    try:
        import irsim

        irsim_version = getattr(irsim, "__version__", "installed")
    except ImportError:
        irsim_version = "not installed"
    head = (
        "| env | readings | robots | vector env [env-steps/s] | per CPU-second | SyncVectorEnv "
        "| vector / sync | IR-SIM | vector / IR-SIM | target (wall) |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    )
    table = "\n".join([head] + ["| " + " | ".join(str(c) for c in r) + " |" for r in rows])
    machine = (
        f"Machine: {platform.processor() or platform.machine()}, `nproc` = {os.cpu_count()} "
        f"(numba threads: {numba.get_num_threads()}); Python {platform.python_version()}, "
        f"numba {numba.__version__}, numpy {np.__version__}, gymnasium {gym.__version__}, "
        f"IR-SIM {irsim_version}. Date: {_dt.datetime.now(_dt.UTC):%Y-%m-%d %H:%M} UTC. "
        f"Load average at the start: {' '.join(f'{v:.2f}' for v in load0)}, at the end: "
        f"{' '.join(f'{v:.2f}' for v in load1)}."
    )
    method = (
        f"Env-steps/s = robots x steps / wall time, best of {args.rounds} rounds of about "
        f"{args.seconds} s after one warm-up step (one round at 16,384 robots for the "
        "Python-loop baselines); per CPU-second divides by the process's CPU time, all "
        "threads together, which other work on the machine inflates less. Up to 4,096 "
        "robot-readings of work a step runs on the calling thread, beyond on numba's "
        "threads. One env-step is one control period (0.1 s, one plant step, "
        "collision and goal checked after it) with random actions, autoreset on. GoToPose: "
        "free space, no readings. Navigate: 16 single-ray range readings, 8 random discs and "
        "4 walls in each robot's own arena. SyncVectorEnv steps the same single environment "
        "(`gym.make`) once per robot in Python. IR-SIM: as many diff-drive robots in one "
        "IR-SIM world stepped by `env.step()` (a 16-beam lidar and 8 discs in the Navigate "
        "rows; its own kinematics and collision checks, so the same work only roughly), up "
        f"to {args.max_irsim:,} robots ({args.max_irsim_lidar:,} with the lidar: one step of "
        "1,024 lidar robots takes minutes)."
    )
    per_reading = (parts["Navigate, 16 readings"] - parts["Navigate, 1 reading"]) / 15
    where = (
        "Where the time goes (the compiled step alone on one thread, 1,024 robots, CPU ns per "
        "robot-step, best of 5): "
        + ", ".join(f"{k} {v:,.0f}" for k, v in parts.items())
        + f"; so one range reading (`sense_all`: one ray cast with its noise) costs about "
        f"{per_reading:,.0f} ns, and 16 of them are most of a Navigate step."
    )
    g = cpu_rates.get(("diffdrive/GoToPose-v0", 1024), math.nan)
    nav_ns = parts["Navigate, 16 readings"]
    g_pass = "would pass" if g >= TARGETS[("diffdrive/GoToPose-v0", 1024)] else "would miss"
    nav_idle = 2e9 / nav_ns
    nav_target = TARGETS[("diffdrive/Navigate-v0", 1024)]
    nav_pass = "which passes" if nav_idle >= nav_target else "short of"
    verdict_note = (
        "The verdicts compare wall-clock rates, which other work on this shared machine "
        "(load average above, 2 cores) can cut to a fraction of a core. Per CPU-second at 1,024 "
        f"robots GoToPose runs {g:,.0f} env-steps on one thread (an idle core alone {g_pass} "
        f"the {TARGETS[('diffdrive/GoToPose-v0', 1024)]:,.0f} target). Navigate's compiled "
        f"step takes {nav_ns:,.0f} CPU ns per robot-step (below), so two idle cores would give "
        f"about {nav_idle:,.0f} env-steps/s, {nav_pass} {nav_target:,.0f}; the 16 readings are "
        "most of that cost."
    )
    text = (
        f"## Gymnasium environments (`bench/bench_gym.py`)\n\n{machine}\n\n{method}\n\n"
        f"{table}\n\n{verdict_note}\n\n{where}\n"
    )
    print(text)
    if args.write:
        write_section(SECTION, text)
    return 0 if all(verdicts) else 1


if __name__ == "__main__":
    sys.exit(main())

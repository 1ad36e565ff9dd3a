"""Several robots in one world: cost per robot-step at 1, 10, 100 and 1,000 robots.

Every robot runs reciprocal avoidance (``orca``) with a ring of eight Sharp IR sensors
(one ray each, which see the walls and the other robots), in a walled room whose area
grows with the number of robots (one robot per 0.36 m^2, on a lattice 0.6 m apart), every
robot driving to the lattice point 1 m to its east, so the density, and so the work per
robot, stays the same at every size. Kinematic model, dt = 10 ms; the controller, its
sensing and team block run at every plant step (``control_period = dt``: the same work a
step as IR-SIM, which senses and decides every step) and, in a second column, every fifth
step (50 ms, the packaged team scenarios' sample). One world, ``record=False``; the
compiled loop alone (``diffdrive.multi.team.prepare``'s ``execute``: from rest to the end),
best of the rounds after a warm-up run (compilation excluded), on the calling thread
("serial", ``parallel=False``) and with each control sample's robots and each step's
clearances on all of numba's threads ("threads", ``parallel=True``: the same bits), and,
in "whole call", one ``simulate_team`` as a user calls it (threads from
``PARALLEL_FROM`` robots on) with its packing and results in Python. The growth exponent
is the slope of log(cost per robot-step) against log(N) from 10 to 1,000 robots, serial.

IR-SIM (``pip install ir-sim``, the ``bench`` extra): the same number of diff-drive robots
in one IR-SIM world with the ``dash`` behaviour (straight to the goal) and an 8-beam
``lidar2d`` each, ``env.step()`` timed per robot-step (wall clock and CPU time, best of the
rounds), side by side in the same process. The machine is shared, so the CPU-time ratio is
the steadier comparison.

Usage: ``python bench/bench_multi.py [--write] [--rounds R] [--steps S]``; ``--write``
records the ``bench_multi`` section of ``bench/RESULTS.md``.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import os
import platform
import sys
import time
from typing import Any

import numpy as np
from results import write_section

from diffdrive.multi import Team, simulate_team
from diffdrive.multi.team import PARALLEL_FROM, prepare
from diffdrive.registry import make_controller
from diffdrive.sensors import Ring, SharpGP2Y0A02
from diffdrive.sim import Scenario, SimConfig

SIZES = (1, 10, 100, 1000)
SPACING = 0.6  # lattice pitch [m]
TARGET = 1_000_000  # robot-steps/s at 100 robots
TARGET_IRSIM = 100.0  # x IR-SIM's dash run at 100 robots


def _lattice(n: int) -> tuple[list[tuple[float, float]], tuple[float, ...]]:
    side = math.ceil(math.sqrt(n))
    pts = [(SPACING * (i % side), SPACING * (i // side)) for i in range(n)]
    w = SPACING * side
    return pts, (-0.5, -0.5, w + 1.0, w)


def team_of(n: int, steps: int, control_every: int) -> Team:
    pts, bounds = _lattice(n)
    dt = 0.01
    sim = SimConfig(
        dt=dt, duration=steps * dt, control_period=dt * control_every, stop_at_goal=False
    )
    law = make_controller("orca", d=0.03, u_max=0.1, k_goal=0.5, tau=3.0)
    ring = (Ring(count=8, sensor=SharpGP2Y0A02(noise_std=0.0)),)
    members = tuple(
        Scenario(
            law,
            start=(x, y, 0.0),
            goal=(x + 1.0, y),
            sim=sim,
            bounds=bounds,
            sensors=ring,
        )
        for x, y in pts
    )
    return Team(members)


def _best(execute: Any, rounds: int) -> tuple[float, float]:
    """Best wall and CPU seconds of ``rounds`` calls of ``execute``."""
    best, best_cpu = math.inf, math.inf
    for _ in range(rounds):
        c0 = time.process_time()
        t0 = time.perf_counter()
        execute()
        best = min(best, time.perf_counter() - t0)
        best_cpu = min(best_cpu, time.process_time() - c0)
    return best, best_cpu


def time_team(n: int, steps: int, control_every: int, rounds: int) -> dict[str, float]:
    """The compiled loop alone (``prepare``'s ``execute``), serial and on threads, and the
    whole ``simulate_team``."""
    team = team_of(n, steps, control_every)
    work = n * steps
    out: dict[str, float] = {}
    for key, parallel in (("", False), ("par_", True)):
        execute, _ = prepare([team], False, parallel)
        execute()  # compiles on the first size
        best, best_cpu = _best(execute, rounds)
        out[key + "rate"] = work / best
        out[key + "ns"] = best / work * 1e9
        out[key + "cpu_ns"] = best_cpu / work * 1e9
    t0 = time.perf_counter()
    simulate_team(team, record=False)
    out["whole_ns"] = (time.perf_counter() - t0) / work * 1e9
    return out


def _irsim_world(n: int) -> str:
    import yaml

    pts, bounds = _lattice(n)
    robots = [
        {
            "kinematics": {"name": "diff"},
            "shape": {"name": "circle", "radius": 0.0595},
            "state": [x - bounds[0], y - bounds[1], 0.0],
            "goal": [x + 1.0 - bounds[0], y - bounds[1], 0.0],
            "vel_max": [0.1, 3.0],
            "behavior": {"name": "dash"},
            "sensors": [
                {
                    "type": "lidar2d",
                    "range_min": 0.2,
                    "range_max": 1.5,
                    "angle_range": 2 * math.pi * 7 / 8,
                    "number": 8,
                }
            ],
        }
        for x, y in pts
    ]
    world = {
        "world": {
            "height": bounds[3] - bounds[1],
            "width": bounds[2] - bounds[0],
            "step_time": 0.01,
            "collision_mode": "stop",
        },
        "robot": robots,
    }
    path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"bench_multi_irsim_{n}.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(world, f)
    return path


def time_irsim(n: int, steps: int, rounds: int) -> dict[str, float] | str:
    """IR-SIM's robot-steps per second and per CPU-second for ``n`` dash robots (or why
    there are none)."""
    try:
        import irsim
    except ImportError:
        return "not installed"
    try:
        env = irsim.make(_irsim_world(n), display=False, headless=True, log_level="ERROR")
        env.step()
        best, best_cpu = math.inf, math.inf
        for _ in range(rounds):
            c0 = time.process_time()
            t0 = time.perf_counter()
            for _ in range(steps):
                env.step()
            best = min(best, time.perf_counter() - t0)
            best_cpu = min(best_cpu, time.process_time() - c0)
        return {"rate": n * steps / best, "cpu_rate": n * steps / best_cpu}
    except Exception as exc:  # a third-party simulator: report what it said
        return f"failed: {type(exc).__name__}: {str(exc)[:80]}"


def _layer() -> str:
    import numba

    try:
        return str(numba.threading_layer())
    except ValueError:  # no parallel region has run yet
        return str(numba.config.THREADING_LAYER)


def _fmt(v: Any, digits: int = 0) -> str:
    if isinstance(v, str):
        return v
    if v is None:
        return "-"
    return f"{v:,.{digits}f}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="record bench/RESULTS.md")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=1000, help="plant steps per run")
    ap.add_argument("--irsim-steps", type=int, default=20)
    args = ap.parse_args(argv)
    load0 = os.getloadavg()
    rows = []
    for n in SIZES:
        steps = args.steps
        every = time_team(n, steps, 1, args.rounds)
        fifth = time_team(n, steps, 5, args.rounds)
        irs = time_irsim(n, args.irsim_steps, args.rounds) if n <= 100 else None
        rows.append((n, steps, every, fifth, irs))
        print(n, steps, every, fifth, irs, flush=True)
    load1 = os.getloadavg()
    xs = np.log([n for n in SIZES if n >= 10])

    def slope(case: int, key: str) -> float:
        ys = np.log([r[case][key] for r in rows if r[0] >= 10])
        return float(np.polyfit(xs, ys, 1)[0])

    try:
        import irsim

        irv = getattr(irsim, "__version__", "installed")
    except ImportError:
        irv = "not installed"
    import numba

    lines = [
        "## Several robots in one world (`bench/bench_multi.py`)",
        "",
        f"Machine: {platform.machine()}, `nproc` = {os.cpu_count()} (numba threads: "
        f"{numba.get_num_threads()}, threading layer {_layer()}; a world runs on threads from "
        f"{PARALLEL_FROM} robots on); Python {platform.python_version()}, numba "
        f"{numba.__version__}, numpy {np.__version__}, IR-SIM {irv}. Date: "
        f"{_dt.datetime.now(_dt.UTC):%Y-%m-%d %H:%M} UTC. Load average at the start: "
        f"{load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}, at the end: "
        f"{load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}.",
        "",
        " ".join((__doc__ or "").split("\n\n")[1].split()),
        "",
        "| robots | steps | control every step: serial robot-steps/s | ns / robot-step | CPU ns "
        "| threads: robot-steps/s | ns / robot-step | CPU ns | whole call ns | every 5th step: "
        "serial robot-steps/s | CPU ns | threads: robot-steps/s | IR-SIM dash: robot-steps/s | "
        "per CPU-second | ours (every step, threads) / IR-SIM: wall | ours (serial) / IR-SIM: "
        "CPU |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    verdict_rate = verdict_irsim = "-"
    for n, steps, e, f, irs in rows:
        ratio = e["par_rate"] / irs["rate"] if isinstance(irs, dict) else None
        cpu_ratio = (1e9 / e["cpu_ns"]) / irs["cpu_rate"] if isinstance(irs, dict) else None
        ir_cols = (
            f"{_fmt(irs['rate'])} | {_fmt(irs['cpu_rate'])}"
            if isinstance(irs, dict)
            else f"{_fmt(irs)} | -"
        )
        lines.append(
            f"| {n:,} | {steps:,} | {_fmt(e['rate'])} | {_fmt(e['ns'])} | {_fmt(e['cpu_ns'])} | "
            f"{_fmt(e['par_rate'])} | {_fmt(e['par_ns'])} | {_fmt(e['par_cpu_ns'])} | "
            f"{_fmt(e['whole_ns'])} | {_fmt(f['rate'])} | {_fmt(f['cpu_ns'])} | "
            f"{_fmt(f['par_rate'])} | {ir_cols} | {'-' if ratio is None else f'{ratio:,.0f}x'} | "
            f"{'-' if cpu_ratio is None else f'{cpu_ratio:,.0f}x'} |"
        )
        if n == 100:
            verdict_rate = (
                f"every step {'pass' if e['par_rate'] >= TARGET else 'FAIL'}, every 5th step "
                f"{'pass' if f['par_rate'] >= TARGET else 'FAIL'}"
            )
            if ratio is not None and cpu_ratio is not None:
                verdict_irsim = (
                    f"{ratio:,.0f}x wall clock ({'pass' if ratio >= TARGET_IRSIM else 'FAIL'}), "
                    f"{cpu_ratio:,.0f}x per CPU-second "
                    f"({'pass' if cpu_ratio >= TARGET_IRSIM else 'FAIL'})"
                )
            elif isinstance(irs, str):
                verdict_irsim = f"IR-SIM {irs}"
    e100, f100 = rows[2][2], rows[2][3]
    lines += [
        "",
        "Growth exponent of the serial cost per robot-step from 10 to 1,000 robots (slope of "
        f"log cost on log N): CPU time {slope(2, 'cpu_ns'):.3f} (control every step) and "
        f"{slope(3, 'cpu_ns'):.3f} (every 5th); wall time {slope(2, 'ns'):.3f} and "
        f"{slope(3, 'ns'):.3f}. A cost growing like log N would give about "
        f"{1 / math.log(100):.2f} over this range, a constant one 0.",
        "",
        f"100 robots in one world (target >= {TARGET:,} robot-steps/s, wall clock, on "
        f"{numba.get_num_threads()} threads): {_fmt(e100['par_rate'])} with control every "
        f"step, {_fmt(f100['par_rate'])} every 5th step: {verdict_rate}; serial (one thread) "
        f"{_fmt(e100['rate'])} and {_fmt(f100['rate'])}. Per CPU-second (serial; a batch of "
        f"worlds runs one world per thread) {1e9 / e100['cpu_ns']:,.0f} and "
        f"{1e9 / f100['cpu_ns']:,.0f} robot-steps. Against IR-SIM's dash run of 100 robots "
        f"(control every step): {verdict_irsim} (target >= {TARGET_IRSIM:.0f}x).",
    ]
    text = "\n".join(lines)
    print(text)
    if args.write:
        write_section("bench_multi", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

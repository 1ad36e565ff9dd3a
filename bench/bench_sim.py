"""Simulator benchmarks (issue 2, section 7), each against a plain C loop compiled in this run.

Cases, all with ``stop_at_goal=False`` so every run takes exactly its step count:

1. one robot, kinematic model, 100,000 steps      target >= 0.3 of the C loop's steps/s
2. one robot, dynamic model, 100,000 steps        ratio only
3. 10,000 robots x 1,000 steps, one batch call    target >= 0.5 of the C loop's robot-steps/s
4. a plain Python controller, one robot           target >= 300,000 steps/s (issue 14)

The C loop (``bench/c_loop.c``, ``gcc -O2``) runs the same kinematic go-to-point law on Euler
unicycles with nothing recorded and times itself with ``clock_gettime``. Every case is run
once before timing (numba compilation excluded); the best of several repeats is reported.
A breakdown (fixed per-call cost against per-step cost, and the compiled parts of one plant
step timed alone) says where the time goes. With ``--write`` the results replace the
``bench_sim`` section of ``bench/RESULTS.md``.

Usage: ``python bench/bench_sim.py [--rounds N] [--write]`` (``--write`` records the results)
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numba
import numpy as np
from numba import njit
from results import RESULTS, write_section

from diffdrive.controllers import make_controller
from diffdrive.robot import Robot
from diffdrive.sim import Scenario, SimConfig, simulate, simulate_batch
from diffdrive.sim.simulate import pack_params, run_key

HERE = Path(__file__).resolve().parent
BUILD = HERE / "build"
SECTION = "bench_sim"

# the law and the run, shared by every case and by the C loop
K_S, K_THETA = 0.4, 0.5
GOAL = (1.0, 1.0)
START = (0.0, 0.0, 0.0)
DT = 0.001
SINGULAR_RADIUS = 1e-3  # CartesianConfig's default: inside it v = k_s d, omega = 0
SINGLE_STEPS = 100_000
DRIVE_STEPS = 14_000  # case 4's robot drives for about 14 s, then rests at the goal
SHORT_STEPS = 10_000  # short runs (a few ms) for a per-step cost that contention rarely hits
BATCH_ROBOTS, BATCH_STEPS = 10_000, 1_000
POSE_TOLERANCE = 1e-6  # m, C loop vs compiled simulate, case 1

TARGET_SINGLE_RATIO = 0.3
TARGET_BATCH_RATIO = 0.5
TARGET_PYTHON_RATE = 300_000.0
TARGET_PER_CORE = 0.8  # case 5: steps per CPU-second against the C loop's


# --- the C loop ---------------------------------------------------------------------------


def compile_c_loop() -> Path:
    """Compile ``c_loop.c`` with ``gcc -O2`` into ``bench/build/``; return the binary."""
    gcc = shutil.which("gcc")
    if gcc is None:
        sys.exit("bench_sim: gcc not found; the C reference loop needs it")
    BUILD.mkdir(parents=True, exist_ok=True)
    exe = BUILD / "c_loop"
    cmd = [gcc, "-O2", "-std=c99", "-Wall", "-Wextra", "-o", str(exe), str(HERE / "c_loop.c")]
    cmd.append("-lm")
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"bench_sim: compiling the C loop failed:\n{' '.join(cmd)}\n{done.stderr}")
    return exe


def batch_start(i: int) -> tuple[float, float, float]:
    """Robot ``i``'s start in the batch case (the C loop uses the same formula)."""
    return (START[0] + 0.001 * i, START[1] - 0.0005 * i, START[2] + 0.0001 * i)


def run_c_loop(exe: Path, n_robots: int, n_steps: int, repeats: int) -> dict[str, float]:
    """Run the C loop; return its best time, steps/s and robot 0's final pose."""
    args = [n_robots, n_steps, repeats, K_S, K_THETA, *GOAL, DT, SINGULAR_RADIUS, *START]
    done = subprocess.run(
        [str(exe), *(repr(a) for a in args)], capture_output=True, text=True, check=False
    )
    if done.returncode != 0:
        sys.exit(f"bench_sim: the C loop failed ({done.returncode}): {done.stderr}")
    out = {}
    for line in done.stdout.splitlines():
        key, _, value = line.partition("=")
        out[key.strip()] = float(value)
    return out


# --- timing helpers -----------------------------------------------------------------------


def best_of(fn: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """Best wall time [s] of ``repeats`` calls of ``fn`` (already warmed up) and its result."""
    best, result = math.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t0)
    return best, result


def sim_config(n_steps: int) -> SimConfig:
    return SimConfig(dt=DT, duration=n_steps * DT, stop_at_goal=False)


#: The robot of the kinematic cases: the ideal unicycle the C loop is (no top wheel speed; the
#: default robot's would clip both wheels early on, and the runs would differ from the C loop's)
IDEAL = Robot(max_wheel_speed=math.inf)


def scenario(n_steps: int, **changes: Any) -> Scenario:
    controller = make_controller("cartesian", k_s=K_S, k_theta=K_THETA)
    changes.setdefault("robot", IDEAL)
    return Scenario(controller, start=START, goal=GOAL, sim=sim_config(n_steps), **changes)


_TWO_PI = 2.0 * math.pi


def python_go_to_point(
    t: float, pose: np.ndarray, goal: np.ndarray
) -> tuple[float, float]:  # what a user would write: the same law, plain Python and math
    x, y, theta = float(pose[0]), float(pose[1]), float(pose[2])
    ex, ey = float(goal[0]) - x, float(goal[1]) - y
    d = math.sqrt(ex * ex + ey * ey)
    if d <= SINGULAR_RADIUS:  # at rest, as the built-in law
        return 0.0, 0.0
    a = math.atan2(ey, ex) - theta
    e = a - _TWO_PI * math.floor((a + math.pi) / _TWO_PI)
    if e <= -math.pi:
        e += _TWO_PI
    return K_S * d * math.cos(e), K_THETA * e


@njit(cache=True)
def numba_bare_law(x, y, th, gx, gy, k_s, k_theta, dt, r_sing, n):  # pragma: no cover
    """The C loop's law, line for line, in numba: what the compiler alone reaches."""
    for _ in range(n):
        ex, ey = gx - x, gy - y
        d = math.sqrt(ex * ex + ey * ey)
        if d <= r_sing:
            v, om = 0.0, 0.0
        else:
            a = math.atan2(ey, ex) - th
            e = a - _TWO_PI * math.floor((a + math.pi) / _TWO_PI)
            if e <= -math.pi:
                e += _TWO_PI
            v, om = k_s * d * math.cos(e), k_theta * e
        x = x + v * dt * math.cos(th)
        y = y + v * dt * math.sin(th)
        th = th + om * dt
    return x, y, th


# --- the breakdown of one compiled plant step ---------------------------------------------


def step_parts(sc: Scenario, n: int) -> dict[str, float]:
    """Nanoseconds per call of each compiled part of a plant step, each timed alone.

    Uses the simulator's kernel functions directly (``diffdrive.sim.kernel``); they are
    internals, so a change there may break this diagnostic but never the timed cases.
    """
    from diffdrive._jit import NO_REFCOUNT
    from diffdrive.law import goal_vector
    from diffdrive.observation import obs_size
    from diffdrive.sim import kernel as K

    @njit(**NO_REFCOUNT)  # compiled like the simulator's loop, so the parts add up to it
    def parts(st, p, step, cp, cs, goal, n, which, obs):  # pragma: no cover - compiled
        acc = 0.0
        key = np.uint64(12345)
        for k in range(n):
            if which == 0:
                K.sample_odometry(st, p)
            elif which == 1:
                v, om, _ = step(cp, cs, obs, 0.001)
                acc += v + om
            elif which == 2:
                K.set_command(st, p, 0.1, 0.2)
            elif which == 3:
                K.plant_step(st, p, k, key)
            elif which == 4:
                acc += K.check_goal(st, p, goal)
        return acc

    c = sc.controller
    p = pack_params(sc)
    goal = goal_vector(sc.goal)
    names = ["sample_odometry", "law_step", "set_command", "plant_step", "check_goal"]
    out = {}
    for which, name in enumerate(names):
        st = np.zeros(K.STATE_SIZE)
        K.init_state(st, np.array(sc.start))
        K.set_command(st, p, 0.1, 0.2)
        cs = np.zeros_like(c.state)
        obs = np.zeros(obs_size(0))
        obs[1:4] = st[0:3]
        obs[4:8] = goal
        parts(st, p, c.law.step, c.params, cs, goal, 10, which, obs)
        call = (st, p, c.law.step, c.params, cs, goal, n, which, obs)
        t, _ = best_of(lambda call=call: parts(*call), 3)
        out[name] = 1e9 * t / n
    return out


# --- the run ------------------------------------------------------------------------------


@dataclass
class Case:
    """One case's timings, each round run side by side with the C loop."""

    name: str
    steps: int  # (robot-)steps per run
    sim_s: list[float]  # wall time per run [s]
    sim_cpu: list[float]  # CPU time per run [s]: this thread's, all threads' for a batch
    sim_proc: list[float]  # CPU time per run [s] of all of this process's threads
    c_rate: list[float]  # the C loop's (robot-)steps/s by wall time, one per round
    c_cpu_rate: list[float]  # ... and by CPU time
    target: str
    check: Callable[[Case], bool] | None = None
    result: Any = None

    @property
    def best_s(self) -> float:
        return min(self.sim_s)

    @property
    def rate(self) -> float:
        return self.steps / self.best_s

    @property
    def c_best(self) -> float:
        return max(self.c_rate)

    @property
    def ratio(self) -> float:
        return self.rate / self.c_best

    @property
    def cpu_ratio(self) -> float:
        """Steps per CPU-second against the C loop's: what contention for the CPUs hides."""
        return (self.steps / min(self.sim_cpu)) / max(self.c_cpu_rate)

    @property
    def median_ratio(self) -> float:
        return (self.steps / statistics.median(self.sim_s)) / statistics.median(self.c_rate)

    @property
    def passed(self) -> bool | None:
        return None if self.check is None else self.check(self)


@dataclass
class Timed:
    sim_s: list[float]
    sim_cpu: list[float]
    sim_proc: list[float]
    c_rate: list[float]
    c_cpu_rate: list[float]
    c_out: dict[str, float]
    result: Any


def side_by_side(
    fn: Callable[[], Any], exe: Path, c_robots: int, c_steps: int, rounds: int, c_reps: int
) -> Timed:
    """Alternate the C loop and ``fn`` for ``rounds`` rounds, so both see the same machine."""
    out = Timed([], [], [], [], [], {}, None)
    for _ in range(rounds):
        out.c_out = run_c_loop(exe, c_robots, c_steps, c_reps)
        out.c_rate.append(out.c_out["steps_per_s"])
        out.c_cpu_rate.append(out.c_out["cpu_steps_per_s"])
        t0, c0, h0 = time.perf_counter(), time.process_time(), time.thread_time()
        out.result = fn()
        out.sim_s.append(time.perf_counter() - t0)
        proc = time.process_time() - c0
        out.sim_proc.append(proc)
        out.sim_cpu.append(proc if c_robots > 1 else time.thread_time() - h0)
    return out


def make_case(name: str, steps: int, timed: Timed, target: str, check: Any = None) -> Case:
    return Case(
        name,
        steps,
        timed.sim_s,
        timed.sim_cpu,
        timed.sim_proc,
        timed.c_rate,
        timed.c_cpu_rate,
        target,
        check,
    )


def machine() -> dict[str, str]:
    model = platform.processor() or "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    nproc = subprocess.run(["nproc"], capture_output=True, text=True, check=False).stdout.strip()
    return {
        "nproc": nproc or str(os.cpu_count()),
        "cpu": model,
        "numba_threads": str(numba.get_num_threads()),
        "python": platform.python_version(),
        "numba": numba.__version__,
        "numpy": np.__version__,
        "gcc": subprocess.run(
            ["gcc", "-dumpfullversion"], capture_output=True, text=True, check=False
        ).stdout.strip(),
        "date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=15, help="rounds per single-robot case")
    ap.add_argument("--write", action="store_true", help="record the results in bench/RESULTS.md")
    args = ap.parse_args(argv)
    rounds = max(1, args.rounds)
    rounds_long = max(1, rounds // 3)  # the batch and Python cases take about a second each
    load0 = _loadavg()
    exe = compile_c_loop()
    cases: list[Case] = []
    notes: list[str] = []

    # 1. one robot, kinematic, compiled
    sc1 = scenario(SINGLE_STEPS)
    simulate(sc1, record=False)
    run1 = side_by_side(lambda: simulate(sc1, record=False), exe, 1, SINGLE_STEPS, rounds, 5)
    check1 = _ratio_at_least(TARGET_SINGLE_RATIO)
    cases.append(make_case("1. one robot, kinematic", SINGLE_STEPS, run1, ">= 0.3 x C", check1))
    tr1, c_single = run1.result, run1.c_out
    c_pose = (c_single["x"], c_single["y"], c_single["theta"])
    pos_err = math.hypot(tr1.final_pose[0] - c_pose[0], tr1.final_pose[1] - c_pose[1])
    pose_ok = pos_err <= POSE_TOLERANCE

    # 2. one robot, dynamic, compiled
    sc2 = scenario(SINGLE_STEPS, robot=Robot(model="dynamic"))
    simulate(sc2, record=False)
    run2 = side_by_side(lambda: simulate(sc2, record=False), exe, 1, SINGLE_STEPS, rounds, 5)
    cases.append(make_case("2. one robot, dynamic", SINGLE_STEPS, run2, "-"))

    # 3. a batch of 10,000 robots in one call
    controller = make_controller("cartesian", k_s=K_S, k_theta=K_THETA)
    cfg = sim_config(BATCH_STEPS)
    t0 = time.perf_counter()
    batch = [
        Scenario(controller, start=batch_start(i), goal=GOAL, sim=cfg, robot=IDEAL)
        for i in range(BATCH_ROBOTS)
    ]
    t_build = time.perf_counter() - t0
    simulate_batch(batch[:8], record=False)
    n3 = BATCH_ROBOTS * BATCH_STEPS
    run3 = side_by_side(
        lambda: simulate_batch(batch, record=False), exe, BATCH_ROBOTS, BATCH_STEPS, rounds_long, 1
    )
    check3 = _ratio_at_least(TARGET_BATCH_RATIO)
    cases.append(make_case("3. batch 10,000 x 1,000", n3, run3, ">= 0.5 x C", check3))
    tr3, c_batch = run3.result, run3.c_out
    b_err = math.hypot(tr3[0].final_pose[0] - c_batch["x"], tr3[0].final_pose[1] - c_batch["y"])

    # 4. a plain Python controller on one robot
    sc4 = sc1.replace(controller=python_go_to_point)
    simulate(sc4.replace(sim=sim_config(100)), record=False)
    run4 = side_by_side(lambda: simulate(sc4, record=False), exe, 1, SINGLE_STEPS, rounds_long, 5)

    def check4(case: Case) -> bool:
        return case.rate >= TARGET_PYTHON_RATE

    cases.append(
        make_case("4. Python controller", SINGLE_STEPS, run4, ">= 300,000 steps/s", check4)
    )
    tr4 = run4.result
    # the same controller while the robot is still driving (the first 14 s: it rests inside
    # the singular radius from about 15 s on, where the law returns at once)
    drive4 = sc4.replace(sim=sim_config(DRIVE_STEPS))
    t_drive4, _ = best_of(lambda: simulate(drive4, record=False), rounds)
    py_err = math.hypot(
        tr4.final_pose[0] - tr1.final_pose[0], tr4.final_pose[1] - tr1.final_pose[1]
    )

    # 5. the same batch stated as arrays: one scenario and the robots' starts (issue 14,
    # target 6: >= 0.8 x the C loop per core, by CPU time)
    starts = np.array([batch_start(i) for i in range(BATCH_ROBOTS)])
    one = batch[0]
    simulate_batch(one, starts=starts[:8], record=False)
    run5 = side_by_side(
        lambda: simulate_batch(one, starts=starts, record=False),
        exe,
        BATCH_ROBOTS,
        BATCH_STEPS,
        rounds_long,
        1,
    )
    cases.append(
        make_case(
            "5. batch as arrays 10,000 x 1,000",
            n3,
            run5,
            ">= 0.8 x C per core",
            lambda case: case.cpu_ratio >= TARGET_PER_CORE,
        )
    )
    same5 = bool(np.array_equal(run5.result.final_pose, [t.final_pose for t in tr3]))

    # --- where the time goes ---
    one_step = scenario(1)
    one_dyn = one_step.replace(robot=Robot(model="dynamic"))
    t_fixed1, _ = best_of(lambda: simulate(one_step, record=False), rounds)
    t_fixed2, _ = best_of(lambda: simulate(one_dyn, record=False), rounds)
    short1, short2 = scenario(SHORT_STEPS), scenario(SHORT_STEPS, robot=Robot(model="dynamic"))
    t_short1, _ = best_of(lambda: simulate(short1, record=False), 4 * rounds)
    t_short2, _ = best_of(lambda: simulate(short2, record=False), 4 * rounds)
    batch1 = [b.replace(sim=sim_config(1)) for b in batch]
    t_fixed3, _ = best_of(lambda: simulate_batch(batch1, record=False), rounds_long)
    t_pack, _ = best_of(lambda: [pack_params(b) for b in batch], rounds_long)
    t_keys, _ = best_of(lambda: [run_key(b.sim.seed) for b in batch], rounds_long)
    numba_bare_law(*START, *GOAL, K_S, K_THETA, DT, SINGULAR_RADIUS, 10)
    t_bare, _ = best_of(
        lambda: numba_bare_law(*START, *GOAL, K_S, K_THETA, DT, SINGULAR_RADIUS, SINGLE_STEPS),
        rounds,
    )
    try:
        parts = step_parts(sc1, SINGLE_STEPS)
    except Exception as exc:  # a diagnostic only: report and carry on
        parts = {}
        notes.append(f"per-part timing skipped: {type(exc).__name__}: {exc}")

    lines = report(
        cases,
        machine(),
        c_pose=c_pose,
        pos_err=pos_err,
        pose_ok=pose_ok,
        tr1_pose=tr1.final_pose,
        b_err=b_err,
        same5=same5,
        py_err=py_err,
        t_drive4=t_drive4,
        t_build=t_build,
        fixed=(t_fixed1, t_fixed2, t_fixed3),
        short=(t_short1, t_short2),
        t_pack=t_pack,
        t_keys=t_keys,
        t_bare=t_bare,
        parts=parts,
        notes=notes,
        load=(load0, _loadavg()),
    )
    text = "\n".join(lines)
    print(text)
    if args.write:
        write_section(SECTION, text)
        print(f"\nwrote the {SECTION} section of {RESULTS.relative_to(HERE.parent)}")
    if not pose_ok:
        print(f"FAIL: C loop and simulate disagree by {pos_err:.3e} m", file=sys.stderr)
        return 1
    return 0


def _loadavg() -> str:
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "unknown"


def _ratio_at_least(target: float) -> Callable[[Case], bool]:
    return lambda case: case.ratio >= target


def report(cases: list[Case], info: dict[str, str], **d: Any) -> list[str]:
    """The results as Markdown lines (printed and written to RESULTS.md)."""
    out = [
        "## Simulator (`bench/bench_sim.py`)",
        "",
        f"Machine: {info['cpu']}, `nproc` = {info['nproc']} (numba threads: "
        f"{info['numba_threads']}); Python {info['python']}, numba {info['numba']}, "
        f"numpy {info['numpy']}, gcc {info['gcc']}. Date: {info['date']}.",
        "",
        f"Law: cartesian go-to-point, k_s = {K_S}, k_theta = {K_THETA}, start {START}, goal "
        f"{GOAL}, dt = {DT} s, Euler, `stop_at_goal=False`, `record=False`. C loop: "
        "`bench/c_loop.c`, `gcc -O2`, single-threaded, timed inside with `clock_gettime`. "
        "Each case runs once first (numba compilation excluded), then in rounds that "
        "alternate the C loop and the simulator; the table gives the best of the rounds "
        "(and the ratio of the medians, to show the machine's noise).",
        "",
        "| case | steps | best time [s] | steps/s | C loop steps/s | ratio | median ratio "
        "| CPU-time ratio | target | result |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---|---|",
    ]
    for r in cases:
        verdict = "-" if r.passed is None else ("pass" if r.passed else "**miss**")
        out.append(
            f"| {r.name} | {r.steps:,} | {r.best_s:.4f} | {r.rate:,.0f} | {r.c_best:,.0f} "
            f"| {r.ratio:.3f} | {r.median_ratio:.3f} | {r.cpu_ratio:.3f} | {r.target} "
            f"| {verdict} |"
        )
    fixed1, fixed2, fixed3 = d["fixed"]
    k1 = (cases[0].best_s - fixed1) / cases[0].steps
    k2 = (cases[1].best_s - fixed2) / cases[1].steps
    k3 = (cases[2].best_s - fixed3) / cases[2].steps
    s1 = (d["short"][0] - fixed1) / SHORT_STEPS
    s2 = (d["short"][1] - fixed2) / SHORT_STEPS
    c_ns = 1e9 / cases[0].c_best
    cb_ns = 1e9 / cases[2].c_best
    bare_rate = SINGLE_STEPS / d["t_bare"]
    out += [
        "",
        "Steps are robot-steps in case 3, whose C loop runs the same 10,000 x 1,000 "
        f"single-threaded while the batch uses numba `prange` on {info['numba_threads']} "
        "threads. Cases 2 and 4 are compared with the kinematic C loop of case 1. The "
        "verdicts use the wall-clock ratio (best of the rounds). The CPU-time ratio divides "
        "steps per CPU-second (C: `CLOCK_PROCESS_CPUTIME_ID`; Python: the calling thread's "
        "CPU time, all threads' for case 3) and so is less affected by other work on the "
        "machine; for case 3 it is the per-core efficiency against the single-threaded C "
        "loop. Load average at the start: "
        f"{d['load'][0]}, at the end: {d['load'][1]}.",
        "",
        "Correctness:",
        "",
        f"- case 1 final pose: C loop {fmt_pose(d['c_pose'])}, simulate "
        f"{fmt_pose(d['tr1_pose'])}; position difference {d['pos_err']:.2e} m "
        f"(tolerance {POSE_TOLERANCE:g} m): {'pass' if d['pose_ok'] else '**FAIL**'}",
        f"- case 3 robot 0 final position vs the C loop's: {d['b_err']:.2e} m",
        "- case 5 (the batch as arrays) gives case 3's final poses bit for bit: "
        + ("yes" if d["same5"] else "**no**"),
        f"- case 4 (Python controller) final position vs case 1: {d['py_err']:.2e} m",
        f"- case 4 while the robot drives (its first {DRIVE_STEPS:,} steps, before it comes to "
        f"rest at the goal): {DRIVE_STEPS / d['t_drive4']:,.0f} steps/s",
        "",
        "Where the time goes (best times):",
        "",
        f"- per step: C loop {c_ns:.1f} ns (case 1), {cb_ns:.1f} ns (case 3's starts); "
        f"the same bare law in numba {1e9 / bare_rate:.1f} ns "
        f"({bare_rate * c_ns * 1e-9:.2f} x the C loop's rate)",
        f"- case 1: fixed cost of a `simulate()` call (a 1-step run) {1e6 * fixed1:.0f} us; "
        f"compiled loop {1e9 * k1:.1f} ns/step",
        f"- case 2: fixed cost {1e6 * fixed2:.0f} us; compiled loop {1e9 * k2:.1f} ns/step",
        f"- short runs ({SHORT_STEPS:,} steps, best of {4 * len(cases[0].sim_s)}, each as "
        f"short as one C run): kinematic {1e9 * s1:.1f} ns/step ({c_ns / (1e9 * s1):.3f} x "
        f"the C loop's rate), dynamic {1e9 * s2:.1f} ns/step ({c_ns / (1e9 * s2):.3f} x)",
        f"- case 3: fixed cost of one `simulate_batch()` of 10,000 1-step scenarios "
        f"{fixed3:.3f} s ({100 * fixed3 / cases[2].best_s:.0f} % of the timed call), of which "
        f"`pack_params` x 10,000 {d['t_pack']:.3f} s and `run_key` x 10,000 "
        f"{d['t_keys']:.3f} s; compiled loop {1e9 * k3:.2f} ns/robot-step; building the "
        f"10,000 `Scenario` objects (outside the timed call) {d['t_build']:.3f} s",
    ]
    if d["parts"]:
        parts = ", ".join(f"`{k}` {v:.1f}" for k, v in d["parts"].items())
        out.append(f"- compiled parts of one kinematic step, each timed alone [ns/call]: {parts}")
    c1 = cases[0]
    spin = statistics.median(p / w for p, w in zip(c1.sim_proc, c1.sim_s, strict=True))
    if spin >= 1.3:
        out.append(
            f"- during case 1 (a single-threaded run) the process used {spin:.2f} x its wall "
            "time in CPU time: another of its threads was busy, which fits OpenBLAS's pool "
            "spinning after the `scipy.linalg.expm` that `pack_params` (`motor_discrete`) "
            "calls for every scenario, kinematic ones included"
        )
    out += [f"- {n}" for n in d["notes"]]
    return out


def fmt_pose(pose: tuple[float, ...]) -> str:
    return "(" + ", ".join(f"{v:.9f}" for v in pose) + ")"


if __name__ == "__main__":
    sys.exit(main())

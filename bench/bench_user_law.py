"""A law registered from outside the package against the built-in cartesian law.

Two user laws are timed against the built-in ``cartesian`` in the same run, rounds
interleaved, best of each:

- ``user_cartesian``: the cartesian law's arithmetic written again in this file and registered
  through the public route (``diffdrive.law``), so the ratio isolates the mechanism;
- ``turn_then_drive``: the documented example of ``docs/examples/``.

Each is run as one robot of 100,000 steps (``simulate``) and as a batch of 2,000 robots of
1,000 steps (``simulate_batch``), recording off. The target (issue 10) is >= 0.8x the
built-in law's steps per second, single and batch.

The single run is timed in its thread's CPU time (``time.thread_time``; it runs on one
thread), so that other work on a shared machine does not enter its few milliseconds; the
batch, parallel, in wall-clock time.

All three laws drive at the same speed limit to goals they cannot reach within the run
(:data:`V_MAX`), so that each step does the same kind of work: the cartesian law without a
limit reached its goal within a third of the single run and idled, and an idle step costs
the plant far less, which made ``turn_then_drive`` look 0.72x as fast alone (it is 1.27x
with no limit, and the built-in cartesian 0.65x of itself with a 0.2 m/s limit).

The user copy must compute what the built-in law computes, branch for branch: an earlier
copy still drove on at ``v = k_s d`` inside ``singular_radius`` (eqs 4.28-4.29), where the
built-in law now stops, and that one branch, never taken in this run, made the copy's loop
about 20 % slower alone (0.79-0.81x; 1.02x without it, the same saturation written with
``min``/``max`` or with ``if``, the same compile options or the package's; see
``bench/RESULTS.md``).

Usage: ``python bench/bench_user_law.py [--write]``; ``--write`` records the ``bench_user_law``
section of ``bench/RESULTS.md``.
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import platform
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit
from results import write_section

from diffdrive.angles import wrap_angle
from diffdrive.law import Law, declare, index_of, param
from diffdrive.observation import O_GOAL_X, O_GOAL_Y, O_THETA, O_X, O_Y
from diffdrive.registry import make_controller, register
from diffdrive.sim import Scenario, SimConfig, simulate, simulate_batch

ROOT = Path(__file__).resolve().parents[1]


@declare
class UserCartesianConfig:
    """The cartesian law's parameters, declared outside the package."""

    k_s: float = param(0.4, unit="1/s", gt=0, doc="Distance gain")
    k_theta: float = param(0.5, unit="1/s", gt=0, doc="Heading gain")
    v_max: float = param(math.inf, unit="m/s", gt=0, inf=True, doc="Speed limit")
    omega_max: float = param(math.inf, unit="rad/s", gt=0, inf=True, doc="Turn-rate limit")
    stop_radius: float = param(0.0, unit="m", ge=0, doc="Stop radius")
    singular_radius: float = param(1e-3, unit="m", ge=0, doc="Singular radius")


U = index_of(UserCartesianConfig)


@njit(cache=True)
def _sat(value: float, limit: float) -> float:  # pragma: no cover - compiled
    return min(max(value, -limit), limit)


@njit(cache=True)
def user_cartesian_step(params, state, obs, dt):  # type: ignore[no-untyped-def]  # pragma: no cover
    ex, ey = obs[O_GOAL_X] - obs[O_X], obs[O_GOAL_Y] - obs[O_Y]
    d = math.sqrt(ex * ex + ey * ey)
    if d <= params[U.stop_radius]:
        return 0.0, 0.0, 0
    if d <= params[U.singular_radius]:  # the built-in law stops here (its module notes)
        return 0.0, 0.0, 0
    e = wrap_angle(math.atan2(ey, ex) - obs[O_THETA])
    v = params[U.k_s] * d * math.cos(e)
    return _sat(v, params[U.v_max]), _sat(params[U.k_theta] * e, params[U.omega_max]), 0


def _load_example() -> Any:
    path = ROOT / "docs" / "examples" / "turn_then_drive.py"
    spec = importlib.util.spec_from_file_location("turn_then_drive", path)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


#: Every law drives at this speed limit [m/s] (turn_then_drive's default), so that every robot
#: of every law is still driving at the last step: a cartesian law without a limit reaches its
#: goal within a third of the single run and then idles, and an idle step (zero twist) costs
#: the plant far less than a driving one, which made the faster law look like the mechanism.
V_MAX = 0.2


def _scenarios(name: str, n: int, steps: int) -> list[Scenario]:
    sim = SimConfig(dt=0.001, duration=steps * 0.001, stop_at_goal=False)
    ctrl = make_controller(name, v_max=V_MAX)
    rng = np.random.default_rng(1)
    # at least 42 m away: beyond the 20 m a robot covers at V_MAX in the single run
    goals = rng.uniform(30.0, 50.0, size=(n, 2))
    return [Scenario(ctrl, goal=(float(g[0]), float(g[1])), sim=sim) for g in goals]


def _best(fn: Any, rounds: int, clock: Any = time.perf_counter) -> float:
    best = math.inf
    for _ in range(rounds):
        t0 = clock()
        fn()
        best = min(best, clock() - t0)
    return best


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="record the section in RESULTS.md")
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args(argv)
    example = _load_example()
    register(example.TURN_THEN_DRIVE, replace=True)
    register(
        Law(
            "user_cartesian",
            UserCartesianConfig,
            "cartesian, declared outside",
            user_cartesian_step,
        ),
        replace=True,
    )
    laws = ("cartesian", "user_cartesian", "turn_then_drive")
    single = {law: _scenarios(law, 1, 100_000)[0] for law in laws}
    batch = {law: _scenarios(law, 2000, 1000) for law in laws}
    for law in laws:  # compile (or load from the cache) outside the timing
        simulate(single[law], record=False)
        simulate_batch(batch[law][:16], record=False)
    times: dict[tuple[str, str], float] = {}
    for _ in range(args.rounds):  # interleaved: the machine's noise hits every law alike
        for law in laws:
            t1 = _best(lambda law=law: simulate(single[law], record=False), 1, time.thread_time)
            t2 = _best(lambda law=law: simulate_batch(batch[law], record=False), 1)
            times[(law, "single")] = min(times.get((law, "single"), math.inf), t1)
            times[(law, "batch")] = min(times.get((law, "batch"), math.inf), t2)
    rows = []
    ok = True
    for law in laws:
        for kind, steps in (("single", 100_000), ("batch", 2000 * 1000)):
            rate = steps / times[(law, kind)]
            ratio = times[("cartesian", kind)] / times[(law, kind)]
            if law != "cartesian":
                ok &= ratio >= 0.8
            rows.append((law, kind, rate, ratio))
    lines = [
        "## bench_user_law: a law registered from outside the package",
        "",
        f"`python bench/bench_user_law.py --write` on {platform.processor() or platform.machine()}"
        f", {platform.python_version()}; best of {args.rounds} interleaved rounds; recording off; "
        "single runs in CPU time, batches in wall-clock time. "
        "Target: >= 0.8x the built-in `cartesian`, single (100,000 steps) and batch "
        "(2,000 robots x 1,000 steps).",
        "",
        "| law | run | steps/s | vs built-in cartesian |",
        "|---|---|---|---|",
    ]
    for law, kind, rate, ratio in rows:
        lines.append(f"| `{law}` | {kind} | {rate / 1e6:.2f} M | {ratio:.2f}x |")
    lines += [
        "",
        f"Target met: {'yes' if ok else 'no'}.",
        "",
        f"Every law drives at v_max = {V_MAX} m/s towards a goal it cannot reach in the run. "
        "The earlier record (single 0.79x for `user_cartesian`, 0.72x for `turn_then_drive`) "
        "compared different work, not the mechanism: the built-in cartesian had no speed "
        "limit, reached its goal within a third of the single run and then idled (an idle "
        "step costs the plant far less; with a 0.2 m/s limit the built-in law runs at 0.65x "
        "of itself, `turn_then_drive` without one at 1.27x), and the user copy still drove "
        "on inside `singular_radius` (eqs 4.28-4.29), where the built-in law stops: that "
        "branch, never taken, cost its loop about 20 % (0.80x with it, 1.02x without, thread "
        "CPU time, best of 20). Compile options made no difference (`error_model` python or "
        "numpy, with or without the package's `_nrt` flag: 0.78-0.80x each), nor did "
        "`min`/`max` against `if` saturation, nor calling the package's `cartesian_command` "
        "from the user's module (1.01x); the step is inlined into its loop copy either way "
        "(no call to it in the loop's machine code). Single runs are timed in thread CPU "
        "time: on a shared machine their few milliseconds of wall-clock time are mostly "
        "other work.",
    ]
    text = "\n".join(lines)
    print(text)
    if args.write:
        write_section("bench_user_law", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Mutation testing of diffdrive with cosmic-ray (``make mutate``; not part of ``make test``).

Two commands:

``known``
    Applies each hand-found mutant listed in ``KNOWN`` (an exact text substitution in one
    source file), runs the test that is meant to kill it, and checks that the test fails;
    the file is restored afterwards. Exit status 1 if any mutant survives.
``run [GROUP ...] [--sample N] [--seed S]``
    cosmic-ray over the named groups (default: all of ``GROUPS``): one session per group
    under ``build/mutate/``, the group's focused tests as the test command, a deterministic
    random sample of ``N`` mutants per group when ``--sample`` is given, and a summary with the
    score and every surviving mutant in ``build/mutate/report.md``.

Why cosmic-ray and how numba is handled: cosmic-ray writes each mutant into the module's
source file and runs the test command in a fresh process, so a mutated ``@njit`` function is
compiled from the mutated source (mutmut 3 instead rewrites functions into trampolines and
leaves decorated functions alone, which would skip every compiled kernel). numba's own cache
would hide a mutation in a function that a kernel calls from another module; the package's
cache is keyed to a hash of all its sources (``diffdrive._jit``), so every mutant compiles
afresh. Mutation runs use a cache directory of their own (``build/mutate/numba-cache``) so
that they leave the developer's cache alone. The test settings turn warnings into errors; the
mutation runs ignore numpy's overflow warning, which SplitMix64's intended wrap-around raises
when a kernel runs as plain Python.

Operators left out (``EXCLUDED_OPERATORS``): replacements into or out of bitwise, shift,
power, modulo and floor-division operators and identity/membership tests between numbers
(they mostly crash at once, or touch ``X | None`` annotations that are never evaluated), and
removing decorators (the law declarations refuse an uncompiled step at once).
"""

from __future__ import annotations

import argparse
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build" / "mutate"
PYTHON = sys.executable

PYTEST = [
    PYTHON,
    "-m",
    "pytest",
    "-x",
    "-q",
    "--no-header",
    "-p",
    "no:cacheprovider",
    "-W",
    "ignore:overflow encountered:RuntimeWarning",
]

#: numba's cache is keyed to a hash of every source file of the package (diffdrive._jit), so
#: a mutant never runs stale machine code; mutation runs keep their compiles in a cache of
#: their own. NUMBA_DISABLE_JIT=1 would be faster but the law declarations refuse a step that
#: is not compiled.
ENV = {"NUMBA_CACHE_DIR": str(BUILD / "numba-cache"), "PYTHONDONTWRITEBYTECODE": "1"}


@dataclass(frozen=True)
class Group:
    """Source files to mutate and the tests that should kill their mutants."""

    sources: tuple[str, ...]
    tests: tuple[str, ...]


GROUPS: dict[str, Group] = {
    "kinematics": Group(
        ("src/diffdrive/kinematics.py",),
        ("tests/test_kinematics.py", "src/diffdrive/kinematics.py"),
    ),
    "odometry": Group(
        ("src/diffdrive/odometry.py",),
        ("tests/test_odometry.py", "tests/test_encoders.py", "src/diffdrive/odometry.py"),
    ),
    "motors": Group(
        ("src/diffdrive/motors.py",),
        ("tests/test_motors.py", "src/diffdrive/motors.py"),
    ),
    "sim": Group(
        ("src/diffdrive/sim",),
        (
            "tests/test_kernel_expectations.py",
            "tests/test_sim.py",
            "tests/test_trajectory.py",
            "tests/sensors/test_sensing_flags.py",
        ),
    ),
    "controllers": Group(
        ("src/diffdrive/controllers",),
        ("tests/controllers", "tests/test_cartesian.py"),
    ),
    "behaviours": Group(
        ("src/diffdrive/behaviours",), ("tests/behaviours", "tests/test_listings.py")
    ),
    "sensors": Group(("src/diffdrive/sensors",), ("tests/sensors",)),
    "binding": Group(
        ("src/diffdrive/embedded/binding.py",),
        (
            "tests/firmware/test_binding_behaviour.py",
            "tests/firmware/test_firmware_parity.py",
            "tests/firmware/test_firmware_loader.py",
        ),
    ),
}

_NUMERIC = "(Eq|NotEq|Lt|LtE|Gt|GtE)"
_IDENTITY = "(Is|IsNot|In|NotIn)"
_ODD = "(FloorDiv|Mod|Pow|RShift|LShift|BitOr|BitAnd|BitXor)"
EXCLUDED_OPERATORS = (
    f"core/ReplaceBinaryOperator_{_ODD}_.*",
    f"core/ReplaceBinaryOperator_.*_{_ODD}$",
    f"core/ReplaceComparisonOperator_{_NUMERIC}_{_IDENTITY}$",
    f"core/ReplaceComparisonOperator_{_IDENTITY}_{_NUMERIC}$",
    "core/RemoveDecorator",
)


@dataclass(frozen=True)
class Known:
    """A hand-found mutant: replace ``old`` (occurrence ``nth``) by ``new`` in ``path``."""

    name: str
    path: str
    old: str
    new: str
    tests: tuple[str, ...]
    nth: int = 0


_KE = "tests/test_kernel_expectations.py"
_BIND = "tests/firmware/test_binding_behaviour.py"

KNOWN: tuple[Known, ...] = (
    Known(
        "compiled ADC count clipped at 2^bits instead of 2^bits - 1 (sampled survivor)",
        "src/diffdrive/sensors/sharp.py",
        "top = (1 << bits) - 1",
        "top = (1 << bits) - 0",
        ("tests/sensors/test_sensors_sharp.py::test_adc_quantisation",),
    ),
    Known(
        "recorded wheel_left/wheel_right swapped (record_row)",
        "src/diffdrive/sim/kernel.py",
        "rec[row, 9] = st[S_WL]\n    rec[row, 10] = st[S_WR]",
        "rec[row, 9] = st[S_WR]\n    rec[row, 10] = st[S_WL]",
        (f"{_KE}::test_recorded_wheel_columns_are_left_then_right",),
    ),
    Known(
        "recorded wheel_left/wheel_right names swapped (REC_COLUMNS)",
        "src/diffdrive/sim/kernel.py",
        '"wheel_left",\n    "wheel_right",',
        '"wheel_right",\n    "wheel_left",',
        (f"{_KE}::test_recorded_wheel_columns_are_left_then_right",),
    ),
    Known(
        "ultrasonic too-close reading flagged valid",
        "src/diffdrive/sim/sensing.py",
        "r, flag = lo, FLAG_TOO_CLOSE",
        "r, flag = lo, FLAG_VALID",
        ("tests/sensors/test_sensing_flags.py",),
    ),
    Known(
        "zero-duty sign rule of single-channel encoders removed (sample_odometry)",
        "src/diffdrive/sim/kernel.py",
        "if st[S_PWL] < 0.0 or (st[S_PWL] == 0.0 and st[S_REFL] < 0.0):",
        "if st[S_PWL] < 0.0:",
        (f"{_KE}::test_single_channel_odometry_takes_the_reference_sign_at_zero_duty",),
    ),
    Known(
        "PWM duty floored instead of rounded (_pwm)",
        "src/diffdrive/sim/kernel.py",
        "math.floor(volts / supply * 255.0 + 0.5)",
        "math.floor(volts / supply * 255.0)",
        (f"{_KE}::test_recorded_duty_is_the_rounded_voltage",),
    ),
    Known(
        "PWM duty truncated towards zero (_pwm)",
        "src/diffdrive/sim/kernel.py",
        "math.floor(volts / supply * 255.0 + 0.5)",
        "float(int(volts / supply * 255.0))",
        (f"{_KE}::test_recorded_duty_is_the_rounded_voltage",),
    ),
    Known(
        "Python limiter without its rate limit",
        "src/diffdrive/embedded/hil.py",
        "self.value = max(self.value - step, min(self.value + step, wanted))",
        "self.value = wanted",
        ("tests/test_limiter.py",),
    ),
    Known(
        "odometry config fields given each other's values (c_odometry_increment)",
        "src/diffdrive/embedded/binding.py",
        "cfg.metres_per_tick = metres_per_tick\n    cfg.wheel_separation = wheel_separation",
        "cfg.metres_per_tick = wheel_separation\n    cfg.wheel_separation = metres_per_tick",
        (f"{_BIND}::test_odometry_tick_length_and_separation_reach_their_fields",),
    ),
    Known(
        "wheel PI config fields given each other's values (WheelPIC)",
        "src/diffdrive/embedded/binding.py",
        '{"kp": kp, "ki": ki,',
        '{"kp": ki, "ki": kp,',
        (f"{_BIND}::test_wheel_pi_gains_and_limits_reach_their_fields",),
    ),
    Known(
        "limiter config fields given each other's values (LimiterC)",
        "src/diffdrive/embedded/binding.py",
        '{"max_value": max_value, "max_rate": max_rate}',
        '{"max_value": max_rate, "max_rate": max_value}',
        (f"{_BIND}::test_c_limiter_rate_and_value_reach_their_fields",),
    ),
    Known(
        "C struct fields k_s/k_theta swapped (ddc_cartesian_config_t)",
        "firmware/src/ddc_cartesian.h",
        "    float k_s;             /* distance gain [1/s], > 0 */\n"
        "    float k_theta;         /* heading gain [1/s], > k_s for stability */",
        "    float k_theta;         /* heading gain [1/s], > k_s for stability */\n"
        "    float k_s;             /* distance gain [1/s], > 0 */",
        (f"{_BIND}::test_cartesian_gains_limits_and_radii_reach_their_fields",),
    ),
    Known(
        "C struct fields stop_radius/singular_radius swapped (ddc_cartesian_config_t)",
        "firmware/src/ddc_cartesian.h",
        "    float stop_radius;     /* [m], >= 0 (thesis firmware: 0.04) */\n"
        "    float singular_radius; /* [m], >= 0 */",
        "    float singular_radius; /* [m], >= 0 */\n"
        "    float stop_radius;     /* [m], >= 0 (thesis firmware: 0.04) */",
        (f"{_BIND}::test_cartesian_gains_limits_and_radii_reach_their_fields",),
    ),
    Known(
        "C struct fields kp/ki swapped (ddc_wheel_pi_config_t)",
        "firmware/src/ddc_wheel_pi.h",
        "    float kp;      /* proportional gain [PWM counts per tick per sample] */\n"
        "    float ki;      /* integral gain [PWM counts per tick per sample, per sample] */",
        "    float ki;      /* integral gain [PWM counts per tick per sample, per sample] */\n"
        "    float kp;      /* proportional gain [PWM counts per tick per sample] */",
        (f"{_BIND}::test_wheel_pi_gains_and_limits_reach_their_fields",),
    ),
    Known(
        "C struct fields max_value/max_rate swapped (ddc_limiter_config_t)",
        "firmware/src/ddc_limiter.h",
        "    float max_value; /* |output| limit [unit], > 0 */\n"
        "    float max_rate;  /* |d output / dt| limit [unit/s], > 0 */",
        "    float max_rate;  /* |d output / dt| limit [unit/s], > 0 */\n"
        "    float max_value; /* |output| limit [unit], > 0 */",
        (f"{_BIND}::test_c_limiter_rate_and_value_reach_their_fields",),
    ),
    Known(
        "C struct fields metres_per_tick/wheel_separation swapped (ddc_odometry_config_t)",
        "firmware/src/ddc_odometry.h",
        "    float metres_per_tick;  /* wheel arc per tick [m] = 2 pi R / ticks_per_rev, > 0 */\n"
        "    float wheel_separation; /* L [m], > 0 */",
        "    float wheel_separation; /* L [m], > 0 */\n"
        "    float metres_per_tick;  /* wheel arc per tick [m] = 2 pi R / ticks_per_rev, > 0 */",
        (f"{_BIND}::test_odometry_tick_length_and_separation_reach_their_fields",),
    ),
    Known(
        "C struct fields v_max/omega_max swapped (ddc_posture_config_t)",
        "firmware/src/ddc_posture.h",
        "    float v_max;           /* [m/s], may be INFINITY */\n"
        "    float omega_max;       /* [rad/s], may be INFINITY */",
        "    float omega_max;       /* [rad/s], may be INFINITY */\n"
        "    float v_max;           /* [m/s], may be INFINITY */",
        (f"{_BIND}::test_posture_gains_reach_their_fields",),
    ),
    Known(
        "correlated missed-tick draws (_encoder: one draw per 4 edges)",
        "src/diffdrive/sim/kernel.py",
        "u = uniform(key, counter + j) if j < 4 else uniform(sub, j)",
        "u = uniform(key, counter + (j % 4))",
        (f"{_KE}::test_missed_ticks_are_independent_bernoulli_losses",),
    ),
    Known(
        "missed ticks lose the count's sign (_encoder)",
        "src/diffdrive/sim/kernel.py",
        "n = kept if n > 0 else -kept",
        "n = kept",
        (f"{_KE}::test_missed_ticks_are_independent_bernoulli_losses",),
    ),
    Known(
        "ring without its start angle (Ring.mounts)",
        "src/diffdrive/sensors/ring.py",
        "phi = self.start_angle + 2.0 * np.pi",
        "phi = 2.0 * np.pi",
        (
            "tests/sensors/test_sensors_range.py"
            "::test_ring_of_sharp_sensors_sees_the_box_and_draws_independent_noise",
        ),
    ),
    Known(
        "ring members share one noise draw (Ring.sense)",
        "src/diffdrive/sensors/ring.py",
        "readings = tuple(s.sense(world, pose, rng) for s in self.sensors())",
        "readings = tuple(\n"
        "            s.sense(world, pose, None if rng is None else np.random.default_rng(1))\n"
        "            for s in self.sensors()\n"
        "        )",
        (
            "tests/sensors/test_sensors_range.py"
            "::test_ring_of_sharp_sensors_sees_the_box_and_draws_independent_noise",
        ),
    ),
    Known(
        "PWM to armature volts off by one count (plant_step)",
        "src/diffdrive/sim/kernel.py",
        "ea = duty / 255.0 * p[P_SUPPLY]",
        "ea = duty / 256.0 * p[P_SUPPLY]",
        ("tests/test_sim.py::test_plant_stepper_follows_the_motor_equations_under_constant_pwm",),
    ),
    # survivors of the sampled cosmic-ray run (docs/mutation.md), killed by tests added after
    Known(
        "odometry accepts a negative ticks_per_rev",
        "src/diffdrive/odometry.py",
        "ticks_per_rev > 0):",
        "ticks_per_rev != 0):",
        ("tests/test_odometry_inputs.py",),
    ),
    Known(
        "odometry shape check needs both shapes wrong",
        "src/diffdrive/odometry.py",
        "if p.shape != (3,) or t.shape[-1] != 2:",
        "if p.shape != (3,) and t.shape[-1] != 2:",
        ("tests/test_odometry_inputs.py",),
    ),
    Known(
        "odometry shape check lets one tick column through",
        "src/diffdrive/odometry.py",
        "if p.shape != (3,) or t.shape[-1] != 2:",
        "if p.shape != (3,) or t.shape[-1] > 2:",
        ("tests/test_odometry_inputs.py",),
    ),
    Known(
        "odometry default ticks_per_rev 21",
        "src/diffdrive/odometry.py",
        "ticks_per_rev: int = 20,",
        "ticks_per_rev: int = 21,",
        ("tests/test_odometry_inputs.py",),
    ),
    Known(
        "motor discretised over dt = 0",
        "src/diffdrive/motors.py",
        "math.isfinite(dt) and dt > 0",
        "math.isfinite(dt) and dt >= 0",
        ("tests/test_motor_expectations.py",),
    ),
    Known(
        "transfer function divides by the gear ratio",
        "src/diffdrive/motors.py",
        "num = [p.k_t * (p.gear_ratio",
        "num = [p.k_t / (p.gear_ratio",
        ("tests/test_motor_expectations.py",),
    ),
    Known(
        "transfer function L_a / B instead of L_a B",
        "src/diffdrive/motors.py",
        "p.inductance * b + p.resistance * j",
        "p.inductance / b + p.resistance * j",
        ("tests/test_motor_expectations.py",),
    ),
    Known(
        "default supply 5 V",
        "src/diffdrive/motors.py",
        "supply_voltage: float = 6.0",
        "supply_voltage: float = 5.0",
        ("tests/test_motor_expectations.py",),
    ),
    Known(
        "motor message names the wrong bound",
        "src/diffdrive/motors.py",
        'need = ">= 0" if nonneg else "> 0"',
        'need = ">= 0" if not nonneg else "> 0"',
        ("tests/test_motor_expectations.py",),
    ),
    Known(
        "controller runs at every plant step when control_every = 2",
        "src/diffdrive/sim/kernel.py",
        "(control_every == 1 or k % control_every == 0)",
        "(control_every == 2 or k % control_every == 0)",
        (f"{_KE}::test_command_is_held_between_control_samples",),
    ),
    Known(
        "sweep verdict 'agrees' where only the angles follow the region",
        "src/diffdrive/report/ch4.py",
        'if converge == stable:\n        return "partly"',
        'if converge == stable:\n        return "agrees"',
        ("tests/report/test_ch4.py::test_sweep_verdict_rule_on_hand_made_runs",),
    ),
)


def _env() -> dict[str, str]:
    return {**os.environ, **ENV}


def _run_tests(tests: tuple[str, ...], timeout: float) -> tuple[int, float, str]:
    t0 = time.monotonic()
    try:
        proc = subprocess.run(
            [*PYTEST, *tests],
            cwd=ROOT,
            env=_env(),
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
    except subprocess.TimeoutExpired:
        return -1, time.monotonic() - t0, "timed out"
    return proc.returncode, time.monotonic() - t0, proc.stdout[-2000:] + proc.stderr[-2000:]


class _Restore:
    """Keep the original text of the files about to be mutated; put it back on exit."""

    def __init__(self, paths: list[Path]) -> None:
        self.saved = {p: p.read_bytes() for p in paths}

    def __enter__(self) -> _Restore:
        signal.signal(signal.SIGTERM, self._on_term)
        return self

    @staticmethod
    def _on_term(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    def __exit__(self, *exc: object) -> None:
        for p, data in self.saved.items():
            if p.read_bytes() != data:
                p.write_bytes(data)


def known(args: argparse.Namespace) -> int:
    selected = [k for k in KNOWN if not args.match or re.search(args.match, k.name)]
    paths = sorted({ROOT / k.path for k in selected})
    survivors = []
    with _Restore(paths) as saved:
        for k in selected:
            path = ROOT / k.path
            text = saved.saved[path].decode()
            parts = text.split(k.old)
            if len(parts) <= k.nth + 1:
                print(f"MISSING  {k.name}: {k.old!r} not in {k.path} (source changed?)")
                survivors.append(k.name)
                continue
            mutated = k.old.join(parts[: k.nth + 1]) + k.new + k.old.join(parts[k.nth + 1 :])
            path.write_text(mutated)
            try:
                rc, dt, out = _run_tests(k.tests, args.timeout)
            finally:
                path.write_bytes(saved.saved[path])
            verdict = "killed" if rc != 0 else "SURVIVED"
            print(f"{verdict:8} {dt:6.1f} s  {k.name}")
            why = [ln for ln in out.splitlines() if ln.startswith(("FAILED", "ERROR", "E  "))]
            if args.verbose and why:
                print(f"{'':17}{why[0][:150]}")
            if rc == 0:
                survivors.append(k.name)
    # the unmutated code must pass the same tests, or a "kill" proves nothing
    tests = tuple(dict.fromkeys(t for k in selected for t in k.tests))
    rc, dt, out = _run_tests(tests, args.timeout)
    print(f"{'passes' if rc == 0 else 'FAILS':8} {dt:6.1f} s  the unmutated code, same tests")
    if rc != 0:
        print(out)
        return 1
    print(f"{len(selected) - len(survivors)} of {len(selected)} known mutants killed")
    return 1 if survivors else 0


def _config(name: str, group: Group, timeout: float) -> Path:
    BUILD.mkdir(parents=True, exist_ok=True)
    cmd = " ".join([*(f"'{a}'" if " " in a else a for a in PYTEST), *group.tests])
    excluded = ", ".join(f"'{e}'" for e in EXCLUDED_OPERATORS)
    text = (
        "[cosmic-ray]\n"
        f"module-path = [{', '.join(repr(s) for s in group.sources)}]\n"
        f"timeout = {timeout:.0f}\n"
        "excluded-modules = []\n"
        f'test-command = "{cmd}"\n\n'
        "[cosmic-ray.distributor]\n"
        'name = "local"\n\n'
        "[cosmic-ray.filters.operators-filter]\n"
        f"exclude-operators = [{excluded}]\n"
    )
    path = BUILD / f"{name}.toml"
    path.write_text(text)
    return path


def _tool(name: str) -> str:
    found = shutil.which(name, path=str(Path(PYTHON).parent)) or shutil.which(name)
    if found is None:
        raise SystemExit(
            f"{name} not found: install the mutation extra (pip install -e '.[mutate]')"
        )
    return found


def _sample(session: Path, n: int | None, seed: int) -> None:
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    if n is None:
        return
    with use_db(str(session), WorkDB.Mode.open) as db:
        pending = sorted(
            db.pending_work_items,
            key=lambda w: (
                w.mutations[0].module_path,
                w.mutations[0].operator_name,
                w.mutations[0].occurrence,
            ),
        )
        if len(pending) <= n:
            return
        keep = set(w.job_id for w in random.Random(seed).sample(pending, n))
        drop = [w.job_id for w in pending if w.job_id not in keep]
        db.set_multiple_results(
            drop, WorkResult(output="not sampled", worker_outcome=WorkerOutcome.SKIPPED)
        )


def _tally(session: Path) -> tuple[dict[str, int], list[str]]:
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome

    counts = {"killed": 0, "survived": 0, "incompetent": 0, "skipped": 0, "filtered": 0}
    survivors = []
    with use_db(str(session), WorkDB.Mode.open) as db:
        for item, result in db.completed_work_items:
            if result.worker_outcome == WorkerOutcome.SKIPPED:
                counts["skipped"] += 1
                counts["filtered"] += result.output != "not sampled"
            elif result.test_outcome == TestOutcome.SURVIVED:
                counts["survived"] += 1
                m = item.mutations[0]
                change = [
                    ln[1:].strip()
                    for ln in (result.diff or "").splitlines()
                    if ln[:1] in "+-" and ln[:3] not in ("+++", "---")
                ]
                survivors.append(
                    f"{m.module_path}:{m.start_pos[0]} {m.operator_name.removeprefix('core/')}: "
                    f"`{' -> '.join(change)}`"
                )
            elif result.test_outcome == TestOutcome.INCOMPETENT:
                counts["incompetent"] += 1
            else:
                counts["killed"] += 1  # the tests failed or timed out
    return counts, sorted(survivors)


def run(args: argparse.Namespace) -> int:
    names = args.groups or list(GROUPS)
    unknown = [g for g in names if g not in GROUPS]
    if unknown:
        print(f"unknown group(s) {', '.join(unknown)}; choose from {', '.join(GROUPS)}")
        return 2
    cosmic = _tool("cosmic-ray")
    lines = ["| group | mutants | run | killed | survived | incompetent | score | time |"]
    lines.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
    all_survivors = []
    killed = executed = 0
    for name in names:
        group = GROUPS[name]
        rc, base, out = _run_tests(group.tests, 1800.0)
        if rc != 0:
            print(f"{name}: the unmutated code fails its tests with the JIT disabled:\n{out}")
            return 1
        print(f"{name}: baseline {base:.1f} s")
        cfg = _config(name, group, max(60.0, 4.0 * base))
        session = BUILD / f"{name}.sqlite"
        resume = args.resume and session.is_file()
        if not resume:
            session.unlink(missing_ok=True)
        sources = [ROOT / s for s in group.sources]
        files = [f for s in sources for f in ([s] if s.is_file() else sorted(s.rglob("*.py")))]
        t0 = time.monotonic()
        with _Restore(files):
            if not resume:
                subprocess.run([cosmic, "init", str(cfg), str(session)], cwd=ROOT, check=True)
                subprocess.run(
                    [_tool("cr-filter-operators"), str(session), str(cfg)], cwd=ROOT, check=True
                )
                subprocess.run([_tool("cr-filter-pragma"), str(session)], cwd=ROOT, check=True)
                _sample(session, args.sample, args.seed)
            subprocess.run(
                [cosmic, "exec", str(cfg), str(session)], cwd=ROOT, env=_env(), check=True
            )
        elapsed = time.monotonic() - t0
        counts, survivors = _tally(session)
        ran = counts["killed"] + counts["survived"]
        # after the operator filter: run, incompetent, or left out of the sample
        eligible = ran + counts["incompetent"] + counts["skipped"] - counts["filtered"]
        score = counts["killed"] / ran if ran else float("nan")
        lines.append(
            f"| {name} | {eligible} | {ran} | {counts['killed']} | {counts['survived']} | "
            f"{counts['incompetent']} | {score:.0%} | {elapsed / 60:.0f} min |"
        )
        all_survivors += [f"- {s}" for s in survivors]
        print(lines[-1])
        killed += counts["killed"]
        executed += ran
    total_score = killed / executed if executed else float("nan")
    lines.append(f"| all | | {executed} | {killed} | {executed - killed} | | {total_score:.0%} | |")
    sample = (
        "all"
        if args.sample is None
        else f"a random sample of {args.sample} per group (seed {args.seed})"
    )
    report = (
        f"# Mutation score ({sample} mutants)\n\n"
        + "\n".join(lines)
        + "\n\nSurviving mutants (file:line operator):\n\n"
        + ("\n".join(all_survivors) or "none")
        + "\n"
    )
    (BUILD / "report.md").write_text(report)
    print(report)
    if args.fail_under is not None and total_score < args.fail_under / 100.0:
        print(f"score {total_score:.0%} is under {args.fail_under:g} %")
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    k = sub.add_parser("known", help="check that every hand-found mutant is killed")
    k.add_argument("--match", help="only the known mutants whose name matches this regex")
    k.add_argument("--timeout", type=float, default=600.0, help="per test run [s]")
    k.add_argument("-v", "--verbose", action="store_true", help="show why each test failed")
    r = sub.add_parser("run", help="cosmic-ray over module groups")
    r.add_argument("groups", nargs="*", help=f"groups to mutate (default all): {', '.join(GROUPS)}")
    r.add_argument("--sample", type=int, help="run a random sample of N mutants per group")
    r.add_argument("--seed", type=int, default=0, help="seed of the sample")
    r.add_argument(
        "--resume", action="store_true", help="go on with a group's existing session, if any"
    )
    r.add_argument("--fail-under", type=float, help="exit 1 if the total score [%%] is lower")
    args = parser.parse_args(argv)
    return known(args) if args.command == "known" else run(args)


if __name__ == "__main__":
    sys.exit(main())

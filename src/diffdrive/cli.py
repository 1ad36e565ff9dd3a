# PYTHON_ARGCOMPLETE_OK (argcomplete's global completion looks for this marker)
"""The ``diffdrive`` command: the only module that talks to the terminal.

Exit codes: 0 success (for ``run`` and ``hil``: every run reached its goal), 3 a run timed
out, 4 a run collided, 5 a run ended invalid (a non-finite command), 2 bad input (a message,
never a traceback), 130 interrupted, 1 anything else.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from . import __version__

__all__ = ["main"]

EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT = 0, 1, 2
EXIT_TIMEOUT, EXIT_COLLIDED, EXIT_INVALID, EXIT_INTERRUPTED = 3, 4, 5, 130

#: A run's status -> the exit status of ``run``; a sweep exits with its worst run's.
STATUS_EXIT = {"goal": EXIT_OK, "timeout": EXIT_TIMEOUT, "collided": EXIT_COLLIDED}
_SEVERITY = (EXIT_OK, EXIT_TIMEOUT, EXIT_COLLIDED, EXIT_INVALID)

EXIT_CODES_HELP = """exit status:
  0  done (run, hil: every run reached its goal)
  3  a run timed out        4  a run collided        5  a run ended invalid
  2  bad input (one line on stderr, never a traceback)
  130 interrupted (Ctrl-C)  1  anything else"""


def _status_exit(statuses: Sequence[str]) -> int:
    """The exit status for runs that ended with ``statuses``: the worst one's."""
    codes = [STATUS_EXIT.get(s, EXIT_INVALID) for s in statuses]
    return max(codes, key=_SEVERITY.index, default=EXIT_OK)


def strict_json(data: Any) -> str:
    """``data`` as strict JSON text (RFC 8259): no NaN or Infinity.

    A non-finite number becomes ``null`` and its key path is listed, with the value, under
    ``"null_reasons"`` of the enclosing top-level mapping (of each mapping of a top-level
    list), e.g. ``{"odometry_error": null, "null_reasons": {"odometry_error": "nan"}}``.
    """
    import math

    def clean(value: Any, path: str, reasons: dict[str, str]) -> Any:
        if isinstance(value, float) and not math.isfinite(value):
            reasons[path or "(value)"] = repr(value)
            return None
        if isinstance(value, dict):
            return {
                k: clean(v, f"{path}.{k}" if path else str(k), reasons) for k, v in value.items()
            }
        if isinstance(value, list | tuple):
            return [clean(v, f"{path}[{i}]", reasons) for i, v in enumerate(value)]
        return value

    def top(value: Any) -> Any:
        reasons: dict[str, str] = {}
        out = clean(value, "", reasons)
        if reasons and isinstance(out, dict):
            out["null_reasons"] = {k: f"not a finite number ({v})" for k, v in reasons.items()}
        return out

    cleaned = [top(v) for v in data] if isinstance(data, list) else top(data)
    return json.dumps(cleaned, indent=2, allow_nan=False, default=str) + "\n"


class UsageError(Exception):
    """Bad input from the command line: reported in one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # argparse exits with 2 too; keep its message short
        self.print_usage(sys.stderr)
        print(f"diffdrive: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


def _console(stderr: bool = False) -> Any:
    from rich.console import Console

    stream = sys.stderr if stderr else sys.stdout
    if not stream.isatty():  # piped: tables take the width they need, never cut to 80
        return Console(stderr=stderr, highlight=False, soft_wrap=True, width=100_000)
    return Console(stderr=stderr, highlight=False, soft_wrap=True)


@contextlib.contextmanager
def _progress_bar(what: str) -> Iterator[Callable[[int, int, str], None]]:
    """A rich progress bar on stderr; yields ``update(done, total, description)``."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=_console(stderr=True),
        transient=True,
    ) as bar:
        task = bar.add_task(what, total=None)

        def update(done: int, total: int, description: str) -> None:
            bar.update(task, completed=done, total=total, description=description)

        yield update


def _default_out(name: str) -> Path:
    """``out/<name>``: a scenario's name is a label, made into one safe folder name."""
    from .scenarios.guard import safe_folder_name

    return Path("out") / safe_folder_name(name)


def _check_out(out: Path, *, folder: bool = True) -> Path:
    """Refuse an ``--out`` that cannot be written, before any work starts.

    ``folder``: ``out`` is a folder (created later); otherwise a file in a folder.
    """
    if "\x00" in str(out):
        raise UsageError("--out: a path cannot contain a NUL character")
    try:
        if folder and out.exists() and not out.is_dir():
            raise UsageError(f"--out {out}: exists and is not a folder; give a folder")
        if not folder and out.is_dir():
            raise UsageError(f"--out {out}: is a folder; give a file name")
        parent = out if folder else out.parent
        while not parent.exists():
            if parent.is_symlink():  # a dangling link
                raise UsageError(f"--out {out}: {parent} is a broken link")
            parent = parent.parent
        if not parent.is_dir():
            raise UsageError(f"--out {out}: {parent} is not a folder")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise UsageError(f"--out {out}: cannot write in {parent} (permission denied)")
    except OSError as exc:  # e.g. a name longer than the file system allows
        raise UsageError(f"--out {out}: {exc.strerror or exc}") from None
    return out


@contextlib.contextmanager
def _run_progress(enabled: bool, what: str) -> Iterator[None]:
    """A progress bar on stderr for runs expected to take more than about 2 s."""
    from .sim.slices import reporting

    if not enabled:
        yield
        return
    import time

    t0 = time.monotonic()
    state: dict[str, Any] = {}

    def tick(done: int, total: int) -> None:
        if "bar" not in state:
            elapsed = time.monotonic() - t0
            if elapsed < 0.5 or elapsed * total / max(done, 1) < 2.0:
                return
            from rich.progress import BarColumn, Progress, TimeElapsedColumn, TimeRemainingColumn

            bar = Progress(
                "[progress.description]{task.description}",
                BarColumn(),
                "[progress.percentage]{task.percentage:>3.0f}%",
                TimeElapsedColumn(),
                TimeRemainingColumn(),
                console=_console(stderr=True),
                transient=True,
            )
            bar.start()
            from rich.markup import escape

            state["bar"], state["task"] = bar, bar.add_task(escape(what), total=total)
        state["bar"].update(state["task"], completed=done, total=total)

    try:
        with reporting(tick):
            yield
    finally:
        if "bar" in state:
            state["bar"].stop()


def _fmt(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, list):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return str(value)


def _label(scenario: Any) -> str:
    """The folder name of one run of a sweep: the part of its name in brackets."""
    from .scenarios.guard import safe_folder_name

    name = scenario.name
    if "[" in name and name.endswith("]"):
        name = name[name.index("[") + 1 : -1]
    return safe_folder_name(name.replace(",", "_"))


def _write_run(traj: Any, out: Path, plot: bool, world: Any = None) -> list[Path]:
    from .sim.trajectory import atomic_write_text

    written = [traj.to_csv(out / "trajectory.csv")]
    written.append(atomic_write_text(out / "summary.json", strict_json(traj.summary())))
    if plot:
        from .plotting.trajectory import save_figure

        written.append(save_figure(traj.plot(world=world), out / "trajectory.png"))
    return written


def cmd_run(args: argparse.Namespace) -> int:
    """Run a scenario (or each run of a sweep) and write trajectory, summary and figure."""
    import time

    from .controllers.base import CompiledController
    from .provenance import claim, record
    from .scenarios import load_scenarios
    from .sim import simulate, simulate_batch
    from .sim.budget import SHOW_ABOVE_BYTES
    from .sim.trajectory import atomic_write_text

    t0 = time.monotonic()
    if args.out:
        _check_out(Path(args.out))
    from .scenarios.team import is_team_source

    if is_team_source(args.scenario):  # several robots in one world
        return _run_team(args)
    scenarios = load_scenarios(args.scenario, args.set or [])
    base_name = scenarios[0].name.split("[", 1)[0]
    out = _check_out(Path(args.out) if args.out else _default_out(base_name))
    claim(out, "run", force=args.force)
    budget = _budget(args.scenario, scenarios)  # refused here, before the run, when too large
    if budget.peak_bytes > SHOW_ABOVE_BYTES and not args.quiet:
        print(f"diffdrive: {budget.describe()}", file=sys.stderr)
    runs = f"{len(scenarios)} runs" if len(scenarios) > 1 else "1 run"
    with _run_progress(not args.quiet and sys.stderr.isatty(), f"running {base_name} ({runs})"):
        if len(scenarios) == 1:
            trajs = [simulate(scenarios[0])]
        elif all(isinstance(sc.controller, CompiledController) for sc in scenarios):
            try:
                trajs = simulate_batch(scenarios)
            except ValueError:  # runs that cannot share a batch run one by one
                trajs = [simulate(sc) for sc in scenarios]
        else:
            trajs = [simulate(sc) for sc in scenarios]
    written: list[Path] = []
    summaries = [t.summary() for t in trajs]
    if len(trajs) == 1:
        written += _write_run(trajs[0], out, not args.no_plot, scenarios[0].world)
    else:
        for sc, traj in zip(scenarios, trajs, strict=True):
            written += _write_run(traj, out / _label(sc), False)
        written.append(atomic_write_text(out / "summary.json", strict_json(summaries)))
        if not args.no_plot:
            from .plotting.trajectory import draw_world, new_figure, save_figure

            ax = new_figure().add_subplot()
            draw_world(ax, scenarios[0].world)
            for sc, traj in zip(scenarios, trajs, strict=True):
                ax.plot(traj.pose[:, 0], traj.pose[:, 1], label=_label(sc))
            ax.plot(trajs[0].goal[0], trajs[0].goal[1], "*", color="k", ms=12, label="goal")
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
            ax.set_aspect("equal", adjustable="datalim")
            ax.legend(fontsize="small")
            ax.set_title(base_name)
            written.append(save_figure(ax.figure, out / "trajectory.png"))
    written.append(
        record(
            out,
            written,
            scenarios=scenarios,
            command=["diffdrive", *(args.argv or [])],
            source=args.scenario,
            source_text=_source_text(args.scenario),
            overrides=args.set or [],
            wall_time=time.monotonic() - t0,
        )
    )
    if args.json:
        sys.stdout.write(strict_json(summaries[0] if len(trajs) == 1 else summaries))
    elif not args.quiet:
        from rich.markup import escape
        from rich.table import Table

        keys = ("status", "time_to_goal", "final_distance", "path_length", "odometry_error")
        table = Table(title=escape(base_name))
        table.add_column("run")
        for key in keys:
            table.add_column(key)
        for sc, summ in zip(scenarios, summaries, strict=True):
            run_name = escape(_label(sc) if len(trajs) > 1 else sc.name)
            table.add_row(run_name, *(_fmt(summ[k]) for k in keys))
        con = _console()
        con.print(table)
        con.print(f"wrote {len(written)} files under {escape(str(out))}")
    return _status_exit([t.status for t in trajs])


def _run_team(args: argparse.Namespace) -> int:
    """``diffdrive run`` of a file with a ``robots:`` list: per-robot CSVs, team summary."""
    import time

    from .multi import simulate_team
    from .multi.output import write_team_run
    from .provenance import claim, record
    from .scenarios.team import load_team

    t0 = time.monotonic()
    team = load_team(args.scenario, args.set or [])
    out = _check_out(Path(args.out) if args.out else _default_out(team.name))
    claim(out, "run", force=args.force)
    with _run_progress(not args.quiet and sys.stderr.isatty(), f"running {team.name}"):
        result = simulate_team(team)
    written = list(write_team_run(result, out, plot=not args.no_plot))
    written.append(
        record(  # one run.json for the team: every robot's resolved scenario, in order
            out,
            written,
            scenarios=team.members,
            command=["diffdrive", *(args.argv or [])],
            source=args.scenario,
            source_text=_source_text(args.scenario),
            overrides=args.set or [],
            wall_time=time.monotonic() - t0,
            extra={"robots": list(team.names)},
        )
    )
    summary = result.summary()
    if args.json:
        sys.stdout.write(strict_json(summary))
    elif not args.quiet:
        from rich.markup import escape
        from rich.table import Table

        keys = ("status", "time_to_goal", "final_distance", "path_length", "robot_clearance")
        table = Table(title=escape(team.name))
        table.add_column("robot")
        for key in keys:
            table.add_column(key)
        for name, row in summary["per_robot"].items():
            table.add_row(escape(name), *(_fmt(row[k]) for k in keys))
        con = _console()
        con.print(table)
        con.print(
            f"team: all reached {summary['all_reached']}, first arrival "
            f"{_fmt(summary['first_arrival'])} s, last {_fmt(summary['last_arrival'])} s, "
            f"closest approach {_fmt(summary['closest_approach'])} m, "
            f"contacts {summary['contacts']}"
        )
        con.print(f"wrote {len(written)} files under {escape(str(out))}")
    return _status_exit([t.status for t in result.trajectories])


def _budget(source: str, scenarios: Any) -> Any:
    """The recording's memory estimate; too large is bad input naming the file."""
    from .params import ParameterError
    from .sim.budget import recording_budget

    try:
        return recording_budget(scenarios)
    except ParameterError as exc:
        raise UsageError(f"{source}: {exc}") from None


def _source_text(scenario: str) -> str | None:
    from .scenarios.loader import resolve_scenario

    try:
        return resolve_scenario(scenario)[1]
    except ValueError:  # pragma: no cover - it was read a moment ago
        return None


def cmd_scenarios(args: argparse.Namespace) -> int:
    """List the packaged scenarios, one line each."""
    import re
    import warnings

    from .scenarios import list_packaged, load_scenarios
    from .scenarios.team import list_teams, load_team

    lines = []
    for name in list_teams():  # several robots in one world
        team = load_team(name)
        first = " ".join(team.description.split())
        first = re.split(r" \(|: |\. ", first, maxsplit=1)[0]
        lines.append(f"{name}\tteam of {team.size}\t1 run\t{first[:80]}")
    for name in list_packaged():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # listing is not running
            scs = load_scenarios(name)
        sc = scs[0]
        ctrl = getattr(sc.controller, "name", "python")
        runs = f"{len(scs)} runs" if len(scs) > 1 else "1 run"
        text = " ".join(sc.description.split())
        first = re.split(r" \(|: |\. ", text, maxsplit=1)[0]
        lines.append(f"{name}\t{ctrl}\t{runs}\t{first[:80]}")
    _emit("\n".join(lines) + "\n", args.out)
    return EXIT_OK


def _emit(text: str, out: str | None) -> None:
    """Print ``text``, or write it to the file ``out`` and say so on stderr."""
    if out:
        from .sim.trajectory import atomic_write_text

        path = atomic_write_text(Path(out), text)
        print(f"wrote {path}", file=sys.stderr)
    else:
        sys.stdout.write(text)


def cmd_check(args: argparse.Namespace) -> int:
    """Validate a scenario file; print what is wrong, or that it is valid."""
    from .scenarios import load_scenarios
    from .sim.budget import SHOW_ABOVE_BYTES

    if args.out:
        _check_out(Path(args.out), folder=False)
    from .scenarios.team import is_team_source, load_team

    if is_team_source(args.scenario):  # several robots: checked robot by robot
        team = load_team(args.scenario, args.set or [])
        laws = sorted({getattr(m.controller, "name", "python") for m in team.members})
        if args.json:
            _emit(
                strict_json(
                    {
                        "scenario": args.scenario,
                        "ok": True,
                        "name": team.name,
                        "robots": team.size,
                        "controllers": laws,
                    }
                ),
                args.out,
            )
        else:
            _emit(
                f"{args.scenario}: ok ({team.name}: {team.size} robots, {', '.join(laws)})\n",
                args.out,
            )
        return EXIT_OK
    scs = load_scenarios(args.scenario, args.set or [])
    budget = _budget(args.scenario, scs)  # what `run` would refuse, `check` refuses too
    sc = scs[0]
    if args.json:
        verdict = {
            "scenario": args.scenario,
            "ok": True,
            "name": sc.name.split("[", 1)[0],
            "controller": getattr(sc.controller, "name", "python"),
            "model": sc.robot.model,
            "duration": sc.sim.duration,
            "runs": len(scs),
            "recorded_rows": budget.rows,
            "memory_bytes": budget.peak_bytes,
        }
        _emit(strict_json(verdict), args.out)
        return EXIT_OK
    runs = f", a sweep of {len(scs)} runs" if len(scs) > 1 else ""
    memory = f"; {budget.describe()}" if budget.peak_bytes > SHOW_ABOVE_BYTES else ""
    _emit(
        f"{args.scenario}: ok ({sc.name.split('[', 1)[0]}: "
        f"{getattr(sc.controller, 'name', 'python')}, {sc.robot.model} model, "
        f"{sc.sim.duration:g} s{runs}{memory})\n",
        args.out,
    )
    return EXIT_OK


def cmd_analyze(args: argparse.Namespace) -> int:
    """Print the Chapter 4 analysis tables, or write them as JSON."""
    from .analysis.report import analyze, analyze_scenario, format_robot_text, format_text

    if args.scenario is None:
        if args.set:
            raise UsageError("--set needs a SCENARIO")
        result = analyze()
    else:
        result = analyze_scenario(args.scenario, args.set or [])
    if args.json:
        text = strict_json(result)
    else:
        text = format_text(result) if args.scenario is None else format_robot_text(result)
        text = text if text.endswith("\n") else text + "\n"
    _emit(text, args.out)
    return EXIT_OK


def cmd_reproduce(args: argparse.Namespace) -> int:
    """Regenerate every figure and table of the thesis into a report."""
    from .report.build import reproduce

    out = _check_out(Path(args.out))
    quiet = args.quiet or not sys.stderr.isatty()
    how = {"only": args.only, "n_jobs": args.jobs, "force": args.force, "command": args.argv}
    if quiet:
        result = reproduce(out, **how)
    else:
        with _progress_bar("reproducing") as update:

            def tick(fig: str, done: int, total: int) -> None:
                update(done, total, f"done {fig}")

            result = reproduce(out, progress=tick, **how)
    if not args.quiet:
        from rich.console import Console

        from .report.console import print_results

        # tables wrap (never cut) at the terminal's width, or 100 columns when piped
        con = Console(highlight=False, width=None if sys.stdout.isatty() else 100)
        print_results(con, result.results, seconds=result.seconds)
        con.print(f"wrote {out / 'index.html'} and {out / 'results.json'}")
    for fig in result.errors:
        first = result.results[fig]["explanation"].splitlines()[0]
        print(f"diffdrive: error: {fig} failed: {first}", file=sys.stderr)
    return EXIT_FAIL if result.errors else EXIT_OK


def cmd_compile(args: argparse.Namespace) -> int:
    """Fill the numba cache with the compiled code of the packaged scenarios and reproduce."""
    from .precompile import precompile

    if args.jobs < 1:
        raise UsageError(f"--jobs must be at least 1, got {args.jobs}")
    if not args.quiet and sys.stderr.isatty():
        with _progress_bar("compiling") as update:

            def tick(done: int, total: int) -> None:
                update(done, total, "compiling loop copies")

            summary = precompile(args.jobs, args.only, progress=tick)
    else:
        summary = precompile(args.jobs, args.only)
    if not args.quiet:
        print(summary.describe())
    return EXIT_OK


def cmd_compare(args: argparse.Namespace) -> int:
    """Run every behaviour on every packaged world; write compare.csv and compare.md."""
    import time

    from .compare import compare_scenarios, run_compare
    from .provenance import claim, record

    t0 = time.monotonic()
    out = _check_out(Path(args.out))
    claim(out, "compare", force=args.force)
    rows = run_compare(out, quiet=True)
    record(
        out,
        [out / "compare.csv", out / "compare.md"],
        scenarios=compare_scenarios(),
        command=["diffdrive", *(args.argv or [])],
        wall_time=time.monotonic() - t0,
    )
    if args.json:
        sys.stdout.write(strict_json(rows))
    elif not args.quiet:
        from rich.table import Table

        columns = {  # short headings so the table fits a terminal
            "world": "world",
            "behaviour": "behaviour",
            "status": "status",
            "time_to_goal": "time (s)",
            "path_length": "path (m)",
            "min_clearance": "clearance (m)",
            "mode_switches": "switches",
            "heading_reversals": "reversals",
        }
        table = Table(title="behaviours on worlds")
        for heading in columns.values():
            table.add_column(heading, overflow="fold")
        for row in rows:
            table.add_row(*(_fmt(row.get(k)) for k in columns))
        con = _console()
        con.print(table)
        con.print(f"wrote {out / 'compare.csv'} and {out / 'compare.md'}")
    return EXIT_OK


def cmd_hil(args: argparse.Namespace) -> int:
    """Run a firmware example on the emulated ATmega328P against the simulated robot."""
    import time

    from .embedded.hil import HILError, default_scenario, run_hil
    from .provenance import claim, record

    t0 = time.monotonic()
    scenario: Any = None
    if args.scenario:
        from .scenarios import load_scenarios

        scenario = load_scenarios(args.scenario, args.set or [])[0]
    out = _check_out(Path(args.out) if args.out else _default_out(f"hil-{args.example}"))
    claim(out, "hil", force=args.force)
    try:
        if args.serial:
            from .embedded.hil_serial import serve_serial

            summary = serve_serial(
                args.example,
                scenario,
                out,
                args.duration,
                announce=lambda path: print(f"serial: {path}", flush=True),
            )
        else:
            summary = run_hil(args.example, scenario, out, duration=args.duration)
        used = scenario if scenario is not None else default_scenario(args.example)
    except HILError as exc:
        raise UsageError(str(exc)) from None
    except ValueError as exc:  # e.g. a kinematic robot: the firmware needs the dynamic model
        raise UsageError(str(exc)) from None
    record(
        out,
        [Path(p) for p in summary.get("written", [])],
        scenarios=[used],
        command=["diffdrive", *(args.argv or [])],
        source=args.scenario,
        source_text=_source_text(args.scenario) if args.scenario else None,
        overrides=args.set or [],
        wall_time=time.monotonic() - t0,
        extra={"example": args.example, "duration_s": args.duration},
    )
    if not args.quiet:
        hil = summary.get("hil", {})
        print(
            f"{args.example}: {summary['status']}, final distance "
            f"{summary['final_distance']:.4f} m, odometry error {summary['odometry_error']:.4f} m"
        )
        for key in sorted(k for k in hil if "cycles" in k or "share" in k or "load" in k):
            print(f"  {key}: {_fmt(hil[key])}")
        print(f"wrote {', '.join(summary.get('written', []))}")
    if args.serial and summary.get("status") == "timeout":  # the goal came over the link
        return EXIT_OK
    return _status_exit([str(summary.get("status", "invalid"))])


def cmd_animate(args: argparse.Namespace) -> int:
    """Animate a scenario's run into a GIF (or an MP4 with ffmpeg)."""
    import time

    from .plotting.animate import animate
    from .provenance import manifest_for_file, record
    from .scenarios import load_scenarios
    from .scenarios.team import is_team_source

    t0 = time.monotonic()
    if is_team_source(args.scenario):  # several robots: each in its own colour and trail
        from .plotting.team import animate_team
        from .scenarios.team import load_team

        team = load_team(args.scenario, args.set or [])
        out = (
            _check_out(Path(args.out), folder=False)
            if args.out
            else _check_out(_default_out(team.name)) / "animation.gif"
        )
        path = animate_team(team, out, fps=args.fps, max_frames=args.max_frames)
        if not args.quiet:
            print(f"wrote {path}")
        return EXIT_OK
    if args.out:
        out = _check_out(Path(args.out), folder=False)
    scenario = load_scenarios(args.scenario, args.set or [])[0]
    if not args.out:
        out = _check_out(_default_out(scenario.name.split("[", 1)[0])) / "animation.gif"
    path = animate(
        args.scenario, out, fps=args.fps, max_frames=args.max_frames, overrides=args.set or []
    )
    record(  # one file: its record beside it (animation.run.json), not the folder's run.json
        path.parent,
        [path],
        scenarios=[scenario],
        command=["diffdrive", *(args.argv or [])],
        source=args.scenario,
        source_text=_source_text(args.scenario),
        overrides=args.set or [],
        wall_time=time.monotonic() - t0,
        extra={"fps": args.fps, "max_frames": args.max_frames},
        manifest=manifest_for_file(path),
    )
    if not args.quiet:
        print(f"wrote {path}")
    return EXIT_OK


def cmd_sweep(args: argparse.Namespace) -> int:
    """Run a grid of parameter values as one batch (or on a Dask cluster)."""
    from .sweep import run_sweep

    if not args.param:
        raise UsageError("give at least one --param key.path=start:stop:count")
    if args.scheduler is not None:
        import re

        if not re.fullmatch(r"([a-z][a-z0-9+.-]*://)?[^\s/:]+:\d{1,5}/?", args.scheduler):
            raise UsageError(
                f"--scheduler {args.scheduler[:60]!r}: expected a Dask scheduler address "
                "HOST:PORT or tcp://HOST:PORT, e.g. tcp://127.0.0.1:8786"
            )
    import time

    from .provenance import claim, record
    from .scenarios import load_scenarios

    t0 = time.monotonic()
    base = args.scenario.replace("/", "-").removesuffix(".yaml")
    out = _check_out(Path(args.out) if args.out else _default_out(f"sweep-{Path(base).name}"))
    claim(out, "sweep", force=args.force)
    quiet = args.quiet or not sys.stderr.isatty()

    def run(progress: Any = None) -> Path:
        return run_sweep(
            args.scenario,
            args.param,
            out,
            overrides=args.set or [],
            scheduler=args.scheduler,
            chunk_size=args.chunk_size,
            progress=progress,
        )

    if quiet:
        csv_path = run()
    else:
        with _progress_bar("sweeping") as update:
            csv_path = run(lambda done, total: update(done, total, "sweeping"))
    figure = csv_path.with_name("sweep.png")
    record(
        out,
        [csv_path, *([figure] if figure.is_file() else [])],
        scenarios=load_scenarios(args.scenario, args.set or [])[:1],  # before the axes
        command=["diffdrive", *(args.argv or [])],
        source=args.scenario,
        source_text=_source_text(args.scenario),
        overrides=args.set or [],
        wall_time=time.monotonic() - t0,
        extra={"axes": list(args.param), "chunk_size": args.chunk_size},
    )
    if args.json or not args.quiet:
        import csv

        with csv_path.open() as fh:
            rows = list(csv.DictReader(fh))
    if args.json:
        sys.stdout.write(strict_json([{k: _typed(v) for k, v in r.items()} for r in rows]))
    elif not args.quiet:
        reached = sum(r.get("reached_goal") == "true" for r in rows)
        collided = sum(r.get("collided") == "true" for r in rows)
        print(f"{len(rows)} runs: {reached} reached the goal, {collided} collided")
        print(f"wrote {csv_path} and {csv_path.with_name('sweep.png')}")
    return EXIT_OK


def cmd_calibrate(args: argparse.Namespace) -> int:
    """UMBmark on recorded square runs: the wheel-diameter ratio and effective separation."""
    from .estimation.umbmark import load_square_run, umbmark

    runs = [load_square_run(f) for f in args.runs]
    cal = umbmark(runs, side=args.side, wheel_separation=args.wheel_separation)
    summary = cal.summary()
    if args.json:
        _emit(json.dumps(summary, indent=2) + "\n", args.out)
        return EXIT_OK
    fo = cal.first_order
    text = (
        f"UMBmark: {cal.n_cw} cw and {cal.n_ccw} ccw runs round a {cal.side:g} m square\n"
        f"  end-point error centres [m]: cw ({cal.centre_cw[0]:+.4f}, {cal.centre_cw[1]:+.4f}),"
        f" ccw ({cal.centre_ccw[0]:+.4f}, {cal.centre_ccw[1]:+.4f})\n"
        f"  diameter ratio E_d = D_R/D_L = {cal.diameter_ratio:.5f} (first order {fo[0]:.5f})\n"
        f"  separation factor E_b = {cal.separation_factor:.5f} (first order {fo[1]:.5f}):"
        f" effective separation {cal.separation_factor * args.wheel_separation:.5f} m\n"
        f"  radius factors: left {summary['left_radius_factor']:.5f},"
        f" right {summary['right_radius_factor']:.5f}\n"
        f"  largest end-point error: {cal.max_error_before:.4f} m before,"
        f" {cal.max_error_after:.4f} m with the corrections\n"
    )
    _emit(text, args.out)
    return EXIT_OK


def _typed(text: str | None) -> Any:
    """A CSV cell as JSON wants it: true/false, a number, null for empty, else the text."""
    if text is None or text == "":
        return None
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="diffdrive",
        description="Simulate, analyse and reproduce differential-drive robot control.",
        epilog=EXIT_CODES_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"diffdrive {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    examples = {
        "run": [
            "diffdrive run go-to-point",
            "diffdrive run my.yaml --set controller.k_s=0.3 --out out/try --no-plot",
            "diffdrive run thesis/fig4.16 --json | jq '.[].status'",
        ],
        "scenarios": ["diffdrive scenarios", "diffdrive scenarios --out list.tsv"],
        "analyze": [
            "diffdrive analyze",
            "diffdrive analyze thesis/fig4.20 --set robot.wheel_loop.kp=30",
            "diffdrive analyze my.yaml --json --out analysis.json",
        ],
        "reproduce": ["diffdrive reproduce", "diffdrive reproduce --only fig4.16 --out out/r"],
        "compare": ["diffdrive compare", "diffdrive compare --json --quiet > compare.json"],
        "hil": ["diffdrive hil go_to_point", "diffdrive hil go_to_pose --duration 30"],
        "animate": [
            "diffdrive animate go-to-point",
            "diffdrive animate worlds/maze --out maze.mp4 --fps 30",
        ],
        "sweep": [
            "diffdrive sweep go-to-point --param controller.k_s=0.1:0.7:7",
            "diffdrive sweep go-to-point --param controller.k_s=0.1,0.3 --param "
            "controller.k_theta=0.5:1:3 --json",
        ],
        "check": ["diffdrive check my.yaml", "diffdrive check my.yaml --json"],
        "compile": ["diffdrive compile", "diffdrive compile --jobs 1 --only go-to-point"],
        "calibrate": [
            "diffdrive calibrate cw.csv ccw.csv",
            "diffdrive calibrate cw*.csv ccw*.csv --side 1.0 --json",
        ],
    }

    def add(name: str, **kwargs: Any) -> argparse.ArgumentParser:
        lines = "\n".join(f"  {e}" for e in examples[name])
        return sub.add_parser(
            name,
            epilog=f"examples:\n{lines}\n\n{EXIT_CODES_HELP}",
            formatter_class=argparse.RawDescriptionHelpFormatter,
            **kwargs,
        )

    def json_flag(p: argparse.ArgumentParser) -> None:
        p.add_argument("--json", action="store_true", help="print the result as JSON on stdout")

    def force_flag(p: argparse.ArgumentParser) -> None:
        p.add_argument(
            "--force",
            action="store_true",
            help="write into a folder holding another command's output (replacing its files)",
        )

    p = add("run", help="run a scenario and write trajectory.csv, summary.json, .png")
    p.add_argument("scenario", help="scenario file or packaged scenario name")
    p.add_argument("--out", help="output folder (default out/<scenario name>/)")
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY.PATH=VALUE",
        help="override a scenario value, e.g. controller.k_s=0.3 (repeatable)",
    )
    p.add_argument("--no-plot", action="store_true", help="do not draw trajectory.png")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    json_flag(p)
    force_flag(p)
    p.set_defaults(func=cmd_run)

    p = add("scenarios", help="list the packaged scenarios")
    p.add_argument("--out", help="write the list to this file")
    p.set_defaults(func=cmd_scenarios)

    p = add(
        "analyze",
        help="Chapter 4 analysis: plants, Table 4.1, margins, stability; or a scenario's robot",
    )
    p.add_argument(
        "scenario",
        nargs="?",
        help="analyse this scenario's motor, wheel loop and heading loop (default: the thesis)",
    )
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE")
    p.add_argument("--json", action="store_true", help="write JSON instead of text tables")
    p.add_argument("--out", help="write to this file instead of standard output")
    p.set_defaults(func=cmd_analyze)

    p = add("reproduce", help="regenerate the thesis's figures and tables as a report")
    p.add_argument("--out", default="out", help="output folder (default out/)")
    p.add_argument("--only", nargs="+", metavar="FIG", help="figure ids to run, e.g. fig4.16")
    p.add_argument(
        "--jobs",
        type=int,
        default=max(1, min(4, os.cpu_count() or 1)),
        help="worker processes (default: the CPU count, at most 4)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    force_flag(p)
    p.set_defaults(func=cmd_reproduce)

    p = add("compare", help="every behaviour on every world: compare.csv, compare.md")
    p.add_argument("--out", default="out/compare", help="output folder (default out/compare/)")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    json_flag(p)
    force_flag(p)
    p.set_defaults(func=cmd_compare)

    p = add("hil", help="a firmware example on an emulated ATmega328P against the simulated robot")
    p.add_argument("example", help="go_to_point, go_to_pose or avoid_obstacles")
    p.add_argument("scenario", nargs="?", help="scenario for the robot and world (optional)")
    p.add_argument("--out", help="output folder (default out/hil-<example>/)")
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE")
    p.add_argument("--duration", type=float, help="emulated seconds (default: the scenario's)")
    p.add_argument(
        "--serial",
        action="store_true",
        help="the board's UART on a pseudo-terminal (path printed) for diffdrive connect",
    )
    p.add_argument("--quiet", action="store_true")
    force_flag(p)
    p.set_defaults(func=cmd_hil)

    p = add("animate", help="animate a scenario's run (GIF, or MP4 with ffmpeg)")
    p.add_argument("scenario")
    p.add_argument("--out", help="FILE.gif or FILE.mp4 (default out/<name>/animation.gif)")
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE")
    p.add_argument("--fps", type=int, default=20, help="frames per second (default 20)")
    p.add_argument("--max-frames", type=int, default=300, help="at most this many frames")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_animate)

    p = add("sweep", help="a grid of parameter values as one batch: sweep.csv, .png")
    p.add_argument("scenario")
    p.add_argument(
        "--param",
        action="append",
        metavar="KEY.PATH=START:STOP:COUNT",
        help="a swept parameter, e.g. controller.k_s=0.1:0.7:4 or =0.1,0.3 (repeatable)",
    )
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE")
    p.add_argument("--out", help="output folder (default out/sweep-<name>/)")
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on a Dask distributed cluster (needs diffdrive[dask])",
    )
    p.add_argument("--chunk-size", type=int, help="grid points per batch (default: all)")
    p.add_argument("--quiet", action="store_true")
    json_flag(p)
    force_flag(p)
    p.set_defaults(func=cmd_sweep)

    p = add("calibrate", help="UMBmark odometry calibration from recorded cw and ccw square runs")
    p.add_argument("runs", nargs="+", help="trajectory CSVs (as diffdrive run writes them)")
    p.add_argument("--side", type=float, help="side of the square [m] (default: from the runs)")
    p.add_argument(
        "--wheel-separation",
        type=float,
        default=0.099,
        help="nominal wheel separation the odometry used [m] (default 0.099)",
    )
    p.add_argument("--json", action="store_true", help="write JSON instead of text")
    p.add_argument("--out", help="write to this file instead of standard output")
    p.set_defaults(func=cmd_calibrate)

    p = add("check", help="validate a scenario file")
    p.add_argument("scenario")
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE")
    p.add_argument("--out", help="write the verdict to this file")
    json_flag(p)
    p.set_defaults(func=cmd_check)

    p = add(
        "compile",
        help="compile ahead of time what the packaged scenarios and reproduce run (once, "
        "after installing)",
    )
    p.add_argument(
        "--jobs",
        type=int,
        default=os.cpu_count() or 1,
        help="processes to compile in (default: the CPU count)",
    )
    p.add_argument(
        "--only",
        nargs="+",
        metavar="NAME",
        help="compile only these runs: packaged scenarios or team worlds (e.g. go-to-point), "
        "WORLD:BEHAVIOUR of compare, wheel-steps, path-distance",
    )
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    p.set_defaults(func=cmd_compile)

    from .embedded.link import register_cli  # diffdrive connect: the robot over MAVLink

    register_cli(sub, EXIT_CODES_HELP)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``diffdrive`` console script; returns the exit status.

    With ``argv`` None (the console script, reading ``sys.argv``) the process is about to
    end: the collector's final pass over the compiled code's many objects (about 1 s) is
    skipped, so that Ctrl-C ends the command within half a second.
    """
    try:
        return _main(argv)
    finally:
        if argv is None:
            import gc

            gc.freeze()


def _complete(parser: argparse.ArgumentParser) -> None:
    """Answer the shell's completion request and exit (argcomplete); without it, do nothing."""
    try:
        import argcomplete
    except ImportError:  # the completion extra is not installed: nothing to offer
        return
    argcomplete.autocomplete(parser)


def _main(argv: Sequence[str] | None) -> int:
    parser = _build_parser()
    if "_ARGCOMPLETE" in os.environ:  # a shell asks for completions (diffdrive[completion])
        _complete(parser)
    args = parser.parse_args(argv)
    args.argv = list(sys.argv[1:] if argv is None else argv)
    func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
    if func is None:
        parser.print_help(sys.stderr)
        return EXIT_BAD_INPUT
    import warnings

    from .params import ParameterError
    from .report.build import ReproduceError
    from .scenarios import ScenarioError

    shown: list[str] = []
    hidden = [0]

    def _show(message: Any, category: Any, *_: Any, **__: Any) -> None:
        text = str(message)
        if text in shown:
            return
        if len(shown) >= 3:  # a sweep can warn for every grid point: say it once
            hidden[0] += 1
            return
        shown.append(text)
        print(f"diffdrive: warning: {text}", file=sys.stderr)

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            warnings.showwarning = _show
            try:
                return func(args)
            finally:
                if hidden[0]:
                    print(
                        f"diffdrive: warning: ... and {hidden[0]} more like these", file=sys.stderr
                    )
    except (ScenarioError, ParameterError, UsageError, ReproduceError) as exc:
        print(f"diffdrive: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:
        print(f"diffdrive: error: {exc}", file=sys.stderr)
        return EXIT_FAIL
    except KeyboardInterrupt:
        print("diffdrive: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

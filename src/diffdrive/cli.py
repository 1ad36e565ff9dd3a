"""The ``diffdrive`` command: the only module that talks to the terminal.

Exit codes: 0 success, 2 bad input (a message, never a traceback), 1 anything else.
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


class UsageError(Exception):
    """Bad input from the command line: reported in one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # argparse exits with 2 too; keep its message short
        self.print_usage(sys.stderr)
        print(f"diffdrive: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


def _console(stderr: bool = False) -> Any:
    from rich.console import Console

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
    return Path("out") / name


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
    name = scenario.name
    if "[" in name and name.endswith("]"):
        name = name[name.index("[") + 1 : -1]
    return "".join(c if c.isalnum() or c in "=.-_," else "_" for c in name).replace(",", "_")


def _write_run(traj: Any, out: Path, plot: bool, world: Any = None) -> list[Path]:
    from .sim.trajectory import atomic_write_text

    written = [traj.to_csv(out / "trajectory.csv")]
    text = json.dumps(traj.summary(), indent=2) + "\n"
    written.append(atomic_write_text(out / "summary.json", text))
    if plot:
        from .plotting.trajectory import save_figure

        ax = traj.plot(world=world)
        written.append(save_figure(ax.figure, out / "trajectory.png"))
    return written


def cmd_run(args: argparse.Namespace) -> int:
    """Run a scenario (or each run of a sweep) and write trajectory, summary and figure."""
    from .controllers.base import CompiledController
    from .scenarios import load_scenarios
    from .sim import simulate, simulate_batch
    from .sim.trajectory import atomic_write_text

    scenarios = load_scenarios(args.scenario, args.set or [])
    base_name = scenarios[0].name.split("[", 1)[0]
    out = Path(args.out) if args.out else _default_out(base_name)
    status = None
    if not args.quiet and sys.stderr.isatty():  # a spinner while the runs go
        runs = f"{len(scenarios)} runs" if len(scenarios) > 1 else "1 run"
        status = _console(stderr=True).status(f"running {base_name} ({runs})")
        status.start()
    try:
        if len(scenarios) == 1:
            trajs = [simulate(scenarios[0])]
        elif all(isinstance(sc.controller, CompiledController) for sc in scenarios):
            try:
                trajs = simulate_batch(scenarios)
            except ValueError:  # runs that cannot share a batch run one by one
                trajs = [simulate(sc) for sc in scenarios]
        else:
            trajs = [simulate(sc) for sc in scenarios]
    finally:
        if status is not None:
            status.stop()
    written: list[Path] = []
    if len(trajs) == 1:
        written += _write_run(trajs[0], out, not args.no_plot, scenarios[0].world)
    else:
        for sc, traj in zip(scenarios, trajs, strict=True):
            written += _write_run(traj, out / _label(sc), False)
        summaries = [t.summary() for t in trajs]
        text = json.dumps(summaries, indent=2) + "\n"
        written.append(atomic_write_text(out / "summary.json", text))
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
    if not args.quiet:
        from rich.table import Table

        keys = ("status", "time_to_goal", "final_distance", "path_length", "odometry_error")
        table = Table(title=base_name)
        table.add_column("run")
        for key in keys:
            table.add_column(key)
        for sc, traj in zip(scenarios, trajs, strict=True):
            summ = traj.summary()
            table.add_row(_label(sc) if len(trajs) > 1 else sc.name, *(_fmt(summ[k]) for k in keys))
        con = _console()
        con.print(table)
        con.print(f"wrote {len(written)} files under {out}")
    return EXIT_OK


def cmd_scenarios(args: argparse.Namespace) -> int:
    """List the packaged scenarios, one line each."""
    import re
    import warnings

    from .scenarios import list_packaged, load_scenarios

    lines = []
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

    scs = load_scenarios(args.scenario, args.set or [])
    sc = scs[0]
    runs = f", a sweep of {len(scs)} runs" if len(scs) > 1 else ""
    _emit(
        f"{args.scenario}: ok ({sc.name.split('[', 1)[0]}: "
        f"{getattr(sc.controller, 'name', 'python')}, {sc.robot.model} model, "
        f"{sc.sim.duration:g} s{runs})\n",
        args.out,
    )
    return EXIT_OK


def cmd_analyze(args: argparse.Namespace) -> int:
    """Print the Chapter 4 analysis tables, or write them as JSON."""
    from .analysis.report import analyze, format_text

    result = analyze()
    if args.json:
        text = json.dumps(result, indent=2, allow_nan=False) + "\n"
    else:
        text = format_text(result)
        text = text if text.endswith("\n") else text + "\n"
    _emit(text, args.out)
    return EXIT_OK


def cmd_reproduce(args: argparse.Namespace) -> int:
    """Regenerate every figure and table of the thesis into a report."""
    from .report.build import reproduce

    out = Path(args.out)
    quiet = args.quiet or not sys.stderr.isatty()
    if quiet:
        result = reproduce(out, only=args.only, n_jobs=args.jobs)
    else:
        with _progress_bar("reproducing") as update:

            def tick(fig: str, done: int, total: int) -> None:
                update(done, total, f"done {fig}")

            result = reproduce(out, only=args.only, n_jobs=args.jobs, progress=tick)
    if not args.quiet:
        from rich.table import Table

        table = Table(title=f"reproduction ({result.seconds:.1f} s)")
        for col in ("figure", "verdict", "title", "s"):
            table.add_column(col)
        for fig, r in result.results.items():
            table.add_row(fig, r["verdict"], r["title"], f"{r['seconds']:.1f}")
        con = _console()
        con.print(table)
        con.print(f"wrote {out / 'index.html'} and {out / 'results.json'}")
    for fig in result.errors:
        first = result.results[fig]["explanation"].splitlines()[0]
        print(f"diffdrive: error: {fig} failed: {first}", file=sys.stderr)
    return EXIT_FAIL if result.errors else EXIT_OK


def cmd_compare(args: argparse.Namespace) -> int:
    """Run every behaviour on every packaged world; write compare.csv and compare.md."""
    from .compare import run_compare

    out = Path(args.out)
    rows = run_compare(out, quiet=True)
    if not args.quiet:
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
    from .embedded.hil import HILError, run_hil

    scenario: Any = None
    if args.scenario:
        from .scenarios import load_scenarios

        scenario = load_scenarios(args.scenario, args.set or [])[0]
    out = Path(args.out) if args.out else _default_out(f"hil-{args.example}")
    try:
        summary = run_hil(args.example, scenario, out, duration=args.duration)
    except HILError as exc:
        raise UsageError(str(exc)) from None
    except ValueError as exc:  # e.g. a kinematic robot: the firmware needs the dynamic model
        raise UsageError(str(exc)) from None
    if not args.quiet:
        hil = summary.get("hil", {})
        print(
            f"{args.example}: {summary['status']}, final distance "
            f"{summary['final_distance']:.4f} m, odometry error {summary['odometry_error']:.4f} m"
        )
        for key in sorted(k for k in hil if "cycles" in k or "share" in k or "load" in k):
            print(f"  {key}: {_fmt(hil[key])}")
        print(f"wrote {', '.join(summary.get('written', []))}")
    return EXIT_OK


def cmd_animate(args: argparse.Namespace) -> int:
    """Animate a scenario's run into a GIF (or an MP4 with ffmpeg)."""
    from .plotting.animate import animate

    if args.out:
        out = Path(args.out)
    else:
        from .scenarios import load_scenarios

        name = load_scenarios(args.scenario, args.set or [])[0].name.split("[", 1)[0]
        out = _default_out(name) / "animation.gif"
    path = animate(
        args.scenario, out, fps=args.fps, max_frames=args.max_frames, overrides=args.set or []
    )
    if not args.quiet:
        print(f"wrote {path}")
    return EXIT_OK


def cmd_sweep(args: argparse.Namespace) -> int:
    """Run a grid of parameter values as one batch (or on a Dask cluster)."""
    from .sweep import run_sweep

    if not args.param:
        raise UsageError("give at least one --param key.path=start:stop:count")
    base = args.scenario.replace("/", "-").removesuffix(".yaml")
    out = Path(args.out) if args.out else _default_out(f"sweep-{Path(base).name}")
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
    if not args.quiet:
        import csv

        with csv_path.open() as fh:
            rows = list(csv.DictReader(fh))
        reached = sum(r.get("reached_goal") == "true" for r in rows)
        collided = sum(r.get("collided") == "true" for r in rows)
        print(f"{len(rows)} runs: {reached} reached the goal, {collided} collided")
        print(f"wrote {csv_path} and {csv_path.with_name('sweep.png')}")
    return EXIT_OK


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="diffdrive",
        description="Simulate, analyse and reproduce differential-drive robot control.",
    )
    parser.add_argument("--version", action="version", version=f"diffdrive {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser("run", help="run a scenario and write trajectory.csv, summary.json, .png")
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
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("scenarios", help="list the packaged scenarios")
    p.add_argument("--out", help="write the list to this file")
    p.set_defaults(func=cmd_scenarios)

    p = sub.add_parser("analyze", help="Chapter 4 analysis: plants, Table 4.1, margins, stability")
    p.add_argument("--json", action="store_true", help="write JSON instead of text tables")
    p.add_argument("--out", help="write to this file instead of standard output")
    p.set_defaults(func=cmd_analyze)

    p = sub.add_parser("reproduce", help="regenerate the thesis's figures and tables as a report")
    p.add_argument("--out", default="out", help="output folder (default out/)")
    p.add_argument("--only", nargs="+", metavar="FIG", help="figure ids to run, e.g. fig4.16")
    p.add_argument(
        "--jobs",
        type=int,
        default=max(1, min(4, os.cpu_count() or 1)),
        help="worker processes (default: the CPU count, at most 4)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    p.set_defaults(func=cmd_reproduce)

    p = sub.add_parser("compare", help="every behaviour on every world: compare.csv, compare.md")
    p.add_argument("--out", default="out/compare", help="output folder (default out/compare/)")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser(
        "hil", help="a firmware example on an emulated ATmega328P against the simulated robot"
    )
    p.add_argument("example", help="go_to_point, go_to_pose or avoid_obstacles")
    p.add_argument("scenario", nargs="?", help="scenario for the robot and world (optional)")
    p.add_argument("--out", help="output folder (default out/hil-<example>/)")
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE")
    p.add_argument("--duration", type=float, help="emulated seconds (default: the scenario's)")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_hil)

    p = sub.add_parser("animate", help="animate a scenario's run (GIF, or MP4 with ffmpeg)")
    p.add_argument("scenario")
    p.add_argument("--out", help="FILE.gif or FILE.mp4 (default out/<name>/animation.gif)")
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE")
    p.add_argument("--fps", type=int, default=20, help="frames per second (default 20)")
    p.add_argument("--max-frames", type=int, default=300, help="at most this many frames")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_animate)

    p = sub.add_parser("sweep", help="a grid of parameter values as one batch: sweep.csv, .png")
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
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("check", help="validate a scenario file")
    p.add_argument("scenario")
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE")
    p.add_argument("--out", help="write the verdict to this file")
    p.set_defaults(func=cmd_check)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``diffdrive`` console script; returns the exit status."""
    parser = _build_parser()
    args = parser.parse_args(argv)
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
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

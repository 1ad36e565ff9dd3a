"""The ``diffdrive`` command: the only module that talks to the terminal.

Exit codes: 0 success, 2 bad input (a message, never a traceback), 1 anything else.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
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


def _load(scenario: str, overrides: list[str] | None) -> Any:
    from .scenarios import load_scenario

    return load_scenario(scenario, overrides or [])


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


def cmd_run(args: argparse.Namespace) -> int:
    """Run one scenario and write its trajectory, summary and figure."""
    from .sim import simulate
    from .sim.trajectory import atomic_write_text

    scenario = _load(args.scenario, args.set)
    out = Path(args.out) if args.out else _default_out(scenario.name)
    traj = simulate(scenario)
    written = [traj.to_csv(out / "trajectory.csv")]
    summary = traj.summary()
    written.append(atomic_write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n"))
    if not args.no_plot:
        from .plotting.trajectory import save_figure

        ax = traj.plot()
        tmp = out / ".trajectory.tmp.png"
        save_figure(ax.figure, tmp)
        tmp.replace(out / "trajectory.png")
        written.append(out / "trajectory.png")
    if not args.quiet:
        from rich.table import Table

        table = Table(title=f"{scenario.name}", show_header=False)
        for key in (
            "status",
            "reached_goal",
            "time_to_goal",
            "final_pose",
            "final_distance",
            "path_length",
            "odometry_error",
            "collided",
            "mode_switches",
        ):
            table.add_row(key, _fmt(summary[key]))
        con = _console()
        con.print(table)
        con.print(f"wrote {', '.join(str(p) for p in written)}")
    return EXIT_OK


def cmd_scenarios(args: argparse.Namespace) -> int:
    """List the packaged scenarios, one line each."""
    from .scenarios import list_packaged, load_scenario

    for name in list_packaged():
        sc = load_scenario(name)
        ctrl = getattr(sc.controller, "name", "python")
        print(f"{name}\t{ctrl}\tstart {list(sc.start)} -> goal {list(sc.goal)}")
    return EXIT_OK


def cmd_check(args: argparse.Namespace) -> int:
    """Validate a scenario file; print what is wrong, or that it is valid."""
    sc = _load(args.scenario, args.set)
    print(
        f"{args.scenario}: ok ({sc.name}: {getattr(sc.controller, 'name', 'python')}, "
        f"{sc.robot.model} model, {sc.sim.duration:g} s)"
    )
    return EXIT_OK


def cmd_analyze(args: argparse.Namespace) -> int:
    """Print the Chapter 4 analysis tables, or write them as JSON."""
    from .analysis.report import analyze, format_text
    from .sim.trajectory import atomic_write_text

    result = analyze()
    if args.json:
        text = json.dumps(result, indent=2, allow_nan=False) + "\n"
        if args.out:
            path = atomic_write_text(Path(args.out), text)
            print(f"wrote {path}", file=sys.stderr)
        else:
            sys.stdout.write(text)
    else:
        text = format_text(result)
        if args.out:
            path = atomic_write_text(Path(args.out), text)
            print(f"wrote {path}", file=sys.stderr)
        else:
            sys.stdout.write(text if text.endswith("\n") else text + "\n")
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
    p.set_defaults(func=cmd_scenarios)

    p = sub.add_parser("analyze", help="Chapter 4 analysis: plants, Table 4.1, margins, stability")
    p.add_argument("--json", action="store_true", help="write JSON instead of text tables")
    p.add_argument("--out", help="write to this file instead of standard output")
    p.set_defaults(func=cmd_analyze)

    p = sub.add_parser("check", help="validate a scenario file")
    p.add_argument("scenario")
    p.add_argument("--set", action="append", metavar="KEY.PATH=VALUE")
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
    from .controllers.base import ParameterError
    from .scenarios import ScenarioError

    try:
        return func(args)
    except (ScenarioError, ParameterError, UsageError) as exc:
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

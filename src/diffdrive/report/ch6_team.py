"""Report jobs for Chapter 6 (future work): robots that work together.

The thesis closes with a "mother" robot and "daughter" robots working together; it gives
no numbers, so these are ``new``:

- ``fig6.5``: a mother drives to a goal with two daughters in a wedge (the l-psi
  formation law, ``team/mother-daughters``);
- ``fig6.6``: four robots swap corners through the middle of a room with reciprocal
  avoidance (ORCA, ``team/swap-corners``);
- ``fig6.7``: ten robots cross a corridor, five each way (ORCA and range rings,
  ``team/corridor``).

Each job runs its packaged team scenario and checks what the issue asks: every robot
reaches its goal and no two robots touch.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .jobs import FigureResult, Row, figure, save_figure_files

__all__: list[str] = []

CLAIM = (
    "Chapter 6: a mother robot and daughter robots that work together (future work); the "
    "thesis gives no numbers."
)


def _team_figure(name: str, out: Path, stem: str) -> tuple[Any, Any, list[str]]:
    from ..multi import simulate_team
    from ..plotting.team import plot_team
    from ..scenarios.team import load_team

    team = load_team(name)
    result = simulate_team(team)
    ax = plot_team(result)
    return team, result, save_figure_files(ax.figure, out, stem)


def _rows(result: Any) -> list[Row]:
    s = result.summary()
    return [
        Row(
            "robots that reached their goals",
            "count",
            s["reached"],
            thesis=s["robots"],
            rule="equals",
        ),
        Row("first arrival", "s", s["first_arrival"]),
        Row("last arrival", "s", s["last_arrival"]),
        Row(
            "closest approach between two robots (gap between discs)",
            "m",
            s["closest_approach"],
            thesis=0.0,
            rule="at_least",
        ),
        Row("contacts between robots", "count", s["contacts"], thesis=0, rule="equals"),
    ]


def _result(name: str, stem: str, out: Path, caption: str, parameters: dict[str, Any]) -> Any:
    _, result, files = _team_figure(name, out, stem)
    s = result.summary()
    ok = s["all_reached"] and s["contacts"] == 0 and (s["closest_approach"] or 0.0) > 0.0
    return FigureResult(
        caption=caption,
        files=files,
        scenarios=[name],
        parameters=parameters,
        claim=CLAIM,
        measured={k: v for k, v in s.items() if k != "per_robot"},
        rows=_rows(result),
        verdict="agrees" if ok else "differs",
        explanation=(
            f"{s['reached']} of {s['robots']} robots reached their goals (first at "
            f"{s['first_arrival']} s, last at {s['last_arrival']} s); the closest two robots "
            f"came within {s['closest_approach'] * 100:.1f} cm of touching, with "
            f"{s['contacts']} contacts: "
            + ("as required." if ok else "NOT as required (every robot there, none touching).")
        ),
    )


@figure("fig6.5", "Mother and daughters: a wedge formation (l-psi)", chapter=6)
def fig_6_5(out: Path) -> FigureResult:
    """The mother to her goal, two daughters holding their slots."""
    result: FigureResult = _result(
        "team/mother-daughters",
        "fig6.5",
        out,
        "The mother (blue) drives to (2 m, 0) at up to 6 cm/s; each daughter holds a slot "
        "0.35 m from her at +-2.5 rad with the l-psi leader-follower law (Desai, Ostrowski "
        "and Kumar), starting out of place; stars: goals (the daughters' are their slots at "
        "the end).",
        {"l_d_m": 0.35, "psi_d_rad": 2.5, "k_l": 0.5, "k_psi": 0.5, "d_m": 0.05},
    )
    return result


@figure("fig6.6", "Four robots swap corners with reciprocal avoidance", chapter=6)
def fig_6_6(out: Path) -> FigureResult:
    """Four robots through the middle of a room."""
    result: FigureResult = _result(
        "team/swap-corners",
        "fig6.6",
        out,
        "Four robots swap the corners of a 2.4 m room through its middle, each with ORCA on "
        "the point 3 cm ahead of its axle (10 cm/s, horizon 3 s) and a slight preference for "
        "passing on the right, which turns the symmetric meeting into a roundabout.",
        {"u_max_m_s": 0.1, "tau_s": 3.0, "keep_right_rad": 0.2},
    )
    return result


@figure("fig6.7", "Ten robots cross a corridor", chapter=6)
def fig_6_7(out: Path) -> FigureResult:
    """Five robots each way through a 1.2 m corridor."""
    result: FigureResult = _result(
        "team/corridor",
        "fig6.7",
        out,
        "Ten robots cross a 1.2 m x 4.4 m corridor in five lanes, five each way, with ORCA "
        "among themselves and the walls seen by a ring of eight ultrasonic sensors each.",
        {"robots": 10, "u_max_m_s": 0.1, "tau_s": 3.0, "ring": 8},
    )
    return result

"""Report jobs for Chapter 5: obstacle avoidance.

- ``fig5.4``: switching control past the thesis's wall (listing A.6's constants), with and
  without the hysteresis band, and switching in the U-trap;
- ``fig5.6``: the blending function at ``gamma = 0.5`` /cm;
- ``fig5.7``: blending past the wall (listing A.7's constants), and blending in the U-trap;
- ``fig5.9``: boundary following in the reconstructed Fig 5.9 world (listing A.8's
  constants) and in the U-trap;
- ``compare``: every behaviour on every packaged world (:func:`diffdrive.compare.run_compare`).

Each job checks one claim of the chapter with numbers and computes its verdict from them:
"oscillates" is judged against blending on the same wall (more heading reversals), "fails on
concave obstacles" and "does not ensure the goal" by a run in the U-trap that does not reach
the goal, "handles concave obstacles" by runs that reach it there and in the Fig 5.9 world.
"""

from __future__ import annotations

import math
from dataclasses import asdict, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..compare import heading_reversals
from ..world import World
from ..world.queries import distance as world_distance
from .jobs import Erratum, FigureResult, Row, figure, save_figure_files

__all__ = ["ROUTE_TOLERANCE_M", "enters_pocket", "path_distance", "route_rows"]

#: Two paths no farther apart than this [m] take the same way round the Fig 5.9 pocket: half
#: the pocket's 20 cm depth (its walls x = 0.3 and 0.5 m). Going under the pocket instead of
#: into it puts the path about 50 cm from the listing's.
ROUTE_TOLERANCE_M = 0.10
#: The inside of the Fig 5.9 pocket [m]: x_min, x_max, y_min, y_max (listing A.8's walls).
POCKET = (0.3, 0.5, 0.3, 0.7)


def _to_polyline(points: Any, line: Any) -> Any:
    """Distance [m] from each of ``points`` (n, 2) to the polyline ``line`` (m, 2).

    The polyline's pieces become the segments of a :class:`~diffdrive.world.World`, whose
    grid finds each point's nearest piece without trying all of them (the runs have tens of
    thousands of points). Repeated points (a robot at rest) are dropped first: a piece of
    length zero adds no distance its neighbours do not, and a world refuses one.
    """
    keep = np.ones(len(line), dtype=bool)
    keep[1:] = np.any(line[1:] != line[:-1], axis=1)
    pts = line[keep]
    if len(pts) < 2:  # the whole polyline is one point
        return np.hypot(points[:, 0] - pts[0, 0], points[:, 1] - pts[0, 1])
    return world_distance(World(segments=np.stack([pts[:-1], pts[1:]], axis=1)), points)


def path_distance(path: Any, other: Any) -> float:
    """Largest distance [m] between two xy paths (n, 2) and (m, 2), either way.

    The symmetric Hausdorff distance of the two polylines: the farthest any point of one gets
    from the other, whatever the timing (the runs use different steps).
    """
    p, q = np.asarray(path, dtype=float)[:, :2], np.asarray(other, dtype=float)[:, :2]
    if len(p) < 2 or len(q) < 2:
        raise ValueError("path_distance needs two paths of at least two points each")
    return float(max(_to_polyline(p, q).max(), _to_polyline(q, p).max()))


def enters_pocket(path: Any) -> bool:
    """Whether the xy path (n, 2) goes inside the Fig 5.9 pocket (:data:`POCKET`)."""
    xy = np.asarray(path, dtype=float)[:, :2]
    x0, x1, y0, y1 = POCKET
    inside = (xy[:, 0] > x0) & (xy[:, 0] < x1) & (xy[:, 1] > y0) & (xy[:, 1] < y1)
    return bool(inside.any())


def route_rows(path: Any, listing_path: Any, case: str) -> list[Row]:
    """Rows judging whether ``path`` takes listing A.8's route (into the pocket and out).

    Both are computed: the path's largest distance from the listing's, at most
    :data:`ROUTE_TOLERANCE_M`, and whether it enters the pocket.
    """
    gap = round(path_distance(path, listing_path), 4)
    return [
        Row("largest distance from listing A.8's path", "m", gap, ROUTE_TOLERANCE_M,
            "at_most", case=case, source="Fig 5.9: into the pocket and out (listing A.8)",
            note="half the pocket's depth"),
        Row("enters the pocket", "", enters_pocket(path), enters_pocket(listing_path),
            "equals", case=case, source="Fig 5.9 (listing A.8's run)"),
    ]  # fmt: skip


def _numbers(traj: Any) -> dict[str, Any]:
    return {
        "status": traj.status,
        "reached_goal": bool(traj.reached_goal),
        "time_to_goal_s": None if traj.time_to_goal is None else round(traj.time_to_goal, 3),
        "path_length_m": round(float(traj.path_length), 4),
        "min_clearance_m": None if traj.min_clearance is None else round(traj.min_clearance, 4),
        "mode_switches": int(traj.mode_switches),
        "heading_reversals": heading_reversals(traj.command[:, 1]),
        "final_pose": [round(float(v), 4) for v in traj.final_pose],
    }


def _run_rows(m: dict[str, Any], case: str) -> list[Row]:
    """The numbers of one run as rows (shown, not judged)."""
    return [
        Row("time to goal", "s", m["time_to_goal_s"], case=case,
            note="" if m["reached_goal"] else m["status"]),
        Row("path length", "m", m["path_length_m"], case=case),
        Row("least clearance", "m", m["min_clearance_m"], case=case),
        Row("mode switches", "count", m["mode_switches"], case=case),
        Row("turn reversals", "count", m["heading_reversals"], case=case),
    ]  # fmt: skip


def _run(name: str, controller: str | None = None, **params: Any) -> tuple[Any, Any]:
    """Run packaged scenario ``name`` (optionally with another behaviour); return it and its run."""
    from ..controllers import make_controller
    from ..robot import Robot
    from ..scenarios import load_scenario
    from ..sim import simulate

    sc = load_scenario(name)
    if controller is not None:
        # the thesis's kinematic robot: no wheel-speed limit (as the packaged scenarios say)
        robot = Robot(max_wheel_speed=math.inf)
        sc = sc.replace(controller=make_controller(controller, **params), robot=robot)
    elif params:
        ctrl: Any = sc.controller
        cfg = replace(ctrl.config, **params)
        keys = {f.name for f in fields(cfg) if f.init}  # not a law's fixed packed values
        sc = sc.replace(
            controller=make_controller(
                ctrl.name, **{k: v for k, v in asdict(cfg).items() if k in keys}
            )
        )
    return sc, simulate(sc)


def _listing_steps(sc: Any) -> Any:
    """Scenario ``sc`` run at the listings' update: 0.1 s semi-implicit steps."""
    from ..sim import simulate

    return simulate(sc.replace(sim=replace(sc.sim, dt=0.1, integrator="semi_implicit")))


def _files(fig: Any, out: Path, stem: str) -> list[str]:
    return save_figure_files(fig, out, stem)


@figure("fig5.4", "Switching control: xy path", chapter=5)
def fig_5_4(out: Path) -> FigureResult:
    """Switching past the wall, with and without hysteresis; switching in the U-trap."""
    from ..behaviours import SWITCHING_MODES
    from ..plotting.avoidance_figures import mode_path_figure

    sc, band = _run("thesis/fig5.4")
    d_avoid = float(getattr(sc.controller, "config").d_avoid)  # noqa: B009
    _, no_band = _run("thesis/fig5.4", d_clear=d_avoid)
    _, blend = _run("thesis/fig5.7")
    _, trap = _run("worlds/u_trap", "switching")
    _, listing = _run("listing/A.6")  # the listing's own code: 0.1 s steps, unwrapped errors
    fig = mode_path_figure(
        [
            ("switching, band 10-12 cm", band),
            ("switching, no band (10 cm)", no_band),
            ("listing A.6's own code", listing),
        ],
        sc.world,
        title="Fig 5.4: switching control past the wall x = 50 cm",
        mode_names=SWITCHING_MODES,
    )
    m_band, m_none, m_blend, m_trap = map(_numbers, (band, no_band, blend, trap))
    # how far our runs are from the listing's, and what does not explain it: the band (our run
    # without it) nor the update order (our law at the listing's 0.1 s semi-implicit steps)
    gap_band = round(path_distance(band.pose, listing.pose), 4)
    gap_single = round(path_distance(no_band.pose, listing.pose), 4)
    gap_steps = round(path_distance(_listing_steps(sc).pose, listing.pose), 4)
    works = m_band["reached_goal"] and not band.collided
    oscillates = m_none["heading_reversals"] > m_blend["heading_reversals"]
    fails_concave = not m_trap["reached_goal"]
    wall, single = "wall, band 10-12 cm", "wall, single 10 cm threshold (listing A.6)"
    table = [
        Row("reaches the goal without collision", "", works, True, "equals", case=wall,
            source="works with small obstacles"),
        *_run_rows(m_band, wall),
        Row("oscillates: more turn reversals than blending on the wall", "", oscillates, True,
            "equals", case=single, source="produces oscillations",
            note=f"{m_none['heading_reversals']} against {m_blend['heading_reversals']}"),
        *_run_rows(m_none, single),
        Row("largest distance from listing A.6's path", "m", gap_band, case=wall,
            note="the law change, see the explanation"),
        Row("largest distance from listing A.6's path", "m", gap_single, case=single),
        Row("largest distance from listing A.6's path", "m", gap_steps,
            case=f"{wall}, at the listing's 0.1 s semi-implicit steps"),
        Row("reaches the goal", "", m_trap["reached_goal"], False, "equals", case="U-trap",
            source="fails with concave obstacles"),
        *_run_rows(m_trap, "U-trap"),
    ]  # fmt: skip
    return FigureResult(
        caption="Switching between go to goal and avoid past the wall x = 50 cm, 30-70 cm, with "
        "listing A.6's constants (coloured by mode: the run with the 10-12 cm hysteresis band; "
        "dashed: our law with the listing's single 10 cm threshold, and listing A.6's own run).",
        files=_files(fig, out, "fig5.4"),
        scenarios=["thesis/fig5.4", "thesis/fig5.7", "worlds/u_trap", "listing/A.6"],
        parameters={"k_s": 0.1, "k_theta": 0.7, "k_o": 0.1, "d_avoid_m": 0.10, "d_clear_m": 0.12},
        claim="Switching works with small obstacles but produces oscillations in the path, and "
        "fails with concave obstacles (section 5.1.1).",
        measured={
            "wall_with_band": m_band,
            "wall_without_band": m_none,
            "wall_blending_for_reference": m_blend,
            "u_trap_switching": m_trap,
            "listing_a6": _numbers(listing),
        },
        rows=table,
        errata=[
            Erratum(
                "departure",
                "Switching leaves avoid only above 12 cm (a 10-12 cm band); listing A.6 names "
                "both thresholds but uses only the first (both runs are drawn).",
            )
        ],
        explanation=(
            f"Past the wall it {'reaches' if works else 'does not reach'} the goal "
            f"(min clearance {m_band['min_clearance_m']} m). Listing A.6's own code (scenario "
            f"listing/A.6: 0.1 s semi-implicit steps, unwrapped errors) switches "
            f"{int(listing.mode_switches)} times. Our law with the same single 10 cm "
            f"threshold, at 10 ms steps, switches {m_none['mode_switches']} times and "
            f"reverses its turn "
            f"{m_none['heading_reversals']} times, against {m_blend['heading_reversals']} "
            f"reversals for blending on the same wall; the 10-12 cm band cuts that to "
            f"{m_band['mode_switches']} switches and {m_band['heading_reversals']} reversals. "
            f"In the U-trap it {'never reaches' if fails_concave else 'reaches'} the goal "
            f"({m_trap['mode_switches']} switches in {m_trap['path_length_m']} m of path). "
            f"Our run passes within {gap_band} m of the listing's path; neither the band "
            f"({gap_single} m with the single threshold) nor the update order ({gap_steps} m "
            f"at the listing's 0.1 s semi-implicit steps) accounts for that: it is the law "
            f"change, the listing's speeds not projected on the heading and its errors not "
            f"wrapped."
        ),
    )


@figure("fig5.6", "Blending function sigma(d_o)", chapter=5)
def fig_5_6(out: Path) -> FigureResult:
    """The blending function at gamma = 0.5 /cm."""
    from ..behaviours import blending_sigma
    from ..plotting.avoidance_figures import sigma_figure

    gamma = 0.5  # per cm, as the thesis's text
    d = np.linspace(0.0, 15.0, 301)
    s = blending_sigma(d, gamma)
    increasing = bool(np.all(np.diff(s) > 0))
    at = {f"sigma_at_{v:g}cm": round(float(blending_sigma(v, gamma)), 4) for v in (0, 2, 5, 10)}
    table = [
        Row(f"sigma at {v:g} cm", "1", at[f"sigma_at_{v:g}cm"], 1.0 - math.exp(-gamma * v),
            tol_abs=1e-4, source="eq 5.8")
        for v in (0, 2, 5, 10)
    ]  # fmt: skip
    table += [
        Row(
            "sigma as d_o grows",
            "",
            "rises" if increasing else "decays",
            "decays",
            "equals",
            source="section 5.2: 'an exponential decay'",
        ),
        Row("distance where sigma reaches 63 %", "cm", 1.0 / gamma, note="1 / gamma"),
    ]
    errata = (
        [
            Erratum(
                "thesis",
                f"Eq 5.8's sigma rises from 0 to 1 ({at['sigma_at_2cm']} at 2 cm, "
                f"{at['sigma_at_10cm']} at 10 cm); the 'exponential decay' of the text is "
                "1 - sigma's.",
            )
        ]
        if increasing
        else []
    )
    return FigureResult(
        caption="sigma(d_o) = 1 - exp(-gamma d_o) at gamma = 0.5 /cm (50 /m) against the obstacle "
        "distance d_o in cm.",
        files=_files(sigma_figure(gamma), out, "fig5.6"),
        parameters={"gamma_per_cm": gamma, "gamma_per_m": gamma * 100.0},
        claim="sigma is an exponential decay whose rate depends on d_o and gamma (eq 5.8).",
        measured={**at, "increasing": increasing, "d_at_63_percent_cm": 1.0 / gamma},
        rows=table,
        errata=errata,
        explanation=(
            "Eq 5.8 is what we plot. sigma rises from 0 at the obstacle to 1 far from it "
            f"({at['sigma_at_2cm']} at 1/gamma = 2 cm, {at['sigma_at_10cm']} at 10 cm): it is "
            "one minus a decaying exponential, so the text's 'exponential decay' describes the "
            "obstacle weight 1 - sigma, not sigma. The rate is gamma alone; d_o is the argument."
            if increasing
            else "sigma decays with d_o as the text says."
        ),
    )


@figure("fig5.7", "Blended control: xy path", chapter=5)
def fig_5_7(out: Path) -> FigureResult:
    """Blending past the wall (listing A.7) against switching, and blending in the U-trap."""
    from ..plotting.avoidance_figures import mode_path_figure

    sc, blend = _run("thesis/fig5.7")
    _, switch = _run("thesis/fig5.4", d_clear=0.10)
    _, trap = _run("worlds/u_trap", "blending")
    _, trap_low = _run("worlds/u_trap", "blending", gamma=5.0)
    _, listing = _run("listing/A.7")  # the listing's own code: 0.1 s steps, d_o squared
    gap = round(path_distance(blend.pose, listing.pose), 4)
    gap_steps = round(path_distance(_listing_steps(sc).pose, listing.pose), 4)
    fig = mode_path_figure(
        [
            ("blending, gamma = 0.2 /cm", blend),
            ("switching (Fig 5.4, no band)", switch),
            ("listing A.7's own code", listing),
        ],
        sc.world,
        title="Fig 5.7: blended control past the wall x = 50 cm",
    )
    m_blend, m_switch, m_trap, m_low = map(_numbers, (blend, switch, trap, trap_low))
    smoother = m_blend["heading_reversals"] < m_switch["heading_reversals"]
    reached_wall = m_blend["reached_goal"]
    not_ensured = not (m_trap["reached_goal"] and m_low["reached_goal"])
    wall = "wall, gamma = 0.2 /cm (listing A.7)"
    table = [
        Row("smoother: fewer turn reversals than switching", "", smoother, True, "equals",
            case=wall, source="a smoother path than switching",
            note=f"{m_blend['heading_reversals']} against {m_switch['heading_reversals']}"),
        Row("reaches the goal", "", reached_wall, case=wall),
        *_run_rows(m_blend, wall),
        Row("largest distance from listing A.7's path", "m", gap, case=wall,
            note="the law change, see the explanation"),
        Row("largest distance from listing A.7's path", "m", gap_steps,
            case=f"{wall}, at the listing's 0.1 s semi-implicit steps"),
        Row("reaches the goal at both gamma = 10 and 5 /m", "",
            not not_ensured, False, "equals", case="U-trap",
            source="does not ensure the goal is reached"),
        *_run_rows(m_trap, "U-trap, gamma = 10 /m"),
        *_run_rows(m_low, "U-trap, gamma = 5 /m"),
    ]  # fmt: skip

    def outcome(m: dict[str, Any]) -> str:
        return "reaches the goal" if m["reached_goal"] else m["status"]

    return FigureResult(
        caption="Blending go to goal and avoid by sigma(d_o) past the wall, listing A.7's "
        "constants (gamma = 0.2 /cm), with Fig 5.4's switching run (single threshold) and "
        "listing A.7's own run dashed.",
        files=_files(fig, out, "fig5.7"),
        scenarios=["thesis/fig5.7", "thesis/fig5.4", "worlds/u_trap", "listing/A.7"],
        parameters={"k_s": 0.1, "k_o": 0.1, "k_theta": 1.0, "gamma_per_m": 20.0},
        claim="Blending produces a smoother path than switching, but does not ensure that the "
        "robot reaches the goal; it fails with concave obstacles (section 5.2.2).",
        measured={
            "wall_blending": m_blend,
            "wall_switching_no_band": m_switch,
            "u_trap_blending_default": m_trap,
            "u_trap_blending_gamma_5_per_m": m_low,
        },
        rows=table,
        errata=[
            Erratum(
                "departure",
                "gamma = 0.2 /cm as listing A.7 (the text says 0.5 /cm), and the speed uses "
                "the distance as eq 5.9 does where the listing squares it.",
            )
        ],
        explanation=(
            f"Past the wall blending {outcome(m_blend)} with {m_blend['heading_reversals']} "
            f"turn reversals against switching's {m_switch['heading_reversals']}"
            f"{' (smoother)' if smoother else ''}, in {m_blend['time_to_goal_s']} s against "
            f"{m_switch['time_to_goal_s']} s. In the U-trap it {outcome(m_trap)} at the default "
            f"gamma (10 /m) and {outcome(m_low)} at 5 /m: nothing in the law steers it out of a "
            "pocket whose bottom lies on the way to the goal."
            + ("" if reached_wall else " It does not even reach the goal past the wall.")
            + f" Our run passes within {gap} m of listing A.7's path ({gap_steps} m at the "
            f"listing's 0.1 s semi-implicit steps, so not the update order): the law change, "
            f"the listing's backing-off speed on d_o squared and its errors not wrapped."
        ),
    )


@figure("fig5.9", "Boundary following: xy path", chapter=5)
def fig_5_9(out: Path) -> FigureResult:
    """Boundary following in the Fig 5.9 world and the U-trap; switching there for contrast."""
    from ..behaviours import BOUNDARY_MODES
    from ..plotting.avoidance_figures import mode_path_figure

    sc, follow = _run("thesis/fig5.9")
    _, ccw = _run("thesis/fig5.9-ccw")
    _, listing = _run("listing/A.8")  # the listing's own code: 0.1 s semi-implicit steps
    _, switch = _run("thesis/fig5.9", "switching")
    _, blend = _run("thesis/fig5.9", "blending")
    _, trap = _run("worlds/u_trap", "boundary_following")
    _, trap_switch = _run("worlds/u_trap", "switching")
    fig = mode_path_figure(
        [
            ("boundary following (cw)", follow),
            ("listing A.8's own code", listing),
            ("eq 5.11's side (ccw)", ccw),
            ("switching (defaults)", switch),
        ],
        sc.world,
        title="Fig 5.9: boundary following round listing A.8's walls",
        mode_names=BOUNDARY_MODES,
    )
    m = {k: _numbers(t) for k, t in
         (("fig5.9_boundary_following", follow), ("fig5.9_switching", switch),
          ("fig5.9_blending", blend), ("u_trap_boundary_following", trap),
          ("u_trap_switching", trap_switch), ("fig5.9_ccw", ccw),
          ("listing_a8", listing))}  # fmt: skip
    gap = round(path_distance(follow.pose, listing.pose), 4)
    gap_ccw = round(path_distance(ccw.pose, listing.pose), 4)
    m["route"] = {
        "largest_distance_from_listing_m": gap,
        "ccw_largest_distance_from_listing_m": gap_ccw,
        "enters_pocket": enters_pocket(follow.pose),
        "ccw_enters_pocket": enters_pocket(ccw.pose),
    }
    route = (
        f"The follow direction is fixed clockwise (direction: cw): listing A.8's avoid bearing "
        f"points towards the obstacle, which takes its robot clockwise round the lower wall, "
        f"into the pocket and out over its upper wall, as Fig 5.9 shows; our run "
        f"{'enters' if m['route']['enters_pocket'] else 'does not enter'} the pocket and "
        f"stays within {gap} m of the listing's path. That gap is the law change, not the "
        f"update order: the side chosen once, d_tau kept from entering, the distance-keeping "
        f"term holding the middle of the band (run at the listing's 0.1 s semi-implicit steps "
        f"our law is still about as far). Eq 5.11's own side (thesis/fig5.9-ccw) goes under "
        f"the pocket, {gap_ccw} m from the listing's path. "
    )
    handles = all(
        m[k]["reached_goal"] and m[k]["min_clearance_m"] > 0
        for k in ("fig5.9_boundary_following", "u_trap_boundary_following")
    )
    others_pass_fig59 = (
        m["fig5.9_switching"]["reached_goal"] and m["fig5.9_blending"]["reached_goal"]
    )

    def clear(k: str) -> bool:
        return bool(m[k]["reached_goal"] and (m[k]["min_clearance_m"] or 0.0) > 0)

    world, trap_case = "Fig 5.9 world", "U-trap"
    table = [
        Row("boundary following reaches the goal without collision", "",
            clear("fig5.9_boundary_following"), True, "equals", case=world,
            source="avoids maze-like obstacles"),
        *route_rows(follow.pose, listing.pose, world),
        Row("largest distance from listing A.8's path", "m",
            round(path_distance(ccw.pose, listing.pose), 4), case=f"{world}, eq 5.11's side",
            note="the ccw variant, thesis/fig5.9-ccw"),
        *_run_rows(m["fig5.9_boundary_following"], world),
        Row("switching reaches the goal", "", m["fig5.9_switching"]["reached_goal"], case=world,
            note="the thesis implies it fails here"),
        Row("blending reaches the goal", "", m["fig5.9_blending"]["reached_goal"], case=world,
            note="the thesis implies it fails here"),
        Row("boundary following reaches the goal without collision", "",
            clear("u_trap_boundary_following"), True, "equals", case=trap_case,
            source="avoids concave obstacles"),
        *_run_rows(m["u_trap_boundary_following"], trap_case),
        Row("switching reaches the goal", "", m["u_trap_switching"]["reached_goal"], False,
            "equals", case=trap_case, source="where switching fails"),
    ]  # fmt: skip
    errata = (
        [
            Erratum(
                "thesis",
                "The Fig 5.9 world is no trap for the other behaviours: switching and blending "
                "reach its goal too (the U-trap is the concave case).",
            )
        ]
        if others_pass_fig59
        else []
    )
    return FigureResult(
        caption="Boundary following (coloured by mode) round the four walls reconstructed from "
        "listing A.8, with its constants, clockwise into the pocket as the thesis's figure; "
        "dashed: listing A.8's own run, eq 5.11's counter-clockwise side, and switching with "
        "its defaults.",
        files=_files(fig, out, "fig5.9"),
        scenarios=["thesis/fig5.9", "thesis/fig5.9-ccw", "listing/A.8", "worlds/u_trap"],
        parameters={
            "k_s": 0.1,
            "k_theta": 7.0,
            "k_o": 0.5,
            "d_avoid_m": 0.04,
            "d_follow_m": 0.07,
        },
        claim="Boundary following avoids maze-like and concave obstacles where switching and "
        "blending fail (sections 5.3.2, 5.4).",
        measured=m,
        rows=table,
        errata=errata,
        explanation=route
        + (
            f"Boundary following reaches the goal in the Fig 5.9 world in "
            f"{m['fig5.9_boundary_following']['time_to_goal_s']} s and in the U-trap in "
            f"{m['u_trap_boundary_following']['time_to_goal_s']} s "
            f"(min clearances {m['fig5.9_boundary_following']['min_clearance_m']} and "
            f"{m['u_trap_boundary_following']['min_clearance_m']} m), where switching "
            f"{'reaches' if m['u_trap_switching']['reached_goal'] else 'does not reach'} it. "
            + (
                "In the Fig 5.9 world switching and blending reach the goal too: the line to "
                "the goal meets the pocket's lower wall from below, at its corner, so both "
                "pass under the pocket and neither is drawn into it; the U-trap, "
                "whose mouth lies on that line, is the concave case."
                if others_pass_fig59
                else ""
            )
            if handles
            else "Boundary following does not reach the goal in every concave world: "
            f"{m['fig5.9_boundary_following']['status']} in Fig 5.9's, "
            f"{m['u_trap_boundary_following']['status']} in the U-trap."
        ),
    )


@figure("compare", "Every behaviour on every world", chapter=5)
def compare_job(out: Path) -> FigureResult:
    """The comparison table (``compare.csv``, ``compare.md``) and its figure."""
    from ..compare import COLUMNS, COMPARE_WORLDS, run_compare
    from ..plotting.avoidance_figures import compare_table_figure

    rows = run_compare(out, quiet=True)
    fig = compare_table_figure(rows, COLUMNS)
    files = [*_files(fig, out, "compare"), "compare.csv", "compare.md"]
    by_behaviour: dict[str, dict[str, int]] = {}
    for r in rows:
        b = by_behaviour.setdefault(r["behaviour"], {"reached": 0, "collided": 0, "worlds": 0})
        b["worlds"] += 1
        b["reached"] += int(r["reached_goal"])
        b["collided"] += int(r["collided"])
    best = max(
        by_behaviour, key=lambda k: (by_behaviour[k]["reached"], -by_behaviour[k]["collided"])
    )
    return FigureResult(
        caption="Reached goal, time, path length, minimum clearance, collisions, mode switches and "
        "heading reversals of every behaviour (default parameters, default robot) on every "
        "packaged world.",
        files=files,
        scenarios=list(COMPARE_WORLDS),
        parameters={"robot_radius_m": 0.0595, "reversal_deadband_rad_s": 0.05},
        claim="Beyond the thesis: the behaviours of Chapter 5 and its future work side by side.",
        measured={"per_behaviour": by_behaviour, "rows": rows},
        rows=[
            row
            for k, v in by_behaviour.items()
            for row in (
                Row(
                    "worlds where it reaches the goal",
                    "count",
                    v["reached"],
                    case=k,
                    note=f"of {v['worlds']}",
                ),
                Row("worlds where it collides", "count", v["collided"], case=k),
            )
        ],
        verdict="new",
        explanation=(
            "Goals reached out of "
            f"{len(COMPARE_WORLDS)} worlds: "
            + ", ".join(
                f"{k} {v['reached']}" + (f" ({v['collided']} collisions)" if v["collided"] else "")
                for k, v in by_behaviour.items()
            )
            + f". Most reached: {best}."
        ),
    )

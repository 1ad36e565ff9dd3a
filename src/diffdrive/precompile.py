"""Compiling ahead of time: ``diffdrive compile`` fills the package's numba cache.

A cold run spends most of its time in numba compiling the simulation loop for its law (each
``(law, sensing, world, estimating)`` copy of the loop takes a few seconds, see
:func:`diffdrive.sim.kernel.specialised`). :func:`precompile` compiles, once, everything the
packaged scenarios and ``diffdrive reproduce`` run, so that the first run after an install
loads machine code from the cache (``diffdrive._jit``) instead of compiling it. A run already
compiles only the copy of the loop its law and features need; what is left is that copy's
own cost, which no first run can avoid, so it is paid once, at install (``make demo`` and
``make test`` run ``diffdrive compile``; after ``pip install`` the user runs it).

It finds what to compile by running it: each *unit* below is a packaged scenario (through
:func:`~diffdrive.sim.simulate` or, for a file of several runs, :func:`~diffdrive.sim.
simulate_batch`, as ``diffdrive run`` runs it), a packaged team world (through
:func:`~diffdrive.multi.simulate_team`), one behaviour on one world of ``diffdrive compare``
(which the report runs too) or a run the report builds itself, each cut to a few plant steps.
numba compiles per signature, not per value, so a short run compiles exactly the functions
the full one does.

Units that would compile the same loop copy (the same law, with or without sensors, world
and pose filter) form one *group*, and each group runs in one process. The groups run in
stages: first the group of ``go-to-point`` alone (the plant, wheel loop, odometry and
recording that every copy calls), then one group with sensors and one with a pose filter
(sensing, the world query and the filters, which many copies share), then the rest, spread
over the worker processes. Two processes so never compile a shared function at once and
write the same cache entry.
"""

from __future__ import annotations

import os
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from multiprocessing import get_context
from typing import Any

__all__ = ["CompileSummary", "precompile", "unit_names"]

#: Plant steps (at least; whole control samples and record rows) a unit runs for.
SHORT_STEPS = 4


@dataclass(frozen=True)
class CompileSummary:
    """What :func:`precompile` did.

    Attributes
    ----------
    functions : int
        Functions numba compiled (0 when the cache already held them all).
    units : int
        Runs (scenarios, team worlds, report runs) it ran, briefly.
    groups : int
        Groups of them that compile the same loop copy (each group in one process).
    seconds : float
        Wall time [s].
    jobs : int
        Processes used.
    cache_dir : str or None
        Where the compiled code was written (``None``: numba's own locations).
    """

    functions: int
    units: int
    groups: int
    seconds: float
    jobs: int
    cache_dir: str | None

    def describe(self) -> str:
        """One line for the terminal."""
        where = self.cache_dir or "numba's default cache"
        procs = "1 process" if self.jobs == 1 else f"{self.jobs} processes"
        return (
            f"compiled {self.functions} functions for {self.units} runs in "
            f"{self.seconds:.1f} s ({procs}) into {where}"
        )


# ---- the units ---------------------------------------------------------------------------


def _short(sc: Any) -> Any:
    """``sc`` ending after a few plant steps (whole control samples and record rows)."""
    s = sc.sim
    step = max(s.dt, s.control_period or 0.0, s.record_dt or 0.0)
    return sc.replace(sim=replace(s, duration=min(s.duration, SHORT_STEPS * step)))


def _scenario_runs(name: str) -> list[Any]:
    from .scenarios import load_scenarios

    return [_short(sc) for sc in load_scenarios(name)]


#: Packaged scenarios whose law's parallel batch is compiled too: the go-to-point law's is
#: the first batch a user runs (the getting-started page's); the others compile on first use.
BATCHED = ("go-to-point",)


def _run_scenario(name: str) -> None:
    """Run a packaged scenario as ``diffdrive run`` does (one run, or a batch of several)."""
    from .controllers.base import CompiledController
    from .sim import simulate, simulate_batch

    scs = _scenario_runs(name)
    if len(scs) == 1:
        trajs = [simulate(scs[0])]
    elif all(isinstance(sc.controller, CompiledController) for sc in scs):
        try:
            trajs = simulate_batch(scs)
        except ValueError:
            trajs = [simulate(sc) for sc in scs]
    else:  # pragma: no cover - no packaged scenario has a Python law
        trajs = [simulate(sc) for sc in scs]
    for traj in trajs:
        traj.summary()
    if name in BATCHED:  # its parallel batch too, stated as arrays of enough robots
        import numpy as np

        from .sim.simulate import SMALL_BATCH

        starts = np.tile(np.array(scs[0].start), (SMALL_BATCH, 1))
        simulate_batch(scs[0], starts=starts, record=False)[0].summary()


def _team(name: str) -> Any:
    from .scenarios.team import load_team

    team = load_team(name)
    return replace(team, members=tuple(_short(sc) for sc in team.members))


def _run_team(name: str) -> None:
    from .multi import simulate_team

    simulate_team(_team(name)).summary()


def _compare_run(label: str) -> Any:
    from .compare import compare_scenarios

    world = label.rsplit(":", 1)[0]
    return _short(next(sc for sc in compare_scenarios([world]) if sc.name == label))


def _run_compare(label: str) -> None:
    from .compare import trajectory_row
    from .sim import simulate_batch

    world, behaviour = label.rsplit(":", 1)
    trajectory_row(world, behaviour, simulate_batch([_compare_run(label)])[0])


def _wheel_steps() -> list[Any]:
    from .report.ch4 import wheel_step_scenarios

    return [_short(sc) for sc in wheel_step_scenarios()]


def _run_report(name: str) -> None:
    """The report's own compiled calls: Table 4.1's wheel steps, Chapter 5's path distance."""
    if name == "path-distance":
        from .report.ch5 import path_distance

        path_distance([[0.0, 0.0], [1.0, 0.0], [2.0, 0.5]], [[0.0, 1.0], [1.0, 1.0]])
        return
    from .sim import simulate_batch

    for traj in simulate_batch(_wheel_steps()):
        traj.summary()


#: kind -> (the unit's scenarios, for grouping; run it)
_KINDS: dict[str, tuple[Callable[[str], list[Any]], Callable[[str], None]]] = {
    "scenario": (_scenario_runs, _run_scenario),
    "team": (lambda name: list(_team(name).members), _run_team),
    "compare": (lambda label: [_compare_run(label)], _run_compare),
    "report": (lambda name: _wheel_steps() if name == "wheel-steps" else [], _run_report),
}

#: Units whose groups compile the helpers that many loop copies share (stage two): sensing
#: and the world query with the behaviours' common parts (switching calls go to goal and
#: avoid), the pose filters, and the team loop's parts.
PROBES = ("thesis/fig5.4", "estimation/figure-eight-ekf", "team/swap-corners")


def _units() -> list[tuple[str, str]]:
    """Every unit as ``(kind, name)``, ``go-to-point`` first."""
    from .compare import compare_scenarios
    from .scenarios import list_packaged
    from .scenarios.team import list_teams

    names = sorted(list_packaged(), key=lambda n: n != "go-to-point")
    out = [("scenario", n) for n in names]
    out += [("team", f"team/{n}" if not n.startswith("team/") else n) for n in list_teams()]
    out += [("compare", sc.name) for sc in compare_scenarios()]  # named WORLD:BEHAVIOUR
    out += [("report", "wheel-steps"), ("report", "path-distance")]
    return out


def unit_names() -> list[str]:
    """The names :func:`precompile` accepts in ``only``, in the order it runs them.

    Packaged scenarios and team worlds (as ``diffdrive scenarios`` lists them),
    ``WORLD:BEHAVIOUR`` of ``diffdrive compare``, and the report's own runs
    (``wheel-steps``: Table 4.1's; ``path-distance``: Chapter 5's path comparisons).
    """
    return [name for _, name in _units()]


def _group_key(kind: str, name: str) -> tuple[Any, ...]:
    """Which loop copy (or copies) a unit compiles: its laws and features."""
    scs = _KINDS[kind][0](name)
    if not scs:  # no loop: a group of its own
        return (kind, name)
    feats = []
    for sc in scs:
        law = getattr(sc.controller, "law", None)
        law_name = getattr(getattr(law, "step", None), "__name__", repr(type(sc.controller)))
        feats.append(
            (
                law_name,
                bool(sc.sensors),
                bool(sc.obstacles or sc.bounds),
                sc.estimation is not None,
            )
        )
    return (kind == "team", *sorted(set(feats)))


# ---- running them ------------------------------------------------------------------------


class _Counter:
    """Counts numba's compilations in this process (cache loads are not compilations)."""

    def __init__(self) -> None:
        from numba.core import event

        self.count = 0
        counter = self

        class _Listener(event.Listener):
            def on_start(self, event: Any) -> None:
                counter.count += 1

            def on_end(self, event: Any) -> None:
                pass

        self._listener = _Listener()
        event.register("numba:compile", self._listener)

    def close(self) -> None:
        from numba.core import event

        event.unregister("numba:compile", self._listener)


def _run_units(units: Sequence[tuple[str, str]]) -> int:
    """Run ``units`` here; return how many functions numba compiled for them."""
    counter = _Counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a few steps of a run say nothing worth a warning
            for kind, name in units:
                _KINDS[kind][1](name)
    finally:
        counter.close()
    return counter.count


def _stages(groups: list[list[tuple[str, str]]]) -> Iterator[list[list[tuple[str, str]]]]:
    """The groups in stages (see the module's docstring): the first, the probes, the rest.

    Within a stage the team worlds go first: they take longest to compile.
    """
    probes = [g for g in groups[1:] if any(name in PROBES for _, name in g)]
    rest = [g for g in groups[1:] if g not in probes]
    for stage in (groups[:1], probes, rest):
        if stage:
            yield sorted(stage, key=lambda g: g[0][0] != "team")


def precompile(
    jobs: int | None = None,
    only: Sequence[str] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> CompileSummary:
    """Compile what the packaged scenarios and ``diffdrive reproduce`` run, into the cache.

    Parameters
    ----------
    jobs : int or None
        Processes to compile in (default: the CPU count); 1 compiles in this process.
    only : sequence of str or None
        Compile only these units (names of :func:`unit_names`), e.g. ``["go-to-point"]``.
    progress : callable or None
        Called as ``progress(groups_done, groups_in_all)``.

    Returns
    -------
    CompileSummary

    Raises
    ------
    ParameterError
        ``jobs`` below 1, or a name in ``only`` that is not a unit.
    """
    from ._jit import cache_root
    from .params import ParameterError, did_you_mean

    if jobs is None:
        jobs = os.cpu_count() or 1
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ParameterError(f"jobs must be a whole number >= 1, got {jobs!r}", field="jobs")
    t0 = time.perf_counter()
    units = _units()
    if only is not None:
        known = {name: (kind, name) for kind, name in units}
        for name in only:
            if name not in known:
                hint = did_you_mean(name, list(known))
                raise ParameterError(
                    f"nothing to compile is called {name!r}{hint}; see diffdrive scenarios"
                )
        units = [known[name] for name in dict.fromkeys(only)]
    by_key: dict[tuple[Any, ...], list[tuple[str, str]]] = {}
    counter = _Counter()  # building the worlds compiles a little (before any worker starts)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for unit in units:
                by_key.setdefault(_group_key(*unit), []).append(unit)
    finally:
        counter.close()
    groups = list(by_key.values())
    done, compiled = 0, counter.count
    if jobs == 1 or len(groups) == 1:
        for group in groups:
            compiled += _run_units(group)
            done += 1
            if progress is not None:
                progress(done, len(groups))
        jobs = 1
    else:
        jobs = min(jobs, len(groups))
        ctx = get_context("spawn")  # numba's threads and fork do not mix
        with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
            for stage in _stages(groups):
                for n in pool.map(_run_units, stage):
                    compiled += n
                    done += 1
                    if progress is not None:
                        progress(done, len(groups))
    return CompileSummary(
        functions=compiled,
        units=len(units),
        groups=len(groups),
        seconds=time.perf_counter() - t0,
        jobs=jobs,
        cache_dir=cache_root(),
    )

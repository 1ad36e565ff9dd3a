"""A team: several robots in one world, each a full :class:`~diffdrive.sim.Scenario`.

Each member keeps its own robot, start, goal, law, sensors and seed; the world (obstacles,
bounds) and the clock (``dt``, ``duration``, ``control_period``, ``record_dt``) are shared.
:func:`simulate_team` runs a team in the compiled team loop (:mod:`diffdrive.multi.loop`)
and returns one :class:`~diffdrive.sim.Trajectory` per robot (each robot's record keeps its
own columns: its number of range readings and its law's modes differ from the others') and
the team's own record (contacts between robots, closest approach), in a :class:`TeamResult`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numba
import numpy as np
from numpy.typing import NDArray

from ..controllers.base import CompiledController
from ..law import goal_vector, state_size
from ..observation import OBS_HEADER
from ..params import ParameterError
from ..sim import kernel as K
from ..sim.scenario import Scenario
from ..sim.sensing import SENSOR_FIELDS, pack_sensors
from ..sim.simulate import _has_world, _n_rows, _trajectory, pack_params, run_key
from ..sim.trajectory import Trajectory
from .block import MAX_NEIGHBOURS, team_obs_size
from .grid import n_buckets
from .loop import LAW_SLOTS, WATCH, team_loop

__all__ = [
    "MAX_CONTACTS",
    "PARALLEL_FROM",
    "Team",
    "TeamResult",
    "member_seed",
    "prepare",
    "simulate_team",
    "simulate_teams",
]

#: Contacts between robots a run logs (more are counted, not logged).
MAX_CONTACTS = 4096
#: Robots from which one world's control samples run on several threads (``parallel=None``).
PARALLEL_FROM = 32

OnCollision = Literal["stop", "record"]


def member_seed(seed: int, index: int) -> np.uint64:
    """Robot ``index``'s noise key in a world seeded ``seed``.

    Robot 0 draws the single-robot key (:func:`diffdrive.sim.simulate.run_key`), so a team
    of one runs the bits of the lone robot; robot ``i > 0`` draws from
    ``numpy.random.Generator(SeedSequence([seed, i]))``, an independent stream.
    """
    if index == 0:
        return run_key(seed)
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(index)]))
    return np.uint64(rng.integers(0, 2**63 - 1, dtype=np.int64))


def _label(i: int, name: str) -> str:
    return f"robots[{i}] ({name})"


@dataclass(frozen=True)
class Team:
    """Several robots in one world.

    Attributes
    ----------
    members : tuple of Scenario
        One per robot, built-in (compiled) laws only; they share the world (``obstacles``,
        ``bounds``) and ``dt``, ``duration``, ``control_period`` and ``record_dt``. Each
        member's ``sim.seed`` seeds its own noise stream (:func:`member_seed` of it and
        its index).
    names : tuple of str
        One per robot (default ``robot0``, ``robot1``, ...), unique.
    leaders : tuple of int
        Each robot's leader (an index) or -1; a ``formation`` robot needs one.
    on_collision : {"stop", "record"}
        What a contact between two robots does: ``stop`` both robots (status
        ``collided``), or ``record`` it and drive on. A contact with the world always
        stops the robot, as for a lone robot.
    neighbour_range : float
        Distance [m] within which the others are listed in a robot's team block (the
        nearest ten); > 0.
    sensing_range : float
        Farthest [m] a sensor of unlimited range sees another robot; > 0.
    name, description : str
        Shown in results.
    """

    members: tuple[Scenario, ...]
    names: tuple[str, ...] = ()
    leaders: tuple[int, ...] = ()
    on_collision: OnCollision = "stop"
    neighbour_range: float = 1.0
    sensing_range: float = 5.0
    name: str = "team"
    description: str = ""
    _laws: tuple[Any, ...] = field(default=(), repr=False, compare=False)

    def __post_init__(self) -> None:
        members = tuple(self.members)
        object.__setattr__(self, "members", members)
        n = len(members)
        if n == 0:
            raise ParameterError("a team needs at least one robot")
        names = tuple(self.names) or tuple(f"robot{i}" for i in range(n))
        if len(names) != n:
            raise ParameterError(f"names: {len(names)} names for {n} robots")
        for i, nm in enumerate(names):
            if not isinstance(nm, str) or not nm:
                raise ParameterError(f"robots[{i}].name: expected text, got {nm!r}")
            if names.index(nm) != i:
                raise ParameterError(
                    f"robots[{i}].name: {nm!r} is the name of robot {names.index(nm)} too"
                )
        object.__setattr__(self, "names", names)
        leaders = tuple(self.leaders) or (-1,) * n
        if len(leaders) != n:
            raise ParameterError(f"leaders: {len(leaders)} entries for {n} robots")
        object.__setattr__(self, "leaders", tuple(int(x) for x in leaders))
        if self.on_collision not in ("stop", "record"):
            raise ParameterError(
                f"simulation.on_collision: got {self.on_collision!r}; expected stop or record"
            )
        for attr in ("neighbour_range", "sensing_range"):
            value = getattr(self, attr)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ParameterError(f"{attr} must be a finite number > 0, got {value!r}")
        first = members[0] if n else None
        laws: list[Any] = []
        for i, sc in enumerate(members):
            where = _label(i, names[i])
            if not isinstance(sc, Scenario):
                raise ParameterError(
                    f"{where}: a team member is a Scenario, got {type(sc).__name__}"
                )
            if not isinstance(sc.controller, CompiledController):
                raise ParameterError(
                    f"{where}: a team runs built-in (compiled) laws only, not a Python controller"
                )
            if sc.estimation is not None:
                raise ParameterError(
                    f"{where}: a team robot runs without a pose filter (estimator)"
                )
            assert first is not None
            s, f = sc.sim, first.sim
            if (s.dt, s.n_steps, s.control_every, s.record_every) != (
                f.dt,
                f.n_steps,
                f.control_every,
                f.record_every,
            ):
                raise ParameterError(
                    f"{where}: dt, duration, control_period and record_dt are the world's; "
                    f"they differ from robot 0's"
                )
            if (sc.obstacles, sc.bounds) != (first.obstacles, first.bounds):
                raise ParameterError(f"{where}: obstacles and bounds are the world's; they differ")
            law = sc.controller.law
            if law not in laws:
                laws.append(law)
            lead = self.leaders[i]
            if lead != -1 and not 0 <= lead < n:
                raise ParameterError(f"{where}.leader: no robot {lead} in a team of {n}")
            if lead == i:
                raise ParameterError(f"{where}.leader: a robot cannot follow itself")
            if law.name == "formation":
                if lead == -1:
                    raise ParameterError(f"{where}: a formation robot needs a leader")
                self._check_formation(i, sc, members[lead], where)
        if len(laws) > LAW_SLOTS:
            raise ParameterError(
                f"a team world runs at most {LAW_SLOTS} different laws, got {len(laws)}: "
                + ", ".join(lw.name for lw in laws)
            )
        object.__setattr__(self, "_laws", tuple(laws))
        # no two robots may start overlapping: the pairs a k-d tree finds closer than the
        # two largest radii, checked with their own
        radii = np.array([m.robot.footprint_radius for m in members])
        centres = np.array([m.start[:2] for m in members])
        from scipy.spatial import cKDTree

        pairs = sorted(cKDTree(centres).query_pairs(2.0 * float(radii.max())))
        for i, j in pairs:
            a, b = members[i], members[j]
            gap = math.dist(a.start[:2], b.start[:2])
            if gap <= a.robot.footprint_radius + b.robot.footprint_radius:
                raise ParameterError(
                    f"{_label(j, names[j])}.start: overlaps {_label(i, names[i])} "
                    f"(centres {gap:.3g} m apart, radii "
                    f"{a.robot.footprint_radius:g} + {b.robot.footprint_radius:g} m)"
                )

    @staticmethod
    def _check_formation(i: int, sc: Scenario, leader: Scenario, where: str) -> None:
        """The l-psi law's conditions (:mod:`diffdrive.multi.laws`) for this robot."""
        cfg: Any = sc.controller.config  # type: ignore[union-attr]
        period = sc.sim.dt * sc.sim.control_every
        for gain in ("k_l", "k_psi"):
            value = getattr(cfg, gain)
            if value * period >= 1.0:
                raise ParameterError(
                    f"{where}.controller.{gain}: {gain} * control period = {value * period:.3g}"
                    " >= 1; the sampled error would not decay monotonically (needs < 1)"
                )
        room = cfg.l_d - cfg.d
        need = sc.robot.footprint_radius + leader.robot.footprint_radius
        if room <= need:
            raise ParameterError(
                f"{where}.controller.l_d: the slot puts the follower's centre {room:.3g} m from "
                f"the leader's, inside the two footprints ({need:.3g} m); raise l_d"
            )

    @property
    def size(self) -> int:
        """Number of robots."""
        return len(self.members)


@dataclass(frozen=True, eq=False)
class TeamResult:
    """What a team run recorded: one trajectory per robot and the team's own record.

    Attributes
    ----------
    team : Team
    trajectories : tuple of Trajectory
        One per robot, in the team's order (``min_clearance`` counts the other robots).
    contacts : ndarray
        ``(n, 3)``: each contact between two robots as it starts, ``(t [s], i, j)``,
        ``i < j`` (at most :data:`MAX_CONTACTS` logged).
    n_contacts : int
        Contacts counted (logged or not).
    robot_clearance : ndarray
        ``(N,)``: each robot's least gap [m] to another robot's disc (``inf`` alone).
    """

    team: Team
    trajectories: tuple[Trajectory, ...]
    contacts: NDArray[np.float64]
    n_contacts: int
    robot_clearance: NDArray[np.float64]

    @property
    def closest_approach(self) -> float | None:
        """The least gap between two robots' discs over the run [m] (``None`` alone)."""
        v = float(np.min(self.robot_clearance)) if self.robot_clearance.size else math.inf
        return None if math.isinf(v) else v

    def summary(self) -> dict[str, Any]:
        """Per robot and for the team: reached, first and last arrival, closest approach."""
        per = {}
        for name, tr, rc in zip(
            self.team.names, self.trajectories, self.robot_clearance, strict=True
        ):
            s = tr.summary()
            s["robot_clearance"] = None if math.isinf(rc) else float(rc)
            per[name] = s
        arrivals = [tr.time_to_goal for tr in self.trajectories if tr.time_to_goal is not None]
        return {
            "team": self.team.name,
            "robots": len(self.trajectories),
            "all_reached": all(tr.reached_goal for tr in self.trajectories),
            "reached": sum(tr.reached_goal for tr in self.trajectories),
            "first_arrival": min(arrivals) if arrivals else None,
            "last_arrival": max(arrivals) if len(arrivals) == len(self.trajectories) else None,
            "closest_approach": self.closest_approach,
            "contacts": self.n_contacts,
            "collided": sum(tr.collided for tr in self.trajectories),
            "per_robot": per,
        }


class _Packed:
    """A team's arrays in the team loop's layout (see ``run_world``)."""

    def __init__(self, team: Team, record: bool) -> None:
        members = team.members
        n = len(members)
        laws = list(team._laws)
        self.laws = laws
        self.p = np.stack([pack_params(sc) for sc in members])
        self.slots = np.array([laws.index(sc.controller.law) for sc in members], dtype=np.int64)  # type: ignore[union-attr]
        ctrls: list[Any] = [sc.controller for sc in members]
        cw = max(len(c.params) for c in ctrls)
        self.cparams = np.zeros((n, cw))
        for i, c in enumerate(ctrls):
            self.cparams[i, : len(c.params)] = c.params
        self.cstate = np.zeros((n, max(state_size(c.law) for c in ctrls)))
        self.goals = np.stack([goal_vector(sc.goal) for sc in members])
        self.starts = np.array([sc.start for sc in members])
        self.keys = np.array(
            [member_seed(sc.sim.seed, i) for i, sc in enumerate(members)], dtype=np.uint64
        )
        self.leaders = np.array(team.leaders, dtype=np.int64)
        self.recip = np.array([1.0 if c.law.name == "orca" else 0.0 for c in ctrls])
        tables = [pack_sensors(sc.sensors) for sc in members]
        ms = max(1, max(t.shape[0] for t in tables))
        self.sensors = np.zeros((n, ms, SENSOR_FIELDS))
        self.n_sensors = np.zeros(n, dtype=np.int64)
        rmax = max(sc.robot.footprint_radius for sc in members)
        self.reach = np.zeros(n)
        for i, t in enumerate(tables):
            self.sensors[i, : t.shape[0]] = t
            self.n_sensors[i] = t.shape[0]
            far = 0.0
            for row in t:
                mount = math.hypot(row[1], row[2])
                far = max(far, mount + min(row[5], team.sensing_range))
            self.reach[i] = max(team.neighbour_range, far + rmax)
        self.width = K.N_REC + max(t.shape[0] for t in tables)
        self.rows_per = _n_rows(members[0]) if record else 0
        self.obs_len = team_obs_size(max(t.shape[0] for t in tables))
        self.world = members[0].world
        assert self.world is not None
        self.has_world = _has_world(self.world.arrays)
        self.n = n
        # cell sizes: the step grid's the largest distance it checks (two radii and the
        # watched gap), the sample grid's the largest reach
        self.h = np.array([2.0 * rmax + WATCH, float(np.max(self.reach))])
        self.grid_len = 4 * n + n_buckets(n) + 1
        s = members[0].sim
        self.n_steps, self.ce, self.re = s.n_steps, s.control_every, s.record_every
        self.stop = 1 if team.on_collision == "stop" else 0
        self.n_events = K.MAX_EVENTS if record else 64


def _outputs(pk: _Packed, worlds: int, chunks: int = 1) -> dict[str, NDArray[Any]]:
    n = pk.n
    return {
        "st": np.zeros((worlds, n, K.STATE_SIZE)),
        "obs": np.zeros((worlds, n, pk.obs_len)),
        "rec": np.zeros((worlds, n, pk.rows_per, pk.width)),
        "rows": np.zeros((worlds, n), dtype=np.int64),
        "events": np.zeros((worlds, n, pk.n_events, 3)),
        "contacts": np.zeros((worlds, MAX_CONTACTS, 3)),
        "counts": np.zeros((worlds, 1), dtype=np.int64),
        "rclr": np.zeros((worlds, n)),
        "scratch": np.zeros((worlds, n + chunks, 15)),
        "iscratch": np.zeros((worlds, 1 + 2 * chunks, max(n, MAX_NEIGHBOURS)), dtype=np.int64),
        "grid_c": np.zeros((worlds, pk.grid_len), dtype=np.int64),
        "grid_s": np.zeros((worlds, pk.grid_len), dtype=np.int64),
    }


def _result(
    team: Team, pk: _Packed, o: dict[str, NDArray[Any]], b: int, record: bool
) -> TeamResult:
    trs = []
    for i, sc in enumerate(team.members):
        st, rec, rows = o["st"][b, i], o["rec"][b, i], int(o["rows"][b, i])
        ns = int(pk.n_sensors[i])
        rec_i = rec[:, : K.N_REC + ns]
        if not record:
            rec_i = np.zeros((2, K.N_REC + ns))
            rec_i[0, 1:4], rec_i[0, 4:7] = sc.start, sc.start
            K.record_row(
                st, rec_i, 1, np.ascontiguousarray(o["obs"][b, i, : OBS_HEADER + 1 + 5 * ns])
            )
            rows = 2
        named = sc.replace(name=f"{team.name}/{team.names[i]}") if sc.name != team.names[i] else sc
        trs.append(_trajectory(named, st, np.ascontiguousarray(rec_i), rows, o["events"][b, i]))
    nc = int(o["counts"][b, 0])
    return TeamResult(
        team=team,
        trajectories=tuple(trs),
        contacts=o["contacts"][b, : min(nc, MAX_CONTACTS)].copy(),
        n_contacts=nc,
        robot_clearance=o["rclr"][b].copy(),
    )


def _chunks(n_robots: int, worlds: int, parallel: bool | None) -> int:
    """Blocks a single world's control samples are cut into (1: on the calling thread)."""
    if parallel is not None and not isinstance(parallel, bool):
        raise ParameterError(f"parallel must be True, False or None, got {parallel!r}")
    threads = numba.get_num_threads()
    if worlds != 1 or threads < 2 or n_robots < 2:
        return 1  # a batch runs its worlds in parallel, each on one thread
    if parallel is None:
        parallel = n_robots >= PARALLEL_FROM
    return min(threads, n_robots) if parallel else 1


def prepare(
    teams: Sequence[Team], record: bool, parallel: bool | None = None
) -> tuple[Callable[[], None], Callable[[], Any]]:
    """Pack a batch of team worlds; return ``(execute, results)``.

    ``execute()`` runs the compiled loop over the packed arrays (from rest each time: a
    second call repeats the first), ``results()`` reads them into :class:`TeamResult`
    objects. :func:`simulate_teams` calls both once; a benchmark times ``execute`` alone.
    ``parallel`` (for a single world): its robots' control samples on numba's threads
    (``True``), on the calling thread (``False``), or on threads from
    :data:`PARALLEL_FROM` robots on (``None``); the results are the same bits either way.
    """
    pks = [_Packed(t, record) for t in teams]
    pk0 = pks[0]
    for i, (t, pk) in enumerate(zip(teams, pks, strict=True)):
        same = (
            pk.n == pk0.n
            and pk.laws == pk0.laws
            and pk.p.shape == pk0.p.shape
            and pk.cparams.shape == pk0.cparams.shape
            and pk.cstate.shape == pk0.cstate.shape
            and pk.sensors.shape == pk0.sensors.shape
            and (pk.n_steps, pk.ce, pk.re, pk.stop) == (pk0.n_steps, pk0.ce, pk0.re, pk0.stop)
            and pk.obs_len == pk0.obs_len
            and pk.width == pk0.width
            and t.neighbour_range == teams[0].neighbour_range
            and (t.members[0].obstacles, t.members[0].bounds)
            == (teams[0].members[0].obstacles, teams[0].members[0].bounds)
        )
        if not same:
            raise ParameterError(
                f"team {i} ({t.name}) differs from team 0 in its robots, laws, sensors, clock or "
                "world; a batch of team worlds shares them (starts, goals, gains and seeds may "
                "differ)"
            )
    loop = team_loop(tuple(lw.step for lw in pk0.laws), pk0.has_world)
    worlds = len(teams)
    chunks = _chunks(pk0.n, worlds, parallel)
    run_one = loop.run_world_parallel if chunks > 1 else loop.run_world
    o = _outputs(pk0, worlds, chunks)

    def stack(attr: str) -> NDArray[Any]:
        return np.ascontiguousarray(np.stack([getattr(pk, attr) for pk in pks]))

    args = (
        stack("p"),
        stack("slots"),
        stack("cparams"),
        stack("cstate"),
        stack("goals"),
        stack("starts"),
        stack("keys"),
        stack("leaders"),
        stack("recip"),
        stack("sensors"),
        stack("n_sensors"),
        stack("reach"),
    )
    assert pk0.world is not None
    tail = (
        pk0.n_steps,
        pk0.ce,
        pk0.re,
        pk0.stop,
        float(teams[0].neighbour_range),
        pk0.world.arrays,
    )
    h = stack("h")

    def execute() -> None:
        if worlds == 1:
            _one()
        else:
            _many()

    def _one() -> None:
        run_one(
            o["st"][0],
            *(a[0] for a in args),
            *tail,
            o["obs"][0],
            o["rec"][0],
            o["rows"][0],
            o["events"][0],
            o["contacts"][0],
            o["counts"][0],
            o["rclr"][0],
            o["scratch"][0],
            o["iscratch"][0],
            o["grid_c"][0],
            o["grid_s"][0],
            h[0],
        )

    def _many() -> None:
        loop.run_worlds(
            o["st"],
            *args,
            *tail,
            o["obs"],
            o["rec"],
            o["rows"],
            o["events"],
            o["contacts"],
            o["counts"],
            o["rclr"],
            o["scratch"],
            o["iscratch"],
            o["grid_c"],
            o["grid_s"],
            h,
        )

    def results() -> list[TeamResult]:
        return [_result(t, pk0, o, b, record) for b, t in enumerate(teams)]

    return execute, results


def _run(teams: Sequence[Team], record: bool, parallel: bool | None = None) -> list[TeamResult]:
    execute, results = prepare(teams, record, parallel)
    execute()
    out: list[TeamResult] = results()
    return out


def simulate_team(team: Team, *, record: bool = True, parallel: bool | None = None) -> TeamResult:
    """Run one team world in the compiled team loop.

    ``parallel``: each control sample's robots on numba's threads (``True``), on the
    calling thread (``False``), or on threads from :data:`PARALLEL_FROM` robots on
    (``None``, where a parallel launch at every sample costs less than it saves). The
    result does not depend on it, nor on the number of threads, bit for bit.

    Examples
    --------
    >>> from diffdrive.registry import make_controller
    >>> sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5), goal=(1.0, 0.0))
    >>> far = sc.replace(start=(0.0, 1.0, 0.0), goal=(1.0, 1.0))
    >>> result = simulate_team(Team((sc, far)))
    >>> result.summary()["all_reached"]
    True
    """
    if not isinstance(team, Team):
        raise ParameterError(f"simulate_team() takes a Team, got {type(team).__name__}")
    return _run([team], record, parallel)[0]


def simulate_teams(teams: Sequence[Team], *, record: bool = True) -> list[TeamResult]:
    """Run a batch of team worlds in parallel; each equals ``simulate_team`` bit for bit.

    The worlds share their robots' number, laws, sensors, clock and obstacles; starts,
    goals, gains and seeds may differ.
    """
    items = list(teams)
    for i, t in enumerate(items):
        if not isinstance(t, Team):
            raise ParameterError(f"team {i} is a {type(t).__name__}, not a Team")
    if not items:
        return []
    return _run(items, record)

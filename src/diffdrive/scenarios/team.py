"""Scenario files with several robots: a ``robots:`` list, each entry one robot.

The file's top level is a scenario's (``name``, ``description``, ``simulation``,
``obstacles``, ``bounds``) plus ``robots`` and an optional ``team`` mapping
(``neighbour_range``, ``sensing_range``: :class:`~diffdrive.multi.Team`). ``robot``,
``controller`` and ``sensors`` at the top are defaults that an entry's own key replaces
whole. ``simulation.on_collision`` (``stop`` or ``record``) says what a contact between two
robots does. Each entry takes:

``name``
    text, unique (default ``robot<i>``);
``start``, ``goal``
    as a lone robot's (both required);
``robot``, ``controller``, ``sensors``
    as a lone robot's, replacing the defaults;
``seed``
    the robot's seed (default ``simulation.seed``), drawn as stream ``i`` of it;
``leader``
    another robot's name or index (a ``formation`` robot follows it).

Every entry is checked by the single-robot parser, so its messages are the same, prefixed
with ``robots[i] (name)``. A file without ``robots`` is a team of one.
"""

from __future__ import annotations

from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from ..params import ParameterError, did_you_mean
from .guard import GuardError, check_name, short
from .loader import (
    ScenarioError,
    _read_yaml,
    apply_overrides,
    parse_scenario,
    resolve_scenario,
)

__all__ = [
    "ENTRY_KEYS",
    "TEAM_KEYS",
    "is_team_data",
    "is_team_source",
    "list_teams",
    "load_team",
    "parse_team",
]

#: Packaged team scenarios are named ``team/<file stem>``.
TEAM_PREFIX = "team/"

#: Keys of one entry of ``robots``.
ENTRY_KEYS = ("name", "robot", "start", "goal", "controller", "sensors", "seed", "leader")
#: Top-level keys of a file with ``robots``.
TEAM_KEYS = (
    "name",
    "description",
    "robots",
    "team",
    "robot",
    "controller",
    "sensors",
    "simulation",
    "obstacles",
    "bounds",
)
_TEAM_SETTINGS = ("neighbour_range", "sensing_range")
#: Most robots one file may declare.
MAX_ROBOTS = 100_000


def is_team_data(data: Any) -> bool:
    """Whether parsed scenario data declares several robots (a ``robots`` key)."""
    return isinstance(data, Mapping) and "robots" in data


def _key(key: Any) -> str:
    """A key as it goes into a path: as written when short text, else shortened."""
    return key if isinstance(key, str) and len(key) <= 40 else short(key, 40)


def _fail(source: str, path: str, message: str) -> ScenarioError:
    return ScenarioError(f"{source}: {path}: {message}" if path else f"{source}: {message}")


def parse_team(data: Any, source: str = "<scenario>") -> Any:
    """Validate plain data (a parsed YAML document) as a :class:`~diffdrive.multi.Team`."""
    from ..multi import Team

    if not isinstance(data, Mapping):
        raise _fail(source, "", "a scenario file must be a mapping of top-level keys")
    if "robots" not in data:  # the single-robot form: a team of one
        sc = parse_scenario(data, source)
        sim_raw = data.get("simulation")
        if isinstance(sim_raw, Mapping) and "on_collision" in sim_raw:
            raise _fail(source, "simulation.on_collision", "is for files with a robots: list")
        return Team((sc,), names=(sc.name,), name=sc.name, description=sc.description)
    for key in data:
        if key not in TEAM_KEYS:
            raise _fail(
                source,
                _key(key),
                f"unknown top-level key of a file with robots{did_you_mean(str(key), TEAM_KEYS)}"
                f"; allowed: {', '.join(TEAM_KEYS)}",
            )
    entries = data["robots"]
    if not isinstance(entries, list) or not entries:
        raise _fail(source, "robots", f"expected a non-empty list of robots, got {short(entries)}")
    if len(entries) > MAX_ROBOTS:
        raise _fail(source, "robots", f"{len(entries):,} robots; at most {MAX_ROBOTS:,}")
    name = data.get("name", Path(source).stem)
    try:
        check_name(name)
    except GuardError as exc:
        raise _fail(source, "name", str(exc)) from None
    sim_raw = data.get("simulation")
    if sim_raw is not None and not isinstance(sim_raw, Mapping):
        raise _fail(source, "simulation", f"expected a mapping of keys, got {short(sim_raw)}")
    sim = dict(sim_raw or {})
    on_collision = sim.pop("on_collision", "stop")
    if on_collision not in ("stop", "record"):
        hint = did_you_mean(str(on_collision), ["stop", "record"])
        raise _fail(
            source,
            "simulation.on_collision",
            f"got {short(on_collision)}{hint}; expected stop or record",
        )
    settings = data.get("team") or {}
    if not isinstance(settings, Mapping):
        raise _fail(source, "team", f"expected a mapping, got {short(settings)}")
    for key, value in settings.items():
        if key not in _TEAM_SETTINGS:
            raise _fail(
                source,
                f"team.{_key(key)}",
                f"unknown key{did_you_mean(str(key), _TEAM_SETTINGS)}; "
                f"allowed: {', '.join(_TEAM_SETTINGS)}",
            )
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise _fail(source, f"team.{key}", f"got {short(value)}; expected a number > 0")
    names: list[str] = []
    for i, entry in enumerate(entries):
        if not isinstance(entry, Mapping):
            raise _fail(source, f"robots[{i}]", f"expected a mapping, got {short(entry)}")
        nm = entry.get("name", f"robot{i}")
        if not isinstance(nm, str) or not nm:
            raise _fail(source, f"robots[{i}].name", f"expected text, got {short(nm)}")
        if nm in names:
            raise _fail(source, f"robots[{i}].name", f"{nm!r} is robot {names.index(nm)}'s too")
        names.append(nm)
    members = []
    leaders = []
    for i, entry in enumerate(entries):
        where = f"robots[{i}] ({names[i]})"
        for key in entry:
            if key not in ENTRY_KEYS:
                raise _fail(
                    source,
                    f"{where}.{_key(key)}",
                    f"unknown key{did_you_mean(str(key), ENTRY_KEYS)}; "
                    f"allowed: {', '.join(ENTRY_KEYS)}",
                )
        for key in ("start", "goal"):
            if key not in entry:
                raise _fail(source, f"{where}.{key}", "missing; every robot has its own")
        one: dict[str, Any] = {
            k: data[k]
            for k in ("robot", "controller", "sensors", "obstacles", "bounds")
            if k in data
        }
        for k in ("robot", "controller", "sensors", "start", "goal"):
            if k in entry:
                one[k] = entry[k]
        if "controller" not in one:
            raise _fail(source, f"{where}.controller", "missing (and no default at the top)")
        robot_sim = dict(sim)
        if "seed" in entry:
            robot_sim["seed"] = entry["seed"]
        one["simulation"] = robot_sim
        one["name"] = f"{name}/{names[i]}" if isinstance(name, str) else names[i]
        members.append(parse_scenario(one, f"{source}: {where}"))
        lead = entry.get("leader")
        if lead is None:
            leaders.append(-1)
        elif isinstance(lead, str) and lead in names:
            leaders.append(names.index(lead))
        elif isinstance(lead, int) and not isinstance(lead, bool) and 0 <= lead < len(names):
            leaders.append(lead)
        else:
            hint = did_you_mean(str(lead), names) if isinstance(lead, str) else ""
            raise _fail(
                source,
                f"{where}.leader",
                f"got {short(lead)}{hint}; expected another robot's name or index",
            )
    try:
        return Team(
            tuple(members),
            names=tuple(names),
            leaders=tuple(leaders),
            on_collision=on_collision,
            name=str(name),
            description=str(data.get("description", "")),
            neighbour_range=float(settings.get("neighbour_range", 1.0)),
            sensing_range=float(settings.get("sensing_range", 5.0)),
        )
    except ParameterError as exc:
        raise ScenarioError(f"{source}: {exc}") from None


def _teams_root() -> Any:
    return resources.files("diffdrive.scenarios").joinpath("teams")


def list_teams() -> list[str]:
    """Names of the packaged team scenarios (``team/swap-corners``, ...)."""
    root = Path(str(_teams_root()))
    return sorted(TEAM_PREFIX + p.stem for p in root.glob("*.yaml"))


def _resolve(name_or_path: str) -> tuple[str, str]:
    if isinstance(name_or_path, str) and name_or_path in list_teams():
        stem = name_or_path[len(TEAM_PREFIX) :]
        text = _teams_root().joinpath(f"{stem}.yaml").read_text(encoding="utf-8")
        return f"{name_or_path} (packaged)", text
    if isinstance(name_or_path, str) and name_or_path.startswith(TEAM_PREFIX):
        raise ScenarioError(
            f"{name_or_path!r} is not a packaged team scenario"
            f"{did_you_mean(name_or_path, list_teams())}; they are {', '.join(list_teams())}"
        )
    return resolve_scenario(name_or_path)


def is_team_source(name_or_path: str) -> bool:
    """Whether a file or packaged name holds a ``robots`` list (unreadable: ``False``)."""
    try:
        source, text = _resolve(name_or_path)
        return is_team_data(_read_yaml(text, source))
    except ScenarioError:
        return False


def load_team(name_or_path: str, overrides: list[str] | None = None) -> Any:
    """Load a scenario file or packaged name as a :class:`~diffdrive.multi.Team`.

    A file with a ``robots`` list gives its robots; a single-robot file a team of one.
    ``overrides`` are ``key.path=value`` settings applied before the checks, as for a lone
    robot's file; they reach the top-level keys and the defaults (``controller.k_goal=1``),
    not the entries of the ``robots`` list.

    Examples
    --------
    >>> team = load_team("team/swap-corners")
    >>> team.size, team.names[0]
    (4, 'south-west')
    """
    source, text = _resolve(name_or_path)
    data = _read_yaml(text, source)
    if overrides:
        data = apply_overrides(data, overrides, source)
    return parse_team(data, source)

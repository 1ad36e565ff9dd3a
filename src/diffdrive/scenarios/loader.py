"""The strict scenario-file loader.

A scenario file is YAML with a fixed top level (``name``, ``robot``, ``start``, ``goal``,
``controller``, ``simulation``, ``obstacles``). Every key is checked: an unknown key gets a
"did you mean", a duplicated key is an error, and every value is checked against the
parameter it sets. Errors are :class:`ScenarioError`, whose message names the file, the key
path, the bad value and what is allowed.

Nested keys map one to one onto the fields of :class:`~diffdrive.robot.Robot` (and
``robot.motor`` onto :class:`~diffdrive.motors.MotorParams`),
:class:`~diffdrive.sim.SimConfig` (and ``simulation.faults`` onto
:class:`~diffdrive.sim.Faults`) and the chosen controller's config class.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import types
import typing
from collections.abc import Callable, Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from ..controllers.wheel_pi import ContinuousPIConfig, FirmwarePIConfig
from ..motors import MotorParams
from ..params import ParameterError, did_you_mean
from ..registry import build_controller, get_controller
from ..robot import Robot
from ..sensors import sensor_from_spec
from ..sim.config import Faults, SimConfig
from ..sim.scenario import Scenario
from . import guard
from .guard import GuardError, check_name, check_tree, read_bounded, short

__all__ = [
    "TOP_LEVEL_KEYS",
    "ScenarioError",
    "apply_overrides",
    "expand_sweep",
    "list_packaged",
    "load_scenario",
    "load_scenarios",
    "parse_scenario",
    "resolve_scenario",
]

TOP_LEVEL_KEYS = (
    "name",
    "description",
    "robot",
    "start",
    "goal",
    "controller",
    "simulation",
    "obstacles",
    "bounds",
    "sensors",
    "beacons",
    "beacon_sensor",
    "estimator",
    "hil",
    "sweep",
)
_PACKAGED = "packaged"


#: Most runs one sweep may expand into.
MAX_SWEEP_RUNS = 100_000

#: Longest ``--set`` value [characters].
MAX_OVERRIDE_LENGTH = 10_000


class ScenarioError(ValueError):
    """A scenario file (or override) is invalid; the message says where and how to fix it."""


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that bounds what a document may cost.

    It refuses aliases (``*name``: the only way a short file expands into a huge tree, and
    no scenario needs a shared value; anchors alone are harmless), nesting deeper than
    :data:`~diffdrive.scenarios.guard.MAX_DEPTH` (refused while composing, before the
    recursion goes on), keys that are not text and duplicated keys. It reads ``1e-3`` (no
    dot) as a number, as YAML 1.2 does, so that a quoted ``"1e-3"`` is the only text form.
    """

    def __init__(self, stream: Any) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            line = event.start_mark.line + 1
            raise ScenarioError(
                f"line {line}: the alias *{short(event.anchor, 30)} is not allowed; scenario "
                "files refuse YAML aliases (they can expand a small file enormously): write "
                "the value out"
            )
        self._depth += 1
        try:
            if self._depth > guard.MAX_DEPTH:
                line = self.peek_event().start_mark.line + 1
                raise ScenarioError(f"line {line}: nested deeper than {guard.MAX_DEPTH} levels")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _no_duplicates(loader: _StrictLoader, node: yaml.MappingNode, deep: bool = False) -> Any:
    seen: dict[Any, Any] = {}
    for key_node, _ in node.value:
        line = key_node.start_mark.line + 1
        if not isinstance(key_node, yaml.ScalarNode):
            raise ScenarioError(
                f"line {line}: a {'list' if isinstance(key_node, yaml.SequenceNode) else 'mapping'}"
                " is used as a key; every key is a word, e.g. k_s"
            )
        key = loader.construct_object(key_node, deep=deep)
        if not isinstance(key, str):
            raise ScenarioError(f"line {line}: key {short(key)} is not text; every key is a word")
        if key in seen:
            raise ScenarioError(f"line {line}: key {short(key)} appears twice")
        seen[key] = True
    return loader.construct_mapping(node, deep=deep)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _no_duplicates)
_StrictLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*\.?[0-9_]*|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


def _fail(source: str, path: str, message: str) -> ScenarioError:
    where = f"{source}: {path}" if path else source
    return ScenarioError(f"{where}: {message}")


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _describe(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if origin is typing.Literal:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(tp))
    if origin in (types.UnionType, typing.Union):
        return " or ".join(_describe(a) for a in typing.get_args(tp) if a is not type(None))
    if tp is float:
        return "a number"
    if tp is int:
        return "an integer"
    if tp is bool:
        return "true or false"
    if origin is tuple:
        return "a list of numbers"
    return getattr(tp, "__name__", str(tp))


def _coerce(tp: Any, value: Any, source: str, path: str) -> Any:
    """Check ``value`` against the annotation ``tp``; return it in the field's type."""
    origin = typing.get_origin(tp)
    bad = _fail(source, path, f"got {short(value)}; expected {_describe(tp)}")
    if origin in (types.UnionType, typing.Union):
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        for a in args:
            if a is type(None):
                continue
            try:
                return _coerce(a, value, source, path)
            except ScenarioError:
                continue
        raise bad
    if origin is typing.Literal:
        if value not in typing.get_args(tp):
            choices = [str(a) for a in typing.get_args(tp)]
            hint = did_you_mean(str(value), choices)
            raise _fail(source, path, f"got {short(value)}{hint}; expected {_describe(tp)}")
        return value
    if tp is float:
        if not _is_number(value):
            raise bad
        return float(value)
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise bad
        return value
    if tp is str:
        if not isinstance(value, str):
            raise bad
        return value
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, list | tuple):
            raise bad
        if args and typing.get_origin(args[0]) is tuple:  # nested, e.g. waypoints
            return value  # the config class checks the shape itself
        if not all(_is_number(v) for v in value):
            raise bad
        return tuple(float(v) for v in value)
    return value


def build_config(cls: type, raw: Any, source: str, path: str, nested: Mapping[str, Any]) -> Any:
    """Build dataclass ``cls`` from the mapping ``raw`` at key ``path``, strictly.

    ``nested`` maps field names to a builder for fields that are themselves mappings.
    """
    if raw is None:
        raw = {}
    if not isinstance(raw, Mapping):
        raise _fail(source, path, f"expected a mapping of keys, got {short(raw)}")
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls) if f.init]
    kwargs: dict[str, Any] = {}
    for key, value in raw.items():
        sub = f"{path}.{key}" if path else str(key)
        if key not in names:
            allowed = ", ".join(n for n in names)
            raise _fail(
                source, sub, f"unknown key{did_you_mean(str(key), names)}; allowed: {allowed}"
            )
        if key in nested:
            kwargs[key] = nested[key](value, sub)
        else:
            kwargs[key] = _coerce(hints[key], value, source, sub)
    try:
        return cls(**kwargs)
    except (ParameterError, ValueError, TypeError) as exc:
        msg = str(exc)
        first = getattr(exc, "field", None) or msg.split(" ", 1)[0].split(".")[-1]
        if first in names:  # the message names a field: point at it
            return_path = f"{path}.{first}" if path else first
            raise _fail(source, return_path, msg) from None
        raise _fail(source, path, msg) from None


def _controller(raw: Any, source: str) -> Any:
    if not isinstance(raw, Mapping) or "type" not in raw:
        raise _fail(
            source,
            "controller",
            "expected a mapping with a 'type' key, e.g. {type: cartesian, k_s: 0.4, k_theta: 0.5}",
        )
    params = {k: v for k, v in raw.items() if k != "type"}
    try:
        spec = get_controller(str(raw["type"]))
    except ParameterError as exc:
        raise _fail(source, "controller.type", str(exc)) from None
    config = build_config(spec.config_cls, params, source, "controller", {})
    try:
        return build_controller(spec, config)
    except (ParameterError, ValueError, OSError) as exc:
        raise _fail(source, "controller", str(exc)) from None


def parse_scenario(data: Any, source: str = "<scenario>") -> Scenario:
    """Validate a scenario given as plain data (a parsed YAML document)."""
    if not isinstance(data, Mapping):
        raise _fail(
            source,
            "",
            "a scenario file must be a mapping of the top-level keys " + ", ".join(TOP_LEVEL_KEYS),
        )
    try:
        check_tree(data)
    except GuardError as exc:
        raise ScenarioError(f"{source}: {exc}") from None
    if "robots" in data:  # several robots: diffdrive.scenarios.team
        raise _fail(
            source, "robots", "a file with several robots is a team: load it with load_team()"
        )
    for key in data:
        if key not in TOP_LEVEL_KEYS:
            raise _fail(
                source,
                short(key, 40),
                f"unknown top-level key{did_you_mean(str(key), TOP_LEVEL_KEYS)}; "
                f"allowed: {', '.join(TOP_LEVEL_KEYS)}",
            )
    if "controller" not in data:
        raise _fail(source, "controller", "missing; e.g. {type: cartesian, k_s: 0.4, k_theta: 0.5}")
    name = data.get("name", Path(source).stem)
    try:
        check_name(name)
    except GuardError as exc:
        raise _fail(source, "name", str(exc)) from None
    description = data.get("description", "")
    if not isinstance(description, str):
        raise _fail(source, "description", f"expected text, got {short(description)}")

    def motor(raw: Any, path: str) -> MotorParams:
        return build_config(MotorParams, raw, source, path, {})

    def faults(raw: Any, path: str) -> Faults:
        return build_config(Faults, raw, source, path, {})

    def wheel_loop(raw: Any, path: str) -> Any:
        if raw is None:
            return None
        kinds = {"firmware_pi": FirmwarePIConfig, "continuous_pi": ContinuousPIConfig}
        if not isinstance(raw, Mapping) or raw.get("type") not in (*kinds, "p"):
            got = raw.get("type") if isinstance(raw, Mapping) else raw
            hint = did_you_mean(str(got), [*kinds, "p"])
            raise _fail(
                source,
                f"{path}.type",
                f"got {got!r}{hint}; expected p, firmware_pi or "
                "continuous_pi, e.g. {type: firmware_pi, kp: 50, ki: 5}",
            )
        params = {k: v for k, v in raw.items() if k != "type"}
        if raw["type"] == "p":
            if params:
                raise _fail(source, path, "type p takes no keys; its gain is robot.wheel_kp")
            return None
        cls = kinds[raw["type"]]
        if cls is FirmwarePIConfig and "signed" not in params:
            # direction can be told only from quadrature encoders
            robot_raw = data.get("robot") or {}
            params["signed"] = robot_raw.get("encoder", "single") == "quadrature"
        return build_config(cls, params, source, path, {})

    robot = build_config(
        Robot, data.get("robot"), source, "robot", {"motor": motor, "wheel_loop": wheel_loop}
    )
    sim_raw = data.get("simulation")
    sim_map = dict(sim_raw) if isinstance(sim_raw, Mapping) else sim_raw
    fault_cfg = Faults()
    if isinstance(sim_map, dict) and "faults" in sim_map:
        fault_cfg = faults(sim_map.pop("faults"), "simulation.faults")
    sim = build_config(SimConfig, sim_map, source, "simulation", {})
    controller = _controller(data["controller"], source)
    obstacles = data.get("obstacles") or []
    if not isinstance(obstacles, list):
        raise _fail(source, "obstacles", f"expected a list, got {short(obstacles)}")
    bounds = data.get("bounds")
    if bounds is not None:
        bounds = _coerce(tuple[float, ...], bounds, source, "bounds")
    sensors_raw = data.get("sensors") or []
    if not isinstance(sensors_raw, list):
        raise _fail(source, "sensors", f"expected a list of sensors, got {short(sensors_raw)}")
    _check_sensor_count(sensors_raw, source)
    sensors = []
    for i, spec in enumerate(sensors_raw):
        try:
            sensors.append(sensor_from_spec(spec))
        except (ParameterError, ValueError, TypeError) as exc:
            raise _fail(source, f"sensors[{i}]", str(exc)) from None
    estimation = _estimation(data, source)
    hil_plant = None
    if data.get("hil") is not None:  # the emulated robot's roughness (diffdrive hil)
        from ..embedded.hil import HILPlant

        hil_plant = build_config(HILPlant, data["hil"], source, "hil", {})
    try:
        return Scenario(
            controller=controller,
            start=data.get("start", (0.0, 0.0, 0.0)),
            goal=data.get("goal", (1.0, 1.0)),
            robot=robot,
            sim=sim,
            faults=fault_cfg,
            name=name,
            obstacles=tuple(obstacles),
            description=description,
            bounds=bounds,
            sensors=tuple(sensors),
            estimation=estimation,
            hil=hil_plant,
        )
    except ParameterError as exc:
        msg = str(exc)
        first = msg.split(" ", 1)[0].rstrip(":")
        key = first if first in ("start", "goal", "obstacles", "sensors") else ""
        if key in ("obstacles", "sensors"):
            msg = msg.split(" ", 1)[1]
        raise _fail(source, key, msg) from None


def _estimation(data: Mapping[str, Any], source: str) -> Any:
    """``beacons``, ``beacon_sensor`` and ``estimator`` (:mod:`diffdrive.estimation`), or None."""
    if not any(k in data for k in ("beacons", "beacon_sensor", "estimator")):
        return None
    from ..estimation import BeaconMap, BeaconSensor, Estimation, estimator_from_spec

    if "estimator" not in data:
        raise _fail(
            source, "estimator", "missing; beacons are read by an estimator, e.g. {type: ekf}"
        )
    if "beacons" not in data:
        raise _fail(
            source, "beacons", "missing; the estimator needs beacons, e.g. [[0, 0], [2, 0]]"
        )

    def build(key: str, fn: Callable[[Any], Any]) -> Any:
        try:
            return fn(data.get(key))
        except (ParameterError, TypeError) as exc:
            raise _fail(source, key, str(exc)) from None

    sensor_raw = data.get("beacon_sensor")
    if sensor_raw is not None and not isinstance(sensor_raw, Mapping):
        raise _fail(
            source, "beacon_sensor", f"expected a mapping, e.g. {{kind: range}}, got {sensor_raw!r}"
        )
    parts = (
        build("estimator", estimator_from_spec),
        build("beacons", BeaconMap.from_spec),
        BeaconSensor() if sensor_raw is None else build("beacon_sensor", BeaconSensor.from_mapping),
    )
    return Estimation(*parts)


def _check_sensor_count(sensors_raw: list[Any], source: str) -> None:
    """Refuse more sensors than the compiled loop carries, before any is built."""
    from ..sim.sensing import MAX_SENSOR_ROWS as MAX_SENSORS

    total = 0
    for i, spec in enumerate(sensors_raw):
        count: Any = 1
        if isinstance(spec, Mapping) and spec.get("type") == "ring":
            count = spec.get("count", 8)
            if isinstance(count, bool) or not isinstance(count, int) or count < 1:
                raise _fail(
                    source, f"sensors[{i}].count", f"got {short(count)}; expected an integer >= 1"
                )
        total += count
        if total > MAX_SENSORS:
            raise _fail(
                source,
                f"sensors[{i}]" + (".count" if count != 1 else ""),
                f"{total:,} sensors in all is more than the {MAX_SENSORS:,} a run carries "
                "(a ring counts each member)",
            )


def _read_yaml(text: str, source: str) -> Any:
    try:
        return yaml.load(text, Loader=_StrictLoader)  # a SafeLoader subclass
    except ScenarioError as exc:
        raise ScenarioError(f"{source}: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ScenarioError(f"{source}:{where}: not valid YAML: {short(problem, 120)}") from None
    except (ValueError, TypeError, OverflowError, RecursionError) as exc:
        # a scalar the constructors cannot build (an integer of 5000 digits, a bad date...)
        text = str(exc)
        if "integer string conversion" in text:
            text = "a number with thousands of digits"
        raise ScenarioError(f"{source}: not valid YAML: {short(text, 120)}") from None


def parse_value(text: str) -> Any:
    """Parse an override's value as a YAML scalar or flow collection (``0.3``, ``[1, 2]``).

    The value is read as strictly as a file (no aliases, bounded nesting); a value that is
    not valid YAML is taken as text.

    Raises
    ------
    ScenarioError
        For a value longer than :data:`MAX_OVERRIDE_LENGTH` or one the strict reader refuses.
    """
    if len(text) > MAX_OVERRIDE_LENGTH:
        raise ScenarioError(
            f"--set value of {len(text):,} characters is longer than {MAX_OVERRIDE_LENGTH:,}"
        )
    try:
        return yaml.load(text, Loader=_StrictLoader)
    except yaml.YAMLError:
        return text
    except ScenarioError as exc:  # an alias, too deep, a key that is not text
        raise ScenarioError(f"--set value {short(text)}: {exc}") from None
    except (ValueError, TypeError, OverflowError, RecursionError) as exc:
        raise ScenarioError(f"--set value {short(text)}: {short(str(exc), 120)}") from None


def apply_overrides(data: Any, overrides: list[str], source: str) -> Any:
    """Apply ``key.path=value`` overrides to parsed scenario data (a copy is returned)."""
    import copy

    out = copy.deepcopy(data) if isinstance(data, dict) else {}
    for item in overrides:
        if "=" not in item:
            raise ScenarioError(
                f"--set {short(item)}: expected key.path=value, e.g. controller.k_s=0.3"
            )
        path, _, value = item.partition("=")
        keys = [k for k in path.strip().split(".") if k]
        if not keys:
            raise ScenarioError(f"--set {short(item)}: empty key path")
        node = out
        for k in keys[:-1]:
            child = node.get(k)
            if child is None:
                child = {}
                node[k] = child
            if not isinstance(child, dict):
                raise ScenarioError(f"--set {short(item)}: {short(k)} is not a mapping in {source}")
            node = child
        node[keys[-1]] = parse_value(value)
    return out


def _packaged_root() -> Any:
    return resources.files("diffdrive.scenarios").joinpath(_PACKAGED)


def list_packaged() -> list[str]:
    """Names of the packaged scenarios (``go-to-point``, ``thesis/fig4.16``, ...)."""
    root = Path(str(_packaged_root()))
    return sorted(
        str(p.relative_to(root).with_suffix("")).replace("\\", "/") for p in root.rglob("*.yaml")
    )


def resolve_scenario(name_or_path: str) -> tuple[str, str]:
    """Return ``(source, text)`` for a file path or a packaged scenario name."""
    if not isinstance(name_or_path, str | Path) or "\x00" in str(name_or_path):
        raise ScenarioError(f"{short(name_or_path)}: not a file name")
    path = Path(name_or_path)
    try:
        exists = os.path.lexists(path)
    except (OSError, ValueError):
        exists = False
    if path.suffix in {".yaml", ".yml"} or exists:
        try:
            return str(path), read_bounded(path)
        except GuardError as exc:
            raise ScenarioError(str(exc)) from None
    names = list_packaged()
    if name_or_path in names:
        text = _packaged_root().joinpath(f"{name_or_path}.yaml").read_text(encoding="utf-8")
        return f"{name_or_path} (packaged)", text
    raise ScenarioError(
        f"{name_or_path!r} is neither a scenario file nor a packaged scenario"
        f"{did_you_mean(name_or_path, names)}; `diffdrive scenarios` lists the packaged ones"
    )


def _format_value(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, list):
        return "[" + ",".join(_format_value(v) for v in value) + "]"
    return str(value)


def expand_sweep(data: Any, source: str, overrides: list[str] | None = None) -> list[Any]:
    """Expand a scenario's ``sweep`` into one plain-data scenario per combination.

    ``sweep`` maps key paths to lists of values (``controller.k_s: [0.1, 0.3]``); several
    keys make their cartesian product, in the order written. An override of a swept key
    removes that key from the sweep. Each variant's ``name`` gets a ``[key=value, ...]``
    suffix.
    """
    import copy
    import itertools

    if not isinstance(data, Mapping):
        return [data]
    sweep = data.get("sweep")
    base = {k: v for k, v in data.items() if k != "sweep"}
    overridden = {o.partition("=")[0].strip() for o in overrides or []}
    if overrides:
        base = apply_overrides(base, overrides, source)
    if sweep is None:
        return [base]
    if not isinstance(sweep, Mapping) or not sweep:
        raise _fail(
            source, "sweep", f"expected a mapping of key.path: [values], got {short(sweep)}"
        )
    axes = []
    for key, values in sweep.items():
        if not isinstance(values, list) or not values:
            raise _fail(source, f"sweep.{key}", f"expected a non-empty list, got {short(values)}")
        if key not in overridden:
            axes.append((str(key), values))
    if not axes:
        return [base]
    n_runs = math.prod(len(v) for _, v in axes)
    if n_runs > MAX_SWEEP_RUNS:
        raise _fail(
            source,
            "sweep",
            f"{n_runs:,} runs is more than the {MAX_SWEEP_RUNS:,} a sweep may expand into; "
            "use fewer values per key",
        )
    out = []
    for combo in itertools.product(*(vals for _, vals in axes)):
        sets = [
            f"{k}={json_value}" for (k, _), json_value in zip(axes, _as_yaml(combo), strict=True)
        ]
        variant = apply_overrides(copy.deepcopy(base), sets, source)
        label = ", ".join(
            f"{k.rsplit('.', 1)[-1]}={_format_value(v)}"
            for (k, _), v in zip(axes, combo, strict=True)
        )
        variant["name"] = f"{base.get('name', Path(source).stem)}[{label}]"
        out.append(variant)
    return out


def _as_yaml(values: tuple[Any, ...]) -> list[str]:
    import json

    return [json.dumps(v) for v in values]  # JSON is valid YAML flow syntax


def load_scenarios(name_or_path: str, overrides: list[str] | None = None) -> list[Scenario]:
    """Load a scenario file or packaged scenario, expanding its ``sweep`` into a list.

    Examples
    --------
    >>> [sc.name for sc in load_scenarios("go-to-point")]
    ['go-to-point']
    """
    source, text = resolve_scenario(name_or_path)
    data = _read_yaml(text, source)
    return [parse_scenario(v, source) for v in expand_sweep(data, source, overrides)]


def load_scenario(name_or_path: str, overrides: list[str] | None = None) -> Scenario:
    """Load and validate one scenario (a file or packaged name), with optional overrides.

    A sweep must be narrowed to one run with overrides of its swept keys.

    Examples
    --------
    The packaged ``go-to-point`` runs the cartesian law with ``k_s = 0.4`` from the origin to
    ``(1, 1)`` m; an override replaces one value and keeps the rest:

    >>> sc = load_scenario("go-to-point", ["controller.k_s=0.3"])
    >>> sc.controller.spec.name, sc.controller.config.k_s, sc.controller.config.k_theta
    ('cartesian', 0.3, 0.5)
    >>> sc.start, sc.goal
    ((0.0, 0.0, 0.0), (1.0, 1.0))
    >>> try:
    ...     load_scenario("go-to-point", ["controller.k_ss=0.3"])
    ... except ScenarioError as e:
    ...     print(str(e).split(";")[0])
    go-to-point (packaged): controller.k_ss: unknown key (did you mean 'k_s'?)
    """
    scenarios = load_scenarios(name_or_path, overrides)
    if len(scenarios) != 1:
        raise ScenarioError(
            f"{name_or_path}: a sweep of {len(scenarios)} runs; pick one with --set on each "
            "swept key, or load it with load_scenarios()"
        )
    return scenarios[0]

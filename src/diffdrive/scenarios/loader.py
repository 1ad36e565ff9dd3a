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
import re
import types
import typing
from collections.abc import Mapping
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
    "sweep",
)
_PACKAGED = "packaged"


_FLOAT_TEXT = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+")


class ScenarioError(ValueError):
    """A scenario file (or override) is invalid; the message says where and how to fix it."""


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that rejects duplicated mapping keys."""


def _no_duplicates(loader: _StrictLoader, node: yaml.MappingNode, deep: bool = False) -> Any:
    seen: dict[Any, Any] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            line = key_node.start_mark.line + 1
            raise ScenarioError(f"line {line}: key {key!r} appears twice")
        seen[key] = True
    return loader.construct_mapping(node, deep=deep)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _no_duplicates)


def _fail(source: str, path: str, message: str) -> ScenarioError:
    where = f"{source}: {path}" if path else source
    return ScenarioError(f"{where}: {message}")


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _check_finite(value: Any, source: str, path: str) -> None:
    """Reject NaN and infinities anywhere in a file."""
    if _is_number(value) and not math.isfinite(value):
        raise _fail(source, path, f"{value!r} is not a finite number")
    if isinstance(value, Mapping):
        for k, v in value.items():
            _check_finite(v, source, f"{path}.{k}" if path else str(k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _check_finite(v, source, f"{path}[{i}]")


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
    bad = _fail(source, path, f"got {value!r}; expected {_describe(tp)}")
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
            raise _fail(source, path, f"got {value!r}{hint}; expected {_describe(tp)}")
        return value
    if tp is float:
        if isinstance(value, str) and _FLOAT_TEXT.fullmatch(value.strip()):
            # YAML 1.1 reads 1e-3 (no dot) as text; it is plainly meant as a number
            return float(value)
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
        raise _fail(source, path, f"expected a mapping of keys, got {raw!r}")
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]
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
    for key in data:
        if key not in TOP_LEVEL_KEYS:
            raise _fail(
                source,
                str(key),
                f"unknown top-level key{did_you_mean(str(key), TOP_LEVEL_KEYS)}; "
                f"allowed: {', '.join(TOP_LEVEL_KEYS)}",
            )
    _check_finite(dict(data), source, "")
    if "controller" not in data:
        raise _fail(source, "controller", "missing; e.g. {type: cartesian, k_s: 0.4, k_theta: 0.5}")
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str) or not name:
        raise _fail(source, "name", f"expected a non-empty string, got {name!r}")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise _fail(source, "description", f"expected text, got {description!r}")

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
        raise _fail(source, "obstacles", f"expected a list, got {obstacles!r}")
    bounds = data.get("bounds")
    if bounds is not None:
        bounds = _coerce(tuple[float, ...], bounds, source, "bounds")
    sensors_raw = data.get("sensors") or []
    if not isinstance(sensors_raw, list):
        raise _fail(source, "sensors", f"expected a list of sensors, got {sensors_raw!r}")
    sensors = []
    for i, spec in enumerate(sensors_raw):
        try:
            sensors.append(sensor_from_spec(spec))
        except (ParameterError, ValueError, TypeError) as exc:
            raise _fail(source, f"sensors[{i}]", str(exc)) from None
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
        )
    except ParameterError as exc:
        msg = str(exc)
        first = msg.split(" ", 1)[0].rstrip(":")
        key = first if first in ("start", "goal", "obstacles", "sensors") else ""
        if key in ("obstacles", "sensors"):
            msg = msg.split(" ", 1)[1]
        raise _fail(source, key, msg) from None


def _read_yaml(text: str, source: str) -> Any:
    try:
        return yaml.load(text, Loader=_StrictLoader)  # a SafeLoader subclass
    except ScenarioError as exc:
        raise ScenarioError(f"{source}: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ScenarioError(f"{source}:{where}: not valid YAML: {problem}") from None


def parse_value(text: str) -> Any:
    """Parse an override's value as a YAML scalar or flow collection (``0.3``, ``[1, 2]``)."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def apply_overrides(data: Any, overrides: list[str], source: str) -> Any:
    """Apply ``key.path=value`` overrides to parsed scenario data (a copy is returned)."""
    import copy

    out = copy.deepcopy(data) if isinstance(data, dict) else {}
    for item in overrides:
        if "=" not in item:
            raise ScenarioError(f"--set {item!r}: expected key.path=value, e.g. controller.k_s=0.3")
        path, _, value = item.partition("=")
        keys = [k for k in path.strip().split(".") if k]
        if not keys:
            raise ScenarioError(f"--set {item!r}: empty key path")
        node = out
        for k in keys[:-1]:
            child = node.get(k)
            if child is None:
                child = {}
                node[k] = child
            if not isinstance(child, dict):
                raise ScenarioError(f"--set {item!r}: {k!r} is not a mapping in {source}")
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
    path = Path(name_or_path)
    if path.suffix in {".yaml", ".yml"} or path.exists():
        try:
            return str(path), path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise ScenarioError(f"{path}: no such file") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise ScenarioError(f"{path}: cannot read: {exc}") from None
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
        raise _fail(source, "sweep", f"expected a mapping of key.path: [values], got {sweep!r}")
    axes = []
    for key, values in sweep.items():
        if not isinstance(values, list) or not values:
            raise _fail(source, f"sweep.{key}", f"expected a non-empty list, got {values!r}")
        if key not in overridden:
            axes.append((str(key), values))
    if not axes:
        return [base]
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
    >>> sc = load_scenario("go-to-point", ["controller.k_s=0.3"])
    >>> sc.controller.config.k_s
    0.3
    """
    scenarios = load_scenarios(name_or_path, overrides)
    if len(scenarios) != 1:
        raise ScenarioError(
            f"{name_or_path}: a sweep of {len(scenarios)} runs; pick one with --set on each "
            "swept key, or load it with load_scenarios()"
        )
    return scenarios[0]

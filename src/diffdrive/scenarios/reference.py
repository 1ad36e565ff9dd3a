"""The scenario-file reference, generated from the parameter classes' docstrings.

``python -m diffdrive.scenarios.reference`` prints it as Markdown; the documentation site's
scenario page is generated from it on every build (``docs/_pages.py``). ``--write FILE``
replaces a file's section between the markers ``<!-- scenario-reference:start -->`` and
``<!-- scenario-reference:end -->``.
"""

from __future__ import annotations

import argparse
import dataclasses
import inspect
import math
import re
import sys
from pathlib import Path
from typing import Any

__all__ = ["MARKERS", "attribute_docs", "scenario_reference", "update_file"]

MARKERS = ("<!-- scenario-reference:start -->", "<!-- scenario-reference:end -->")


def attribute_docs(cls: type) -> dict[str, str]:
    """Map field names to their text in the numpydoc ``Attributes`` sections of ``cls``.

    A field that a class does not describe takes the text of the nearest base class that does.
    """
    out: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        out.update({k: v for k, v in _own_attribute_docs(klass).items() if v})
    return out


def _own_attribute_docs(cls: type) -> dict[str, str]:
    doc = cls.__dict__.get("__doc__") or ""
    doc = inspect.cleandoc(doc)
    m = re.search(r"^Attributes\n-+\n(.*?)(?:\n\S[^\n]*\n-+\n|\Z)", doc, re.S | re.M)
    if not m:
        return {}
    out: dict[str, str] = {}
    names: list[str] = []
    lines: list[str] = []

    def flush() -> None:
        for n in names:  # "a, b : float" documents two fields at once
            out[n] = " ".join(lines).strip()

    for line in m.group(1).splitlines():
        head = re.match(r"^(\w+(?:\s*,\s*\w+)*)\s*:", line)
        if head and not line.startswith(" "):
            flush()
            names, lines = [n.strip() for n in head.group(1).split(",")], []
        elif names:
            lines.append(line.strip())
    flush()
    return out


def _default(field: dataclasses.Field[Any]) -> str:
    if field.default is not dataclasses.MISSING:
        value = field.default
    elif field.default_factory is not dataclasses.MISSING:
        value = field.default_factory()
        if dataclasses.is_dataclass(value):
            from ..sensors import SENSOR_TYPES

            names = {cls: name for name, cls in SENSOR_TYPES.items()}
            if type(value) in names:
                return f"`{{type: {names[type(value)]}}}`"
            return "(its own table)"
    else:
        return "required"
    if isinstance(value, float) and math.isinf(value):
        return "no limit"
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, tuple):
        return "[" + ", ".join(f"{v:g}" for v in value) + "]"
    return f"{value!r}".replace("'", "")


def _table(cls: type, skip: tuple[str, ...] = ()) -> list[str]:
    docs = attribute_docs(cls)
    rows = ["| key | default | meaning |", "| --- | --- | --- |"]
    for f in dataclasses.fields(cls):
        if f.name in skip or not f.init:  # a packed constant, not a key
            continue
        text = docs.get(f.name, "").replace("|", "\\|").replace("``", "`")
        rows.append(f"| `{f.name}` | {_default(f)} | {text} |")
    return rows


def scenario_reference() -> str:
    """The whole reference as Markdown."""
    from ..controllers import registered
    from ..motors import MotorParams
    from ..robot import Robot
    from ..sim.config import Faults, SimConfig
    from .loader import TOP_LEVEL_KEYS

    out = [
        "Top-level keys: " + ", ".join(f"`{k}`" for k in TOP_LEVEL_KEYS) + ". "
        "`start` is `[x, y, theta]` [m, m, rad] (default `[0, 0, 0]`); `goal` is `[x, y]` or "
        "`[x, y, theta]` (default `[1, 1]`); `name` defaults to the file's name. Unknown keys, "
        "duplicated keys and non-finite numbers are errors.",
        "",
        "### `robot`",
        "",
        *_table(Robot),
        "",
        "### `robot.motor`",
        "",
        *_table(MotorParams),
        "",
        "### `simulation`",
        "",
        *_table(SimConfig),
        "",
        "### `simulation.faults`",
        "",
        *_table(Faults),
        "",
        "### `controller`",
        "",
        "`type` picks one of the registered controllers; the other keys are its parameters.",
        "",
    ]
    for name, spec in sorted(registered().items()):
        out += [f"#### `type: {name}`: {spec.summary}", "", *_table(spec.config_cls), ""]
    out += [
        "### `obstacles` and `bounds`",
        "",
        "`obstacles` is a list; each item is one of `{segment: [[x1, y1], [x2, y2]]}`, "
        "`{polyline: [[x, y], ...]}`, `{polygon: [[x, y], ...]}` (solid, not self-intersecting) "
        "or `{circle: {center: [x, y], radius: r}}`, in metres. `bounds: [xmin, ymin, xmax, "
        "ymax]` puts walls around the world. A start or goal inside an obstacle is an error.",
        "",
        "### `sensors`",
        "",
        "A list of range sensors, each `{type: ..., ...}`; `mount` is `[x, y, theta]` on the "
        "robot [m, m, rad]. Their readings reach the controller at every control sample.",
        "",
    ]
    from ..sensors import SENSOR_TYPES

    for name, cls in SENSOR_TYPES.items():
        summary = (inspect.getdoc(cls) or "").split("\n", 1)[0]
        out += [f"#### `type: {name}`: {summary.replace('``', '`')}", "", *_table(cls), ""]
    out += _estimation_reference()
    from ..embedded.hil import HILPlant

    out += [
        "### `hil`",
        "",
        "How rough the emulated robot is when `diffdrive hil` runs a firmware example on the "
        "scenario (every option off by default); other commands ignore it.",
        "",
        *_table(HILPlant),
        "",
    ]
    return "\n".join(out).rstrip() + "\n"


def _estimation_reference() -> list[str]:
    """``beacons``, ``beacon_sensor`` and ``estimator`` (:mod:`diffdrive.estimation`)."""
    from ..estimation import ESTIMATORS, BeaconSensor

    out = [
        "### `beacons`, `beacon_sensor` and `estimator`",
        "",
        "Localisation (`simulation.feedback: estimate` drives on it). `beacons` is a list of "
        "`[x, y]` or `{id: n, position: [x, y]}` [m]; `beacon_sensor` measures them from the "
        "robot's centre; `estimator` is `{type: ekf | particle, ...}`, stepped at every control "
        "sample on the sample's encoder ticks and the beacon readings.",
        "",
        "#### `beacon_sensor`",
        "",
        *_table(BeaconSensor),
        "",
    ]
    for name, cls in ESTIMATORS.items():
        summary = (inspect.getdoc(cls) or "").split("\n", 1)[0]
        out += [f"#### `estimator: {{type: {name}}}`: {summary}", "", *_table(cls), ""]
    return out


def update_file(path: Path) -> bool:
    """Replace the marked section of ``path`` with the reference; return whether it changed."""
    text = path.read_text(encoding="utf-8")
    start, end = MARKERS
    if start not in text or end not in text:
        raise ValueError(f"{path}: markers {start} ... {end} not found")
    head, rest = text.split(start, 1)
    _, tail = rest.split(end, 1)
    new = f"{head}{start}\n{scenario_reference()}{end}{tail}"
    if new != text:
        path.write_text(new, encoding="utf-8")
        return True
    return False


def main(argv: list[str] | None = None) -> int:
    """Print the reference, or write it into a file's marked section."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", type=Path, help="file whose marked section to replace")
    args = parser.parse_args(argv)
    if args.write:
        changed = update_file(args.write)
        print(f"{args.write}: {'updated' if changed else 'already up to date'}")
    else:
        sys.stdout.write(scenario_reference())
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

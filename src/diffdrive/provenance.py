"""Where an output folder came from: ``run.json``, and the clean-up of a command's own old files.

Every folder ``diffdrive run`` writes gets a ``run.json``: the package version, the command
line, the scenario as given and as resolved (every parameter after defaults and ``--set``),
the SHA-256 of the file's text and of the resolved scenario, the seeds, the platform, the
wall time and the files written. A rerun into the same folder removes the files its earlier
run listed there and does not write again (a ``--no-plot`` rerun drops the old figure, a
single run drops an earlier sweep's folders), and nothing else.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import platform
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from . import __version__

__all__ = ["MANIFEST", "provenance", "remove_stale", "resolved_scenario"]

#: The provenance file's name in an output folder.
MANIFEST = "run.json"


def _plain(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out = {"type": type(value).__name__}
        keys = [f.name for f in dataclasses.fields(value) if f.init]  # not packed constants
        out.update({k: _plain(getattr(value, k)) for k in keys})
        return out
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, str | int | float | bool) or value is None:
        return value
    return repr(value)


def resolved_scenario(scenario: Any) -> dict[str, Any]:
    """Every parameter of a scenario, after defaults and overrides, as plain data."""
    ctrl = scenario.controller
    config = getattr(ctrl, "config", None)
    controller: Any = (
        {"type": ctrl.name, **{k: v for k, v in _plain(config).items() if k != "type"}}
        if config is not None
        else {"type": "python", "callable": repr(ctrl)}
    )
    return {
        "name": scenario.name,
        "start": list(scenario.start),
        "goal": list(scenario.goal),
        "robot": _plain(scenario.robot),
        "simulation": _plain(scenario.sim),
        "faults": _plain(scenario.faults),
        "controller": controller,
        "obstacles": _plain(list(scenario.obstacles)),
        "bounds": _plain(scenario.bounds),
        "sensors": _plain(list(scenario.sensors)),
    }


def _sha256(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()


def provenance(
    scenarios: Sequence[Any],
    *,
    command: Sequence[str],
    source: str,
    source_text: str | None,
    overrides: Sequence[str],
    wall_time: float,
    files: Sequence[Path],
    out: Path,
) -> dict[str, Any]:
    """The content of ``run.json`` for runs of ``scenarios`` written as ``files`` under ``out``."""
    import numpy

    resolved = [resolved_scenario(sc) for sc in scenarios]
    canonical = json.dumps(resolved, sort_keys=True, default=str)  # Infinity is fine to hash
    return {
        "diffdrive_version": __version__,
        "command": list(command),
        "scenario": source,
        "overrides": list(overrides),
        "source_sha256": None if source_text is None else _sha256(source_text),
        "resolved_sha256": _sha256(canonical),
        "seeds": [sc.sim.seed for sc in scenarios],
        "platform": {
            "python": sys.version.split()[0],
            "system": platform.system(),
            "machine": platform.machine(),
            "numpy": numpy.__version__,
        },
        "wall_time_s": round(wall_time, 3),
        "files": sorted(str(Path(f).relative_to(out)) for f in files),
        "resolved": resolved if len(resolved) > 1 else resolved[0],
    }


def remove_stale(out: Path, keep: Sequence[Path]) -> list[Path]:
    """Remove the files an earlier ``run.json`` in ``out`` listed that are not in ``keep``.

    Only files listed there, inside ``out``, are removed (and folders left empty by it);
    anything else in the folder is left alone. Returns what was removed.
    """
    manifest = out / MANIFEST
    try:
        earlier = json.loads(manifest.read_text(encoding="utf-8")).get("files", [])
    except (OSError, ValueError, AttributeError):
        return []
    if not isinstance(earlier, list):
        return []
    root = out.resolve()
    kept = {Path(k).resolve() for k in keep}
    removed = []
    for name in earlier:
        if not isinstance(name, str):
            continue
        path = (out / name).resolve()
        if not path.is_relative_to(root) or path == root or path in kept or not path.is_file():
            continue
        path.unlink()
        removed.append(path)
        parent = path.parent
        while parent != root and parent.is_relative_to(root) and not any(parent.iterdir()):
            parent.rmdir()
            parent = parent.parent
    return removed

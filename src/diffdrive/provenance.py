"""Where an output folder came from: ``run.json``, and the clean-up of a command's own old files.

Every folder a command writes (``run``, ``sweep``, ``compare``, ``hil``, ``reproduce``) gets
a ``run.json``: the package version, the command line, the scenario as given and as resolved
(every parameter after defaults and ``--set``), the SHA-256 of the file's text and of the
resolved scenario, the seeds, the platform, the wall time and the files written. ``animate``
writes one file, so its record sits beside it (``animation.gif`` -> ``animation.run.json``).

A rerun of the same command into the same folder removes the files its earlier run listed
there and does not write again (a ``--no-plot`` rerun drops the old figure, a sweep of fewer
points drops the extra rows' files, a single run drops an earlier multi-run's folders), and
nothing else. A folder that holds another command's output is refused before any work starts
(:func:`claim`), unless ``force`` is given: then that output's files are removed in the same way.

Wall times and dates live only in ``run.json``, so every other file of a folder is the same
byte for byte when the same command runs again.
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
from .params import ParameterError

__all__ = [
    "MANIFEST",
    "FolderInUse",
    "claim",
    "manifest_for_file",
    "provenance",
    "record",
    "remove_stale",
    "resolved_scenario",
]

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
    source: str | None,
    source_text: str | None,
    overrides: Sequence[str],
    wall_time: float,
    files: Sequence[Path],
    out: Path,
    extra: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The content of ``run.json`` for runs of ``scenarios`` written as ``files`` under ``out``.

    ``scenarios`` may be empty (a command that runs no scenario file, such as ``reproduce``);
    ``extra`` adds command-specific keys (a sweep's axes, a reproduction's figure times).
    """
    import numpy

    resolved = [resolved_scenario(sc) for sc in scenarios]
    canonical = json.dumps(resolved, sort_keys=True, default=str)  # Infinity is fine to hash
    record: dict[str, Any] = {
        "diffdrive_version": __version__,
        "command": list(command),
        "scenario": source,
        "overrides": list(overrides),
        "source_sha256": None if source_text is None else _sha256(source_text),
        "resolved_sha256": _sha256(canonical) if resolved else None,
        "seeds": [sc.sim.seed for sc in scenarios],
        "platform": {
            "python": sys.version.split()[0],
            "system": platform.system(),
            "machine": platform.machine(),
            "numpy": numpy.__version__,
        },
        "wall_time_s": round(wall_time, 3),
        "files": sorted({Path(f).resolve().relative_to(out.resolve()).as_posix() for f in files}),
        "resolved": (resolved if len(resolved) > 1 else resolved[0]) if resolved else None,
    }
    record.update(extra or {})
    return record


class FolderInUse(ParameterError):
    """An output folder holds another command's output (and ``--force`` was not given)."""


def _earlier(manifest: Path) -> dict[str, Any] | None:
    try:
        data = json.loads(manifest.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def _subcommand(record: dict[str, Any]) -> str | None:
    cmd = record.get("command")
    if isinstance(cmd, list) and len(cmd) > 1 and isinstance(cmd[1], str):
        return cmd[1]
    return None


def claim(out: Path, command: str, *, force: bool = False, manifest: str = MANIFEST) -> None:
    """Check, before any work, that ``command`` may write into ``out``.

    The folder may be new, hold no ``run.json``, or hold the output of an earlier run of the
    same command (whose files the new run then replaces). Output of another command is
    refused with :class:`FolderInUse`, unless ``force``: it is then replaced too.
    """
    earlier = _earlier(out / manifest)
    if earlier is None or force:
        return
    other = _subcommand(earlier)
    if other is None or other == command:
        return
    listed = [f for f in earlier.get("files", []) if isinstance(f, str) and f != manifest]
    if not any((out / f).is_file() for f in listed):
        return
    raise FolderInUse(
        f"--out {out}: holds the output of `diffdrive {other}` ({out / manifest}); give "
        f"another --out, or --force to replace those files"
    )


def manifest_for_file(path: Path) -> Path:
    """The provenance file of a one-file output: ``animation.gif`` -> ``animation.run.json``."""
    return path.with_name(f"{path.stem}.run.json")


def record(
    out: Path,
    written: Sequence[Path],
    *,
    scenarios: Sequence[Any] = (),
    command: Sequence[str],
    source: str | None = None,
    source_text: str | None = None,
    overrides: Sequence[str] = (),
    wall_time: float,
    extra: dict[str, Any] | None = None,
    keep_earlier: bool = False,
    manifest: Path | None = None,
) -> Path:
    """Finish an output folder: remove the earlier run's stale files, write its ``run.json``.

    ``written`` are the files this run wrote under ``out``. With ``keep_earlier`` (a partial
    rerun, e.g. ``reproduce --only``) the earlier run's files that still exist are kept and
    listed again instead. Returns the provenance file's path.
    """
    from .files import atomic_write_text

    target = out / MANIFEST if manifest is None else manifest
    files = [*written, target]
    if keep_earlier:
        earlier = _earlier(target) or {}
        names = earlier.get("files", [])
        files += [out / n for n in names if isinstance(n, str) and _inside(out, out / n)]
        files = [f for f in files if f == target or Path(f).is_file()]
    else:
        remove_stale(out, files, manifest=target)
    data = provenance(
        scenarios,
        command=command,
        source=source,
        source_text=source_text,
        overrides=overrides,
        wall_time=wall_time,
        files=files,
        out=out,
        extra=extra,
    )
    from .cli import strict_json

    return atomic_write_text(target, strict_json(data))


def _inside(root: Path, path: Path) -> bool:
    r, p = root.resolve(), path.resolve()
    return p != r and p.is_relative_to(r)


def remove_stale(out: Path, keep: Sequence[Path], *, manifest: Path | None = None) -> list[Path]:
    """Remove the files an earlier ``run.json`` in ``out`` listed that are not in ``keep``.

    Only files listed there, inside ``out``, are removed (and folders left empty by it);
    anything else in the folder is left alone. Returns what was removed.
    """
    manifest = out / MANIFEST if manifest is None else manifest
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

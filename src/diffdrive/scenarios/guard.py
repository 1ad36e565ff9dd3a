"""What a scenario file may cost: bounded reading, bounded YAML, bounded values, safe labels.

Scenario files are shared, so the loader treats every file as coming from a stranger. Before
a file is parsed it must be a regular file of at most :data:`MAX_FILE_BYTES`; it is opened
without blocking, so a FIFO or a device given as its path is refused at once instead of
hanging. While it is parsed, YAML aliases are refused outright (they are the only way a short
file expands into a huge tree, the "billion laughs"; no scenario needs shared values) and
nesting deeper than :data:`MAX_DEPTH` is refused before the recursion goes on. After it is
parsed, :func:`check_tree` walks the (now small, alias-free) tree once: every key must be
text, every value plain data, every number within :data:`NUMBER_BOUND` (and every position
within :data:`POSITION_BOUND` m), and quoted numbers are refused with a hint.

A scenario's ``name`` is a label, never a path: :func:`safe_folder_name` turns it into one
folder name with no separators, no ``..``, no control characters and a bounded length.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import stat
import unicodedata
from collections.abc import Mapping
from pathlib import Path
from typing import Any

__all__ = [
    "MAX_DEPTH",
    "MAX_FILE_BYTES",
    "MAX_FOLDER_NAME",
    "MAX_INT",
    "MAX_NAME_LENGTH",
    "NUMBER_BOUND",
    "POSITION_BOUND",
    "GuardError",
    "check_tree",
    "read_bounded",
    "safe_folder_name",
    "short",
]

#: Largest scenario file [bytes]. The packaged ones are under 8 kB; 1 MB holds about 50,000
#: obstacle vertices and parses in about a second.
MAX_FILE_BYTES = 1_000_000

#: Deepest nesting of mappings and lists (the schema itself needs 5).
MAX_DEPTH = 32

#: Largest magnitude of any number in a file (gains, times, rates...): products of a few such
#: numbers stay far inside a float's range, so the compiled arithmetic stays finite.
NUMBER_BOUND = 1e9

#: Largest magnitude of a coordinate [m] (start, goal, obstacles, bounds, waypoints).
POSITION_BOUND = 1e6

#: Largest integer anywhere (a seed, say): exact in a float and in the compiled code's int64.
MAX_INT = 2**53

#: Longest scenario name [characters].
MAX_NAME_LENGTH = 200

#: Longest folder name made from a scenario name [characters].
MAX_FOLDER_NAME = 64

#: Keys whose values (and everything inside them) are coordinates or sizes [m].
_POSITION_KEYS = frozenset({"start", "goal", "bounds", "obstacles", "waypoints"})
#: Keys whose values may be whole numbers beyond NUMBER_BOUND (up to MAX_INT).
_LARGE_INT_KEYS = frozenset({"seed"})
#: Keys whose text values are free text, never numbers.
_TEXT_KEYS = frozenset({"name", "description"})
#: Keys whose value may be ``.inf`` ("no limit"): the robot's wheel-speed limit.
_UNLIMITED_KEYS = frozenset({"max_wheel_speed"})

_NUMBER_TEXT = re.compile(r"\s*[-+]?(\d[\d_]*\.?\d*|\.\d+)([eE][-+]?\d+)?\s*")


class GuardError(ValueError):
    """A file or a value is beyond what a scenario may cost; the message says which bound."""


def short(value: Any, limit: int = 60) -> str:
    """``repr(value)`` cut to at most ``limit`` characters (an error never echoes megabytes)."""
    if isinstance(value, str) and len(value) > 4 * limit:
        value = value[: 4 * limit]  # repr of a huge string is itself huge
    elif isinstance(value, list | tuple | Mapping) and len(value) > limit:
        return f"<{type(value).__name__} of {len(value)} items>"
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def read_bounded(path: str | os.PathLike[str], limit: int = MAX_FILE_BYTES) -> str:
    """Read a scenario file as UTF-8 text, refusing anything but a small regular file.

    The path is checked with ``os.stat`` before it is opened, and opened with
    ``O_NONBLOCK`` (then checked again on the open descriptor), so a FIFO, a device or a
    directory is refused at once and never blocks.

    Raises
    ------
    GuardError
        Missing, not a regular file, larger than ``limit`` bytes, or not UTF-8 text.
    """
    p = Path(path)
    try:
        info = os.stat(p)
    except FileNotFoundError:
        raise GuardError(f"{p}: no such file") from None
    except OSError as exc:
        raise GuardError(f"{p}: cannot read: {exc.strerror or exc}") from None
    _require_regular(p, info.st_mode)
    if info.st_size > limit:
        raise GuardError(
            f"{p}: {info.st_size:,} bytes is more than the {limit:,} a scenario file may have"
        )
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(p, flags)
    except OSError as exc:
        raise GuardError(f"{p}: cannot read: {exc.strerror or exc}") from None
    try:
        _require_regular(p, os.fstat(fd).st_mode)  # the file may have been swapped since
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, min(1 << 20, limit + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise GuardError(f"{p}: cannot read: {exc.strerror or exc}") from None
    finally:
        os.close(fd)
    if size > limit:
        raise GuardError(f"{p}: more than the {limit:,} bytes a scenario file may have")
    try:
        return b"".join(chunks).decode("utf-8")
    except UnicodeDecodeError as exc:
        raise GuardError(f"{p}: not UTF-8 text (byte {exc.start})") from None


def _require_regular(p: Path, mode: int) -> None:
    if stat.S_ISREG(mode):
        return
    kind = (
        "a directory"
        if stat.S_ISDIR(mode)
        else "a FIFO (named pipe)"
        if stat.S_ISFIFO(mode)
        else "a device"
        if stat.S_ISCHR(mode) or stat.S_ISBLK(mode)
        else "a socket"
        if stat.S_ISSOCK(mode)
        else "not a regular file"
    )
    raise GuardError(f"{p}: is {kind}; give a scenario file (.yaml)")


def check_name(name: Any) -> str:
    """A scenario name: non-empty text, at most :data:`MAX_NAME_LENGTH` characters, printable."""
    if not isinstance(name, str) or not name.strip():
        raise GuardError(f"expected a non-empty string, got {short(name)}")
    if len(name) > MAX_NAME_LENGTH:
        raise GuardError(f"{len(name)} characters is more than {MAX_NAME_LENGTH}")
    bad = [c for c in name if unicodedata.category(c)[0] == "C"]
    if bad:
        raise GuardError(
            f"contains the control character {bad[0]!r}; a name is one line of printable text"
        )
    return name


def safe_folder_name(name: str, fallback: str = "scenario") -> str:
    """A label turned into one safe folder name.

    Only letters, digits and ``=.-_`` survive (anything else becomes ``_``); there is no
    separator, no leading dot (so never ``.`` or ``..``) and at most
    :data:`MAX_FOLDER_NAME` characters (a longer name is cut and ends in a hash of the whole).

    Examples
    --------
    >>> safe_folder_name("../../etc/passwd")
    'etc_passwd'
    >>> safe_folder_name("go-to-point")
    'go-to-point'
    """
    text = unicodedata.normalize("NFKC", str(name))
    out = "".join(c if (c.isascii() and c.isalnum()) or c in "=.-_" else "_" for c in text)
    out = out.strip("._-")
    if len(out) > MAX_FOLDER_NAME:  # cut, keeping distinct names distinct
        digest = hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()[:8]
        out = out[: MAX_FOLDER_NAME - 9].rstrip("._-") + "-" + digest
    return out or fallback


def _key_text(key: Any, path: str) -> str:
    where = f"{path}: " if path else ""
    if not isinstance(key, str):
        raise GuardError(f"{where}key {short(key)} is not text; every key is a word, e.g. k_s")
    if not key or len(key) > 64 or any(unicodedata.category(c)[0] in "CZ" for c in key):
        raise GuardError(
            f"{where}key {short(key)} is not a word (at most 64 printable characters, no "
            "spaces), e.g. k_s"
        )
    return key


def check_tree(data: Any, path: str = "", depth: int = 0) -> None:
    """Walk parsed scenario data once and refuse what no scenario needs.

    Raises
    ------
    GuardError
        Non-text keys; values that are not plain data (mappings, lists, text, numbers,
        true/false, null); non-finite numbers; numbers beyond :data:`NUMBER_BOUND` (integers
        beyond :data:`MAX_INT` for a seed); coordinates beyond :data:`POSITION_BOUND`;
        quoted numbers; nesting deeper than :data:`MAX_DEPTH`. The message starts with the
        key path.
    """
    _walk(data, path, depth, position=False, key="")


def _walk(value: Any, path: str, depth: int, position: bool, key: str) -> None:
    where = path or "(top level)"
    if depth > MAX_DEPTH:
        raise GuardError(f"{where}: nested deeper than {MAX_DEPTH} levels")
    if isinstance(value, Mapping):
        for k, v in value.items():
            k = _key_text(k, path)
            sub = f"{path}.{k}" if path else k
            _walk(v, sub, depth + 1, position or k in _POSITION_KEYS, k)
        return
    if isinstance(value, list | tuple):
        for i, v in enumerate(value):
            _walk(v, f"{path}[{i}]", depth + 1, position, key)
        return
    if value is None or isinstance(value, bool):
        return
    if isinstance(value, int):
        if position and abs(value) > POSITION_BOUND:
            raise GuardError(
                f"{where}: {short(value)} m is farther than the bound +-{POSITION_BOUND:g} m"
            )
        limit = MAX_INT if key in _LARGE_INT_KEYS else NUMBER_BOUND
        if abs(value) > limit:
            raise GuardError(f"{where}: {short(value)} is beyond the bound +-{limit:.3g}")
        return
    if isinstance(value, float):
        if value == math.inf and key in _UNLIMITED_KEYS:
            return
        if not math.isfinite(value):
            raise GuardError(f"{where}: {value!r} is not a finite number")
        if position and abs(value) > POSITION_BOUND:
            raise GuardError(
                f"{where}: {value:g} m is farther than the bound +-{POSITION_BOUND:g} m"
            )
        if abs(value) > NUMBER_BOUND:
            raise GuardError(f"{where}: {value:g} is beyond the bound +-{NUMBER_BOUND:g}")
        return
    if isinstance(value, str):
        if key not in _TEXT_KEYS and len(value) < 64 and _NUMBER_TEXT.fullmatch(value):
            raise GuardError(
                f"{where}: {short(value)} is text, not a number; write it without quotes"
            )
        return
    raise GuardError(
        f"{where}: {short(value)} ({type(value).__name__}) is not plain data; "
        "use numbers, text, true/false, lists and mappings"
    )

"""Compilation options shared by the compiled kernels, and where their machine code is cached.

Reference counting
------------------
The simulator's loop functions (``sim/kernel.py``: ``advance``, ``run_one``, ``run_batch``)
allocate nothing and return scalars, so they compile without numba's reference counting
(``NO_REFCOUNT``): its increments and decrements of the array arguments that the inlined
helpers pass around cost more than the arithmetic of a step. numba hands that choice down to
every function they call unless the callee sets it itself, so the entry points below them
that may allocate arrays (the controller dispatch, the wheel loop) set it back on with
``WITH_REFCOUNT``, and those that never do (the world queries, sensing) set ``NO_ALLOC``
themselves: numba compiles a function once per signature, with the options of whichever
caller came first, and caches it so; a callee that leaves them unset gets a caller's by
chance. A cold compile (empty cache) fails loudly if something allocates without reference
counting. ``_nrt`` is a private numba option, so ``pyproject.toml`` caps numba's version at
the last release it was checked against.

The cache
---------
numba stamps a function's cached machine code with its *own* source file only, so an edit
to a function it calls in another module would keep running the old, inlined code. The
package's compiled functions are therefore cached by :class:`PackageCacheLocator`, which
:func:`install_cache_locator` (called first thing by ``import diffdrive``) puts in front of
numba's own locators. For every function defined in a file of this package:

* the *source stamp* is ``(numba version, sha256 of every .py file of the package)``: any
  edit anywhere in the package, or another numba, makes every cached entry stale, and numba
  then compiles afresh and overwrites the entry in place (same directory, same file
  names), so nothing accumulates and there is nothing to prune. The hash is of the files'
  contents (about 0.6 MB, a few milliseconds, once per process), not of their sizes and
  modification times: an install from a wheel or a ``git checkout`` sets times that say
  nothing about the contents, an edit can keep the size, and a ``touch`` should not cost a
  recompile;
* the *directory* is ``NUMBA_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/diffdrive`` (or
  ``~/.cache/diffdrive``), else, where none of those can be written (a read-only install
  with no writable home), a private directory under the system's temporary directory; a
  sub-directory per source directory, named as numba names it.

Functions defined outside the package (a user's own law) keep numba's own locators.
"""

from __future__ import annotations

import hashlib
import os
import stat
import sys
import tempfile
from functools import lru_cache
from pathlib import Path
from typing import Any

import numba
from numba.core import config
from numba.core.caching import CacheImpl, _CacheLocator

__all__ = [
    "NO_ALLOC",
    "NO_REFCOUNT",
    "WITH_REFCOUNT",
    "PackageCacheLocator",
    "cache_root",
    "install_cache_locator",
    "source_hash",
]

NO_REFCOUNT: dict[str, Any] = {"_nrt": False}
WITH_REFCOUNT: dict[str, Any] = {"_nrt": True}
#: Options of compiled functions that allocate nothing and never divide by zero (the world
#: queries, sensing): no reference counting, and numpy's error model, so a float division
#: carries no zero check (it would give inf or nan, never raise). Set on the function itself,
#: so it compiles the same whichever caller (or the cache) compiled it first.
NO_ALLOC: dict[str, Any] = {"error_model": "numpy", **NO_REFCOUNT}

#: The package's directory: functions defined in files below it use the package's locator.
PACKAGE_DIR = os.path.realpath(os.path.dirname(os.path.abspath(__file__)))


@lru_cache(maxsize=1)
def source_hash() -> str:
    """Return the sha256 (hex) of every ``.py`` file of the package, paths included.

    Computed once per process; files are taken in sorted order of their path relative to
    the package, so the hash does not depend on where the package lies.
    """
    h = hashlib.sha256()
    root = Path(PACKAGE_DIR)
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        if "__pycache__" in rel:
            continue
        h.update(rel.encode())
        h.update(b"\0")
        h.update(path.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


def _writable_dir(path: str) -> bool:
    """Create ``path`` if needed and check that a file can be written in it."""
    try:
        os.makedirs(path, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except OSError:
        return False
    return True


def _private_temp_dir() -> str | None:
    """A cache directory under the temporary directory that only this user can write."""
    uid = os.getuid() if hasattr(os, "getuid") else 0
    path = os.path.join(tempfile.gettempdir(), f"diffdrive-cache-{uid}")
    try:
        os.makedirs(path, mode=0o700, exist_ok=True)
        st = os.lstat(path)
        # someone else's directory (or a link) could feed us their pickles: do not use it
        if (
            stat.S_ISDIR(st.st_mode)
            and (not hasattr(os, "getuid") or st.st_uid == uid)
            and not st.st_mode & (stat.S_IWGRP | stat.S_IWOTH)
            and _writable_dir(path)
        ):
            return path
        return tempfile.mkdtemp(prefix="diffdrive-cache-")
    except OSError:
        return None


def _candidate_roots() -> list[str]:
    roots = []
    numba_dir = getattr(config, "CACHE_DIR", "")  # NUMBA_CACHE_DIR
    if numba_dir:
        roots.append(os.path.abspath(numba_dir))
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg and os.path.isabs(xdg):
        roots.append(os.path.join(xdg, "diffdrive"))
    else:
        roots.append(os.path.join(os.path.expanduser("~"), ".cache", "diffdrive"))
    return roots


@lru_cache(maxsize=1)
def cache_root() -> str | None:
    """Return the directory the package's compiled functions are cached under (see above).

    ``None`` when not even a temporary directory can be written; numba's own locators then
    decide. Chosen once per process.
    """
    for root in _candidate_roots():
        if _writable_dir(root):
            return root
    return _private_temp_dir()


class PackageCacheLocator(_CacheLocator):
    """numba cache locator for the functions defined in this package's files.

    Parameters
    ----------
    py_func : function
        The Python function being compiled.
    py_file : str
        The file it is defined in.
    """

    def __init__(self, py_func: Any, py_file: str, root: str) -> None:
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        self._cache_path = os.path.join(root, self.get_suitable_cache_subpath(py_file))

    def get_cache_path(self) -> str:
        """Directory of this function's index and data files."""
        return self._cache_path

    def get_source_stamp(self) -> tuple[str, str]:
        """``(numba version, hash of the package's sources)``: stale after any edit."""
        return (numba.__version__, source_hash())

    def get_disambiguator(self) -> str:
        """The function's first line, as numba's own file-backed locators use."""
        return str(self._lineno)

    @classmethod
    def from_function(cls, py_func: Any, py_file: str) -> PackageCacheLocator | None:
        """Return the locator for a function of the package, ``None`` for any other function."""
        if getattr(sys, "frozen", False) or not os.path.isfile(py_file):
            return None
        real = os.path.realpath(py_file)
        if os.path.commonpath([real, PACKAGE_DIR]) != PACKAGE_DIR:
            return None
        root = cache_root()
        if root is None:
            return None
        self = cls(py_func, py_file, root)
        try:
            self.ensure_cache_path()
        except OSError:
            return None
        return self


def install_cache_locator() -> None:
    """Put :class:`PackageCacheLocator` first among numba's cache locators (idempotent)."""
    classes: list[Any] = list(CacheImpl._locator_classes)
    if PackageCacheLocator not in classes:
        classes.insert(0, PackageCacheLocator)
        CacheImpl._locator_classes = classes

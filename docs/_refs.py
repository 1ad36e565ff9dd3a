"""How the site resolves a Python cross-reference that Sphinx cannot (``nitpicky`` is on).

``conf.py`` connects :func:`resolve_reexported` to Sphinx's ``missing-reference`` event.
"""

from __future__ import annotations

import importlib
import inspect
from typing import Any

__all__ = ["documented_name", "resolve_reexported"]


def documented_name(target: str, module: str | None) -> str | None:
    """Where the object a reference names is documented: its defining module's name for it.

    The packages re-export what most code needs, and the docstrings say so
    (``diffdrive.sim.Scenario``), but each object is documented once, in the module that
    defines it (``diffdrive.sim.scenario.Scenario``). A name relative to the current module is
    tried too. ``None`` when the name does not import.
    """
    for name in [target] + ([f"{module}.{target}"] if module else []):
        parts = name.split(".")
        for i in range(len(parts), 0, -1):
            try:
                obj = importlib.import_module(".".join(parts[:i]))
            except Exception:  # not a module (or an empty name): try the shorter prefix
                continue
            try:
                for attr in parts[i:]:
                    owner, obj = obj, getattr(obj, attr)
            except AttributeError:
                break
            if inspect.ismodule(obj):
                return obj.__name__
            where, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
            if isinstance(where, str) and isinstance(qualname, str):
                return f"{where}.{qualname}"
            if inspect.ismodule(owner):  # a constant: documented where it was found
                return f"{owner.__name__}.{parts[-1]}"
            break
    return None


def resolve_reexported(app: Any, env: Any, node: Any, contnode: Any) -> Any:
    """Resolve a Python reference that Sphinx could not: the name must exist.

    A re-exported name links to where its object is documented; a name that imports but has
    no page of its own (a private base class, a constant, another project's class: the build
    runs offline, without intersphinx) is shown as code without a link. A name that does not
    import (a typo, something renamed or removed) is left unresolved, so the build warns and
    fails.
    """
    if node.get("refdomain") != "py":
        return None
    name = documented_name(node["reftarget"], node.get("py:module"))
    if name is None:
        return None
    py = env.get_domain("py")
    found = py.resolve_xref(env, node["refdoc"], app.builder, node["reftype"], name, node, contnode)
    return found if found is not None else contnode

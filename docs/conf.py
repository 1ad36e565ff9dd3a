"""Sphinx configuration of the diffdrive documentation (``make docs``).

Before the build, the pages that are generated from the code are written into
``docs/_generated/``, which ``scenarios.md`` and ``cli.md`` include: the scenario reference
(``diffdrive.scenarios.reference``) and each command's ``--help``. The tutorials are MyST
notebooks executed by myst-nb on every build; an error or a failed assertion in any cell fails
the build.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT / "src"))
os.environ.setdefault("MPLBACKEND", "Agg")

import diffdrive  # noqa: E402

sys.path.insert(0, str(DOCS))
from _pages import generate  # noqa: E402
from _refs import resolve_reexported  # noqa: E402

project = "diffdrive"
author = "the diffdrive authors"
copyright = "the diffdrive authors"  # noqa: A001
release = diffdrive.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_nb",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb"}
exclude_patterns = [
    "_build", "_generated", "jupyter_execute", "examples", "gallery", "README.md",
]  # fmt: skip
html_theme = "furo"
html_title = f"diffdrive {release}"
html_static_path: list[str] = []

# numpydoc: the API pages list members through autodoc, not numpydoc's own tables
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
autodoc_default_options = {
    "members": True,
    "undoc-members": False,
    "show-inheritance": False,
    # each object once, in the module that defines it: a package's or a module's re-exports
    # (names in its __all__ imported from elsewhere) are not documented again under its name
    "ignore-module-all": True,
}
autodoc_typehints = "none"
# [source] links to the documenting module's own code only: following an alias such as
# registry.ControllerSpec = law.Law would send law's source links to the registry's names
viewcode_follow_imported_members = False
autodoc_member_order = "bysource"

# every cross-reference must name something that exists (see _refs.resolve_reexported)
nitpicky = True

# myst-nb: run every tutorial on every build; a failing cell fails the build
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_timeout = 600
nb_merge_streams = True
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3


#: numpydoc's own section names; any other underlined heading in a module docstring is
#: shown as a rubric (a heading that makes no link target, so two modules may share one).
NUMPYDOC_SECTIONS = {
    "Parameters", "Returns", "Yields", "Receives", "Raises", "Warns", "Other Parameters",
    "Attributes", "Methods", "See Also", "Notes", "Warnings", "References", "Examples",
}  # fmt: skip


def _tidy_docstring(app, what, name, obj, options, lines) -> None:  # noqa: ANN001
    """Make plain docstrings safe for reST: ``|a - b|`` is an absolute value, not a substitution."""
    for i, line in enumerate(lines):
        lines[i] = re.sub(r"(?<![\\`|])\|(?=[^\s|])([^|`\n]*?[^\s|])\|(?![|_])", r"\\|\1\\|", line)
    if what != "module":
        return
    # a definition list's next term must follow a blank line, or docutils warns
    i = 1
    while i < len(lines):
        if lines[i + 1 : i + 2] and set(lines[i + 1].strip()) == {"-"}:
            break  # numpydoc sections from here on
        here, before = lines[i], lines[i - 1]
        if here.strip() and not here[0].isspace() and before.strip() and before[0].isspace():
            lines.insert(i, "")
        i += 1
    for i in range(len(lines) - 1):
        title, rule = lines[i].strip(), lines[i + 1].strip()
        if title and rule and set(rule) == {"-"} and len(rule) == len(title):
            if title not in NUMPYDOC_SECTIONS:
                lines[i], lines[i + 1] = f".. rubric:: {title}", ""


def setup(app) -> None:  # noqa: ANN001
    """Hook the docstring tidy-up in before numpydoc reads the docstrings."""
    app.connect("autodoc-process-docstring", _tidy_docstring, priority=100)
    app.connect("missing-reference", resolve_reexported)


generate(DOCS / "_generated")

"""Sphinx configuration of the diffdrive documentation (``make docs``).

Before the build, the pages that are generated from the code are written into
``docs/_generated/``: the scenario reference (the same table as the README's) and the CLI
reference (each command's ``--help``). The tutorials are MyST notebooks executed by myst-nb on
every build; an error or a failed assertion in any cell fails the build.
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
exclude_patterns = ["_build", "jupyter_execute", "examples", "gallery", "README.md"]
html_theme = "furo"
html_title = f"diffdrive {release}"
html_static_path: list[str] = []

# numpydoc: the API pages list members through autodoc, not numpydoc's own tables
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_typehints = "none"
autodoc_member_order = "bysource"

# myst-nb: run every tutorial on every build; a failing cell fails the build
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_timeout = 600
nb_merge_streams = True
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3


def _generate() -> None:
    out = DOCS / "_generated"
    out.mkdir(exist_ok=True)
    from diffdrive.scenarios.reference import scenario_reference

    # the reference's headings start at ###; on its own page they start at ##
    ref = re.sub(r"^#(#+) ", r"\1 ", scenario_reference(), flags=re.MULTILINE)
    _write(out / "scenarios.md", SCENARIOS_INTRO + ref)

    from diffdrive.cli import _build_parser

    os.environ["COLUMNS"] = "92"
    parser = _build_parser()
    parser.prog = "diffdrive"
    lines = [CLI_INTRO, "```text", parser.format_help().rstrip(), "```", ""]
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    for name, p in sub.choices.items():
        p.prog = f"diffdrive {name}"
        lines += [f"## `diffdrive {name}`", "", "```text", p.format_help().rstrip(), "```", ""]
    _write(out / "cli.md", "\n".join(lines))


SCENARIOS_INTRO = """# Scenario reference

A scenario is a YAML file (or a packaged name such as `thesis/fig4.16`, listed by
`diffdrive scenarios`): the robot, the controller, the world, the sensors and the simulation
settings. Unknown keys are errors that suggest the key you meant; every value is checked
before anything runs. Any key can be set from the command line with
`--set key.path=value`. This page is generated from the code's own documentation when the
site is built, as the README's table is.

"""

CLI_INTRO = """# Command-line reference

`diffdrive COMMAND [options]`. Exit status: 0 success, 2 bad input (one message naming the
file, the key, the value and what is allowed; never a traceback), 1 anything else, such as a
figure of `reproduce` that failed while the others were written. The text below is each
command's own `--help`, generated when the site is built.
"""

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


def _write(path: Path, text: str) -> None:
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


_generate()

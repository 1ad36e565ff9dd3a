"""The site's reference pages say what the code does: the scenario keys and the CLI's exits.

The scenario reference and each command's ``--help`` are generated into ``docs/_generated/``
before every build (``docs/_pages.py``) and included by ``docs/scenarios.md`` and
``docs/cli.md``; these tests generate them into a temporary folder and check them against the
code's own declarations (the registry, the parameter classes, the argument parser).
"""

from __future__ import annotations

import dataclasses
import importlib.util
import re
import sys
from pathlib import Path

import pytest

from diffdrive.cli import _build_parser
from diffdrive.registry import registered
from diffdrive.scenarios.reference import attribute_docs, scenario_reference
from diffdrive.sensors import SENSOR_TYPES
from diffdrive.sim import SimConfig

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"


def _pages_module():
    spec = importlib.util.spec_from_file_location("diffdrive_docs_pages", DOCS / "_pages.py")
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def generated(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("generated")
    _pages_module().generate(out)
    return out


def _subparsers() -> dict:
    parser = _build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return dict(sub.choices)


def _subcommands() -> list[str]:
    return list(_subparsers())


def test_the_pages_include_what_is_generated():
    # a missing include file is an error of the build (warnings are errors); a dropped
    # include directive is not, so it is checked here
    assert (
        "```{include} _generated/scenario-reference.md\n```" in (DOCS / "scenarios.md").read_text()
    )
    assert "```{include} _generated/cli-help.md\n```" in (DOCS / "cli.md").read_text()
    index = (DOCS / "index.md").read_text()
    assert re.search(r"^scenarios$", index, re.M)
    assert re.search(r"^cli$", index, re.M)


def test_the_scenario_page_is_the_reference_one_heading_level_up(generated):
    page = (generated / "scenario-reference.md").read_text().splitlines()
    ref = scenario_reference().splitlines()
    assert len(page) == len(ref)
    for ours, theirs in zip(page, ref, strict=True):
        if theirs.startswith("#"):
            level = len(theirs) - len(theirs.lstrip("#"))
            assert ours == theirs[1:], (ours, theirs)
            assert level >= 3  # so the page's own title (#) stays the only top heading
        else:
            assert ours == theirs


def test_the_scenario_page_documents_every_law_and_simulation_key(generated):
    page = (generated / "scenario-reference.md").read_text()

    def types(section: str) -> set[str]:
        body = page.split(f"\n## `{section}`", 1)[1].split("\n## ", 1)[0]
        return set(re.findall(r"^### `type: ([\w.]+)`", body, re.M))

    assert types("controller") == set(registered())
    assert types("sensors") == set(SENSOR_TYPES)
    for field in dataclasses.fields(SimConfig):
        assert f"| `{field.name}` |" in page, field.name
    for section in ("robot", "robot.motor", "simulation", "simulation.faults", "controller"):
        assert f"\n## `{section}`\n" in page, section


def test_reference_documents_every_field():
    docs = attribute_docs(SimConfig)
    assert set(docs) == {f for f in SimConfig.__dataclass_fields__}
    assert "Plant step" in docs["dt"]
    ref = scenario_reference()
    assert "| `k_theta` |" in ref
    assert "### `simulation.faults`" in ref


def test_the_cli_page_has_every_command_and_its_help(generated):
    page = (DOCS / "cli.md").read_text()
    table = page.split("## Commands", 1)[1].split("\n## ", 1)[0]
    listed = set(re.findall(r"^\| `diffdrive ([a-z]+)", table, re.M))
    assert listed == set(_subcommands())
    helps = (generated / "cli-help.md").read_text()
    for name in _subcommands():
        assert f"### `diffdrive {name}`\n\n```text\nusage: diffdrive {name} " in helps, name


EXIT_CODES = {
    0: "done",
    1: "anything else",
    2: "bad input",
    3: "a run timed out",
    4: "a run collided",
    5: "a run ended invalid",
    130: "interrupted",
}


def _exit_table(text: str) -> dict[int, str]:
    block = text.split("| code | meaning |\n| --- | --- |\n", 1)[1].split("\n\n", 1)[0]
    rows = [re.match(r"^\| (\d+) \| (.+) \|$", line) for line in block.splitlines()]
    assert all(rows), block
    return {int(m.group(1)): m.group(2) for m in rows if m}


def test_the_cli_page_and_readme_give_the_exit_codes_of_run_help():
    page = _exit_table((DOCS / "cli.md").read_text())
    assert set(page) == set(EXIT_CODES)
    for code, words in EXIT_CODES.items():
        assert page[code].startswith(words), (code, page[code])
    assert _exit_table((ROOT / "README.md").read_text()) == page
    # the same codes as `diffdrive run --help` lists under "exit status:"
    epilog = _subparsers()["run"].format_help().split("exit status:\n", 1)[1]
    assert {int(c) for c in re.findall(r"(?:^|\s)(\d+)\s+[a-z]", epilog)} == set(EXIT_CODES)

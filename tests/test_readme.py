"""The README is the first page a newcomer reads: the two commands, a first run and script,
and links to the site for the rest (the reference pages are checked in tests/docs/)."""

import re
from pathlib import Path

from diffdrive.scenarios.reference import MARKERS

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"


def test_readme_opens_with_the_two_commands():
    text = README.read_text()
    first_block = text.split("```")[1]
    assert "make demo" in first_block
    assert "make test" in first_block


def test_readme_links_to_the_site_pages_and_every_link_resolves():
    text = README.read_text()
    links = re.findall(r"\]\(([^)\s]+)\)", text)
    local = [link for link in links if not re.match(r"[a-z]+:", link)]
    for link in local:
        assert (ROOT / link.split("#", 1)[0]).is_file(), link
    for page in ("getting-started", "tutorials/index", "scenarios", "cli", "firmware", "errata",
                 "benchmarks", "api/index"):  # fmt: skip
        assert f"docs/{page}.md" in local, page


def test_readme_is_short_and_leaves_the_references_to_the_site():
    text = README.read_text()
    assert len(text) < 8000, len(text)
    assert MARKERS[0] not in text  # the scenario reference lives on docs/scenarios.md
    assert "#### `type:" not in text

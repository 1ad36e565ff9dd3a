"""Shell completion (diffdrive[completion]): the shell's request answered by argcomplete."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import argcomplete  # in the test extra: a missing install fails here, it is not skipped

SUBCOMMANDS = {
    "run",
    "scenarios",
    "analyze",
    "reproduce",
    "compare",
    "hil",
    "connect",
    "animate",
    "sweep",
    "calibrate",
    "check",
    "compile",
}


def _complete(line: str, tmp_path: Path) -> list[str]:
    """Ask ``python -m diffdrive`` for completions the way bash's hook does."""
    out = tmp_path / "completions"
    env = {
        **os.environ,
        "_ARGCOMPLETE": "1",
        "_ARGCOMPLETE_SHELL": "bash",
        "_ARGCOMPLETE_IFS": "\n",
        "_ARGCOMPLETE_STDOUT_FILENAME": str(out),
        "COMP_LINE": line,
        "COMP_POINT": str(len(line)),
        "COMP_TYPE": "9",  # TAB
    }
    subprocess.run(
        [sys.executable, "-m", "diffdrive"],
        env=env,
        check=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
        capture_output=True,
    )
    return [w.strip() for w in out.read_text().split("\n") if w.strip()]


def test_completer_lists_the_subcommands(tmp_path: Path) -> None:
    words = set(_complete("diffdrive ", tmp_path))
    assert {w for w in words if not w.startswith("-")} == SUBCOMMANDS
    assert "--version" in words


def test_completer_completes_a_prefix_and_options(tmp_path: Path) -> None:
    assert _complete("diffdrive ana", tmp_path) == ["analyze"]
    assert "--json" in _complete("diffdrive analyze --", tmp_path)


def test_register_script_names_the_command() -> None:
    # what docs/cli.md tells bash and zsh users to eval
    script = argcomplete.shellcode(["diffdrive"], shell="zsh")
    assert "diffdrive" in script

"""The firmware folder is an Arduino library the IDE accepts (layout and library.properties).

The compile itself (arduino-builder, Uno and Nano, no warning from our files, the #error on
an unsupported board) runs in ``make -C firmware arduino``, part of ``make test``.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FIRMWARE = ROOT / "firmware"

# The Arduino library specification (1.5 format): the fields of library.properties and the
# categories it allows.
REQUIRED = (
    "name",
    "version",
    "author",
    "maintainer",
    "sentence",
    "paragraph",
    "category",
    "url",
    "architectures",
)
CATEGORIES = {
    "Display",
    "Communication",
    "Signal Input/Output",
    "Sensors",
    "Device Control",
    "Timing",
    "Data Storage",
    "Data Processing",
    "Other",
}


def _properties() -> dict[str, str]:
    out = {}
    for line in (FIRMWARE / "library.properties").read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            key, _, value = line.partition("=")
            out[key.strip()] = value.strip()
    return out


def test_library_properties_fields():
    props = _properties()
    assert set(REQUIRED) <= set(props)
    assert all(props[k] for k in REQUIRED)
    assert props["name"] == "diffdrive"
    assert props["category"] in CATEGORIES
    assert props["architectures"] == "avr"
    # semantic version, the Python package's own
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert props["version"] == pyproject["project"]["version"]
    assert re.fullmatch(r"\d+\.\d+\.\d+", props["version"])
    # every header it names for "Include Library" is at the root of src/
    for header in props["includes"].split(","):
        assert (FIRMWARE / "src" / header.strip()).is_file()


def test_sketches_include_only_what_src_provides():
    # the IDE puts only src/ on the path: every <...> include of a sketch that is not the
    # toolchain's must name a file directly under src/
    for ino in FIRMWARE.glob("examples/*/*.ino"):
        assert ino.stem == ino.parent.name  # the IDE wants examples/X/X.ino
        for name in re.findall(r"#include\s*<([^>]+)>", ino.read_text(encoding="utf-8")):
            assert (FIRMWARE / "src" / name).is_file(), f"{ino.name}: <{name}> not in src/"


def test_dist_zip_has_the_library_at_its_root(tmp_path):
    if shutil.which("make") is None:
        pytest.fail("make is required", pytrace=False)
    build = tmp_path / "build"
    proc = subprocess.run(
        ["make", "-C", str(FIRMWARE), "dist", f"BUILD={build}"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (zpath,) = build.glob("diffdrive-*.zip")
    names = zipfile.ZipFile(zpath).namelist()
    assert {n.split("/")[0] for n in names} == {"diffdrive"}
    assert "diffdrive/library.properties" in names
    assert "diffdrive/src/diffdrive.h" in names
    assert "diffdrive/src/port/ddc_port_avr.c" in names
    for ex in ("go_to_point", "go_to_pose", "avoid_obstacles"):
        assert f"diffdrive/examples/{ex}/{ex}.ino" in names
    # nothing of the build or the host tests
    assert not [n for n in names if "/build/" in n or "/tests/" in n or n.endswith(".o")]

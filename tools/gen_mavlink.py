"""Generate the firmware's MAVLink C headers from its dialect with pymavlink's mavgen.

``firmware/mavlink/diffdrive.xml`` includes ``minimal.xml``, which is taken from the
installed pymavlink (``pymavlink/dialects/v20``); mavgen (C, MAVLink 2) writes the headers,
which go to ``firmware/src/mavlink/`` so that the Arduino IDE needs nothing else. The one
line mavgen dates (``MAVLINK_BUILD_DATE``) is replaced by the pymavlink version, so the same
pymavlink writes the same files.

Usage::

    python tools/gen_mavlink.py            # write firmware/src/mavlink/
    python tools/gen_mavlink.py --check    # exit 1 if the committed headers differ

Exits 2 if pymavlink is missing.
"""

from __future__ import annotations

import argparse
import filecmp
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DIALECT = ROOT / "firmware" / "mavlink" / "diffdrive.xml"
TARGET = ROOT / "firmware" / "src" / "mavlink"


def generate(out: Path) -> str:
    """Write the headers into ``out`` (created); return the pymavlink version used."""
    import importlib.metadata

    import pymavlink

    version = importlib.metadata.version("pymavlink")
    minimal = Path(pymavlink.__file__).parent / "dialects" / "v20" / "minimal.xml"
    with tempfile.TemporaryDirectory() as tmp:
        xml_dir = Path(tmp)
        shutil.copy(DIALECT, xml_dir / DIALECT.name)
        shutil.copy(minimal, xml_dir / "minimal.xml")
        subprocess.run(
            [
                sys.executable,
                "-m",
                "pymavlink.tools.mavgen",
                "--lang",
                "C",
                "--wire-protocol",
                "2.0",
                "-o",
                str(out),
                str(xml_dir / DIALECT.name),
            ],
            check=True,
            capture_output=True,
        )
    for path in out.rglob("version.h"):
        text = path.read_text()
        text = re.sub(
            r'#define MAVLINK_BUILD_DATE "[^"]*"',
            f'#define MAVLINK_BUILD_DATE "pymavlink {version}"',
            text,
        )
        path.write_text(text)
    return version


def differences(a: Path, b: Path) -> list[str]:
    """Relative paths that differ between two trees (missing on either side included)."""
    fa = {p.relative_to(a) for p in a.rglob("*") if p.is_file()}
    fb = {p.relative_to(b) for p in b.rglob("*") if p.is_file()}
    out = sorted(str(p) for p in fa ^ fb)
    out += sorted(str(p) for p in fa & fb if not filecmp.cmp(a / p, b / p, shallow=False))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare, do not write")
    args = parser.parse_args(argv)
    try:
        import pymavlink  # noqa: F401
    except ImportError:
        print("pymavlink is not installed: pip install pymavlink", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "mavlink"
        version = generate(out)
        if args.check:
            diff = differences(out, TARGET)
            if diff:
                print(
                    f"firmware/src/mavlink differs from mavgen's output (pymavlink {version}): "
                    f"{', '.join(diff)}; run python tools/gen_mavlink.py",
                    file=sys.stderr,
                )
                return 1
            print(f"firmware/src/mavlink matches mavgen (pymavlink {version})")
            return 0
        if TARGET.exists():
            shutil.rmtree(TARGET)
        shutil.copytree(out, TARGET)
    print(f"wrote {TARGET} (pymavlink {version})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

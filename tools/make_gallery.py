"""Regenerate the README's gallery (docs/gallery/) from the report and an animation.

Usage: ``python tools/make_gallery.py [REPORT_DIR]`` (default ``out/``, as ``make demo``
writes it; missing figures are reproduced first). Images are scaled down to stay small.
"""

from __future__ import annotations

import sys
from pathlib import Path

from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
GALLERY = ROOT / "docs" / "gallery"
FIGURES = ("fig4.16", "fig4.20", "fig5.9")
WIDTH = 480


def main(argv: list[str]) -> int:
    from diffdrive.plotting.animate import animate
    from diffdrive.report.build import reproduce

    report = Path(argv[0]) if argv else ROOT / "out"
    missing = [f for f in FIGURES if not (report / f"{f}.png").exists()]
    if missing:
        reproduce(report, only=missing)
    GALLERY.mkdir(parents=True, exist_ok=True)
    for fig in FIGURES:
        with Image.open(report / f"{fig}.png") as im:
            h = round(im.height * WIDTH / im.width)
            small = im.convert("RGB").resize((WIDTH, h), Image.Resampling.LANCZOS)
            small.quantize(colors=64).save(GALLERY / f"{fig}.png", optimize=True)
    animate("thesis/fig5.9", GALLERY / "fig5.9.gif", fps=12, max_frames=90, size=3.0, dpi=80)
    for path in sorted(GALLERY.iterdir()):
        print(f"{path.relative_to(ROOT)}: {path.stat().st_size / 1024:.0f} KiB")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

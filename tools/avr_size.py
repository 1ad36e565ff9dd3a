"""Flash and SRAM use of the AVR example builds, against the firmware budget.

Flash is ``.text + .data`` (the initialised data is stored in flash and copied to RAM at
start-up); static SRAM is ``.data + .bss``, read from ``avr-size`` on each ELF. The stack
comes on top of the static SRAM: ``--sram-max`` is the RAM budget less a stack reserve (the
firmware's Makefile: 1.75 KB less 384 B; the HIL measures the real peak).

Usage::

    python tools/avr_size.py [--flash-max B] [--sram-max B] [--json FILE] ELF...

Exits 1 if any example is over budget, 2 if avr-size cannot be run.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

FLASH_TOTAL = 32768
SRAM_TOTAL = 2048


def section_sizes(elf: Path, avr_size: str = "avr-size") -> dict[str, int]:
    """Return ``{"text", "data", "bss"}`` bytes of one ELF (Berkeley format of avr-size)."""
    out = subprocess.run(
        [avr_size, "--format=berkeley", str(elf)], check=True, capture_output=True, text=True
    ).stdout
    lines = [ln.split() for ln in out.strip().splitlines()]
    header, row = lines[0], lines[1]
    if header[:3] != ["text", "data", "bss"]:
        raise ValueError(f"unexpected avr-size output for {elf}: {out!r}")
    return {"text": int(row[0]), "data": int(row[1]), "bss": int(row[2])}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("elfs", nargs="+", type=Path)
    parser.add_argument("--flash-max", type=int, default=FLASH_TOTAL // 2)
    parser.add_argument("--sram-max", type=int, default=SRAM_TOTAL // 2)
    parser.add_argument("--json", type=Path, help="also write the table as JSON")
    args = parser.parse_args(argv)

    avr_size = shutil.which("avr-size")
    if avr_size is None:
        print(
            "avr-size not found: install binutils-avr (firmware/install-deps.sh)", file=sys.stderr
        )
        return 2

    rows = []
    over = False
    print(
        f"{'example':<20} {'flash [B]':>10} {'of 32 KB':>9} {'SRAM [B]':>9} {'of 2 KB':>8}  budget"
    )
    for elf in args.elfs:
        s = section_sizes(elf, avr_size)
        flash = s["text"] + s["data"]
        sram = s["data"] + s["bss"]
        ok = flash <= args.flash_max and sram <= args.sram_max
        over |= not ok
        rows.append({"example": elf.stem, "flash": flash, "sram": sram, "ok": ok})
        print(
            f"{elf.stem:<20} {flash:>10} {100 * flash / FLASH_TOTAL:>8.1f}% {sram:>9}"
            f" {100 * sram / SRAM_TOTAL:>7.1f}%  {'ok' if ok else 'OVER'}"
        )
    print(f"budget: flash <= {args.flash_max} B, static SRAM <= {args.sram_max} B per example")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    if over:
        print("FAILED: an example is over the budget", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

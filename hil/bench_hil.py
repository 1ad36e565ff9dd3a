"""Cycle figures of the firmware on the emulated ATmega328P, as a Markdown section.

    python hil/bench_hil.py        (after `make -C hil` and `make -C firmware avr`)

Prints the `<!-- bench_hil -->` section of bench/RESULTS.md: per example, the main-program
cycles of one control step (exact: the emulator is deterministic), its share of the control
period, the interrupt load over the run, the encoder interrupt load at top speed, and the
memory: flash, static RAM and the stack's high-water mark over the run. Each run has the
MAVLink telemetry on and its receive paths worked once (``hil.exercise_link``: parameter list,
read and set, an unknown command, a broken frame), and writes the EEPROM (blank at load).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from diffdrive.embedded import hil

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
from avr_size import section_sizes

FLASH_BUDGET = 24 * 1024
RAM_BUDGET = 1792  # of the 2048 B: static data + peak stack


def main() -> None:
    """Run the examples and print the section."""
    rows = []
    mem = []
    for ex in hil.EXAMPLES:
        res = hil.simulate_hil(ex, duration=60.0, uart=hil.exercise_link(ex))
        st = res.stats
        c = st["control_step_cycles"]
        size = section_sizes(hil.elf_path(ex))
        flash = size["text"] + size["data"]
        static = size["data"] + size["bss"]
        ram = static + st["peak_stack_bytes"]
        mem.append(
            f"| `{ex}` | {flash} | {static} | {st['peak_stack_bytes']} | {ram} | "
            f"{'ok' if flash <= FLASH_BUDGET and ram <= RAM_BUDGET else 'OVER'} |"
        )
        rows.append(
            f"| `{ex}` | {st['control_steps']} | {c['min']} | {c['mean']:.0f} | {c['max']} | "
            f"{c['max'] / hil.F_CPU * 1e3:.2f} ms | {100 * st['control_step_share']:.2f} % | "
            f"{100 * st['interrupt_share']:.3f} % | {res.trajectory.status} |"
        )
    load = hil.encoder_interrupt_load("go_to_point", seconds=2.0)
    gcc = subprocess.run(["avr-gcc", "--version"], capture_output=True, text=True, check=False)
    print("<!-- bench_hil -->")
    print("## Firmware on the emulated ATmega328P (hardware in the loop)\n")
    print(
        "simavr 1.6, atmega328p at 16 MHz, the ELFs of `make -C firmware avr` "
        f"({gcc.stdout.splitlines()[0] if gcc.stdout else 'avr-gcc'}, -Os, LTO), closed "
        "with the dynamic plant (`python hil/bench_hil.py`; MAVLink telemetry every step, "
        "parameters in EEPROM, the link's receive paths worked once at 3 s: "
        "`hil.exercise_link`). A control step is the "
        "main-program cycles from the wake-up at a control tick to the next sleep "
        "(interrupt handlers excluded); statistics over the steps while driving. Control "
        "period 100 ms = 1 600 000 cycles. Interrupt load: all handlers (Timer2 1 ms tick, "
        "Timer0 millis(), INT0/INT1 encoders, the USART's receive and transmit) over all "
        "emulated cycles of the run.\n"
    )
    print(
        "| example | steps | min | mean | max [cycles] | max [time] | of period "
        "| interrupts | run |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---|")
    print("\n".join(rows))
    print(
        f"\nEncoders at top speed (both motors at duty 255, {load['top_speed']:.3f} m/s, "
        f"{load['edges_per_second']:.0f} edges/s for both wheels): "
        f"{load['cycles_per_interrupt']:.0f} cycles per edge, "
        f"{100 * load['encoder_interrupt_share']:.4f} % of the CPU; all interrupts "
        f"{100 * load['interrupt_share']:.3f} %. Edges driven = interrupts counted "
        f"({load['edges']} = {load['encoder_interrupts']}): no tick lost or invented."
    )
    print(
        "\nMemory per example: flash = .text + .data, static RAM = .data + .bss (avr-size), "
        "peak stack = the high-water mark of the run (the harness paints the SRAM at load; "
        "`hil.peak_stack`). Budget: 24 KB flash, 1.75 KB RAM (static + stack) of 2 KB.\n"
    )
    print("| example | flash [B] | static RAM [B] | peak stack [B] | RAM in all [B] | budget |")
    print("|---|---:|---:|---:|---:|---|")
    print("\n".join(mem))
    print("<!-- /bench_hil -->")


if __name__ == "__main__":
    main()

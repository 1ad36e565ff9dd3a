"""Hardware in the loop: the firmware's compiled AVR program against the simulated robot.

An example sketch of ``firmware/examples/`` is built for the ATmega328P (``make -C firmware
avr``) and its ELF runs on simavr's emulated atmega328p at 16 MHz, loaded through the harness
``hil/build/libhil.so`` (``make -C hil``). Every emulated millisecond this module

1. reads each motor's signed PWM duty from the emulated timer and port registers,
2. advances the project's own dynamic plant (:class:`~diffdrive.sim.stepper.PlantStepper`,
   the simulator's motor, wheel and kinematics model) by one millisecond at that duty,
3. hands the encoder counts of that millisecond to the harness, which puts them on PD2
   (INT0, right) and PD3 (INT1, left) as pulses spread across the millisecond, and sets the
   Sharp sensor's voltage on ADC3 from the world (``raycast``) and the sensor model,
4. runs the emulated CPU to the end of the millisecond.

The firmware's own odometry is read from its SRAM (the sketch's ``pose``) after each control
step, as it holds it; nothing is added to the firmware for that. The harness counts every
emulated cycle (asleep, main program, each interrupt vector), so the cost of a control step
is exact and repeatable: the main-program cycles of the awake burst that follows a control
tick (interrupt handlers excluded).

The sketch's constants (goal, gains, limits, stop radius, tick, robot geometry) are read from
its source, so the software-in-the-loop reference (:func:`sil_reference`) uses the same
numbers the ELF was built with.

Frames: the firmware's odometry starts at ``(0, 0, 0)``, i.e. in the frame of the scenario's
start pose; its goal is in that frame too. Trajectories are written in the world frame.
"""

from __future__ import annotations

import ctypes
import functools
import math
import os
import re
import struct
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..angles import wrap_to_pi
from ..controllers.posture import POSTURE_MODES
from ..law import command
from ..params import ParameterError
from ..robot import Robot
from ..scenarios import load_scenario
from ..sim.scenario import Scenario
from ..sim.trajectory import Trajectory, atomic_write_text

__all__ = [
    "EXAMPLES",
    "FAULT_BITS",
    "F_CPU",
    "HILError",
    "HILFault",
    "HILPlant",
    "HILResult",
    "SketchConstants",
    "default_scenario",
    "elf_path",
    "elf_symbols",
    "encoder_interrupt_load",
    "exercise_link",
    "fault_names",
    "library_path",
    "path_deviation",
    "peak_stack",
    "read_sketch",
    "run_hil",
    "sil_reference",
    "simulate_hil",
    "static_ram_end",
]

#: The sketches that run in the loop.
EXAMPLES = ("go_to_point", "go_to_pose", "avoid_obstacles")
#: Clock of the emulated ATmega328P [Hz].
F_CPU = 16_000_000
#: The emulated board's step [s]: the harness runs the CPU a millisecond a call.
_DT = 0.001
#: Supply and ADC reference [mV].
VCC_MV = 5000
#: An awake burst with at least this many main-program cycles is a control step.
BURST_MIN = 200
CYCLES_PER_MS = F_CPU // 1000
LIB_ENV = "DIFFDRIVE_LIBHIL"
SOURCE_ENV = "DIFFDRIVE_SOURCE"
ELF_ENV = "DIFFDRIVE_HIL_ELF_DIR"
_BUILD_HINT = "build it with `make -C hil` (simavr: `hil/install-deps.sh`)"
_ELF_HINT = "build the examples with `make -C firmware avr`"
_ABI_VERSION = 2
_N_VECTORS = 32
# ATmega328P interrupt vectors
VEC_INT0, VEC_INT1, VEC_TIMER2_COMPA, VEC_TIMER0_OVF = 1, 2, 7, 16
#: The posture law's mode code when it has come to rest at the goal.
_POSTURE_STOPPED = POSTURE_MODES.index("stopped")

#: The law each sketch runs, as the simulator declares it: its modes name the recorded ones.
_TWIN_LAW = {
    "go_to_point": "cartesian",
    "go_to_pose": "posture",
    "avoid_obstacles": "boundary_following",
}
# where each sketch keeps its mode: (symbol, its C type); the byte offset of ``mode`` in it
# comes from the headers (binding.mode_offset)
_MODE_SYMBOL = {
    "go_to_pose": ("posture", "ddc_posture_t"),
    "avoid_obstacles": ("boundary", "ddc_boundary_t"),
}


#: The supervisor's fault bits (``DDC_FAULT_*`` in ``firmware/src/ddc_supervisor.h``).
FAULT_BITS = {
    0x01: "encoder-left",
    0x02: "encoder-right",
    0x04: "stall-left",
    0x08: "stall-right",
    0x10: "range-open",
    0x20: "range-high",
    0x40: "range-stuck",
    0x80: "watchdog",
    0x100: "blocked",
}


def fault_names(faults: int) -> list[str]:
    """The names of the fault bits set in ``faults``."""
    return [name for bit, name in FAULT_BITS.items() if faults & bit]


class HILError(RuntimeError):
    """The harness, an ELF or a sketch is missing or unusable; the message names the fix."""


def _twin_modes(example: str) -> tuple[str, ...]:
    """The mode names of the law the sketch runs, from its declaration."""
    from ..registry import get_controller

    return tuple(get_controller(_TWIN_LAW[example]).modes)


def _mode_symbol(example: str) -> tuple[str, int] | None:
    """The sketch's variable holding its mode and the mode's byte offset in it on the AVR."""
    entry = _MODE_SYMBOL.get(example)
    if entry is None:
        return None
    from .binding import avr_offset

    symbol, c_type = entry
    return symbol, avr_offset(c_type, "mode")


def _repo_root() -> Path:
    """The source tree the harness, the sketches and their builds live in.

    ``$DIFFDRIVE_SOURCE`` if set, else the checkout this module lives in (an editable
    install), else, for an installed package, its own copy of ``firmware/`` and ``hil/``
    built once into a cache folder (:func:`_installed_tree`).
    """
    env = os.environ.get(SOURCE_ENV)
    root = Path(env) if env else Path(__file__).resolve().parents[3]
    if (root / "firmware" / "examples").is_dir() and (root / "hil").is_dir():
        return root
    if env:
        raise HILError(
            f"hardware in the loop needs the diffdrive source tree (firmware/, hil/), not "
            f"found at ${SOURCE_ENV}={env}: set it to a checkout where `make -C firmware avr` "
            "and `make -C hil` have been run"
        )
    return _installed_tree()


#: The installed package's copy of the firmware and harness sources (setup.py puts it there).
NATIVE_DIR = Path(__file__).resolve().parents[1] / "_native"
_NATIVE_NEEDS = (
    "make, gcc, gcc-avr, avr-libc, the Arduino AVR core (arduino-core-avr) and simavr's "
    "library and headers (libsimavr-dev, libelf-dev)"
)


@functools.lru_cache(maxsize=1)
def _installed_tree() -> Path:
    """The packaged ``firmware/`` and ``hil/`` with the ELFs and the harness built.

    The build runs once per source version into ``$XDG_CACHE_HOME/diffdrive/native-HASH``
    (``~/.cache`` by default): a copy of :data:`NATIVE_DIR` where ``make -C firmware avr``
    and ``make -C hil build/libhil.so`` have been run, renamed into place when complete.
    """
    import hashlib
    import shutil
    import subprocess
    import tempfile

    src = NATIVE_DIR
    if not (src / "firmware" / "examples").is_dir() or not (src / "hil" / "hil.c").is_file():
        raise HILError(
            f"hardware in the loop needs the diffdrive source tree (firmware/, hil/): not in "
            f"the installed package ({src}) nor in a checkout; reinstall diffdrive from a "
            f"wheel or an sdist, or set ${SOURCE_ENV} to a checkout"
        )
    digest = hashlib.sha256()
    for path in sorted(p for p in src.rglob("*") if p.is_file()):
        digest.update(path.relative_to(src).as_posix().encode() + b"\0" + path.read_bytes())
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "diffdrive"
    target = base / f"native-{digest.hexdigest()[:16]}"
    if (target / ".built").is_file():
        return target
    base.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=".native-", dir=base))
    try:
        tree = work / "tree"
        shutil.copytree(src, tree)
        for args in (["-C", "firmware", "avr"], ["-C", "hil", "build/libhil.so"]):
            try:
                done = subprocess.run(
                    ["make", "--no-print-directory", *args],
                    cwd=tree,
                    capture_output=True,
                    text=True,
                    check=False,
                )
            except OSError as exc:
                raise HILError(
                    f"cannot run make ({exc}); hardware in the loop needs {_NATIVE_NEEDS}"
                ) from None
            if done.returncode != 0:
                last = (done.stderr or done.stdout).strip().splitlines()[-3:]
                raise HILError(
                    f"building the firmware for hardware in the loop failed (make {' '.join(args)}:"
                    f" {' / '.join(last)[:300]}); it needs {_NATIVE_NEEDS}"
                )
        (tree / ".built").write_text("ok\n")
        try:
            tree.rename(target)
        except OSError:  # another process finished first: use its build
            if not (target / ".built").is_file():
                raise
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return target


def library_path() -> Path:
    """Return the harness library: ``$DIFFDRIVE_LIBHIL`` or ``hil/build/libhil.so``."""
    env = os.environ.get(LIB_ENV)
    return Path(env) if env else _repo_root() / "hil" / "build" / "libhil.so"


def _check_example(example: str) -> str:
    if example not in EXAMPLES:
        from ..params import did_you_mean

        raise ParameterError(
            f"unknown example {example!r}{did_you_mean(example, list(EXAMPLES))}; "
            f"the examples are {', '.join(EXAMPLES)}"
        )
    return example


def elf_path(example: str) -> Path:
    """Return ``firmware/build/avr/EXAMPLE/EXAMPLE.elf`` (or under ``$DIFFDRIVE_HIL_ELF_DIR``)."""
    _check_example(example)
    env = os.environ.get(ELF_ENV)
    root = Path(env) if env else _repo_root() / "firmware" / "build" / "avr"
    return root / example / f"{example}.elf"


# ---- the harness library ---------------------------------------------------------------
class _Stats(ctypes.Structure):
    _fields_ = [
        ("cycle", ctypes.c_uint64),
        ("sleep_cycles", ctypes.c_uint64),
        ("main_cycles", ctypes.c_uint64),
        ("isr_cycles", ctypes.c_uint64 * _N_VECTORS),
        ("isr_entries", ctypes.c_uint64 * _N_VECTORS),
        ("edges_left", ctypes.c_uint64),
        ("edges_right", ctypes.c_uint64),
        ("bursts", ctypes.c_uint64),
        ("bursts_dropped", ctypes.c_uint64),
    ]


class _Burst(ctypes.Structure):
    _fields_ = [
        ("start", ctypes.c_uint64),
        ("end", ctypes.c_uint64),
        ("main_cycles", ctypes.c_uint64),
    ]


@functools.lru_cache(maxsize=4)
def _load(path: str) -> ctypes.CDLL:
    if not Path(path).is_file():
        raise HILError(f"HIL harness not found at {path}: {_BUILD_HINT}")
    try:
        lib = ctypes.CDLL(path)
    except OSError as exc:
        raise HILError(f"cannot load the HIL harness {path}: {exc}; {_BUILD_HINT}") from exc
    P, u16, u32 = ctypes.POINTER, ctypes.c_uint16, ctypes.c_uint32
    sigs: dict[str, tuple[Any, list[Any]]] = {
        "hil_abi_version": (ctypes.c_int, []),
        "hil_open": (ctypes.c_void_p, [ctypes.c_char_p, u32, u32, u32]),
        "hil_last_error": (ctypes.c_char_p, []),
        "hil_close": (None, [ctypes.c_void_p]),
        "hil_step": (ctypes.c_int, [ctypes.c_void_p, u32, u32, u32]),
        "hil_duty": (None, [ctypes.c_void_p, P(ctypes.c_int16)]),
        "hil_stats": (None, [ctypes.c_void_p, P(_Stats)]),
        "hil_take_bursts": (u32, [ctypes.c_void_p, P(_Burst), u32]),
        "hil_read_data": (ctypes.c_int, [ctypes.c_void_p, u16, P(ctypes.c_uint8), u16]),
        "hil_cpu_state": (ctypes.c_int, [ctypes.c_void_p]),
        "hil_uart_write": (u32, [ctypes.c_void_p, P(ctypes.c_uint8), u32]),
        "hil_uart_read": (u32, [ctypes.c_void_p, P(ctypes.c_uint8), u32]),
        "hil_uart_dropped": (ctypes.c_uint64, [ctypes.c_void_p]),
    }
    for name, (restype, argtypes) in sigs.items():
        try:
            fn = getattr(lib, name)
        except AttributeError:
            raise HILError(f"{path} is not the HIL harness (no {name}); {_BUILD_HINT}") from None
        fn.restype, fn.argtypes = restype, argtypes
    if lib.hil_abi_version() != _ABI_VERSION:
        raise HILError(f"{path} has another interface version; rebuild: `make -C hil clean all`")
    return lib


class Emulator:
    """One ELF on an emulated atmega328p, stepped a millisecond at a time.

    Parameters
    ----------
    elf : path-like
        The AVR program.
    burst_min : int
        Awake bursts with at least this many main-program cycles are recorded.
    library : path-like, optional
        The harness; default :func:`library_path`.
    vcc_mv : int
        AVcc and AREF [mV] (the ADC's reference).
    """

    def __init__(
        self,
        elf: str | os.PathLike[str],
        *,
        burst_min: int = BURST_MIN,
        library: str | os.PathLike[str] | None = None,
        vcc_mv: int = VCC_MV,
    ) -> None:
        self._h: int | None = None
        self._lib = _load(str(library if library is not None else library_path()))
        if not Path(elf).is_file():
            raise HILError(f"no AVR program at {elf}: {_ELF_HINT}")
        h = self._lib.hil_open(str(elf).encode(), F_CPU, int(vcc_mv), burst_min)
        if not h:
            raise HILError(f"simavr cannot load {elf}: {self._lib.hil_last_error().decode()}")
        self._h = h
        self._duty = (ctypes.c_int16 * 2)()
        self._bursts = (_Burst * 256)()
        self._uart = (ctypes.c_uint8 * 4096)()
        self.symbols = elf_symbols(elf)

    def close(self) -> None:
        """Free the emulated CPU."""
        if self._h is not None:
            self._lib.hil_close(self._h)
            self._h = None

    def __enter__(self) -> Emulator:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        if getattr(self, "_h", None) is not None:
            self.close()

    @property
    def handle(self) -> int:
        """The harness handle (raises once closed)."""
        if self._h is None:
            raise HILError("the emulator is closed")
        return self._h

    def step(self, counts_left: int, counts_right: int, adc3_mv: int = 0) -> None:
        """Emulate the next millisecond with these encoder counts and ADC3 voltage [mV]."""
        if self._lib.hil_step(self.handle, counts_left, counts_right, adc3_mv) != 0:
            raise HILError(f"emulation stopped: {self._lib.hil_last_error().decode()}")

    def duty(self) -> tuple[int, int]:
        """Signed PWM duty ``(left, right)`` the firmware drives now, -255..255."""
        self._lib.hil_duty(self.handle, self._duty)
        return int(self._duty[0]), int(self._duty[1])

    def stats(self) -> dict[str, Any]:
        """Cycle accounting since reset (see ``hil/hil.h``)."""
        s = _Stats()
        self._lib.hil_stats(self.handle, ctypes.byref(s))
        return {
            "cycle": s.cycle,
            "sleep_cycles": s.sleep_cycles,
            "main_cycles": s.main_cycles,
            "isr_cycles": list(s.isr_cycles),
            "isr_entries": list(s.isr_entries),
            "edges_left": s.edges_left,
            "edges_right": s.edges_right,
            "bursts": s.bursts,
            "bursts_dropped": s.bursts_dropped,
        }

    def take_bursts(self) -> list[tuple[int, int, int]]:
        """Awake bursts recorded since the last call: ``(start, end, main_cycles)``."""
        out: list[tuple[int, int, int]] = []
        while True:
            n = self._lib.hil_take_bursts(self.handle, self._bursts, len(self._bursts))
            out.extend((b.start, b.end, b.main_cycles) for b in self._bursts[:n])
            if n < len(self._bursts):
                return out

    def uart_write(self, data: bytes) -> int:
        """Queue bytes for the firmware's serial receiver; returns how many were taken."""
        if not data:
            return 0
        buf = (ctypes.c_uint8 * len(data)).from_buffer_copy(data)
        return int(self._lib.hil_uart_write(self.handle, buf, len(data)))

    def uart_read(self) -> bytes:
        """The bytes the firmware transmitted since the last call."""
        out = bytearray()
        while True:
            n = self._lib.hil_uart_read(self.handle, self._uart, len(self._uart))
            out += bytes(self._uart[:n])
            if n < len(self._uart):
                return bytes(out)

    def read(self, symbol: str, size: int | None = None, offset: int = 0) -> bytes:
        """Bytes of a static variable of the program (``size`` defaults to its own)."""
        try:
            addr, full = self.symbols[symbol]
        except KeyError:
            raise HILError(f"the program has no variable {symbol!r}") from None
        n = full - offset if size is None else size
        buf = (ctypes.c_uint8 * n)()
        if self._lib.hil_read_data(self.handle, addr + offset, buf, n) != 0:
            raise HILError(f"{symbol} lies outside the data space")
        return bytes(buf)

    def read_floats(self, symbol: str, count: int, offset: int = 0) -> tuple[float, ...]:
        """``count`` little-endian floats of a static variable."""
        return struct.unpack(f"<{count}f", self.read(symbol, 4 * count, offset))


#: The byte the harness paints the SRAM with at load (``HIL_PAINT`` in ``hil/hil.h``).
PAINT = 0xA5
_RAM_END = 0x900  # RAMEND + 1 of the ATmega328P


def static_ram_end(path: str | os.PathLike[str]) -> int:
    """The first SRAM address (data space) above ``.data`` and ``.bss`` of an AVR ELF."""
    data = Path(path).read_bytes()
    if data[:4] != b"\x7fELF":
        raise HILError(f"{path} is not an ELF")
    (shoff,) = struct.unpack_from("<I", data, 32)
    shentsize, shnum = struct.unpack_from("<HH", data, 46)
    end = 0x100
    for i in range(shnum):
        _name, _type, flags, addr, _off, size = struct.unpack_from(
            "<6I", data, shoff + i * shentsize
        )
        if flags & 0x2 and 0x800100 <= addr < 0x810000:  # SHF_ALLOC, in SRAM
            end = max(end, addr - 0x800000 + size)
    return end


def peak_stack(emu: Emulator, elf: str | os.PathLike[str]) -> int:
    """Return the deepest stack the program has used so far [bytes].

    The harness paints the SRAM at load; this counts from the end of the static data up to
    the first byte that no longer holds the paint. A high-water mark: it can only miss bytes
    that were pushed holding the paint value.
    """
    start = static_ram_end(elf)
    n = _RAM_END - start
    buf = (ctypes.c_uint8 * n)()
    if emu._lib.hil_read_data(emu.handle, start, buf, n) != 0:
        raise HILError("the SRAM cannot be read")
    for i, b in enumerate(buf):
        if b != PAINT:
            return n - i
    return 0


def elf_symbols(path: str | os.PathLike[str]) -> dict[str, tuple[int, int]]:
    """Data objects of an AVR ELF: ``name -> (data-space address, size [bytes])``.

    Static C++ names (``_ZL4pose``, ``_ZL4pose.lto_priv.3``) are given as declared (``pose``).
    """
    data = Path(path).read_bytes()
    if data[:4] != b"\x7fELF" or data[4] != 1 or data[5] != 1:
        raise HILError(f"{path} is not a 32-bit little-endian ELF")
    (shoff,) = struct.unpack_from("<I", data, 32)
    shentsize, shnum = struct.unpack_from("<HH", data, 46)
    sections = [struct.unpack_from("<10I", data, shoff + i * shentsize) for i in range(shnum)]
    out: dict[str, tuple[int, int]] = {}
    for sec in sections:
        if sec[1] != 2:  # SHT_SYMTAB
            continue
        strtab = sections[sec[6]]
        str_off = strtab[4]
        for k in range(sec[5] // 16):
            name_off, value, size, info, _other, _shndx = struct.unpack_from(
                "<IIIBBH", data, sec[4] + 16 * k
            )
            if info & 0xF != 1 or not 0x800000 <= value < 0x810000:  # STT_OBJECT in SRAM
                continue
            end = data.index(b"\0", str_off + name_off)
            name = data[str_off + name_off : end].decode()
            name = re.sub(r"\.lto_priv\.\d+$", "", name)  # renamed by link-time optimisation
            m = re.fullmatch(r"_ZL(\d+)(\w+)", name)
            if m and len(m.group(2)) == int(m.group(1)):
                name = m.group(2)
            out[name] = (value - 0x800000, size)
    return out


# ---- the sketch's constants --------------------------------------------------------------
@dataclass(frozen=True)
class SketchConstants:
    """The constants at the top of an example sketch, in SI units.

    Attributes
    ----------
    values : dict
        Every ``static const`` number of the sketch by name (``GOAL_X``, ``K_S``, ...).
    goal : tuple of float
        ``(x, y)`` or ``(x, y, theta)`` in the firmware's (start) frame.
    stop_radius : float
        The sketch's ``STOP_RADIUS`` [m].
    tick : float
        The control period [s] (``TICK_MS`` clamped as ``ddc_port_init`` does, 10..100 ms).
    """

    values: dict[str, float]
    goal: tuple[float, ...]
    stop_radius: float
    tick: float


def read_sketch(example: str) -> SketchConstants:
    """Parse ``firmware/examples/EXAMPLE/EXAMPLE.ino`` for its constants."""
    _check_example(example)
    path = _repo_root() / "firmware" / "examples" / example / f"{example}.ino"
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise HILError(f"cannot read the sketch {path}: {exc}") from None
    pattern = (
        r"static\s+(?:const|constexpr)\s+(?:float|u?int\d+_t|int)\s+(\w+)\s*=\s*([-+0-9.eE]+)f?\s*;"
    )
    values = {m.group(1): float(m.group(2)) for m in re.finditer(pattern, text)}
    need = ("GOAL_X", "GOAL_Y", "STOP_RADIUS", "TICK_MS")
    missing = [k for k in need if k not in values]
    if missing:
        raise HILError(f"{path}: no {', '.join(missing)} among its constants")
    goal: tuple[float, ...] = (values["GOAL_X"], values["GOAL_Y"])
    if "GOAL_THETA" in values:
        goal = (*goal, values["GOAL_THETA"])
    tick_ms = min(max(int(values["TICK_MS"]), 10), 100)
    return SketchConstants(values, goal, values["STOP_RADIUS"], tick_ms / 1000.0)


# ---- scenarios ----------------------------------------------------------------------------
#: The thesis's wall (section 5.1): a segment at x = 0.5 m from y = 0.3 to 0.7 m.
THESIS_WALL = ({"segment": [[0.5, 0.3], [0.5, 0.7]]},)


def default_scenario(example: str) -> Scenario:
    """The thesis robot (dynamic model, firmware PI, single-channel encoders) from the origin.

    ``avoid_obstacles`` gets the thesis's wall and a forward Sharp sensor at the robot's
    centre (where the sketch places what it sees).
    """
    from ..controllers.wheel_pi import FirmwarePIConfig
    from ..sensors import SharpGP2Y0A02
    from ..sim.config import SimConfig

    k = read_sketch(example)
    robot = Robot(
        wheel_radius=k.values.get("WHEEL_RADIUS", 0.019),
        wheel_separation=k.values.get("WHEEL_SEPARATION", 0.099),
        model="dynamic",
        ticks_per_rev=int(k.values.get("TICKS_PER_REV", 20)),
        encoder="single",
        wheel_loop=FirmwarePIConfig(kp=50.0, ki=5.0, signed=_signed(k)),
    )
    sim = SimConfig(
        dt=0.001,
        duration=60.0,
        control_period=k.tick,
        feedback="odometry",
        odometry="arc",
        goal_tolerance=k.stop_radius,
    )
    extra: dict[str, Any] = {}
    if example == "avoid_obstacles":
        extra = {"obstacles": THESIS_WALL, "sensors": (SharpGP2Y0A02(),)}
    return Scenario(
        lambda t, p, g: (0.0, 0.0),
        start=(0.0, 0.0, 0.0),
        goal=k.goal,
        robot=robot,
        sim=sim,
        name=f"hil/{example}",
        **extra,
    )


def _signed(k: SketchConstants) -> bool:
    """Whether the sketch drives its wheels both ways (``SIGNED_PWM``, default off)."""
    return bool(k.values.get("SIGNED_PWM", 0.0))


def _scenario(example: str, scenario: Scenario | str | os.PathLike[str] | None) -> Scenario:
    if scenario is None:
        return default_scenario(example)
    if isinstance(scenario, Scenario):
        return scenario
    return load_scenario(str(scenario))


def _compose(start: Sequence[float], local: Sequence[float]) -> tuple[float, float, float]:
    c, s = math.cos(start[2]), math.sin(start[2])
    return (
        start[0] + c * local[0] - s * local[1],
        start[1] + s * local[0] + c * local[1],
        start[2] + local[2],
    )


def _world_goal(start: Sequence[float], goal: Sequence[float]) -> tuple[float, ...]:
    x, y, th = _compose(start, (goal[0], goal[1], goal[2] if len(goal) > 2 else 0.0))
    return (x, y, th) if len(goal) > 2 else (x, y)


# ---- the plant's roughness and injected faults ------------------------------------------
@dataclass(frozen=True)
class HILPlant:
    """How rough the emulated robot is; every option off (ideal) by default.

    Attributes
    ----------
    deadband : int
        Duty magnitude [PWM counts, 0..255] below which a motor does not move (static
        friction, the L293D's threshold): such a duty reaches the plant as 0.
    l293d_drop : float
        Voltage lost in the L293D's two output transistors [V] (about 1.4 to 2 V at the
        thesis motors' currents): the motor sees ``duty * (supply - drop) / nominal``.
    supply : float
        Battery voltage [V], also the ATmega's AVcc and so its ADC reference; nominal 5 V.
    ir_mount : float
        Where the Sharp sensor sits ahead of the wheel axle [m] (the sketch assumes the
        robot's centre unless told otherwise).
    ir_period : float
        The Sharp sensor's output update period [s]: it holds each measurement this long
        (about 38 ms for the GP2Y0A02); 0 updates every millisecond.
    ir_noise : float or None
        Output noise [V, standard deviation]; None keeps the scenario sensor's own.
    ir_floor : float
        The sensor's output with nothing in range [V]: a real GP2Y0A02 never reads 0 V
        while powered (its curve ends at 0.4 V at 1.5 m); 0 V means an open or dead output.
    """

    deadband: int = 0
    l293d_drop: float = 0.0
    supply: float = 5.0
    ir_mount: float = 0.0
    ir_period: float = 0.0
    ir_noise: float | None = None
    ir_floor: float = 0.25

    def __post_init__(self) -> None:
        if not 0 <= int(self.deadband) <= 255:
            raise ParameterError(f"deadband must be 0..255 PWM counts, got {self.deadband!r}")
        for name in ("l293d_drop", "ir_mount", "ir_period", "ir_floor"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0.0):
                raise ParameterError(f"{name} must be a number >= 0, got {value!r}")
        if not (isinstance(self.supply, int | float) and 3.0 <= self.supply <= 5.5):
            raise ParameterError(f"supply must be 3.0..5.5 V, got {self.supply!r}")
        if self.l293d_drop >= self.supply:
            raise ParameterError("l293d_drop must be below the supply voltage")
        if self.ir_noise is not None and not (
            isinstance(self.ir_noise, int | float) and self.ir_noise >= 0.0
        ):
            raise ParameterError(f"ir_noise must be >= 0 V or None, got {self.ir_noise!r}")

    def motor_duty(self, duty: int) -> float:
        """The duty the motor model sees for a commanded one (dead band, drop, supply)."""
        if abs(duty) <= self.deadband:
            return 0.0
        return duty * (self.supply - self.l293d_drop) / (VCC_MV / 1000.0)


#: The faults :class:`HILFault` can inject.
FAULT_KINDS = (
    "ir-open",
    "ir-short",
    "encoder-lost-left",
    "encoder-lost-right",
    "stall-left",
    "stall-right",
    "burst-left",
    "burst-right",
)


@dataclass(frozen=True)
class HILFault:
    """A fault injected into the emulated robot from time ``at`` on.

    Attributes
    ----------
    kind : str
        ``ir-open`` (the Sharp output at 0 V), ``ir-short`` (at the supply),
        ``encoder-lost-left|right`` (the wheel turns, its line stays idle), ``stall-left|right``
        (the wheel blocked: no rotation, no count), ``burst-left|right`` (``pulses`` extra
        edges on that encoder line within one millisecond, once).
    at : float
        When [s], >= 0.
    pulses : int
        Edges of a burst.
    """

    kind: str
    at: float = 5.0
    pulses: int = 40

    def __post_init__(self) -> None:
        if self.kind not in FAULT_KINDS:
            from ..params import did_you_mean

            raise ParameterError(
                f"unknown fault {self.kind!r}{did_you_mean(self.kind, list(FAULT_KINDS))}; "
                f"the faults are {', '.join(FAULT_KINDS)}"
            )
        if not (isinstance(self.at, int | float) and math.isfinite(self.at) and self.at >= 0):
            raise ParameterError(f"fault time must be >= 0 s, got {self.at!r}")
        if not (isinstance(self.pulses, int) and self.pulses > 0):
            raise ParameterError(f"pulses must be a positive integer, got {self.pulses!r}")


# ---- the loop ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class HILResult:
    """What one hardware-in-the-loop run recorded.

    Attributes
    ----------
    trajectory : Trajectory
        As :func:`~diffdrive.sim.simulate` returns it: true pose, the firmware's odometry
        (world frame) as ``pose_odom``, its limited command as ``command``, the plant's wheel
        speeds, the PWM read from the registers, the sketch's mode.
    firmware_odometry : ndarray, shape (n, 4)
        ``t [s], x [m], y [m], theta [rad]`` after each control step, as the firmware holds
        it (its own frame: the start pose, heading wrapped).
    control_steps : ndarray, shape (n, 3)
        ``t [s]`` of the wake-up, main-program ``cycles`` and the burst's ``span`` [cycles]
        (handlers included) of each control step.
    stats : dict
        Cycle figures (see :func:`simulate_hil`).
    example : str
        The sketch.
    """

    trajectory: Trajectory
    firmware_odometry: NDArray[np.float64]
    control_steps: NDArray[np.float64]
    stats: dict[str, Any]
    example: str


def _sensor(scenario: Scenario) -> Any:
    from ..sensors import SharpGP2Y0A02

    for s in scenario.sensors:
        if isinstance(s, SharpGP2Y0A02):
            return s
    return None


def _sharp_millivolts(sensor: Any, world: Any, pose: NDArray[np.float64], rng: Any) -> int:
    """The Sharp sensor's output [mV] at ``pose``: nearest hit of its rays, plus noise.

    The same model as :meth:`~diffdrive.sensors.SharpGP2Y0A02.sense`, through the compiled
    kernels (one reading per emulated millisecond).
    """
    from ..sensors.sharp import sharp_voltage_kernel
    from ..world.queries import raycast_kernel

    mx, my, mth = sensor.mount
    c, s = math.cos(pose[2]), math.sin(pose[2])
    ox, oy = pose[0] + c * mx - s * my, pose[1] + s * mx + c * my
    hit = min(
        raycast_kernel(world.arrays, ox, oy, float(pose[2] + mth + off), math.inf)
        for off in sensor.ray_offsets()
    )
    v = sharp_voltage_kernel(hit)
    if sensor.noise_std > 0.0:
        v += sensor.noise_std * float(rng.standard_normal())
    return max(0, min(round(1000.0 * v), VCC_MV))


def simulate_hil(
    example: str,
    scenario: Scenario | str | os.PathLike[str] | None = None,
    duration: float | None = None,
    *,
    settle: float = 1.0,
    plant_options: HILPlant | None = None,
    faults: Sequence[HILFault] = (),
    library: str | os.PathLike[str] | None = None,
    uart: Callable[[float, bytes], bytes | None] | None = None,
) -> HILResult:
    """Run an example's AVR program in the loop with the scenario's robot and world.

    Parameters
    ----------
    example : str
        One of :data:`EXAMPLES`; its ELF must be built (``make -C firmware avr``).
    scenario : Scenario or str or path-like, optional
        Robot (dynamic model), start pose, world, IR sensor, seed and duration; a packaged
        name or a file, or :func:`default_scenario` when omitted. Its controller and goal are
        not used: the firmware has its own (see :func:`read_sketch`).
    duration : float, optional
        Longest emulated time [s]; default the scenario's.
    settle : float
        The run ends once the firmware has held both motors off for this long [s] after
        driving, with the wheels at rest.
    plant_options : HILPlant, optional
        Dead band, L293D drop, supply, IR mount, update period, noise and floor; when
        omitted, the scenario's ``hil`` block, else ideal (but for the IR floor).
    faults : sequence of HILFault
        Faults injected during the run.
    library : path-like, optional
        The harness library; default :func:`library_path`.
    uart : callable, optional
        The board's serial line: called after every emulated millisecond as
        ``uart(t, sent)`` with the time [s] and the bytes the firmware transmitted in it;
        returns the bytes for the firmware to receive (``b""``: none), or None to end the
        run there.

    Returns
    -------
    HILResult
        ``stats`` holds: ``control_step_cycles`` (min, mean, max over the steps while
        driving), ``control_period_cycles``, ``control_step_share`` (max / period),
        ``interrupt_share`` (all handlers / all cycles), ``encoder_interrupt_share``,
        ``cycles_per_encoder_interrupt``, the encoder edges driven and the handler entries
        counted (equal when no tick is lost or invented), ``firmware_stopped_at``,
        ``firmware_arrived_at`` (the first control step at which the sketch's arrival latch
        left "driving", when it has one), ``firmware_faults`` (the supervisor's latched fault
        bits at the end, :data:`FAULT_BITS`), their names and ``firmware_fault_at`` (the
        first control step that reported one) [s], ``peak_stack_bytes`` (the stack's
        high-water mark over the run, :func:`peak_stack`) and ``static_ram_bytes``
        (``.data`` + ``.bss``).
    """
    from ..sim.kernel import N_REC
    from ..sim.stepper import PlantStepper

    _check_example(example)
    sc = _scenario(example, scenario)
    if sc.robot.model != "dynamic":
        raise ParameterError(
            f"{sc.name}: hardware in the loop drives the motors by PWM, so robot.model must be "
            f"'dynamic' (got {sc.robot.model!r})"
        )
    k = read_sketch(example)
    dur = float(sc.sim.duration if duration is None else duration)
    if not (math.isfinite(dur) and dur > 0.0):
        raise ParameterError(f"duration must be a positive number of seconds, got {duration!r}")
    if abs(sc.sim.dt - _DT) > 1e-12:
        raise ParameterError(
            f"{sc.name}: hardware in the loop steps the plant with the emulated board's 1 ms "
            f"tick, so simulation.dt must be {_DT} s (got {sc.sim.dt:g} s)"
        )
    n_ms = round(dur / _DT)
    start = sc.start
    goal = _world_goal(start, k.goal)
    world = sc.world
    assert world is not None
    wa = world.arrays
    obstacles = world.n_segments + world.n_circles + len(world.polygons) > 0 or (
        world.bounds is not None
    )
    sensor = _sensor(sc)
    rng = np.random.default_rng(sc.sim.seed)
    record_every = max(1, round((sc.sim.record_dt or 0.01) / _DT))
    heading_tol = sc.sim.heading_tolerance
    mode_sym = _mode_symbol(example)

    opts = plant_options or sc.hil or HILPlant()
    for f in faults:
        if not isinstance(f, HILFault):
            raise ParameterError(f"faults must be HILFault objects, got {f!r}")
    fault_ms = [(round(f.at * 1000.0), f) for f in faults]
    ir_every = max(1, round(opts.ir_period * 1000.0))
    if sensor is not None:
        sensor = replace(
            sensor,
            mount=(opts.ir_mount or sensor.mount[0], sensor.mount[1], sensor.mount[2]),
            noise_std=sensor.noise_std if opts.ir_noise is None else opts.ir_noise,
        )
    vcc_mv = round(opts.supply * 1000.0)
    held_mv = 0

    # the simulator's goal test (the sketch's stop radius), collision test, record and
    # trajectory, around the emulated board instead of a compiled law
    plant = PlantStepper(
        sc.robot,
        list(start),
        dt=_DT,
        faults=sc.faults,
        seed=sc.sim.seed,
        goal_tolerance=k.stop_radius,
        heading_tolerance=heading_tol,
    )
    emu = Emulator(elf_path(example), library=library, vcc_mv=vcc_mv)
    rec = np.zeros((n_ms // record_every + 2, N_REC))
    row = 0
    odo_rows: list[list[float]] = []
    steps: list[list[float]] = []
    fw_pose: tuple[float, ...] = (0.0, 0.0, 0.0)
    cmd: tuple[float, ...] = (0.0, 0.0)
    mode = 0
    duty = (0, 0)
    status = "running"
    odo_th = float(start[2])
    driven = False
    idle_ms = 0
    stopped_at: float | None = None
    arrived_at: float | None = None
    fw_faults = 0
    fault_at: float | None = None
    has_arrival = "arrival" in emu.symbols
    has_supervisor = "supervisor" in emu.symbols
    first = True
    try:
        for ms in range(n_ms):
            if ms % record_every == 0:  # the state at t = ms, before the step, as simulate
                row = plant.record(rec, row)
            duty = emu.duty()
            pose_before = plant.pose
            if sensor is not None and ms % ir_every == 0:
                held_mv = max(
                    round(1000.0 * opts.ir_floor),
                    _sharp_millivolts(sensor, world, pose_before, rng),
                )
            mv = held_mv
            el, er = plant.step(opts.motor_duty(duty[0]), opts.motor_duty(duty[1]))
            for at_ms, f in fault_ms:
                if ms < at_ms:
                    continue
                if f.kind == "ir-open":
                    mv = 0
                elif f.kind == "ir-short":
                    mv = vcc_mv
                elif f.kind in ("encoder-lost-left", "stall-left"):
                    el = 0
                elif f.kind in ("encoder-lost-right", "stall-right"):
                    er = 0
                elif f.kind == "burst-left" and ms == at_ms:
                    el += f.pulses
                elif f.kind == "burst-right" and ms == at_ms:
                    er += f.pulses
                if f.kind == "stall-left":
                    plant.hold_wheel(0)
                elif f.kind == "stall-right":
                    plant.hold_wheel(1)
            emu.step(el, er, max(0, min(mv, vcc_mv)))
            t = (ms + 1) * _DT
            if uart is not None:
                reply = uart(t, emu.uart_read())
                if reply is None:
                    break
                if reply:
                    emu.uart_write(reply)
            bursts = emu.take_bursts()
            if first and bursts:  # reset to the first sleep: start-up, not a control step
                bursts = bursts[1:]
                first = False
            if bursts:
                for b in bursts:
                    steps.append([b[0] / F_CPU, float(b[2]), float(b[1] - b[0])])
                fw_pose = emu.read_floats("pose", 3)
                cmd = emu.read_floats("limiter", 2)
                if mode_sym is not None:
                    mode = emu.read(mode_sym[0], 1, mode_sym[1])[0]
                odo_rows.append([t, *fw_pose])
                if has_arrival and arrived_at is None and emu.read("arrival", 1)[0] != 0:
                    arrived_at = t
                if has_supervisor:
                    now = int.from_bytes(emu.read("supervisor", 2), "little")
                    if now and not fw_faults:
                        fault_at = t
                    fw_faults = now
            ox, oy, oth = _compose(start, fw_pose)
            odo_th += float(wrap_to_pi(oth - odo_th))  # unwrapped, as the simulator records
            plant.observe((ox, oy, odo_th), cmd, mode, duty)
            status = plant.check(wa if obstacles else None, goal)
            if status == "collided":
                break
            if duty != (0, 0):
                driven, idle_ms = True, 0
            elif driven:
                idle_ms += 1
                if idle_ms >= settle * 1000.0 and float(np.abs(plant.wheel_speed).max()) < 1e-3:
                    stopped_at = t - idle_ms * _DT
                    break
        stats = emu.stats()
        stack = peak_stack(emu, elf_path(example))
    finally:
        emu.close()

    traj = plant.trajectory(
        rec,
        row,
        goal=goal,
        seed=sc.sim.seed,
        name=f"{sc.name} (hil {example})",
        mode_names=_twin_modes(example),
    )
    ctrl = np.array(steps, dtype=float).reshape(-1, 3)
    return HILResult(
        trajectory=traj,
        firmware_odometry=np.array(odo_rows, dtype=float).reshape(-1, 4),
        control_steps=ctrl,
        stats={
            **_cycle_stats(stats, ctrl, k.tick, stopped_at),
            "firmware_arrived_at": arrived_at,
            "firmware_faults": fw_faults,
            "firmware_fault_names": fault_names(fw_faults),
            "firmware_fault_at": fault_at,
            "peak_stack_bytes": stack,
            "static_ram_bytes": static_ram_end(elf_path(example)) - 0x100,
        },
        example=example,
    )


def _cycle_stats(
    st: dict[str, Any], steps: NDArray[np.float64], tick: float, stopped_at: float | None
) -> dict[str, Any]:
    total = max(1, int(st["cycle"]))
    isr = st["isr_cycles"]
    entries = st["isr_entries"]
    enc_cycles = isr[VEC_INT0] + isr[VEC_INT1]
    enc_entries = entries[VEC_INT0] + entries[VEC_INT1]
    period = round(tick * F_CPU)
    driving = steps if stopped_at is None else steps[steps[:, 0] < stopped_at]
    if len(driving) == 0:
        driving = steps
    cyc = driving[:, 1] if len(driving) else np.zeros(1)
    return {
        "cpu_hz": F_CPU,
        "emulated_cycles": total,
        "control_period_cycles": period,
        "control_steps": len(steps),
        "control_step_cycles": {
            "min": int(cyc.min()),
            "mean": float(cyc.mean()),
            "max": int(cyc.max()),
            "max_overall": int(steps[:, 1].max()) if len(steps) else 0,
        },
        "control_step_share": float(cyc.max()) / period,
        "sleep_share": st["sleep_cycles"] / total,
        "interrupt_share": sum(isr) / total,
        "encoder_interrupt_share": enc_cycles / total,
        "cycles_per_encoder_interrupt": enc_cycles / enc_entries if enc_entries else None,
        "encoder_edges": {"left": st["edges_left"], "right": st["edges_right"]},
        "encoder_interrupts": {"left": entries[VEC_INT1], "right": entries[VEC_INT0]},
        "timer2_interrupts": entries[VEC_TIMER2_COMPA],
        "timer0_interrupts": entries[VEC_TIMER0_OVF],
        "firmware_stopped_at": stopped_at,
    }


def exercise_link(example: str, at: float = 3.0) -> Callable[[float, bytes], bytes]:
    """A serial line for :func:`simulate_hil` that works every receive path of the link.

    At ``at`` [s] it sends (MAVLink 2, pymavlink's ``common``) a heartbeat, a
    PARAM_REQUEST_LIST, a PARAM_REQUEST_READ by name, a PARAM_SET of ``K_S`` to its own
    default (answered, nothing changes), a command the firmware does not know (answered
    UNSUPPORTED) and a frame with a broken CRC: the parser, the parameter answers and the
    command path run, and the deepest stack and the longest step count them, while the run
    itself stays the one without a link. What the firmware sends is collected in the
    returned callable's ``received`` attribute.
    """
    from pymavlink.dialects.v20 import common

    class _Sink:
        def __init__(self) -> None:
            self.data = bytearray()

        def write(self, b: bytes) -> None:
            self.data += b

    sink = _Sink()
    mav = common.MAVLink(sink, srcSystem=255, srcComponent=190)
    mav.heartbeat_send(6, 8, 0, 0, 0)
    mav.param_request_list_send(1, 1)
    mav.param_request_read_send(1, 1, b"K_S", -1)
    mav.param_set_send(1, 1, b"K_S", read_sketch(example).values["K_S"], 9)  # its default
    frames = bytes(sink.data)
    sink.data.clear()
    mav.command_long_send(1, 1, 511, 0, 0, 0, 0, 0, 0, 0, 0)
    bad = bytearray(sink.data)
    bad[12] ^= 0xFF  # the same frame with a payload byte broken: dropped on its CRC
    frames += bytes(sink.data) + bytes(bad)
    sent = [False]
    received = bytearray()

    def uart(t: float, data: bytes) -> bytes:
        received.extend(data)
        if sent[0] or t < at:
            return b""
        sent[0] = True
        return frames

    uart.received = received  # type: ignore[attr-defined]
    return uart


def encoder_interrupt_load(
    example: str = "go_to_point",
    *,
    seconds: float = 2.0,
    spin_up: float = 1.0,
    robot: Robot | None = None,
    library: str | os.PathLike[str] | None = None,
) -> dict[str, Any]:
    """The CPU share of the encoder interrupts with both wheels at top speed.

    Both motors of the plant run at full duty (255) whatever the firmware commands, so the
    encoders tick as fast as the robot can drive; after ``spin_up`` [s] the edges of
    ``seconds`` [s] go to the emulated CPU while the harness counts the cycles spent in INT0
    and INT1.

    Returns
    -------
    dict
        ``edges_per_second`` (left + right), ``wheel_speed`` [rad/s], ``top_speed`` [m/s],
        ``cycles_per_interrupt``, ``encoder_interrupt_share`` and ``interrupt_share`` (all
        handlers) of the window's cycles, and the edges driven and interrupts counted.
    """
    from ..controllers.wheel_pi import FirmwarePIConfig
    from ..sim.stepper import PlantStepper

    rb = robot or Robot(model="dynamic", encoder="single", wheel_loop=FirmwarePIConfig())
    plant = PlantStepper(rb, (0.0, 0.0, 0.0), dt=0.001)
    emu = Emulator(elf_path(example), library=library)
    try:
        for _ in range(round(spin_up * 1000)):
            plant.step(255, 255)
            emu.step(0, 0)
        before = emu.stats()
        edges = 0
        for _ in range(round(seconds * 1000)):
            el, er = plant.step(255, 255)
            edges += el + er
            emu.step(el, er)
        after = emu.stats()
    finally:
        emu.close()
    cycles = after["cycle"] - before["cycle"]

    def delta(key: str, v: int) -> int:
        return int(after[key][v] - before[key][v])

    enc = delta("isr_cycles", VEC_INT0) + delta("isr_cycles", VEC_INT1)
    n_int = delta("isr_entries", VEC_INT0) + delta("isr_entries", VEC_INT1)
    all_isr = sum(a - b for a, b in zip(after["isr_cycles"], before["isr_cycles"], strict=True))
    ws = plant.wheel_speed
    return {
        "seconds": seconds,
        "edges": edges,
        "encoder_interrupts": n_int,
        "edges_per_second": edges / seconds,
        "wheel_speed": [float(ws[0]), float(ws[1])],
        "top_speed": float(0.5 * rb.wheel_radius * (ws[0] + ws[1])),
        "cycles_per_interrupt": enc / n_int if n_int else None,
        "encoder_interrupt_share": enc / cycles,
        "interrupt_share": all_isr / cycles,
    }


def run_hil(
    example: str,
    scenario: Scenario | str | os.PathLike[str] | None,
    out_dir: str | os.PathLike[str],
    duration: float | None = None,
    *,
    settle: float = 1.0,
    uart: Callable[[float, bytes], bytes | None] | None = None,
) -> dict[str, Any]:
    """Run :func:`simulate_hil` and write its results under ``out_dir``.

    Writes ``trajectory.csv`` and ``summary.json`` as ``diffdrive run`` does (the summary
    gains a ``hil`` section with the cycle figures) and ``firmware_odometry.csv``
    (``t,x,y,theta`` after each control step, as the firmware holds it).

    Returns
    -------
    dict
        The summary as written, with ``written`` (the paths, as strings) added.
    """
    res = simulate_hil(example, scenario, duration, settle=settle, uart=uart)
    out = Path(out_dir)
    written = [res.trajectory.to_csv(out / "trajectory.csv")]
    summary = res.trajectory.summary()
    summary["hil"] = {"example": example, "elf": str(elf_path(example)), **res.stats}
    from ..cli import strict_json  # NaN / Infinity as null with a reason, as `run` writes

    written.append(atomic_write_text(out / "summary.json", strict_json(summary)))
    lines = ["t,x,y,theta"]
    lines.extend(",".join(f"{v:.9g}" for v in row) for row in res.firmware_odometry)
    written.append(atomic_write_text(out / "firmware_odometry.csv", "\n".join(lines) + "\n"))
    summary["written"] = [str(p) for p in written]
    return summary


# ---- software-in-the-loop reference ------------------------------------------------------
class _SketchLoop:
    """The sketch's outer loop in software: its law, then its speed/acceleration limiter.

    Nothing moves before ``START_DELAY_MS``. At the stop radius the sketch resets the limiter
    and stops, and stays stopped until pushed beyond ``RELEASE_RADIUS``; so does this. A
    twist that asks a wheel for more than ``WHEEL_SPEED_MAX`` is scaled down, ``v`` and
    ``omega`` by one factor (written here from the wheel map, eq 4.5, independently of the C).
    """

    def __init__(self, law: Any, k: SketchConstants, posture: bool, c_limiter: bool) -> None:
        self.law, self.k, self.posture = law, k, posture
        v = k.values
        self.start = v.get("START_DELAY_MS", 0.0) / 1000.0
        self.release = v.get("RELEASE_RADIUS", math.inf)
        self.wheel_max = v.get("WHEEL_SPEED_MAX", math.inf)
        self.radius = v.get("WHEEL_RADIUS", 0.019)
        self.half_sep = 0.5 * v.get("WHEEL_SEPARATION", 0.099)
        self.arrived = False
        lims = (
            (v.get("V_MAX", math.inf), v.get("ACCEL_MAX", math.inf)),
            (v.get("OMEGA_MAX", math.inf), v.get("ALPHA_MAX", math.inf)),
        )
        if c_limiter:
            from .binding import LimiterC

            self._lim: list[Any] = [LimiterC(a, b) for a, b in lims]
        else:
            self._lim = [_PyLimiter(a, b) for a, b in lims]

    def reset(self) -> None:
        if hasattr(self.law, "reset"):
            self.law.reset()
        for lim in self._lim:
            lim.reset()
        self.arrived = False

    def __call__(self, t: float, pose: Any, goal: Any) -> tuple[float, float]:
        v, w, mode = command(self.law, t, pose, goal, self.k.tick)
        d = math.hypot(goal[0] - pose[0], goal[1] - pose[1])
        if self.posture:  # the law says it has stopped by its mode (POSTURE_MODES)
            stopped = mode == _POSTURE_STOPPED
        else:
            stopped = d < self.k.stop_radius
        if self.arrived and d > self.release:
            self.arrived = False
        self.arrived = self.arrived or stopped
        # the firmware's first control step comes one tick after t = 0
        if self.arrived or t + self.k.tick < self.start - 1e-9:
            for lim in self._lim:
                lim.reset()
            return 0.0, 0.0
        v, w = self._lim[0].step(v, self.k.tick), self._lim[1].step(w, self.k.tick)
        most = max(abs(v - self.half_sep * w), abs(v + self.half_sep * w)) / self.radius
        if most > self.wheel_max:
            v, w = v * self.wheel_max / most, w * self.wheel_max / most
        return v, w


class _PyLimiter:
    def __init__(self, max_value: float, max_rate: float) -> None:
        self.max_value, self.max_rate, self.value = max_value, max_rate, 0.0

    def reset(self) -> None:
        self.value = 0.0

    def step(self, target: float, dt: float) -> float:
        step = self.max_rate * dt
        wanted = max(-self.max_value, min(self.max_value, target))
        self.value = max(self.value - step, min(self.value + step, wanted))
        return self.value


def sil_reference(
    example: str,
    scenario: Scenario | str | os.PathLike[str] | None = None,
    duration: float | None = None,
) -> tuple[Trajectory, str]:
    """The same run in software: the sketch's law and limiter on the simulator's plant.

    The law is the firmware's C code through the package's extension (``firmware.cartesian``
    / ``firmware.posture``) when it is built (the package install builds it), else the Python
    ``cartesian`` / ``posture`` law; the wheel loop is the simulator's firmware PI on ticks per
    sample, the control period the sketch's tick, the feedback its arc odometry from
    single-channel encoders. Only ``go_to_point`` and ``go_to_pose`` have one.

    Returns
    -------
    (Trajectory, str)
        The run and which law ran (``"firmware.cartesian"``, ``"cartesian"``, ...).
    """
    from ..controllers.wheel_pi import FirmwarePIConfig
    from ..registry import make_controller

    if example not in ("go_to_point", "go_to_pose"):
        raise ParameterError(f"no software-in-the-loop reference for {example!r}")
    sc = _scenario(example, scenario)
    k = read_sketch(example)
    v = k.values
    params: dict[str, Any] = {
        "k_s": v["K_S"],
        "k_theta": v["K_THETA"],
        "v_max": v.get("V_MAX", math.inf),
        "omega_max": v.get("OMEGA_MAX", math.inf),
        "stop_radius": k.stop_radius,
    }
    base = "posture" if example == "go_to_pose" else "cartesian"
    if base == "posture":
        params["allow_reverse"] = False
    try:
        law = make_controller(f"firmware.{base}", **params)
        name, c_lib = f"firmware.{base}", True
    except OSError:  # the host library is not built (FirmwareError is an OSError)
        law = make_controller(base, **params)
        name, c_lib = base, False
    loop = _SketchLoop(law, k, base == "posture", c_lib)
    robot = replace(
        sc.robot,
        encoder="single",
        wheel_loop=FirmwarePIConfig(kp=50.0, ki=5.0, signed=_signed(k)),
    )
    sim = replace(
        sc.sim,
        control_period=k.tick,
        feedback="odometry",
        odometry="arc",
        stop_at_goal=False,
        duration=float(sc.sim.duration if duration is None else duration),
    )
    from ..sim import simulate

    ref = Scenario(
        loop,
        start=sc.start,
        goal=_world_goal(sc.start, k.goal),
        robot=robot,
        sim=sim,
        name=f"{sc.name} (sil {example})",
        faults=sc.faults,
        world=sc.world,
    )
    return simulate(ref), name


def path_deviation(a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    """Largest distance from a point of either path to the other path (a polyline) [m].

    ``a`` and ``b`` are ``(n, 2)`` or wider (extra columns ignored): the symmetric Hausdorff
    distance between the two polylines, sampled at their vertices.
    """

    def one_way(p: NDArray[np.float64], q: NDArray[np.float64]) -> float:
        q0, q1 = q[:-1, None, :2], q[1:, None, :2]
        seg = q1 - q0
        rel = p[None, :, :2] - q0
        L2 = np.maximum((seg * seg).sum(-1), 1e-300)
        s = np.clip((rel * seg).sum(-1) / L2, 0.0, 1.0)
        d = np.hypot(*np.moveaxis(rel - s[..., None] * seg, -1, 0))
        return float(d.min(axis=0).max())

    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if len(a) < 2 or len(b) < 2:
        raise ValueError("each path needs at least two points")
    return max(one_way(a, b), one_way(b, a))

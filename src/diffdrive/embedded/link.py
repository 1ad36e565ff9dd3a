"""The host side of the firmware's MAVLink 2 link: ``diffdrive connect PORT``.

The robot (``firmware/src/link/ddc_link.h``) speaks a few messages of MAVLink's ``common``
dialect, so this module decodes it with pymavlink's ``common`` and talks to it over pyserial:
any serial device, the USB serial of an Uno or Nano, or the pseudo-terminal of
``diffdrive hil EXAMPLE --serial``.

Frames: the robot reports its odometry in MAVLink's local NED frame with x north = its own
x (forward at the start), y east = minus its y, yaw clockwise; this module turns that back
into the project's frame (x forward, y left, heading counter-clockwise, from the start pose),
and so do the goals it sends (``MAV_CMD_NAV_WAYPOINT``).

What it records: ``telemetry.csv`` (one row per control step, the columns of
:data:`CSV_COLUMNS`) and ``telemetry.tlog`` (every MAVLink frame received and sent, each
after its 8-byte big-endian time stamp in microseconds since the epoch: the log format
MAVProxy, pymavlink's ``mavutil`` and QGroundControl read).
"""

from __future__ import annotations

import argparse
import math
import struct
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from ..params import ParameterError, did_you_mean

__all__ = [
    "CSV_COLUMNS",
    "DEFAULT_BAUD",
    "STATE_NAMES",
    "LinkError",
    "RobotLink",
    "Telemetry",
    "connect",
    "parse_goal",
    "parse_param",
    "register_cli",
]

#: The firmware's line rate [Bd] (``DDC_PORT_SERIAL_BAUD``).
DEFAULT_BAUD = 115200
#: The robot's states (``DDC_LINK_WAITING`` ... in ``ddc_link.h``), bits 8-15 of the
#: heartbeat's ``custom_mode``.
STATE_NAMES = ("waiting", "driving", "arrived", "fault")
#: The columns of ``telemetry.csv``: time since boot [s], odometry pose [m, m, rad], command
#: [m/s, rad/s], signed encoder counts since boot, signed PWM duty, IR output [mV], the
#: sketch's mode, the fault bits and the state name.
CSV_COLUMNS = (
    "t",
    "x",
    "y",
    "theta",
    "v",
    "omega",
    "ticks_left",
    "ticks_right",
    "pwm_left",
    "pwm_right",
    "ir_mv",
    "mode",
    "faults",
    "state",
)
# MAVLink numbers (common.xml)
_CMD_NAV_WAYPOINT = 16
_CMD_ARM_DISARM = 400
_RESULTS = {0: "accepted", 1: "temporarily rejected", 2: "denied", 3: "unsupported", 4: "failed"}
_PARAM_REAL32 = 9
_ROBOT_SYSTEM = 1
_ROBOT_COMPONENT = 1


class LinkError(ParameterError):
    """Bad input for the link or a robot that cannot be reached; the message says which."""


def _f32(value: float) -> float:
    """``value`` as the robot's 32-bit float holds it."""
    return float(struct.unpack("<f", struct.pack("<f", value))[0])


def parse_param(text: str) -> tuple[str, float]:
    """``NAME=VALUE`` -> ``(NAME, VALUE)``; the value must be a finite number."""
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise LinkError(f"--set-param {text!r}: give NAME=VALUE, e.g. K_S=0.3")
    try:
        number = float(value)
    except ValueError:
        raise LinkError(f"--set-param {text!r}: {value.strip()!r} is not a number") from None
    if not math.isfinite(number):
        raise LinkError(f"--set-param {text!r}: the value must be finite")
    if len(name) > 16:
        raise LinkError(f"--set-param {text!r}: parameter names have at most 16 characters")
    return name, number


def parse_goal(text: str) -> tuple[float, float, float | None]:
    """``X,Y`` [m] or ``X,Y,HEADING`` [m, m, degrees counter-clockwise] in the start frame."""
    parts = [p.strip() for p in text.split(",")]
    if len(parts) not in (2, 3):
        raise LinkError(f"--goal {text!r}: give X,Y or X,Y,HEADING_DEG")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise LinkError(f"--goal {text!r}: the coordinates must be numbers") from None
    if not all(math.isfinite(v) for v in values):
        raise LinkError(f"--goal {text!r}: the coordinates must be finite")
    if abs(values[0]) > 100.0 or abs(values[1]) > 100.0:
        raise LinkError(f"--goal {text!r}: the robot takes goals within 100 m of its start")
    heading = values[2] if len(values) == 3 else None
    if heading is not None and abs(heading) > 360.0:
        raise LinkError(f"--goal {text!r}: the heading must be within +-360 degrees")
    return values[0], values[1], heading


@dataclass
class Telemetry:
    """The latest values the robot reported (the project's frame and units).

    Attributes
    ----------
    t : float
        Time since the robot's boot [s].
    x, y, theta : float
        Odometry pose [m, m, rad] in the frame of the start pose.
    v, omega : float
        The command it drives [m/s, rad/s].
    ticks : list of int
        Signed encoder counts since boot (left, right).
    pwm : list of int
        Signed PWM duty (left, right), -255..255.
    ir_mv : int
        Range sensor output [mV] (0 when the sketch reads none).
    mode : int
        The sketch's mode.
    faults : int
        The supervisor's fault bits (:data:`diffdrive.embedded.hil.FAULT_BITS`).
    state : str
        One of :data:`STATE_NAMES` (``"unknown"`` before the first heartbeat).
    params : dict
        Parameter values the robot reported (name -> value).
    """

    t: float = 0.0
    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0
    v: float = 0.0
    omega: float = 0.0
    ticks: list[int] = field(default_factory=lambda: [0, 0])
    pwm: list[int] = field(default_factory=lambda: [0, 0])
    ir_mv: int = 0
    mode: int = 0
    faults: int = 0
    state: str = "unknown"
    params: dict[str, float] = field(default_factory=dict)

    def row(self) -> list[Any]:
        """The values of :data:`CSV_COLUMNS`."""
        return [
            self.t,
            self.x,
            self.y,
            self.theta,
            self.v,
            self.omega,
            self.ticks[0],
            self.ticks[1],
            self.pwm[0],
            self.pwm[1],
            self.ir_mv,
            self.mode,
            self.faults,
            self.state,
        ]


class _Wire:
    """What pymavlink writes to: the serial port, and the log."""

    def __init__(self, port: Any, log: Callable[[bytes], None]) -> None:
        self.port, self.log = port, log

    def write(self, data: bytes) -> int:
        self.port.write(data)
        self.log(bytes(data))
        return len(data)


class RobotLink:
    """A MAVLink connection to the robot on a serial device.

    Parameters
    ----------
    port : str
        The serial device (``/dev/ttyACM0``, ``COM3``, a pseudo-terminal).
    baud : int
        Line rate [Bd]; the firmware's is :data:`DEFAULT_BAUD`.
    timeout : float
        How long to wait for each answer [s].
    tlog : path-like, optional
        Record every frame in and out to this MAVLink telemetry log.
    csv : path-like, optional
        Write a row of :data:`CSV_COLUMNS` per control step here.
    """

    def __init__(
        self,
        port: str,
        baud: int = DEFAULT_BAUD,
        *,
        timeout: float = 5.0,
        tlog: str | Path | None = None,
        csv: str | Path | None = None,
    ) -> None:
        import serial
        from pymavlink.dialects.v20 import common

        if not (isinstance(baud, int) and 300 <= baud <= 4_000_000):
            raise LinkError(f"--baud {baud!r}: give a line rate in Bd, e.g. {DEFAULT_BAUD}")
        if not (math.isfinite(timeout) and timeout > 0.0):
            raise LinkError(f"--timeout {timeout!r}: give a positive number of seconds")
        self.port_name, self.baud, self.timeout = port, baud, timeout
        self._tlog: IO[bytes] | None = None
        self._csv: IO[str] | None = None
        try:
            self._port = serial.Serial(port, baudrate=baud, timeout=0, write_timeout=timeout)
        except (serial.SerialException, ValueError, OSError) as exc:
            raise LinkError(f"cannot open {port}: {_one_line(exc)}") from None
        try:
            if tlog is not None:
                self._tlog = open(tlog, "wb")
            if csv is not None:
                self._csv = open(csv, "w", encoding="utf-8", newline="")
                self._csv.write(",".join(CSV_COLUMNS) + "\n")
        except OSError as exc:
            self.close()
            raise LinkError(f"cannot write the log: {_one_line(exc)}") from None
        self._mav = common.MAVLink(_Wire(self._port, self._log), srcSystem=255, srcComponent=190)
        self._mav.robust_parsing = True
        self.telemetry = Telemetry()
        self.rows = 0
        self.frames = 0
        self.heartbeats = 0
        self._param_count: int | None = None
        self._acks: list[Any] = []
        self._param_values: list[Any] = []

    # ---- plumbing ------------------------------------------------------------------------
    def _log(self, frame: bytes) -> None:
        if self._tlog is not None:
            self._tlog.write(struct.pack(">Q", int(time.time() * 1e6)) + frame)

    def close(self) -> None:
        """Close the port and the logs (everything written so far stays)."""
        for f in (self._tlog, self._csv):
            if f is not None:
                f.close()
        self._tlog = self._csv = None
        port = getattr(self, "_port", None)
        if port is not None:
            port.close()
            self._port = None

    def __enter__(self) -> RobotLink:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def poll(self, wait: float = 0.0) -> list[Any]:
        """Read what has arrived (waiting up to ``wait`` [s] for something); returns it."""
        import serial

        deadline = time.monotonic() + wait
        out: list[Any] = []
        while True:
            try:
                data = self._port.read(4096)
            except (serial.SerialException, OSError) as exc:
                raise LinkError(f"{self.port_name}: {_one_line(exc)}") from None
            if data:
                for msg in self._mav.parse_buffer(data) or []:
                    if msg.get_type() == "BAD_DATA":
                        continue
                    self._log(msg.get_msgbuf())
                    if msg.get_srcSystem() != _ROBOT_SYSTEM:
                        continue
                    self.frames += 1
                    self._take(msg)
                    out.append(msg)
            if out or time.monotonic() >= deadline:
                return out
            time.sleep(0.005)

    def _take(self, msg: Any) -> None:
        tm = self.telemetry
        kind = msg.get_type()
        if kind == "HEARTBEAT":
            self.heartbeats += 1
            state = (msg.custom_mode >> 8) & 0xFF
            tm.state = STATE_NAMES[state] if state < len(STATE_NAMES) else f"state {state}"
            tm.mode = msg.custom_mode & 0xFF
        elif kind == "LOCAL_POSITION_NED":
            tm.t = msg.time_boot_ms / 1000.0
            tm.x, tm.y = float(msg.x), -float(msg.y)
            c, s = math.cos(tm.theta), math.sin(tm.theta)
            tm.v = float(msg.vx) * c - float(msg.vy) * s
        elif kind == "ATTITUDE":
            tm.theta = -float(msg.yaw)
            tm.omega = -float(msg.yawspeed)
        elif kind == "DEBUG_VECT" and msg.name == "ticks":
            tm.ticks = [round(msg.x), round(msg.y)]
            tm.ir_mv = round(msg.z)
        elif kind == "DEBUG_VECT" and msg.name == "pwm":
            tm.pwm = [round(msg.x), round(msg.y)]
            tm.mode = round(msg.z)
        elif kind == "NAMED_VALUE_INT" and msg.name == "faults":
            tm.faults = int(msg.value)
            self._row()  # the last message of each control step
        elif kind == "PARAM_VALUE":
            tm.params[msg.param_id] = float(msg.param_value)
            self._param_count = int(msg.param_count)
            self._param_values.append(msg)
        elif kind == "COMMAND_ACK":
            self._acks.append(msg)

    def _row(self) -> None:
        self.rows += 1
        if self._csv is not None:
            vals = self.telemetry.row()
            self._csv.write(
                ",".join(f"{v:.9g}" if isinstance(v, float) else str(v) for v in vals) + "\n"
            )
            self._csv.flush()

    def _no_answer(self, what: str) -> LinkError:
        return LinkError(
            f"{self.port_name}: no answer to {what} within {self.timeout:g} s "
            f"(is the robot's firmware running at {self.baud} Bd?)"
        )

    # ---- the protocol ---------------------------------------------------------------------
    def wait_heartbeat(self) -> None:
        """Wait for the robot's first heartbeat (announcing ourselves with ours)."""
        deadline = time.monotonic() + self.timeout
        while self.heartbeats == 0:
            self._mav.heartbeat_send(6, 8, 0, 0, 0)  # a ground station, no autopilot
            self.poll(0.3)
            if self.heartbeats == 0 and time.monotonic() >= deadline:
                raise self._no_answer("a heartbeat")

    def fetch_params(self) -> dict[str, float]:
        """Every parameter the robot has, by name (PARAM_REQUEST_LIST, then reads by index)."""
        deadline = time.monotonic() + self.timeout
        self._mav.param_request_list_send(_ROBOT_SYSTEM, _ROBOT_COMPONENT)
        seen: dict[int, str] = {}
        while True:
            self.poll(0.1)
            for pv in self._param_values:
                seen[int(pv.param_index)] = pv.param_id
            self._param_values.clear()
            count = self._param_count
            if count is not None and len(seen) >= count:
                return dict(self.telemetry.params)
            if time.monotonic() >= deadline:
                if count is None:
                    raise self._no_answer("the parameter list")
                missing = [i for i in range(count) if i not in seen]
                for i in missing:  # the stream lost some: ask for each
                    self._mav.param_request_read_send(_ROBOT_SYSTEM, _ROBOT_COMPONENT, b"", i)
                self.poll(0.5)
                for pv in self._param_values:
                    seen[int(pv.param_index)] = pv.param_id
                if len(seen) < count:
                    raise self._no_answer("the parameter list")
                return dict(self.telemetry.params)

    def set_param(self, name: str, value: float) -> float:
        """Set one parameter; returns the value the robot now holds.

        Raises
        ------
        LinkError
            The robot has no such parameter, refuses the value (outside its range) or does
            not answer.
        """
        params = self.telemetry.params or self.fetch_params()
        if name not in params:
            raise LinkError(
                f"unknown parameter {name!r}{did_you_mean(name, list(params))}; "
                f"the robot has {', '.join(params)}"
            )
        old = params[name]
        want = _f32(value)
        deadline = time.monotonic() + self.timeout
        while True:
            self._param_values.clear()
            self._mav.param_set_send(
                _ROBOT_SYSTEM, _ROBOT_COMPONENT, name.encode(), want, _PARAM_REAL32
            )
            end = min(deadline, time.monotonic() + 1.0)
            while time.monotonic() < end:
                self.poll(0.05)
                for pv in self._param_values:
                    if pv.param_id == name:
                        held = float(pv.param_value)
                        if held != want:
                            raise LinkError(
                                f"the robot refused {name}={value:g} (outside its range); "
                                f"it keeps {old:g}"
                            )
                        return held
            if time.monotonic() >= deadline:
                raise self._no_answer(f"setting {name}")

    def _command(self, what: str, command: int, params: Sequence[float]) -> None:
        deadline = time.monotonic() + self.timeout
        confirmation = 0
        while True:
            self._acks.clear()
            self._mav.command_long_send(
                _ROBOT_SYSTEM, _ROBOT_COMPONENT, command, confirmation, *params
            )
            end = min(deadline, time.monotonic() + 1.0)
            while time.monotonic() < end:
                self.poll(0.05)
                for ack in self._acks:
                    if ack.command == command:
                        if ack.result != 0:
                            result = _RESULTS.get(ack.result, str(ack.result))
                            raise LinkError(f"the robot answered {what}: {result}")
                        return
            if time.monotonic() >= deadline:
                raise self._no_answer(what)
            confirmation = min(confirmation + 1, 255)

    def send_goal(self, x: float, y: float, heading_deg: float | None = None) -> None:
        """Drive to ``(x, y)`` [m] (and turn to ``heading_deg`` there), start frame."""
        yaw = math.nan if heading_deg is None else -heading_deg
        self._command(f"the goal {x:g},{y:g}", _CMD_NAV_WAYPOINT, (0, 0, 0, yaw, x, -y, 0))

    def start(self) -> None:
        """Let the robot drive (MAV_CMD_COMPONENT_ARM_DISARM 1)."""
        self._command("start", _CMD_ARM_DISARM, (1, 0, 0, 0, 0, 0, 0))

    def stop(self) -> None:
        """Stop the robot (MAV_CMD_COMPONENT_ARM_DISARM 0)."""
        self._command("stop", _CMD_ARM_DISARM, (0, 0, 0, 0, 0, 0, 0))


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


# ---- the command ------------------------------------------------------------------------
def _table(link: RobotLink) -> Any:
    from rich.table import Table

    from .hil import fault_names

    tm = link.telemetry
    table = Table(title=f"{link.port_name} @ {link.baud} Bd", show_header=False)
    table.add_column("", style="bold")
    table.add_column("")
    table.add_row("time", f"{tm.t:.1f} s   state {tm.state}, mode {tm.mode}")
    table.add_row(
        "pose", f"x {tm.x:+.3f} m  y {tm.y:+.3f} m  theta {math.degrees(tm.theta):+.1f} deg"
    )
    table.add_row("command", f"v {tm.v:+.3f} m/s  omega {tm.omega:+.3f} rad/s")
    table.add_row("ticks", f"left {tm.ticks[0]}  right {tm.ticks[1]}")
    table.add_row("pwm", f"left {tm.pwm[0]:+d}  right {tm.pwm[1]:+d}")
    table.add_row("IR", f"{tm.ir_mv} mV")
    faults = ", ".join(fault_names(tm.faults)) or "none"
    table.add_row("faults", f"0x{tm.faults:03x} ({faults})")
    table.add_row("frames", f"{link.frames} ({link.rows} control steps)")
    return table


def connect(
    port: str,
    *,
    baud: int = DEFAULT_BAUD,
    set_params: Sequence[str] = (),
    goal: str | None = None,
    start: bool = False,
    stop: bool = False,
    duration: float | None = None,
    until_arrived: bool = False,
    timeout: float = 5.0,
    out: str | Path = "out/connect",
    live: bool | None = None,
) -> dict[str, Any]:
    """Talk to the robot on ``port``: set parameters, send a goal, start or stop, then record.

    Every input is checked before the port is opened. The telemetry goes to
    ``out/telemetry.csv`` and every frame to ``out/telemetry.tlog`` until ``duration`` [s]
    has passed (or, with ``until_arrived``, the robot reports arriving after driving), or
    until Ctrl-C without a duration.

    Returns
    -------
    dict
        ``state``, ``pose``, ``ticks``, ``faults``, ``params`` (set: the values held),
        ``arrived`` (whether it reported arriving), ``rows``, ``frames``, ``written``.
    """
    if start and stop:
        raise LinkError("--start and --stop: give one")
    wanted = [parse_param(p) for p in set_params]
    target = parse_goal(goal) if goal is not None else None
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise LinkError(f"--duration {duration!r}: give a positive number of seconds")
    if until_arrived and duration is None:
        raise LinkError("--until-arrived needs --duration (the longest wait)")
    out_dir = Path(out)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise LinkError(f"--out {out}: {_one_line(exc)}") from None
    csv_path, tlog_path = out_dir / "telemetry.csv", out_dir / "telemetry.tlog"
    if live is None:
        live = sys.stdout.isatty()
    arrived = False
    held: dict[str, float] = {}
    with RobotLink(port, baud, timeout=timeout, tlog=tlog_path, csv=csv_path) as link:
        link.wait_heartbeat()
        for name, value in wanted:
            held[name] = link.set_param(name, value)
        if target is not None:
            link.send_goal(*target)
        if stop:
            link.stop()
        if start:
            link.start()
        t_end = None if duration is None else time.monotonic() + duration
        driven = link.telemetry.state == "driving"

        def step() -> bool:
            nonlocal arrived, driven
            link.poll(0.05)
            state = link.telemetry.state
            driven = driven or state == "driving"
            if driven and state == "arrived":
                arrived = True
            if until_arrived and arrived:
                return False
            return t_end is None or time.monotonic() < t_end

        if live:
            from rich.live import Live

            with Live(_table(link), refresh_per_second=4, transient=False) as view:
                while step():
                    view.update(_table(link))
        else:
            while step():
                pass
        rows = link.rows  # the step that reported arriving: its row comes after the beat
        end = time.monotonic() + 0.5
        while link.rows == rows and time.monotonic() < end:
            link.poll(0.05)
        tm = link.telemetry
        summary = {
            "port": port,
            "state": tm.state,
            "pose": [tm.x, tm.y, tm.theta],
            "ticks": list(tm.ticks),
            "faults": tm.faults,
            "params": held,
            "arrived": arrived,
            "rows": link.rows,
            "frames": link.frames,
            "written": [str(csv_path), str(tlog_path)],
        }
    return summary


def register_cli(sub: Any, epilog: str) -> None:
    """Add ``diffdrive connect`` to the command's subparsers (``sub``)."""
    examples = (
        "diffdrive connect /dev/ttyACM0",
        "diffdrive connect /dev/ttyACM0 --set-param K_S=0.2 --goal 1,1 --start",
        "diffdrive connect /dev/pts/3 --goal 0.6,0.2 --start --duration 30 --until-arrived",
    )
    lines = "\n".join(f"  {e}" for e in examples)
    p = sub.add_parser(
        "connect",
        help="live telemetry from the robot over MAVLink; send goals, parameters, start/stop",
        epilog=f"examples:\n{lines}\n\n{epilog}",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("port", help="serial device (the robot's USB serial, or hil --serial's pty)")
    p.add_argument(
        "--baud", type=int, default=DEFAULT_BAUD, help=f"line rate (default {DEFAULT_BAUD})"
    )
    p.add_argument(
        "--set-param",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="set a parameter (kept in the robot's EEPROM), e.g. K_S=0.2 (repeatable)",
    )
    p.add_argument("--goal", metavar="X,Y[,HEADING]", help="drive to X,Y [m] (heading [deg])")
    p.add_argument("--start", action="store_true", help="start driving")
    p.add_argument("--stop", action="store_true", help="stop driving")
    p.add_argument("--duration", type=float, help="record this long [s], then exit (no Ctrl-C)")
    p.add_argument(
        "--until-arrived",
        action="store_true",
        help="exit once the robot reports arriving (exit 3 if --duration passes first)",
    )
    p.add_argument(
        "--timeout", type=float, default=5.0, help="wait this long for each answer [s] (default 5)"
    )
    p.add_argument("--out", default="out/connect", help="folder for telemetry.csv and .tlog")
    p.add_argument("--quiet", action="store_true", help="no live view, no summary")
    p.set_defaults(func=_cmd_connect)


def _cmd_connect(args: argparse.Namespace) -> int:
    summary = connect(
        args.port,
        baud=args.baud,
        set_params=args.set_param,
        goal=args.goal,
        start=args.start,
        stop=args.stop,
        duration=args.duration,
        until_arrived=args.until_arrived,
        timeout=args.timeout,
        out=args.out,
        live=False if args.quiet else None,
    )
    if not args.quiet:
        x, y, th = summary["pose"]
        print(
            f"{args.port}: {summary['state']}, pose {x:+.3f} m {y:+.3f} m "
            f"{math.degrees(th):+.1f} deg, ticks {summary['ticks'][0]} {summary['ticks'][1]}, "
            f"faults 0x{summary['faults']:03x}, {summary['rows']} control steps"
        )
        for name, value in summary["params"].items():
            print(f"  {name} = {value:g}")
        print(f"wrote {', '.join(summary['written'])}")
    if args.until_arrived and not summary["arrived"]:
        print(f"diffdrive: the robot did not arrive within {args.duration:g} s", file=sys.stderr)
        return 3
    return 0

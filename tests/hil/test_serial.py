"""The MAVLink link end to end: the dialect against common.xml, the generated headers, and
``diffdrive connect`` driving the emulated robot through ``diffdrive hil --serial``.

The robot's frames are decoded here with pymavlink's ``common`` dialect and its log reader,
and the truth comes from the HIL plant (``trajectory.csv``, the encoder edges it drove), so
none of the expected values come from the link code itself.
"""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from diffdrive.embedded import hil

ROOT = Path(__file__).resolve().parents[2]
DIALECT = ROOT / "firmware" / "mavlink" / "diffdrive.xml"

needs_hil = pytest.mark.skipif(
    not hil.library_path().is_file() or not hil.elf_path("go_to_point").is_file(),
    reason="HIL harness or firmware ELFs not built (make -C hil check builds both)",
)


def _diffdrive(*args: str, timeout: float = 120.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "diffdrive.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=ROOT,
    )


# ---- the dialect --------------------------------------------------------------------------
def test_dialect_messages_are_commons():
    # every message of ours has common's id, field names, types and order, hence its CRC
    # extra; every enum entry has common's value
    import pymavlink
    from pymavlink.generator import mavparse

    v20 = Path(pymavlink.__file__).parent / "dialects" / "v20"
    ours = mavparse.MAVXML(str(DIALECT), "2.0")
    common = mavparse.MAVXML(str(v20 / "common.xml"), "2.0")
    by_name = {m.name: m for m in common.message}
    assert {m.name for m in ours.message} == {
        "PARAM_REQUEST_READ",
        "PARAM_REQUEST_LIST",
        "PARAM_VALUE",
        "PARAM_SET",
        "ATTITUDE",
        "LOCAL_POSITION_NED",
        "COMMAND_LONG",
        "COMMAND_ACK",
        "DEBUG_VECT",
        "NAMED_VALUE_INT",
    }
    for m in ours.message:
        c = by_name[m.name]
        assert m.id == c.id, m.name
        assert [(f.name, f.type, f.array_length) for f in m.fields] == [
            (f.name, f.type, f.array_length) for f in c.fields
        ], m.name
        assert m.extensions_start == c.extensions_start, m.name
        assert m.crc_extra == c.crc_extra, m.name
    common_enums = {e.name: {x.name: x.value for x in e.entry} for e in common.enum}
    for e in ours.enum:
        for entry in e.entry:
            if entry.name.endswith("_ENUM_END"):
                continue
            assert common_enums[e.name][entry.name] == entry.value, entry.name
    assert "minimal.xml" in ours.include


def test_generated_headers_are_mavgens():
    proc = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "gen_mavlink.py"), "--check"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr


# ---- bad input, no robot needed -------------------------------------------------------------
@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--set-param", "K_S=fast"], "is not a number"),
        (["--set-param", "K_S"], "NAME=VALUE"),
        (["--goal", "1"], "X,Y"),
        (["--goal", "1,nan"], "finite"),
        (["--start", "--stop"], "give one"),
        (["--duration", "-1"], "positive"),
    ],
)
def test_connect_rejects_bad_arguments(tmp_path, args, message):
    proc = _diffdrive("connect", str(tmp_path / "no-such-tty"), *args, "--out", str(tmp_path))
    assert proc.returncode == 2
    assert message in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert "Traceback" not in proc.stderr


def test_connect_without_a_device(tmp_path):
    proc = _diffdrive("connect", "/dev/no-such-tty", "--duration", "1", "--out", str(tmp_path))
    assert proc.returncode == 2
    assert "cannot open /dev/no-such-tty" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_connect_to_a_device_that_never_answers(tmp_path):
    master, slave = os.openpty()  # a line with nothing at the other end
    try:
        import tty

        tty.setraw(slave)
        t0 = time.monotonic()
        proc = _diffdrive(
            "connect",
            os.ttyname(slave),
            "--timeout",
            "1",
            "--duration",
            "1",
            "--out",
            str(tmp_path),
        )
        took = time.monotonic() - t0
    finally:
        os.close(master)
        os.close(slave)
    assert proc.returncode == 2
    assert "no answer to a heartbeat within 1 s" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert took < 30.0


# ---- the emulated robot over its pseudo-terminal --------------------------------------------
def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


@needs_hil
def test_connect_drives_the_emulated_robot(tmp_path):
    goal = (0.6, 0.2)
    hil_out, first, second = tmp_path / "hil", tmp_path / "first", tmp_path / "second"
    server = subprocess.Popen(
        [
            *(sys.executable, "-m", "diffdrive.cli", "hil", "go_to_point", "--serial"),
            *("--duration", "32", "--out", str(hil_out)),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
    )
    try:
        assert server.stdout is not None
        line = server.stdout.readline()
        assert line.startswith("serial: "), line + (server.stderr.read() if server.stderr else "")
        pty = line.split(" ", 1)[1].strip()
        # set a gain, give a goal, start; leave once the robot reports arriving
        drive = _diffdrive(
            "connect", pty, "--set-param", "K_S=0.5", "--goal", f"{goal[0]},{goal[1]}",
            "--start", "--duration", "25", "--until-arrived", "--out", str(first),
        )  # fmt: skip
        assert drive.returncode == 0, drive.stderr
        assert "arrived" in drive.stdout
        assert "K_S = 0.5" in drive.stdout
        # bad input against a live robot: one line, exit 2, nothing changed
        unknown = _diffdrive("connect", pty, "--set-param", "K_SS=1", "--out", str(tmp_path / "u"))
        assert unknown.returncode == 2
        assert "unknown parameter 'K_SS'" in unknown.stderr
        assert "'K_S'" in unknown.stderr
        too_big = _diffdrive("connect", pty, "--set-param", "K_S=99", "--out", str(tmp_path / "b"))
        assert too_big.returncode == 2
        assert "refused K_S=99" in too_big.stderr
        assert "keeps 0.5" in too_big.stderr
        # the robot at rest: what it reports now
        rest = _diffdrive("connect", pty, "--duration", "2", "--quiet", "--out", str(second))
        assert rest.returncode == 0, rest.stderr
        _, err = server.communicate(timeout=90)
        assert server.returncode == 0, err
    finally:
        if server.poll() is None:
            server.kill()
            server.wait()

    summary = json.loads((hil_out / "summary.json").read_text())
    truth = np.genfromtxt(hil_out / "trajectory.csv", delimiter=",", names=True)
    drove = _rows(first / "telemetry.csv")
    still = _rows(second / "telemetry.csv")
    assert len(drove) > 20
    assert len(still) > 5

    # the robot reached the goal it was sent (not the sketch's 1, 1): within the stop radius
    # of 4 cm that latched its arrival, plus the 1 s it coasts after
    final = (truth["x"][-1], truth["y"][-1])
    assert math.dist(final, goal) < 0.06
    assert drove[-1]["state"] == "arrived"
    assert {r["state"] for r in drove} >= {"driving", "arrived"}
    assert still[-1]["state"] == "arrived"
    assert int(still[-1]["faults"]) == 0

    # telemetry against the plant's truth, at rest: pose within 2 cm
    last = still[-1]
    assert math.dist((float(last["x"]), float(last["y"])), final) < 0.02
    assert abs(math.remainder(float(last["theta"]) - truth["theta"][-1], 2 * math.pi)) < 0.1
    # ticks exact: both wheels only ever drove forward (no negative duty), so the signed
    # counts are the rising edges the plant put on the encoder lines
    assert min(int(r["pwm_left"]) for r in drove + still) >= 0
    assert min(int(r["pwm_right"]) for r in drove + still) >= 0
    edges = summary["hil"]["encoder_edges"]
    assert (int(last["ticks_left"]), int(last["ticks_right"])) == (edges["left"], edges["right"])
    # one row per control step: 100 ms apart
    times = np.array([float(r["t"]) for r in drove])
    assert np.allclose(np.diff(times), 0.1, atol=1e-6)

    # the log opens in pymavlink's reader: the robot's heartbeats, the gain it took, the
    # start it accepted
    from pymavlink import mavutil

    log = mavutil.mavlink_connection(str(first / "telemetry.tlog"), dialect="common")
    kinds: dict[str, list[object]] = {}
    while (msg := log.recv_match()) is not None:
        kinds.setdefault(msg.get_type(), []).append(msg)
    assert any(m.get_srcSystem() == 1 for m in kinds["HEARTBEAT"])
    assert any(m.param_id == "K_S" and m.param_value == 0.5 for m in kinds["PARAM_VALUE"])
    assert any(m.command == 400 and m.result == 0 for m in kinds["COMMAND_ACK"])
    assert any(m.command == 16 and m.result == 0 for m in kinds["COMMAND_ACK"])
    assert summary["status"] != "collided"

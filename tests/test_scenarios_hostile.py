"""Scenario files from strangers: the loader bounds what a file can cost and refuses nonsense.

Each case is an input a shared file could carry; each must end in a ``ScenarioError`` whose
message names the file (or the key) and says what to do, quickly, without building anything
big first.
"""

from __future__ import annotations

import os
import time

import pytest

from diffdrive.scenarios import ScenarioError, load_scenario, load_scenarios
from diffdrive.scenarios.guard import (
    MAX_FILE_BYTES,
    MAX_FOLDER_NAME,
    POSITION_BOUND,
    check_tree,
    safe_folder_name,
    short,
)
from diffdrive.scenarios.loader import parse_value

BASE = "controller: {type: cartesian, k_s: 0.4, k_theta: 0.5}\nsimulation: {duration: 5}\n"


def write(tmp_path, text, name="s.yaml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def billion_laughs(levels=9, fan=9):
    """Nine levels of nine aliases: 9^9 (387 million) leaves once expanded."""
    lines = ['l0: &l0 ["lol"]']
    for i in range(1, levels + 1):
        lines.append(f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * fan) + "]")
    return "\n".join(lines) + "\n" + BASE


@pytest.mark.parametrize(
    ("text", "match"),
    [
        (billion_laughs(), r"line 2: the alias \*'l0' is not allowed"),
        ("a: &x 1\nb: *x\n" + BASE, r"alias"),
        ("base: &b {k_s: 0.4}\ncontroller: {<<: *b, type: cartesian}\n", r"alias"),
        ("robot: " + "[" * 100_000 + "]" * 100_000 + "\n" + BASE, r"nested deeper than 32"),
        ("robot: {[1, 2]: 3}\n" + BASE, r"line 1: a list is used as a key"),
        ("robot: {motor: {{a: 1}: 3}}\n" + BASE, r"a mapping is used as a key"),
        ("1: 2\n" + BASE, r"key 1 is not text"),
        ("robot: {ticks_per_rev: 100000000000000000000000}\n" + BASE, r"robot\.ticks_per_rev"),
        ("robot: {ticks_per_rev: " + "9" * 5000 + "}\n" + BASE, r"thousands of digits"),
        ("controller: {type: cartesian, k_s: 1.0e30, k_theta: 0.5}\n", r"controller\.k_s"),
        ("goal: [1.0e308, 0]\n" + BASE, r"goal\[0\]: 1e\+308 m is farther than the bound"),
        ("start: [0, 2000000, 0]\n" + BASE, r"start\[1\]: .* m is farther"),
        ("obstacles: [{circle: {center: [3.0e6, 0], radius: 1}}]\n" + BASE, r"obstacles\[0\]"),
        ('name: "a\\nb"\n' + BASE, r"name: contains the control character '\\n'"),
        ('name: "a\\0b"\n' + BASE, r"name: contains the control character '\\x00'"),
        ("name: " + "x" * 300 + "\n" + BASE, r"name: 300 characters is more than 200"),
        ('start: ["0", "0", "0"]\n' + BASE, r"start\[0\]: '0' is text, not a number; write it"),
        ("controller: {type: cartesian, k_s: '0.4', k_theta: 0.5}\n", r"k_s: '0.4' is text"),
        ("goal: 2001-12-14\n" + BASE, r"goal: .* \(date\) is not plain data"),
        ("goal: !!binary aGVsbG8=\n" + BASE, r"goal: .* \(bytes\) is not plain data"),
        ("goal: !!set {a, b}\n" + BASE, r"goal: .* \(set\) is not plain data"),
        ("goal: [.nan, 0]\n" + BASE, r"goal\[0\]: nan is not a finite number"),
        ("x: !!python/object:os.system [echo]\n" + BASE, r"not valid YAML"),
        (
            "sensors: [{type: ring, count: 100000000, sensor: {type: ultrasonic}}]\n" + BASE,
            r"sensors\[0\]\.count: 100,000,000 sensors in all is more than the 32",
        ),
        ("sensors: [{type: nearest}]\nsweep: {controller.k_s: [0.1, 0.2]}\n" + BASE, None),
    ],
)
def test_hostile_text_is_refused_quickly_with_the_key(tmp_path, text, match):
    path = write(tmp_path, text)
    t0 = time.perf_counter()
    if match is None:  # a control case: a sweep with a sensor is fine
        assert len(load_scenarios(path)) == 2
        return
    with pytest.raises(ScenarioError, match=match) as info:
        load_scenarios(path)
    # a few seconds at most on a loaded machine; the alias bomb used to take over 60 s
    assert time.perf_counter() - t0 < 5.0
    message = str(info.value)
    assert "\n" not in message
    assert len(message) < 400  # never the offending value whole
    assert message.startswith(path)


def test_1e_minus_3_unquoted_is_a_number_and_quoted_is_text(tmp_path):
    # YAML 1.1 reads 1e-3 (no dot) as text; the loader reads it as YAML 1.2 does
    sc = load_scenario(write(tmp_path, BASE + "robot: {wheel_kp: 1e-3}\n"))
    assert sc.robot.wheel_kp == pytest.approx(0.001)
    with pytest.raises(ScenarioError, match=r"robot\.wheel_kp: '1e-3' is text"):
        load_scenario(write(tmp_path, BASE + "robot: {wheel_kp: '1e-3'}\n"))


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs named pipes")
def test_a_fifo_is_refused_at_once_without_blocking(tmp_path):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)  # nobody writes to it: opening it for reading blocks a plain open()
    t0 = time.perf_counter()
    with pytest.raises(ScenarioError, match=r"pipe\.yaml: is a FIFO"):
        load_scenario(str(fifo))
    assert time.perf_counter() - t0 < 1.0


def test_devices_directories_and_big_files_are_refused(tmp_path):
    with pytest.raises(ScenarioError, match=r"/dev/zero: is a device"):
        load_scenario("/dev/zero")
    (tmp_path / "d.yaml").mkdir()
    with pytest.raises(ScenarioError, match=r"d\.yaml: is a directory"):
        load_scenario(str(tmp_path / "d.yaml"))
    big = tmp_path / "big.yaml"
    big.write_text(BASE + "#" * MAX_FILE_BYTES + "\n")
    with pytest.raises(ScenarioError, match=r"big\.yaml: .* bytes is more than the 1,000,000"):
        load_scenario(str(big))
    (tmp_path / "latin1.yaml").write_bytes(b"name: caf\xe9\n" + BASE.encode())
    with pytest.raises(ScenarioError, match=r"latin1\.yaml: not UTF-8 text \(byte 9\)"):
        load_scenario(str(tmp_path / "latin1.yaml"))
    with pytest.raises(ScenarioError, match=r"no such file"):
        load_scenario(str(tmp_path / "missing.yaml"))


def test_overrides_are_read_as_strictly_as_files(tmp_path):
    path = write(tmp_path, BASE)
    with pytest.raises(ScenarioError, match=r"controller\.k_s: '0.3' is text"):
        load_scenario(path, ["controller.k_s='0.3'"])
    assert load_scenario(path, ["controller.k_s=3e-1"]).controller.config.k_s == 0.3
    with pytest.raises(ScenarioError, match=r"--set value of 20,000 characters"):
        parse_value("[" * 20_000)
    # an alias (bomb) in --set is refused as in a file, before it is expanded
    with pytest.raises(ScenarioError, match=r"--set value '\[&a \[1\], \*a\]': .*alias"):
        load_scenario(path, ["controller.k_s=[&a [1], *a]"])


def test_sweeps_are_bounded_before_they_expand(tmp_path):
    values = "[" + ", ".join(str(0.1 + i / 1000) for i in range(400)) + "]"
    text = BASE + f"sweep: {{controller.k_s: {values}, controller.k_theta: {values}}}\n"
    # 400 x 400 = 160,000 runs: refused from the counts alone
    with pytest.raises(ScenarioError, match=r"sweep: 160,000 runs is more than the 100,000"):
        load_scenarios(write(tmp_path, text))


def test_check_tree_reports_the_key_path():
    check_tree({"robot": {"wheel_radius": 0.03}, "start": [0, 0, 0]})
    with pytest.raises(ValueError, match=r"^a\.b\[1\]: 1e\+10 is beyond the bound"):
        check_tree({"a": {"b": [0.0, 1e10]}})
    # a seed may be any integer up to 2**53
    check_tree({"simulation": {"seed": 2**53}})
    with pytest.raises(ValueError, match=r"simulation\.seed"):
        check_tree({"simulation": {"seed": 2**53 + 1}})
    with pytest.raises(ValueError, match=r"goal\[0\]: .* m is farther"):
        check_tree({"goal": [POSITION_BOUND * 1.5, 0.0]})


@pytest.mark.parametrize(
    "name",
    [
        "../../ESCAPED",
        "/tmp/ABSOLUTE",
        "..",
        ".",
        "...",
        "a/../../b",
        "C:\\Windows\\x",
        "\u2024\u2024/x",  # one-dot leaders, NFKC-normalised to "..."
        "~root",
        "$(rm -rf x)",
        "x" * 500,
        "",
        "é" * 10,
    ],
)
def test_a_safe_folder_name_is_one_plain_component(name):
    folder = safe_folder_name(name)
    assert folder
    assert len(folder) <= MAX_FOLDER_NAME
    assert "/" not in folder
    assert "\\" not in folder
    assert not folder.startswith(".")
    assert folder.isascii()
    assert all(c.isalnum() or c in "=.-_" for c in folder)
    assert os.path.normpath(os.path.join("out", folder)).startswith("out" + os.sep)


def test_long_names_stay_distinct_once_cut():
    a, b = "x" * 100 + "a", "x" * 100 + "b"
    assert safe_folder_name(a) != safe_folder_name(b)
    assert len(safe_folder_name(a)) == MAX_FOLDER_NAME


def test_short_never_echoes_a_value_whole():
    assert len(short("x" * 5_000_000)) == 60
    assert short(list(range(10**6))) == "<list of 1000000 items>"
    assert short(0.5) == "0.5"

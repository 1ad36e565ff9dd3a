"""Everyday use of the command: exit codes, strict JSON, ``--json``, whole tables, provenance,
reruns into a used folder, permissions, ``python -m diffdrive`` and reproducible SVGs."""

from __future__ import annotations

import hashlib
import json
import math
import os
import subprocess
import sys
from importlib import resources
from pathlib import Path

import pytest

from diffdrive import __version__
from diffdrive.cli import _status_exit, main, strict_json

README = Path(__file__).resolve().parents[1] / "README.md"


def _strict_load(text: str):
    def refuse(name):
        raise AssertionError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def test_run_exit_codes_tell_goal_timeout_and_collision_apart(tmp_path, capsys):
    assert main(["run", "go-to-point", "--quiet", "--no-plot", "--out", str(tmp_path / "a")]) == 0
    # 3 s is too short for the 1.41 m to (1, 1) at the cartesian law's pace: a timeout
    timeout = ["--set", "simulation.duration=3"]
    assert main(["run", "go-to-point", "--quiet", "--no-plot", *timeout]) == 3
    # a wall across the straight path at x = 0.5, no sensors and no avoidance: a collision
    wall = tmp_path / "wall.yaml"
    wall.write_text(
        "controller: {type: cartesian, k_s: 0.4, k_theta: 0.5}\ngoal: [1.0, 0.0]\n"
        "obstacles: [{segment: [[0.5, -1.0], [0.5, 1.0]]}]\nsimulation: {duration: 20}\n"
    )
    assert main(["run", str(wall), "--quiet", "--no-plot", "--out", str(tmp_path / "w")]) == 4
    summary = _strict_load((tmp_path / "w" / "summary.json").read_text())
    assert summary["status"] == "collided"


def test_the_worst_run_gives_the_exit_code():
    assert _status_exit(["goal", "goal"]) == 0
    assert _status_exit(["goal", "timeout"]) == 3
    assert _status_exit(["timeout", "collided", "goal"]) == 4
    assert _status_exit(["collided", "invalid"]) == 5
    assert _status_exit(["something new"]) == 5  # never mistaken for success


def test_exit_codes_are_documented_in_readme_and_help(capsys):
    text = README.read_text()
    for code, words in ((0, "done"), (3, "timed out"), (4, "collided"), (5, "invalid")):
        assert f"| {code} | " in text
        assert words in text
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    out = capsys.readouterr().out
    assert "examples:" in out
    assert "3  a run timed out" in out
    assert "130 interrupted" in out


@pytest.mark.parametrize(
    "command", ["run", "scenarios", "analyze", "reproduce", "compare", "animate", "sweep", "check"]
)
def test_every_subcommand_help_ends_with_examples(capsys, command):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    out = capsys.readouterr().out
    examples = out.split("examples:\n", 1)[1].split("\n\n", 1)[0].splitlines()
    assert 2 <= len(examples) <= 3
    assert all(line.strip().startswith(f"diffdrive {command}") for line in examples)


def test_strict_json_turns_non_finite_numbers_into_null_with_a_reason():
    data = {"a": math.nan, "b": [1.0, math.inf], "c": {"d": -math.inf}, "e": "nan"}
    parsed = _strict_load(strict_json(data))
    assert parsed["a"] is None
    assert parsed["b"] == [1.0, None]
    assert parsed["c"] == {"d": None}
    assert parsed["e"] == "nan"
    assert parsed["null_reasons"] == {
        "a": "not a finite number (nan)",
        "b[1]": "not a finite number (inf)",
        "c.d": "not a finite number (-inf)",
    }
    # a list of summaries: each one carries its own reasons
    many = _strict_load(strict_json([{"x": math.nan}, {"x": 1.0}]))
    assert many == [{"x": None, "null_reasons": {"x": "not a finite number (nan)"}}, {"x": 1.0}]


def test_json_on_stdout_for_run_check_and_sweep(tmp_path, capsys):
    assert main(["run", "go-to-point", "--json", "--no-plot", "--out", str(tmp_path / "r")]) == 0
    run = _strict_load(capsys.readouterr().out)
    assert run["status"] == "goal"
    assert run == _strict_load((tmp_path / "r" / "summary.json").read_text())
    assert main(["check", "thesis/fig4.16", "--json"]) == 0
    check = _strict_load(capsys.readouterr().out)
    assert check["ok"] is True
    assert check["runs"] == 4  # the figure's sweep of k_s over 0.1, 0.3, 0.5, 0.7
    args = ["sweep", "go-to-point", "--param", "controller.k_s=0.2,0.3", "--json"]
    assert main([*args, "--out", str(tmp_path / "s")]) == 0
    rows = _strict_load(capsys.readouterr().out)
    assert [r["controller.k_s"] for r in rows] == [0.2, 0.3]
    assert all(r["reached_goal"] is True for r in rows)


def test_tables_are_never_cut_when_piped(tmp_path, capsys):
    assert main(["run", "go-to-point", "--no-plot", "--out", str(tmp_path / "t")]) == 0
    out = capsys.readouterr().out
    for heading in ("time_to_goal", "final_distance", "path_length", "odometry_error"):
        assert heading in out
    assert "…" not in out


def test_python_dash_m_diffdrive_is_the_command():
    done = subprocess.run(
        [sys.executable, "-m", "diffdrive", "--version"], capture_output=True, text=True
    )
    assert done.returncode == 0
    assert done.stdout.strip() == f"diffdrive {__version__}"


@pytest.mark.parametrize(("umask", "mode"), [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_outputs_take_the_users_umask(tmp_path, umask, mode):
    old = os.umask(umask)
    try:
        assert main(["check", "go-to-point", "--out", str(tmp_path / "verdict.txt")]) == 0
        assert main(["run", "go-to-point", "--quiet", "--no-plot", "--out", str(tmp_path)]) == 0
    finally:
        os.umask(old)
    for name in ("verdict.txt", "summary.json", "trajectory.csv", "run.json"):
        assert (tmp_path / name).stat().st_mode & 0o777 == mode, name


def test_run_json_records_where_the_folder_came_from(tmp_path):
    out = tmp_path / "p"
    argv = ["run", "go-to-point", "--quiet", "--no-plot", "--out", str(out)]
    assert main([*argv, "--set", "controller.k_s=0.3"]) == 0
    record = _strict_load((out / "run.json").read_text())
    assert record["diffdrive_version"] == __version__
    assert record["command"] == ["diffdrive", *argv, "--set", "controller.k_s=0.3"]
    assert record["overrides"] == ["controller.k_s=0.3"]
    text = (
        resources.files("diffdrive.scenarios")
        .joinpath("packaged/go-to-point.yaml")
        .read_text(encoding="utf-8")
    )
    assert record["source_sha256"] == hashlib.sha256(text.encode()).hexdigest()
    resolved = record["resolved"]
    assert resolved["controller"]["type"] == "cartesian"
    assert resolved["controller"]["k_s"] == 0.3  # the override, not the file's 0.4
    assert resolved["simulation"]["dt"] == 0.001
    assert resolved["robot"]["wheel_radius"] == 0.019
    assert record["seeds"] == [0]
    assert record["platform"]["python"] == sys.version.split()[0]
    assert record["wall_time_s"] > 0
    assert record["files"] == ["run.json", "summary.json", "trajectory.csv"]
    # another override gives another resolved hash; the file's hash stays
    assert main([*argv, "--set", "controller.k_s=0.2"]) == 0
    again = _strict_load((out / "run.json").read_text())
    assert again["resolved_sha256"] != record["resolved_sha256"]
    assert again["source_sha256"] == record["source_sha256"]


def test_a_rerun_removes_its_own_old_files_and_only_those(tmp_path):
    out = tmp_path / "used"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    assert main(["run", "go-to-point", "--quiet", "--out", str(out)]) == 0
    assert (out / "trajectory.png").exists()
    assert main(["run", "go-to-point", "--quiet", "--no-plot", "--out", str(out)]) == 0
    assert not (out / "trajectory.png").exists()  # the --no-plot rerun drops the old figure
    sweep = ["--set", "simulation.duration=20"]
    # k_s = 0.1 needs more than 20 s (a timeout, exit 3); the other three arrive
    assert main(["run", "thesis/fig4.16", "--quiet", "--no-plot", "--out", str(out), *sweep]) == 3
    assert (out / "k_s=0.3" / "summary.json").exists()
    assert main(["run", "go-to-point", "--quiet", "--no-plot", "--out", str(out)]) == 0
    assert not any(p.name.startswith("k_s=") for p in out.iterdir())  # the sweep's folders
    assert (out / "notes.txt").read_text() == "mine\n"
    names = sorted(p.name for p in out.iterdir())
    assert names == ["notes.txt", "run.json", "summary.json", "trajectory.csv"]


def test_a_tampered_run_json_cannot_remove_files_outside_the_folder(tmp_path):
    outside = tmp_path / "precious.txt"
    outside.write_text("keep\n")
    out = tmp_path / "o"
    out.mkdir()
    (out / "run.json").write_text(json.dumps({"files": ["../precious.txt", str(outside)]}))
    assert main(["run", "go-to-point", "--quiet", "--no-plot", "--out", str(out)]) == 0
    assert outside.read_text() == "keep\n"


_SVG = (
    "import sys\nfrom diffdrive.plotting.trajectory import new_figure, save_figure\n"
    "ax = new_figure().add_subplot()\nax.plot([0, 1], [0, 1], label='a')\nax.legend()\n"
    "save_figure(ax.figure, sys.argv[1])\n"
)


def test_svgs_are_byte_identical_across_runs(tmp_path):
    paths = [tmp_path / "a.svg", tmp_path / "b.svg"]
    for path in paths:  # separate processes: ids and dates would differ between them
        subprocess.run([sys.executable, "-c", _SVG, str(path)], check=True)
    a, b = (p.read_bytes() for p in paths)
    assert a == b
    assert b"<dc:date>" not in a


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--param", "controller.k_s=0:1:1000000000"], "count 1,000,000,000 is more than"),
        (
            ["--param", "controller.k_s=0:1:1000", "--param", "controller.k_theta=0:1:1000"],
            "1,000,000 grid points is more than the 100,000",
        ),
        (["--param", "controller.k_s=0.1,0.2", "--scheduler", "not a url"], "HOST:PORT"),
    ],
)
def test_sweep_sizes_and_addresses_are_checked_up_front(tmp_path, capsys, argv, message):
    assert main(["sweep", "go-to-point", *argv, "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err
    assert message in err
    assert err.count("\n") == 1
    assert not (tmp_path / "s").exists()


def test_check_out_with_a_long_legal_file_name(tmp_path):
    out = tmp_path / ("x" * 250)  # 250 bytes: legal; a temporary name around it must stay so
    assert main(["check", "go-to-point", "--out", str(out)]) == 0
    assert out.read_text().startswith("go-to-point: ok")
    assert [p.name for p in tmp_path.iterdir()] == [out.name]  # no temporary left behind

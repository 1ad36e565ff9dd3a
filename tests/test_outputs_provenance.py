"""Every command that writes a folder records where it came from (``run.json``) and replaces
its own earlier output there: a rerun into a used folder never mixes old and new files."""

from __future__ import annotations

import csv
import json
import math
import sys
from pathlib import Path

import pytest

from diffdrive import __version__
from diffdrive.cli import main


def _strict_load(text: str):
    def refuse(name):
        raise AssertionError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def _files(folder: Path) -> list[str]:
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())


def _record(folder: Path, name: str = "run.json") -> dict:
    return _strict_load((folder / name).read_text())


def _provenance_keys(record: dict) -> None:
    """What every record holds, whatever the command."""
    assert record["diffdrive_version"] == __version__
    assert record["platform"]["python"] == sys.version.split()[0]
    assert isinstance(record["wall_time_s"], float)
    assert record["wall_time_s"] >= 0
    assert record["command"][0] == "diffdrive"


def _rows(path: Path) -> list[dict]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


def test_a_sweep_rerun_with_fewer_points_leaves_only_the_new_points(tmp_path):
    out = tmp_path / "s"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    argv = ["sweep", "go-to-point", "--quiet", "--out", str(out)]
    assert main([*argv, "--param", "controller.k_s=0.2,0.3,0.4"]) == 0
    assert len(_rows(out / "sweep.csv")) == 3
    assert main([*argv, "--param", "controller.k_s=0.25,0.35", "--set", "goal=[0.5,0.5]"]) == 0
    rows = _rows(out / "sweep.csv")
    assert [r["controller.k_s"] for r in rows] == ["0.25", "0.35"]
    record = _record(out)
    _provenance_keys(record)
    assert record["axes"] == ["controller.k_s=0.25,0.35"]
    assert record["overrides"] == ["goal=[0.5,0.5]"]
    assert record["resolved"]["goal"] == [0.5, 0.5]  # the --set value, before the axes
    assert record["resolved"]["controller"]["type"] == "cartesian"
    assert record["files"] == ["run.json", "sweep.csv", "sweep.png"]
    assert _files(out) == ["notes.txt", "run.json", "sweep.csv", "sweep.png"]


def test_another_commands_folder_is_refused_before_any_work_then_replaced_with_force(
    tmp_path, capsys
):
    out = tmp_path / "used"
    assert main(["run", "go-to-point", "--quiet", "--no-plot", "--out", str(out)]) == 0
    before = {name: (out / name).read_bytes() for name in _files(out)}
    capsys.readouterr()
    sweep = [
        "sweep",
        "go-to-point",
        "--quiet",
        "--out",
        str(out),
        "--param",
        "controller.k_s=0.3,0.4",
    ]
    assert main(sweep) == 2
    err = capsys.readouterr().err
    assert "holds the output of `diffdrive run`" in err
    assert "--force" in err
    assert err.count("\n") == 1
    assert {name: (out / name).read_bytes() for name in _files(out)} == before  # untouched
    assert main([*sweep, "--force"]) == 0
    assert _files(out) == ["run.json", "sweep.csv", "sweep.png"]  # the run's files are gone
    assert _record(out)["command"][1] == "sweep"
    # and back: a run into the former sweep folder
    run = ["run", "go-to-point", "--quiet", "--no-plot", "--out", str(out)]
    assert main(run) == 2
    assert main([*run, "--force"]) == 0
    assert _files(out) == ["run.json", "summary.json", "trajectory.csv"]


def test_a_multi_run_of_three_then_two_points_leaves_two_run_folders(tmp_path):
    scenario = tmp_path / "three.yaml"
    scenario.write_text(
        "controller: {type: cartesian, k_s: 0.4, k_theta: 0.5}\ngoal: [0.5, 0.0]\n"
        "simulation: {duration: 20}\nsweep: {controller.k_s: [0.3, 0.4, 0.5]}\n"
    )
    out = tmp_path / "m"
    assert main(["run", str(scenario), "--quiet", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == ["k_s=0.3", "k_s=0.4", "k_s=0.5"]
    scenario.write_text(scenario.read_text().replace("[0.3, 0.4, 0.5]", "[0.3, 0.4]"))
    assert main(["run", str(scenario), "--quiet", "--no-plot", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == ["k_s=0.3", "k_s=0.4"]
    assert not (out / "trajectory.png").exists()
    assert _files(out) == sorted(_record(out)["files"])
    assert len(_strict_load((out / "summary.json").read_text())) == 2


@pytest.mark.slow
def test_compare_records_every_run_it_made(tmp_path):
    from diffdrive.behaviours import BEHAVIOURS
    from diffdrive.compare import COMPARE_WORLDS

    out = tmp_path / "c"
    assert main(["run", "go-to-point", "--quiet", "--no-plot", "--out", str(out)]) == 0
    assert main(["compare", "--quiet", "--out", str(out)]) == 2  # a run's folder
    assert main(["compare", "--quiet", "--out", str(out), "--force"]) == 0
    record = _record(out)
    _provenance_keys(record)
    assert record["command"][1] == "compare"
    assert record["files"] == ["compare.csv", "compare.md", "run.json"]
    assert _files(out) == record["files"]  # the run's trajectory and summary are gone
    # one resolved scenario per (world, behaviour), as many as compare.csv has rows
    n = len(COMPARE_WORLDS) * len(BEHAVIOURS)
    assert len(record["resolved"]) == n == len(_rows(out / "compare.csv"))
    assert {r["name"] for r in record["resolved"]} == {
        f"{w}:{b}" for w in COMPARE_WORLDS for b in BEHAVIOURS
    }


def test_animate_records_its_file_beside_it_and_leaves_the_folders_run_alone(tmp_path):
    out = tmp_path / "a"
    assert main(["run", "go-to-point", "--quiet", "--no-plot", "--out", str(out)]) == 0
    run_record = (out / "run.json").read_bytes()
    gif = out / "animation.gif"
    argv = ["animate", "go-to-point", "--quiet", "--out", str(gif), "--max-frames", "5"]
    assert main([*argv, "--set", "controller.k_s=0.3"]) == 0
    record = _record(out, "animation.run.json")
    _provenance_keys(record)
    assert record["files"] == ["animation.gif", "animation.run.json"]
    assert record["resolved"]["controller"]["k_s"] == 0.3
    assert record["max_frames"] == 5
    assert (out / "run.json").read_bytes() == run_record
    assert _files(out) == [
        "animation.gif",
        "animation.run.json",
        "run.json",
        "summary.json",
        "trajectory.csv",
    ]


def _hil_built() -> bool:
    from diffdrive.embedded import hil

    return hil.library_path().is_file() and hil.elf_path("go_to_point").is_file()


@pytest.mark.skipif(not _hil_built(), reason="HIL harness or ELFs not built (make -C hil check)")
def test_hil_records_its_scenario_and_replaces_its_files(tmp_path):
    out = tmp_path / "h"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    assert main(["hil", "go_to_point", "--quiet", "--duration", "0.5", "--out", str(out)]) == 3
    record = _record(out)
    _provenance_keys(record)
    assert record["example"] == "go_to_point"
    assert record["duration_s"] == 0.5
    resolved = record["resolved"]
    assert resolved["robot"]["model"] == "dynamic"  # the default scenario: the thesis robot
    assert resolved["robot"]["wheel_loop"]["type"] == "FirmwarePIConfig"
    assert record["files"] == [
        "firmware_odometry.csv",
        "run.json",
        "summary.json",
        "trajectory.csv",
    ]
    assert _files(out) == sorted(["notes.txt", *record["files"]])
    summary = _strict_load((out / "summary.json").read_text())  # strict JSON as run's
    assert summary["status"] == "timeout"
    assert (
        main(
            ["sweep", "go-to-point", "--quiet", "--out", str(out), "--param", "controller.k_s=0.3"]
        )
        == 2
    )


def _fake_jobs(monkeypatch, results):
    """Replace the reproduction's figure jobs by quick ones writing the given files."""
    from diffdrive.report import build
    from diffdrive.report.jobs import FigureResult, Job

    def job_for(fig, files, measured):
        def func(out: Path) -> FigureResult:
            for name in files:
                (out / name).write_text(f"{fig}\n")
            return FigureResult(id=fig, title=fig, chapter=4, files=files, measured=measured)

        return Job(id=fig, title=fig, chapter=4, func=func)

    registry = {fig: job_for(fig, *spec) for fig, spec in results.items()}
    monkeypatch.setattr(build, "jobs", lambda: registry)


def test_reproduce_results_are_strict_json_with_reasons_and_no_timings(tmp_path, monkeypatch):
    from diffdrive.report.build import reproduce

    measured = {"overshoot": math.nan, "settling": [1.0, math.inf], "fine": 2.5}
    _fake_jobs(monkeypatch, {"figA": (["figA.png"], measured)})
    reproduce(tmp_path / "r", command=["reproduce"])
    text = (tmp_path / "r" / "results.json").read_text()
    data = _strict_load(text)  # raises on NaN / Infinity
    fig = data["figA"]
    assert fig["measured"] == {"overshoot": None, "settling": [1.0, None], "fine": 2.5}
    assert fig["null_reasons"] == {
        "measured.overshoot": "not a finite number (nan)",
        "measured.settling[1]": "not a finite number (inf)",
    }
    assert "seconds" not in fig  # timings are in run.json
    record = _record(tmp_path / "r")
    _provenance_keys(record)
    assert record["files"] == ["figA.png", "index.html", "results.json", "run.json"]
    assert set(record["figures"]) == {"figA"}


def test_reproduce_removes_the_files_of_an_earlier_full_run_only(tmp_path, monkeypatch):
    from diffdrive.report.build import reproduce

    out = tmp_path / "r"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    _fake_jobs(monkeypatch, {"figA": (["figA.png", "figA.csv"], {}), "figB": (["figB.png"], {})})
    reproduce(out)
    # a partial rerun keeps the other figure's files, and lists them again
    reproduce(out, only=["figB"])
    assert _files(out) == [
        "figA.csv",
        "figA.png",
        "figB.png",
        "index.html",
        "notes.txt",
        "results.json",
        "run.json",
    ]
    assert _record(out)["files"] == [n for n in _files(out) if n != "notes.txt"]
    # figure A no longer writes its CSV: a full rerun drops it, and only it
    _fake_jobs(monkeypatch, {"figA": (["figA.png"], {}), "figB": (["figB.png"], {})})
    reproduce(out)
    assert "figA.csv" not in _files(out)
    assert "notes.txt" in _files(out)
    assert _files(out) == sorted([*_record(out)["files"], "notes.txt"])

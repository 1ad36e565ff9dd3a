import json
import subprocess
import sys

import pytest

from diffdrive.cli import main


def test_run_writes_outputs_and_reaches_the_goal(tmp_path, capsys):
    out = tmp_path / "gtp"
    assert main(["run", "go-to-point", "--out", str(out)]) == 0
    for name in ("trajectory.csv", "summary.json", "trajectory.png"):
        assert (out / name).stat().st_size > 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["reached_goal"] is True
    assert summary["collided"] is False
    assert summary["mode_switches"] == 0
    assert len(summary["final_pose"]) == 3
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert header[:9] == ["t", "x", "y", "theta", "x_odom", "y_odom", "theta_odom", "v", "omega"]
    assert "wrote" in capsys.readouterr().out


def test_run_with_set_and_no_plot(tmp_path):
    out = tmp_path / "o"
    assert (
        main(
            [
                "run",
                "go-to-point",
                "--out",
                str(out),
                "--no-plot",
                "--quiet",
                "--set",
                "controller.k_s=0.2",
                "--set",
                "simulation.duration=5",
            ]
        )
        == 3  # a timeout
    )
    assert not (out / "trajectory.png").exists()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["reached_goal"] is False  # 5 s is too short at k_s = 0.2
    assert summary["time_to_goal"] is None


def test_default_out_dir_is_out_slash_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "go-to-point", "--no-plot", "--quiet"]) == 0
    assert (tmp_path / "out" / "go-to-point" / "summary.json").exists()


def test_scenarios_lists_packaged(capsys):
    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert any(line.startswith("go-to-point\t") for line in lines)


def test_check_good_and_bad(tmp_path, capsys):
    assert main(["check", "go-to-point"]) == 0
    assert "ok" in capsys.readouterr().out
    bad = tmp_path / "bad.yaml"
    bad.write_text("controller: {type: cartesian, k_s: 0.4, k_thetta: 0.5}\n")
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err
    assert "controller.k_thetta" in err
    assert "did you mean 'k_theta'" in err


def test_bad_input_exits_2_without_traceback_and_keeps_earlier_outputs(tmp_path):
    out = tmp_path / "keep"
    out.mkdir()
    (out / "summary.json").write_text("earlier")
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "diffdrive.cli",
            "run",
            "go-to-point",
            "--out",
            str(out),
            "--set",
            "simulation.dt=-1",
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "simulation.dt" in proc.stderr
    assert (out / "summary.json").read_text() == "earlier"


@pytest.mark.parametrize(
    "argv",
    [
        ["run"],
        ["frobnicate"],
        ["run", "no-such-scenario"],
        ["run", "go-to-point", "--set", "x"],
        [],
    ],
)
def test_usage_errors_exit_2(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    assert code == 2
    assert "Traceback" not in capsys.readouterr().err


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.startswith("diffdrive ")


def test_console_script_is_installed():
    import shutil

    exe = shutil.which("diffdrive") or str(
        __import__("pathlib").Path(sys.executable).with_name("diffdrive")
    )
    proc = subprocess.run([exe, "--version"], capture_output=True, text=True)
    assert proc.returncode == 0
    assert "diffdrive" in proc.stdout


def test_analyze_json_has_table_4_1(capsys):
    assert main(["analyze", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    rows = data["table_4_1"]
    assert len(rows) == 3
    keys = {
        "g",
        "z",
        "settling_time_s",
        "overshoot_pct",
        "thesis_settling_time_s",
        "thesis_overshoot_pct",
    }
    for row in rows:
        assert keys <= set(row)
    assert [(r["g"], r["z"]) for r in rows] == [(7.5, 1.0), (5.0, 5.0), (9.0, 5.5)]


def test_analyze_text_and_out(tmp_path, capsys):
    assert main(["analyze"]) == 0
    assert "Table 4.1" in capsys.readouterr().out
    out = tmp_path / "a.json"
    assert main(["analyze", "--json", "--out", str(out)]) == 0
    assert "table_4_1" in json.loads(out.read_text())


def test_run_a_sweep_writes_one_folder_per_run(tmp_path):
    out = tmp_path / "sweep"
    assert (
        main(
            [
                "run",
                "thesis/fig4.16",
                "--out",
                str(out),
                "--quiet",
                "--set",
                "simulation.duration=20",
            ]
        )
        == 3  # k_s = 0.1 needs more than 20 s: a timeout, the worst of the four
    )
    summaries = json.loads((out / "summary.json").read_text())
    assert len(summaries) == 4
    for ks in ("0.1", "0.3", "0.5", "0.7"):
        assert (out / f"k_s={ks}" / "trajectory.csv").exists()
    assert (out / "trajectory.png").exists()
    assert main(["check", "thesis/fig4.16"]) == 0


def test_compare_writes_its_tables(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["compare", "--out", str(out)]) == 0
    header = (out / "compare.csv").read_text().splitlines()[0].split(",")
    for col in (
        "world",
        "behaviour",
        "reached_goal",
        "time_to_goal",
        "path_length",
        "min_clearance",
        "collided",
        "mode_switches",
        "heading_reversals",
    ):
        assert col in header
    assert (out / "compare.md").read_text().startswith("|")
    assert "wrote" in capsys.readouterr().out


def test_hil_runs_an_example(tmp_path, capsys):
    # needs the simavr harness and the AVR programs (make test builds them first)
    out = tmp_path / "hil"
    assert main(["hil", "go_to_point", "--out", str(out), "--duration", "25"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["reached_goal"] is True
    assert summary["hil"]["control_step_share"] < 0.10
    assert (out / "firmware_odometry.csv").read_text().startswith("t,x,y,theta")
    assert main(["hil", "go_to_pointt", "--out", str(out)]) == 2
    assert "did you mean 'go_to_point'" in capsys.readouterr().err


def test_animate_writes_a_gif(tmp_path, capsys):
    from PIL import Image

    out = tmp_path / "a.gif"
    assert main(["animate", "go-to-point", "--out", str(out), "--max-frames", "12"]) == 0
    with Image.open(out) as im:
        assert im.n_frames == 12
    assert main(["animate", "go-to-point", "--out", str(tmp_path / "a.avi")]) == 2
    assert ".gif or .mp4" in capsys.readouterr().err


def test_sweep_writes_csv_and_figure(tmp_path, capsys):
    import csv

    out = tmp_path / "sw"
    argv = [
        "sweep",
        "go-to-point",
        "--param",
        "controller.k_s=0.2:0.4:3",
        "--param",
        "controller.k_theta=0.5,1.0",
        "--out",
        str(out),
        "--set",
        "simulation.duration=30",
    ]
    assert main(argv) == 0
    with (out / "sweep.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6
    assert {r["controller.k_s"] for r in rows} == {"0.2", "0.3", "0.4"}
    assert (out / "sweep.png").stat().st_size > 0
    assert main(["sweep", "go-to-point", "--out", str(out)]) == 2
    assert "--param" in capsys.readouterr().err


def test_scenarios_and_check_accept_out(tmp_path):
    assert main(["scenarios", "--out", str(tmp_path / "list.txt")]) == 0
    listing = (tmp_path / "list.txt").read_text().splitlines()
    assert any(line.startswith("thesis/fig5.9\tboundary_following") for line in listing)
    assert main(["check", "go-to-point", "--out", str(tmp_path / "check.txt")]) == 0
    assert (tmp_path / "check.txt").read_text().startswith("go-to-point: ok")

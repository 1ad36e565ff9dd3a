"""``diffdrive run`` / ``animate`` / ``scenarios`` on team files, and the report's figures."""

import json

import pytest

from diffdrive.cli import main
from diffdrive.report.jobs import jobs


def test_run_writes_one_trajectory_per_robot_and_the_team_summary(tmp_path, capsys):
    out = tmp_path / "swap"
    assert main(["run", "team/swap-corners", "--out", str(out), "--quiet"]) == 0
    csvs = sorted(p.name for p in (out / "robots").iterdir())
    assert csvs == ["north-east.csv", "north-west.csv", "south-east.csv", "south-west.csv"]
    header = (out / "robots" / "south-west.csv").read_text().splitlines()[0]
    assert header.startswith("t,x,y,theta")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["all_reached"] is True
    assert summary["contacts"] == 0
    assert summary["first_arrival"] <= summary["last_arrival"]
    assert summary["closest_approach"] > 0.0
    assert set(summary["per_robot"]) == {"south-west", "south-east", "north-east", "north-west"}
    assert (out / "trajectory.png").stat().st_size > 0
    assert capsys.readouterr().out == ""


def test_run_of_a_bad_team_file_names_the_robot_and_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "controller: {type: constant}\n"
        "robots:\n"
        "  - {name: a, start: [0, 0, 0], goal: [1, 0]}\n"
        "  - {name: b, start: [0, 1, 0], goal: [1, 1], controler: {type: orca}}\n"
    )
    assert main(["run", str(bad), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "robots[1] (b).controler: unknown key (did you mean 'controller'?)" in err
    assert "Traceback" not in err


def test_check_validates_a_team_file(tmp_path, capsys):
    assert main(["check", "team/corridor"]) == 0
    assert "team/corridor: ok (team/corridor: 10 robots, orca)" in capsys.readouterr().out
    bad = tmp_path / "bad.yaml"
    bad.write_text("controller: {type: constant}\nrobots:\n  - {name: a, goal: [1, 0]}\n")
    assert main(["check", str(bad)]) == 2
    assert "robots[0] (a).start: missing" in capsys.readouterr().err


def test_animate_draws_a_team(tmp_path):
    gif = tmp_path / "team.gif"
    assert (
        main(
            ["animate", "team/mother-daughters", "--out", str(gif), "--max-frames", "6", "--quiet"]
        )
        == 0
    )
    assert gif.read_bytes()[:6] in (b"GIF87a", b"GIF89a")


def test_scenarios_lists_the_teams(tmp_path):
    listing = tmp_path / "list.txt"
    assert main(["scenarios", "--out", str(listing)]) == 0
    text = listing.read_text()
    for name in ("team/corridor", "team/mother-daughters", "team/swap-corners"):
        assert name in text


@pytest.mark.parametrize("fig", ["fig6.5", "fig6.6", "fig6.7"])
def test_report_team_figures(fig, tmp_path):
    result = jobs()[fig].func(tmp_path)
    assert result.id == fig
    assert (tmp_path / result.files[0]).stat().st_size > 0
    assert result.verdict == "agrees"  # every row meets what is required of it
    assert "as required." in result.explanation
    assert "NOT" not in result.explanation
    json.dumps(result.to_dict())

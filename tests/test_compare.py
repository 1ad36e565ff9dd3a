import csv
from pathlib import Path

import numpy as np
import pytest
import yaml

from diffdrive.behaviours import BEHAVIOURS
from diffdrive.compare import COLUMNS, COMPARE_WORLDS, clutter_world, heading_reversals, run_compare


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    out = tmp_path_factory.mktemp("compare")
    return out, run_compare(out)


def test_compare_writes_every_behaviour_on_every_world(compared):
    out, rows = compared
    with (out / "compare.csv").open() as fh:
        table = list(csv.DictReader(fh))
    assert tuple(table[0].keys()) == COLUMNS
    assert len(table) == len(BEHAVIOURS) * len(COMPARE_WORLDS) == len(rows)
    assert {(r["world"], r["behaviour"]) for r in table} == {
        (w, b) for w in COMPARE_WORLDS for b in BEHAVIOURS
    }
    md = (out / "compare.md").read_text().splitlines()
    assert md[0] == "| " + " | ".join(COLUMNS) + " |"
    assert len(md) == 2 + len(rows)


def test_compare_numbers_are_consistent(compared):
    _, rows = compared
    for r in rows:
        assert (r["time_to_goal"] is not None) == r["reached_goal"]
        assert r["collided"] == (r["status"] == "collided")
        if r["collided"]:
            assert r["min_clearance"] <= 0.0
    row = {(r["world"], r["behaviour"]): r for r in rows}
    # the blind law hits something everywhere; boundary following and bug2 get everywhere
    assert all(row[(w, "go_to_goal")]["collided"] for w in COMPARE_WORLDS)
    assert all(row[(w, "boundary_following")]["reached_goal"] for w in COMPARE_WORLDS)
    assert all(row[(w, "bug2")]["reached_goal"] for w in COMPARE_WORLDS)
    assert not row[("worlds/u_trap", "switching")]["reached_goal"]


def test_heading_reversals_count_sign_changes_outside_the_deadband():
    assert heading_reversals(np.array([0.1, -0.1, 0.1, -0.1])) == 3
    assert heading_reversals(np.array([0.1, 0.04, -0.04, 0.2])) == 0
    assert heading_reversals(np.array([])) == 0


def test_packaged_clutter_world_is_the_generators():
    path = Path(__file__).parents[1] / "src/diffdrive/scenarios/packaged/worlds/clutter.yaml"
    data = yaml.safe_load(path.read_text())
    w = clutter_world(7)
    assert data["obstacles"] == w["obstacles"]
    assert data["bounds"] == w["bounds"]
    assert data["start"] == w["start"]
    assert data["goal"] == w["goal"]

import csv
import json

import numpy as np
import pytest

from diffdrive.sim import Scenario, SimConfig, simulate
from diffdrive.sim.kernel import REC_COLUMNS


@pytest.fixture
def traj(cartesian):
    return simulate(Scenario(cartesian, goal=(0.5, 0.5), sim=SimConfig(duration=20.0)))


def test_arrays_are_read_only(traj):
    with pytest.raises(ValueError, match="read-only"):
        traj.pose[0, 0] = 1.0
    with pytest.raises(AttributeError):
        traj.status = "goal"  # type: ignore[misc]


def test_csv_has_the_required_columns_and_the_data(traj, tmp_path):
    path = traj.to_csv(tmp_path / "sub" / "t.csv")
    with path.open() as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    required = ["t", "x", "y", "theta", "x_odom", "y_odom", "theta_odom", "v", "omega"]
    assert header[: len(required)] == required
    assert tuple(header) == REC_COLUMNS
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (len(traj.time), len(REC_COLUMNS))
    assert np.allclose(data[:, 1:4], traj.pose, rtol=1e-8, atol=1e-9)
    assert not list(tmp_path.glob("sub/.*tmp"))  # no temporary file left behind


def test_npz_round_trip(traj, tmp_path):
    path = traj.to_npz(tmp_path / "t.npz")
    with np.load(path) as z:
        assert np.array_equal(z["data"], traj.to_array())
        assert list(z["columns"]) == list(REC_COLUMNS)
        assert json.loads(str(z["summary"])) == json.loads(json.dumps(traj.summary()))


def test_summary_has_the_required_keys(traj):
    s = traj.summary()
    for key in (
        "reached_goal",
        "final_pose",
        "time_to_goal",
        "path_length",
        "min_clearance",
        "collided",
        "mode_switches",
    ):
        assert key in s
    assert s["reached_goal"] is True
    assert len(s["final_pose"]) == 3
    assert s["min_clearance"] is None  # no obstacles
    assert s["mode_switches"] == 0
    json.dumps(s)  # serialisable


def test_plot_draws_true_and_odometry_paths(traj):
    import matplotlib.pyplot as plt

    fig = traj.plot()
    ax = fig.axes[0]  # the Figure comes back, so that a notebook shows it inline
    labels = [line.get_label() for line in ax.get_lines()]
    assert "true path" in labels
    assert "odometry" in labels
    assert np.allclose(ax.get_lines()[0].get_xydata(), traj.pose[:, :2])
    plt.close("all")


def test_import_does_not_load_pyplot():
    import subprocess
    import sys

    code = (
        "import sys, diffdrive, diffdrive.sim, diffdrive.cli, diffdrive.scenarios; "
        "print('matplotlib.pyplot' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"

"""A Trajectory in a notebook: an HTML summary, and .plot() shows the figure inline.

The second test runs a real Jupyter kernel through nbclient, as a student's notebook would.
"""

import nbformat
import pytest
from nbclient import NotebookClient

from diffdrive.controllers import make_controller
from diffdrive.sim import Scenario, SimConfig, simulate

RUN = (
    "from diffdrive.controllers import make_controller\n"
    "from diffdrive.sim import Scenario, SimConfig, simulate\n"
    "traj = simulate(Scenario(make_controller('cartesian', k_s=0.3, k_theta=0.5),\n"
    "                         goal=(1.0, 0.5), sim=SimConfig(dt=0.01, duration=30.0)))"
)


@pytest.fixture(scope="module")
def traj():
    sc = Scenario(
        make_controller("cartesian", k_s=0.3, k_theta=0.5),
        goal=(1.0, 0.5),
        sim=SimConfig(dt=0.01, duration=30.0),
        name="a <b> run",
    )
    return simulate(sc)


def test_repr_html_is_a_summary_table(traj):
    page = traj._repr_html_()
    assert page.startswith("<table")
    assert "a &lt;b&gt; run" in page  # escaped
    assert "<td style='text-align:left'>goal</td>" in page  # the status
    assert f"{traj.time_to_goal:.4g} s" in page
    assert "least clearance" in page
    assert "—" in page  # no obstacles: no clearance


def test_plot_returns_the_figure(traj):
    from matplotlib.figure import Figure

    fig = traj.plot()
    assert isinstance(fig, Figure)
    assert [line.get_label() for line in fig.axes[0].get_lines()][:2] == ["true path", "odometry"]


def test_a_notebook_shows_the_summary_and_the_figure_inline(tmp_path):
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell(RUN),
        nbformat.v4.new_code_cell("traj"),
        nbformat.v4.new_code_cell("traj.plot()"),
    ]
    NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    ).execute()
    shown, plotted = nb.cells[1].outputs, nb.cells[2].outputs
    assert shown[0]["output_type"] == "execute_result"
    assert "<table class='diffdrive-trajectory'>" in shown[0]["data"]["text/html"]
    # no backend juggling: the returned Figure is drawn as a PNG by the kernel's inline display
    assert plotted[0]["output_type"] == "execute_result"
    assert plotted[0]["data"]["image/png"]

"""Figures 4.3-4.6 and 4.9-4.12 build headless and show the right curves."""

import numpy as np
import pytest

from diffdrive.plotting.analysis_figures import FIGURES


@pytest.mark.parametrize("number", sorted(FIGURES))
def test_figure_builds(number, tmp_path):
    from matplotlib.figure import Figure

    fig = FIGURES[number]()
    assert isinstance(fig, Figure)
    axes = fig.get_axes()
    bode_with_phase = number in {"4.3", "4.9"}
    assert len(axes) == (2 if bode_with_phase else 1)
    for ax in axes:
        assert len(ax.get_lines()) == 3  # three designs or three gains
        for line in ax.get_lines():
            assert np.all(np.isfinite(line.get_ydata()))
    fig.savefig(tmp_path / "f.png")
    assert (tmp_path / "f.png").stat().st_size > 1000


def test_step_figures_end_at_unity():
    for number in ("4.5", "4.11"):
        fig = FIGURES[number]()
        for line in fig.get_axes()[0].get_lines():
            assert line.get_ydata()[-1] == pytest.approx(1.0, abs=0.02)


def test_our_plant_can_be_passed():
    from diffdrive.analysis.inner_loop import our_plant

    fig = FIGURES["4.5"](our_plant())
    ydata = fig.get_axes()[0].get_lines()[0].get_ydata()
    assert ydata.max() > 1.03  # design 1 overshoots on our plant (about 5 %)

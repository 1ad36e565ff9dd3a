"""Trajectory.animate() plays inline in a notebook; the tuner re-simulates on a slider change.

The notebook test runs a real Jupyter kernel through nbclient, as a student's notebook would.
"""

import base64
import math
import re
import shutil
import subprocess
import sys

import nbformat
import pytest
from nbclient import NotebookClient

from diffdrive.controllers import make_controller
from diffdrive.plotting.animate import AnimationError
from diffdrive.robot import Robot
from diffdrive.sim import Scenario, SimConfig, simulate

SETUP = (
    "from diffdrive.controllers import make_controller\n"
    "from diffdrive.sim import Scenario, SimConfig, simulate\n"
    "sc = Scenario(make_controller('cartesian', k_s=0.4, k_theta=1.0), goal=(0.6, 0.3),\n"
    "              sim=SimConfig(dt=0.01, duration=6.0),\n"
    "              obstacles=({'circle': {'center': [0.4, -0.3], 'radius': 0.08}},))\n"
    "traj = simulate(sc)"
)

JS_FRAME = re.compile(r'frames\[(\d+)\] = "data:image/png;base64,')


def _scenario(k_s=0.4, k_theta=1.0):
    # the goal straight ahead: e_theta stays 0 and the law is v = k_s d, so d' = -k_s d
    return Scenario(
        make_controller("cartesian", k_s=k_s, k_theta=k_theta),
        goal=(1.0, 0.0),
        robot=Robot(max_wheel_speed=math.inf),  # the pure exponential: no motor speed limit
        sim=SimConfig(dt=0.01, duration=30.0),
    )


def test_a_notebook_plays_the_animation_inline(tmp_path):
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell(SETUP),
        nbformat.v4.new_code_cell("traj.animate(sc, max_frames=12, size=2.0, dpi=50)"),
        nbformat.v4.new_code_cell(
            "traj.animate(sc, kind='jshtml', max_frames=12, size=2.0, dpi=50)"
        ),
        nbformat.v4.new_code_cell(
            "from diffdrive.interactive import tune\ntune(sc, params=['k_s'])"
        ),
    ]
    NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    ).execute()
    auto, js, tuner = (nb.cells[i].outputs for i in (1, 2, 3))
    assert auto[0]["output_type"] == "execute_result"
    page = auto[0]["data"]["text/html"]
    if shutil.which("ffmpeg"):
        # an H.264 MP4 embedded in an HTML5 video
        found = re.search(r"src='data:video/mp4;base64,([A-Za-z0-9+/=]+)'", page)
        assert page.startswith("<video")
        assert found
        assert base64.b64decode(found.group(1))[4:8] == b"ftyp"
    else:
        assert sorted(int(i) for i in JS_FRAME.findall(page)) == list(range(12))
    # the JavaScript player: the frames 0..11 embedded as PNGs
    assert sorted(int(i) for i in JS_FRAME.findall(js[0]["data"]["text/html"])) == list(range(12))
    # the tuner shows as a widget view
    assert "application/vnd.jupyter.widget-view+json" in tuner[0]["data"]


def test_without_ffmpeg_the_animation_is_the_javascript_player(monkeypatch):
    sc = _scenario()
    traj = simulate(sc)
    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: None)
    anim = traj.animate(sc, max_frames=5, size=1.0, dpi=40)
    assert anim.kind == "jshtml"
    assert anim._repr_html_() == anim.html
    assert sorted(int(i) for i in JS_FRAME.findall(anim.html)) == [0, 1, 2, 3, 4]
    with pytest.raises(AnimationError, match="ffmpeg"):
        traj.animate(sc, kind="video")


def test_animate_refuses_another_scenario_and_bad_options():
    sc = _scenario()
    traj = simulate(sc)
    with pytest.raises(AnimationError, match="goal"):
        traj.animate(sc.replace(goal=(0.5, 0.5)))
    with pytest.raises(AnimationError, match="kind"):
        traj.animate(sc, kind="gif")
    with pytest.raises(AnimationError, match="max_frames"):
        traj.animate(sc, max_frames=0)
    with pytest.raises(AnimationError, match="Scenario"):
        traj.animate("go-to-point")


def test_the_tuner_resimulates_on_a_slider_change():
    pytest.importorskip("ipywidgets", reason="the notebook extra is part of the test extra")
    from diffdrive.interactive import tune

    tuner = tune(_scenario(k_s=0.4))
    assert {"k_s", "k_theta", "v_max", "stop_radius"} <= set(tuner.controls)
    ks = tuner.controls["k_s"]
    # declared k_s > 0 without an upper bound, default 0.4: the slider spans (0, 5 * 0.4]
    assert 0.0 < ks.min < 0.05
    assert ks.max == pytest.approx(2.0)
    assert ks.description == "k_s [1/s]"
    # d(t) = d0 exp(-k_s t) reaches the tolerance r at t = ln(d0 / r) / k_s; the wheel lag adds
    # a little: ln(1 / 0.01) / 0.4 = 11.51 s, and half of it at k_s = 0.8
    before = tuner.trajectory.time_to_goal
    assert before == pytest.approx(math.log(100) / 0.4, rel=0.03)
    ks.value = 0.8
    after = tuner.trajectory.time_to_goal
    assert after == pytest.approx(math.log(100) / 0.8, rel=0.03)
    assert tuner.scenario.controller.config.k_s == 0.8
    # the same run as one built by hand
    direct = simulate(_scenario(k_s=0.8))
    assert tuner.trajectory.final_pose == direct.final_pose
    assert tuner.message == ""
    # v_max is "no limit" (inf) by default: its slider is off until the switch is cleared
    vmax = tuner.controls["v_max"]
    vmax.value = 0.1
    assert tuner.scenario.controller.config.v_max == math.inf
    vmax._no_limit.value = False
    assert tuner.scenario.controller.config.v_max == pytest.approx(0.1)
    # at 0.1 m/s until k_s d = v_max (d = 0.125 m): 0.875 / 0.1 = 8.75 s, then the exponential
    # tail ln(0.125 / 0.01) / 0.8 = 3.16 s
    assert tuner.trajectory.time_to_goal == pytest.approx(8.75 + math.log(12.5) / 0.8, rel=0.05)
    # k_theta <= k_s: the law's warning (eq 4.33) is shown, the run still made
    tuner.controls["k_theta"].value = 0.5
    assert "4.33" in tuner.message
    assert tuner.scenario.controller.config.k_theta == 0.5


def test_tuner_errors():
    pytest.importorskip("ipywidgets", reason="the notebook extra is part of the test extra")
    from diffdrive.interactive import tune
    from diffdrive.params import ParameterError

    with pytest.raises(ParameterError, match="did you mean 'k_s'"):
        tune(_scenario(), params=["k_ss"])
    with pytest.raises(ParameterError, match="registered law"):
        tune(Scenario(lambda t, pose, goal: (0.1, 0.0)))
    with pytest.raises(ParameterError, match="Scenario"):
        tune(42)


def test_importing_diffdrive_does_not_import_ipywidgets():
    code = (
        "import sys, diffdrive, diffdrive.sim, diffdrive.interactive\n"
        "assert 'ipywidgets' not in sys.modules, 'ipywidgets imported'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)

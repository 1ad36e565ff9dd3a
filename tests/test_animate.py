"""Animations: GIF frames through Pillow, the MP4 path without ffmpeg, bad suffixes."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from PIL import Image

from diffdrive.controllers import make_controller
from diffdrive.plotting.animate import (
    AnimationError,
    _beams,
    animate,
    frame_indices,
    mode_labels,
)
from diffdrive.scenarios import ScenarioError
from diffdrive.sensors import Nearest, Ring, Ultrasonic
from diffdrive.sim import Scenario, SimConfig
from diffdrive.world import World

SCENARIO = """\
name: corridor
start: [0.0, 0.0, 0.0]
goal: [0.6, 0.3]
controller: {type: cartesian, k_s: 0.4, k_theta: 1.0}
simulation: {dt: 0.01, duration: 6.0}
obstacles:
  - {segment: [[-0.2, 0.6], [0.9, 0.6]]}
  - {circle: {center: [0.4, -0.3], radius: 0.08}}
sensors:
  - {type: ring, count: 4, radius: 0.05, sensor: {type: ultrasonic, max_range: 1.0}}
  - {type: nearest, max_range: 0.5}
"""


@pytest.fixture
def scenario_file(tmp_path):
    path = tmp_path / "corridor.yaml"
    path.write_text(SCENARIO, encoding="utf-8")
    return path


def _frames(path):
    with Image.open(path) as im:
        assert im.format == "GIF"
        return im.n_frames, im.size


def test_gif_has_max_frames_frames(scenario_file, tmp_path):
    # 6 s recorded every 0.01 s: 601 samples, so the animation is subsampled to 40 frames
    out = animate(scenario_file, tmp_path / "run.gif", max_frames=40, size=2.0, dpi=50)
    assert out == tmp_path / "run.gif"
    assert _frames(out) == (40, (100, 100))


def test_gif_has_every_sample_when_fewer_than_max_frames(tmp_path):
    sc = Scenario(
        make_controller("cartesian", k_s=0.4, k_theta=0.5),
        goal=(0.3, 0.2),
        sim=SimConfig(dt=0.01, duration=0.25, record_dt=0.05),
    )
    out = animate(sc, tmp_path / "short.gif", max_frames=300, size=2.0, dpi=40)
    # rows at t = 0, 0.05, ..., 0.25: six samples, so six frames
    assert _frames(out)[0] == 6


def test_packaged_name_and_sweep_takes_first_run(tmp_path):
    # thesis/fig4.16 is a sweep of four runs; an override of its swept key leaves one
    out = animate(
        "thesis/fig4.16",
        tmp_path / "fig.gif",
        max_frames=5,
        size=2.0,
        dpi=40,
        overrides=["simulation.duration=2.0"],
    )
    assert _frames(out)[0] == 5


def test_mp4_without_ffmpeg_is_a_clear_error(scenario_file, tmp_path, monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: None)
    with pytest.raises(AnimationError, match="ffmpeg") as info:
        animate(scenario_file, tmp_path / "run.mp4")
    message = str(info.value)
    assert "apt-get install ffmpeg" in message
    assert ".gif" in message
    assert not (tmp_path / "run.mp4").exists()


def test_mp4_with_ffmpeg(scenario_file, tmp_path):
    out = animate(scenario_file, tmp_path / "run.mp4", max_frames=10, size=2.0, dpi=50)
    data = out.read_bytes()
    assert data[4:8] == b"ftyp"  # an MP4 container


@pytest.mark.parametrize("name", ["run.png", "run.avi", "run"])
def test_bad_suffix_is_an_error_before_running(scenario_file, tmp_path, name):
    with pytest.raises(AnimationError, match=r"\.gif or \.mp4"):
        animate(scenario_file, tmp_path / name)
    assert not (tmp_path / name).exists()


def test_errors_are_caught_by_the_cli_handler(tmp_path):
    # the CLI reports ParameterError/ScenarioError as one line; AnimationError is the former
    from diffdrive.params import ParameterError

    assert issubclass(AnimationError, ParameterError)
    with pytest.raises(ScenarioError):
        animate("no-such-scenario", tmp_path / "x.gif")


def test_bad_arguments(scenario_file, tmp_path):
    with pytest.raises(AnimationError, match="max_frames"):
        animate(scenario_file, tmp_path / "a.gif", max_frames=0)
    with pytest.raises(AnimationError, match="fps"):
        animate(scenario_file, tmp_path / "a.gif", fps=0)
    sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5))
    with pytest.raises(AnimationError, match="overrides"):
        animate(sc, tmp_path / "a.gif", overrides=["controller.k_s=0.3"])


def test_frame_indices():
    assert frame_indices(601, 40).tolist()[:3] == [0, 15, 31]
    idx = frame_indices(601, 40)
    assert len(idx) == 40
    assert idx[0] == 0
    assert idx[-1] == 600
    assert np.all(np.diff(idx) > 0)
    assert frame_indices(5, 300).tolist() == [0, 1, 2, 3, 4]
    assert frame_indices(5, 1).tolist() == [0]


def test_mode_labels_use_names_when_known():
    ctrl = make_controller("cartesian", k_s=0.4, k_theta=0.5)
    assert mode_labels(ctrl, [0, 3]) == ["mode 0", "mode 3"]
    assert mode_labels(ctrl, [0, 1], names=("go", "avoid")) == ["go", "avoid"]
    assert mode_labels(ctrl, [0, 5], names=("go", "avoid")) == ["go", "mode 5"]


def test_beams_end_at_the_reading():
    world = World.from_spec([{"segment": [[1.0, -1.0], [1.0, 1.0]]}])
    ring = Ring(Ultrasonic(), count=2, radius=0.05)  # forward and backward
    sensors = (ring, Nearest(max_range=2.0))
    pose = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, np.pi / 2]])
    ranges = np.array([[0.95, np.inf, 1.0], [0.5, 0.25, 1.0]])
    segs, hit = _beams(pose, ranges, sensors, world)
    assert segs.shape == (2, 3, 2, 2)
    assert hit.tolist() == [[True, False, True], [True, True, True]]
    # forward sensor at (0.05, 0) facing +x, reading 0.95: ends on the wall at x = 1
    np.testing.assert_allclose(segs[0, 0], [[0.05, 0.0], [1.0, 0.0]], atol=1e-12)
    # turned to face +y: the forward mount is at (0, 0.05) and its beam points up
    np.testing.assert_allclose(segs[1, 0], [[0.0, 0.05], [0.0, 0.55]], atol=1e-12)
    np.testing.assert_allclose(segs[1, 1], [[0.0, -0.05], [0.0, -0.3]], atol=1e-12)
    # the nearest-point sensor's beam ends at the nearest wall point
    np.testing.assert_allclose(segs[0, 2, 1], [1.0, 0.0], atol=1e-12)


def test_no_beams_without_sensors():
    world = World.from_spec([])
    segs, hit = _beams(np.zeros((3, 3)), np.zeros((3, 0)), (), world)
    assert segs.shape == (3, 0, 2, 2)
    assert hit.shape == (3, 0)


@pytest.mark.parametrize(
    ("size", "dpi", "pixels"), [(2.5, 75, 188), (1.0, 99, 100), (2.0, 50, 100)]
)
def test_frame_size_is_even(tmp_path, size, dpi, pixels):
    sc = Scenario(
        make_controller("cartesian", k_s=0.4, k_theta=0.5),
        goal=(0.3, 0.2),
        sim=SimConfig(dt=0.01, duration=0.1, record_dt=0.05),
    )
    out = animate(sc, tmp_path / "s.gif", size=size, dpi=dpi)
    assert _frames(out)[1] == (pixels, pixels)


def test_writes_into_a_new_folder_and_leaves_no_partial_file(tmp_path):
    sc = Scenario(
        make_controller("cartesian", k_s=0.4, k_theta=0.5),
        goal=(0.3, 0.2),
        sim=SimConfig(dt=0.01, duration=0.1, record_dt=0.05),
    )
    out = animate(sc, tmp_path / "deep" / "er" / "s.gif", size=1.0, dpi=40)
    assert out.exists()
    assert sorted(p.name for p in out.parent.iterdir()) == ["s.gif"]


def test_mode_labels_from_the_registered_spec(monkeypatch):
    import types

    import diffdrive.controllers as controllers

    specs = {"switcher": types.SimpleNamespace(modes=("go to goal", "follow"))}
    monkeypatch.setattr(controllers, "registered", lambda: specs)
    ctrl = types.SimpleNamespace(spec=types.SimpleNamespace(name="switcher"))
    assert mode_labels(ctrl, [1, 0, 2]) == ["follow", "go to goal", "mode 2"]
    specs["switcher"] = types.SimpleNamespace(modes={3: "avoid"})
    assert mode_labels(ctrl, [3, 0]) == ["avoid", "mode 0"]

"""Animations of one run: the robot moving through its world, as a GIF or an MP4.

Each frame shows the obstacles, the path driven so far, the robot (a body disc of its
footprint radius, the two wheels at ``±wheel_separation / 2`` and a heading line), every
range sensor's beam from its mount to the point it reads (no beam while it reads nothing),
the controller's current mode as the body's colour, and the time. With a pose filter
(:mod:`diffdrive.estimation`) it also shows the beacons, rays to those in the sensor's view,
and the filter's estimate with its 95 % covariance ellipse. Frames are samples of
the recorded trajectory, evenly spaced, at most ``max_frames`` of them.

GIFs are written through Pillow, MP4s through ffmpeg (when it is installed). Figures are
plain :class:`matplotlib.figure.Figure` objects on the Agg canvas: no pyplot, no display.
"""

from __future__ import annotations

import math
import os
import shutil
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..files import atomic_target
from ..params import ParameterError

__all__ = ["ANIMATION_SUFFIXES", "AnimationError", "animate", "frame_indices", "mode_labels"]

#: Output formats by file suffix.
ANIMATION_SUFFIXES = (".gif", ".mp4")

_FFMPEG_HINT = (
    "ffmpeg is not installed (not found on PATH), so an .mp4 cannot be written; install it "
    "(Debian/Ubuntu: apt-get install ffmpeg; macOS: brew install ffmpeg) or write a .gif "
    "instead, which needs only Pillow"
)


class AnimationError(ParameterError):
    """An animation cannot be written as asked (its format, or a missing tool)."""


def frame_indices(n_samples: int, max_frames: int) -> NDArray[np.int64]:
    """Indices of at most ``max_frames`` evenly spaced samples of ``n_samples``.

    The first and last samples are always included; every sample when there are no more
    than ``max_frames``.

    Examples
    --------
    >>> frame_indices(10, 4).tolist()
    [0, 3, 6, 9]
    >>> frame_indices(3, 300).tolist()
    [0, 1, 2]
    """
    if isinstance(max_frames, bool) or not isinstance(max_frames, int) or max_frames < 1:
        raise AnimationError(f"max_frames must be a whole number >= 1, got {max_frames!r}")
    if n_samples <= 0:
        return np.zeros(0, dtype=np.int64)
    count = min(n_samples, max_frames)
    if count == 1:
        return np.zeros(1, dtype=np.int64)
    # spacing >= 1, so the rounded indices are distinct
    return np.unique(np.round(np.linspace(0, n_samples - 1, count)).astype(np.int64))


def mode_labels(controller: Any, codes: Sequence[int], names: Sequence[str] = ()) -> list[str]:
    """A label per mode code: the controller's mode name where known, else ``mode N``.

    Names come from ``names`` (a trajectory's ``mode_names``) or else from a ``modes``
    attribute of the controller's registered spec (a sequence indexed by code, or a mapping
    code -> name).

    Examples
    --------
    >>> mode_labels(None, [0, 2])
    ['mode 0', 'mode 2']
    >>> mode_labels(None, [0, 1], names=("go to goal", "avoid"))
    ['go to goal', 'avoid']
    """
    table: Any = tuple(names) or None
    if table is None:
        spec = getattr(controller, "spec", None)
        name = getattr(spec, "name", None)
        if name is not None:
            from ..controllers import registered

            table = getattr(registered().get(name), "modes", None)
    out = []
    for code in codes:
        label = None
        if isinstance(table, Mapping):
            label = table.get(code)
        elif isinstance(table, Sequence) and not isinstance(table, str) and 0 <= code < len(table):
            label = table[code]
        out.append(str(label) if label else f"mode {code}")
    return out


def _writer(path: Path, fps: int) -> Any:
    """The matplotlib movie writer for ``path``'s suffix, checked before anything runs."""
    from matplotlib import animation

    suffix = path.suffix.lower()
    if suffix == ".gif":
        return _gif_writer(fps)
    if suffix == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise AnimationError(_FFMPEG_HINT)
        return animation.FFMpegWriter(fps=fps, codec="h264", extra_args=["-pix_fmt", "yuv420p"])
    got = f"{suffix!r}" if suffix else "no suffix"
    raise AnimationError(
        f"{path}: cannot write an animation with {got}; use "
        f"{' or '.join(ANIMATION_SUFFIXES)} (e.g. run.gif)"
    )


def _gif_writer(fps: int) -> Any:
    """A Pillow GIF writer that gives every frame one shared palette.

    Pillow's own conversion quantises each RGBA frame separately, which is slow and makes
    large files; the frames here share their colours, so one palette, taken from a mosaic of
    sample frames, fits all of them.
    """
    from matplotlib import animation
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    class SharedPaletteGif(animation.PillowWriter):
        def setup(self, fig: Any, outfile: Any, dpi: float | None = None) -> None:
            super().setup(fig, outfile, dpi=dpi)
            self.rgb_frames: list[Any] = []

        def grab_frame(self, **savefig_kwargs: Any) -> None:
            # the figure's own Agg canvas at its own dpi (frames are saved at fig.dpi)
            canvas = self.fig.canvas
            assert isinstance(canvas, FigureCanvasAgg)
            canvas.draw()
            rgba = np.asarray(canvas.buffer_rgba())
            self.rgb_frames.append(Image.fromarray(rgba[..., :3].copy(), "RGB"))

        def finish(self) -> None:
            frames = self.rgb_frames
            sample = frames[:: max(1, len(frames) // 12)]
            width, height = sample[0].size
            mosaic = Image.new("RGB", (width, height * len(sample)))
            for k, frame in enumerate(sample):
                mosaic.paste(frame, (0, k * height))
            palette = mosaic.quantize(colors=255, method=Image.Quantize.FASTOCTREE)
            indexed = [f.quantize(palette=palette, dither=Image.Dither.NONE) for f in frames]
            indexed[0].save(
                self.outfile,
                save_all=True,
                append_images=indexed[1:],
                duration=round(1000 / self.fps),
                loop=0,
            )

    return SharedPaletteGif(fps=fps)


def _flat_sensors(sensors: Sequence[Any]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Mount poses ``(k, 3)`` of the sensors in range-column order, and which are nearest."""
    from ..sensors import Nearest, Ring

    mounts: list[Sequence[float]] = []
    nearest: list[bool] = []
    for s in sensors:
        members = s.sensors() if isinstance(s, Ring) else (s,)
        for m in members:
            mounts.append(tuple(m.mount))
            nearest.append(isinstance(m, Nearest))
    return np.array(mounts, dtype=float).reshape(-1, 3), np.array(nearest, dtype=bool)


def _beams(
    pose: NDArray[np.float64],
    ranges: NDArray[np.float64] | None,
    sensors: Sequence[Any],
    world: Any,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Beam segments ``(m, k, 2, 2)`` (mount origin to hit point) and where there is a hit.

    A directional sensor's hit is along its axis at the reading; the nearest-point sensor's
    is the obstacle point nearest to its origin.
    """
    from ..world import nearest_point

    mounts, nearest = _flat_sensors(sensors)
    m, k = len(pose), len(mounts)
    if ranges is None or ranges.shape[1] != k or k == 0:
        return np.zeros((m, 0, 2, 2)), np.zeros((m, 0), dtype=bool)
    c, s = np.cos(pose[:, 2:3]), np.sin(pose[:, 2:3])
    ox = pose[:, 0:1] + c * mounts[:, 0] - s * mounts[:, 1]
    oy = pose[:, 1:2] + s * mounts[:, 0] + c * mounts[:, 1]
    heading = pose[:, 2:3] + mounts[:, 2]
    hit = np.isfinite(ranges)
    r = np.where(hit, ranges, 0.0)
    ex, ey = ox + r * np.cos(heading), oy + r * np.sin(heading)
    if nearest.any():
        pts = nearest_point(world, np.stack([ox[:, nearest], oy[:, nearest]], axis=-1))
        ex[:, nearest], ey[:, nearest] = pts[..., 0], pts[..., 1]
        hit[:, nearest] &= np.all(np.isfinite(pts), axis=-1)
    segs = np.stack([np.stack([ox, oy], -1), np.stack([ex, ey], -1)], axis=2)
    return segs, hit


def _limits(
    traj: Any, world: Any, radius: float
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Square-ish axis limits around the path, the goal and the obstacles."""
    xs = [traj.pose[:, 0], [traj.goal[0]]]
    ys = [traj.pose[:, 1], [traj.goal[1]]]
    a = world.arrays
    if a.segments.shape[0]:
        xs += [a.segments[:, 0], a.segments[:, 2]]
        ys += [a.segments[:, 1], a.segments[:, 3]]
    if a.poly_vertices.shape[0]:
        xs.append(a.poly_vertices[:, 0])
        ys.append(a.poly_vertices[:, 1])
    if a.circles.shape[0]:
        xs += [a.circles[:, 0] - a.circles[:, 2], a.circles[:, 0] + a.circles[:, 2]]
        ys += [a.circles[:, 1] - a.circles[:, 2], a.circles[:, 1] + a.circles[:, 2]]
    x = np.concatenate([np.ravel(v) for v in xs])
    y = np.concatenate([np.ravel(v) for v in ys])
    x, y = x[np.isfinite(x)], y[np.isfinite(y)]
    span = max(float(np.ptp(x)), float(np.ptp(y)), 4.0 * radius)
    pad = max(2.0 * radius, 0.06 * span)
    cx, cy = 0.5 * (x.min() + x.max()), 0.5 * (y.min() + y.max())
    half = 0.5 * span + pad
    return (cx - half, cx + half), (cy - half, cy + half)


def _wheel_corners(
    pose: NDArray[np.float64], wheel_radius: float, separation: float
) -> list[NDArray[np.float64]]:
    """The two wheels' rectangles ``(4, 2)``, left then right, at ``pose``."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    half_len, half_w = wheel_radius, 0.2 * wheel_radius
    local = np.array(
        [[-half_len, -half_w], [half_len, -half_w], [half_len, half_w], [-half_len, half_w]]
    )
    out = []
    for side in (0.5 * separation, -0.5 * separation):
        px, py = local[:, 0], local[:, 1] + side
        out.append(np.stack([x + c * px - s * py, y + s * px + c * py], axis=-1))
    return out


def animate(
    scenario_or_name: Any,
    out_path: str | os.PathLike[str],
    *,
    fps: int = 20,
    max_frames: int = 300,
    overrides: Sequence[str] | None = None,
    size: float = 4.0,
    dpi: int = 80,
) -> Path:
    """Run a scenario and write its animation.

    Parameters
    ----------
    scenario_or_name : Scenario or str or path
        A :class:`~diffdrive.sim.Scenario`, or a scenario file or packaged name (a sweep
        animates its first run).
    out_path : str or path
        ``.gif`` (through Pillow) or ``.mp4`` (through ffmpeg, which must be on ``PATH``).
    fps : int
        Frames per second of the output.
    max_frames : int
        At most this many frames, evenly spaced over the recorded samples.
    overrides : sequence of str, optional
        ``key.path=value`` settings for a named scenario (as ``diffdrive run --set``).
    size : float
        Width and height of the frame [in].
    dpi : int
        Pixels per inch of the frame.

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    AnimationError
        For a suffix other than ``.gif``/``.mp4``, an ``.mp4`` without ffmpeg, or overrides
        given with a Scenario object (checked before the run).
    ScenarioError
        For an unknown scenario name or an invalid file or override.
    """
    from ..sim import Scenario, simulate

    path = Path(out_path)
    if isinstance(fps, bool) or not isinstance(fps, int) or fps < 1:
        raise AnimationError(f"fps must be a whole number >= 1, got {fps!r}")
    if not (size > 0 and dpi > 0):
        raise AnimationError(f"size and dpi must be positive, got {size!r} and {dpi!r}")
    frame_indices(1, max_frames)  # validates max_frames
    writer = _writer(path, fps)
    if isinstance(scenario_or_name, Scenario):
        if overrides:
            raise AnimationError("overrides apply to a scenario name or file, not a Scenario")
        scenario = scenario_or_name
    else:
        scenario = _first_run(str(scenario_or_name), list(overrides or []))
    traj = simulate(scenario, record=True)
    # written beside the target and renamed: an interrupted run leaves no half-written file
    with atomic_target(path) as tmp:
        _render(scenario, traj, tmp, writer, max_frames, size, dpi)
    return path


def _first_run(name: str, overrides: list[str]) -> Any:
    """The scenario of a file or packaged name; a sweep's first run (only it is built)."""
    from ..scenarios import expand_sweep, parse_scenario, resolve_scenario
    from ..scenarios.loader import _read_yaml

    source, text = resolve_scenario(name)
    variants = expand_sweep(_read_yaml(text, source), source, overrides)
    return parse_scenario(variants[0], source)


def _freeze_background(fig: Any, ax: Any, moving: Sequence[Any]) -> None:
    """Draw everything that does not move once, as a picture behind the moving artists.

    Each frame then draws one image and a handful of artists instead of the axes, ticks,
    labels and obstacles again (several times faster).
    """
    for artist in moving:
        artist.set_visible(False)
    fig.canvas.draw()
    background = np.asarray(fig.canvas.buffer_rgba()).copy()
    keep = {id(a) for a in moving}
    for artist in (*ax.lines, *ax.collections, *ax.patches, *ax.texts, *fig.texts):
        if id(artist) not in keep:
            artist.set_visible(False)
    if ax.get_legend() is not None:
        ax.get_legend().set_visible(False)
    ax.set_axis_off()
    fig.patch.set_visible(False)
    fig.figimage(background, origin="upper", zorder=-1)
    for artist in moving:
        artist.set_visible(True)


def _render(
    scenario: Any, traj: Any, path: Path, writer: Any, max_frames: int, size: float, dpi: int
) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import LineCollection
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Polygon

    from .trajectory import draw_world

    robot, world = scenario.robot, scenario.world
    radius = robot.footprint_radius
    idx = frame_indices(len(traj.time), max_frames)
    pose = traj.pose[idx]
    ranges = None if traj.ranges is None else traj.ranges[idx]
    segs, hit = _beams(pose, ranges, scenario.sensors, world)
    modes = np.round(traj.mode[idx]).astype(np.int64)
    codes = sorted({int(c) for c in modes})
    labels = dict(zip(codes, mode_labels(scenario.controller, codes, traj.mode_names), strict=True))
    colours = {c: f"C{c % 10}" for c in codes}

    # an even pixel count: H.264 needs one, and the writer would otherwise resize the figure
    pixels = 2 * math.ceil(size * dpi / 2)
    side = pixels / dpi
    if side * dpi < pixels:  # the canvas truncates its size to whole pixels
        side = math.nextafter(side, math.inf)
    fig = Figure(figsize=(side, side), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.16, 0.12, 0.8, 0.76))
    (x0, x1), (y0, y1) = _limits(traj, world, radius)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)
    fig.text(0.5, 0.99, scenario.name, ha="center", va="top", fontsize="medium")
    draw_world(ax, world)
    ax.plot(traj.goal[0], traj.goal[1], "*", color="C3", ms=10, zorder=3)
    (path_line,) = ax.plot([], [], color="0.4", lw=1.0, zorder=2)
    beams = LineCollection([], colors="C1", linewidths=0.8, alpha=0.8, zorder=4)
    ax.add_collection(beams)
    (hits,) = ax.plot([], [], "o", color="C1", ms=2.5, zorder=4)
    body = Circle((0.0, 0.0), radius, alpha=0.55, ec="k", lw=0.8, zorder=5)
    ax.add_patch(body)
    wheels = [Polygon(np.zeros((4, 2)), closed=True, fc="k", zorder=6) for _ in range(2)]
    for w in wheels:
        ax.add_patch(w)
    (heading,) = ax.plot([], [], color="k", lw=1.2, zorder=7)
    clock = ax.text(0.0, 1.015, "", transform=ax.transAxes, va="bottom", fontsize="small")
    if len(codes) > 1 or any(not labels[c].startswith("mode ") for c in codes):
        handles = [
            Line2D([], [], marker="o", ls="", color=colours[c], label=labels[c]) for c in codes
        ]
        ax.legend(handles=handles, loc="lower right", fontsize="x-small", framealpha=0.7)
    estimation_artists, update_estimation = _estimation_layer(ax, scenario, traj, idx)
    moving = [path_line, beams, hits, body, *wheels, heading, clock, *estimation_artists]
    _freeze_background(fig, ax, moving)

    # enough decimals that consecutive frames never show the same time (GIF writers
    # merge identical frames)
    step = float(np.min(np.diff(traj.time[idx]))) if len(idx) > 1 else 1.0
    decimals = min(6, max(2, math.ceil(-math.log10(step)) + 1 if step > 0 else 6))
    with writer.saving(fig, str(path), fig.dpi):
        for f, i in enumerate(idx):
            x, y, th = pose[f]
            path_line.set_data(traj.pose[: i + 1, 0], traj.pose[: i + 1, 1])
            body.center = (x, y)
            body.set_facecolor(colours[int(modes[f])])
            for w, corners in zip(
                wheels,
                _wheel_corners(pose[f], robot.wheel_radius, robot.wheel_separation),
                strict=True,
            ):
                w.set_xy(corners)
            heading.set_data(
                [x, x + 1.4 * radius * math.cos(th)], [y, y + 1.4 * radius * math.sin(th)]
            )
            live = segs[f][hit[f]]
            beams.set_segments(list(live))
            hits.set_data(live[:, 1, 0], live[:, 1, 1])
            mode = labels[int(modes[f])]
            clock.set_text(f"t = {traj.time[i]:.{decimals}f} s   {mode}")
            update_estimation(f, i)
            writer.grab_frame()


def _estimation_layer(ax: Any, scenario: Any, traj: Any, idx: Any) -> tuple[list[Any], Any]:
    """Beacons, rays to those in view, the estimate and its 95 % ellipse (with a filter).

    Returns the moving artists and a function ``update(frame, sample)``; nothing (and a
    no-op) without a filter.
    """
    est = getattr(scenario, "estimation", None)
    if est is None or traj.estimate is None:
        return [], lambda f, i: None
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Ellipse

    from .estimation import covariance_ellipse

    b = est.beacons.array
    sensor = est.sensor
    ax.scatter(b[:, 0], b[:, 1], marker="^", s=40, color="C2", zorder=3)
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    ax.set_xlim(min(x0, b[:, 0].min() - 0.1), max(x1, b[:, 0].max() + 0.1))
    ax.set_ylim(min(y0, b[:, 1].min() - 0.1), max(y1, b[:, 1].max() + 0.1))
    rays = LineCollection([], colors="C2", linewidths=0.6, alpha=0.6, zorder=3)
    ax.add_collection(rays)
    ellipse = Ellipse((0.0, 0.0), 0.0, 0.0, fill=False, color="C0", lw=1.0, zorder=8)
    ax.add_patch(ellipse)
    (dot,) = ax.plot([], [], "+", color="C0", ms=8, zorder=8)

    def update(f: int, i: int) -> None:
        x, y, th = traj.pose[i]
        d = b - (x, y)
        rng = np.hypot(d[:, 0], d[:, 1])
        bearing = np.angle(np.exp(1j * (np.arctan2(d[:, 1], d[:, 0]) - th)))
        seen = (rng <= sensor.max_range) & (np.abs(bearing) <= 0.5 * sensor.fov)
        rays.set_segments([np.array([(x, y), tuple(q)]) for q in b[seen]])
        ex, ey = traj.estimate[i, :2]
        w, h, a = covariance_ellipse(traj.covariance[i])
        ellipse.center = (ex, ey)
        ellipse.width, ellipse.height, ellipse.angle = w, h, a
        dot.set_data([ex], [ey])

    return [rays, ellipse, dot], update

"""Parameter sweeps: a grid of one scenario's variants, run as a batch or on a Dask cluster.

A sweep takes a scenario (a file or packaged name) and one or more ``--param`` axes such as
``controller.k_s=0.1:0.7:4`` (four values from 0.1 to 0.7 inclusive) or
``controller.k_theta=0.5,1.0`` (a list). The grid is the cartesian product of the axes, in
the order given; each point is the scenario with those values set as overrides (the same
key paths as ``diffdrive run --set``). A ``sweep:`` already in the scenario file adds its
keys as further axes unless a ``--param`` names them.

Locally the whole grid is one compiled batch (:func:`~diffdrive.sim.simulate_batch`). With a
``scheduler`` the grid is cut into chunks, each run as a batch in a Dask worker; the worker
rebuilds its scenarios from the scenario text and the overrides, so only plain data travels.
Batch results equal single runs bit for bit, so both give the same ``sweep.csv``.

Examples
--------
>>> parse_param("controller.k_s=0.1:0.7:4")
('controller.k_s', (0.1, 0.3, 0.5, 0.7))
>>> parse_param("simulation.seed=0,1,2")
('simulation.seed', (0, 1, 2))
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import math
import os
import threading
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .scenarios import ScenarioError, expand_sweep, parse_scenario, resolve_scenario
from .scenarios.loader import MAX_SWEEP_RUNS, _read_yaml, parse_value

__all__ = ["CSV_RESULT_COLUMNS", "SweepError", "build_grid", "parse_param", "run_sweep"]

#: The result columns of ``sweep.csv``, after one column per swept key.
CSV_RESULT_COLUMNS = (
    "reached_goal",
    "final_distance",
    "time_to_goal",
    "collided",
    "status",
    "path_length",
)

_INSTALL_HINT = 'install the optional extra: pip install "diffdrive[dask]"'

# The compiled batch runs a parallel loop; numba's default threading layer must not be
# entered from two threads at once, so a worker with several threads runs its chunks in turn
# (each chunk is itself parallel).
_BATCH_LOCK = threading.Lock()


class SweepError(ScenarioError):
    """A sweep parameter, grid or scheduler is invalid; the message says how to fix it."""


# ---- parameters ---------------------------------------------------------------------------
def _number(text: str) -> int | float | None:
    """``text`` as an int or a finite float, or None when it is not a number."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        value = float(text)
    except ValueError:
        return None
    if not math.isfinite(value):
        raise SweepError(f"{text!r} is not a finite number")
    return value


def parse_param(text: str) -> tuple[str, tuple[Any, ...]]:
    """Parse a sweep axis ``key.path=start:stop:count`` or ``key.path=v1,v2,...``.

    ``start:stop:count`` gives ``count`` (>= 2) evenly spaced values from ``start`` to
    ``stop`` inclusive, as :func:`numpy.linspace`; integers stay integers when every value is
    whole and both ends are written as integers (``simulation.seed=0:9:10``). A comma list
    gives its values in order; numbers are read as numbers, anything else as a YAML scalar
    (``simulation.integrator=euler,rk4``). One value alone is a list of one.

    Parameters
    ----------
    text : str
        The axis, as given to ``diffdrive sweep --param``.

    Returns
    -------
    key : str
        The dotted key path (``controller.k_s``).
    values : tuple
        The axis values, in order.

    Raises
    ------
    SweepError
        For a missing ``=``, an empty key or value, a bad range, a repeated value or a
        non-finite number.

    Examples
    --------
    >>> parse_param("robot.wheel_radius=0.018,0.019")
    ('robot.wheel_radius', (0.018, 0.019))
    """
    example = "e.g. controller.k_s=0.1:0.7:4 or controller.k_s=0.1,0.3,0.5"
    if not isinstance(text, str) or "=" not in text:
        raise SweepError(f"--param {text!r}: expected key.path=start:stop:count, {example}")
    key, _, spec = (part.strip() for part in text.partition("="))
    parts = key.split(".")
    if not key or not all(p.strip() for p in parts) or any(c.isspace() for c in key):
        raise SweepError(f"--param {text!r}: bad key path {key!r}; {example}")
    if not spec:
        raise SweepError(f"--param {text!r}: no values after '='; {example}")
    try:
        if ":" in spec:
            values = _parse_range(spec)
        else:
            values = _parse_list(spec)
    except SweepError as exc:
        raise SweepError(f"--param {text!r}: {exc}; {example}") from None
    if len(set(map(repr, values))) != len(values):
        raise SweepError(f"--param {text!r}: a value appears twice in {list(values)!r}; {example}")
    return key, values


def _parse_range(spec: str) -> tuple[Any, ...]:
    fields = [f.strip() for f in spec.split(":")]
    if len(fields) != 3:
        raise SweepError(f"a range is start:stop:count (three fields), got {spec!r}")
    start, stop = _number(fields[0]), _number(fields[1])
    if start is None or stop is None:
        raise SweepError(f"start and stop of {spec!r} must be numbers")
    try:
        count = int(fields[2])
    except ValueError:
        raise SweepError(f"count {fields[2]!r} must be a whole number") from None
    if count < 2:
        raise SweepError(f"count must be at least 2, got {count} (give one value as key=value)")
    if count > MAX_SWEEP_RUNS:  # before linspace allocates it
        raise SweepError(f"count {count:,} is more than the {MAX_SWEEP_RUNS:,} points allowed")
    if start == stop:
        raise SweepError(f"start and stop are equal ({start}): the range has one value")
    grid = np.linspace(float(start), float(stop), count)
    if isinstance(start, int) and isinstance(stop, int) and np.all(grid == np.round(grid)):
        return tuple(int(v) for v in np.round(grid))
    # 12 significant digits: 0.2:0.4:3 gives 0.3, not linspace's 0.30000000000000004
    return tuple(float(f"{v:.12g}") for v in grid)


def _parse_list(spec: str) -> tuple[Any, ...]:
    items = [item.strip() for item in spec.split(",")]
    if any(not item for item in items):
        raise SweepError(f"empty item in the list {spec!r}")
    out: list[Any] = []
    for item in items:
        number = _number(item)
        if number is not None:
            out.append(number)
            continue
        value = parse_value(item)
        if any(c in item for c in "[]{}\"'#&*!|>%@`") or not isinstance(value, str | bool):
            raise SweepError(f"{item!r} is not a number or a single word")
        out.append(value)
    return tuple(out)


# ---- values as override text and as CSV cells ---------------------------------------------
def _override_text(value: Any) -> str:
    """``value`` written so that the scenario loader (YAML) reads it back unchanged."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        text = repr(value)
        mantissa, e, exponent = text.partition("e")
        if e and "." not in mantissa:  # YAML 1.1 reads 1e-05 as text, 1.0e-05 as a number
            text = f"{mantissa}.0e{exponent}"
        return text
    return json.dumps(value)  # strings quoted; JSON is YAML flow syntax


def _cell(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return ""
    if isinstance(value, int | float | str):
        return str(value)  # a float's str is its shortest round-trip form
    return json.dumps(value)


# ---- the grid ---------------------------------------------------------------------------
def build_grid(
    scenario_name: str | os.PathLike[str],
    params: Sequence[str],
    overrides: Sequence[str] | None = None,
) -> tuple[list[tuple[str, tuple[Any, ...]]], list[list[str]]]:
    """The sweep's axes and, for each grid point, its override list.

    The axes are the ``params`` in order, then the keys of the scenario file's own ``sweep:``
    that neither a param nor an override names. Points run through the axes as
    :func:`itertools.product` (the last axis fastest). Each point's overrides are
    ``overrides`` followed by one ``key=value`` per axis.

    Raises
    ------
    SweepError
        When no axis is given, or an axis is given twice.
    """
    source, text = resolve_scenario(str(scenario_name))
    axes = [parse_param(p) for p in params]
    keys = [k for k, _ in axes]
    if len(set(keys)) != len(keys):
        twice = sorted({k for k in keys if keys.count(k) > 1})
        raise SweepError(f"--param {', '.join(twice)} given twice; give each key once")
    fixed = {o.partition("=")[0].strip() for o in overrides or []}
    clash = sorted(fixed & set(keys))
    if clash:
        raise SweepError(f"{', '.join(clash)} is both swept (--param) and set (--set); pick one")
    data = _read_yaml(text, source)
    file_sweep = data.get("sweep") if isinstance(data, Mapping) else None
    if isinstance(file_sweep, Mapping):
        for key, values in file_sweep.items():
            if str(key) not in keys and str(key) not in fixed and isinstance(values, list):
                axes.append((str(key), tuple(values)))
    if not axes:
        raise SweepError(
            f"{source}: nothing to sweep; give at least one --param key.path=start:stop:count"
        )
    n_points = math.prod(len(vals) for _, vals in axes)
    if n_points > MAX_SWEEP_RUNS:  # before the product is built
        raise SweepError(
            f"{n_points:,} grid points is more than the {MAX_SWEEP_RUNS:,} a sweep may have; "
            "use fewer values per --param"
        )
    base = list(overrides or [])
    points = [
        base + [f"{k}={_override_text(v)}" for (k, _), v in zip(axes, combo, strict=True)]
        for combo in itertools.product(*(vals for _, vals in axes))
    ]
    return axes, points


def _scenarios(source: str, text: str, points: Sequence[Sequence[str]]) -> list[Any]:
    """The scenarios of some grid points, built from the scenario file's text."""
    data = _read_yaml(text, source)
    out = []
    for sets in points:
        variants = expand_sweep(data, source, list(sets))
        if len(variants) != 1:  # every swept key of the file is an axis, so never
            raise SweepError(f"{source}: point {list(sets)} expands to {len(variants)} runs")
        out.append(parse_scenario(variants[0], source))
    return out


def _batch_key(sc: Any) -> str:
    s = sc.sim
    shared = (s.dt, s.n_steps, s.control_every, s.record_every, sc.obstacles, sc.bounds)
    return repr((shared, sc.sensors))


def _run_chunk(source: str, text: str, points: Sequence[Sequence[str]]) -> list[tuple[Any, ...]]:
    """Run some grid points; one result tuple (``CSV_RESULT_COLUMNS``) per point.

    Points whose scenarios can share a batch (same steps, world and sensors, built-in
    controllers) run as one :func:`~diffdrive.sim.simulate_batch`; others run alone.
    """
    from .controllers.base import CompiledController
    from .sim import simulate, simulate_batch

    scenarios = _scenarios(source, text, points)
    groups: dict[str, list[int]] = {}
    single: list[int] = []
    for i, sc in enumerate(scenarios):
        if isinstance(sc.controller, CompiledController):
            groups.setdefault(_batch_key(sc), []).append(i)
        else:
            single.append(i)
    trajs: list[Any] = [None] * len(scenarios)
    with _BATCH_LOCK:
        for idx in groups.values():
            batch = simulate_batch([scenarios[i] for i in idx], record=False)
            for i, traj in zip(idx, batch, strict=True):
                trajs[i] = traj
        for i in single:
            trajs[i] = simulate(scenarios[i], record=False)
    return [
        (
            t.reached_goal,
            t.final_distance,
            t.time_to_goal,
            t.collided,
            t.status,
            t.path_length,
        )
        for t in trajs
    ]


def _chunks(n: int, size: int) -> list[range]:
    return [range(i, min(i + size, n)) for i in range(0, n, size)]


def _run_local(
    source: str,
    text: str,
    points: list[list[str]],
    chunk_size: int | None,
    progress: Callable[[int, int], Any] | None,
) -> list[tuple[Any, ...]]:
    total = len(points)
    rows: list[tuple[Any, ...]] = []
    for part in _chunks(total, chunk_size or total):
        rows += _run_chunk(source, text, points[part.start : part.stop])
        if progress is not None:
            progress(len(rows), total)
    return rows


def _import_distributed() -> Any:
    try:
        import distributed
    except ImportError:
        raise SweepError(
            f"a sweep on a Dask cluster (--scheduler) needs dask; {_INSTALL_HINT}"
        ) from None
    return distributed


def _run_dask(
    scheduler: Any,
    source: str,
    text: str,
    points: list[list[str]],
    chunk_size: int | None,
    progress: Callable[[int, int], Any] | None,
) -> list[tuple[Any, ...]]:
    distributed = _import_distributed()
    own = isinstance(scheduler, str)
    if own:
        try:
            client = distributed.Client(scheduler, timeout="10s")
        except OSError as exc:
            raise SweepError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    elif hasattr(scheduler, "submit") and hasattr(scheduler, "scheduler_info"):
        client = scheduler
    else:
        raise SweepError(
            f"scheduler must be an address like tcp://127.0.0.1:8786 or a distributed.Client, "
            f"got {type(scheduler).__name__}"
        )
    try:
        total = len(points)
        if chunk_size is None:
            threads = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values())
            chunk_size = min(4096, max(1, math.ceil(total / (4 * max(1, threads)))))
        parts = _chunks(total, chunk_size)
        futures = {
            client.submit(_run_chunk, source, text, points[p.start : p.stop], pure=False): k
            for k, p in enumerate(parts)
        }
        results: list[list[tuple[Any, ...]] | None] = [None] * len(parts)
        done = 0
        for future in distributed.as_completed(list(futures)):
            k = futures[future]
            results[k] = future.result()
            done += len(parts[k])
            if progress is not None:
                progress(done, total)
        return [row for chunk in results if chunk is not None for row in chunk]
    finally:
        if own:
            client.close()


# ---- outputs ------------------------------------------------------------------------------
def _csv_text(axes: Sequence[tuple[str, tuple[Any, ...]]], rows: Sequence[Sequence[Any]]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([k for k, _ in axes] + list(CSV_RESULT_COLUMNS))
    combos = itertools.product(*(vals for _, vals in axes))
    for combo, row in zip(combos, rows, strict=True):
        writer.writerow([_cell(v) for v in (*combo, *row)])
    return buf.getvalue()


def _positions(values: tuple[Any, ...]) -> tuple[NDArray[np.float64], list[str], bool]:
    numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
    labels = [f"{v:g}" if numeric else _cell(v) for v in values]
    pos = np.asarray(values, dtype=float) if numeric else np.arange(len(values), dtype=float)
    return pos, labels, numeric


def _plot(
    axes: Sequence[tuple[str, tuple[Any, ...]]],
    rows: Sequence[Sequence[Any]],
    title: str,
    path: Path,
) -> None:
    from .plotting.trajectory import new_figure, save_figure

    shape = tuple(len(vals) for _, vals in axes)
    reached = np.array([r[0] for r in rows], dtype=bool).reshape(shape)
    final = np.array([r[1] for r in rows], dtype=float).reshape(shape)
    ttg = np.array([np.nan if r[2] is None else r[2] for r in rows], dtype=float).reshape(shape)
    collided = np.array([r[3] for r in rows], dtype=bool).reshape(shape)
    rest = [f"{k.rsplit('.', 1)[-1]}={_cell(vals[0])}" for k, vals in axes[2:]]
    if rest:  # slice the grid at the first value of every further axis
        index = (slice(None),) * min(2, len(axes)) + (0,) * (len(axes) - 2)
        reached, final, ttg, collided = (a[index] for a in (reached, final, ttg, collided))
        title += f" (at {', '.join(rest)})"
    if len(axes) == 1:
        key, values = axes[0]
        pos, labels, numeric = _positions(values)
        fig = new_figure(6.0, 4.5)
        ax_d, ax_t = fig.subplots(2, 1, sharex=True)
        ax_d.plot(pos, final, color="C0", lw=1)
        ax_d.plot(pos[reached], final[reached], "o", color="C0", label="reached the goal")
        ax_d.plot(
            pos[~reached], final[~reached], "o", mfc="none", color="C0", label="did not reach"
        )
        if collided.any():
            ax_d.plot(pos[collided], final[collided], "x", color="C3", ms=9, label="collided")
        ax_d.set_ylabel("final distance [m]")
        ax_d.legend(fontsize="small")
        ax_t.plot(pos, ttg, "o-", color="C1")
        ax_t.set_ylabel("time to goal [s]")
        ax_t.set_xlabel(key)
        if not numeric:
            ax_t.set_xticks(pos, labels)
        for ax in (ax_d, ax_t):
            ax.grid(True, alpha=0.3)
        fig.suptitle(title)
    else:
        (kx, vx), (ky, vy) = axes[0], axes[1]
        fig = new_figure(6.0, 5.0)
        ax = fig.add_subplot()
        # colour the time to goal where the goal was reached; grey cells did not reach it
        # and are labelled with their final distance (all of them when none reached)
        by_time = bool(reached.any())
        shade = np.where(reached, ttg, np.nan) if by_time else final
        label = "time to goal [s]" if by_time else "final distance to the goal [m]"
        ax.set_facecolor("0.85")
        # rows of the image are the second axis, columns the first
        image = ax.imshow(
            np.ma.masked_invalid(shade.T), origin="lower", aspect="auto", cmap="viridis"
        )
        fig.colorbar(image, ax=ax, label=label)
        _, lx, _ = _positions(vx)
        _, ly, _ = _positions(vy)
        step_x = max(1, len(vx) // 12)
        step_y = max(1, len(vy) // 12)
        ax.set_xticks(range(0, len(vx), step_x), lx[::step_x])
        ax.set_yticks(range(0, len(vy), step_y), ly[::step_y])
        ax.set_xlabel(kx)
        ax.set_ylabel(ky)
        if by_time and reached.size <= 400:
            for i, j in zip(*np.nonzero(~reached), strict=True):
                ax.text(i, j, f"{final[i, j]:.2g} m", ha="center", va="center", fontsize=7)
        if collided.any() and reached.size <= 900:
            gx, gy = np.nonzero(collided)
            ax.plot(gx, gy, "x", color="C3", ms=8, label="collided")
            ax.legend(fontsize="small", loc="upper right", framealpha=0.6)
        what = "time to goal" if by_time else "final distance (no run reached the goal)"
        title += f"\n{what}; grey: goal not reached" if by_time else f"\n{what}"
        ax.set_title(title)
    save_figure(fig, path)


def run_sweep(
    scenario_name: str | os.PathLike[str],
    params: Sequence[str],
    out_dir: str | os.PathLike[str],
    *,
    overrides: Sequence[str] | None = None,
    scheduler: Any = None,
    chunk_size: int | None = None,
    progress: Callable[[int, int], Any] | None = None,
) -> Path:
    """Run a parameter grid of one scenario and write ``sweep.csv`` and ``sweep.png``.

    Parameters
    ----------
    scenario_name : str or path
        A scenario file or packaged scenario name (``thesis/fig4.16``).
    params : sequence of str
        The axes, each as :func:`parse_param` reads it (``controller.k_s=0.1:0.7:4``).
    out_dir : str or path
        Folder for ``sweep.csv`` and ``sweep.png`` (created when missing).
    overrides : sequence of str, optional
        ``key.path=value`` settings applied to every point (as ``diffdrive run --set``).
    scheduler : str or distributed.Client, optional
        A Dask scheduler address (``tcp://127.0.0.1:8786``) or a connected client: the grid
        runs there in chunks. None runs it here, as one batch.
    chunk_size : int, optional
        Points per chunk. With a scheduler, by default about four chunks per worker thread
        (at most 4096 points each); locally, by default the whole grid in one batch.
    progress : callable, optional
        Called as ``progress(done, total)`` with the number of points finished so far.

    Returns
    -------
    Path
        The written ``sweep.csv``; ``sweep.png`` is beside it.

    Raises
    ------
    SweepError
        For a bad axis, a bad scheduler, or a scheduler without dask installed.
    ScenarioError
        When the scenario or a point's values are invalid (checked before anything runs).

    Notes
    -----
    ``sweep.csv`` has one row per grid point, in :func:`itertools.product` order of the
    axes: one column per axis (the key path), then ``CSV_RESULT_COLUMNS``; ``time_to_goal``
    is empty when the goal was not reached. The figure is a heat map of the final distance
    over the first two axes (at the first value of any further axis, as its title says), or
    curves of final distance and time to goal over a single axis.
    """
    if chunk_size is not None and (
        isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1
    ):
        raise SweepError(f"chunk_size must be a whole number >= 1, got {chunk_size!r}")
    source, text = resolve_scenario(str(scenario_name))
    axes, points = build_grid(scenario_name, params, overrides)
    # fail here, not in a worker: the first and last points carry every key path
    first = _scenarios(source, text, [points[0], points[-1]])[0]
    total = len(points)
    if progress is not None:
        progress(0, total)
    if scheduler is None:
        rows = _run_local(source, text, points, chunk_size, progress)
    else:
        rows = _run_dask(scheduler, source, text, points, chunk_size, progress)
    from .sim.trajectory import atomic_write_text

    out = Path(out_dir)
    csv_path = atomic_write_text(out / "sweep.csv", _csv_text(axes, rows))
    name = first.name.split("[", 1)[0]
    _plot(axes, rows, f"{name}: {total} runs", out / "sweep.png")
    return csv_path

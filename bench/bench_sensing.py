"""Sensing benchmark (issue 14, target 2): compiled range beams against a plain C reference.

Cases: a lidar-like ring of 16, 100 and 360 single-ray ultrasonic beams (``Ring(Ultrasonic(
rays=1, cone_half_angle=0), count=N, radius=0)``, 4 m range, 3 mm noise) at 200 random free
poses, against 10 circles and against 1,000 segments. Target: ``sim/sensing.py::sense_all``
>= 0.7x the C reference's calls per second in every case. The world query under it, one ray
cast (``world/queries.py::raycast_kernel``, its inside test included) per random ray, is
compared with the C reference's ray cast the same way.

The C reference (``bench/c_sensing.c``, ``gcc -O2``, built into ``bench/build/`` here) reads
the same world arrays and sensor table through ctypes and times its own loop with
``clock_gettime``; the compiled side runs the same loop in a function compiled like the
simulator's loop (no reference counting), timed around each call from Python (a pass over
all the poses or rays, about a millisecond, so the call's few microseconds hardly count).
Each side times several passes and keeps the fastest; rounds alternate the two; the best of
the rounds is compared. Both must give
the same readings (checked: the largest difference is reported, and must be 0).

Usage: ``python bench/bench_sensing.py [--rounds N] [--write]`` (``--write`` records the
results in ``bench/RESULTS.md``)
"""

from __future__ import annotations

import argparse
import ctypes
import datetime as _dt
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numba
import numpy as np
from numba import njit
from results import RESULTS, write_section

from diffdrive._jit import NO_REFCOUNT
from diffdrive.sensors import Ring, Ultrasonic
from diffdrive.sim.sensing import pack_sensors, sense_all
from diffdrive.world import World, distance
from diffdrive.world.queries import raycast_kernel

HERE = Path(__file__).resolve().parent
BUILD = HERE / "build"
SECTION = "bench_sensing"
BEAMS = (16, 100, 360)
N_POSES = 200
N_RAYS = 20_000
SIDE = 10.0  # m: obstacles and poses lie in [0, SIDE]^2
KEY = np.uint64(0x5EED_1234_ABCD_0001)
COUNTER = 1 << 40
TARGET = 0.7


def compile_c() -> ctypes.CDLL:
    """Compile ``c_sensing.c`` with ``gcc -O2`` into a shared library and load it."""
    gcc = shutil.which("gcc")
    if gcc is None:
        sys.exit("bench_sensing: gcc not found; the C reference needs it")
    BUILD.mkdir(parents=True, exist_ok=True)
    lib = BUILD / "libc_sensing.so"
    src = HERE / "c_sensing.c"
    cmd = [gcc, "-O2", "-std=c99", "-Wall", "-Wextra", "-shared", "-fPIC", "-o", str(lib)]
    done = subprocess.run([*cmd, str(src), "-lm"], capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"bench_sensing: compiling the C reference failed:\n{done.stderr}")
    c = ctypes.CDLL(str(lib))
    p = ctypes.c_void_p
    i64 = ctypes.c_int64
    c.c_sense_poses.restype = ctypes.c_double
    c.c_sense_poses.argtypes = [p, p, i64, p, i64, ctypes.c_uint64, i64, p, i64, p]
    c.c_raycast_many.restype = ctypes.c_double
    c.c_raycast_many.argtypes = [p, p, i64, ctypes.c_double, p, i64]
    return c


class CWorld(ctypes.Structure):
    """``world_t`` of ``c_sensing.c``: pointers into the world's own (read-only) arrays."""

    _fields_ = [
        ("segments", ctypes.c_void_p),
        ("n_segments", ctypes.c_int64),
        ("circles", ctypes.c_void_p),
        ("n_circles", ctypes.c_int64),
        ("poly_vertices", ctypes.c_void_p),
        ("poly_offsets", ctypes.c_void_p),
        ("poly_bboxes", ctypes.c_void_p),
        ("n_polygons", ctypes.c_int64),
        ("bounds", ctypes.c_void_p),
        ("grid", ctypes.c_void_p),
        ("grid_shape", ctypes.c_void_p),
        ("cell_start", ctypes.c_void_p),
        ("cell_items", ctypes.c_void_p),
        ("n_cell_items", ctypes.c_int64),
    ]


def c_world(world: World) -> tuple[CWorld, list[np.ndarray]]:
    a = world.arrays
    keep = [np.ascontiguousarray(x) for x in a]
    k = dict(zip(a._fields, keep, strict=True))

    def ptr(name: str) -> int:
        return int(k[name].ctypes.data)

    cw = CWorld(
        ptr("segments"),
        k["segments"].shape[0],
        ptr("circles"),
        k["circles"].shape[0],
        ptr("poly_vertices"),
        ptr("poly_offsets"),
        ptr("poly_bboxes"),
        k["poly_bboxes"].shape[0],
        ptr("bounds"),
        ptr("grid"),
        ptr("grid_shape"),
        ptr("cell_start"),
        ptr("cell_items"),
        k["cell_items"].shape[0],
    )
    return cw, keep


@njit(**NO_REFCOUNT)  # compiled like the simulator's loop, which calls sense_all
def sense_poses(w, sensors, poses, key, counter, obs, passes):  # pragma: no cover - compiled
    acc = 0.0
    for _ in range(passes):
        for k in range(poses.shape[0]):
            sense_all(
                w, sensors, poses[k, 0], poses[k, 1], poses[k, 2], key, counter + 128 * k, obs
            )
            acc += obs[1]
    return acc


@njit(**NO_REFCOUNT)
def raycast_rays(w, rays, max_range, out, passes):  # pragma: no cover - compiled
    for _ in range(passes):
        for k in range(rays.shape[0]):
            out[k] = raycast_kernel(w, rays[k, 0], rays[k, 1], rays[k, 2], max_range)


def worlds(rng: np.random.Generator) -> dict[str, World]:
    centres = rng.uniform(1.0, SIDE - 1.0, (10, 2))
    radii = rng.uniform(0.2, 0.8, 10)
    starts = rng.uniform(0.0, SIDE, (1000, 2))
    ang = rng.uniform(0.0, 2 * np.pi, 1000)
    length = rng.uniform(0.05, 0.5, 1000)
    ends = starts + length[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])
    return {
        "10 circles": World(circles=[[*c, r] for c, r in zip(centres, radii, strict=True)]),
        "1,000 segments": World(segments=[np.stack(s) for s in zip(starts, ends, strict=True)]),
    }


def free_poses(world: World, rng: np.random.Generator, n: int) -> np.ndarray:
    out: list[np.ndarray] = []
    while len(out) < n:
        p = np.array([*rng.uniform(0.0, SIDE, 2), rng.uniform(-np.pi, np.pi)])
        if distance(world, p[:2]) > 0.05:
            out.append(p)
    return np.array(out)


def best_s(fn: Any, repeats: int) -> float:
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def sensing_case(c: ctypes.CDLL, world: World, beams: int, poses: np.ndarray, rounds: int):
    sensors = pack_sensors(
        [
            Ring(
                Ultrasonic(rays=1, cone_half_angle=0.0, max_range=4.0, noise_std=0.003),
                count=beams,
                radius=0.0,
            )
        ]
    )
    n = sensors.shape[0]
    obs = np.zeros(1 + 5 * n)
    cobs = np.zeros(1 + 5 * n)
    cw, keep = c_world(world)
    sens = np.ascontiguousarray(sensors)
    pz = np.ascontiguousarray(poses)
    chk = ctypes.c_double()
    # identical readings, pose by pose
    diff = 0.0
    for k in range(pz.shape[0]):
        sense_all(world.arrays, sensors, *pz[k], KEY, COUNTER + 128 * k, obs)
        c.c_sense_poses(
            ctypes.byref(cw), sens.ctypes.data, n, pz[k].ctypes.data, 1, int(KEY),
            COUNTER + 128 * k, cobs.ctypes.data, 1, ctypes.byref(chk),
        )  # fmt: skip
        with np.errstate(invalid="ignore"):
            d = np.where(obs == cobs, 0.0, np.abs(obs - cobs))  # inf == inf is no difference
        diff = max(diff, float(d.max()))
    passes = max(10, int(2e6 / (beams * pz.shape[0])))
    w = world.arrays
    sense_poses(w, sensors, pz, KEY, COUNTER, obs, 1)
    py_s, c_s = [], []
    for _ in range(rounds):
        t = c.c_sense_poses(
            ctypes.byref(cw), sens.ctypes.data, n, pz.ctypes.data, pz.shape[0], int(KEY),
            COUNTER, cobs.ctypes.data, passes, ctypes.byref(chk),
        )  # fmt: skip
        c_s.append(t / pz.shape[0])
        t = best_s(lambda: sense_poses(w, sensors, pz, KEY, COUNTER, obs, 1), passes)
        py_s.append(t / pz.shape[0])
    del keep
    return py_s, c_s, diff


def ray_case(c: ctypes.CDLL, world: World, rng: np.random.Generator, rounds: int):
    rays = np.column_stack(
        [rng.uniform(0.0, SIDE, (N_RAYS, 2)), rng.uniform(-np.pi, np.pi, N_RAYS)]
    )
    out = np.zeros(N_RAYS)
    cout = np.zeros(N_RAYS)
    cw, keep = c_world(world)
    w = world.arrays
    raycast_rays(w, rays, 4.0, out, 1)
    c.c_raycast_many(ctypes.byref(cw), rays.ctypes.data, N_RAYS, 4.0, cout.ctypes.data, 1)
    same = bool(np.array_equal(out, cout))
    passes = 10
    py_s, c_s = [], []
    for _ in range(rounds):
        t = c.c_raycast_many(
            ctypes.byref(cw), rays.ctypes.data, N_RAYS, 4.0, cout.ctypes.data, passes
        )
        c_s.append(t / N_RAYS)
        t = best_s(lambda: raycast_rays(w, rays, 4.0, out, 1), passes)
        py_s.append(t / N_RAYS)
    del keep
    return py_s, c_s, same


def machine() -> str:
    model = platform.processor() or "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    gcc = subprocess.run(["gcc", "-dumpfullversion"], capture_output=True, text=True).stdout
    return (
        f"{model}, `nproc` = {os.cpu_count()}; Python {platform.python_version()}, numba "
        f"{numba.__version__}, numpy {np.__version__}, gcc {gcc.strip()}. Date: "
        f"{_dt.datetime.now(_dt.UTC).strftime('%Y-%m-%d %H:%M UTC')}."
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=9, help="alternating rounds per case")
    ap.add_argument("--write", action="store_true", help="record the results in bench/RESULTS.md")
    args = ap.parse_args(argv)
    rounds = max(1, args.rounds)
    c = compile_c()
    rng = np.random.default_rng(2026)
    rows, ok = [], True
    load0 = os.getloadavg()
    for wname, world in worlds(rng).items():
        poses = free_poses(world, rng, N_POSES)
        for beams in BEAMS:
            py_s, c_s, diff = sensing_case(c, world, beams, poses, rounds)
            ratio = min(c_s) / min(py_s)
            med = statistics.median(c_s) / statistics.median(py_s)
            passed = ratio >= TARGET and diff == 0.0
            ok &= passed
            rows.append(
                f"| {wname} | {beams} beams | {1e6 * min(py_s):.2f} | {1e6 * min(c_s):.2f} | "
                f"{ratio:.2f} | {med:.2f} | {diff:.1e} | {'pass' if passed else 'FAIL'} |"
            )
            print(rows[-1], flush=True)
        py_s, c_s, same = ray_case(c, world, rng, rounds)
        ratio = min(c_s) / min(py_s)
        med = statistics.median(c_s) / statistics.median(py_s)
        passed = ratio >= TARGET and same
        ok &= passed
        rows.append(
            f"| {wname} | 1 ray cast | {1e6 * min(py_s):.3f} | {1e6 * min(c_s):.3f} | "
            f"{ratio:.2f} | {med:.2f} | {0.0 if same else math.nan:.1e} | "
            f"{'pass' if passed else 'FAIL'} |"
        )
        print(rows[-1], flush=True)
    load1 = os.getloadavg()
    text = "\n".join(
        [
            "## Sensing (`bench/bench_sensing.py`)",
            "",
            f"Machine: {machine()}",
            "",
            "A ring of N single-ray ultrasonic beams at the robot's centre (4 m range, 3 mm "
            f"noise), sensed at {N_POSES} random free poses with `sense_all`; and one ray "
            f"cast (`raycast_kernel`, inside test included, 4 m) per ray for {N_RAYS:,} "
            "random rays. C reference: `bench/c_sensing.c`, `gcc -O2`, same world arrays, "
            "same steps; both loops single-threaded; the time of the fastest of several "
            f"passes over all poses (rays), in rounds that alternate the two ({rounds}); the "
            "table gives the best round (and the ratio of the medians). Ratio = C time / "
            "compiled time (>= 0.7 is the target). Readings are compared value by value: "
            "the largest difference must be 0.",
            "",
            "| world | per call | compiled [us] | C [us] | ratio | median ratio | max diff | "
            "result |",
            "|---|---|---:|---:|---:|---:|---:|---|",
            *rows,
            "",
            f"Load average at the start: {' '.join(f'{x:.2f}' for x in load0)}, at the end: "
            f"{' '.join(f'{x:.2f}' for x in load1)}. Command: `python bench/bench_sensing.py "
            "--write`.",
        ]
    )
    print(text)
    if args.write:
        write_section(SECTION, text, RESULTS)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

"""Generate the golden vectors the firmware's host tests compare against.

The expected values come from the Python implementations in ``src/diffdrive`` (the one source
of truth per equation); the C tests read them from the generated header
``firmware/tests/vectors/ddc_vectors.h`` so they need no Python. Inputs are drawn from a fixed
seed, so the file only changes when the Python side changes.

Every column has a name, and the header defines its index (``DDC_VEC_<TABLE>_<COLUMN>``), so
the C tests read a row by name, never by a hand-counted position. The names of a law's
columns come from its declaration: its packed parameters (``index_of(Config)``, the order the
C config struct keeps), its state fields (``Law.state``, the fields of the C state struct) and
the fields of the C reading. The config and state structs are filled by generated functions
whose field-to-column lines come from the layout the binding checks
(:mod:`diffdrive.embedded.layout`).

Inputs that sit within a hair of a discontinuity of the law (the +-pi wrap of a heading
error, the stop and singular radii) are skipped: float and double could legitimately fall on
different sides there.

Usage::

    python tools/gen_vectors.py            # rewrite the header
    python tools/gen_vectors.py --check    # exit 1 if the committed header is stale
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

import cffi
import numpy as np

from diffdrive.angles import wrap_angle, wrap_to_pi
from diffdrive.behaviours import BoundaryFollowingConfig, Bug2Config, SwitchingConfig
from diffdrive.behaviours.boundary import BOUNDARY_STATE
from diffdrive.behaviours.common import LIMITS
from diffdrive.behaviours.switching import SWITCHING_STATE
from diffdrive.controllers.base import CONTROLLER_STATE_SIZE
from diffdrive.controllers.cartesian import CartesianConfig, cartesian_command
from diffdrive.controllers.path import PathConfig, path_command
from diffdrive.controllers.posture import REVERSE_HYSTERESIS, PostureConfig, posture_command
from diffdrive.controllers.wheel_pi import FirmwarePIConfig, wheel_pi_step
from diffdrive.embedded import _build_ffi, layout
from diffdrive.law import index_of, offsets, state_size
from diffdrive.observation import pack_observation
from diffdrive.odometry import odometry_increment
from diffdrive.sensors import sharp
from diffdrive.world import World, nearest_point, raycast

ROOT = Path(__file__).resolve().parents[1]
HEADER = ROOT / "firmware" / "tests" / "vectors" / "ddc_vectors.h"
#: The Sharp characteristic for the firmware itself (the firmware's one generated source).
SHARP_HEADER = ROOT / "firmware" / "src" / "ddc_sharp_table.h"
SEED = 20240611

#: Tolerances the C tests apply: |c - ref| <= ATOL + RTOL * |ref| (float against double).
ATOL = 1e-5
RTOL = 1e-5
#: The behaviours' commands: each turns world points (float) into bearings, and the turn gain
#: (up to 7 here) multiplies their error, so they get a looser absolute tolerance [m/s, rad/s].
BEHAVIOUR_ATOL = 1e-4
BEHAVIOUR_RTOL = 1e-4
#: Readings per behaviour sample in the vectors (unused ones are padded with "none").
READINGS_MAX = 5


def packed_names(cls: type) -> list[str]:
    """The names of a declared config's packed values, in packing order."""
    return list(index_of(cls)._fields)


#: The cartesian law's packed values the C law reads (``ddc_cartesian_config_t``: all but
#: the Python-only ``wrap_heading_error``, packed last).
CARTESIAN_PARAMS = packed_names(CartesianConfig)[:6]
SWITCHING_P = index_of(SwitchingConfig)
BOUNDARY_P = index_of(BoundaryFollowingConfig)
SWITCHING_S = offsets(SWITCHING_STATE)
BOUNDARY_S = offsets(BOUNDARY_STATE)
#: The fields of one reading, in the order of the observation's readings block.
READING_FIELDS = tuple(next(x for x in layout.FIELDS_LAYOUTS if x.c_type == "ddc_reading_t").fields)


def _fmt(value: float) -> str:
    if math.isinf(value):
        return "INFINITY" if value > 0 else "-INFINITY"
    if math.isnan(value):
        raise ValueError("vectors must not contain NaN")
    text = repr(float(value))
    return text if ("e" in text or "." in text) else text + ".0"


def _table(name: str, columns: Sequence[str], rows: Iterable[Sequence[float]]) -> str:
    rows = list(rows)
    upper = name.upper()
    if len(set(columns)) != len(columns) or not all(c.isidentifier() for c in columns):
        raise ValueError(f"{name}: columns must be distinct identifiers, got {columns}")
    lines = [
        f"/* {name}: {', '.join(columns)} */",
        f"#define DDC_VEC_{upper}_N {len(rows)}",
        f"#define DDC_VEC_{upper}_COLS {len(columns)}",
        *(f"#define DDC_VEC_{upper}_{c.upper()} {j}" for j, c in enumerate(columns)),
        f"static const double ddc_vec_{name}[DDC_VEC_{upper}_N][DDC_VEC_{upper}_COLS] = {{",
    ]
    for row in rows:
        if len(row) != len(columns):
            raise ValueError(f"{name}: row of {len(row)} values, expected {len(columns)}")
        lines.append("    {" + ", ".join(_fmt(v) for v in row) + "},")
    lines.append("};")
    return "\n".join(lines) + "\n"


def wrap_rows(rng: np.random.Generator) -> list[list[float]]:
    special = [0.0, math.pi, -math.pi, 0.5 * math.pi, -0.5 * math.pi, 1.5 * math.pi, 1e-6]
    rows = [[a, float(wrap_to_pi(a))] for a in special]
    while len(rows) < 200:
        a = float(rng.uniform(-20.0, 20.0))
        # skip the +-pi seam, where float and double may disagree about the side
        if abs(abs(wrap_angle(a)) - math.pi) < 1e-4:
            continue
        rows.append([a, float(wrap_to_pi(a))])
    return rows


def odometry_rows(rng: np.random.Generator) -> list[list[float]]:
    thesis_mpt = 2.0 * math.pi * 0.019 / 20
    rows: list[list[float]] = []

    def add(x: float, y: float, th: float, tl: float, tr: float, mpt: float, sep: float) -> None:
        for method in (0, 1):
            out = odometry_increment(x, y, th, tl, tr, mpt, sep, method)
            rows.append([x, y, th, tl, tr, mpt, sep, float(method), *out])

    # one test per code path: straight, pure rotation, arc, tiny turn (series branch), none
    add(0.0, 0.0, 0.0, 20.0, 20.0, thesis_mpt, 0.099)
    add(0.0, 0.0, 0.0, -7.0, 7.0, thesis_mpt, 0.099)
    add(0.1, -0.2, 1.0, 3.0, 9.0, thesis_mpt, 0.099)
    add(0.0, 0.0, 0.3, 10.0, 10.001, thesis_mpt, 0.099)
    add(0.5, 0.5, -2.0, 0.0, 0.0, thesis_mpt, 0.099)
    while len(rows) < 300:
        x, y = (float(v) for v in rng.uniform(-2.0, 2.0, 2))
        th = float(rng.uniform(-math.pi, math.pi))
        if rng.random() < 0.7:
            tl, tr = (float(v) for v in rng.integers(-30, 31, 2))
        else:
            tl = float(rng.uniform(-30.0, 30.0))
            tr = tl + float(rng.choice([1e-4, -3e-3, 0.02, 1.7]))
        mpt = thesis_mpt if rng.random() < 0.5 else float(rng.uniform(1e-3, 2e-2))
        sep = 0.099 if rng.random() < 0.5 else float(rng.uniform(0.05, 0.5))
        add(x, y, th, tl, tr, mpt, sep)
    return rows


def cartesian_rows(rng: np.random.Generator) -> list[list[float]]:
    rows: list[list[float]] = []
    configs = [CartesianConfig(), CartesianConfig(k_s=0.3, k_theta=1.0, stop_radius=0.04)]
    while len(configs) < 12:
        k_s = float(rng.uniform(0.1, 1.0))
        configs.append(
            CartesianConfig(
                k_s=k_s,
                k_theta=k_s + float(rng.uniform(0.1, 2.0)),
                v_max=float(rng.choice([math.inf, 0.1, 0.3])),
                omega_max=float(rng.choice([math.inf, 1.0, 2.5])),
                stop_radius=float(rng.choice([0.0, 0.04])),
                singular_radius=float(rng.choice([1e-3, 0.05])),
            )
        )
    for i in range(400):
        cfg = configs[i % len(configs)]
        params = cfg.pack()[: len(CARTESIAN_PARAMS)]  # the numbers the C law reads
        x, y = (float(v) for v in rng.uniform(-2.0, 2.0, 2))
        th = float(rng.uniform(-4.0, 4.0))
        if i % 4 == 0:  # near the goal: the stop and singular branches
            r = float(rng.uniform(0.0, 0.07))
            a = float(rng.uniform(-math.pi, math.pi))
            gx, gy = x + r * math.cos(a), y + r * math.sin(a)
        else:
            gx, gy = (float(v) for v in rng.uniform(-2.0, 2.0, 2))
        d = math.hypot(gx - x, gy - y)
        if min(abs(d - cfg.stop_radius), abs(d - cfg.singular_radius)) < 1e-4:
            continue
        e = wrap_angle(math.atan2(gy - y, gx - x) - th)
        if abs(abs(e) - math.pi) < 1e-3:
            continue
        v, omega = cartesian_command(params, x, y, th, gx, gy)
        rows.append([*(float(p) for p in params), x, y, th, gx, gy, v, omega])
    return rows


def wheel_pi_rows(rng: np.random.Generator) -> list[list[float]]:
    rows: list[list[float]] = []
    configs = [FirmwarePIConfig(), FirmwarePIConfig(signed=False)]
    configs += [
        FirmwarePIConfig(
            kp=float(rng.uniform(1.0, 80.0)),
            ki=float(rng.uniform(0.1, 10.0)),
            pwm_max=float(rng.choice([100.0, 255.0])),
            signed=bool(rng.random() < 0.5),
        )
        for _ in range(6)
    ]
    for i in range(300):
        cfg = configs[i % len(configs)]
        params = cfg.pack()
        lo = -cfg.pwm_max if cfg.signed else 0.0
        state = np.zeros(4)
        state[0] = float(rng.uniform(lo, cfg.pwm_max)) if i % 3 else 0.0
        state[1] = float(rng.uniform(-4.0, 4.0)) if i % 3 else 0.0
        if i % 7 == 0:
            state[0] = cfg.pwm_max  # sitting on the limit
        u_in, e_in = state[0], state[1]
        ref = float(rng.uniform(-5.0, 8.0))
        meas = float(rng.integers(0, 7)) if not cfg.signed else float(rng.integers(-6, 7))
        out = wheel_pi_step(params, state, ref, meas, 0.1)
        signed = 1.0 if cfg.signed else 0.0
        rows.append([cfg.kp, cfg.ki, cfg.pwm_max, signed, u_in, e_in, ref, meas, out, state[1]])
    return rows


def posture_rows(rng: np.random.Generator) -> list[list[float]]:
    rows: list[list[float]] = []
    configs = [
        PostureConfig(),
        PostureConfig(allow_reverse=False, v_max=0.1, stop_radius=0.04),
        PostureConfig(k_s=0.3, k_theta=0.9, omega_max=2.0, singular_radius=0.05),
    ]
    edges = (0.5 * math.pi, 0.5 * math.pi + REVERSE_HYSTERESIS, 0.5 * math.pi - REVERSE_HYSTERESIS)
    while len(rows) < 400:
        cfg = configs[len(rows) % len(configs)]
        params = cfg.pack()
        x, y = (float(v) for v in rng.uniform(-2.0, 2.0, 2))
        th = float(rng.uniform(-math.pi, math.pi))
        if rng.random() < 0.2:
            r, a = float(rng.uniform(0.0, 0.07)), float(rng.uniform(-math.pi, math.pi))
            gx, gy = x + r * math.cos(a), y + r * math.sin(a)
        else:
            gx, gy = (float(v) for v in rng.uniform(-2.0, 2.0, 2))
        gth = float(rng.uniform(-math.pi, math.pi))
        has = 0.0 if rng.random() < 0.2 else 1.0
        direction = float(rng.choice([0.0, 1.0, -1.0]))
        d = math.hypot(gx - x, gy - y)
        beta = math.atan2(gy - y, gx - x)
        th_ref = gth if has else beta
        alpha_d = abs(wrap_angle(beta - th_ref))
        e = wrap_angle(2.0 * beta - th_ref - th)
        # skip the law's seams, where float and double may pick different sides
        if min(abs(d - cfg.stop_radius), abs(d - cfg.singular_radius)) < 1e-4:
            continue
        if min(abs(alpha_d - t) for t in edges) < 1e-3 or abs(abs(e) - math.pi) < 1e-3:
            continue
        if abs(abs(wrap_angle(gth - th)) - math.pi) < 1e-3:
            continue
        state = np.zeros(CONTROLLER_STATE_SIZE)
        state[0] = direction
        goal = np.array([gx, gy, gth, has])
        v, omega = posture_command(params, state, x, y, th, goal)
        row = [*(float(p) for p in params), direction, x, y, th, gx, gy, gth, has]
        row.extend([state[0], state[-1], v, omega])
        rows.append(row)
    return rows


#: The thesis's square (Fig 4.29) in metres, with its look-ahead and gains.
SQUARE = ((1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0))


def path_rows(rng: np.random.Generator) -> list[list[float]]:
    cfg = PathConfig(waypoints=SQUARE, lookahead=0.1, k_s=0.2, k_theta=1.0, stop_radius=0.04)
    params = cfg.pack()
    rows: list[list[float]] = []
    while len(rows) < 200:
        index = float(rng.integers(0, len(SQUARE)))
        if rng.random() < 0.5:  # near a waypoint, to exercise the hand-over
            wx, wy = SQUARE[int(rng.integers(0, len(SQUARE)))]
            x, y = wx + float(rng.uniform(-0.15, 0.15)), wy + float(rng.uniform(-0.15, 0.15))
        else:
            x, y = (float(v) for v in rng.uniform(-0.5, 1.5, 2))
        th = float(rng.uniform(-math.pi, math.pi))
        near_seam = any(abs(math.hypot(wx - x, wy - y) - cfg.lookahead) < 1e-4 for wx, wy in SQUARE)
        if near_seam:
            continue
        state = np.zeros(CONTROLLER_STATE_SIZE)
        state[0] = index
        v, omega = path_command(params, state, x, y, th)
        gx, gy = SQUARE[int(state[0])]
        d = math.hypot(gx - x, gy - y)
        e = wrap_angle(math.atan2(gy - y, gx - x) - th)
        if abs(abs(e) - math.pi) < 1e-3 or abs(d - cfg.stop_radius) < 1e-4:
            continue
        rows.append([index, x, y, th, state[0], v, omega])
    return rows


def ir_rows(rng: np.random.Generator) -> list[list[float]]:
    counts = sorted({0, 1, 20, 81, 82, 400, 500, 501, 502, 600, 1023, *rng.integers(0, 1024, 300)})
    d, near, far = sharp.adc_to_distance(np.array(counts))
    flag = np.where(near, 1.0, np.where(far, 2.0, 0.0))
    return [[float(c), float(di), float(fi)] for c, di, fi in zip(counts, d, flag, strict=True)]


def render_sharp_table() -> str:
    """Return the text of ``ddc_sharp_table.h``: the rated branch, voltage increasing."""
    rated = sharp.SHARP_TABLE_DISTANCE_M >= sharp.SHARP_MIN_RANGE
    volts = [float(v) for v in sharp.SHARP_TABLE_VOLTAGE_V[rated][::-1]]
    dists = [float(v) for v in sharp.SHARP_TABLE_DISTANCE_M[rated][::-1]]

    def arr(values: list[float]) -> str:
        return ", ".join(_fmt(v) + "f" for v in values)

    return "\n".join(
        [
            "/* The Sharp GP2Y0A02YK0F's typical characteristic on its rated 20-150 cm branch,",
            " * voltage increasing. Generated by tools/gen_vectors.py from",
            " * diffdrive.sensors.sharp; do not edit. Included by ddc_ir.c only. */",
            "#ifndef DDC_SHARP_TABLE_H",
            "#define DDC_SHARP_TABLE_H",
            "",
            f"#define DDC_SHARP_TABLE_N {len(volts)}",
            f"static const float ddc_sharp_voltage[DDC_SHARP_TABLE_N] = {{{arr(volts)}}}; /* V */",
            f"static const float ddc_sharp_distance[DDC_SHARP_TABLE_N] = {{{arr(dists)}}}; /* m */",
            "",
            "#endif /* DDC_SHARP_TABLE_H */",
            "",
        ]
    )


# ---- the avoidance behaviours: closed-loop sample sequences ---------------------------------
#: Worlds of the behaviour vectors: the thesis's wall (Fig 5.4), the pocket of Fig 5.9, a post.
BEHAVIOUR_WORLDS = (
    [{"segment": [[0.5, 0.3], [0.5, 0.7]]}],
    [
        {"segment": [[0.5, 0.3], [0.5, 0.7]]},
        {"segment": [[0.3, 0.3], [0.5, 0.3]]},
        {"segment": [[0.3, 0.7], [0.5, 0.7]]},
        {"segment": [[0.3, 0.6], [0.3, 0.7]]},
    ],
    [{"circle": {"center": [0.45, 0.5], "radius": 0.12}}, {"segment": [[0.8, 0.6], [0.8, 1.2]]}],
)


def _sense(world: World, kind: str, x: float, y: float, th: float) -> list[list[float]]:
    """Readings ``[range, angle, mount_x, mount_y, flag]`` of one of three sensor set-ups."""
    out: list[list[float]] = []
    if kind == "nearest":  # the ideal sensor: the true nearest point, from the centre
        px, py = (float(v) for v in nearest_point(world, [x, y]))
        out.append([math.hypot(px - x, py - y), math.atan2(py - y, px - x) - th, 0.0, 0.0, 0.0])
        return out
    if kind == "ring":  # five rays from a 5 cm ring, 4 cm minimum and 0.8 m maximum range
        mounts = [(k - 2) * math.pi / 4 for k in range(5)]
        lo, hi = 0.04, 0.8
    else:  # one forward Sharp-like ray from 3 cm ahead: 0.2 to 1.5 m
        mounts = [0.0]
        lo, hi = 0.2, 1.5
    for a in mounts:
        r0 = 0.05 if kind == "ring" else 0.03
        mx, my = r0 * math.cos(a), r0 * math.sin(a)
        ox = x + math.cos(th) * mx - math.sin(th) * my
        oy = y + math.sin(th) * mx + math.cos(th) * my
        d = float(raycast(world, [ox, oy], th + a))
        if d < lo:
            out.append([lo, a, mx, my, 1.0])
        elif d > hi:
            out.append([math.inf, a, mx, my, 2.0])
        else:
            out.append([d, a, mx, my, 0.0])
    return out


def _obs(readings: list[list[float]]) -> np.ndarray:
    from diffdrive.observation import make_observation

    return make_observation([(r[0], r[1], r[2], r[3], int(r[4])) for r in readings])


def _padded(readings: list[list[float]]) -> list[float]:
    flat: list[float] = []
    for i in range(READINGS_MAX):
        flat.extend(readings[i] if i < len(readings) else [math.inf, 0.0, 0.0, 0.0, 2.0])
    return flat


def _near_seam(values: Iterable[float], eps: float) -> bool:
    return any(abs(v) < eps for v in values)


def _seams(
    params: np.ndarray,
    obs: np.ndarray,
    x: float,
    y: float,
    th: float,
    gx: float,
    gy: float,
    hold_band_at: int,
) -> list[float]:
    """Signed distances to the seams every behaviour shares (skip the sample near one).

    With a held-turn band (``hold_band``, at the same offset in both behaviours) the away
    error's sign at +-pi no longer matters (the held turn decides), but the band's edge does.
    """
    from diffdrive.behaviours.common import nearest_obstacle

    d_o, xo, yo = nearest_obstacle(obs, x, y, th)
    d_goal = math.hypot(gx - x, gy - y)
    hold_band = params[hold_band_at]
    seams = [d_goal - params[LIMITS.stop_radius], d_goal - 2e-3]
    seams.append(abs(wrap_angle(math.atan2(gy - y, gx - x) - th)) - math.pi)
    if d_o < math.inf:
        e = abs(wrap_angle(math.atan2(y - yo, x - xo) - th))
        seams.append(e - math.pi if hold_band == 0.0 else e - (math.pi - hold_band))
    return seams


def _rollout(
    law: str,
    params: np.ndarray,
    world: World,
    sensor: str,
    start: Sequence[float],
    goal: Sequence[float],
    steps: int,
    extra_seams: Callable[..., list[float]],
    rng: np.random.Generator,
) -> list[tuple[list[float], list[float], list[float], list[float]]]:
    """Closed-loop samples ``(inputs, state before, state after, command)`` of one behaviour.

    The state columns are the law's declared state fields, in their order.
    """
    from diffdrive.registry import get_controller

    step = get_controller(law).step
    hold_band_at = index_of(get_controller(law).config_cls).hold_band

    x, y, th = start
    gx, gy = goal
    g = np.array([gx, gy, 0.0, 0.0])
    state = np.zeros(state_size(get_controller(law)))
    out = []
    for k in range(steps):
        readings = _sense(world, sensor, x, y, th)
        obs = _obs(readings)
        before = [float(v) for v in state]
        seams = _seams(params, obs, x, y, th, gx, gy, hold_band_at)
        seams += extra_seams(params, state, obs, x, y, th)
        v, omega, _ = step(params, state, pack_observation(0.1 * k, (x, y, th), g[:2], obs), 0.1)
        if not _near_seam(seams, 1e-3):
            inputs = [x, y, th, gx, gy, float(len(readings)), *_padded(readings)]
            out.append((inputs, before, [float(v) for v in state], [v, omega]))
        # a little heading noise, as odometry would give, so the runs do not repeat
        x, y, th = x + 0.1 * v * math.cos(th), y + 0.1 * v * math.sin(th), th + 0.1 * omega
        th += float(rng.normal(0.0, 0.01))
    return out


def _behaviour_runs() -> list[tuple[int, int, str, tuple[float, float, float]]]:
    """(world, start index, sensor) combinations of the behaviour rollouts."""
    starts = ((0.0, 0.0, 0.0), (0.0, 0.2, 0.5), (0.1, 0.9, -0.8))
    return [
        (w, s, sensor, starts[s])
        for w in range(3)
        for s in range(3)
        for sensor in ("nearest", "ring", "sharp")
    ]


def switching_configs() -> list[SwitchingConfig]:
    return [
        SwitchingConfig(),
        SwitchingConfig(
            k_s=0.1,
            k_theta=0.7,
            k_o=0.1,
            k_theta_o=0.7,
            d_avoid=0.10,
            d_clear=0.12,
            hold_band=0.0,
            guard_distance=0.0,
            v_max=0.1,
        ),
        SwitchingConfig(
            k_o=0.3,
            k_theta_o=1.5,
            d_avoid=0.3,
            d_clear=0.4,
            v_max=0.1,
            omega_max=2.0,
            stop_radius=0.04,
            guard_distance=0.1,
            guard_gain=2.0,
        ),
    ]


def boundary_configs() -> list[BoundaryFollowingConfig]:
    return [
        BoundaryFollowingConfig(),
        BoundaryFollowingConfig(
            k_s=0.1,
            k_theta=7.0,
            k_o=0.5,
            k_theta_o=7.0,
            d_avoid=0.04,
            d_follow=0.07,
            hold_band=0.0,
            guard_distance=0.0,
            v_max=0.1,
        ),
        BoundaryFollowingConfig(
            k_theta_o=6.0,
            d_avoid=0.35,
            d_follow=0.6,
            k_d=20.0,
            v_max=0.1,
            omega_max=2.0,
            stop_radius=0.04,
            direction="cw",
        ),
        BoundaryFollowingConfig(direction="ccw", k_d=0.0, progress=0.0),
        Bug2Config(mline_tolerance=0.03),
    ]


def switching_rows(rng: np.random.Generator) -> list[list[float]]:

    def seams(params, state, obs, x, y, th):
        from diffdrive.behaviours.common import nearest_obstacle

        d_o = nearest_obstacle(obs, x, y, th)[0]
        if not d_o < math.inf:
            return []
        out = [d_o - params[SWITCHING_P.d_avoid], d_o - params[SWITCHING_P.d_clear]]
        if state[SWITCHING_S.turn] == 0.0:  # the held turn may be chosen now: goal's side
            out.append(wrap_angle(math.atan2(1.0 - y, 1.0 - x) - th))
        return out

    rows: list[list[float]] = []
    for ci, cfg in enumerate(switching_configs()):
        for w, _, sensor, start in _behaviour_runs():
            world = World.from_spec(BEHAVIOUR_WORLDS[w])
            run = _rollout(
                "switching",
                cfg.pack(),
                world,
                sensor,
                start,
                (1.0, 1.0),
                40,
                seams,
                rng,
            )
            for inputs, before, after, cmd in run[::3]:
                rows.append([float(ci), *inputs, *before, *after, *cmd])
    return rows


def boundary_rows(rng: np.random.Generator) -> list[list[float]]:
    from diffdrive.behaviours.common import nearest_obstacle

    def seams(params, state, obs, x, y, th):
        d_avoid, d_follow = params[BOUNDARY_P.d_avoid], params[BOUNDARY_P.d_follow]
        k_d, progress = params[BOUNDARY_P.k_d], params[BOUNDARY_P.progress]
        mline = params[BOUNDARY_P.mline_tolerance]
        d_o, xo, yo = nearest_obstacle(obs, x, y, th)
        if not d_o < math.inf:
            return []
        d_ref = 0.5 * (d_avoid + d_follow)
        gx, gy = 1.0, 1.0
        out = [d_o - d_avoid, d_o - d_follow, d_o - d_ref]
        out.append(math.cos(math.atan2(gy - y, gx - x) - math.atan2(yo - y, xo - x)) * 10)
        out.append(math.hypot(gx - x, gy - y) - (state[BOUNDARY_S.d_tau] - progress))
        bearing, bao = math.atan2(gy - y, gx - x), math.atan2(y - yo, x - xo)
        ccw = abs(wrap_angle(bao + 0.5 * math.pi - bearing))
        cw = abs(wrap_angle(bao - 0.5 * math.pi - bearing))
        out.append(ccw - cw)
        out.append(abs(k_d * (d_o - d_ref)) - math.pi / 3.0)
        s = state[BOUNDARY_S.direction] if state[BOUNDARY_S.direction] != 0.0 else 1.0
        for sign in (s, -s):
            delta = min(max(k_d * (d_o - d_ref), -math.pi / 3), math.pi / 3)
            out.append(abs(wrap_angle(bao + sign * (0.5 * math.pi + delta) - th)) - math.pi)
        if mline > 0.0 and state[BOUNDARY_S.has_start] != 0.0:
            sx, sy = state[BOUNDARY_S.start_x], state[BOUNDARY_S.start_y]
            lx, ly = gx - sx, gy - sy
            out.append(abs(lx * (y - sy) - ly * (x - sx)) / math.hypot(lx, ly) - mline)
        return out

    rows: list[list[float]] = []
    for ci, cfg in enumerate(boundary_configs()):
        kind = "bug2" if isinstance(cfg, Bug2Config) else "boundary_following"
        for w, _, sensor, start in _behaviour_runs():
            world = World.from_spec(BEHAVIOUR_WORLDS[w])
            run = _rollout(kind, cfg.pack(), world, sensor, start, (1.0, 1.0), 60, seams, rng)
            for inputs, before, after, cmd in run[::3]:
                rows.append([float(ci), *inputs, *before, *after, *cmd])
    return rows


def _config_rows(configs: Sequence[object]) -> list[list[float]]:
    return [[float(v) for v in cfg.pack()] for cfg in configs]  # type: ignore[attr-defined]


_READING_COLS = [f"r{i}_{f}" for i in range(READINGS_MAX) for f in READING_FIELDS]
#: A behaviour sample: which config row, the pose, the goal, the reading count, the readings.
_SAMPLE_COLS = ["config_row", "x", "y", "theta", "gx", "gy", "n_readings", *_READING_COLS]


def _state_cols(names: Sequence[str]) -> list[str]:
    return [f"{n}_in" for n in names] + [f"{n}_out" for n in names]


SECTIONS: list[tuple[str, Sequence[str], Callable[[np.random.Generator], list[list[float]]]]] = [
    ("wrap", ["angle", "wrapped"], wrap_rows),
    (
        "odometry",
        "x y theta ticks_l ticks_r m_per_tick sep method x_out y_out theta_out".split(),
        odometry_rows,
    ),
    (
        "cartesian",
        [*CARTESIAN_PARAMS, *"x y theta gx gy v omega".split()],
        cartesian_rows,
    ),
    (
        "wheel_pi",
        "kp ki pwm_max signed u_in e_in reference measured u_out e_out".split(),
        wheel_pi_rows,
    ),
    (
        "posture",
        [
            *packed_names(PostureConfig),
            "direction_in",
            *"x y theta gx gy gtheta has_theta direction_out mode v omega".split(),
        ],
        posture_rows,
    ),
    (
        "path",
        "index_in x y theta index_out v omega".split(),
        path_rows,
    ),
    ("ir", ["adc", "distance", "flag"], ir_rows),
    (
        "switching_config",
        packed_names(SwitchingConfig),
        lambda rng: _config_rows(switching_configs()),
    ),
    (
        "switching",
        [*_SAMPLE_COLS, *_state_cols(SWITCHING_STATE), "v", "omega"],
        switching_rows,
    ),
    (
        "boundary_config",
        packed_names(BoundaryFollowingConfig),
        lambda rng: _config_rows(boundary_configs()),
    ),
    (
        "boundary",
        [*_SAMPLE_COLS, *_state_cols(BOUNDARY_STATE), "v", "omega"],
        boundary_rows,
    ),
]


#: Tables whose rows start with a config's ``pack()``: table -> (C struct, config class). The
#: C tests fill the struct with the generated ``ddc_vec_<table>_fill``, whose field-to-column
#: lines come from the layout the binding checks (``diffdrive.embedded.layout``), so no test
#: reads a config column by a hand-written index.
CONFIG_TABLES = {
    "cartesian": ("ddc_cartesian_config_t", "diffdrive.controllers.cartesian:CartesianConfig"),
    "posture": ("ddc_posture_config_t", "diffdrive.controllers.posture:PostureConfig"),
    "switching_config": (
        "ddc_switching_config_t",
        "diffdrive.behaviours.switching:SwitchingConfig",
    ),
    "boundary_config": (
        "ddc_boundary_config_t",
        "diffdrive.behaviours.boundary:BoundaryFollowingConfig",
    ),
}


def column(table: str, name: str) -> int:
    """Index of column ``name`` of ``table`` (as ``DDC_VEC_<TABLE>_<NAME>`` in C)."""
    for t, columns, _ in SECTIONS:
        if t == table:
            return list(columns).index(name)
    raise KeyError(table)


def render_fills() -> str:
    """The C fill functions of :data:`CONFIG_TABLES`, from the checked C-Python layout."""
    ffi = cffi.FFI()
    ffi.cdef(_build_ffi.cdef_source())
    plans = layout.check_layouts(ffi)
    out: list[str] = []
    for table, (c_type, config) in CONFIG_TABLES.items():
        cls = config.rsplit(":", 1)[1]
        out += [
            f"/* {c_type} from a row of {table} (columns: {cls}.pack()) */",
            f"static inline void ddc_vec_{table}_fill(const double *p, {c_type} *c)",
            "{",
        ]
        ctypes = {leaf.path: leaf.cname for leaf in layout.leaves(ffi, c_type)}
        for slot in plans[config]:
            path = ".".join(slot.path)
            out.append(f"    c->{path} = ({ctypes[path]})p[{slot.index}];")
        out += ["}", ""]
    return "\n".join(out)


#: Behaviour tables whose rows hold a state before and after the sample: table -> C state
#: struct (held to the law's declared state by :data:`~diffdrive.embedded.layout.STATE_LAYOUTS`).
STATE_TABLES = {"switching": "ddc_switching_t", "boundary": "ddc_boundary_t"}
#: Where a sample's pose and goal come from: C field -> column.
_POSE_COLS = {"x": "x", "y": "y", "theta": "theta"}
_GOAL_COLS = {"x": "gx", "y": "gy"}


def render_state_fills() -> str:
    """C functions that read a behaviour row's inputs and state by column name.

    ``ddc_vec_<table>_sample`` fills the pose, goal and readings and returns the reading
    count; ``ddc_vec_<table>_state_in`` fills the C state struct from the ``*_in`` columns,
    one line per declared state field.
    """
    ffi = cffi.FFI()
    ffi.cdef(_build_ffi.cdef_source())
    reading_types = {leaf.path: leaf.cname for leaf in layout.leaves(ffi, "ddc_reading_t")}
    out: list[str] = []
    for table, c_type in STATE_TABLES.items():
        t = f"DDC_VEC_{table.upper()}"
        out += [
            f"/* pose, goal and readings of a row of {table}; returns the reading count */",
            f"static inline uint8_t ddc_vec_{table}_sample(const double *r, ddc_pose_t *pose,",
            "    ddc_point_t *goal, ddc_reading_t *readings)",
            "{",
        ]
        out += [f"    pose->{f} = (float)r[{t}_{c.upper()}];" for f, c in _POSE_COLS.items()]
        out += [f"    goal->{f} = (float)r[{t}_{c.upper()}];" for f, c in _GOAL_COLS.items()]
        for i in range(READINGS_MAX):
            out += [
                f"    readings[{i}].{f} = ({reading_types[f]})r[{t}_R{i}_{f.upper()}];"
                for f in READING_FIELDS
            ]
        out += [f"    return (uint8_t)r[{t}_N_READINGS];", "}", ""]
        spec = next(x for x in layout.STATE_LAYOUTS if x.c_type == c_type)
        layout.check_state(ffi, spec)
        out += [
            f"/* {c_type} from the *_in columns of a row of {table} (its declared state) */",
            f"static inline void ddc_vec_{table}_state_in(const double *r, {c_type} *s)",
            "{",
        ]
        for leaf in layout.leaves(ffi, c_type):
            name = spec.rename.get(leaf.path, leaf.path)
            out.append(f"    s->{leaf.path} = ({leaf.cname})r[{t}_{name.upper()}_IN];")
        out += ["}", ""]
    return "\n".join(out)


def render() -> str:
    """Return the text of the vectors header."""
    rng = np.random.default_rng(SEED)
    parts = [
        "/* Golden vectors for the firmware host tests.",
        " * Generated by tools/gen_vectors.py from the Python implementations; do not edit.",
        f" * Compare with |c - ref| <= DDC_VEC_ATOL + DDC_VEC_RTOL * |ref|. Seed {SEED}. */",
        "#ifndef DDC_VECTORS_H",
        "#define DDC_VECTORS_H",
        "",
        "#include <math.h>",
        "",
        "/* the square of Fig 4.29 [m], lookahead 0.1 m, k_s 0.2, k_theta 1, stop radius 0.04 */",
        f"#define DDC_VEC_SQUARE_N {len(SQUARE)}",
        "static const double ddc_vec_square[DDC_VEC_SQUARE_N][2] = {"
        + ", ".join(f"{{{_fmt(a)}, {_fmt(b)}}}" for a, b in SQUARE)
        + "};",
        "",
        f"#define DDC_VEC_ATOL {ATOL!r}",
        f"#define DDC_VEC_RTOL {RTOL!r}",
        f"#define DDC_VEC_BEHAVIOUR_ATOL {BEHAVIOUR_ATOL!r}",
        f"#define DDC_VEC_BEHAVIOUR_RTOL {BEHAVIOUR_RTOL!r}",
        f"#define DDC_VEC_READINGS_MAX {READINGS_MAX}",
        "",
    ]
    for name, columns, make in SECTIONS:
        parts.append(_table(name, columns, make(rng)))
    parts.append(render_fills())
    parts.append(render_state_fills())
    parts.append("#endif /* DDC_VECTORS_H */")
    text = "\n".join(parts) + "\n"
    defined = re.findall(r"^#define (\w+)", text, re.M)
    twice = sorted({d for d in defined if defined.count(d) > 1})
    if twice:  # a column named like a table's own define (``n``, ``cols``)
        raise ValueError(f"names defined twice: {', '.join(twice)}")
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if the header is stale")
    args = parser.parse_args(argv)
    outputs = {HEADER: render(), SHARP_HEADER: render_sharp_table()}
    if args.check:
        stale = [p for p, text in outputs.items() if not p.exists() or p.read_text() != text]
        for p in stale:
            print(f"{p} is stale: run python tools/gen_vectors.py", file=sys.stderr)
        return 1 if stale else 0
    for path, text in outputs.items():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        print(f"wrote {path.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""The C structs held to the Python declarations field by field: swaps on either side fail.

Each C-side mutation edits a copy of ``firmware/src`` and declares it with the same code the
build uses (``_build_ffi.cdef_source``); cffi then lays the structs out by the C rules, with no
compiler run. Each Python-side mutation changes the order a config packs its fields in, as a
swap in the law's declaration would.
"""

from __future__ import annotations

import dataclasses
import math
import re
import shutil
import sys
import types
from pathlib import Path

import cffi
import numpy as np
import pytest

from diffdrive.behaviours.boundary import BoundaryFollowingConfig
from diffdrive.behaviours.switching import SwitchingConfig
from diffdrive.controllers.cartesian import CartesianConfig
from diffdrive.controllers.path import PathConfig
from diffdrive.controllers.posture import PostureConfig
from diffdrive.controllers.tracking import TrackingConfig
from diffdrive.embedded import _build_ffi, layout
from diffdrive.embedded.layout import LayoutError, check_layouts

SRC = Path(__file__).resolve().parents[2] / "firmware" / "src"


def _ffi(src: Path = SRC) -> cffi.FFI:
    ffi = cffi.FFI()
    ffi.cdef(_build_ffi.cdef_source(src))
    return ffi


@pytest.fixture(scope="module")
def real_ffi() -> cffi.FFI:
    return _ffi()


def _mutated(tmp_path: Path, header: str, old: str, new: str) -> cffi.FFI:
    copy = tmp_path / "src"
    shutil.copytree(SRC, copy)
    path = copy / header
    text = path.read_text()
    assert old in text, f"{old!r} not in {header}: the mutation no longer applies"
    path.write_text(text.replace(old, new, 1))
    return _ffi(copy)


def _swap_lines(text: str, a: str, b: str) -> tuple[str, str]:
    """The declaration lines of fields ``a`` and ``b``."""
    la = re.search(rf"^ *[\w *]+?\b{a};.*$", text, re.M)
    lb = re.search(rf"^ *[\w *]+?\b{b};.*$", text, re.M)
    assert la is not None
    assert lb is not None
    return la.group(0), lb.group(0)


def _swapped(tmp_path: Path, header: str, a: str, b: str) -> cffi.FFI:
    copy = tmp_path / "src"
    shutil.copytree(SRC, copy)
    path = copy / header
    text = path.read_text()
    la, lb = _swap_lines(text, a, b)
    path.write_text(text.replace(la, "\0").replace(lb, la).replace("\0", lb))
    return _ffi(copy)


def test_the_real_headers_match_the_python_declarations(real_ffi):
    plans = check_layouts(real_ffi)
    # slot k of pack() fills field k: worked out from CartesianConfig.pack()'s documented order
    cart = plans["diffdrive.controllers.cartesian:CartesianConfig"]
    assert [(s.path, s.index) for s in cart] == [
        (("k_s",), 0),
        (("k_theta",), 1),
        (("v_max",), 2),
        (("omega_max",), 3),
        (("stop_radius",), 4),
        (("singular_radius",), 5),
    ]
    # boundary following packs direction as slot 16; C keeps the code last
    bf = plans["diffdrive.behaviours.boundary:BoundaryFollowingConfig"]
    assert bf[-1].path == ("direction",)
    assert bf[-1].index == 16
    assert bf[-1].integer


@pytest.mark.parametrize(
    ("header", "a", "b", "struct"),
    [
        ("ddc_cartesian.h", "k_s", "k_theta", "ddc_cartesian_config_t"),
        ("ddc_cartesian.h", "stop_radius", "singular_radius", "ddc_cartesian_config_t"),
        ("ddc_posture.h", "v_max", "omega_max", "ddc_posture_config_t"),
        ("ddc_switching.h", "d_avoid", "d_clear", "ddc_switching_config_t"),
        ("ddc_boundary.h", "k_o", "k_theta_o", "ddc_boundary_config_t"),
        ("ddc_boundary.h", "progress", "mline_tolerance", "ddc_boundary_config_t"),
        ("ddc_path.h", "waypoints", "count", "ddc_path_config_t"),
        # the shared block of both behaviours, and the block on its own
        ("ddc_avoid_common.h", "guard_distance", "guard_gain", "ddc_switching_config_t"),
        ("ddc_avoid_common.h", "v_max", "omega_max", "ddc_avoid_limits_t vs AvoidLimits"),
        ("ddc_avoid_common.h", "stop_radius", "guard_distance", "ddc_boundary_config_t"),
        ("ddc_switching.h", "k_theta_o", "hold_band", "ddc_switching_config_t"),
        ("ddc_boundary.h", "d_follow", "k_d", "ddc_boundary_config_t vs Bug2Config"),
        ("ddc_boundary.h", "mline_tolerance", "hold_band", "ddc_boundary_config_t"),
        ("ddc_wheel_pi.h", "kp", "ki", "ddc_wheel_pi_config_t"),
        ("ddc_limiter.h", "max_value", "max_rate", "ddc_limiter_config_t"),
        ("ddc_tracking.h", "k_x", "k_y", "ddc_tracking_config_t"),
        ("ddc_tracking.h", "reference", "speed", "ddc_tracking_config_t"),
    ],
)
def test_two_c_fields_swapped_fail_the_check(tmp_path, header, a, b, struct):
    ffi = _swapped(tmp_path, header, a, b)
    with pytest.raises(LayoutError, match=re.escape(struct)):
        check_layouts(ffi)


def test_the_message_names_the_fields_and_the_slots(tmp_path):
    ffi = _swapped(tmp_path, "ddc_cartesian.h", "k_s", "k_theta")
    with pytest.raises(LayoutError) as info:
        check_layouts(ffi)
    msg = str(info.value)
    assert "ddc_cartesian_config_t vs CartesianConfig" in msg
    assert "k_theta: pack() slot 0 holds field 'k_s', C expects 'k_theta'" in msg
    # the same struct nested in the path and behaviour configs fails there too
    assert "ddc_path_config_t vs PathConfig: law.k_theta: pack() slot 0 holds field 'k_s'" in msg
    assert "ddc_switching_config_t vs SwitchingConfig: goal_law.k_theta: pack() slot 5" in msg


def test_a_renamed_c_field_fails(tmp_path):
    ffi = _mutated(tmp_path, "ddc_switching.h", "float d_clear;", "float d_exit;")
    with pytest.raises(LayoutError, match=r"d_exit: SwitchingConfig has no field 'd_exit'"):
        check_layouts(ffi)


def test_a_changed_c_type_fails(tmp_path):
    ffi = _mutated(tmp_path, "ddc_posture.h", "uint8_t allow_reverse;", "float allow_reverse;")
    with pytest.raises(LayoutError, match=r"allow_reverse: C type float, the Python side needs"):
        check_layouts(ffi)


def test_a_double_where_the_python_side_packs_float_fails(tmp_path):
    ffi = _mutated(tmp_path, "ddc_cartesian.h", "float k_theta;", "double k_theta;")
    with pytest.raises(LayoutError, match=r"k_theta: C type double"):
        check_layouts(ffi)


def test_a_new_c_field_without_a_python_twin_fails(tmp_path):
    ffi = _mutated(
        tmp_path, "ddc_switching.h", "float hold_band;", "float hold_band;\n    float extra;"
    )
    with pytest.raises(LayoutError, match=r"SwitchingConfig\.pack\(\) has 16 values, the C"):
        check_layouts(ffi)


def test_a_state_field_the_python_side_reads_must_exist(tmp_path):
    ffi = _mutated(tmp_path, "ddc_boundary.h", "float d_tau;", "float d_leave;")
    with pytest.raises(LayoutError, match=r"ddc_boundary_t: d_tau: missing"):
        check_layouts(ffi)


def test_a_reading_field_with_another_type_fails(tmp_path):
    ffi = _mutated(tmp_path, "ddc_avoid_common.h", "uint8_t flag;", "uint16_t flag;")
    with pytest.raises(LayoutError, match=r"ddc_reading_t: flag: C type uint16_t"):
        check_layouts(ffi)


def _swap_pack(monkeypatch, cls, i: int, j: int) -> None:
    original = cls.pack

    def swapped(self):
        p = np.array(original(self), dtype=float)
        p[[i, j]] = p[[j, i]]
        return p

    monkeypatch.setattr(cls, "pack", swapped)


@pytest.mark.parametrize(
    ("cls", "i", "j", "struct"),
    [
        (CartesianConfig, 0, 1, "ddc_cartesian_config_t"),
        (PostureConfig, 2, 3, "ddc_posture_config_t"),
        (PostureConfig, 5, 6, "ddc_posture_config_t"),  # a float and the flag
        (PathConfig, 4, 6, "ddc_path_config_t"),
        (SwitchingConfig, 13, 14, "ddc_switching_config_t"),
        (SwitchingConfig, 3, 4, "ddc_switching_config_t"),
        (BoundaryFollowingConfig, 11, 12, "ddc_boundary_config_t"),
        (BoundaryFollowingConfig, 14, 15, "ddc_boundary_config_t"),
        (TrackingConfig, 0, 1, "ddc_tracking_config_t"),
    ],
)
def test_two_python_fields_swapped_fail_the_check(monkeypatch, real_ffi, cls, i, j, struct):
    _swap_pack(monkeypatch, cls, i, j)
    with pytest.raises(LayoutError, match=re.escape(f"{struct} vs {cls.__name__}")):
        check_layouts(real_ffi)


def _declare_tracking(gains: tuple[str, str, str]) -> type:
    """TrackingConfig declared again, its three gains in the order given."""
    from diffdrive.law import declare, param

    ns: dict[str, object] = {
        "reference": param("circle", kind="choice", choices=("line", "circle", "eight"), doc="r"),
        "speed": param(0.1, gt=0, doc="v_r"),
        "size": param(0.5, gt=0, doc="size"),
        "center_x": param(0.0, doc="x"),
        "center_y": param(0.0, doc="y"),
        **{g: param(1.0 + i, gt=0, doc=g) for i, g in enumerate(gains)},
        "v_max": param(math.inf, gt=0, inf=True, doc="v_max"),
        "omega_max": param(math.inf, gt=0, inf=True, doc="omega_max"),
    }
    names = ["reference", "speed", "size", "center_x", "center_y", *gains, "v_max", "omega_max"]
    ns["__annotations__"] = {n: (str if n == "reference" else float) for n in names}
    return declare(type("TrackingConfig", (), ns))


def test_a_declaration_is_held_to_its_c_twin_and_a_swap_in_it_fails(real_ffi, monkeypatch):
    # the law declarations pack their parameters in field order: declared in the C order the
    # tracking config passes; with two gains swapped in the declaration it fails
    module = types.ModuleType("declared")
    monkeypatch.setitem(sys.modules, "declared", module)
    spec = layout.ConfigLayout(
        "ddc_tracking_config_t", "declared:TrackingConfig", c_types={"reference": "float"}
    )
    module.TrackingConfig = _declare_tracking(("k_x", "k_y", "k_theta"))  # type: ignore[attr-defined]
    assert [s.index for s in layout.check_config(real_ffi, spec)] == list(range(10))
    module.TrackingConfig = _declare_tracking(("k_y", "k_x", "k_theta"))  # type: ignore[attr-defined]
    with pytest.raises(LayoutError, match=r"k_x: pack\(\) slot 5 holds field 'k_y'"):
        layout.check_config(real_ffi, spec)


def test_packed_fields_names_every_slot_of_the_real_configs():
    # read off the pack() methods: every float field once, the flag and the choice as codes
    assert layout.packed_fields(PostureConfig) == [
        "k_s",
        "k_theta",
        "v_max",
        "omega_max",
        "stop_radius",
        "singular_radius",
        "allow_reverse",
    ]
    bf = layout.packed_fields(BoundaryFollowingConfig)
    assert bf[:5] == ["v_max", "omega_max", "stop_radius", "guard_distance", "guard_gain"]
    assert bf[5:7] == ["k_s", "k_theta"]
    # the go-to-goal block's open limits: declared fixed values, named like parameters
    assert bf[7:11] == ["goal_v_max", "goal_omega_max", "goal_stop_radius", "goal_singular_radius"]
    assert bf[16] == "direction"
    assert bf[18] == "mline_tolerance"  # boundary following's: a fixed 0


def test_expected_offsets_follow_natural_alignment(real_ffi):
    # ddc_path_config_t: 7 floats (28 bytes), the pointer aligned to its size, then a byte
    ptr = real_ffi.sizeof("void *")
    offsets = {leaf.path: leaf.offset for leaf in layout.leaves(real_ffi, "ddc_path_config_t")}
    assert offsets["lookahead"] == 24
    assert offsets["waypoints"] == -(-28 // ptr) * ptr
    assert offsets["count"] == offsets["waypoints"] + ptr


def test_avr_offsets_of_the_mode_bytes_the_hil_reads(real_ffi):
    # avr-gcc aligns to 1 byte: ddc_posture_t is {int8 direction, uint8 mode}
    assert layout.avr_offset(real_ffi, "ddc_posture_t", "mode") == 1
    assert layout.avr_offset(real_ffi, "ddc_boundary_t", "mode") == 0
    # d_tau follows four single bytes: 4 on the AVR, and 4 here too
    assert layout.avr_offset(real_ffi, "ddc_boundary_t", "d_tau") == 4
    with pytest.raises(LayoutError, match=r"waypoints \(ddc_point_t \*\)"):
        layout.avr_offset(real_ffi, "ddc_path_config_t", "count")


def test_a_documented_rename_maps_a_c_name_to_its_python_field(tmp_path):
    ffi = _mutated(tmp_path, "ddc_switching.h", "float d_clear;", "float d_exit;")
    # the goal block is renamed (goal_law.v_max -> goal_v_max), as in the package's layout
    goal = next(x for x in layout.CONFIG_LAYOUTS if x.c_type == "ddc_switching_config_t")
    plain = layout.ConfigLayout(
        "ddc_switching_config_t",
        "diffdrive.behaviours.switching:SwitchingConfig",
        rename=goal.rename,
    )
    renamed = dataclasses.replace(plain, rename={**goal.rename, "d_exit": "d_clear"})
    with pytest.raises(LayoutError, match="d_exit"):
        layout.check_config(ffi, plain)
    plan = layout.check_config(ffi, renamed)
    assert [s.index for s in plan if s.path == ("d_exit",)] == [14]  # SwitchingConfig.pack()[14]


def test_a_name_map_entry_for_a_field_c_lacks_fails(real_ffi):
    spec = layout.ConfigLayout(
        "ddc_cartesian_config_t",
        "diffdrive.controllers.cartesian:CartesianConfig",
        rename={"k_gain": "k_s"},
    )
    with pytest.raises(LayoutError, match=r"the name map names 'k_gain'"):
        layout.check_config(real_ffi, spec)


def test_an_offset_that_natural_alignment_does_not_give_fails():
    # the same names, order and types, packed without padding: the pointer of the path
    # config moves from 32 (aligned to 8 after 7 floats) to 28
    ffi = cffi.FFI()
    ffi.cdef(_build_ffi.cdef_source(SRC), packed=True)
    with pytest.raises(LayoutError, match=r"ddc_path_config_t vs PathConfig: waypoints: at offset"):
        check_layouts(ffi)


# ---- the behaviours' declarations: the shared block, the goal block, the state -------------


def _declared_switching(order: tuple[str, ...]) -> type:
    """SwitchingConfig declared again on the real shared and goal blocks, own fields in order."""
    from diffdrive.behaviours.laws import GoalBlockConfig
    from diffdrive.law import declare, param

    defaults = {"k_o": 0.5, "k_theta_o": 1.0, "d_avoid": 0.12, "d_clear": 0.15, "hold_band": 0.3}
    ns: dict[str, object] = {n: param(defaults[n], ge=0, doc=n) for n in order}
    ns["__annotations__"] = dict.fromkeys(order, float)
    return declare(type("SwitchingConfig", (GoalBlockConfig,), ns))


def _declared_limits(order: tuple[str, ...]) -> type:
    from diffdrive.law import declare, param

    ns: dict[str, object] = {n: param(1.0, gt=0, inf=True, doc=n) for n in order}
    ns["__annotations__"] = dict.fromkeys(order, float)
    return declare(type("AvoidLimits", (), ns))


def test_a_behaviour_declaration_is_held_to_its_c_twin_and_a_swap_in_it_fails(
    real_ffi, monkeypatch
):
    module = types.ModuleType("declared_behaviour")
    monkeypatch.setitem(sys.modules, "declared_behaviour", module)
    real = next(x for x in layout.CONFIG_LAYOUTS if x.c_type == "ddc_switching_config_t")
    spec = dataclasses.replace(real, config="declared_behaviour:SwitchingConfig")
    own = ("k_o", "k_theta_o", "d_avoid", "d_clear", "hold_band")
    module.SwitchingConfig = _declared_switching(own)  # type: ignore[attr-defined]
    # 5 shared + 6 goal-block + 5 own floats, C field k from slot k
    assert [s.index for s in layout.check_config(real_ffi, spec)] == list(range(16))
    module.SwitchingConfig = _declared_switching(  # type: ignore[attr-defined]
        ("k_o", "k_theta_o", "d_clear", "d_avoid", "hold_band")
    )
    with pytest.raises(LayoutError, match=r"d_avoid: pack\(\) slot 13 holds field 'd_clear'"):
        layout.check_config(real_ffi, spec)


def test_a_swap_in_the_shared_block_declaration_fails(real_ffi, monkeypatch):
    module = types.ModuleType("declared_limits")
    monkeypatch.setitem(sys.modules, "declared_limits", module)
    spec = layout.ConfigLayout("ddc_avoid_limits_t", "declared_limits:AvoidLimits")
    names = ("v_max", "omega_max", "stop_radius", "guard_distance", "guard_gain")
    module.AvoidLimits = _declared_limits(names)  # type: ignore[attr-defined]
    assert [s.index for s in layout.check_config(real_ffi, spec)] == [0, 1, 2, 3, 4]
    module.AvoidLimits = _declared_limits(  # type: ignore[attr-defined]
        ("v_max", "omega_max", "stop_radius", "guard_gain", "guard_distance")
    )
    with pytest.raises(LayoutError, match=r"guard_distance: pack\(\) slot 3 holds field"):
        layout.check_config(real_ffi, spec)


def test_the_shared_block_is_one_declaration_every_behaviour_starts_with():
    from diffdrive.behaviours.common import LIMITS, AvoidLimits
    from diffdrive.behaviours.dispatch import BUILTIN_BEHAVIOURS
    from diffdrive.law import index_of

    for law in BUILTIN_BEHAVIOURS:
        assert issubclass(law.config_cls, AvoidLimits), law.name
        assert tuple(index_of(law.config_cls))[: len(LIMITS)] == tuple(LIMITS), law.name
        assert index_of(law.config_cls)._fields[: len(LIMITS)] == LIMITS._fields, law.name


def test_a_state_field_renamed_in_c_fails(tmp_path):
    ffi = _mutated(tmp_path, "ddc_switching.h", "int8_t turn;", "int8_t held;")
    with pytest.raises(LayoutError) as info:
        check_layouts(ffi)
    msg = str(info.value)
    assert "ddc_switching_t: turn: missing" in msg
    assert "held: not a declared state field" in msg


def test_a_state_field_with_another_c_type_fails(tmp_path):
    ffi = _mutated(tmp_path, "ddc_boundary.h", "int8_t turn;  ", "uint8_t turn; ")
    with pytest.raises(LayoutError, match=r"ddc_boundary_t: turn: C type uint8_t, expected int8_t"):
        check_layouts(ffi)


def test_a_state_field_renamed_in_the_declaration_fails(real_ffi, monkeypatch):
    from diffdrive.behaviours import boundary

    names = tuple("x_hit" if n == "start_x" else n for n in boundary.BOUNDARY_STATE)
    monkeypatch.setattr(boundary, "BOUNDARY_STATE", names)
    with pytest.raises(LayoutError) as info:
        check_layouts(real_ffi)
    assert "ddc_boundary_t: x_hit: missing" in str(info.value)
    assert "start.x: not a declared state field" in str(info.value)

"""The firmware's C structs held to the Python declarations, field by field.

The binding (:mod:`diffdrive.embedded.binding`) is compiled from the firmware's headers, so
C and the binding cannot disagree about a struct. What still can drift is the C struct and the
Python side that it twins: the headers promise that each config struct keeps the order in
which the Python config packs its parameters (``pack()``, the order the compiled kernels, the
golden vectors and the firmware's tests read), and the ``firmware.*`` controllers fill the C
structs from those packed values. :func:`check_layouts` checks every field of every struct the
Python side uses: its name, its position, its C type and its byte offset.

How a config struct is compared (:class:`ConfigLayout`)
    The Python side is the config class itself: its fields (``dataclasses.fields``) and their
    types, and the order ``pack()`` writes them in, found by packing a copy of the config whose
    float fields hold distinct marker values (and whose flags and choices are flipped one at a
    time). The C side is the struct's fields in declaration order, nested structs flattened
    (``limits.v_max``). Field ``k`` of the C struct must then hold slot ``k`` of ``pack()``,
    except where the layout's name map says otherwise:

    - ``rename``: C field -> Python field, where the names differ;
    - ``unnamed``: C fields that hold a packed value no Python field names (the go-to-goal
      block's open limits, a value derived from other fields);
    - ``external``: C fields that are not in ``pack()`` at all (the waypoint pointer and
      count), with the C type the binding expects; they come last, in the map's order;
    - ``last``: code fields (a ``bool`` or a choice of strings, ``uint8_t`` in C) that the C
      struct keeps after its floats, where a byte packs without padding (boundary following's
      ``direction``);
    - ``c_types``: C fields stored otherwise than the type rule below says (the tracking
      law's ``reference``, a choice the C twin keeps as the float it is packed as).

    Types: a ``float`` field is C ``float``, a ``bool`` or a choice is ``uint8_t``, an ``int``
    any fixed-width integer. Offsets: each field's byte offset must be where natural
    alignment of the expected types puts it (no packing pragma, no hidden padding).

Keyword-built structs (:class:`KeywordLayout`)
    The wheel PI, the limiter and the odometry config are built from a binding function's
    keyword parameters: the C fields, in order, must be those parameters, in order.

Read structs (:class:`FieldsLayout`)
    State structs and readings are written and read by name: each field the Python side uses
    must exist with its C type.

State structs of the behaviours (:class:`StateLayout`)
    Held to the law's declared state fields both ways: every declared field is a C field and
    every C field a declared one, with its C type and natural offset.

A mismatch raises :class:`LayoutError` listing every field that differs.
"""

from __future__ import annotations

import copy
import dataclasses
import importlib
import inspect
import typing
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, get_args, get_origin

import numpy as np

__all__ = [
    "CONFIG_LAYOUTS",
    "FIELDS_LAYOUTS",
    "KEYWORD_LAYOUTS",
    "STATE_LAYOUTS",
    "ConfigLayout",
    "FieldsLayout",
    "KeywordLayout",
    "LayoutError",
    "Leaf",
    "Slot",
    "StateLayout",
    "avr_offset",
    "check_config",
    "check_fields",
    "check_keywords",
    "check_layouts",
    "check_state",
    "leaves",
    "packed_fields",
]


class LayoutError(ValueError):
    """A C struct and its Python twin disagree; the message lists every field that does."""


@dataclass(frozen=True)
class ConfigLayout:
    """A C config struct and the Python config class whose ``pack()`` it mirrors.

    Parameters
    ----------
    c_type : str
        The C typedef, e.g. ``"ddc_cartesian_config_t"``.
    config : str
        ``"module:Class"`` of the Python config (imported when checked).
    rename : mapping of str to str
        C field path -> Python field name, where they differ (default: the same name as the
        path's last part, ``limits.v_max`` -> ``v_max``).
    unnamed : tuple of str
        C field paths that hold a packed value no Python field names.
    external : mapping of str to str
        C field paths outside ``pack()`` -> the C type the binding fills them with; they
        follow the packed fields, in this order.
    last : tuple of str
        Python code fields (``bool`` or a choice) that the C struct keeps after all the others
        (where a byte packs without padding), wherever ``pack()`` puts them.
    c_types : mapping of str to str
        C field path -> its C type, where the C twin stores a field otherwise than the
        type rule says (a choice kept as the float it is packed as).
    """

    c_type: str
    config: str
    rename: Mapping[str, str] = field(default_factory=dict)
    unnamed: tuple[str, ...] = ()
    external: Mapping[str, str] = field(default_factory=dict)
    last: tuple[str, ...] = ()
    c_types: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class KeywordLayout:
    """A C struct built from the keyword parameters of a binding function.

    Parameters
    ----------
    c_type : str
        The C typedef.
    function : str
        ``"module:qualified.name"`` of the function (or class) whose parameters name the
        fields.
    """

    c_type: str
    function: str


@dataclass(frozen=True)
class FieldsLayout:
    """A C struct the Python side reads and writes by name: field -> C type."""

    c_type: str
    fields: Mapping[str, str]


@dataclass(frozen=True)
class StateLayout:
    """A C state struct and a law's declared state fields (:attr:`diffdrive.law.Law.state`).

    Every declared state field must be a C field and every C field a declared state field
    (nested structs flattened, ``rename`` mapping a C path to the state name where they
    differ), each of the C type the binding reads it as (``types``, by C path), at the
    offset natural alignment gives. The order may differ: the C state keeps its mode first,
    where a debugger or the emulator reads it.

    Parameters
    ----------
    c_type : str
        The C typedef.
    state : str
        ``"module:NAME"`` of the tuple of state names.
    types : mapping of str to str
        C field path -> its C type.
    rename : mapping of str to str
        C field path -> state name, where they differ.
    """

    c_type: str
    state: str
    types: Mapping[str, str]
    rename: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Leaf:
    """One scalar (or pointer, or array) field of a C struct, nested structs flattened."""

    path: str  # "limits.v_max"
    cname: str  # the C type as cffi spells it: "float", "uint8_t", "ddc_point_t *"
    kind: str  # cffi's kind: "primitive", "pointer", "array"
    offset: int  # bytes from the start of the outermost struct
    size: int


@dataclass(frozen=True)
class Slot:
    """Where the binding takes a C field's value from: a slot of ``pack()``."""

    path: tuple[str, ...]
    index: int
    integer: bool


#: The go-to-goal block of a behaviour (``goal_law``, a ``ddc_cartesian_config_t``): its
#: gains are the behaviour's own ``k_s`` and ``k_theta``, its limits the declared fixed
#: ``goal_*`` values (:class:`diffdrive.behaviours.laws.GoalBlockConfig`).
_GOAL_LAW = {
    "goal_law.k_s": "k_s",
    "goal_law.k_theta": "k_theta",
    "goal_law.v_max": "goal_v_max",
    "goal_law.omega_max": "goal_omega_max",
    "goal_law.stop_radius": "goal_stop_radius",
    "goal_law.singular_radius": "goal_singular_radius",
}
_BEHAVIOURS = "diffdrive.behaviours"

#: Every config struct with a Python config twin (the ``firmware.*`` controllers fill the
#: first five from it).
CONFIG_LAYOUTS: tuple[ConfigLayout, ...] = (
    ConfigLayout("ddc_cartesian_config_t", "diffdrive.controllers.cartesian:CartesianConfig"),
    ConfigLayout("ddc_posture_config_t", "diffdrive.controllers.posture:PostureConfig"),
    ConfigLayout(
        "ddc_path_config_t",
        "diffdrive.controllers.path:PathConfig",
        external={"waypoints": "ddc_point_t *", "count": "uint8_t"},
    ),
    # the block every behaviour's parameters start with, declared once
    ConfigLayout("ddc_avoid_limits_t", f"{_BEHAVIOURS}.common:AvoidLimits"),
    ConfigLayout(
        "ddc_switching_config_t", f"{_BEHAVIOURS}.switching:SwitchingConfig", rename=_GOAL_LAW
    ),
    ConfigLayout(
        "ddc_boundary_config_t",
        f"{_BEHAVIOURS}.boundary:BoundaryFollowingConfig",
        rename=_GOAL_LAW,
        last=("direction",),
    ),
    ConfigLayout(
        "ddc_boundary_config_t",
        f"{_BEHAVIOURS}.boundary:Bug2Config",
        rename=_GOAL_LAW,
        last=("direction",),
    ),
    ConfigLayout(
        "ddc_tracking_config_t",
        "diffdrive.controllers.tracking:TrackingConfig",
        c_types={"reference": "float"},
    ),
)

#: C structs built from a binding function's keyword parameters.
KEYWORD_LAYOUTS: tuple[KeywordLayout, ...] = (
    KeywordLayout("ddc_wheel_pi_config_t", "diffdrive.embedded.binding:WheelPIC"),
    KeywordLayout("ddc_limiter_config_t", "diffdrive.embedded.binding:LimiterC"),
    KeywordLayout("ddc_odometry_config_t", "diffdrive.embedded.binding:c_odometry_increment"),
)

#: C structs read and written by name, with the fields the Python side uses.
FIELDS_LAYOUTS: tuple[FieldsLayout, ...] = (
    FieldsLayout("ddc_pose_t", {"x": "float", "y": "float", "theta": "float"}),
    FieldsLayout("ddc_point_t", {"x": "float", "y": "float"}),
    FieldsLayout("ddc_twist_t", {"v": "float", "omega": "float"}),
    # one row of the observation array: range, angle, mount (x, y), flag
    FieldsLayout(
        "ddc_reading_t",
        {
            "range": "float",
            "angle": "float",
            "mount_x": "float",
            "mount_y": "float",
            "flag": "uint8_t",
        },
    ),
    FieldsLayout("ddc_wheel_pi_t", {"output": "float", "last_error": "float"}),
    FieldsLayout("ddc_limiter_t", {"value": "float"}),
    FieldsLayout("ddc_posture_t", {"direction": "int8_t", "mode": "uint8_t"}),
    FieldsLayout("ddc_path_t", {"index": "uint8_t"}),
)

#: C state structs held to a behaviour's declared state fields.
STATE_LAYOUTS: tuple[StateLayout, ...] = (
    StateLayout(
        "ddc_switching_t",
        f"{_BEHAVIOURS}.switching:SWITCHING_STATE",
        {"mode": "uint8_t", "turn": "int8_t"},
    ),
    StateLayout(
        "ddc_boundary_t",
        f"{_BEHAVIOURS}.boundary:BOUNDARY_STATE",
        {
            "mode": "uint8_t",
            "direction": "int8_t",
            "has_start": "uint8_t",
            "turn": "int8_t",
            "d_tau": "float",
            "start.x": "float",
            "start.y": "float",
        },
        rename={"start.x": "start_x", "start.y": "start_y"},
    ),
)

_INTEGERS = {"uint8_t": 1, "int8_t": 1, "uint16_t": 2, "int16_t": 2, "uint32_t": 4, "int32_t": 4}
_SCALARS = {"float": 4, **_INTEGERS}


def _resolve(spec: str) -> Any:
    module, _, name = spec.partition(":")
    obj: Any = importlib.import_module(module)
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj


def leaves(ffi: Any, c_type: str) -> list[Leaf]:
    """The fields of ``c_type`` in declaration order, nested structs flattened.

    Parameters
    ----------
    ffi : cffi.FFI
        An FFI that declares the type (the compiled extension's, or one built from headers).
    c_type : str
        The struct's typedef name.
    """
    out: list[Leaf] = []

    def walk(ctype: Any, prefix: str, base: int) -> None:
        for name, f in ctype.fields:
            t = f.type
            path = f"{prefix}{name}"
            if t.kind == "struct":
                walk(t, f"{path}.", base + f.offset)
            else:
                out.append(Leaf(path, t.cname, t.kind, base + f.offset, ffi.sizeof(t)))

    walk(ffi.typeof(c_type), "", 0)
    return out


def _is_code(annotation: Any) -> bool:
    return annotation is bool or get_origin(annotation) is Literal or annotation is str


def _c_type_for(annotation: Any) -> tuple[str, ...]:
    """The C types a Python field of this annotation may take."""
    if _is_code(annotation):
        return ("uint8_t",)
    if annotation is int:
        return tuple(_INTEGERS)
    return ("float",)


def _example(cls: type) -> Any:
    params = cls.example_params() if hasattr(cls, "example_params") else {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return cls(**params)


def _alternatives(f: dataclasses.Field[Any], annotation: Any, value: Any) -> list[Any]:
    if annotation is bool:
        return [not value]
    if get_origin(annotation) is Literal:
        return [a for a in get_args(annotation) if a != value]
    if annotation is str:  # a choice declared with param(kind="choice", choices=...)
        choices = f.metadata.get("diffdrive", {}).get("choices", ())
        return [a for a in choices if a != value]
    return []


def packed_fields(cls: type) -> list[str | None]:
    """Name the Python field each slot of ``cls.pack()`` holds (None: no field names it).

    A valid instance (``cls.example_params()`` or the defaults) is copied with distinct marker
    values in its ``float`` and ``int`` fields, bypassing validation, and packed: a slot
    holding a marker is that field's. Each ``bool`` and choice field is then changed in turn;
    the slots that change are its. Slots holding constants or values derived from several
    fields stay None.

    Parameters
    ----------
    cls : type
        A frozen dataclass config with a ``pack()`` method.

    Returns
    -------
    list of str or None
        One entry per packed value.
    """
    hints = typing.get_type_hints(cls)
    base = _example(cls)
    probe = copy.copy(base)
    markers: dict[float, str] = {}
    for i, f in enumerate(dataclasses.fields(cls)):
        if hints[f.name] in (float, int):
            marker = 4096.0 + 8.0 * i  # exact in float and double, far from any default
            object.__setattr__(probe, f.name, int(marker) if hints[f.name] is int else marker)
            markers[marker] = f.name
    ref = np.asarray(probe.pack(), dtype=float)
    slots: list[str | None] = [markers.get(float(v)) for v in ref]
    for f in dataclasses.fields(cls):
        for alt in _alternatives(f, hints[f.name], getattr(base, f.name)):
            other = copy.copy(probe)
            object.__setattr__(other, f.name, alt)
            moved = np.asarray(other.pack(), dtype=float)
            if moved.shape == ref.shape:
                for j in np.flatnonzero(moved != ref):
                    slots[int(j)] = f.name
    return slots


def _expected_offsets(ffi: Any, c_type: str, types: Mapping[str, str]) -> dict[str, int]:
    """Offsets natural alignment gives the fields of ``c_type`` with the expected types."""
    ptr = ffi.sizeof("void *")

    def size_align(cname: str) -> tuple[int, int]:
        if cname.endswith("*"):
            return ptr, ptr
        n = _SCALARS.get(cname)
        if n is None:  # an array or an unknown type: take the compiler's word for its size
            t = ffi.typeof(cname)
            return ffi.sizeof(t), ffi.alignof(t)
        return n, n

    def measure(ctype: Any, prefix: str) -> tuple[int, int, dict[str, int]]:
        offset, align, rel = 0, 1, {}
        for name, f in ctype.fields:
            path = f"{prefix}{name}"
            if f.type.kind == "struct":
                # a nested struct is aligned as its widest member and padded to it
                size, a, sub = measure(f.type, f"{path}.")
                offset = _round_up(offset, a)
                rel.update({k: offset + v for k, v in sub.items()})
            else:
                size, a = size_align(types.get(path, f.type.cname))
                offset = _round_up(offset, a)
                rel[path] = offset
            offset += size
            align = max(align, a)
        return _round_up(offset, align), align, rel

    return measure(ffi.typeof(c_type), "")[2]


def _round_up(n: int, a: int) -> int:
    return -(-n // a) * a


def _name_of(path: str, layout: ConfigLayout) -> str | None:
    if path in layout.unnamed:
        return None
    return layout.rename.get(path, path.rsplit(".", 1)[-1])


def check_config(ffi: Any, layout: ConfigLayout) -> list[Slot]:
    """Check one config struct against its Python config (see the module docstring).

    Returns
    -------
    list of Slot
        For each C field in ``pack()``, the slot it takes its value from.

    Raises
    ------
    LayoutError
        Listing every field whose name, position, type or offset differs.
    """
    cls = _resolve(layout.config)
    who = f"{layout.c_type} vs {cls.__name__}"
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    all_leaves = leaves(ffi, layout.c_type)
    errors: list[str] = []
    for path in [*layout.unnamed, *layout.rename, *layout.external]:
        if path not in {leaf.path for leaf in all_leaves}:
            errors.append(f"the name map names {path!r}, which {layout.c_type} lacks")
    packed = [leaf for leaf in all_leaves if leaf.path not in layout.external]
    slots = packed_fields(cls)
    if len(slots) < len(packed):
        errors.append(f"{cls.__name__}.pack() has {len(slots)} values, the C struct {len(packed)}")
        raise LayoutError(f"{who}: " + "; ".join(errors))
    head = slots[: len(packed)]
    last = [s in layout.last for s in head]
    order = [i for i in range(len(head)) if not last[i]] + [i for i in range(len(head)) if last[i]]
    types: dict[str, str] = dict(layout.external)
    out: list[Slot] = []
    for leaf, index in zip(packed, order, strict=True):
        want, have = _name_of(leaf.path, layout), head[index]
        if want is not None and want not in names:
            errors.append(f"{leaf.path}: {cls.__name__} has no field {want!r} (name map?)")
        elif have != want:
            held = f"field {have!r}" if have else "a value no field names"
            wanted = f"{want!r}" if want else "an unnamed value"
            errors.append(f"{leaf.path}: pack() slot {index} holds {held}, C expects {wanted}")
        if leaf.path in layout.c_types:
            allowed: tuple[str, ...] = (layout.c_types[leaf.path],)
        else:
            allowed = _c_type_for(hints[have]) if have is not None else ("float",)
        types[leaf.path] = leaf.cname if leaf.cname in allowed else allowed[0]
        if leaf.cname not in allowed:
            errors.append(f"{leaf.path}: C type {leaf.cname}, the Python side needs {allowed[0]}")
        out.append(Slot(tuple(leaf.path.split(".")), index, leaf.cname in _INTEGERS))
    tail = [leaf.path for leaf in all_leaves[len(packed) :]]
    if tail != list(layout.external):
        errors.append(f"fields outside pack() must come last, as {list(layout.external)}")
    for leaf in all_leaves:
        if leaf.path in layout.external and leaf.cname != layout.external[leaf.path]:
            errors.append(
                f"{leaf.path}: C type {leaf.cname}, the binding fills a "
                f"{layout.external[leaf.path]}"
            )
    expected = _expected_offsets(ffi, layout.c_type, types)
    for leaf in all_leaves:
        if leaf.offset != expected[leaf.path]:
            errors.append(f"{leaf.path}: at offset {leaf.offset}, expected {expected[leaf.path]}")
    if errors:
        raise LayoutError(f"{who}: " + "; ".join(errors))
    return out


def check_keywords(ffi: Any, layout: KeywordLayout) -> None:
    """Check a struct built from keyword parameters: its fields are those, in that order."""
    func = _resolve(layout.function)
    target = func.__init__ if inspect.isclass(func) else func
    params = [p for p in inspect.signature(target).parameters if p != "self"]
    hints = typing.get_type_hints(target)
    fields = leaves(ffi, layout.c_type)
    errors = [
        f"{leaf.path}: no parameter of that name" for leaf in fields if leaf.path not in params
    ]
    c_order = [leaf.path for leaf in fields]
    py_order = [p for p in params if p in c_order]
    if not errors and c_order != py_order:
        errors.append(f"fields {c_order} are in another order than the parameters {py_order}")
    for leaf in fields:
        if leaf.path in hints and leaf.cname not in _c_type_for(hints[leaf.path]):
            errors.append(f"{leaf.path}: C type {leaf.cname} for a {hints[leaf.path].__name__}")
    expected = _expected_offsets(ffi, layout.c_type, {})
    errors += [
        f"{leaf.path}: at offset {leaf.offset}, expected {expected[leaf.path]}"
        for leaf in fields
        if leaf.offset != expected[leaf.path]
    ]
    if errors:
        raise LayoutError(f"{layout.c_type} vs {layout.function}: " + "; ".join(errors))


def check_fields(ffi: Any, layout: FieldsLayout) -> None:
    """Check that each field the Python side uses exists with its C type."""
    have = {leaf.path: leaf.cname for leaf in leaves(ffi, layout.c_type)}
    errors = [
        f"{name}: missing" if name not in have else f"{name}: C type {have[name]}, expected {t}"
        for name, t in layout.fields.items()
        if have.get(name) != t
    ]
    if errors:
        raise LayoutError(f"{layout.c_type}: " + "; ".join(errors))


def check_state(ffi: Any, layout: StateLayout) -> None:
    """Check a C state struct against a law's declared state fields (:class:`StateLayout`)."""
    names = tuple(_resolve(layout.state))
    fields = leaves(ffi, layout.c_type)
    have = {layout.rename.get(leaf.path, leaf.path): leaf for leaf in fields}
    errors = [f"{n}: missing" for n in names if n not in have]
    errors += [
        f"{leaf.path}: not a declared state field of {layout.state}"
        for n, leaf in have.items()
        if n not in names
    ]
    for leaf in fields:
        want = layout.types.get(leaf.path)
        if want is not None and leaf.cname != want:
            errors.append(f"{leaf.path}: C type {leaf.cname}, expected {want}")
        elif want is None:
            errors.append(f"{leaf.path}: no C type in the layout")
    expected = _expected_offsets(ffi, layout.c_type, layout.types)
    errors += [
        f"{leaf.path}: at offset {leaf.offset}, expected {expected[leaf.path]}"
        for leaf in fields
        if leaf.offset != expected[leaf.path]
    ]
    if errors:
        raise LayoutError(f"{layout.c_type}: " + "; ".join(errors))


def check_layouts(ffi: Any) -> dict[str, list[Slot]]:
    """Check every struct the Python side uses; return the fill plan of each config class.

    Parameters
    ----------
    ffi : cffi.FFI
        The compiled extension's (or one declared from a copy of the headers).

    Returns
    -------
    dict
        ``"module:Class"`` of each :data:`CONFIG_LAYOUTS` entry -> its :class:`Slot` list.

    Raises
    ------
    LayoutError
        With every mismatch of every struct, one struct per line.
    """
    plans: dict[str, list[Slot]] = {}
    errors: list[str] = []
    for layout in CONFIG_LAYOUTS:
        try:
            plans[layout.config] = check_config(ffi, layout)
        except LayoutError as exc:
            errors.append(str(exc))
    for keywords in KEYWORD_LAYOUTS:
        try:
            check_keywords(ffi, keywords)
        except LayoutError as exc:
            errors.append(str(exc))
    for named in FIELDS_LAYOUTS:
        try:
            check_fields(ffi, named)
        except LayoutError as exc:
            errors.append(str(exc))
    for state in STATE_LAYOUTS:
        try:
            check_state(ffi, state)
        except LayoutError as exc:
            errors.append(str(exc))
    if errors:
        raise LayoutError("\n".join(errors))
    return plans


def avr_offset(ffi: Any, c_type: str, path: str) -> int:
    """Byte offset of a field on the ATmega328P, where avr-gcc aligns every type to 1 byte.

    Only fixed-width fields may come before it (a pointer or an ``int`` has another size on
    the AVR than here).

    Raises
    ------
    LayoutError
        If the field is missing or follows a field of platform-dependent size.
    """
    offset = 0
    for leaf in leaves(ffi, c_type):
        if leaf.path == path:
            return offset
        if leaf.cname not in _SCALARS and not (
            leaf.kind == "array" and leaf.cname.split("[")[0].strip() in _SCALARS
        ):
            raise LayoutError(
                f"{c_type}.{path} follows {leaf.path} ({leaf.cname}), whose size differs on the AVR"
            )
        offset += leaf.size
    raise LayoutError(f"{c_type} has no field {path!r}")

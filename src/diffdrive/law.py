"""One declaration per law: parameters, state, modes and one compiled step.

A law (a controller or a behaviour) is declared once, as a :class:`Law`:

- its **parameters** are the fields of a frozen config class decorated with
  :func:`declare`, each made with :func:`param` (type, unit, default, allowed range and a
  one-line meaning). From those fields alone come the config's validation (a
  :class:`~diffdrive.params.ParameterError` that names the field), its packing into the float
  array the compiled step reads (``pack()``), named index constants for the step
  (``Config.index.k_s``: a module-level constant costs nothing in numba), the
  ``Attributes`` section of the class docstring and so the scenario reference;
- its **state** is a tuple of named floats the step may keep between samples
  (``Law.state_index``);
- its **modes** are names; the step returns the mode's index;
- its **step** is one compiled function with one signature for every law::

      step(params, state, obs, dt) -> (v [m/s], omega [rad/s], mode)

  where ``obs`` is the observation array of :mod:`diffdrive.observation` (time, pose
  estimate, goal and range readings) and ``dt`` the control period [s].

The simulator compiles its loop once per law with the step inlined (see
:mod:`diffdrive.sim.kernel`), so a law registered from outside the package runs exactly as
fast as a built-in one, alone or in a parallel batch.

Every law is also a :class:`Controller` in the one call convention of the package:
``controller(obs) -> Command`` with ``obs`` an :class:`Observation`. A plain Python function
``f(t, pose, goal) -> (v, omega)`` is adapted by :func:`as_controller`.
"""

from __future__ import annotations

import dataclasses
import math
from collections import namedtuple
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .params import ParameterError

__all__ = [
    "Command",
    "Controller",
    "FunctionController",
    "Law",
    "Observation",
    "as_controller",
    "command",
    "declare",
    "fixed",
    "index_of",
    "offsets",
    "param",
    "parameters",
    "require_prefix",
]

#: Largest magnitude a declared number may take: beyond it products of a few parameters
#: overflow double precision.
MAX_MAGNITUDE = 1e12

_KINDS = ("float", "int", "bool", "choice", "points")


def param(
    default: Any = dataclasses.MISSING,
    *,
    unit: str = "",
    doc: str,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    kind: str = "float",
    inf: bool = False,
    min_points: int = 1,
    choices: Sequence[str] = (),
) -> Any:
    """Declare one parameter of a law (a dataclass field with its metadata).

    Parameters
    ----------
    default :
        The default value (leave out for a required parameter).
    unit : str
        Unit, e.g. ``"1/s"``, ``"m"``; empty for a dimensionless number.
    doc : str
        One line: what the parameter does (and what goes wrong when it is wrong).
    gt, ge, lt, le : float, optional
        Allowed range: ``> gt``, ``>= ge``, ``< lt``, ``<= le``.
    kind : {"float", "int", "bool", "choice", "points"}
        A number, a whole number, a switch (packed as 0/1), one of ``choices`` (a string,
        packed as its index) or a list of ``[x, y]`` points (packed after the numbers as their
        count then the coordinates; at most one per law).
    inf : bool
        Whether ``inf`` is allowed (it means "no limit").
    min_points : int
        Fewest points a ``points`` parameter takes.
    choices : sequence of str
        The names a ``choice`` parameter takes.
    """
    if kind not in _KINDS:
        raise ValueError(f"kind must be one of {_KINDS}, got {kind!r}")
    if (kind == "choice") != bool(choices):
        raise ValueError("a choice parameter needs its choices, and only it")
    meta = {
        "unit": unit,
        "doc": doc,
        "gt": gt,
        "ge": ge,
        "lt": lt,
        "le": le,
        "kind": kind,
        "inf": inf,
        "min_points": min_points,
        "choices": tuple(choices),
    }
    if kind == "points" and default is not dataclasses.MISSING:
        pts = tuple(tuple(float(c) for c in p) for p in default)
        return dataclasses.field(default=pts, metadata={"diffdrive": meta})
    return dataclasses.field(default=default, metadata={"diffdrive": meta})


def fixed(value: float, *, unit: str = "", doc: str) -> Any:
    """Declare a packed constant: a float the step reads at its place that no one sets.

    A law that hands a block of its packed parameters to another law's compiled code (the
    behaviours hand theirs to the cartesian law) may need values there that are not its
    parameters: the block's own limits, held open because the law applies its limits after.
    A fixed field packs ``value`` at its position and gets a named offset like a parameter,
    but it is not an argument of the config class (``init=False``), not a key of a scenario
    and not in the reference. A subclass may declare a :func:`param` of the same name in
    its place (the same offset), or a fixed field in place of a parameter.

    Parameters
    ----------
    value : float
        The packed value.
    unit : str
        Its unit.
    doc : str
        One line: why the value is what it is.
    """
    meta = {
        "unit": unit,
        "doc": doc,
        "gt": None,
        "ge": None,
        "lt": None,
        "le": None,
        "kind": "fixed",
        "inf": True,
        "min_points": 1,
        "choices": (),
    }
    return dataclasses.field(
        default=float(value), init=False, repr=False, metadata={"diffdrive": meta}
    )


def _range_text(m: dict[str, Any]) -> str:
    parts = []
    for key, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
        if m[key] is not None:
            parts.append(f"{sym} {m[key]:g}")
    return " and ".join(parts)


def _check_number(name: str, value: Any, m: dict[str, Any]) -> float:
    kind = m["kind"]
    if kind == "choice":
        if not isinstance(value, str) or value not in m["choices"]:
            from .params import did_you_mean

            hint = did_you_mean(str(value), list(m["choices"])) if isinstance(value, str) else ""
            raise ParameterError(
                f"{name} must be one of {', '.join(m['choices'])}, got {_short(value)}{hint}",
                field=name,
            )
        return float(m["choices"].index(value))
    if kind == "bool":
        if not isinstance(value, bool):
            raise ParameterError(f"{name} must be true or false, got {value!r}", field=name)
        return 1.0 if value else 0.0
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ParameterError(f"{name} must be a number, got {_short(value)}", field=name)
    x = float(value)
    if math.isnan(x):
        raise ParameterError(f"{name} must be a number, got NaN", field=name)
    if math.isinf(x) and not (m["inf"] and x > 0):
        raise ParameterError(f"{name} must be finite, got {x}", field=name)
    if math.isfinite(x) and abs(x) > MAX_MAGNITUDE:
        raise ParameterError(
            f"{name} = {x:g} is beyond +-{MAX_MAGNITUDE:g}, where the arithmetic of the law "
            "overflows",
            field=name,
        )
    if kind == "int" and x != int(x):
        raise ParameterError(f"{name} must be a whole number, got {x}", field=name)
    ok = (
        (m["gt"] is None or x > m["gt"])
        and (m["ge"] is None or x >= m["ge"])
        and (m["lt"] is None or x < m["lt"])
        and (m["le"] is None or x <= m["le"])
    )
    if not ok:
        unit = f" [{m['unit']}]" if m["unit"] else ""
        raise ParameterError(
            f"{name} must be {_range_text(m)}{unit}, got {x:g}"
            + (" (inf means no limit)" if m["inf"] else ""),
            field=name,
        )
    return x


def _check_points(name: str, value: Any, m: dict[str, Any]) -> tuple[tuple[float, float], ...]:
    if isinstance(value, str | bytes) or not hasattr(value, "__len__"):
        raise ParameterError(f"{name} must be a list of [x, y] points [m]", field=name)
    points = []
    for i, point in enumerate(value):
        if isinstance(point, str | bytes) or not hasattr(point, "__len__") or len(point) != 2:
            raise ParameterError(
                f"{name}[{i}] must be [x, y] (two numbers), got {_short(point)}", field=name
            )
        pair = []
        for c in point:
            if isinstance(c, bool) or not isinstance(c, int | float | np.integer | np.floating):
                raise ParameterError(
                    f"{name}[{i}] must hold numbers, got {_short(point)}", field=name
                )
            if not math.isfinite(float(c)) or abs(float(c)) > MAX_MAGNITUDE:
                raise ParameterError(
                    f"{name}[{i}] must be finite and within +-{MAX_MAGNITUDE:g}, got "
                    f"{_short(point)}",
                    field=name,
                )
            pair.append(float(c))
        points.append((pair[0], pair[1]))
    if len(points) < m["min_points"]:
        raise ParameterError(
            f"{name} must hold at least one [x, y] point"
            if m["min_points"] == 1
            else f"{name} must hold at least {m['min_points']} [x, y] points",
            field=name,
        )
    return tuple(points)


def _short(value: Any, limit: int = 40) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[:limit] + "..."


def index_of(cls: type) -> Any:
    """The named parameter offsets of a :func:`declare` class (``index_of(C).k_s``)."""
    index = getattr(cls, "index", None)
    if index is None:
        raise TypeError(f"{cls.__name__} is not a declared config class (use @declare)")
    return index


def require_prefix(
    cls: type, prefix: type, *, at: int = 0, names: Sequence[str] | None = None
) -> None:
    """Fail unless ``cls`` packs the parameters of ``prefix`` in order, from offset ``at``.

    A law that hands its packed parameters to another law's compiled code (as the path
    tracker does to the cartesian law, from offset 0, and the behaviours do from the end of
    their shared block) states it with this, next to its declaration.

    Parameters
    ----------
    cls, prefix : type
        :func:`declare` classes.
    at : int
        Offset in ``cls``'s packing where ``prefix``'s parameters start.
    names : sequence of str, optional
        The names ``cls`` gives them, where they differ from ``prefix``'s (default: the
        same names). Shorter than ``prefix``: only that many of its fields are required.
    """
    a, b = index_of(cls), index_of(prefix)
    want = tuple(b._fields if names is None else names)
    got = a._fields[at : at + len(want)]
    offsets = tuple(a)[at : at + len(want)]
    if got != want or offsets != tuple(at + i for i in tuple(b)[: len(want)]):
        where = "first" if at == 0 else f"from offset {at}"
        raise TypeError(
            f"{cls.__name__} must declare {', '.join(want)} {where}, in the order of "
            f"{prefix.__name__}'s {', '.join(b._fields[: len(want)])}"
        )


def declared_fields(cls: type) -> list[dataclasses.Field[Any]]:
    """The declared fields of a config class (parameters and fixed values), in field order."""
    return [f for f in dataclasses.fields(cls) if "diffdrive" in f.metadata]


def parameters(cls: type) -> list[dataclasses.Field[Any]]:
    """The fields of a config class a user sets (all but the :func:`fixed` ones)."""
    return [f for f in dataclasses.fields(cls) if f.init]


def _post_init(self: Any) -> None:
    for f in declared_fields(type(self)):
        m = f.metadata["diffdrive"]
        if m["kind"] == "fixed":
            continue
        value = getattr(self, f.name)
        if m["kind"] == "points":
            object.__setattr__(self, f.name, _check_points(f.name, value, m))
        else:
            _check_number(f.name, value, m)
            if m["kind"] == "int":
                object.__setattr__(self, f.name, int(value))
    check = getattr(self, "check", None)
    if check is not None:
        check()


def _pack(self: Any) -> NDArray[np.float64]:
    out: list[float] = []
    points: tuple[tuple[float, float], ...] | None = None
    for f in declared_fields(type(self)):
        m = f.metadata["diffdrive"]
        value = getattr(self, f.name)
        if m["kind"] == "points":
            points = value
        elif m["kind"] == "bool":
            out.append(1.0 if value else 0.0)
        elif m["kind"] == "choice":
            out.append(float(m["choices"].index(value)))
        else:
            out.append(float(value))
    if points is not None:  # after the numbers: its count, then x0, y0, x1, y1, ...
        out.append(float(len(points)))
        for p in points:
            out.extend((p[0], p[1]))
    return np.array(out, dtype=np.float64)


def _docs(cls: type) -> str:
    lines = ["", "", "Attributes", "----------"]
    for f in declared_fields(cls):
        m = f.metadata["diffdrive"]
        if m["kind"] == "fixed":
            continue
        kind = {"float": "float", "int": "int", "bool": "bool", "points": "sequence of [x, y]"}
        if m["kind"] == "choice":
            lines.append(f"{f.name} : {{{', '.join(repr(c) for c in m['choices'])}}}")
        else:
            lines.append(f"{f.name} : {kind[m['kind']]}")
        text = m["doc"].rstrip(".")
        if m["unit"]:
            text += f" [{m['unit']}]"
        rng = _range_text(m)
        if rng:
            text += f", {rng}"
        if m["inf"]:
            text += " (inf: no limit)"
        bits = [text + "."]
        lines.append("    " + " ".join(bits))
    return "\n".join(lines)


def _named(typename: str, names: Sequence[str], values: Any) -> Any:
    """A named tuple of ``values`` (numba folds its attributes to constants)."""
    make: Any = namedtuple
    return make(typename, list(names))(*values)


def offsets(names: Sequence[str], typename: str = "Offsets") -> Any:
    """Named offsets ``0, 1, ...`` of ``names``: a law's state fields or its modes by name.

    A named tuple, so a compiled step reads ``state[S.mode]`` at no cost (numba folds a
    module-level named tuple's attributes to constants).

    Examples
    --------
    >>> S = offsets(("turn", "mode"))
    >>> S.turn, S.mode
    (0, 1)
    """
    return _named(typename, names, range(len(names)))


def declare(cls: type) -> type:
    """Make ``cls`` a frozen config class whose fields are :func:`param` declarations.

    Adds validation (``__post_init__``: every field against its declaration, then the class's
    own ``check()`` for rules across fields), ``pack()`` (the floats the compiled step reads:
    the numbers in field order, then a ``points`` parameter's count and coordinates), ``index``
    (a named tuple of each parameter's offset in the packed array; a ``points`` parameter's
    offset is that of its count) and the docstring's ``Attributes``.

    A declared class may subclass another declared class: the base's fields come first, at
    the same offsets (a shared block, declared once); a field the subclass declares again
    keeps its place and takes the new default, range and meaning (or becomes :func:`fixed`).
    """
    own_post = cls.__dict__.get("__post_init__")
    if own_post is not None:
        raise TypeError(f"{cls.__name__}: put cross-field rules in check(), not __post_init__")
    cls.__post_init__ = _post_init  # type: ignore[attr-defined]
    cls.pack = _pack  # type: ignore[attr-defined]
    dc: Any = dataclasses.dataclass(frozen=True)(cls)
    names: list[str] = []
    offsets: list[int] = []
    fields = declared_fields(dc)
    points = [f for f in fields if f.metadata["diffdrive"]["kind"] == "points"]
    if len(points) > 1:
        raise TypeError(f"{cls.__name__}: at most one points parameter")
    scalars = [f for f in fields if f not in points]
    for i, f in enumerate(scalars + points):
        names.append(f.name)
        offsets.append(i)
    dc.index = _named(f"{cls.__name__}Index", names, offsets)
    dc.__doc__ = (dc.__doc__ or "").rstrip() + _docs(dc)
    return dc


class Observation(NamedTuple):
    """What a controller is given at a control sample.

    Attributes
    ----------
    t : float
        Time [s].
    dt : float
        Control period [s].
    pose : ndarray, shape (3,)
        The pose the controller is fed ``[x, y, theta]`` [m, m, rad] (true or odometry).
    goal : ndarray, shape (2,) or (3,)
        ``[x, y]`` or ``[x, y, theta]``.
    readings : ndarray
        The range readings block of :mod:`diffdrive.observation` (count, then five floats per
        reading).
    """

    t: float
    dt: float
    pose: NDArray[np.float64]
    goal: NDArray[np.float64]
    readings: NDArray[np.float64] | None

    def array(self) -> NDArray[np.float64]:
        """The observation as the compiled steps read it (:mod:`diffdrive.observation`)."""
        from .observation import pack_observation

        return pack_observation(self.t, self.pose, self.goal, self.readings)


class Command(NamedTuple):
    """A controller's output: ``v`` [m/s], ``omega`` [rad/s] and the mode's index."""

    v: float
    omega: float
    mode: int = 0


@runtime_checkable
class Controller(Protocol):
    """The one call convention: ``controller(obs) -> Command`` and ``reset()``."""

    def __call__(self, obs: Observation) -> Command:
        """The command for observation ``obs``."""
        ...

    def reset(self) -> None:
        """Forget the state of an earlier run."""
        ...


class FunctionController:
    """A plain function ``f(t, pose, goal) -> (v, omega)`` as a :class:`Controller`.

    The function gets the time [s], the pose ``[x, y, theta]`` and the goal, always in that
    order; it never sees the readings (write a :class:`Controller` for that).
    """

    modes: tuple[str, ...] = ()

    def __init__(self, function: Callable[..., Any]) -> None:
        if not callable(function):
            raise ParameterError(f"a controller must be callable, got {_short(function)}")
        self.function = function

    def reset(self) -> None:
        """Forward ``reset()`` when the function has one."""
        reset = getattr(self.function, "reset", None)
        if callable(reset):
            reset()

    def __call__(self, obs: Observation) -> Command:
        """Call the function with ``(t, pose, goal)``."""
        v, omega = self.twist(self.function(obs.t, obs.pose, obs.goal))
        return Command(v, omega, 0)

    @staticmethod
    def twist(out: Any) -> tuple[float, float]:
        """The function's output ``(v, omega)`` as two floats, or a clear error."""
        try:
            return float(out[0]), float(out[1])
        except (TypeError, IndexError, ValueError, OverflowError):
            raise ParameterError(
                f"the Python controller must return (v, omega) as two numbers, got {_short(out)}"
            ) from None

    def __repr__(self) -> str:
        return f"FunctionController({self.function!r})"


def command(
    controller: Any,
    t: float,
    pose: ArrayLike,
    goal: ArrayLike,
    dt: float,
    readings: ArrayLike | None = None,
) -> Command:
    """One call of ``controller`` on an :class:`Observation` built from the arguments.

    A convenience for interactive use and tests: ``command(c, 0.0, [0, 0, 0], [1, 0], 0.01)``.

    Examples
    --------
    >>> from diffdrive.registry import make_controller
    >>> command(make_controller("cartesian", k_s=0.4), 0.0, [0, 0, 0], [1.0, 0.0], 0.01)
    Command(v=0.4, omega=0.0, mode=0)
    """
    g = np.asarray(goal, dtype=float).ravel()
    r = None if readings is None else np.asarray(readings, dtype=float)
    obs = Observation(float(t), float(dt), np.asarray(pose, dtype=float)[:3], g, r)
    return as_controller(controller)(obs)


def as_controller(obj: Any) -> Any:
    """``obj`` in the one call convention.

    A compiled law's controller or any object with ``observes = True`` (a :class:`Controller`
    taking an :class:`Observation`) is returned as it is; any other callable is taken as a
    plain function ``f(t, pose, goal)`` and wrapped in a :class:`FunctionController`.
    """
    if getattr(obj, "observes", False):
        return obj
    return FunctionController(obj)


@dataclasses.dataclass(frozen=True)
class Law:
    """A registered law: its name, parameters, state, modes and step (or a factory).

    Attributes
    ----------
    name : str
        Registered name (``controller.type`` in a scenario).
    config_cls : type
        Its parameters: a :func:`declare` class (or, for the firmware's twins, the config of
        the law they mirror).
    summary : str
        One line for listings.
    step : numba dispatcher or None
        ``step(params, state, obs, dt) -> (v, omega, mode)``, compiled with ``numba.njit``.
    state : tuple of str
        Names of the floats the step keeps between samples.
    modes : tuple of str
        Mode names; the step returns the index.
    factory : callable or None
        For a law that runs in Python (a C twin through its binding): ``factory(config)``
        returns a :class:`Controller` with ``observes = True``.
    """

    name: str
    config_cls: type
    summary: str
    step: Any = None
    state: tuple[str, ...] = ()
    modes: tuple[str, ...] = ()
    factory: Callable[[Any], Any] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError("a law needs a name")
        if (self.step is None) == (self.factory is None):
            raise ValueError(f"law {self.name!r}: give a compiled step or a factory, not both")
        if self.step is not None and not hasattr(self.step, "py_func"):
            raise ValueError(
                f"law {self.name!r}: step must be compiled with numba.njit "
                "(step(params, state, obs, dt) -> (v, omega, mode))"
            )
        object.__setattr__(self, "state", tuple(self.state))
        object.__setattr__(self, "modes", tuple(self.modes))

    @property
    def compiled(self) -> bool:
        """Whether the law runs inside the compiled loop."""
        return self.step is not None

    @property
    def state_index(self) -> Any:
        """Named offsets of the state floats."""
        return offsets(self.state, f"{self.name.replace('.', '_')}_state")


def state_size(law: Law) -> int:
    """Floats of state the law's step gets (at least one)."""
    return max(1, len(law.state))


def goal_vector(goal: ArrayLike) -> NDArray[np.float64]:
    """Pack a goal ``[x, y]`` or ``[x, y, theta]`` as ``[x, y, theta, has_theta]``."""
    g = np.asarray(goal, dtype=float).ravel()
    if g.shape not in {(2,), (3,)}:
        raise ParameterError(f"goal must be [x, y] or [x, y, theta], got shape {g.shape}")
    if g.size == 3:
        return np.array([g[0], g[1], g[2], 1.0])
    return np.array([g[0], g[1], 0.0, 0.0])


def names_of(items: Sequence[Any]) -> str:
    """Comma-separated names (for messages)."""
    return ", ".join(str(i) for i in items)

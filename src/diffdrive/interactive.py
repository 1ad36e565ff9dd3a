"""An interactive tuner for Jupyter: sliders over a law's declared parameters.

:func:`tune` builds one control per declared parameter of the scenario's controller (from
:func:`diffdrive.law.declared_fields` and each field's ``metadata["diffdrive"]``: its kind,
unit, default and allowed range), and re-runs :func:`diffdrive.sim.simulate` whenever one
changes, redrawing the path and the run's summary. The law's loop is compiled once, so each
change costs one compiled run.

Needs ipywidgets (``pip install "diffdrive[notebook]"``); it is imported only when
:func:`tune` is called, never by ``import diffdrive``.
"""

from __future__ import annotations

import dataclasses
import io
import math
import warnings
from collections.abc import Mapping
from typing import Any

from .params import ParameterError

__all__ = ["Tuner", "slider_range", "tune"]

_INSTALL_HINT = (
    'diffdrive.interactive needs ipywidgets: pip install "diffdrive[notebook]" '
    "(or pip install ipywidgets)"
)


def slider_range(meta: Mapping[str, Any], default: float) -> tuple[float, float]:
    """The ``(low, high)`` a slider spans for a declared number.

    The declared bounds where there are any (an open bound ``gt``/``lt`` is moved in by a
    hundredth of the span); an unbounded side reaches to five times the default's size (at
    least 1 beyond the other end).

    Examples
    --------
    >>> slider_range({"gt": 0, "ge": None, "lt": None, "le": None}, 0.4)
    (0.02, 2.0)
    >>> slider_range({"gt": None, "ge": 0, "lt": None, "le": 1}, 0.25)
    (0.0, 1.0)
    """
    finite = default if math.isfinite(default) else 1.0
    size = max(abs(finite), 0.0)
    low_open = meta.get("gt")
    high_open = meta.get("lt")
    low = meta.get("ge") if meta.get("ge") is not None else low_open
    high = meta.get("le") if meta.get("le") is not None else high_open
    if low is None:
        low = -5.0 * size if size > 0 else (high - 1.0 if high is not None else -1.0)
    if high is None:
        high = 5.0 * size if size > 0 and 5.0 * size > low else low + max(1.0, 5.0 * size)
    step = 0.01 * (high - low)
    if low_open is not None and meta.get("ge") is None:
        low = low + step
    if high_open is not None and meta.get("le") is None:
        high = high - step
    return float(low), float(high)


class Tuner:
    """The tuner's widgets, its current scenario and its latest run.

    Attributes
    ----------
    controls : dict of str to ipywidgets.Widget
        One control per tunable parameter, by name: set a control's ``value`` to re-run.
    scenario : Scenario
        The scenario with the current parameters (the last valid ones).
    trajectory : Trajectory
        Its run.
    message : str
        Empty, or why the last change was not run (or the law's warning about it).
    widget : ipywidgets.VBox
        What the notebook shows (the controls, the path and the summary).
    """

    def __init__(self, scenario: Any, controls: dict[str, Any], ipywidgets: Any) -> None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        from .sim import simulate

        self.scenario = scenario
        self.controls = controls
        self.message = ""
        self._simulate = simulate
        self._figure = Figure(figsize=(5.0, 4.0), dpi=90)
        FigureCanvasAgg(self._figure)
        self._image = ipywidgets.Image(format="png")
        self._summary = ipywidgets.HTML()
        self._status = ipywidgets.HTML()
        self.trajectory = simulate(scenario)
        self._draw()
        for control in controls.values():
            control.observe(self._changed, names="value")
        self.widget = ipywidgets.VBox(
            [
                ipywidgets.HBox(
                    [ipywidgets.VBox(list(controls.values())), self._summary],
                ),
                self._status,
                self._image,
            ]
        )

    def _values(self) -> dict[str, Any]:
        out = {}
        for name, control in self.controls.items():
            limit = getattr(control, "_no_limit", None)
            out[name] = math.inf if limit is not None and limit.value else control.value
        return out

    def _changed(self, change: Any = None) -> None:
        from .registry import build_controller

        law = self.scenario.controller.law
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                config = dataclasses.replace(self.scenario.controller.config, **self._values())
                scenario = self.scenario.replace(controller=build_controller(law, config))
        except ParameterError as exc:
            self._set_message(f"not run: {exc}")
            return
        self.scenario = scenario
        self.trajectory = self._simulate(scenario)
        self._set_message("; ".join(str(w.message) for w in caught))
        self._draw()

    def _set_message(self, text: str) -> None:
        import html

        self.message = text
        self._status.value = f"<span style='color:#a33'>{html.escape(text)}</span>" if text else ""

    def _draw(self) -> None:
        fig = self._figure
        fig.clear()
        self.trajectory.plot(ax=fig.add_subplot(), world=self.scenario.world)
        buf = io.BytesIO()
        fig.savefig(buf, format="png")
        self._image.value = buf.getvalue()
        self._summary.value = self.trajectory._repr_html_()

    def _repr_mimebundle_(self, **kwargs: Any) -> Any:
        return self.widget._repr_mimebundle_(**kwargs)


def _control(ipywidgets: Any, field: Any, value: Any, span: tuple[float, float] | None) -> Any:
    """The widget for one declared parameter (``None``: not tunable with a control)."""
    meta = field.metadata["diffdrive"]
    unit = f" [{meta['unit']}]" if meta["unit"] else ""
    common = {
        "description": f"{field.name}{unit}",
        "tooltip": meta["doc"],
        "style": {"description_width": "initial"},
        "continuous_update": False,
    }
    kind = meta["kind"]
    if kind == "bool":
        common.pop("continuous_update")
        return ipywidgets.Checkbox(value=bool(value), **common)
    if kind == "choice":
        common.pop("continuous_update")
        return ipywidgets.Dropdown(options=list(meta["choices"]), value=value, **common)
    if kind not in ("float", "int"):
        return None  # points: a list, edited in the scenario rather than with a slider
    low, high = span if span is not None else slider_range(meta, float(value))
    if not low < high:
        raise ParameterError(f"{field.name}: the range must have low < high, got {span!r}")
    shown = value if math.isfinite(value) else high
    if kind == "int":
        low_i, high_i = math.ceil(low), math.floor(high)
        return ipywidgets.IntSlider(
            value=min(max(int(shown), low_i), high_i), min=low_i, max=high_i, **common
        )
    slider = ipywidgets.FloatSlider(
        value=min(max(float(shown), low), high),
        min=low,
        max=high,
        step=(high - low) / 200,
        readout_format=".4g",
        **common,
    )
    if meta["inf"]:
        # an "inf" parameter means "no limit": a switch beside the slider
        no_limit = ipywidgets.Checkbox(value=not math.isfinite(value), description="no limit")
        slider._no_limit = no_limit
        slider.disabled = no_limit.value

        def follow(change: Any) -> None:
            slider.disabled = change["new"]
            # re-run through the slider's observers (its value is unchanged)
            v = slider.value
            slider.notify_change(
                {"name": "value", "type": "change", "owner": slider, "old": v, "new": v}
            )

        no_limit.observe(follow, names="value")
        box = ipywidgets.HBox([slider, no_limit])
        slider._box = box
    return slider


def tune(
    scenario: Any,
    *,
    params: list[str] | None = None,
    ranges: Mapping[str, tuple[float, float]] | None = None,
) -> Tuner:
    """Sliders over the scenario's controller parameters, re-simulating on each change.

    Parameters
    ----------
    scenario : Scenario or str
        A :class:`~diffdrive.sim.Scenario` whose controller is a registered law (e.g.
        ``make_controller("cartesian")``), or a scenario file or packaged name.
    params : list of str, optional
        The parameters to tune (default: every declared number, switch and choice).
    ranges : mapping of str to (float, float), optional
        A slider's ``(low, high)`` by parameter name; by default the declared range (see
        :func:`slider_range`).

    Returns
    -------
    Tuner
        Displayed by Jupyter as its widgets; ``tuner.controls[name].value = x`` re-runs.

    Raises
    ------
    ParameterError
        For a controller that is not a registered law, an unknown parameter name or a bad
        range.
    ModuleNotFoundError
        Without ipywidgets (the ``notebook`` extra).

    Examples
    --------
    In a notebook cell::

        from diffdrive.interactive import tune
        tune("go-to-point")
    """
    try:
        import ipywidgets
    except ImportError:
        raise ModuleNotFoundError(_INSTALL_HINT) from None
    from .law import declared_fields
    from .params import did_you_mean
    from .sim import Scenario

    if isinstance(scenario, str):
        from .scenarios import load_scenario

        scenario = load_scenario(scenario)
    if not isinstance(scenario, Scenario):
        raise ParameterError(
            f"tune() takes a Scenario or a scenario name, got {type(scenario).__name__}"
        )
    controller = scenario.controller
    law, config = getattr(controller, "law", None), getattr(controller, "config", None)
    if law is None or config is None:
        raise ParameterError(
            "tune() needs a registered law's controller (make_controller(...)), not a "
            f"Python callable ({type(controller).__name__})"
        )
    fields = {f.name: f for f in declared_fields(type(config)) if f.init}  # not fixed values
    names = list(fields) if params is None else list(params)
    ranges = dict(ranges or {})
    for name in [*names, *ranges]:
        if name not in fields:
            raise ParameterError(
                f"{law.name} has no parameter {name!r}{did_you_mean(name, list(fields))}; "
                f"it has: {', '.join(fields)}"
            )
    controls = {}
    for name in names:
        control = _control(ipywidgets, fields[name], getattr(config, name), ranges.get(name))
        if control is not None:
            controls[name] = control
    if not controls:
        raise ParameterError(f"{law.name} has no parameter a slider can tune")
    tuner = Tuner(scenario, controls, ipywidgets)
    boxes = [getattr(c, "_box", c) for c in controls.values()]
    tuner.widget.children[0].children[0].children = boxes
    return tuner

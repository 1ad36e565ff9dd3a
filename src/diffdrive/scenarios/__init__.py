"""Scenario files: the strict YAML loader and the packaged scenarios."""

from .loader import (
    TOP_LEVEL_KEYS,
    ScenarioError,
    apply_overrides,
    expand_sweep,
    list_packaged,
    load_scenario,
    load_scenarios,
    parse_scenario,
    resolve_scenario,
)

__all__ = [
    "TOP_LEVEL_KEYS",
    "ScenarioError",
    "apply_overrides",
    "expand_sweep",
    "list_packaged",
    "load_scenario",
    "load_scenarios",
    "parse_scenario",
    "resolve_scenario",
]

"""The behaviours' declarations: one shared block, fixed packed constants, names not positions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from diffdrive.behaviours import (
    AvoidConfig,
    BlendingConfig,
    BoundaryFollowingConfig,
    Bug2Config,
    GoToGoalConfig,
    SwitchingConfig,
    VFHConfig,
)
from diffdrive.behaviours.common import LIMITS, AvoidLimits
from diffdrive.behaviours.laws import GOAL_LAW, GoalBlockConfig
from diffdrive.controllers.cartesian import CartesianConfig
from diffdrive.law import declare, fixed, index_of, param, parameters, require_prefix
from diffdrive.params import ParameterError, config_from_mapping
from diffdrive.registry import make_controller
from diffdrive.scenarios import parse_scenario
from diffdrive.scenarios.loader import ScenarioError
from diffdrive.scenarios.reference import scenario_reference

ALL = (
    GoToGoalConfig,
    AvoidConfig,
    SwitchingConfig,
    BlendingConfig,
    BoundaryFollowingConfig,
    Bug2Config,
    VFHConfig,
)
SHARED = ("v_max", "omega_max", "stop_radius", "guard_distance", "guard_gain")


def test_every_behaviour_packs_the_shared_block_first_in_the_c_order():
    # ddc_avoid_limits_t: v_max, omega_max, stop_radius, guard_distance, guard_gain
    assert LIMITS._fields == SHARED
    assert tuple(LIMITS) == (0, 1, 2, 3, 4)
    for cls in ALL:
        assert issubclass(cls, AvoidLimits)
        assert index_of(cls)._fields[:5] == SHARED, cls.__name__
        assert tuple(index_of(cls))[:5] == (0, 1, 2, 3, 4), cls.__name__


def test_a_changed_shared_default_is_packed_in_its_slot():
    # each value set by name lands at the offset its declaration names, in every behaviour
    values = {"v_max": 0.21, "omega_max": 1.7, "stop_radius": 0.03, "guard_gain": 2.5}
    for cls in ALL:
        mine = {k: v for k, v in values.items() if k in {f.name for f in parameters(cls)}}
        p = cls(**mine).pack()
        for name, value in mine.items():
            assert p[getattr(index_of(cls), name)] == value, (cls.__name__, name)


def test_the_goal_block_is_the_cartesian_law_with_its_limits_open():
    # [k_s, k_theta, inf, inf, 0, 1e-3] from offset 5: what cartesian_command reads
    p = SwitchingConfig(k_s=0.25, k_theta=0.9).pack()
    assert GOAL_LAW == 5
    assert list(p[5:11]) == [0.25, 0.9, math.inf, math.inf, 0.0, 1e-3]


def test_go_to_goal_has_no_guard_to_set_and_packs_it_off():
    p = GoToGoalConfig().pack()
    assert p[LIMITS.guard_distance] == 0.0
    assert p[LIMITS.guard_gain] == 1.0
    assert "guard_distance" not in {f.name for f in parameters(GoToGoalConfig)}
    with pytest.raises(ParameterError, match="unknown parameter 'guard_distance'"):
        make_controller("go_to_goal", guard_distance=0.1)


def test_fixed_values_are_not_keys_of_a_scenario_nor_in_the_reference():
    with pytest.raises(ParameterError, match="unknown parameter 'goal_v_max'"):
        config_from_mapping(SwitchingConfig, {"goal_v_max": 1.0})
    with pytest.raises(TypeError):
        SwitchingConfig(goal_v_max=1.0)  # type: ignore[call-arg]
    with pytest.raises(ScenarioError, match=r"controller\.mline_tolerance: unknown key"):
        parse_scenario({"controller": {"type": "boundary_following", "mline_tolerance": 0.1}})
    ref = scenario_reference()
    assert "goal_v_max" not in ref
    assert "goal_singular_radius" not in ref
    # bug2 declares a parameter in boundary following's fixed slot: a key there
    assert Bug2Config(mline_tolerance=0.05).pack()[index_of(Bug2Config).mline_tolerance] == 0.05
    assert index_of(Bug2Config) == index_of(BoundaryFollowingConfig)
    assert BoundaryFollowingConfig().pack()[index_of(BoundaryFollowingConfig).mline_tolerance] == 0


@pytest.mark.parametrize(
    ("cls", "field", "value", "text"),
    [
        (SwitchingConfig, "hold_band", math.pi / 2, "hold_band must be >= 0 and < 1.5708"),
        (BoundaryFollowingConfig, "guard_gain", 0.0, "guard_gain must be > 0"),
        (AvoidConfig, "guard_distance", -0.1, "guard_distance must be >= 0"),
        (VFHConfig, "sectors", 49, "sectors must be >= 8 and <= 48"),
        (VFHConfig, "tau_high", 1.0, "tau_high must be >= 0 and < 1"),
        (BoundaryFollowingConfig, "direction", "cww", "did you mean"),
        (BlendingConfig, "v_max", -1.0, "v_max must be > 0"),
    ],
)
def test_a_bad_value_names_its_field(cls, field, value, text):
    with pytest.raises(ParameterError, match=text) as info:
        cls(**{field: value})
    assert info.value.field == field


@pytest.mark.parametrize(
    ("cls", "kwargs", "field"),
    [
        (SwitchingConfig, {"d_avoid": 0.2, "d_clear": 0.1}, "d_clear"),
        (BoundaryFollowingConfig, {"d_avoid": 0.2, "d_follow": 0.2}, "d_follow"),
        (Bug2Config, {"d_avoid": 0.2, "d_follow": 0.1}, "d_follow"),
        (VFHConfig, {"tau_low": 0.7, "tau_high": 0.6}, "tau_low"),
    ],
)
def test_rules_across_fields_name_a_field(cls, kwargs, field):
    with pytest.raises(ParameterError) as info:
        cls(**kwargs)
    assert info.value.field == field


def test_a_subclass_redeclaring_a_field_keeps_its_offset():
    # boundary following's own guard default (0.07) at the shared block's slot 3
    assert index_of(BoundaryFollowingConfig).guard_distance == 3
    assert BoundaryFollowingConfig().pack()[3] == 0.07
    assert AvoidConfig().pack()[3] == 0.075


def test_fixed_packs_its_value_and_takes_a_named_offset():
    @declare
    class Base:
        """A base."""

        a: float = param(1.0, doc="a")
        b: float = param(2.0, doc="b")

    @declare
    class Child(Base):
        """b is fixed here."""

        b: float = fixed(7.0, doc="held")
        c: float = param(3.0, doc="c")

    assert index_of(Child)._fields == ("a", "b", "c")
    assert list(Child(a=0.5, c=4.0).pack()) == [0.5, 7.0, 4.0]
    assert [f.name for f in parameters(Child)] == ["a", "c"]
    assert "b :" not in (Child.__doc__ or "")
    assert repr(Child()).endswith("Child(a=1.0, c=3.0)")


def test_require_prefix_at_an_offset_checks_names_and_places():
    names = ("k_s", "k_theta", "goal_v_max", "goal_omega_max", "goal_stop_radius")
    require_prefix(GoalBlockConfig, CartesianConfig, at=5, names=names)
    require_prefix(GoalBlockConfig, AvoidLimits)
    with pytest.raises(TypeError, match="from offset 4"):
        require_prefix(GoalBlockConfig, CartesianConfig, at=4, names=names)
    with pytest.raises(TypeError, match="must declare"):
        require_prefix(GoalBlockConfig, CartesianConfig, at=5, names=("k_theta", "k_s"))


def test_the_state_and_modes_are_named_on_each_law():
    from diffdrive.registry import get_controller

    assert get_controller("switching").state == ("turn", "mode")
    b = get_controller("bug2").state_index
    assert (b.direction, b.d_tau, b.has_start, b.start_x, b.start_y, b.turn, b.mode) == tuple(
        range(7)
    )
    c = make_controller("bug2", d_avoid=0.05, d_follow=0.1)
    np.testing.assert_array_equal(c.state, np.zeros(7))


def test_the_tuner_offers_parameters_not_fixed_values():
    pytest.importorskip("ipywidgets")
    from diffdrive.interactive import tune

    with pytest.raises(ParameterError, match="has no parameter 'goal_v_max'"):
        tune("thesis/fig5.4", params=["goal_v_max"])
    tuner = tune("thesis/fig5.4", params=["k_o", "d_avoid"])
    assert tuner is not None


def test_vfh_cost_weights_default_to_the_vfh_plus_paper():
    # Ulrich and Borenstein (1998), VFH+: mu1 = 5 (target), mu2 = 2 (present heading),
    # mu3 = 2 (previous direction) for a goal-oriented robot, which keeps mu1 > mu2 + mu3
    from diffdrive.behaviours.vfh import VFHConfig

    c = VFHConfig()
    assert (c.mu_goal, c.mu_heading, c.mu_previous) == (5.0, 2.0, 2.0)
    assert c.mu_goal > c.mu_heading + c.mu_previous

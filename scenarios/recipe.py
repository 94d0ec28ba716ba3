"""From a scenario file to the learning system's recipe: the bottom layer and the automatic construction.

A scenario's `[bottom]`, `[hierarchy]` and `[learning]` tables map onto `mlrl_core.HierarchyRecipe`, so the lab
builds every experiment through the same declarative description that save/load and the tests use.
"""

from __future__ import annotations

from mlrl_core import ConstructionConfig, HierarchyRecipe, Primitive, wheel_labels
from mlrl_core.recipe_specs import BottomSpec, GridSpec, LayerSpec, PrimitiveSpec, UnionSpec

from .scenario import Scenario


def wheel_actions() -> Primitive:
    """The PWS robot's 3x3 wheel commands; action 4 (both wheels at 0) is the rest command."""
    return Primitive("wheels", wheel_labels(), rest=4)


def construction_config(scenario: Scenario, learning_scale: float = 1.0) -> ConstructionConfig:
    """The S3 construction parameters; `learning_scale` shrinks the budgets (tests, demos) on the same code path."""
    if not 0.0 < learning_scale <= 1.0:
        raise ValueError(f"learning_scale must lie in (0, 1], got {learning_scale}")
    h = scenario.hierarchy
    return ConstructionConfig(
        steps=tuple(max(1, round(n * learning_scale)) for n in scenario.learning.steps),
        theta_cover=h.theta_cover,
        gamma=h.gamma,
        min_visits=h.min_visits,
        hold_timeout=h.hold_timeout,
        min_hold=h.min_hold,
        macro_timeout=h.macro_timeout,
        max_levels=h.max_levels,
        learner=h.learner,
    )


def bottom_spec(scenario: Scenario) -> BottomSpec:
    """The bottom layer's state space: one grid per logical sensor, joined in a union (S3's 9x9 x 2)."""
    grids: list[BottomSpec] = [GridSpec(tuple(s.variables), s.bins, name=s.name) for s in scenario.bottom.spaces]
    space = grids[0]
    for g in grids[1:]:
        space = UnionSpec(space, g)
    return space


def hierarchy_recipe(scenario: Scenario, learning_scale: float = 1.0) -> HierarchyRecipe:
    """The scenario's hierarchy as a recipe: the bottom layer on the wheels, grown by the automatic construction."""
    wheels = wheel_actions()
    config = construction_config(scenario, learning_scale)
    actions = PrimitiveSpec(wheels.actuator, wheels.labels, wheels.rest)
    bottom = LayerSpec("L1", 1, bottom_spec(scenario), actions, learner=config.learner, gamma=config.gamma)
    return HierarchyRecipe((bottom,), auto=config)

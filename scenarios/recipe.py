"""From a scenario file to the learning system's parts: the bottom state space and the construction config."""

from __future__ import annotations

from collections.abc import Sequence

from mlrl_core import ConstructionConfig, Grid, Primitive, StateSpace, Union, Variable, wheel_labels

from .scenario import Scenario


def bottom_space(scenario: Scenario, variables: Sequence[Variable]) -> StateSpace:
    """The bottom layer's state space: one grid per logical sensor, joined as the scenario says."""
    by_name = {v.name: v for v in variables}
    grids = []
    for spec in scenario.bottom.spaces:
        missing = [n for n in spec.variables if n not in by_name]
        if missing:
            raise ValueError(
                f"bottom.spaces '{spec.name}': unknown variables {missing}; the world has {sorted(by_name)}"
            )
        grids.append(Grid([by_name[n] for n in spec.variables], spec.bins, name=spec.name))
    space: StateSpace = grids[0]
    for g in grids[1:]:
        space = Union(space, g)
    return space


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
    )

"""Scenario files map onto the learning system's recipe."""

import numpy as np

import scenarios
from mlrl_core import auto_construction
from mlrl_core.recipe_dict import from_dict, to_dict
from mlrl_core.recipe_specs import GridSpec, UnionSpec
from scenarios.recipe import hierarchy_recipe


def test_navigation_maps_onto_the_s3_recipe() -> None:
    s = scenarios.load_scenario("navigation")
    recipe = hierarchy_recipe(s, learning_scale=0.5)
    (bottom,) = recipe.layers
    assert bottom.space == UnionSpec(
        GridSpec(("goal_persp_x", "goal_persp_y"), 9, name="goal persp"),
        GridSpec(("goal_omni_x", "goal_omni_y"), 9, name="goal omni"),
        name="goal persp | goal omni",
    )
    assert bottom.actions.actuator == "wheels" and bottom.actions.rest == 4
    assert recipe.auto is not None
    assert recipe.auto.steps == tuple(round(n * 0.5) for n in s.learning.steps)
    assert (recipe.auto.theta_cover, recipe.auto.min_hold) == (s.hierarchy.theta_cover, s.hierarchy.min_hold)
    assert from_dict(to_dict(recipe)) == recipe


def test_the_recipe_builds_the_162_state_bottom_layer_on_the_worlds_variables() -> None:
    env = scenarios.make_env("navigation", seed=0)
    builder = auto_construction(hierarchy_recipe(env.scenario), env.variables, np.random.default_rng(0))
    assert builder.hierarchy.bottom.n_states == 162
    assert builder.hierarchy.bottom.actions.n == env.action_space.n
    env.close()

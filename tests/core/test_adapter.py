"""The adapter drives a standard Gymnasium environment the core knows nothing about: FrozenLake 4x4."""

import gymnasium as gym
import numpy as np

from mlrl_core import AutoConstruction, ConstructionConfig, Grid, Primitive, TaskRunner, Variable
from mlrl_core.adapter import EnvDriver

SIZE = 4
ROW, COL = Variable("row", 0, SIZE, "agent row"), Variable("col", 0, SIZE, "agent column")


def cell(obs: int) -> dict[str, float]:
    return {"row": obs // SIZE + 0.5, "col": obs % SIZE + 0.5}


def test_a_two_level_hierarchy_learns_frozen_lake() -> None:
    env = gym.make("FrozenLake-v1", map_name="4x4", is_slippery=False, max_episode_steps=100)
    driver = EnvDriver(env, cell, lambda c: c["move"])
    actions = Primitive("move", ("left", "down", "right", "up"), rest=0)
    config = ConstructionConfig(steps=(20_000, 10_000), theta_cover=0.6, hold_timeout=4, macro_timeout=13)
    builder = AutoConstruction(Grid([ROW, COL], SIZE, name="cell"), actions, config, np.random.default_rng(0))
    driver.reset(seed=0)
    while not builder.done:
        driver.learn(builder, 5000)
    layers = builder.hierarchy.layers
    assert len(layers) >= 2 and layers[-1].n_modules == 1
    goal = cell(SIZE * SIZE - 1)
    runner = TaskRunner(builder.hierarchy, goal, None, np.random.default_rng(1))  # the holds it was built with
    results = [driver.run_episode(runner, seed=k, max_steps=100) for k in range(5)]
    assert all(r.success and r.reward == 1.0 for r in results), results
    assert all(r.steps <= 12 for r in results)  # the shortest path is 6 steps

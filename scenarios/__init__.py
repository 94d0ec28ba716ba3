"""The worlds the learner lives in: the pybullet soccer field, the PWS robot, its cameras and one scenario per
experiment of the paper (DESIGN §4). The public API:

    scenarios.SCENARIO_NAMES, scenarios.load_scenario(name), scenarios.list_scenarios(),
    scenarios.make_env(name, seed=None, render_mode=None) -> SoccerEnv
"""

from __future__ import annotations

import gymnasium as gym

from scenarios.env import SoccerEnv, with_render_mode
from scenarios.scenario import SCENARIO_NAMES, Scenario, ScenarioError, list_scenarios, load_scenario

__all__ = [
    "SCENARIO_NAMES",
    "Scenario",
    "ScenarioError",
    "SoccerEnv",
    "env_id",
    "list_scenarios",
    "load_scenario",
    "make_env",
]


def env_id(name: str) -> str:
    """The Gymnasium id under which scenario `name` is registered, e.g. "mlrl/navigation-v0"."""
    return f"mlrl/{name}-v0"


for _name in SCENARIO_NAMES:
    if env_id(_name) not in gym.registry:
        gym.register(env_id(_name), entry_point="scenarios.env:SoccerEnv", kwargs={"scenario": _name})


def make_env(name: str | Scenario, seed: int | None = None, render_mode: str | None = None) -> SoccerEnv:
    """A fresh `SoccerEnv` for scenario `name` (or a scenario already loaded and perhaps varied); `seed` seeds its
    first reset and its action space.

    It returns the bare environment (no wrappers, so `step()` stays lean), with its registered spec attached so
    `gymnasium.utils.env_checker.check_env` can make more of it.
    """
    scenario = load_scenario(name) if isinstance(name, str) else name  # unknown names fail here, listing the allowed
    env = SoccerEnv(scenario, render_mode=render_mode, seed=seed)
    env.spec = with_render_mode(gym.spec(env_id(scenario.name)), render_mode)
    return env

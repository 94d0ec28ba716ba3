"""SoccerEnv follows Gymnasium's contract and offers the lab's extras."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import scenarios
from scenarios.env import SoccerEnv
from scenarios.tasks import LEARNING_EPISODE_STEPS


@pytest.mark.parametrize("render_mode", [None, "rgb_array"])
def test_check_env_passes_without_warnings(render_mode: str | None) -> None:
    env = scenarios.make_env("navigation", seed=3, render_mode=render_mode)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    env.close()
    assert [str(w.message) for w in caught] == []


def test_spaces_and_variables(env: SoccerEnv) -> None:
    assert env.action_space.n == 9
    assert [v.name for v in env.variables] == ["goal_persp_x", "goal_persp_y", "goal_omni_x", "goal_omni_y"]
    assert [v.name for v in env.obs_variables] == [
        "goal_persp_x",
        "goal_persp_y",
        "goal_persp_seen",
        "goal_omni_x",
        "goal_omni_y",
        "goal_omni_seen",
    ]
    assert env.observation_space.shape == (6,)
    assert env.observation_space.dtype == np.float32
    assert all((v.low, v.high) == (0.0, 1.0) and v.doc for v in env.obs_variables)


def test_registry_names_and_errors() -> None:
    assert scenarios.SCENARIO_NAMES == ("navigation", "shooting", "kicker", "coach")
    assert [s.name for s in scenarios.list_scenarios()] == ["navigation", "shooting", "kicker", "coach"]
    with pytest.raises(scenarios.ScenarioError, match=r"unknown scenario 'nope'; allowed: \['navigation', 'shoot"):
        scenarios.make_env("nope")
    assert issubclass(scenarios.ScenarioError, ValueError)


def test_learning_reset_info_and_truncation(env: SoccerEnv) -> None:
    obs, info = env.reset(seed=5)
    assert obs in env.observation_space
    assert set(info) == {"success", "robot", "sim_time", "task"}
    assert info["success"] is False and info["sim_time"] == 0.0 and info["task"] == "explore"
    x, y, _ = info["robot"]
    assert abs(x) <= 3.0 - 0.35 + 1e-9 and abs(y) <= 2.0 - 0.35 + 1e-9
    for i in range(1, LEARNING_EPISODE_STEPS + 1):
        obs, reward, terminated, truncated, info = env.step(i % 9)
        assert reward == 0.0 and not terminated
        if truncated:
            break
    assert i == LEARNING_EPISODE_STEPS  # 5 minutes at 30 Hz, then truncation (not termination)
    assert math.isclose(info["sim_time"], 300.0)


def test_task_reset_start_distribution(env: SoccerEnv) -> None:
    for seed in range(20):
        _, info = env.reset(seed=seed, options={"task": "reach_goal_front"})
        x, y, heading = info["robot"]
        assert -2.6 <= x <= -1.0 and -1.5 <= y <= 1.5
        to_goal = math.atan2(0.0 - y, 3.0 - x)
        away = abs((heading - to_goal) % (2 * math.pi) - math.pi)  # 0 when facing straight away
        assert away <= math.radians(30) + 1e-9
        assert info["task"] == "reach_goal_front"


def test_task_truncates_at_time_limit(env: SoccerEnv) -> None:
    env.reset(seed=0, options={"task": "reach_goal_front"})
    steps = 0
    truncated = terminated = False
    while not (truncated or terminated):
        _, _, terminated, truncated, _ = env.step(4)  # standing still never reaches the goal
        steps += 1
    assert (terminated, truncated, steps) == (False, True, 1800)


def test_task_success_terminates_with_reward(env: SoccerEnv) -> None:
    env.reset(seed=0, options={"task": "reach_goal_front"})
    env.set_robot_pose(2.3, 0.0, 0.0)  # 0.7 m in front of the mouth, facing it
    _, reward, terminated, truncated, info = env.step(4)
    assert (reward, terminated, truncated, info["success"]) == (1.0, True, False, True)


def test_bad_task_and_action_are_refused(env: SoccerEnv) -> None:
    with pytest.raises(ValueError, match=r"options\['task'\]: unknown task 'fly'; allowed: \['reach_goal_front'\]"):
        env.reset(options={"task": "fly"})
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must be in \[0, 9\), got 9"):
        env.step(9)
    with pytest.raises(ValueError, match="render_mode must be one of"):
        SoccerEnv("navigation", render_mode="human")


def test_make_env_seed_seeds_first_reset() -> None:
    a, b = scenarios.make_env("navigation", seed=11), scenarios.make_env("navigation", seed=11)
    first = a.reset()[1]["robot"]
    assert b.reset()[1]["robot"] == first
    assert a.reset()[1]["robot"] != first  # the make_env seed is used once; the RNG then runs on
    assert a.reset(seed=11)[1]["robot"] == first
    a.close()
    b.close()


def test_make_env_seed_is_for_the_first_reset_only() -> None:
    # A first reset with its own seed uses that one; the constructor's is not kept back for the next reset, which
    # would then start the second episode where the first began.
    env = scenarios.make_env("navigation", seed=11)
    first = env.reset(seed=11)[1]["robot"]
    assert env.reset()[1]["robot"] != first
    env.close()

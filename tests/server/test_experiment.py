"""What ended an episode, as the lab reports it: the success test, the task's failure test or its time limit."""

from __future__ import annotations

import scenarios
from scenarios.world.robot import STOP
from server.experiment import ended_by

FORWARD = 8  # both wheels forward


def _last_info(env: scenarios.SoccerEnv, action: int, limit: int) -> dict:
    for _ in range(limit):
        _, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            return info
    raise AssertionError(f"the episode did not end in {limit} steps")


def test_touching_the_opponent_ends_by_the_failure_test() -> None:
    env = scenarios.make_env("coach", seed=0)
    env.reset(seed=0, options={"task": "shoot_past_opponent"})
    ox, oy, _ = env.world.opponent_pose()
    env.set_robot_pose(ox - 0.6, oy, 0.0)  # facing the opponent, 0.6 m away
    info = _last_info(env, FORWARD, 200)
    assert info["opponent_contact"] and not info["success"]
    assert ended_by(info) == "failure"
    env.close()


def test_standing_still_ends_by_the_time_limit() -> None:
    env = scenarios.make_env("navigation", seed=0)
    env.reset(seed=0, options={"task": "reach_goal_front"})
    limit = env.tasks["reach_goal_front"].max_steps
    info = _last_info(env, STOP, limit + 1)
    assert ended_by(info) == "time limit"
    env.close()

"""The coach's scripted experts (S6) succeed from seeded starts and record demonstrations the learner can use."""

from __future__ import annotations

import numpy as np
import pytest

import scenarios
from scenarios.coach import EXPERTS, record


@pytest.mark.parametrize("task", ["chase_ball", "shoot", "shoot_past_opponent"])
def test_expert_succeeds_in_at_least_90_percent_of_20_seeded_starts(task: str) -> None:
    env = scenarios.make_env("coach")
    demos = [record(env, task, seed) for seed in range(20)]
    env.close()
    rate = sum(d.success for d in demos) / len(demos)
    assert rate >= 0.9, [(d.seed, d.success, len(d)) for d in demos]
    d = demos[0]
    assert d.observations.shape == (len(d) + 1, env.observation_space.shape[0])
    assert len(d) > 10  # a real behaviour, not a start inside the goal region


def test_demonstrations_are_reproducible_and_refuse_unknown_tasks() -> None:
    env = scenarios.make_env("coach")
    a, b = record(env, "shoot", 3), record(env, "shoot", 3)
    np.testing.assert_array_equal(a.actions, b.actions)
    np.testing.assert_array_equal(a.observations, b.observations)
    with pytest.raises(ValueError, match=r"no coach expert for task 'dance'; allowed: \['chase_ball'"):
        record(env, "dance", 0)
    env.close()
    assert sorted(EXPERTS) == sorted(scenarios.load_scenario("coach").tasks)

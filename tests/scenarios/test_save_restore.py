"""`SoccerEnv.save` / `restore`: a rewound world goes on exactly as it did, resets and opponent included."""

from __future__ import annotations

import numpy as np
import pytest

import scenarios


def _run(env: scenarios.SoccerEnv, actions: list[int], reset_at: int) -> tuple[np.ndarray, dict]:
    rows = []
    for i, a in enumerate(actions):
        obs, _, terminated, truncated, info = env.step(a)
        rows.append(np.concatenate([obs, info["robot"]]))
        if i == reset_at or terminated or truncated:
            env.reset()
    return np.array(rows), env.world.body_poses()


@pytest.mark.parametrize("variant", ["navigation", "kicker", "coach"])
def test_restore_replays_the_same_steps(variant: str) -> None:
    env = scenarios.make_env(variant, seed=0)
    env.reset(seed=0)
    rng = np.random.default_rng(1)
    for a in rng.integers(env.n_actions, size=100).tolist():
        env.step(a)
    actions = rng.integers(env.n_actions, size=300).tolist()
    save = env.save()
    first = _run(env, actions, reset_at=120)  # a reset draws a new start from the env's generator
    env.restore(save)
    second = _run(env, actions, reset_at=120)
    env.discard(save)
    np.testing.assert_array_equal(first[0], second[0])
    assert first[1] == second[1]
    assert np.abs(np.diff(first[0][:, -3:-1], axis=0)).sum() > 1.0  # the robot moved, so equality means something
    env.close()


def test_restore_puts_back_the_clock_and_the_opponent() -> None:
    env = scenarios.make_env("coach", seed=0)
    env.reset(seed=0, options={"task": "shoot_past_opponent"})
    save = env.save()
    post = env.world.guard.post if env.world.guard is not None else None
    for _ in range(30):
        env.step(8)
    env.reset(seed=5, options={"task": "shoot_past_opponent"})
    assert env.world.guard is not None and env.world.guard.post != post  # another start, another post
    env.reset()  # the learning stage: the opponent parked, the clock at zero
    env.restore(save)
    assert env.world.steps == save.world.steps and env.world.opponent_active
    assert env.world.guard is not None and env.world.guard.post == post
    env.close()

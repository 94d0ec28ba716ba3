"""The same seed gives the same trajectory; another seed gives another."""

from __future__ import annotations

import numpy as np

import scenarios


def _trajectory(seed: int, steps: int = 200) -> np.ndarray:
    env = scenarios.make_env("navigation", seed=seed)
    env.action_space.seed(seed)
    obs, info = env.reset(seed=seed)
    rows = [np.concatenate([obs, info["robot"]])]
    for _ in range(steps):
        obs, _, _, _, info = env.step(env.action_space.sample())
        rows.append(np.concatenate([obs, info["robot"]]))
    env.close()
    return np.array(rows)


def test_same_seed_same_trajectory() -> None:
    a, b = _trajectory(7), _trajectory(7)
    np.testing.assert_array_equal(a, b)
    travelled = np.abs(np.diff(a[:, 6:8], axis=0)).sum()
    assert travelled > 1.0  # the robot really moved, so equality means something


def test_different_seed_differs() -> None:
    a, b = _trajectory(7), _trajectory(8)
    assert np.abs(a[:, 6:9] - b[:, 6:9]).max() > 0.1


def test_reset_clears_history() -> None:
    env = scenarios.make_env("navigation")
    runs = []
    for _ in range(2):
        env.reset(seed=1)
        poses = [env.step(a)[4]["robot"] for a in [8] * 40 + [2] * 20 + [6] * 40]
        runs.append(poses)
    env.close()
    assert runs[0] == runs[1]

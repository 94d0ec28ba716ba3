"""A demonstration: one episode of a coach's task as the learner sees it, a sequence of (observation, action)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from scenarios.coach.experts import EXPERTS
from scenarios.env import SoccerEnv


@dataclass(frozen=True)
class Demonstration:
    """Observations (T + 1, n) before each action and after the last, the actions (T,), and the outcome."""

    task: str
    seed: int
    observations: np.ndarray
    actions: np.ndarray
    success: bool

    def __len__(self) -> int:
        return len(self.actions)


def record(env: SoccerEnv, task: str, seed: int) -> Demonstration:
    """Run the coach's expert for `task` for one episode from the task's seeded start, recording what it did."""
    if task not in EXPERTS:
        raise ValueError(f"no coach expert for task {task!r}; allowed: {sorted(EXPERTS)}")
    expert = EXPERTS[task]()
    obs, _ = env.reset(seed=seed, options={"task": task})
    observations, actions = [obs], []
    terminated = truncated = False
    info: dict[str, object] = {}
    while not (terminated or truncated):
        a = expert.act(env.world)
        obs, _, terminated, truncated, info = env.step(a)
        observations.append(obs)
        actions.append(a)
    return Demonstration(task, seed, np.array(observations), np.array(actions, dtype=np.int64), bool(info["success"]))

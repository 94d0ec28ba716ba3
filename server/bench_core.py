"""The learning system's own costs in `mlrl-lab bench`, on the S3 hierarchy the lab really builds.

- `hierarchy_us_per_step`: what one control step of task execution costs in the hierarchy alone (states up,
  behaviour activation down), replayed on observations recorded from real episodes, so no world is stepped.
- `module_replans_per_s`: modules replanned per second on a 162-state layer with 40 modules, one batched,
  warm-started replan after each few new transitions.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from mlrl_core import Layer
from server.experiment import Experiment

S3 = "navigation"
TASK = "reach_goal_front"


def built_s3(seed: int = 0) -> Experiment:
    """The S3 experiment after its whole learning stage."""
    exp = Experiment(S3, seed)
    while not exp.learning_done:
        exp.learn(10_000)
    return exp


def hierarchy_overhead(exp: Experiment, episodes: int = 5) -> dict[str, Any]:
    """Microseconds per control step spent in the hierarchy during task execution."""
    recorded = []
    for k in range(episodes):
        exp.start_episode(TASK, seed=100 + k)
        while True:
            recorded.append(dict(exp.driver.obs or {}))
            if exp.step_episode() is not None:
                break
    runner = exp.task_runner(TASK, seed=0)
    t = time.perf_counter()
    for obs in recorded:
        runner.act(obs)
    per_step = (time.perf_counter() - t) / len(recorded) * 1e6
    counts = [sum(la.n_modules for la in level) for level in exp.hierarchy.levels]
    return {"hierarchy_us_per_step": per_step, "hierarchy_modules_per_level": counts, "hierarchy_steps": len(recorded)}


def replan_rate(exp: Experiment, modules: int = 40, batch: int = 10, seconds: float = 2.0) -> dict[str, Any]:
    """Module replans per second: 40 modules on the 162-state bottom model, replanned once per `batch` transitions."""
    bottom = exp.hierarchy.bottom
    layer = Layer("bench", 1, bottom.space, bottom.actions, gamma=bottom.gamma)
    layer.model.merge(bottom.model)
    for s in np.argsort(-bottom.model.visits)[:modules]:
        layer.add_module(frozenset({int(s)}))
    layer.plan()
    counts = bottom.model.counts().tocoo()
    transitions = [
        (int(r) // bottom.actions.n, int(r) % bottom.actions.n, int(c))
        for r, c in zip(counts.row, counts.col, strict=True)
    ]
    rng = np.random.default_rng(0)
    replans = 0
    t = time.perf_counter()
    while time.perf_counter() - t < seconds:
        for i in rng.integers(len(transitions), size=batch):
            layer.observe(*transitions[i])
        layer.refresh()
        replans += 1
    elapsed = time.perf_counter() - t
    return {
        "module_replans_per_s": replans * modules / elapsed,
        "layer_replans_per_s": replans / elapsed,
        "replan_states": layer.n_states,
        "replan_modules": modules,
    }


def run(seed: int = 0) -> dict[str, Any]:
    exp = built_s3(seed)
    return hierarchy_overhead(exp) | replan_rate(exp)

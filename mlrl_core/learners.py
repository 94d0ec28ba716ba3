"""How a layer's modules learn their values: two learners behind one interface (DESIGN 3.2).

Both learn off-policy from every transition of their layer, for every module at once, so a randomly moving robot
trains all modules together.
- `ModelBased` (the default, ours): value iteration on the layer's shared transition counts, batched over the
  modules and warm-started from the previous values when new data arrive.
- `QLearning` (the paper's): tabular Q-learning, one update per transition for every module; a module created
  later catches up by replaying the layer's recorded transitions.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from .model import TransitionModel
from .planning import Plan, value_iteration


class Learner(Protocol):
    """Turns a layer's experience into values and Q for each of its modules."""

    kind: str

    def observe(self, s: int, a: int, s_next: int, goals: np.ndarray, gamma: float, plan: Plan) -> bool:
        """Learn from one transition; True when `plan` was updated in place (no replan needed)."""
        ...

    def plan(self, model: TransitionModel, goals: np.ndarray, gamma: float, start: Plan) -> Plan:
        """Values and Q of every module (columns of `goals`) from all experience so far."""
        ...


@dataclass
class ModelBased:
    """Value iteration on the maximum-likelihood model, all modules in one batch."""

    tol: float = 1e-6
    kind: str = "model_based"

    def observe(self, s: int, a: int, s_next: int, goals: np.ndarray, gamma: float, plan: Plan) -> bool:
        return False  # the counts are the model; values follow at the next replan

    def plan(self, model: TransitionModel, goals: np.ndarray, gamma: float, start: Plan) -> Plan:
        v0 = start.values
        if v0.shape != goals.shape:
            v0 = np.hstack([v0, np.zeros((goals.shape[0], goals.shape[1] - v0.shape[1]))])
        return value_iteration(model.probabilities(), model.n_actions, goals, gamma, start=v0, tol=self.tol)


@dataclass
class QLearning:
    """Tabular Q-learning with learning rate `alpha`; new modules replay the recorded transitions."""

    alpha: float = 0.2
    replay_sweeps: int = 20
    """Passes over the recorded transitions that a replan makes."""
    kind: str = "q_learning"
    transitions: list[tuple[int, int, int]] = field(default_factory=list)

    def observe(self, s: int, a: int, s_next: int, goals: np.ndarray, gamma: float, plan: Plan) -> bool:
        self.transitions.append((s, a, s_next))
        if plan.q.shape[2] != goals.shape[1]:
            return False  # modules were added since the last plan: a replan replays everything for them
        self._update(plan.q, s, a, s_next, goals, gamma)
        row = plan.q[s].max(axis=0)
        plan.values[s] = np.where(goals[s], 1.0, row)
        return True

    def plan(self, model: TransitionModel, goals: np.ndarray, gamma: float, start: Plan) -> Plan:
        n, m = goals.shape
        q = np.zeros((n, model.n_actions, m))
        q[:, :, : start.q.shape[2]] = start.q
        for _ in range(self.replay_sweeps):
            for s, a, s_next in self.transitions:
                self._update(q, s, a, s_next, goals, gamma)
        values = np.where(goals, 1.0, q.max(axis=1))
        return Plan(values=values, q=q, sweeps=self.replay_sweeps)

    def _update(self, q: np.ndarray, s: int, a: int, s_next: int, goals: np.ndarray, gamma: float) -> None:
        # The same values as the model-based planner: V = 1 on the (absorbing) goal, Q(s, a) = gamma * V(s').
        target = gamma * np.where(goals[s_next], 1.0, q[s_next].max(axis=0))
        q[s, a] += self.alpha * (target - q[s, a])


LEARNERS = {"model_based": ModelBased, "q_learning": QLearning}


def make_learner(kind: str) -> Learner:
    """A learner by name: "model_based" or "q_learning"."""
    if kind not in LEARNERS:
        raise ValueError(f"learner must be one of {sorted(LEARNERS)}, got {kind!r}")
    return LEARNERS[kind]()

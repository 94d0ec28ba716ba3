"""How a layer's modules learn their values: two learners behind one interface (DESIGN 3.2).

Both learn off-policy from every transition of their layer, for every module at once, so a randomly moving robot
trains all modules together.
- `ModelBased` (the default, ours): value iteration on the layer's shared transition counts, batched over the
  modules and warm-started from the previous values when new data arrive.
- `QLearning` (the paper's): tabular Q-learning, one update per transition for every module; a module created
  later catches up by replaying the layer's recorded transitions.

A learner is made from its options (`ModelBasedOptions`, `QLearningOptions`): frozen, checked data that a recipe
holds for each layer (`LayerSpec.learner`), so a rebuilt or loaded layer learns on as it was built to. A learner's
name alone stands for its options at their defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Protocol

import numpy as np

from .model import TransitionModel
from .planning import Plan, value_iteration


@dataclass(frozen=True)
class ModelBasedOptions:
    """How the model-based learner plans."""

    kind: ClassVar[str] = "model_based"
    tol: float = 1e-6
    """Value iteration stops once a sweep changes no value by this much or more."""

    def __post_init__(self) -> None:
        if not _is_number(self.tol) or not 0.0 < self.tol < math.inf:
            raise ValueError(f"tol must be a positive number, got {self.tol!r}")

    def make(self) -> ModelBased:
        """A fresh learner with these options."""
        return ModelBased(self)


@dataclass(frozen=True)
class QLearningOptions:
    """How the Q-learner updates and replays."""

    kind: ClassVar[str] = "q_learning"
    alpha: float = 0.2
    """The learning rate: the share of the way to its target that one update moves Q(s, a)."""
    replay_sweeps: int = 20
    """Passes over the recorded transitions that a replan makes."""

    def __post_init__(self) -> None:
        if not _is_number(self.alpha) or not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"alpha must lie in (0, 1], got {self.alpha!r}")
        if isinstance(self.replay_sweeps, bool) or not isinstance(self.replay_sweeps, int) or self.replay_sweeps < 1:
            raise ValueError(f"replay_sweeps must be a positive integer, got {self.replay_sweeps!r}")

    def make(self) -> QLearning:
        """A fresh learner with these options and no recorded transitions."""
        return QLearning(self)


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


LearnerOptions = ModelBasedOptions | QLearningOptions
"""A learner's name and options: what a recipe says about how a layer learns."""

LEARNERS: dict[str, type[LearnerOptions]] = {o.kind: o for o in (ModelBasedOptions, QLearningOptions)}
"""The learners' options by name."""


class Learner(Protocol):
    """Turns a layer's experience into values and Q for each of its modules."""

    @property
    def options(self) -> LearnerOptions:
        """What the learner was made with; `options.kind` names it."""
        ...

    def observe(self, s: int, a: int, s_next: int, goals: np.ndarray, gamma: float, plan: Plan) -> bool:
        """Learn from one transition; True when `plan` was updated in place (no replan needed)."""
        ...

    def plan(self, model: TransitionModel, goals: np.ndarray, gamma: float, start: Plan) -> Plan:
        """Values and Q of every module (columns of `goals`) from all experience so far."""
        ...


@dataclass
class ModelBased:
    """Value iteration on the maximum-likelihood model, all modules in one batch."""

    options: ModelBasedOptions = ModelBasedOptions()

    def observe(self, s: int, a: int, s_next: int, goals: np.ndarray, gamma: float, plan: Plan) -> bool:
        return False  # the counts are the model; values follow at the next replan

    def plan(self, model: TransitionModel, goals: np.ndarray, gamma: float, start: Plan) -> Plan:
        v0 = start.values
        if v0.shape != goals.shape:
            v0 = np.hstack([v0, np.zeros((goals.shape[0], goals.shape[1] - v0.shape[1]))])
        return value_iteration(model.probabilities(), model.n_actions, goals, gamma, start=v0, tol=self.options.tol)


@dataclass
class QLearning:
    """Tabular Q-learning at its options' learning rate; new modules replay the recorded transitions."""

    options: QLearningOptions = QLearningOptions()
    transitions: list[tuple[int, int, int]] = field(default_factory=list)
    """Every transition observed, in order: what a replan replays (and what a checkpoint stores)."""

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
        sweeps = self.options.replay_sweeps
        for _ in range(sweeps):
            for s, a, s_next in self.transitions:
                self._update(q, s, a, s_next, goals, gamma)
        values = np.where(goals, 1.0, q.max(axis=1))
        return Plan(values=values, q=q, sweeps=sweeps)

    def _update(self, q: np.ndarray, s: int, a: int, s_next: int, goals: np.ndarray, gamma: float) -> None:
        # The same values as the model-based planner: V = 1 on the (absorbing) goal, Q(s, a) = gamma * V(s').
        target = gamma * np.where(goals[s_next], 1.0, q[s_next].max(axis=0))
        q[s, a] += self.options.alpha * (target - q[s, a])


def learner_options(learner: str | LearnerOptions) -> LearnerOptions:
    """The options `learner` stands for: a learner's name means its default options."""
    if isinstance(learner, LearnerOptions):
        return learner
    if isinstance(learner, str) and learner in LEARNERS:
        return LEARNERS[learner]()
    raise ValueError(f"unknown learner {learner!r}; the learners are {sorted(LEARNERS)}, by name or as their options")


def make_learner(learner: str | LearnerOptions = "model_based") -> Learner:
    """A fresh learner by name ("model_based", "q_learning") with its default options, or from its options."""
    return learner_options(learner).make()

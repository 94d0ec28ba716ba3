"""A layer: modules that share one state space, one action space and one model (S4's definition).

The bottom layer reads its state from the observation; a higher layer's state is the winner among the modules
of the layer below (S3's stacking). Planning is batched over all modules of the layer.
"""

from __future__ import annotations

import numpy as np

from .actions import Modules, Primitive
from .model import TransitionModel
from .module import LearningModule
from .planning import Plan, value_iteration
from .spaces import StateSpace
from .variables import Observation


class WinnerSpace:
    """A higher layer's state: which lower module has the highest goal state activation (S3).

    State k < n_modules means lower module k wins; the last state means no lower module is active at all.
    """

    def __init__(self, lower: Layer) -> None:
        self.lower = lower
        self.n = lower.n_modules + 1
        self.none = lower.n_modules
        self.name = f"winner of {lower.id}"

    def describe(self, state: int) -> str:
        if state == self.none:
            return f"no module of {self.lower.id} active"
        return f"{self.lower.modules[state].id} wins"


class Layer:
    """Modules sharing a state space, an action space and a transition model."""

    def __init__(
        self,
        layer_id: str,
        level: int,
        space: StateSpace | WinnerSpace,
        actions: Primitive | Modules,
        *,
        gamma: float,
    ) -> None:
        self.id = layer_id
        self.level = level
        self.space = space
        self.actions = actions
        self.gamma = gamma
        self.model = TransitionModel(space.n, actions.n)
        self.modules: list[LearningModule] = []
        self._goals = np.zeros((space.n, 0), dtype=bool)
        self._plan = Plan(np.zeros((space.n, 0)), np.zeros((space.n, actions.n, 0)), 0)
        self.winner = np.full(space.n, 0, dtype=np.int64)
        self.replans = 0

    @property
    def n_states(self) -> int:
        return self.space.n

    @property
    def n_modules(self) -> int:
        return len(self.modules)

    @property
    def values(self) -> np.ndarray:
        """Goal state activations g of every module in every state, shape (n_states, n_modules)."""
        return self._plan.values

    @property
    def q(self) -> np.ndarray:
        """Action values of every module, shape (n_states, n_actions, n_modules)."""
        return self._plan.q

    @property
    def goal_mask(self) -> np.ndarray:
        """Which states lie in which module's goal, shape (n_states, n_modules)."""
        return self._goals

    def state_of(self, obs: Observation) -> int:
        """The bottom layer's state of an observation."""
        if isinstance(self.space, WinnerSpace):
            raise TypeError(f"layer {self.id} reads its state from the layer below, not from observations")
        return self.space.index(obs)

    def describe(self, state: int) -> str:
        return self.space.describe(state)

    def add_module(self, goal: frozenset[int]) -> LearningModule:
        """Create a module with goal set `goal`; call `plan()` before using its values."""
        if not goal or min(goal) < 0 or max(goal) >= self.n_states:
            raise ValueError(f"goal {sorted(goal)} lies outside layer {self.id}'s {self.n_states} states")
        k = self.n_modules
        desc = " or ".join(self.describe(s) for s in sorted(goal)[:3]) + (" ..." if len(goal) > 3 else "")
        module = LearningModule(f"{self.id}.m{k}", self.id, k, frozenset(goal), desc)
        self.modules.append(module)
        column = np.zeros((self.n_states, 1), dtype=bool)
        column[sorted(goal), 0] = True
        self._goals = np.hstack([self._goals, column])
        return module

    def plan(self) -> Plan:
        """Replan all modules at once on the current model, warm-started from the last values."""
        start = self._plan.values
        if start.shape[1] < self.n_modules:
            start = np.hstack([start, np.zeros((self.n_states, self.n_modules - start.shape[1]))])
        self._plan = value_iteration(self.model.probabilities(), self.actions.n, self._goals, self.gamma, start=start)
        self.replans += 1
        values = self._plan.values
        best = values.argmax(axis=1) if self.n_modules else np.zeros(self.n_states, dtype=np.int64)
        none = self.n_modules
        self.winner = np.where(values.max(axis=1, initial=0.0) > 0.0, best, none)
        return self._plan

    def plan_goal(self, goal: frozenset[int]) -> tuple[np.ndarray, np.ndarray]:
        """Values and Q for a goal set that is not one of the layer's modules (a task's target)."""
        mask = np.zeros((self.n_states, 1), dtype=bool)
        mask[sorted(goal), 0] = True
        plan = value_iteration(self.model.probabilities(), self.actions.n, mask, self.gamma)
        return plan.values[:, 0], plan.q[:, :, 0]

    def module_by_goal(self, state: int) -> LearningModule | None:
        """The first module whose goal contains `state`."""
        return next((m for m in self.modules if state in m.goal), None)

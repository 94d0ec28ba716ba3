"""A layer: modules that share one state space, one action space and one model (S4's definition).

A bottom layer reads its state from the observation; a higher layer's state is an `Activation` of the modules of
the layers below. Values are computed for all modules of a layer at once by its learner.
"""

from __future__ import annotations

import numpy as np

from .actions import ActionSpace
from .activation import Activation
from .learners import Learner, ModelBased
from .model import TransitionModel
from .module import LearningModule
from .planning import Plan
from .spaces import LOST, StateSpace
from .variables import Observation


class Layer:
    """Modules sharing a state space, an action space and a transition model."""

    def __init__(
        self,
        layer_id: str,
        level: int,
        space: StateSpace | Activation,
        actions: ActionSpace,
        *,
        gamma: float,
        learner: Learner | None = None,
    ) -> None:
        if not 0.0 < gamma < 1.0:
            raise ValueError(f"layer {layer_id}: gamma must lie in (0, 1), got {gamma}")
        self.id = layer_id
        self.level = level
        self.space = space
        self.actions = actions
        self.gamma = gamma
        self.learner: Learner = learner or ModelBased()
        self.model = TransitionModel(space.n, actions.n)
        self.modules: list[LearningModule] = []
        self._goals = np.zeros((space.n, 0), dtype=bool)
        self._plan = Plan(np.zeros((space.n, 0)), np.zeros((space.n, actions.n, 0)), 0)
        self.winner = np.full(space.n, 0, dtype=np.int64)
        self.replans = 0
        self.stale = 0
        """Transitions recorded since the last replan."""
        self.read_by: list[str] = []
        """Names of the Activation spaces built on this layer's modules; while any exists the modules are fixed."""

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

    def observes(self, state: int) -> bool:
        """Whether `state` places the layer's object (not LOST, not a "not seen" state)."""
        return state != LOST and not self.space.is_lost(state)

    def state_of(self, obs: Observation) -> int:
        """The bottom layer's state of an observation."""
        if isinstance(self.space, Activation):
            raise TypeError(f"layer {self.id} reads its state from the layers below, not from observations")
        return self.space.index(obs)

    def describe(self, state: int) -> str:
        return self.space.describe(state)

    def add_module(self, goal: frozenset[int], *, name: str = "") -> LearningModule:
        """Create a module with goal set `goal` (id "<layer>.<name>", by default "<layer>.m<k>"); call `plan()`
        before using its values."""
        if not goal or min(goal) < 0 or max(goal) >= self.n_states:
            raise ValueError(f"goal {sorted(goal)} lies outside layer {self.id}'s {self.n_states} states")
        if self.read_by:
            raise ValueError(f"layer {self.id}'s modules are fixed: {self.read_by} reads them")
        k = self.n_modules
        module_id = f"{self.id}.{name or f'm{k}'}"
        if any(m.id == module_id for m in self.modules):
            raise ValueError(f"layer {self.id} already has a module {module_id!r}")
        desc = " or ".join(self.describe(s) for s in sorted(goal)[:3]) + (" ..." if len(goal) > 3 else "")
        module = LearningModule(module_id, self.id, k, frozenset(goal), desc)
        self.modules.append(module)
        column = np.zeros((self.n_states, 1), dtype=bool)
        column[sorted(goal), 0] = True
        self._goals = np.hstack([self._goals, column])
        return module

    def observe(self, s: int, a: int, s_next: int) -> None:
        """Learn from one (macro) transition, for every module of the layer at once."""
        self.model.record(s, a, s_next)
        if self.learner.observe(s, a, s_next, self._goals, self.gamma, self._plan):
            self._update_winner(np.array([s]))  # the learner changed row s in place
        else:
            self.stale += 1

    def refresh(self) -> bool:
        """Replan once for all modules if data arrived since the last plan; True if it replanned."""
        if self.stale == 0:
            return False
        self.plan()
        return True

    def plan(self) -> Plan:
        """Replan all modules at once on all experience so far, warm-started from the last values."""
        self._plan = self.learner.plan(self.model, self._goals, self.gamma, self._plan)
        self.replans += 1
        self.stale = 0
        self._update_winner(np.arange(self.n_states))
        return self._plan

    def _update_winner(self, rows: np.ndarray) -> None:
        self.winner[rows] = winner_of(self._plan.values[rows])

    @property
    def plan_state(self) -> Plan:
        """The last plan (values, Q, sweeps), for saving."""
        return self._plan

    def restore(self, plan: Plan, winner: np.ndarray, *, replans: int, stale: int) -> None:
        """Put back a saved plan; the goals come from the modules, the model is restored on its own."""
        if plan.values.shape != self._goals.shape or plan.q.shape != (self.n_states, self.actions.n, self.n_modules):
            raise ValueError(
                f"layer {self.id}: saved plan of shape {plan.values.shape} does not fit {self._goals.shape}"
            )
        self._plan = plan
        self.winner = np.asarray(winner, dtype=np.int64).copy()
        self.replans, self.stale = replans, stale

    def plan_goal(self, goal: frozenset[int]) -> tuple[np.ndarray, np.ndarray]:
        """Values and Q for a goal set that is not one of the layer's modules (a task's target)."""
        mask = np.zeros((self.n_states, 1), dtype=bool)
        mask[sorted(goal), 0] = True
        empty = Plan(np.zeros((self.n_states, 0)), np.zeros((self.n_states, self.actions.n, 0)), 0)
        plan = self.learner.plan(self.model, mask, self.gamma, empty)
        return plan.values[:, 0], plan.q[:, :, 0]

    def module_by_goal(self, state: int) -> LearningModule | None:
        """The first module whose goal contains `state`."""
        return next((m for m in self.modules if state in m.goal), None)


def winner_of(values: np.ndarray) -> np.ndarray:
    """The winner each row of goal activations (states x modules) gives: the module with the highest g, or the
    number of modules (none) where every g is 0."""
    m = values.shape[1]
    if m == 0:
        return np.zeros(len(values), dtype=np.int64)
    return np.where(values.max(axis=1) > 0.0, values.argmax(axis=1), m)

"""The coach's learning modules: one subtask module per two-variable subspace, one task module per task (S6).

A subtask module is a learning module on its own layer, whose state space is a grid over two observation
variables (the subspace the coach's instructions selected) and whose goal is the area where the subtask's
subgoal candidates gathered. A task module sits one level up: its state is the pattern of the goal state
activations of the subtask modules the task uses, and it activates one of them at a time.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..actions import Primitive
from ..layer import Layer
from ..module import LearningModule
from ..spaces import LOST, Grid, StateSpace
from ..variables import Observation, Variable
from .instructions import CoachInstruction, macro_transitions


@dataclass(frozen=True, eq=False)
class SubtaskModule:
    """A learning module for one subtask, on its layer's grid over two observation variables."""

    layer: Layer
    module: LearningModule
    task: str = ""
    """The task whose instructions created it; empty for a module the caller gave."""

    def __post_init__(self) -> None:
        space = self.layer.space
        if not isinstance(space, Grid) or len(space.variables) != 2:
            raise TypeError(f"layer {self.layer.id}: a subtask module needs a Grid over two variables")
        if not isinstance(self.layer.actions, Primitive):
            raise TypeError(f"layer {self.layer.id}: a subtask module sends motor commands (a Primitive space)")
        if self.module.layer_id != self.layer.id or self.layer.modules[self.module.index] is not self.module:
            raise ValueError(f"module {self.module.id} does not belong to layer {self.layer.id}")

    @property
    def id(self) -> str:
        return self.module.id

    @property
    def grid(self) -> Grid:
        assert isinstance(self.layer.space, Grid)
        return self.layer.space

    @property
    def variables(self) -> tuple[str, str]:
        a, b = self.grid.variables
        return (a.name, b.name)

    def states(self, observations: Sequence[Observation]) -> np.ndarray:
        """The module's grid state of each observation (LOST where it cannot be placed)."""
        return np.fromiter((self.grid.index(o) for o in observations), dtype=np.int64, count=len(observations))

    def activations(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Goal state activation g and whether the state lies in the goal, per state; g = 0 where LOST."""
        seen = states != LOST
        g = np.zeros(len(states))
        g[seen] = self.layer.values[states[seen], self.module.index]
        goal = np.zeros(len(states), dtype=bool)
        goal[seen] = self.layer.goal_mask[states[seen], self.module.index]
        return g, goal

    def activation(self, obs: Observation) -> float:
        """Goal state activation g of one observation."""
        s = self.grid.index(obs)
        return 0.0 if s == LOST else float(self.layer.values[s, self.module.index])

    def learn(self, instructions: Sequence[CoachInstruction], hold_timeout: int) -> int:
        """Count the instructions' macro transitions on this module's grid into its layer's model; replan."""
        n = learn_layer(self.layer, instructions, self.states, hold_timeout)
        self.layer.plan()
        return n


def learn_layer(
    layer: Layer,
    instructions: Sequence[CoachInstruction],
    states_of: Callable[[Sequence[Observation]], np.ndarray],
    hold_timeout: int,
) -> int:
    """Record every instruction's macro transitions, on the states `states_of(observations)` gives, in `layer`."""
    n = 0
    for instr in instructions:
        for s, a, s_next in macro_transitions(states_of(instr.observations), instr.actions, hold_timeout):
            layer.observe(s, a, s_next)
            n += 1
    return n


LEVELS = ("far", "near", "goal")
"""Quantised goal state activation in a task module's pattern: g < theta, theta <= g < 1, in the goal."""


class TaskPattern(StateSpace):
    """The pattern of the goal state activations of a task's subtask modules, each quantised to LEVELS (DESIGN 3.4).

    State = sum over modules of level_i * 3^(k-1-i), first module most significant; 3^k states.
    """

    def __init__(self, modules: Sequence[SubtaskModule], theta: float, *, name: str = "") -> None:
        if not modules:
            raise ValueError("a task pattern needs at least one subtask module")
        self.modules = tuple(modules)
        self.theta = theta
        self.n = len(LEVELS) ** len(self.modules)
        self.name = name or "pattern of " + ", ".join(m.id for m in self.modules)
        seen: dict[str, Variable] = {}
        for m in self.modules:
            for v in m.grid.variables:
                seen.setdefault(v.name, v)
        self._variables = tuple(seen.values())

    @property
    def variables(self) -> tuple[Variable, ...]:
        return self._variables

    def levels(self, observations: Sequence[Observation]) -> np.ndarray:
        """Level of every module per observation, shape (T, k)."""
        out = np.zeros((len(observations), len(self.modules)), dtype=np.int64)
        for i, m in enumerate(self.modules):
            g, goal = m.activations(m.states(observations))
            out[:, i] = np.where(goal, 2, np.where(g >= self.theta, 1, 0))
        return out

    def states(self, observations: Sequence[Observation]) -> np.ndarray:
        """The pattern state of each observation."""
        weights = len(LEVELS) ** np.arange(len(self.modules) - 1, -1, -1)
        return self.levels(observations) @ weights

    def index(self, obs: Observation) -> int:
        return int(self.states([obs])[0])

    def describe(self, state: int) -> str:
        k = len(self.modules)
        digits = [(state // len(LEVELS) ** (k - 1 - i)) % len(LEVELS) for i in range(k)]
        return ", ".join(f"{m.id} {LEVELS[d]}" for m, d in zip(self.modules, digits, strict=True))


@dataclass(frozen=True, eq=False)
class TaskModule:
    """What stands for one instructed task: an upper module over the pattern of its subtask modules.

    A task that uses a single subtask module needs no upper module (S6: task 1 gives one module); then `layer`
    and `module` are None and that subtask module stands for the task.
    """

    task: str
    uses: tuple[SubtaskModule, ...]
    layer: Layer | None = None
    module: LearningModule | None = None

    @property
    def id(self) -> str:
        return self.module.id if self.module is not None else self.uses[0].id

    def choose(self, obs: Observation) -> SubtaskModule | None:
        """The subtask module the task module activates in `obs` (behaviour activation); None where it knows none."""
        if self.layer is None or self.module is None:
            return self.uses[0]
        s = self.layer.state_of(obs)
        row = self.layer.q[s, :, self.module.index]
        allowed = ~np.array([m.module.reached(int(m.grid.index(obs))) for m in self.uses])
        row = np.where(allowed, row, -1.0)
        a = int(row.argmax())
        return self.uses[a] if row[a] > 0.0 else None

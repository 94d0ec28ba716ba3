"""The coach's learning modules: one subtask module per two-variable subspace, one task module per task (S6).

A subtask module is a learning module on its own layer, whose state space is a grid over two observation
variables (the subspace the coach's instructions selected) and whose goal is the area where the subtask's
subgoal candidates gathered. A task module sits one level up: its state is the pattern of the goal state
activations of the subtask modules the task uses (an `Activation`), and it activates one of them at a time.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..actions import Primitive
from ..activation import Activation
from ..layer import Layer
from ..module import LearningModule
from ..spaces import LOST, Grid
from ..variables import Observation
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
"""Quantised goal state activation in a task layer's pattern: g < theta, theta <= g < 1, in the goal (g = 1). The
task layer's state space is `Activation(subtask layers, "pattern", cuts=(theta, 1.0))` (DESIGN 3.4)."""


def task_activation(uses: Sequence[SubtaskModule], theta: float, *, name: str = "") -> Activation:
    """The pattern of the goal state activations of the layers of `uses`, each quantised to LEVELS; 3^k states,
    the first module most significant."""
    if not uses:
        raise ValueError("a task pattern needs at least one subtask module")
    layers = list({id(m.layer): m.layer for m in uses}.values())
    return Activation(layers, "pattern", cuts=(theta, 1.0), name=name)


def describe_pattern(space: Activation, state: int) -> str:
    """A task pattern state in words, e.g. "C1.m0 near, C2.m0 goal"."""
    k = len(space.modules)
    digits = [(state // space.levels ** (k - 1 - i)) % space.levels for i in range(k)]
    return ", ".join(f"{m} {LEVELS[d]}" for m, d in zip(space.modules, digits, strict=True))


@dataclass(frozen=True, eq=False)
class TaskModule:
    """What stands for one instructed task: an upper module over the pattern of its subtask modules.

    A task that uses a single subtask module needs no upper module (S6: task 1 gives one module); then `layer`
    and `module` are None and that subtask module stands for the task. Run it with
    `TaskRunner(coach.hierarchy, target, None, rng, top=task.top)`, on the hierarchy's own timeouts.
    """

    task: str
    uses: tuple[SubtaskModule, ...]
    layer: Layer | None = None
    module: LearningModule | None = None

    @property
    def id(self) -> str:
        return self.module.id if self.module is not None else self.uses[0].id

    @property
    def top(self) -> str:
        """Id of the layer that stands for the task in the coach's hierarchy (`TaskRunner`'s `top`)."""
        return self.layer.id if self.layer is not None else self.uses[0].layer.id

"""Task execution from a target situation (S3, S4): an observation read at the goal.

The target is mapped up through the layers. At each layer the module whose goal contains the target state is
selected; where no module has it, the layer plans a task module on its own model. Execution runs top-down: the
highest layer not yet in its target state is in control, and once it gets there control passes down a level,
until the bottom layer brings the robot into the target state itself and holds the rest command.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .control import Controller, Greedy, Timeouts, rest_action
from .hierarchy import Hierarchy
from .spaces import LOST
from .variables import Observation


@dataclass(frozen=True)
class TaskTarget:
    """A task's target state at one layer and the plan that leads there."""

    level: int
    state: int
    label: str
    values: np.ndarray
    q: np.ndarray


def targets_of(hierarchy: Hierarchy, target: Observation) -> list[TaskTarget]:
    """The task's target at every layer, bottom first."""
    states = hierarchy.states(target)
    if states[0] == LOST:
        raise ValueError("the target observation cannot be placed in the bottom layer's state space")
    out = []
    for layer, s in zip(hierarchy.layers, states, strict=True):
        module = layer.module_by_goal(s)
        if module is not None:
            k = module.index
            out.append(TaskTarget(layer.level, s, module.id, layer.values[:, k], layer.q[:, :, k]))
        else:
            values, q = layer.plan_goal(frozenset({s}))
            out.append(TaskTarget(layer.level, s, f"task@{layer.id}", values, q))
    return out


class TaskRunner:
    """Executes one task on a built hierarchy, one control step at a time."""

    def __init__(self, hierarchy: Hierarchy, target: Observation, timeouts: Timeouts, rng: np.random.Generator):
        self.hierarchy = hierarchy
        self.targets = targets_of(hierarchy, target)
        self.controller = Controller(hierarchy, timeouts, rng)
        self.level = 0
        self.reached = False

    def reset(self) -> None:
        """Start a new episode: control returns to the top."""
        self.level = 0
        self.reached = False
        self.controller.trace.clear()

    @property
    def chain(self) -> list[str]:
        return self.controller.chain if not self.reached else [self.targets[0].label]

    def act(self, obs: Observation) -> int:
        """The motor command for this control step."""
        states = self.hierarchy.states(obs)
        level = self._controlling_level(states)
        self.reached = level == 0
        if self.reached:
            self.controller.states = states
            self.level = 0
            return rest_action(self.hierarchy.bottom)
        if level != self.level:
            t = self.targets[level - 1]
            self.controller.take_control(level, Greedy(t.label, t.values, t.q))
            self.level = level
        return self.controller.act(obs)

    def _controlling_level(self, states: list[int]) -> int:
        """Control only descends: the layer in charge stays until it is in its target state (0: all reached)."""
        top = self.level or len(self.targets)
        for t in reversed(self.targets[:top]):
            if states[t.level - 1] != t.state:
                return t.level
        return 0

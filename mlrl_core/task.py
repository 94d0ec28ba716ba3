"""Task execution from a target situation (S3, S4): an observation read at the goal.

The target is mapped up through the layers. At each layer the module whose goal contains the target state is
selected; where no module has it, the layer plans a task module on its own model. Execution runs top-down along
the task's path of layers: the highest layer not yet in its target state is in control, and once it gets there
control passes down a level, until the bottom layer brings the robot into the target state itself and holds the
rest commands.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .actions import Modules
from .control import Commands, Controller, rest_commands
from .hierarchy import Hierarchy
from .hold import Timeouts
from .layer import Layer
from .spaces import LOST
from .variables import Observation


@dataclass(frozen=True)
class TaskTarget:
    """A task's target state at one layer and the plan that leads there."""

    layer: Layer
    state: int
    label: str
    values: np.ndarray
    q: np.ndarray


def task_path(hierarchy: Hierarchy, target: dict[str, int], top: str | None = None) -> list[Layer]:
    """The layers a task descends through, top first: the top layer (or `top`), then among the layers whose modules
    it activates the one with a module whose goal holds the target (else the first that places it), and so on."""
    path = [hierarchy.layer(top) if top else hierarchy.top]
    while isinstance(path[-1].actions, Modules):
        lower = [hierarchy.layer(i) for i in dict.fromkeys(m.layer_id for m in path[-1].actions.modules)]
        holds = [la for la in lower if la.module_by_goal(target[la.id]) is not None]
        places = [la for la in lower if la.observes(target[la.id])]
        path.append((holds or places or lower)[0])
    return path


def targets_of(hierarchy: Hierarchy, target: Observation, top: str | None = None) -> list[TaskTarget]:
    """The task's target at every layer of its path where the target can be placed, top first.

    A layer above may not place it: at a terminal state no lower module is active, so the winner reads "none",
    and such a layer cannot lead there; control then starts lower down.
    """
    states = hierarchy.states(target)
    path = task_path(hierarchy, states, top)
    if states[path[-1].id] == LOST:
        raise ValueError(f"the target observation cannot be placed in layer {path[-1].id}'s state space")
    out = []
    for layer in path:
        s = states[layer.id]
        if layer is not path[-1] and not layer.observes(s):
            continue
        module = layer.module_by_goal(s)
        if module is not None:
            k = module.index
            out.append(TaskTarget(layer, s, module.id, layer.values[:, k], layer.q[:, :, k]))
        else:
            values, q = layer.plan_goal(frozenset({s}))
            out.append(TaskTarget(layer, s, f"task@{layer.id}", values, q))
    return out


class TaskRunner:
    """Executes one task on a built hierarchy, one control step at a time."""

    def __init__(
        self,
        hierarchy: Hierarchy,
        target: Observation,
        timeouts: Timeouts | None,
        rng: np.random.Generator,
        *,
        top: str | None = None,
        near_steps: float = 0.0,
    ) -> None:
        """`timeouts` None: the hierarchy's own (`Hierarchy.timeouts`), else the controller's defaults. `top` names
        the layer that stands for the task, where a hierarchy holds several tasks (S6). `near_steps`: every module
        on the way picks at random among its actions within that many discounted transitions of the best
        (`Controller.near_steps`); 0 takes the best only."""
        self.hierarchy = hierarchy
        self.targets = targets_of(hierarchy, target, top)
        self.controller = Controller(
            hierarchy, timeouts or hierarchy.timeouts or Timeouts(), rng, near_steps=near_steps
        )
        self._rest = rest_commands(hierarchy)
        self.depth = -1
        """Index into `targets` of the layer in control; -1 before the first step."""
        self.reached = False

    def reset(self) -> None:
        """Start a new episode: control returns to the top."""
        self.depth = -1
        self.reached = False
        if self.controller.trace is not None:
            self.controller.trace.clear()

    @property
    def chain(self) -> list[str]:
        return self.controller.chain if not self.reached else [self.targets[-1].label]

    def act(self, obs: Observation) -> Commands:
        """The motor commands for this control step."""
        states = self.hierarchy.states(obs)
        depth = self._controlling(states)
        self.reached = depth == len(self.targets)
        if self.reached:
            self.depth = -1
            self.controller.commands = dict(self._rest)  # what is sent now, as the viewer and REST report it
            return dict(self._rest)
        if depth != self.depth:
            t = self.targets[depth]
            self.controller.take_control(t.layer, self.controller.greedy(t.layer, t.label, t.values, t.q))
            self.depth = depth
        return self.controller.act(obs, states)

    def _controlling(self, states: dict[str, int]) -> int:
        """Control only descends: the layer in charge stays until it is in its target state."""
        for i in range(max(self.depth, 0), len(self.targets)):
            t = self.targets[i]
            if states[t.layer.id] != t.state:
                return i
        return len(self.targets)

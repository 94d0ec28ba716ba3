"""The flat baseline (DESIGN 3.9): one layer on the product of the raw variables a task needs.

It learns from random experience with the same learners and runs tasks with the same `TaskRunner`, so an
experiment can compare the hierarchy with it like for like: the same world, the same budget of control steps.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .actions import Parallel, Primitive
from .control import Commands, Controller, Explorer
from .hierarchy import Hierarchy
from .hold import Timeouts
from .layer import Layer
from .learners import LearnerOptions, make_learner
from .spaces import StateSpace
from .task import TaskRunner
from .variables import Observation


@dataclass
class FlatBaseline:
    """A single layer learning from `budget` control steps of random behaviour; then tasks plan on its model."""

    space: StateSpace
    actions: Primitive | Parallel
    budget: int
    rng: np.random.Generator
    gamma: float = 0.9
    learner: str | LearnerOptions = "model_based"
    timeouts: Timeouts = field(default_factory=Timeouts)
    steps_done: int = 0

    def __post_init__(self) -> None:
        layer = Layer("flat", 1, self.space, self.actions, gamma=self.gamma, learner=make_learner(self.learner))
        self.hierarchy = Hierarchy(layer)
        self.controller = Controller(self.hierarchy, self.timeouts, self.rng)
        self.controller.take_control(layer, Explorer("explore flat", self.actions.n), record=True)

    @property
    def layer(self) -> Layer:
        return self.hierarchy.bottom

    @property
    def done(self) -> bool:
        return self.steps_done >= self.budget

    def act(self, obs: Observation) -> Commands:
        """A random exploring command; the layer counts its transitions."""
        self.steps_done += 1
        return self.controller.act(obs)

    def interrupt(self) -> None:
        self.controller.interrupt()

    def conclude(self, obs: Observation) -> None:
        self.controller.conclude(obs)

    def task(self, target: Observation, rng: np.random.Generator) -> TaskRunner:
        """A runner for the task whose target situation is `target`, planned on the flat model."""
        return TaskRunner(self.hierarchy, target, self.timeouts, rng)

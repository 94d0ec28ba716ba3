"""Automatic construction of the hierarchy on one state space (S3, Takahashi & Asada 2000).

1. Learning stage: the robot moves at random; the bottom layer's model accumulates.
2. Assignment: visit states in order of visit count; where no module has g(s) >= theta_cover, create a module
   with goal {s}. Continue until every sufficiently visited state is covered.
3. Stacking: build the next layer on the winner of the layer below, explore it by activating random lower modules
   (which act greedily), assign modules the same way, and repeat until a layer holds a single module.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .actions import Primitive
from .control import Commands, Controller, Explorer
from .hierarchy import Hierarchy
from .hold import Timeouts
from .layer import Layer
from .learners import LearnerOptions, learner_options, make_learner
from .spaces import StateSpace
from .variables import Observation


@dataclass(frozen=True)
class ConstructionConfig:
    """Parameters of the automatic construction."""

    steps: tuple[int, ...] = (120_000, 40_000, 25_000, 15_000)
    """Control steps of exploration per level, bottom first; the last value repeats for any further level."""
    theta_cover: float = 0.6
    """A state is covered when some module's goal state activation there is at least this."""
    gamma: float = 0.9
    """Discount per (macro) transition."""
    min_visits: int = 5
    """A state counts as sufficiently visited, and so must be covered, after this many transitions from it."""
    hold_timeout: int = 31
    """Control steps a motor command is sent at most while the bottom state does not change (`hold.py`)."""
    min_hold: int = 1
    """Control steps a motor command is sent at least before a change of state ends it. A robot standing on the
    border of two image cells flips between them within a step or two; counted as transitions, that jitter swamps
    the model with moves that lead nowhere, and a greedy module then dithers on the border."""
    macro_timeout: int = 91
    """Control steps a level-2 behaviour activation is held at most."""
    timeout_growth: float = 2.0
    """Each level above 2 may hold its activation this many times longer."""
    max_levels: int = 6
    """Stop stacking here even if the top layer still holds several modules."""
    learner: str | LearnerOptions = "model_based"
    """How every layer's modules learn: "model_based" (value iteration on the counts) or "q_learning" (the paper's),
    by name (default options) or as its options; held as the options."""

    def __post_init__(self) -> None:
        if not self.steps or min(self.steps) < 1:
            raise ValueError(f"steps must list positive step counts per level, got {self.steps!r}")
        if not 0.0 < self.theta_cover <= 1.0:
            raise ValueError(f"theta_cover must lie in (0, 1], got {self.theta_cover}")
        if not 1 <= self.min_hold <= self.hold_timeout:
            raise ValueError(f"min_hold must lie in [1, hold_timeout={self.hold_timeout}], got {self.min_hold}")
        object.__setattr__(self, "learner", learner_options(self.learner))  # frozen: normalised once
        if self.max_levels < 2:
            raise ValueError(f"max_levels must be at least 2, got {self.max_levels}")

    def budget(self, level: int) -> int:
        """Exploration steps for `level` (1 = bottom)."""
        return self.steps[min(level, len(self.steps)) - 1]

    def timeouts(self) -> Timeouts:
        """How the construction's layers hold their actions, and so how its hierarchy runs (`Hierarchy.timeouts`)."""
        return Timeouts(self.hold_timeout, self.macro_timeout, self.timeout_growth, self.min_hold)


def assign_modules(layer: Layer, theta_cover: float, min_visits: int) -> list[str]:
    """Cover every sufficiently visited state of `layer` with modules; returns the growth log."""
    log: list[str] = []
    layer.plan()
    visits = layer.model.visits
    for s in np.argsort(-visits, kind="stable"):
        s = int(s)
        if visits[s] < min_visits:
            break
        if not layer.observes(s):
            continue  # "not seen" is no place to reach
        best = float(layer.values[s].max()) if layer.n_modules else 0.0
        if best >= theta_cover:
            continue
        module = layer.add_module(frozenset({s}))
        layer.plan()
        log.append(
            f"module {module.id} created at layer {layer.id} for state '{layer.describe(s)}' "
            f"({visits[s]} visits): no module had g >= {theta_cover:.2f} (best {best:.2f})"
        )
    return log


@dataclass
class Progress:
    """How far the learning stage has got."""

    steps_done: int
    steps_total: int
    """The steps the stage plans; once it is done, the steps it took (it ends early when a layer holds one
    module)."""
    level: int
    levels_built: int
    done: bool


@dataclass
class AutoConstruction:
    """Drives the learning stage of S3 one control step at a time and grows the hierarchy as it goes."""

    bottom_space: StateSpace
    actions: Primitive
    config: ConstructionConfig
    rng: np.random.Generator
    growth_log: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        bottom = Layer(
            "L1", 1, self.bottom_space, self.actions, gamma=self.config.gamma, learner=make_learner(self.config.learner)
        )
        timeouts = self.config.timeouts()
        self.hierarchy = Hierarchy(bottom, timeouts=timeouts)  # a task on it, or on its checkpoint, holds alike
        self.controller = Controller(self.hierarchy, timeouts, self.rng, trace=None)
        self.level = 1
        self.steps_done = 0
        self._level_left = self.config.budget(1)
        """Exploration steps left at this level."""
        self._steps_total = sum(self.config.budget(k) for k in range(1, len(self.config.steps) + 1))
        self.done = False
        self._explore()

    @property
    def progress(self) -> Progress:
        total = self.steps_done if self.done else self._steps_total
        return Progress(self.steps_done, total, self.level, len(self.hierarchy.levels) - 1, self.done)

    def act(self, obs: Observation) -> Commands:
        """The exploring motor command for this control step; builds the level once its budget is spent."""
        if self.done:
            raise RuntimeError("the learning stage is over; run tasks on the hierarchy instead")
        a = self.controller.act(obs)
        self.steps_done += 1
        self._level_left -= 1
        if self._level_left <= 0:
            self._finish_level()
        return a

    def interrupt(self) -> None:
        """The world was reset: drop held actions so no transition spans the reset."""
        self.controller.interrupt()

    def conclude(self, obs: Observation) -> None:
        """The episode ended in `obs`: count the transitions that lead there, then drop held actions."""
        self.controller.conclude(obs)

    def _explore(self) -> None:
        layer = self.hierarchy.top
        self.controller.take_control(layer, Explorer(f"explore {layer.id}", layer.actions.n), record=True)

    def _finish_level(self) -> None:
        layer = self.hierarchy.top
        self.growth_log += assign_modules(layer, self.config.theta_cover, self.config.min_visits)
        self.hierarchy.touch()
        n = layer.n_modules
        if n == 0:
            self.growth_log.append(f"layer {layer.id} has no sufficiently visited state; construction stops")
            self.done = True
        elif n == 1:
            self.growth_log.append(f"layer {layer.id} holds a single module: the top of the hierarchy")
            self.done = True
        elif layer.level >= self.config.max_levels:
            self.growth_log.append(f"layer {layer.id} still holds {n} modules at max_levels; construction stops")
            self.done = True
        if self.done:
            self.controller.interrupt()
            return
        self.hierarchy.stack(self.config.gamma, self.config.learner)
        self.level += 1
        self._level_left = self.config.budget(self.level)
        if self.level > len(self.config.steps):
            self._steps_total += self.config.budget(self.level)
        self.growth_log.append(f"layer {self.hierarchy.top.id} stacked on the winner of {layer.id}'s {n} modules")
        self._explore()

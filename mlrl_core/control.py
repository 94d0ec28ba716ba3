"""Behaviour activation flowing down the hierarchy, with actions held as macro actions.

A chain of frames, one per layer from the controlling layer down to the bottom. Each frame holds its action
(a motor command, or the activation of one lower module) until the layer's state changes, the activated module
reaches its goal, or a timeout expires. That holding is what lets a grid over image coordinates, where most 33 ms
steps change nothing, learn a model at all (DESIGN 3.3). The frame that explores records its layer's (macro)
transitions in the layer's model.

Above the bottom, a module acting for its goal re-decides on a state change only when the change is progress (its
goal activation rose). A winner state is an abstraction that hides where inside it the robot stands, so two
neighbouring states can each recommend the module that leads back into the other; committing to the activated
module until it improves matters breaks that cycle.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from .actions import Modules, Primitive
from .hierarchy import Hierarchy
from .layer import Layer
from .spaces import LOST
from .trace import Trace
from .variables import Observation


class Chooser(Protocol):
    """Who picks a layer's actions: a module acting greedily for its goal, or an explorer."""

    label: str

    def choose(self, state: int, rng: np.random.Generator, allowed: np.ndarray | None) -> int:
        """An action for `state`; `allowed` masks out lower modules that already stand in their goal."""
        ...


def random_action(rng: np.random.Generator, n: int, allowed: np.ndarray | None) -> int:
    """A uniformly random action among the allowed ones."""
    if allowed is None or allowed.all() or not allowed.any():
        return int(rng.integers(n))
    choices = np.flatnonzero(allowed)
    return int(choices[rng.integers(len(choices))])


@dataclass
class Greedy:
    """A module (or a task's target plan) acting greedily for its goal; it wanders where it knows nothing."""

    label: str
    values: np.ndarray
    """The chooser's own goal state activation per state."""
    q: np.ndarray
    """Its action values, shape (n_states, n_actions)."""

    def choose(self, state: int, rng: np.random.Generator, allowed: np.ndarray | None) -> int:
        n = self.q.shape[1]
        if state == LOST:
            return random_action(rng, n, allowed)
        row = self.q[state] if allowed is None else np.where(allowed, self.q[state], -1.0)
        a = int(row.argmax())
        return a if row[a] > 0.0 else random_action(rng, n, allowed)


@dataclass
class Explorer:
    """Random behaviour for the learning stage: a random motor command, or a random lower module."""

    label: str
    n_actions: int

    def choose(self, state: int, rng: np.random.Generator, allowed: np.ndarray | None) -> int:
        return random_action(rng, self.n_actions, allowed)


def module_chooser(layer: Layer, k: int) -> Greedy:
    """The chooser of module k of `layer`."""
    return Greedy(layer.modules[k].id, layer.values[:, k], layer.q[:, :, k])


@dataclass
class Frame:
    """One layer's part of the active chain: who chooses there, and the action it holds."""

    layer: Layer
    chooser: Chooser
    timeout: int
    record: bool = False
    action: int = -1
    start: int = LOST
    held: int = 0


@dataclass
class Timeouts:
    """How long a layer may hold one action, in control steps."""

    bottom: int = 30
    macro: int = 90
    growth: float = 2.0
    min_hold: int = 1
    """Control steps a motor command is held at least (see ConstructionConfig.min_hold)."""

    def for_level(self, level: int) -> int:
        if level <= 1:
            return self.bottom
        return int(round(self.macro * self.growth ** (level - 2)))


@dataclass
class Controller:
    """Runs one control step at a time: states up, behaviour activation down, a motor command out."""

    hierarchy: Hierarchy
    timeouts: Timeouts
    rng: np.random.Generator
    trace: Trace = field(default_factory=Trace)
    frames: list[Frame] = field(default_factory=list)
    states: list[int] = field(default_factory=list)
    steps: int = 0

    def take_control(self, level: int, chooser: Chooser, *, record: bool = False) -> None:
        """Put `chooser` in charge of the layer at `level` (1 = bottom); the frames below follow its choices."""
        layer = self.hierarchy.layers[level - 1]
        self.frames = [Frame(layer, chooser, self.timeouts.for_level(level), record=record)]
        self.frames += [
            Frame(low, Explorer("idle", low.actions.n), self.timeouts.for_level(low.level))
            for low in reversed(self.hierarchy.layers[: level - 1])
        ]

    def interrupt(self) -> None:
        """Drop every held action without recording it, e.g. when the world was reset under the robot."""
        for f in self.frames:
            f.action, f.start, f.held = -1, LOST, 0

    @property
    def chain(self) -> list[str]:
        """The active modules, top first."""
        return [f.chooser.label for f in self.frames]

    def act(self, obs: Observation) -> int:
        """One control step: the motor command to send."""
        states = self.hierarchy.states(obs)
        self.states = states
        changed = False
        for i, f in enumerate(self.frames):
            s = states[f.layer.level - 1]
            if changed:
                f.action, f.start, f.held = -1, LOST, 0
                changed = False
            f.held += 1
            if f.action < 0 or self._moved_on(f, s) or f.held > f.timeout or self._lower_reached(i, states):
                if f.record and f.action >= 0 and f.start != LOST and s != LOST:
                    f.layer.model.record(f.start, f.action, s)
                a = f.chooser.choose(s, self.rng, self._allowed(f, states))
                changed = a != f.action
                f.action, f.start, f.held = a, s, 0
                if changed and i + 1 < len(self.frames):
                    below = self.frames[i + 1]
                    below.chooser = module_chooser(below.layer, a)
        bottom = self.frames[-1]
        self.steps += 1
        self.trace.record(self.steps, states, self.chain, bottom.action)
        return bottom.action

    def _moved_on(self, f: Frame, s: int) -> bool:
        """Whether the frame's state changed in a way that calls for a new decision."""
        if s == f.start or (f.layer.level == 1 and f.held < self.timeouts.min_hold):
            return False
        if f.layer.level == 1 or not isinstance(f.chooser, Greedy) or s == LOST or f.start == LOST:
            return True
        return bool(f.chooser.values[s] > f.chooser.values[f.start])

    def _allowed(self, f: Frame, states: list[int]) -> np.ndarray | None:
        """Activating a lower module that already stands in its goal would do nothing, so it is not offered."""
        if not isinstance(f.layer.actions, Modules):
            return None
        lower = self.hierarchy.layers[f.layer.level - 2]
        s = states[lower.level - 1]
        return None if s == LOST else ~lower.goal_mask[s]

    def _lower_reached(self, i: int, states: list[int]) -> bool:
        """Whether the module that frame i activates has reached its goal."""
        f = self.frames[i]
        if f.action < 0 or not isinstance(f.layer.actions, Modules):
            return False
        lower = self.hierarchy.layers[f.layer.level - 2]
        return lower.modules[f.action].reached(states[lower.level - 1])


def rest_action(layer: Layer) -> int:
    """The motor command held once a task's target is reached."""
    assert isinstance(layer.actions, Primitive)
    return layer.actions.rest

"""Behaviour activation flowing down the hierarchy, with actions held as macro actions.

A tree of frames, from the controlling layer down to the motors. Each frame holds its action (motor commands, the
activation of one lower module, or one choice per actuator group) by the rule of `hold.py`: until the layer's
state changes, the activated module reaches its goal, or a timeout expires. That holding is what lets a grid over
image coordinates, where most 33 ms steps change nothing, learn a model at all (DESIGN 3.3). The frame that
explores records its layer's (macro) transitions.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from .actions import Modules, Parallel, Primitive, groups_of
from .hierarchy import Hierarchy
from .hold import MacroHold, Timeouts
from .layer import Layer
from .spaces import LOST
from .trace import Trace
from .variables import Observation

Commands = dict[str, int]
"""Motor commands by actuator, e.g. {"wheels": 8, "paddle": 1}."""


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
    near: float = 1.0
    """Actions whose Q is at least this share of the best count as equally good, and one of them is picked at
    random; 1 takes the best only. A state of an image grid aliases many poses, so the model's small differences
    between actions there are mostly noise, and a deterministic choice that fails at one pose fails there for good;
    a random choice among the near-best (a memoryless stochastic policy) does not stay stuck."""

    def choose(self, state: int, rng: np.random.Generator, allowed: np.ndarray | None) -> int:
        n = self.q.shape[1]
        if state == LOST:
            return random_action(rng, n, allowed)
        row = self.q[state] if allowed is None else np.where(allowed, self.q[state], -1.0)
        a = int(row.argmax())
        if row[a] <= 0.0:
            return random_action(rng, n, allowed)
        if self.near >= 1.0:
            return a
        choices = np.flatnonzero(row >= self.near * row[a])
        return int(choices[rng.integers(len(choices))])


@dataclass
class Explorer:
    """Random behaviour for the learning stage: random motor commands, or random lower modules."""

    label: str
    n_actions: int

    def choose(self, state: int, rng: np.random.Generator, allowed: np.ndarray | None) -> int:
        return random_action(rng, self.n_actions, allowed)


@dataclass
class Frame:
    """One layer's part of the active tree: who chooses there, the action it holds, and the frames below."""

    layer: Layer
    chooser: Chooser
    hold: MacroHold
    record: bool = False
    children: list[Frame] = field(default_factory=list)


def activated(layer: Layer, action: int) -> list[tuple[str, int]]:
    """The (layer id, module index) pairs that `action` of `layer` activates."""
    acts = layer.actions
    if isinstance(acts, Primitive):
        return []
    pairs = zip(acts.groups, acts.split(action), strict=True) if isinstance(acts, Parallel) else [(acts, action)]
    return [(g.modules[c].layer_id, g.modules[c].index) for g, c in pairs if isinstance(g, Modules)]


@dataclass
class Controller:
    """Runs one control step at a time: states up, behaviour activation down, motor commands out."""

    hierarchy: Hierarchy
    timeouts: Timeouts
    rng: np.random.Generator
    trace: Trace | None = field(default_factory=Trace)
    """Where each step is recorded; None records nothing (the learning stage, whose record is its models)."""
    root: Frame | None = None
    commands: Commands = field(default_factory=dict)
    """The motor commands of the last step."""
    steps: int = 0
    near_steps: float = 0.0
    """Every module acting for a goal picks at random among the actions whose Q lies within this many discounted
    (macro) transitions of the best, Q >= gamma**near_steps * max Q (`Greedy.near`); 0: the best only."""
    _whole: dict[int, bool] = field(default_factory=dict)

    def greedy(self, layer: Layer, label: str, values: np.ndarray, q: np.ndarray) -> Greedy:
        """A chooser acting for the goal whose activations and action values (of `layer`) these are."""
        return Greedy(label, values, q, layer.gamma**self.near_steps)

    def take_control(self, layer: Layer, chooser: Chooser, *, record: bool = False) -> None:
        """Put `chooser` in charge of `layer`; the frames below follow its choices."""
        self.root = self._frame(layer, chooser, record=record)

    def _frame(self, layer: Layer, chooser: Chooser, *, record: bool = False) -> Frame:
        """A frame holding nothing yet; above the bottom, a module acting for its goal moves on only on progress."""
        progress = chooser.values if layer.level > 1 and isinstance(chooser, Greedy) else None
        return Frame(layer, chooser, self.timeouts.hold(layer.level, progress), record=record)

    def interrupt(self) -> None:
        """Drop every held action without recording it, e.g. when the world was reset under the robot."""
        if self.root is not None:
            self.root.hold.drop()
            self.root.children = []

    def conclude(self, obs: Observation) -> None:
        """The episode ended in `obs` (a goal, a hole): record the held transitions that end there, then drop them."""
        states = self.hierarchy.states(obs)
        stack = [self.root] if self.root is not None else []
        while stack:
            f = stack.pop()
            s, h = states[f.layer.id], f.hold
            if f.record and h.counted(s) and s != h.start:
                f.layer.observe(h.start, h.action, s)
            stack.extend(f.children)
        self.interrupt()

    @property
    def chain(self) -> list[str]:
        """The active modules, top first (depth first where a parallel action activates several)."""
        root = self.root
        if root is None:
            return []
        out: list[str] = []
        stack = [root]
        while stack:
            f = stack.pop()
            out.append(f.chooser.label)
            stack.extend(reversed(f.children))
        return out

    def act(self, obs: Observation, states: dict[str, int] | None = None) -> Commands:
        """One control step: the motor commands to send; `states` are `hierarchy.states(obs)` if the caller has them."""
        if self.root is None:
            raise RuntimeError("no layer is in control; call take_control first")
        if states is None:
            states = self.hierarchy.states(obs)
        commands: Commands = {}
        self._run(self.root, states, commands)
        self.commands = commands
        self.steps += 1
        if self.trace is not None:
            self.trace.record(self.steps, states, self.chain, commands)
        return commands

    def _run(self, f: Frame, states: dict[str, int], commands: Commands) -> None:
        s, h = states[f.layer.id], f.hold
        if h.step(s, bool(f.children) and self._lower_reached(f, states)):
            if f.record and h.counted(s):
                f.layer.observe(h.start, h.action, s)
            a = f.chooser.choose(s, self.rng, self._allowed(f, states))
            if a != h.action:
                f.children = [
                    self._frame(low, self.greedy(low, low.modules[k].id, low.values[:, k], low.q[:, :, k]))
                    for low, k in ((self.hierarchy.layer(lid), k) for lid, k in activated(f.layer, a))
                ]
            h.begin(s, a)
        acts = f.layer.actions
        if isinstance(acts, Primitive):
            commands[acts.actuator] = h.action
        elif isinstance(acts, Parallel):
            for g, c in zip(acts.groups, acts.split(h.action), strict=True):
                if isinstance(g, Primitive):
                    commands[g.actuator] = c
        for child in f.children:
            self._run(child, states, commands)

    def _allowed(self, f: Frame, states: dict[str, int]) -> np.ndarray | None:
        """Activating lower modules that all stand in their goals already would do nothing, so it is not offered."""
        if isinstance(f.layer.actions, Primitive):
            return None  # motor commands always do something
        groups = groups_of(f.layer.actions)
        reached = [self._group_reached(g, states) for g in groups]
        if all(r is None for r in reached):
            return None
        full = [np.zeros(g.n, dtype=bool) if r is None else r for g, r in zip(groups, reached, strict=True)]
        out = full[0]
        for r in full[1:]:
            out = np.logical_and.outer(out, r).ravel()
        return ~out

    def _group_reached(self, g: Primitive | Modules, states: dict[str, int]) -> np.ndarray | None:
        """Which of a group's modules stand in their goal now; None for motor commands, which always do something."""
        if isinstance(g, Primitive):
            return None
        first = g.modules[0].layer_id
        lower = self.hierarchy.layer(first)
        whole = self._whole.get(id(g))
        if whole is None:
            whole = self._whole[id(g)] = g.modules == tuple(lower.modules)
        if whole:  # all modules of one layer, in order: one row of its goal mask
            s = states[first]
            return np.zeros(g.n, dtype=bool) if s == LOST else lower.goal_mask[s]
        return np.array([m.reached(states[m.layer_id]) for m in g.modules])

    def _lower_reached(self, f: Frame, states: dict[str, int]) -> bool:
        """Whether every module that the frame activates has reached its goal."""
        if f.hold.action < 0:
            return False
        pairs = zip(f.children, activated(f.layer, f.hold.action), strict=True)
        return all(c.layer.modules[k].reached(states[c.layer.id]) for c, (_, k) in pairs)


def rest_commands(hierarchy: Hierarchy) -> Commands:
    """The motor commands held once a task's target is reached: each actuator's rest command."""
    out: Commands = {}
    for layer in hierarchy.layers:
        for g in groups_of(layer.actions):
            if isinstance(g, Primitive):
                out.setdefault(g.actuator, g.rest)
    return out


@dataclass
class Recorder:
    """Counts a layer's own macro transitions while something else drives its actuator (DESIGN 3.3).

    Where several layers share one actuator, or a random explorer drives all actuators at once, each layer records
    its transitions under the command that was held, from one change of its own state to the next (`hold.py`); a
    change of the command ends the hold too.
    """

    layer: Layer
    timeout: int
    min_hold: int = 1

    def __post_init__(self) -> None:
        if not isinstance(self.layer.actions, Primitive):
            raise TypeError(f"layer {self.layer.id} acts through modules; only motor layers are recorded this way")
        self._hold = MacroHold(self.timeout, self.min_hold)

    def step(self, state: int, commands: Commands) -> None:
        """Call once per control step with the layer's state before `commands` are sent."""
        a = commands[self.layer.actions.actuator]  # type: ignore[union-attr]
        h = self._hold
        if h.step(state) or a != h.action:
            if h.counted(state):
                self.layer.observe(h.start, h.action, state)
            h.begin(state, a)

    def interrupt(self) -> None:
        """Forget the held command, e.g. after a reset."""
        self._hold.drop()

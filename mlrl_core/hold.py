"""Macro actions: how long a layer holds one action before it decides again (DESIGN 3.3) [ours].

A held action ends on the first control step on which
- the layer's state differs from the state the action started in, once the action has been applied on at least
  `min_hold` steps (a motor command on an image-cell border would otherwise flip with the jitter);
- the goal is reached: every lower module that the action activates stands in its goal;
- or the action has been applied on `timeout` steps.
Both numbers count the steps on which the action was applied, the step it was chosen on included: with
`timeout = 1` a layer decides again on every step, and with `timeout = 31` a command is sent 31 times at most.

When a hold ends, the layer counts the macro transition from the start state to the state it is in now, under
the action held; a timeout counts a self-transition. A state that cannot be placed (LOST) ends the hold without
counting anything. The controller (`control.py`), the recorder of a layer driven from outside (`Recorder`) and
the coach reading its instructions (`coach/instructions.py`) all hold by this rule.

Above the bottom, a module acting for its goal counts a change of state only when it is progress: its goal
activation rose (`progress`). A winner state is an abstraction that hides where inside it the robot stands, so
two neighbouring states can each recommend the module that leads back into the other; committing to the
activated module until it improves matters breaks that cycle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .spaces import LOST


@dataclass(frozen=True)
class Timeouts:
    """The most control steps a layer applies one action (see the module docstring), by level.

    The defaults are the numbers S3 was tuned on, from when a timeout of 30 let a command be sent 31 times."""

    bottom: int = 31
    """Level 1: the most steps one motor command is sent while the layer's state does not change."""
    macro: int = 91
    """Level 2: the most steps one behaviour activation of a lower module is held."""
    growth: float = 2.0
    """Each level above 2 keeps its activation this many times as long as the level below, counting the steps
    after the one it was chosen on: level 3 holds at most 1 + growth * (macro - 1) steps."""
    min_hold: int = 1
    """Level 1: the fewest steps a motor command is sent before a change of state ends it."""

    def __post_init__(self) -> None:
        if not 1 <= self.min_hold <= self.bottom:
            raise ValueError(f"min_hold must lie in [1, bottom timeout={self.bottom}], got {self.min_hold}")
        if self.macro < 1 or self.growth <= 0.0:
            raise ValueError(f"the macro timeout must be >= 1 and growth > 0, got {self.macro} and {self.growth}")

    def for_level(self, level: int) -> int:
        """The timeout of a layer at `level`."""
        if level <= 1:
            return self.bottom
        return 1 + int(round((self.macro - 1) * self.growth ** (level - 2)))

    def hold(self, level: int, progress: np.ndarray | None = None) -> MacroHold:
        """An empty hold for a layer at `level`; `progress` as in `MacroHold`."""
        return MacroHold(self.for_level(level), self.min_hold if level <= 1 else 1, progress)


@dataclass
class MacroHold:
    """One layer's held action: the state it started in, the action, and the steps it has been applied on."""

    timeout: int
    min_hold: int = 1
    progress: np.ndarray | None = None
    """The goal state activation per state of the module holding the action, where a change of state ends the
    hold only when it rose; None: every change of state ends it."""
    start: int = LOST
    action: int = -1
    """The held action; -1: none (nothing was chosen yet, or the hold was dropped)."""
    held: int = 0

    def step(self, state: int, reached: bool = False) -> bool:
        """Count the step just applied; whether the hold ends now, in `state` (always, where nothing is held).

        `reached`: the lower modules the action activates all stand in their goals."""
        self.held += 1
        if self.action < 0 or reached or self.held >= self.timeout:
            return True
        return state != self.start and self._moved_on(state)  # most steps: the state has not changed

    def _moved_on(self, state: int) -> bool:
        if self.held < self.min_hold:
            return False
        if self.progress is None or state == LOST or self.start == LOST:
            return True
        return bool(self.progress[state] > self.progress[self.start])

    def counted(self, state: int) -> bool:
        """Whether a hold that ends in `state` makes a macro transition: something was held, from a placed state
        to a placed state."""
        return self.action >= 0 and self.start != LOST and state != LOST

    def begin(self, state: int, action: int) -> None:
        """Hold `action` from `state` on."""
        self.start, self.action, self.held = state, action, 0

    def drop(self) -> None:
        """Hold nothing, and count nothing, e.g. after the world was reset under the robot."""
        self.begin(LOST, -1)

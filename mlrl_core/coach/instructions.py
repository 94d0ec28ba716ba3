"""Coach instructions: the example behaviours a coach shows, checked and read into arrays (S6).

An instruction is one demonstration of a task: the observations the robot read and the motor command the coach
gave in each. The last observation is where the task was achieved (the paper: "the ends of the instructions
represent goal states of the given task").
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..actions import Primitive
from ..hold import MacroHold
from ..variables import Observation, Variable

Demonstration = Sequence[tuple[Observation, int]]
"""One example behaviour as the caller gives it: (observation, action) per control step."""


@dataclass(frozen=True, eq=False)
class CoachInstruction:
    """One checked example behaviour of a task: observations, actions, and the observations as an array."""

    task: str
    index: int
    """Position among the task's instructions, as given."""
    observations: tuple[Observation, ...]
    actions: np.ndarray
    """Motor command per step, shape (T,)."""
    values: np.ndarray
    """Observation variables per step in the coach's variable order, shape (T, n_variables); NaN = not observed."""

    @property
    def length(self) -> int:
        return len(self.observations)


def read_instructions(
    task: str, demonstrations: Sequence[Demonstration], variables: Sequence[Variable], actions: Primitive
) -> list[CoachInstruction]:
    """Check every demonstration against the declared variables and actions; errors name the place and the value."""
    if not task:
        raise ValueError("a task needs a non-empty name")
    if isinstance(demonstrations, str | bytes) or not isinstance(demonstrations, Sequence):
        raise TypeError(f"task {task!r}: demonstrations must be a sequence of demonstrations")
    if len(demonstrations) == 0:
        raise ValueError(f"task {task!r}: no demonstrations given; the coach must show at least one example behaviour")
    names = [v.name for v in variables]
    known = set(names)
    out = []
    for d, demo in enumerate(demonstrations):
        where = f"task {task!r}, demonstration {d}"
        if not isinstance(demo, Sequence) or len(demo) == 0:
            raise ValueError(f"{where}: no steps; a demonstration is a non-empty sequence of (observation, action)")
        observations: list[Observation] = []
        acts = np.empty(len(demo), dtype=np.int64)
        values = np.empty((len(demo), len(names)))
        for t, step in enumerate(demo):
            at = f"{where}, step {t}"
            if not isinstance(step, Sequence) or len(step) != 2:
                raise ValueError(f"{at}: expected an (observation, action) pair, got {step!r}")
            obs, action = step
            unknown = sorted(set(obs) - known)
            if unknown:
                raise ValueError(f"{at}: unknown variable {unknown[0]!r}; the declared variables are {names}")
            missing = [n for n in names if n not in obs]
            if missing:
                raise ValueError(f"{at}: observation lacks variable {missing[0]!r}")
            try:
                a = operator.index(action)
            except TypeError:
                raise TypeError(f"{at}: action must be an integer, got {action!r}") from None
            if not 0 <= a < actions.n:
                raise ValueError(f"{at}: action {a} is not one of the {actions.n} actions of {actions.actuator!r}")
            row = [float(obs[n]) for n in names]
            if any(math.isinf(x) for x in row):
                raise ValueError(f"{at}: infinite value; use NaN for 'not observed'")
            observations.append(obs)
            acts[t] = a
            values[t] = row
        out.append(CoachInstruction(task, d, tuple(observations), acts, values))
    return out


def macro_transitions(states: Sequence[int], actions: Sequence[int], hold_timeout: int) -> list[tuple[int, int, int]]:
    """The (macro) transitions of one instruction on a discrete space: (state, action, next state) per state change.

    A stay in one state ends as the learner's held action would (`hold.py`): on a change of state, or after
    `hold_timeout` steps as a self-transition. A coach need not hold, so the action of a stay is the one the coach
    gave most often during it (ties: the latest). A negative state (not placeable) or action (unknown) breaks the
    stay unrecorded.
    """
    out: list[tuple[int, int, int]] = []
    hold = MacroHold(hold_timeout)
    tally: dict[int, int] = {}
    latest: dict[int, int] = {}
    for t, (s, a) in enumerate(zip(states, actions, strict=True)):
        if hold.step(s):
            if hold.counted(s):
                out.append((hold.start, max(tally, key=lambda k: (tally[k], latest[k])), s))
            hold.begin(s, a)
            tally, latest = {}, {}
        if s < 0 or a < 0:
            hold.drop()
            continue
        tally[a] = tally.get(a, 0) + 1
        latest[a] = t
    return out

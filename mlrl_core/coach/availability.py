"""Steps 1 and 2 of S6: where along the coach's instructions existing modules are available, and what is left.

A module is **available** at a step [ours, DESIGN 3.8] when its goal state activation is at least `theta_avail`
and does not fall over the next `window` steps (and, by default, rises within them), i.e. the coach is doing
what the module would do: bringing the situation closer to the module's goal. A module in its goal is available
(its subtask is achieved), and the window stops where the goal is reached, since what follows the goal is some
other subtask's business; the instruction's end counts as a fall unless the goal was reached by then. The
**unknown segments** are the maximal runs of steps where no module is available; their ends are the subgoal
candidates of the unknown subtasks.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .instructions import CoachInstruction
from .modules import SubtaskModule


@dataclass(frozen=True)
class Segment:
    """A maximal run of steps of one instruction where no module is available: an unknown subtask."""

    instruction: int
    """Index of the instruction within its task."""
    start: int
    end: int
    """Last step of the run, inclusive: the subgoal candidate."""
    task_goal: bool
    """Whether the run ends the instruction, so that its end is the task goal."""

    @property
    def length(self) -> int:
        return self.end - self.start + 1

    def __str__(self) -> str:
        tail = ", ends at the task goal" if self.task_goal else ""
        return f"instruction {self.instruction} steps {self.start}-{self.end}{tail}"


def available(
    g: np.ndarray, in_goal: np.ndarray, theta: float, window: int, tolerance: float, *, rise: bool = True
) -> np.ndarray:
    """Per step: in the goal, or g >= theta and g does not fall by more than `tolerance` within `window` steps.

    The look-ahead stops once the goal is reached. Past the instruction's end there is no evidence, so there the
    module counts as falling unless it reached its goal by the end [ours]: otherwise every module would look
    available over an instruction's last steps merely because the data stop. With `rise`, g must also rise
    within the window (or the goal be reached) [ours]: a module whose g stays flat is not moved by what the
    coach does, so the coach is not doing its subtask.
    """
    n = len(g)
    steady = np.ones(n, dtype=bool)
    rises = in_goal.copy()
    reached = in_goal.copy()  # reached[t]: the goal was reached at some step in [t, t + d - 1]
    for d in range(1, window + 1):
        lim = max(n - d, 0)
        falls = np.empty(n, dtype=bool)
        falls[:lim] = (g[d:] < g[:lim] - tolerance) & ~reached[:lim]
        falls[lim:] = ~reached[lim:]
        steady &= ~falls
        rises[:lim] |= (g[d:] > g[:lim]) & steady[:lim]
        reached[:lim] |= in_goal[d:]
    ok = (g >= theta) & steady
    return in_goal | (ok & (rises | reached) if rise else ok)


@dataclass(frozen=True, eq=False)
class Judgement:
    """Step 1 on one instruction: every module's g, goal and availability per step, and the module in use."""

    g: np.ndarray
    """Goal state activation, shape (T, n_modules)."""
    in_goal: np.ndarray
    available: np.ndarray
    active: np.ndarray
    """Index of the module in use per step, -1 where none is available."""

    @property
    def unknown(self) -> np.ndarray:
        return ~self.available.any(axis=1) if self.available.shape[1] else np.ones(len(self.active), dtype=bool)


def judge(
    instr: CoachInstruction,
    modules: Sequence[SubtaskModule],
    theta: float,
    window: int,
    tolerance: float,
    *,
    rise: bool = True,
) -> Judgement:
    """Step 1: which modules are available at each step of `instr`, and which one the coach is using."""
    n, m = instr.length, len(modules)
    g = np.zeros((n, m))
    goal = np.zeros((n, m), dtype=bool)
    for k, module in enumerate(modules):
        g[:, k], goal[:, k] = module.activations(module.states(instr.observations))
    avail = np.zeros((n, m), dtype=bool)
    for k in range(m):
        avail[:, k] = available(g[:, k], goal[:, k], theta, window, tolerance, rise=rise)
    return Judgement(g, goal, avail, active_modules(g, goal, avail))


def active_modules(g: np.ndarray, in_goal: np.ndarray, avail: np.ndarray) -> np.ndarray:
    """The module in use per step [ours]; -1 where none is available.

    The module in use keeps working while it is available and not yet in its goal. Otherwise the choice falls to
    the module still working towards its goal that stays available longest from here (ties: higher g, then lower
    index): a module whose g rises only by accident along some other subtask is available briefly, the one the
    coach is following for the whole subtask. Where every available module stands in its goal, the one in use
    before stays if it can, else the first.
    """
    n, m = g.shape
    ahead = np.zeros((n + 1, m), dtype=np.int64)  # ahead[t, k]: consecutive available steps of k from t
    for t in range(n - 1, -1, -1):
        ahead[t] = np.where(avail[t], ahead[t + 1] + 1, 0)
    active = np.full(n, -1, dtype=np.int64)
    working = avail & ~in_goal
    prev = -1
    for t in range(n):
        if prev >= 0 and working[t, prev]:
            pass
        elif working[t].any():
            ks = np.flatnonzero(working[t])
            prev = int(ks[np.lexsort((ks, -g[t, ks], -ahead[t, ks]))[0]])
        elif avail[t].any():
            prev = prev if prev >= 0 and avail[t, prev] else int(np.flatnonzero(avail[t])[0])
        else:
            prev = -1
        active[t] = prev
    return active


def unknown_segments(judgements: Sequence[Judgement], min_length: int) -> list[Segment]:
    """Step 2: the maximal runs of steps where no module is available, at least `min_length` steps long."""
    out = []
    for i, j in enumerate(judgements):
        unknown = j.unknown
        n = len(unknown)
        padded = np.concatenate([[False], unknown, [False]])
        edges = np.flatnonzero(padded[1:] != padded[:-1])
        for start, stop in zip(edges[::2], edges[1::2], strict=True):
            if stop - start >= min_length:
                out.append(Segment(i, int(start), int(stop - 1), bool(stop == n)))
    return out

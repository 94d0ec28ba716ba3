"""The trace: every control step's layer states, active chain and motor command.

It is the data behind the activation timelines of the paper's Figs. 11, 16 and 17. Goal activations are not stored:
during task execution a layer's values do not change, so g is recovered from the recorded states. A layer that keeps
learning while it acts (online Q-learning) changes its values, and then only the states, not g, are exact history.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass


@dataclass(frozen=True)
class TraceStep:
    """One control step as the hierarchy saw it."""

    step: int
    states: tuple[int, ...]
    """Every layer's state, in the hierarchy's layer order."""
    chain: tuple[str, ...]
    commands: tuple[tuple[str, int], ...]
    """The motor commands sent, by actuator."""


class Trace:
    """A bounded record of the most recent control steps."""

    def __init__(self, capacity: int = 20_000) -> None:
        # Plain tuples, made into `TraceStep`s only when read: recording is on every control step.
        self._steps: deque[tuple[int, tuple[int, ...], tuple[str, ...], tuple[tuple[str, int], ...]]] = deque(
            maxlen=capacity
        )

    def record(self, step: int, states: dict[str, int], chain: list[str], commands: dict[str, int]) -> None:
        self._steps.append((step, tuple(states.values()), tuple(chain), tuple(commands.items())))

    def clear(self) -> None:
        self._steps.clear()

    def __len__(self) -> int:
        return len(self._steps)

    def __iter__(self):  # type: ignore[no-untyped-def]
        return (TraceStep(*s) for s in self._steps)

    def last(self, n: int) -> list[TraceStep]:
        """The most recent n steps, oldest first."""
        return [TraceStep(*s) for s in list(self._steps)[-n:]]

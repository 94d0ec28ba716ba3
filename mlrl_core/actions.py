"""Action spaces: motor commands at the bottom, behaviour activation of lower modules above."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Primitive:
    """Discrete motor commands of one actuator group, e.g. two wheels with 3 levels each: 9 actions (S3)."""

    actuator: str
    labels: tuple[str, ...]
    rest: int = 0
    """The command held once a goal is reached (the wheels' stop)."""

    def __post_init__(self) -> None:
        if not self.labels:
            raise ValueError(f"Primitive {self.actuator!r} needs at least one action")
        if not 0 <= self.rest < len(self.labels):
            raise ValueError(f"Primitive {self.actuator!r}: rest {self.rest} is not an action index")

    @property
    def n(self) -> int:
        return len(self.labels)

    def describe(self, action: int) -> str:
        return f"{self.actuator} {self.labels[action]}"


@dataclass(frozen=True)
class Modules:
    """Behaviour activation: action k activates module k of the layer below."""

    module_ids: tuple[str, ...]

    @property
    def n(self) -> int:
        return len(self.module_ids)

    def describe(self, action: int) -> str:
        return f"activate {self.module_ids[action]}"


def wheel_labels(levels: Sequence[str] = ("-", "0", "+")) -> tuple[str, ...]:
    """Labels of the 3x3 wheel commands, left level first: ("-,-", "-,0", ...)."""
    return tuple(f"{left},{right}" for left in levels for right in levels)

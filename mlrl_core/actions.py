"""Action spaces: motor commands at the bottom, behaviour activation of lower modules above (S2, S5)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from .module import LearningModule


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

    @property
    def name(self) -> str:
        return f"{self.actuator} ({self.n})"

    def describe(self, action: int) -> str:
        return f"{self.actuator} {self.labels[action]}"


@dataclass(frozen=True)
class Modules:
    """Behaviour activation: action k activates `modules[k]`, a module of a layer below."""

    modules: tuple[LearningModule, ...]

    def __post_init__(self) -> None:
        if not self.modules:
            raise ValueError("Modules needs at least one lower module to activate")

    @property
    def n(self) -> int:
        return len(self.modules)

    @property
    def name(self) -> str:
        layers = sorted({m.layer_id for m in self.modules})
        return f"activate one of {self.n} modules of {'/'.join(layers)}"

    def describe(self, action: int) -> str:
        return f"activate {self.modules[action].id}"


Group = Primitive | Modules


@dataclass(frozen=True)
class Parallel:
    """One choice per actuator group at once (S5): e.g. one vehicle module and one kicking-device module."""

    groups: tuple[Group, ...]

    def __post_init__(self) -> None:
        if len(self.groups) < 2:
            raise ValueError("Parallel needs at least two groups; use the group itself otherwise")

    @property
    def n(self) -> int:
        return math.prod(g.n for g in self.groups)

    @property
    def name(self) -> str:
        return " + ".join(g.name for g in self.groups)

    def split(self, action: int) -> tuple[int, ...]:
        """The choice in each group, first group first."""
        out = []
        for g in reversed(self.groups):
            out.append(action % g.n)
            action //= g.n
        return tuple(reversed(out))

    def join(self, choices: Sequence[int]) -> int:
        """The action that makes `choices`, one per group."""
        action = 0
        for g, c in zip(self.groups, choices, strict=True):
            if not 0 <= c < g.n:
                raise ValueError(f"choice {c} is outside {g.name}'s {g.n} actions")
            action = action * g.n + c
        return action

    def describe(self, action: int) -> str:
        return " + ".join(g.describe(c) for g, c in zip(self.groups, self.split(action), strict=True))


ActionSpace = Primitive | Modules | Parallel


def groups_of(actions: ActionSpace) -> tuple[Group, ...]:
    """The groups a parallel action space chooses in at once; any other space is its own single group."""
    return actions.groups if isinstance(actions, Parallel) else (actions,)


def wheel_labels(levels: Sequence[str] = ("-", "0", "+")) -> tuple[str, ...]:
    """Labels of the 3x3 wheel commands, left level first: ("-,-", "-,0", ...)."""
    return tuple(f"{left},{right}" for left in levels for right in levels)

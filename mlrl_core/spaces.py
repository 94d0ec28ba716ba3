"""State spaces: maps from an observation to a discrete state index, and back to words for the UI.

The paper's bottom layers tessellate an object's image centroid into a 9x9 grid (S3). `Union` joins the
perspective and the omni camera's grids into the monolithic 162-state space of S3. Higher layers build their
state from lower modules' goal activations instead (see `activation.py`).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence

from .variables import Observation, Variable

LOST = -1
"""Index returned by a space that cannot place the observation (its object is not seen)."""


class StateSpace(ABC):
    """A discrete state space over observations."""

    name: str
    n: int

    @abstractmethod
    def index(self, obs: Observation) -> int:
        """The state of `obs` in [0, n), or LOST when the space cannot place it."""

    @abstractmethod
    def describe(self, state: int) -> str:
        """The state in words, e.g. "goal omni cell (3,7)"."""

    @property
    @abstractmethod
    def variables(self) -> tuple[Variable, ...]:
        """The observation variables this space reads."""

    def is_lost(self, state: int) -> bool:
        """Whether `state` stands for "the object is not seen" rather than a place."""
        return state == LOST


class Grid(StateSpace):
    """A regular grid over 1 to 3 variables; with `lost=True` an extra last state stands for "not seen"."""

    def __init__(
        self, variables: Sequence[Variable], bins: int | Sequence[int], *, name: str = "", lost: bool = False
    ) -> None:
        if not 1 <= len(variables) <= 3:
            raise ValueError(f"Grid takes 1 to 3 variables, got {len(variables)}")
        self._vars = tuple(variables)
        self.bins = (bins,) * len(variables) if isinstance(bins, int) else tuple(bins)
        if len(self.bins) != len(self._vars) or min(self.bins) < 1:
            raise ValueError(f"Grid bins {self.bins!r} must be positive, one per variable")
        self.name = name or " x ".join(v.name for v in self._vars)
        self.lost = lost
        self.cells = math.prod(self.bins)
        self.n = self.cells + (1 if lost else 0)
        # Row-major strides so that the first variable varies slowest, as in (x, y) -> x * ny + y.
        strides, acc = [], 1
        for b in reversed(self.bins):
            strides.append(acc)
            acc *= b
        self._strides = tuple(reversed(strides))
        # What `index` reads per variable, looked up once: it runs on every control step.
        self._spec = tuple(
            (v.name, v.low, v.high - v.low, b, stride)
            for v, b, stride in zip(self._vars, self.bins, self._strides, strict=True)
        )

    @property
    def variables(self) -> tuple[Variable, ...]:
        return self._vars

    def index(self, obs: Observation) -> int:
        s = 0
        for name, low, span, b, stride in self._spec:
            f = (obs[name] - low) / span
            if f != f:  # NaN: not observed
                return self.cells if self.lost else LOST
            k = int(f * b)
            s += stride * (0 if k < 0 else b - 1 if k >= b else k)
        return s

    def is_lost(self, state: int) -> bool:
        return state == LOST or (self.lost and state == self.cells)

    def cell(self, state: int) -> tuple[int, ...]:
        """Grid coordinates of a cell state."""
        return tuple((state // stride) % b for b, stride in zip(self.bins, self._strides, strict=True))

    def describe(self, state: int) -> str:
        if self.lost and state == self.cells:
            return f"{self.name}: not seen"
        return f"{self.name} ({','.join(map(str, self.cell(state)))})"


class Union(StateSpace):
    """The states of `a` when `a` observes, otherwise those of `b`: n = a.n + b.n (the S3 space)."""

    def __init__(self, a: StateSpace, b: StateSpace, *, name: str = "") -> None:
        self.a, self.b = a, b
        self.name = name or f"{a.name} | {b.name}"
        self.n = a.n + b.n

    @property
    def variables(self) -> tuple[Variable, ...]:
        return self.a.variables + self.b.variables

    def index(self, obs: Observation) -> int:
        s = self.a.index(obs)
        if s != LOST:
            return s
        s = self.b.index(obs)
        return LOST if s == LOST else self.a.n + s

    def is_lost(self, state: int) -> bool:
        if state == LOST:
            return True
        return self.a.is_lost(state) if state < self.a.n else self.b.is_lost(state - self.a.n)

    def describe(self, state: int) -> str:
        return self.a.describe(state) if state < self.a.n else self.b.describe(state - self.a.n)


class Product(StateSpace):
    """The direct product of two spaces: n = a.n * b.n; lost when either part cannot place the observation."""

    def __init__(self, a: StateSpace, b: StateSpace, *, name: str = "") -> None:
        self.a, self.b = a, b
        self.name = name or f"{a.name} x {b.name}"
        self.n = a.n * b.n

    @property
    def variables(self) -> tuple[Variable, ...]:
        return self.a.variables + self.b.variables

    def index(self, obs: Observation) -> int:
        sa = self.a.index(obs)
        sb = self.b.index(obs)
        return LOST if sa == LOST or sb == LOST else sa * self.b.n + sb

    def is_lost(self, state: int) -> bool:
        return state == LOST or self.a.is_lost(state // self.b.n) or self.b.is_lost(state % self.b.n)

    def describe(self, state: int) -> str:
        return f"{self.a.describe(state // self.b.n)}; {self.b.describe(state % self.b.n)}"

"""Observation variables: the named, ranged quantities a world emits and state spaces read."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

Observation = Mapping[str, float]
"""An observation: variable name to value; NaN means the variable is not observed right now."""


@dataclass(frozen=True)
class Variable:
    """A continuous sensor variable with its range, e.g. the goal's x centroid in the omni image."""

    name: str
    low: float
    high: float
    doc: str = ""

    def __post_init__(self) -> None:
        if not self.name:
            raise ValueError("Variable.name must not be empty")
        if not (math.isfinite(self.low) and math.isfinite(self.high)) or self.high <= self.low:
            raise ValueError(f"Variable {self.name!r}: need finite low < high, got [{self.low}, {self.high}]")

    def fraction(self, value: float) -> float:
        """Position of `value` in the range, clipped to [0, 1]; NaN stays NaN."""
        f = (value - self.low) / (self.high - self.low)
        return min(1.0, max(0.0, f)) if f == f else f

"""A learning module: a goal set in its layer's state space, and what the layer's planner made of it.

Its goal state activation g (the normalised state value, g = 1 in its goal) tells the layer above how close the
situation is to its goal; when it receives the behaviour activation it acts greedily for its own goal (S2).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class LearningModule:
    """One module of a layer; its values and Q live in the layer's batched plan at column `index`."""

    id: str
    layer_id: str
    index: int
    goal: frozenset[int]
    goal_description: str

    @property
    def name(self) -> str:
        return self.id.split(".", 1)[-1]

    def reached(self, state: int) -> bool:
        """Whether `state` lies in this module's goal set."""
        return state in self.goal

"""Small abstract worlds with known answers for the core's tests."""

from __future__ import annotations

import numpy as np

from mlrl_core import Grid, Primitive, Variable

MOVES = ((0, 1), (0, -1), (1, 0), (-1, 0), (0, 0))
"""Actions: north, south, east, west, stay."""


class RoomsWorld:
    """A deterministic grid world of four rooms joined by doorways; the observation is the agent's cell centre."""

    def __init__(self, size: int = 9, seed: int = 0) -> None:
        self.size = size
        self.rng = np.random.default_rng(seed)
        mid = size // 2
        self.walls = {(mid, y) for y in range(size)} | {(x, mid) for x in range(size)}
        for door in ((mid, mid // 2), (mid, mid + 1 + mid // 2), (mid // 2, mid), (mid + 1 + mid // 2, mid)):
            self.walls.discard(door)
        self.free = [(x, y) for x in range(size) for y in range(size) if (x, y) not in self.walls]
        self.pos = self.free[0]

    @property
    def variables(self) -> list[Variable]:
        return [Variable("x", 0.0, float(self.size)), Variable("y", 0.0, float(self.size))]

    def space(self) -> Grid:
        return Grid(self.variables, self.size, name="cell")

    def actions(self) -> Primitive:
        return Primitive("move", ("N", "S", "E", "W", "stay"), rest=4)

    def observe(self, pos: tuple[int, int] | None = None) -> dict[str, float]:
        x, y = self.pos if pos is None else pos
        return {"x": x + 0.5, "y": y + 0.5}

    def reset(self, pos: tuple[int, int] | None = None) -> dict[str, float]:
        self.pos = pos if pos is not None else self.free[int(self.rng.integers(len(self.free)))]
        return self.observe()

    def step(self, commands: dict[str, int]) -> dict[str, float]:
        dx, dy = MOVES[commands["move"]]
        nxt = (self.pos[0] + dx, self.pos[1] + dy)
        if 0 <= nxt[0] < self.size and 0 <= nxt[1] < self.size and nxt not in self.walls:
            self.pos = nxt
        return self.observe()

    def distance(self, start: tuple[int, int], goal: tuple[int, int]) -> int:
        """Shortest path length by breadth-first search."""
        frontier, seen, d = [start], {start}, 0
        while frontier:
            if goal in frontier:
                return d
            nxt = []
            for x, y in frontier:
                for dx, dy in MOVES[:4]:
                    p = (x + dx, y + dy)
                    if p in seen or p in self.walls or not (0 <= p[0] < self.size and 0 <= p[1] < self.size):
                        continue
                    seen.add(p)
                    nxt.append(p)
            frontier, d = nxt, d + 1
        raise ValueError("unreachable")
